//! `slewsway render`: the 3D scene off-screen, to a PNG or a numbered frame sequence.
//!
//! Exit codes: 0 done; 2 bad input (as the other subcommands); 3 no graphics
//! adapter (the message says what to install); 1 the image could not be written.
//!
//! The adapter is chosen by wgpu, which honours its environment variables:
//! `WGPU_BACKEND=vulkan` (or `gl`, `metal`, `dx12`) restricts the backends,
//! `WGPU_ADAPTER_NAME` picks an adapter by name. `WGPU_BACKEND=vulkan
//! VK_ICD_FILENAMES=/nonexistent` simulates a machine without a driver.

use super::display::{DisplayFlags, FlagsOf};
use super::{CliError, ScenarioArgs};
use crate::format;
use crate::picture::{self, Canvas, CanvasError, Picture};
use crate::render::video::{VideoError, VideoKind, VideoWriter};
use crate::render::RgbaImage;
use crate::settings::Settings;
use clap::Args;
use std::path::{Path, PathBuf};

/// Exit code when no graphics adapter can be had.
pub const EXIT_NO_GPU: i32 = 3;

/// Most frames in one sequence.
pub const MAX_FRAMES: u32 = 100_000;

/// `render`'s display flags; without them it draws [`picture::defaults`].
pub struct Render;

impl FlagsOf for Render {
    const SUBCOMMAND: &'static str = "render";
    fn defaults() -> Option<Settings> {
        Some(picture::defaults())
    }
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
    /// The display flags (--model, --view, --crane, --exaggerate, --trails,
    /// --paths, --annotate, --width, --height, --fps), from the display table.
    #[command(flatten)]
    pub display: DisplayFlags<Render>,
    /// Simulated time shown, s; with --frames, the time of the first frame (default 0).
    #[arg(long, value_name = "S", required_unless_present = "frames")]
    pub time: Option<f64>,
    /// Write this many frames, --fps apart, into the directory --out (frame_0000.png, …).
    #[arg(long, value_name = "N")]
    pub frames: Option<u32>,
    /// No anti-aliasing: the same bytes on every run on the same driver (for tests).
    #[arg(long)]
    pub deterministic: bool,
    /// The PNG file to write; with --frames, the directory for the sequence,
    /// or an animation: FILE.gif (looping), FILE.mp4 or FILE.webm (through ffmpeg).
    #[arg(long, value_name = "PATH")]
    pub out: PathBuf,
}

/// The checked request.
struct Job {
    picture: Picture,
    /// Times of the frames, s.
    frames: Vec<f64>,
    sequence: bool,
    /// With --frames: an animation file instead of a directory of PNGs.
    video: Option<VideoKind>,
    fps: f64,
}

/// The checked request of `render`'s flags.
///
/// Long: every flag of `render` checked in order, each with its own sentence.
fn check(a: &RenderArgs) -> Result<Job, CliError> {
    let (params, motions) = a.scenario.run()?;
    let (scenario, source) = a.scenario.scenario()?;
    let in_range = |name: &str, v: f64, unit: &str, min: f64, max: f64| {
        if v.is_finite() && (min..=max).contains(&v) {
            Ok(())
        } else {
            Err(CliError::input(format::out_of_range(
                name, v, unit, min, max,
            )))
        }
    };
    // What the scenario shows, then the flags over it.
    let mut shown = picture::defaults();
    shown
        .show_scenario(&scenario)
        .map_err(|e| CliError::input(format!("{source}: {e}")))?;
    a.display.apply(&mut shown)?;
    if a.display.has("fps") && a.frames.is_none() {
        return Err(CliError::input(
            "--fps is the frame rate of a sequence: give its number of frames with --frames N",
        ));
    }
    let start = a.time.unwrap_or(0.0);
    let fps = shown.anim_fps;
    let frames = match a.frames {
        None => vec![start],
        Some(n) => {
            in_range("--frames", f64::from(n), "", 1.0, f64::from(MAX_FRAMES))?;
            let end = start + f64::from(n - 1) / fps;
            if end > picture::MAX_TIME {
                return Err(CliError::input(format!(
                    "the sequence ends at t = {} s, past the {} s allowed; use fewer frames, a higher --fps or an earlier --time",
                    format::short(end),
                    picture::MAX_TIME
                )));
            }
            (0..n).map(|k| start + f64::from(k) / fps).collect()
        }
    };
    if a.frames.is_none() && VideoKind::of(&a.out).is_some() {
        return Err(CliError::input(format!(
            "--out {} is an animation: give its number of frames with --frames N (and --fps F)",
            a.out.display()
        )));
    }
    let picture = Picture::new(params, motions, &shown);
    // Say now, before any work, if a model does not apply (the linear one needs ω < k).
    picture.check(start).map_err(CliError::input)?;
    Ok(Job {
        picture,
        frames,
        sequence: a.frames.is_some(),
        video: VideoKind::of(&a.out),
        fps,
    })
}

