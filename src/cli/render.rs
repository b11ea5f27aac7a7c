//! `slewsway render`: the 3D scene off-screen, to a PNG or a numbered frame sequence.
//!
//! Exit codes: 0 done; 2 bad input (as the other subcommands); 3 no graphics
//! adapter (the message says what to install); 1 the image could not be written.
//!
//! The adapter is chosen by wgpu, which honours its environment variables:
//! `WGPU_BACKEND=vulkan` (or `gl`, `metal`, `dx12`) restricts the backends,
//! `WGPU_ADAPTER_NAME` picks an adapter by name. `WGPU_BACKEND=vulkan
//! VK_ICD_FILENAMES=/nonexistent` simulates a machine without a driver.

use super::{CliError, ModelArg, ScenarioArgs};
use crate::physics::{ModelKind, Params};
use crate::render::{GpuContext, GpuError, HeadlessTarget, Renderer, RgbaImage, TARGET_FORMAT};
use crate::scene::{self, CameraRig, PayloadTrack, SceneOptions, View};
use crate::sim::{self, Simulation, TimeGrid};
use clap::{Args, ValueEnum};
use std::path::{Path, PathBuf};

/// Exit code when no graphics adapter can be had.
pub const EXIT_NO_GPU: i32 = 3;

/// Step of the recorded paths, s.
pub const TRAIL_DT: f64 = 0.01;
/// Longest simulated time a picture may show, s (a million path points per model).
pub const MAX_TIME: f64 = 10_000.0;
/// Image sides allowed, px (the device may allow less).
pub const MIN_SIDE: u32 = 16;
pub const MAX_SIDE: u32 = 8192;
/// Most frames in one sequence.
pub const MAX_FRAMES: u32 = 100_000;
/// Largest sway exaggeration.
pub const MAX_EXAGGERATION: f64 = 1000.0;

/// Which models to draw.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum RenderModelArg {
    /// The paper's analytic solution (eqs 18–23).
    Linear,
    /// The exact spherical pendulum (eqs 12–13).
    Nonlinear,
    /// Both, overlaid, each in its own colour.
    Both,
}

impl RenderModelArg {
    fn kinds(self) -> Vec<ModelKind> {
        match self {
            RenderModelArg::Linear => vec![ModelArg::Linear.into()],
            RenderModelArg::Nonlinear => vec![ModelArg::Nonlinear.into()],
            RenderModelArg::Both => vec![ModelKind::Nonlinear, ModelKind::Linear],
        }
    }
}

/// Cameras on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ViewArg {
    /// Orbit camera fixed to the earth, around the slewing axis.
    Inertial,
    /// The camera turns with the boom (the paper's Fig. 3).
    Boom,
    /// Orthographic, from above (Figs 3 and 5).
    Top,
}

impl From<ViewArg> for View {
    fn from(v: ViewArg) -> Self {
        match v {
            ViewArg::Inertial => View::Inertial,
            ViewArg::Boom => View::Boom,
            ViewArg::Top => View::Top,
        }
    }
}

/// On or off.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum OnOff {
    On,
    Off,
}

/// `slewsway render`.
#[derive(Debug, Args)]
#[command(
    allow_negative_numbers = true,
    after_help = "Needs a graphics adapter; without a GPU, Mesa's software Vulkan driver works \
(Debian/Ubuntu: apt-get install mesa-vulkan-drivers). WGPU_BACKEND=vulkan|gl|metal|dx12 picks the backend."
)]
pub struct RenderArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Which model moves the payload; `both` overlays the two.
    #[arg(long, value_enum, default_value = "nonlinear")]
    pub model: RenderModelArg,
    /// Simulated time shown, s; with --frames, the time of the first frame (default 0).
    #[arg(long, value_name = "S", required_unless_present = "frames")]
    pub time: Option<f64>,
    /// Camera.
    #[arg(long, value_enum, default_value = "inertial")]
    pub view: ViewArg,
    /// Image width, px.
    #[arg(long, default_value_t = 1280, value_name = "PX")]
    pub width: u32,
    /// Image height, px.
    #[arg(long, default_value_t = 720, value_name = "PX")]
    pub height: u32,
    /// Draw the payload's absolute and relative paths up to the time shown.
    #[arg(long, value_enum, default_value = "on")]
    pub trails: OnOff,
    /// Draw the sway (the payload's horizontal offset from below the boom tip) this many
    /// times larger; drawing only, and said on the image.
    #[arg(long, default_value_t = 1.0, value_name = "X")]
    pub exaggerate: f64,
    /// Write this many frames, --fps apart, into the directory --out (frame_0000.png, …).
    #[arg(long, value_name = "N")]
    pub frames: Option<u32>,
    /// Frames per simulated second of a sequence.
    #[arg(long, default_value_t = 30.0, value_name = "F", requires = "frames")]
    pub fps: f64,
    /// No anti-aliasing: the same bytes on every run on the same driver (for tests).
    #[arg(long)]
    pub deterministic: bool,
    /// The PNG file to write; with --frames, the directory for the sequence.
    #[arg(long, value_name = "PATH")]
    pub out: PathBuf,
}

