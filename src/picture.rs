//! Pictures of a run, off-screen: the run recorded as the app records it
//! (its [`History`] and [`Trails`]), its scene built, drawn by the headless
//! renderer. The command line's `render` and the Python package's
//! `render` are front ends over this.

use crate::choices::{CraneModel, Paths, View};
use crate::format;
use crate::physics::{Models, Motions, Params};
use crate::render::{GpuContext, HeadlessTarget, Renderer, RgbaImage, TARGET_FORMAT};
use crate::scene::{self, CameraRig, PayloadTrail, SceneOptions, Trails};
use crate::settings::{display_row, Settings};
use crate::sim::history::History;

/// What a picture draws where nothing is chosen: the exact model in the
/// inertial view at 1280×720 px, both paths, the sway to scale, the crane
/// model that suits the crane's size, 30 frames per simulated second for a
/// sequence. Front ends set the display table's rows on these.
pub fn defaults() -> Settings {
    Settings {
        models: Models::Exact,
        view: View::Inertial,
        png_size: [1280, 720],
        trails: true,
        paths: Paths::Both,
        exaggeration: 1.0,
        anim_fps: 30.0,
        crane: CraneModel::Auto,
        payload_size: None,
        annotate: false,
        ..Settings::default()
    }
}

/// Checks `v` against the display table's row `key` (`--key = v is out
/// of range: …`).
fn check_row(key: &str, v: f64) -> Result<f64, String> {
    match display_row(key) {
        Some(row) => row.check(v),
        None => Ok(v),
    }
}

/// Longest simulated time a picture may show, s (a million path points per model).
pub const MAX_TIME: f64 = 10_000.0;

/// What a picture shows, checked by its front end.
#[derive(Debug, Clone)]
pub struct Picture {
    pub params: Params,
    /// An operator's command track's motions, if the scenario has one.
    pub motions: Option<Motions>,
    pub models: Models,
    pub view: View,
    /// Width and height, px.
    pub size: [u32; 2],
    /// The payload's paths up to the time shown.
    pub trails: bool,
    pub paths: Paths,
    /// The sway drawn this many times larger.
    pub exaggeration: f64,
    pub crane: CraneModel,
    /// The load's size on a tower crane, m.
    pub payload_size: Option<[f64; 3]>,
    /// The paper's Fig. 1 drawn on the scene.
    pub annotate: bool,
}

/// A graphics adapter, a renderer and a target of one picture's size.
pub struct Canvas {
    pub ctx: GpuContext,
    pub renderer: Renderer,
    pub target: HeadlessTarget,
}

impl Canvas {
    /// The adapter (the message says what to install where there is none),
    /// checked against `size`; `deterministic`: no anti-aliasing, the
    /// same bytes on every run on the same driver.
    pub fn new(size: [u32; 2], deterministic: bool) -> Result<Self, CanvasError> {
        let ctx = GpuContext::headless().map_err(|e| CanvasError::NoAdapter(e.to_string()))?;
        let max = ctx.max_image_side();
        if size[0] > max || size[1] > max {
            return Err(CanvasError::TooLarge(format!(
                "{}×{} px is larger than this graphics adapter allows ({max} px a side)",
                size[0], size[1]
            )));
        }
        let samples = if deterministic {
            1
        } else {
            ctx.msaa_sample_count(TARGET_FORMAT)
        };
        let renderer = Renderer::new(&ctx.device, TARGET_FORMAT, samples);
        let target = HeadlessTarget::new(&ctx.device, size);
        Ok(Canvas {
            ctx,
            renderer,
            target,
        })
    }
}

/// Why there is no canvas.
#[derive(Debug, Clone, PartialEq)]
pub enum CanvasError {
    /// No graphics adapter (the sentence says what to install).
    NoAdapter(String),
    /// The picture is larger than the adapter allows.
    TooLarge(String),
}

impl std::fmt::Display for CanvasError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CanvasError::NoAdapter(m) | CanvasError::TooLarge(m) => f.write_str(m),
        }
    }
}

