//! What the app writes and reads: the run so far as CSV (the columns of
//! `slewsway simulate`), scenario TOML files, and a PNG of the view (rendered
//! off-screen by the view's own renderer). File access is native only; on
//! the web these return a sentence saying so.

use crate::physics::{ModelKind, Params};
use crate::render::video::VideoKind;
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
        ModelKind::Exact => history.exact_samples(),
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
    let scene = viewport::scene_now(&mut vp.clone(), input, size, true);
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

/// The most frames one animation may have (8 minutes at 15 fps).
const MAX_ANIMATION_FRAMES: usize = 7200;

/// An animation being saved, one frame an app frame so that the window
/// stays live: the view at each time rendered off-screen by the view's
/// renderer and read back without blocking (in a browser the GPU hands a
/// frame back between frames), written as a looping GIF, or through ffmpeg
/// (.mp4, .webm; native). In the browser the GIF is offered as a download.
pub struct AnimationJob {
    path: String,
    kind: VideoKind,
    size: [u32; 2],
    fps: f64,
    times: Vec<f64>,
    /// Frames written so far.
    written: usize,
    /// The view drawn: its own camera and traces, so the live one is not disturbed.
    pub viewport: ViewportState,
    sink: Option<Sink>,
    pending: Option<gpu_bridge::PendingImage>,
}

/// Where the frames go.
enum Sink {
    File(crate::render::video::VideoWriter),
    /// The GIF's bytes, for a browser download.
    Memory(crate::render::video::GifWriter<Vec<u8>>),
}

/// Where a saving animation stands after a frame.
#[derive(Debug, Clone, PartialEq)]
pub enum JobStatus {
    /// Still saving: what to tell the user.
    Working(String),
    /// Done (what was written) or failed (why).
    Finished(Result<String, String>),
}

impl AnimationJob {
    /// An animation of the view from `start` to `end` s of simulated time at
    /// `fps`, `size` px a frame, to `path` (.gif; .mp4 or .webm through
    /// ffmpeg, natively; in the browser a GIF download named after it).
    pub fn new(
        path: &str,
        size: [u32; 2],
        (start, end): (f64, f64),
        fps: f64,
        viewport: ViewportState,
    ) -> Result<Self, String> {
        let path = path.trim().to_string();
        let kind = VideoKind::of(std::path::Path::new(&path))
            .ok_or_else(|| "give the animation a .gif, .mp4 or .webm file name".to_string())?;
        if cfg!(target_arch = "wasm32") && kind != VideoKind::Gif {
            return Err("in the browser an animation is a GIF: give a .gif file name".to_string());
        }
        let n = (((end - start) * fps).floor().max(0.0) as usize)
            .saturating_add(1)
            .min(MAX_ANIMATION_FRAMES);
        Ok(AnimationJob {
            path,
            kind,
            size,
            fps,
            times: (0..n).map(|k| start + k as f64 / fps).collect(),
            written: 0,
            viewport,
            sink: None,
            pending: None,
        })
    }

    /// Takes the frame the GPU has handed back, if it has, and starts the
    /// next; `scene_at` draws the view at a time and size (with the job's
    /// viewport).
    pub fn step(
        &mut self,
        rs: &egui_wgpu::RenderState,
        scene_at: impl FnOnce(&mut ViewportState, f64, [u32; 2]) -> crate::render::Scene,
    ) -> JobStatus {
        match self.advance(rs, scene_at) {
            Ok(false) => JobStatus::Working(format!(
                "Saving {}: frame {} of {}…",
                self.path,
                self.written,
                self.times.len()
            )),
            Ok(true) => JobStatus::Finished(self.finish()),
            Err(e) => JobStatus::Finished(Err(e)),
        }
    }

    /// True when every frame is written.
    fn advance(
        &mut self,
        rs: &egui_wgpu::RenderState,
        scene_at: impl FnOnce(&mut ViewportState, f64, [u32; 2]) -> crate::render::Scene,
    ) -> Result<bool, String> {
        if let Some(pending) = &mut self.pending {
            let Some(image) = pending.poll(rs) else {
                return Ok(false);
            };
            self.pending = None;
            let image = image?;
            match &mut self.sink {
                // The first frame drawn is the last one: its colours (the
                // whole paths drawn) make the GIF's palette.
                None => self.sink = Some(self.open(&image)?),
                Some(sink) => {
                    match sink {
                        Sink::File(w) => w.push(&image),
                        Sink::Memory(g) => g.push(&image),
                    }
                    .map_err(|e| e.to_string())?;
                    self.written += 1;
                }
            }
        }
        let t = match (&self.sink, self.times.get(self.written)) {
            (None, _) => *self.times.last().unwrap_or(&0.0),
            (Some(_), Some(&t)) => t,
            (Some(_), None) => return Ok(true),
        };
        let scene = scene_at(&mut self.viewport, t, self.size);
        self.pending = Some(gpu_bridge::start_image(rs, &scene, self.size)?);
        Ok(false)
    }

