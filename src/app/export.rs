//! What the app writes and reads: the run so far as CSV (the columns of
//! `slewsway simulate`), scenario TOML files, and a PNG of the view (rendered
//! off-screen by the view's own renderer). File access is native only; on
//! the web these return a sentence saying so.

use crate::physics::{ModelKind, Params};
use crate::report::simulate_csv;
use crate::scenario::Scenario;
use crate::sim::history::History;
use crate::ui::gpu_bridge;
use crate::ui::viewport::{self, ViewportInput, ViewportState};

/// The CSV of one model's recorded samples up to time `until` (s); a run
/// longer than the history's full-rate window is recomputed from its start
/// (the same numbers, bit for bit).
pub fn csv_text(history: &History, model: ModelKind, until: f64) -> Result<String, String> {
    let replay;
    let history = if history.recorded_from() > 0.0 {
        replay = history.replayed()?;
        &replay
    } else {
        history
    };
    let samples = match model {
        ModelKind::Nonlinear => history.nonlinear_samples(),
        ModelKind::Linear => {
            if let Err(e) = history.linear_model() {
                return Err(format!("no linear CSV: {e}"));
            }
            history.linear_samples()
        }
    };
    let p = history.params();
    let shown = samples.partition_point(|s| s.t <= until + 1e-9);
    Ok(simulate_csv(&samples[..shown], p.mass * p.gravity))
}

/// Renders the current view at `settings.png_size` off-screen with the
/// view's renderer, the time, view and legend written on the image, and
/// saves it as PNG. The live view's state is not disturbed (a copy is drawn).
pub fn png(
    vp: &ViewportState,
    input: &ViewportInput<'_>,
    rs: &egui_wgpu::RenderState,
) -> Result<String, String> {
    let settings = &*input.settings;
    let size = settings.png_size;
    let path = settings.png_path.trim().to_string();
    if path.is_empty() {
        return Err("enter a file name first".to_string());
    }
    let scene = viewport::build_scene(&mut vp.clone(), input, size, true);
    let image = gpu_bridge::render_image(rs, &scene, size)?;
    #[cfg(not(target_arch = "wasm32"))]
    {
        image.save_png(std::path::Path::new(&path))?;
        Ok(format!("Wrote {path} ({}×{} px).", size[0], size[1]))
    }
    #[cfg(target_arch = "wasm32")]
    {
        let _ = image;
        Err("saving files is not available in the browser".to_string())
    }
}

/// Writes the animation `path` (.gif, .mp4, .webm) of `size` px frames at
/// `fps`, from `start` to `end` s of simulated time, each frame drawn by
/// `frame_at` (the view at that time); its palette from the last frame.
pub fn animation(
    path: &str,
    size: [u32; 2],
    (start, end): (f64, f64),
    fps: f64,
    mut frame_at: impl FnMut(f64) -> Result<crate::render::RgbaImage, String>,
) -> Result<String, String> {
    use crate::render::video::{VideoKind, VideoWriter};
    let path = path.trim();
    let file = std::path::Path::new(path);
    let kind = VideoKind::of(file)
        .ok_or_else(|| "give the animation a .gif, .mp4 or .webm file name".to_string())?;
    if cfg!(target_arch = "wasm32") {
        return Err("saving files is not available in the browser".to_string());
    }
    let n = (((end - start) * fps).floor() as usize)
        .saturating_add(1)
        .min(7200);
    let times: Vec<f64> = (0..n).map(|k| start + k as f64 / fps).collect();
    let last = frame_at(*times.last().unwrap_or(&end))?;
    let mut writer =
        VideoWriter::create(kind, file, size, fps, &last).map_err(|e| e.to_string())?;
    for &t in &times {
        writer.push(&frame_at(t)?).map_err(|e| e.to_string())?;
    }
    writer.finish().map_err(|e| e.to_string())?;
    Ok(format!(
        "Wrote {path} ({n} frames, {}×{} px, {} fps).",
        size[0],
        size[1],
        crate::format::sig(fps, 3)
    ))
}

/// The TOML text of a scenario with these parameters (and an operator's
/// command track, for a run driven live).
pub fn scenario_text(
    params: &Params,
    name: Option<&str>,
    commands: Option<&[crate::physics::operator::Command]>,
    task: Option<crate::physics::task::Task>,
) -> String {
    let mut s = Scenario::from_params(params);
    s.operator = commands.map(<[_]>::to_vec);
    s.task = task;
    s.name = name.map(str::to_string);
    s.to_toml()
}

/// Writes `text` to `path`; the message says what happened.
pub fn write_file(path: &str, text: &[u8]) -> Result<String, String> {
    let path = path.trim();
    if path.is_empty() {
        return Err("enter a file name first".to_string());
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        std::fs::write(path, text).map_err(|e| format!("cannot write {path}: {e}"))?;
        Ok(format!("Wrote {path} ({} bytes).", text.len()))
    }
    #[cfg(target_arch = "wasm32")]
    {
        let _ = text;
        Err("saving files is not available in the browser".to_string())
    }
}

/// Reads the scenario file at `path` into validated parameters.
pub fn load_scenario(path: &str) -> Result<(Scenario, Params), String> {
    let path = path.trim();
    if path.is_empty() {
        return Err("enter a file name first".to_string());
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        let s = Scenario::load(std::path::Path::new(path)).map_err(|e| e.to_string())?;
        let p = s.params(path).map_err(|e| e.to_string())?;
        Ok((s, p))
    }
    #[cfg(target_arch = "wasm32")]
    {
        Err("loading files is not available in the browser".to_string())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::SIMULATE_HEADER;

    #[test]
    fn csv_matches_simulate_columns() {
        let mut h = History::new(&Params::paper()).unwrap();
        h.extend_to(0.05, usize::MAX);
        let text = csv_text(&h, ModelKind::Nonlinear, 0.03).unwrap();
        let lines: Vec<_> = text.lines().collect();
        assert_eq!(lines[0], SIMULATE_HEADER);
        assert_eq!(lines.len(), 1 + 4);
        assert!(lines[1].contains(",0.492,"), "{}", lines[1]);
        assert_eq!(
            lines[1].split(',').count(),
            SIMULATE_HEADER.split(',').count()
        );
    }

    #[test]
    fn linear_csv_refused_for_start_stop() {
        let p = Params {
            motion: crate::physics::SlewMotion::STOP_AT_180,
            ..Params::paper()
        };
        let h = History::new(&p).unwrap();
        let e = csv_text(&h, ModelKind::Linear, 1.0).unwrap_err();
        assert!(e.contains("uniform slew"), "{e}");
    }

    #[test]
    fn scenario_round_trips() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("s.toml");
        let path = path.to_str().unwrap();
        let p = Params {
            length: 0.5,
            ..Params::paper()
        };
        let task = crate::physics::task::Task::for_crane(0.492, 0.5);
        write_file(
            path,
            scenario_text(&p, Some("mine"), None, Some(task)).as_bytes(),
        )
        .unwrap();
        let (s, back) = load_scenario(path).unwrap();
        assert_eq!(back, p);
        assert_eq!(s.name.as_deref(), Some("mine"));
        assert_eq!(s.task, Some(task));
        assert!(load_scenario("/nonexistent/x.toml")
            .unwrap_err()
            .contains("cannot read"));
    }
}