/// The checked request.
struct Job {
    params: Params,
    kinds: Vec<ModelKind>,
    /// Times of the frames, s.
    frames: Vec<f64>,
    view: View,
    size: [u32; 2],
    trails: bool,
    exaggeration: f64,
    sequence: bool,
}

fn check(a: &RenderArgs) -> Result<Job, CliError> {
    let (params, _) = a.scenario.params()?;
    for (name, v) in [("--width", a.width), ("--height", a.height)] {
        if !(MIN_SIDE..=MAX_SIDE).contains(&v) {
            return Err(CliError::input(format!(
                "{name} = {v} px is out of range: it must be between {MIN_SIDE} and {MAX_SIDE}"
            )));
        }
    }
    if !(a.exaggerate.is_finite() && (1.0..=MAX_EXAGGERATION).contains(&a.exaggerate)) {
        return Err(CliError::input(format!(
            "--exaggerate = {} is out of range: it must be between 1 (true size) and {MAX_EXAGGERATION}",
            a.exaggerate
        )));
    }
    let start = a.time.unwrap_or(0.0);
    if !(start.is_finite() && (0.0..=MAX_TIME).contains(&start)) {
        return Err(CliError::input(format!(
            "--time = {start} s is out of range: it must be between 0 and {MAX_TIME} s"
        )));
    }
    let frames = match a.frames {
        None => vec![start],
        Some(n) => {
            if !(1..=MAX_FRAMES).contains(&n) {
                return Err(CliError::input(format!(
                    "--frames = {n} is out of range: it must be between 1 and {MAX_FRAMES}"
                )));
            }
            if !(a.fps.is_finite() && a.fps > 0.0 && a.fps <= 1000.0) {
                return Err(CliError::input(format!(
                    "--fps = {} is out of range: it must be above 0 and at most 1000",
                    a.fps
                )));
            }
            let end = start + f64::from(n - 1) / a.fps;
            if end > MAX_TIME {
                return Err(CliError::input(format!(
                    "the sequence ends at t = {end} s, past the {MAX_TIME} s allowed; use fewer frames, a higher --fps or an earlier --time"
                )));
            }
            (0..n).map(|k| start + f64::from(k) / a.fps).collect()
        }
    };
    let kinds = a.model.kinds();
    // Say now, before any work, if a model does not apply (the linear one needs ω < k).
    for &k in &kinds {
        Simulation::new(k, &params).map_err(CliError::input)?;
    }
    Ok(Job {
        params,
        kinds,
        frames,
        view: a.view.into(),
        size: [a.width, a.height],
        trails: a.trails == OnOff::On,
        exaggeration: a.exaggerate,
        sequence: a.frames.is_some(),
    })
}

/// Checks that the output can be written before any rendering.
fn prepare_output(out: &Path, sequence: bool) -> Result<(), CliError> {
    if sequence {
        if out.exists() && !out.is_dir() {
            return Err(CliError::input(format!(
                "--out {} is a file; with --frames it must be a directory",
                out.display()
            )));
        }
        std::fs::create_dir_all(out).map_err(|e| {
            CliError::input(format!(
                "cannot create the directory {}: {e}",
                out.display()
            ))
        })?;
    } else {
        if out.is_dir() {
            return Err(CliError::input(format!(
                "--out {} is a directory; give a file name such as {}",
                out.display(),
                out.join("frame.png").display()
            )));
        }
        if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
            if !dir.is_dir() {
                return Err(CliError::input(format!(
                    "cannot write {}: the directory {} does not exist",
                    out.display(),
                    dir.display()
                )));
            }
        }
    }
    Ok(())
}