/// Checks that the output can be written before any rendering.
fn prepare_output(out: &Path, sequence: bool) -> Result<(), CliError> {
    if sequence && VideoKind::of(out).is_none() {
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

/// A video error as the CLI reports it: exit 3 for a missing tool (as for a
/// missing GPU), 1 for a file that could not be written.
fn video_error(e: VideoError) -> CliError {
    CliError {
        code: if e.missing_tool { EXIT_NO_GPU } else { 1 },
        message: e.message,
    }
}

fn save(image: &RgbaImage, path: &Path) -> Result<(), CliError> {
    image
        .save_png(path)
        .map_err(|message| CliError { code: 1, message })
}

/// Runs `slewsway render`.
///
/// Long: `render`'s steps in order (check, adapter, the runs recorded once,
/// each frame drawn and written as PNG, GIF or video), each commented.
pub fn render(a: &RenderArgs) -> Result<(), CliError> {
    let job = check(a)?;
    prepare_output(&a.out, job.sequence)?;
    let picture = &job.picture;
    let mut canvas = Canvas::new(picture.size, a.deterministic).map_err(|e| match e {
        CanvasError::NoAdapter(message) => CliError {
            code: EXIT_NO_GPU,
            message,
        },
        CanvasError::TooLarge(message) => CliError::input(message),
    })?;
    let last = job.frames.len() - 1;
    let drawn = |message| CliError { code: 1, message };

    if !job.sequence {
        let image = picture
            .still(&mut canvas, job.frames[last])
            .map_err(CliError::input)?;
        return save(&image, &a.out);
    }

    // A sequence keeps one camera, framed for the whole run: simulate once to
    // find it, then again, rendering as the paths grow.
    let full = picture.record::<CliError>(&job.frames, |_, _| Ok(()))?;
    let rig = picture.rig(job.frames[last], &full);
    let mut video = match job.video {
        Some(kind) => {
            // The palette from the last frame, which shows the whole paths.
            let sample = if kind == VideoKind::Gif {
                picture
                    .draw(&mut canvas, rig, job.frames[last], &full)
                    .map_err(drawn)?
            } else {
                RgbaImage {
                    width: 0,
                    height: 0,
                    rgba: Vec::new(),
                }
            };
            Some(
                VideoWriter::create(kind, &a.out, picture.size, job.fps, &sample)
                    .map_err(video_error)?,
            )
        }
        None => None,
    };
    drop(full);
    let digits = (last.max(1).ilog10() + 1).max(4) as usize;
    let bar = indicatif::ProgressBar::new(job.frames.len() as u64);
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "{bar:40.cyan/blue} {pos}/{len} frames, {elapsed} elapsed, {eta} left",
    ) {
        bar.set_style(style);
    }
    picture.record::<CliError>(&job.frames, |k, tracks| {
        let image = picture
            .draw(&mut canvas, rig, job.frames[k], tracks)
            .map_err(drawn)?;
        match &mut video {
            Some(v) => v.push(&image).map_err(video_error)?,
            None => save(&image, &a.out.join(format!("frame_{k:0digits$}.png")))?,
        }
        bar.inc(1);
        Ok(())
    })?;
    bar.finish_and_clear();
    match video {
        Some(v) => v.finish().map_err(video_error),
        None => Ok(()),
    }
}