    fn open(&self, sample: &crate::render::RgbaImage) -> Result<Sink, String> {
        use crate::render::video::{GifWriter, VideoWriter};
        if cfg!(target_arch = "wasm32") {
            GifWriter::new(Vec::new(), self.size, self.fps, sample)
                .map(Sink::Memory)
                .map_err(|e| e.to_string())
        } else {
            let file = std::path::Path::new(&self.path);
            VideoWriter::create(self.kind, file, self.size, self.fps, sample)
                .map(Sink::File)
                .map_err(|e| e.to_string())
        }
    }

    fn finish(&mut self) -> Result<String, String> {
        let what = format!(
            "{} frames, {}×{} px, {} fps",
            self.written,
            self.size[0],
            self.size[1],
            crate::format::sig(self.fps, 3)
        );
        match self.sink.take() {
            Some(Sink::File(w)) => {
                w.finish().map_err(|e| e.to_string())?;
                Ok(format!("Wrote {} ({what}).", self.path))
            }
            Some(Sink::Memory(g)) => {
                let bytes = g.finish().map_err(|e| e.to_string())?;
                let name = std::path::Path::new(&self.path)
                    .file_name()
                    .and_then(|n| n.to_str())
                    .unwrap_or("slewsway.gif")
                    .to_string();
                download(&bytes, &name, "image/gif")?;
                Ok(format!(
                    "Offered {name} as a download ({what}, {} kB).",
                    bytes.len().div_ceil(1024)
                ))
            }
            None => Err("no frame was rendered".to_string()),
        }
    }
}

/// Offers `bytes` to the browser's user as the download `name`.
#[cfg(target_arch = "wasm32")]
fn download(bytes: &[u8], name: &str, mime: &str) -> Result<(), String> {
    use wasm_bindgen::JsCast;
    let js = |e: wasm_bindgen::JsValue| format!("the browser refused the download: {e:?}");
    let parts = js_sys::Array::of1(&js_sys::Uint8Array::from(bytes));
    let options = web_sys::BlobPropertyBag::new();
    options.set_type(mime);
    let blob =
        web_sys::Blob::new_with_u8_array_sequence_and_options(&parts, &options).map_err(js)?;
    let url = web_sys::Url::create_object_url_with_blob(&blob).map_err(js)?;
    let document = web_sys::window()
        .and_then(|w| w.document())
        .ok_or("no document to download from")?;
    let a: web_sys::HtmlAnchorElement = document
        .create_element("a")
        .map_err(js)?
        .dyn_into()
        .map_err(|_| "no anchor element".to_string())?;
    a.set_href(&url);
    a.set_download(name);
    a.click();
    web_sys::Url::revoke_object_url(&url).map_err(js)?;
    Ok(())
}

#[cfg(not(target_arch = "wasm32"))]
fn download(_bytes: &[u8], _name: &str, _mime: &str) -> Result<(), String> {
    Err("downloads are for the browser; natively the animation is written to its file".to_string())
}

/// The TOML text of a scenario of what `settings` show: the parameters,
/// their preset's name, the task, the crane model, the load's size and the
/// display settings that differ from the defaults (and an operator's
/// command track, for a run driven live).
pub fn scenario_text(
    settings: &crate::settings::Settings,
    commands: Option<&[crate::physics::operator::Command]>,
) -> String {
    let mut s = Scenario::from_params(&settings.params);
    s.operator = commands.map(<[_]>::to_vec);
    s.task = settings.task;
    s.name = settings.preset.clone();
    s.crane = (settings.crane != crate::choices::CraneModel::Auto).then_some(settings.crane);
    s.payload_size = settings.payload_size;
    s.display = settings.display_changes();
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
        let text = csv_text(&h, ModelKind::Exact, 0.03).unwrap();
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
        let settings = crate::settings::Settings {
            params: p,
            preset: Some("mine".to_string()),
            task: Some(task),
            crane: crate::choices::CraneModel::Tower,
            payload_size: Some([6.0, 2.4, 2.6]),
            view: crate::choices::View::Top,
            exaggeration: 12.5,
            trails: false,
            annotate: true,
            ..crate::settings::Settings::default()
        };
        write_file(path, scenario_text(&settings, None).as_bytes()).unwrap();
        let (s, back) = load_scenario(path).unwrap();
        assert_eq!(back, p);
        assert_eq!(s.name.as_deref(), Some("mine"));
        assert_eq!(s.task, Some(task));
        assert_eq!(s.crane, Some(crate::choices::CraneModel::Tower));
        assert_eq!(s.payload_size, Some([6.0, 2.4, 2.6]));
        // The display settings that differ from the defaults come back as shown.
        let mut shown = crate::settings::Settings::default();
        shown.show_scenario(&s).unwrap();
        assert_eq!(
            (shown.view, shown.exaggeration, shown.trails, shown.annotate),
            (crate::choices::View::Top, 12.5, false, true)
        );
        assert_eq!(shown.display_changes(), settings.display_changes());
        assert_eq!(shown.display_changes().len(), 4);
        assert!(load_scenario("/nonexistent/x.toml")
            .unwrap_err()
            .contains("cannot read"));
    }
}