/// Simulates each model over the path grid (step [`TRAIL_DT`]) up to the last
/// frame, calling `frame(k, tracks)` when the tracks have reached frame k's time.
fn simulate(
    job: &Job,
    mut frame: impl FnMut(usize, &[PayloadTrack]) -> Result<(), CliError>,
) -> Result<Vec<PayloadTrack>, CliError> {
    let end = job.frames.last().copied().unwrap_or(0.0);
    let grid = TimeGrid::new(end, TRAIL_DT).map_err(CliError::input)?;
    let mut sims = Vec::new();
    let mut tracks = Vec::new();
    for (i, &k) in job.kinds.iter().enumerate() {
        sims.push(Simulation::new(k, &job.params).map_err(CliError::input)?);
        tracks.push(PayloadTrack::for_model(i as u32, k, &job.params));
    }
    let mut grid_times = grid.times().peekable();
    for (k, &t_frame) in job.frames.iter().enumerate() {
        // Grid points before the frame, then the frame's own time.
        let mut times: Vec<f64> = Vec::new();
        while let Some(&g) = grid_times.peek() {
            if g < t_frame - 1e-9 {
                times.push(g);
                grid_times.next();
            } else {
                if (g - t_frame).abs() <= 1e-9 {
                    grid_times.next();
                }
                break;
            }
        }
        let last = tracks
            .first()
            .and_then(|t| t.latest())
            .map_or(f64::NEG_INFINITY, |s| s.t);
        if t_frame > last {
            times.push(t_frame);
        }
        for t in times {
            for (sim, track) in sims.iter_mut().zip(tracks.iter_mut()) {
                let s = sim
                    .sample_at(t)
                    .map_err(|e| CliError::input(sim::SimError::Integration(e)))?;
                // A non-finite sample is dropped by the track: it is never drawn.
                track.push(&s);
            }
        }
        frame(k, &tracks)?;
    }
    Ok(tracks)
}

fn render_frame(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    target: &HeadlessTarget,
    job: &Job,
    rig: CameraRig,
    t: f64,
    tracks: &[PayloadTrack],
) -> Result<RgbaImage, CliError> {
    let options = SceneOptions {
        rig,
        size: job.size,
        absolute_paths: job.trails,
        relative_paths: job.trails,
        exaggeration: job.exaggeration,
        labels: true,
    };
    let scene = scene::build_scene(&job.params, t, tracks, &options);
    renderer
        .render_to_image(ctx, target, &scene)
        .map_err(|message| CliError { code: 1, message })
}

fn save(image: &RgbaImage, path: &Path) -> Result<(), CliError> {
    image
        .save_png(path)
        .map_err(|message| CliError { code: 1, message })
}

/// Runs `slewsway render`.
pub fn render(a: &RenderArgs) -> Result<(), CliError> {
    let job = check(a)?;
    prepare_output(&a.out, job.sequence)?;
    let ctx = GpuContext::headless().map_err(|e: GpuError| CliError {
        code: EXIT_NO_GPU,
        message: e.to_string(),
    })?;
    let max = ctx.max_image_side();
    if job.size[0] > max || job.size[1] > max {
        return Err(CliError::input(format!(
            "{}×{} px is larger than this graphics adapter allows ({max} px a side)",
            job.size[0], job.size[1]
        )));
    }
    let samples = if a.deterministic {
        1
    } else {
        ctx.msaa_sample_count(TARGET_FORMAT)
    };
    let mut renderer = Renderer::new(&ctx.device, TARGET_FORMAT, samples);
    let target = HeadlessTarget::new(&ctx.device, job.size);
    let last = job.frames.len() - 1;

    if !job.sequence {
        let tracks = simulate(&job, |_, _| Ok(()))?;
        let t = job.frames[last];
        let rig = scene::default_rig(
            job.view,
            &job.params,
            t,
            &tracks,
            job.size,
            job.exaggeration,
        );
        let image = render_frame(&ctx, &mut renderer, &target, &job, rig, t, &tracks)?;
        return save(&image, &a.out);
    }

    // A sequence keeps one camera, framed for the whole run: simulate once to
    // find it, then again, rendering as the paths grow.
    let full = simulate(&job, |_, _| Ok(()))?;
    let rig = scene::default_rig(
        job.view,
        &job.params,
        job.frames[last],
        &full,
        job.size,
        job.exaggeration,
    );
    drop(full);
    let digits = (last.max(1).ilog10() + 1).max(4) as usize;
    let bar = indicatif::ProgressBar::new(job.frames.len() as u64);
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "{bar:40.cyan/blue} {pos}/{len} frames, {elapsed} elapsed, {eta} left",
    ) {
        bar.set_style(style);
    }
    simulate(&job, |k, tracks| {
        let image = render_frame(
            &ctx,
            &mut renderer,
            &target,
            &job,
            rig,
            job.frames[k],
            tracks,
        )?;
        save(&image, &a.out.join(format!("frame_{k:0digits$}.png")))?;
        bar.inc(1);
        Ok(())
    })?;
    bar.finish_and_clear();
    Ok(())
}
