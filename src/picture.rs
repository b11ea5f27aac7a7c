//! Pictures of a run, off-screen: the run recorded as the app records it
//! (its [`History`] and [`Trails`]), its scene built, drawn by the headless
//! renderer. The command line's `render` and the Python package's
//! `render` are front ends over this.

use crate::choices::{CraneModel, Paths, View, EXAGGERATION};
use crate::format;
use crate::physics::{Models, Motions, Params};
use crate::render::{GpuContext, HeadlessTarget, Renderer, RgbaImage, TARGET_FORMAT};
use crate::scene::{self, CameraRig, PayloadTrail, SceneOptions, Trails};
use crate::settings::PNG_SIDE_RANGE;
use crate::sim::history::History;

/// Checks a picture's size (px), the sway's exaggeration and the time
/// shown (s); the sentence names the flag and its range.
pub fn check(size: [u32; 2], exaggeration: f64, time: f64) -> Result<(), String> {
    let in_range = |name: &str, v: f64, unit: &str, min: f64, max: f64| {
        if v.is_finite() && (min..=max).contains(&v) {
            Ok(())
        } else {
            Err(format::out_of_range(name, v, unit, min, max))
        }
    };
    let sides = PNG_SIDE_RANGE;
    for (name, v) in [("--width", size[0]), ("--height", size[1])] {
        in_range(
            name,
            f64::from(v),
            "px",
            f64::from(*sides.start()),
            f64::from(*sides.end()),
        )?;
    }
    in_range(
        "--exaggerate",
        exaggeration,
        "",
        EXAGGERATION.min,
        EXAGGERATION.max,
    )?;
    in_range("--time", time, "s", 0.0, MAX_TIME)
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