impl Picture {
    /// The picture of `params` (and an operator's `motions`) that the
    /// display settings `shown` describe.
    pub fn new(params: Params, motions: Option<Motions>, shown: &Settings) -> Picture {
        Picture {
            params,
            motions,
            models: shown.models,
            view: shown.view,
            size: shown.png_size,
            trails: shown.trails,
            paths: shown.paths,
            exaggeration: f64::from(shown.exaggeration),
            crane: shown.crane,
            payload_size: shown.payload_size,
            annotate: shown.annotate,
        }
    }

    /// Checks the picture at `time` (s) before any work: its size and
    /// exaggeration against the display table's rows, the time against
    /// [`MAX_TIME`], and that each model shown can run (the linear one
    /// needs a uniform slew and ω < k); the sentence names the flag.
    pub fn check(&self, time: f64) -> Result<(), String> {
        check_row("width", f64::from(self.size[0]))?;
        check_row("height", f64::from(self.size[1]))?;
        check_row("exaggerate", self.exaggeration)?;
        if !(time.is_finite() && (0.0..=MAX_TIME).contains(&time)) {
            return Err(format::out_of_range("--time", time, "s", 0.0, MAX_TIME));
        }
        for k in self.models.kinds() {
            if self.motions.is_some() && k == crate::physics::ModelKind::Linear {
                return Err(
                    "the linear model is for a uniform slew; an operator's command track drives \
                     this run: use --model nonlinear"
                        .to_string(),
                );
            }
            crate::sim::Simulation::new(k, &self.params).map_err(|e| e.to_string())?;
        }
        Ok(())
    }

    /// Records the run up to the last of `times` (s, in order) and keeps
    /// the paths in step with it (the whole path in the window), calling
    /// `frame(k, paths)` at each time; returns the paths at the last.
    pub fn record<E: From<String>>(
        &self,
        times: &[f64],
        mut frame: impl FnMut(usize, &[PayloadTrail]) -> Result<(), E>,
    ) -> Result<Vec<PayloadTrail>, E> {
        let end = times.last().copied().unwrap_or(0.0);
        let mut history = match &self.motions {
            Some(m) => History::with_motions(&self.params, m.clone(), end),
            None => History::with_max_duration(&self.params, end),
        }
        .map_err(|e| E::from(e.to_string()))?;
        let mut tracks = Trails::new(&history, 0);
        let window = if self.trails { end + 1.0 } else { 0.0 };
        let mut shown = Vec::new();
        for (k, &t) in times.iter().enumerate() {
            history.extend_to(t, usize::MAX);
            if let Some(why) = history.failure() {
                return Err(E::from(why.to_string()));
            }
            tracks.sync(&history, &[], &history.snapshot(t), window);
            shown = tracks.shown(self.models);
            frame(k, &shown)?;
        }
        Ok(shown)
    }

    /// The camera the view gives at time `t` (s) for these paths.
    pub fn rig(&self, t: f64, paths: &[PayloadTrail]) -> CameraRig {
        scene::default_rig(
            self.view,
            &self.params,
            t,
            paths,
            self.size,
            self.exaggeration,
        )
    }

    /// Draws the scene at time `t` (s) with `paths`, seen through `rig`.
    pub fn draw(
        &self,
        canvas: &mut Canvas,
        rig: CameraRig,
        t: f64,
        paths: &[PayloadTrail],
    ) -> Result<RgbaImage, String> {
        let (absolute, relative) = self.paths.in_view(self.view);
        let options = SceneOptions {
            rig,
            size: self.size,
            absolute_paths: self.trails && absolute,
            relative_paths: self.trails && relative,
            exaggeration: self.exaggeration,
            labels: true,
            zone: None,
            crane: self.crane,
            payload_size: self.payload_size,
            annotate: self.annotate,
        };
        let scene = scene::build_scene(&self.params, t, paths, &options);
        canvas.renderer.render_to_image(
            &canvas.ctx.device,
            &canvas.ctx.queue,
            &canvas.target,
            &scene,
        )
    }

    /// The picture at time `t` (s) on `canvas`: the run recorded to `t`,
    /// its camera framed for the whole path, drawn.
    pub fn still(&self, canvas: &mut Canvas, t: f64) -> Result<RgbaImage, String> {
        let paths = self.record::<String>(&[t], |_, _| Ok(()))?;
        let rig = self.rig(t, &paths);
        self.draw(canvas, rig, t, &paths)
    }
}
