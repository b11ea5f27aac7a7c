//! Animations from rendered frames (`slewsway render --frames N --out FILE`,
//! the app's "Export animation"): an animated GIF (looping, one palette for
//! the whole animation), or MP4/WebM through `ffmpeg` when it is installed
//! (the frames piped to it as raw RGBA).

use super::RgbaImage;
use std::io::Write;
use std::path::Path;
use std::process::{Child, ChildStdin, Command, Stdio};

/// Why an animation could not be written.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct VideoError {
    /// A tool the format needs (ffmpeg) is not installed.
    pub missing_tool: bool,
    /// One sentence.
    pub message: String,
}

impl std::fmt::Display for VideoError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

fn failed(message: String) -> VideoError {
    VideoError {
        missing_tool: false,
        message,
    }
}

/// What `--out` asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VideoKind {
    Gif,
    Mp4,
    Webm,
}

impl VideoKind {
    /// The kind `path`'s extension names, if it names a video.
    pub fn of(path: &Path) -> Option<Self> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "gif" => Some(VideoKind::Gif),
            "mp4" => Some(VideoKind::Mp4),
            "webm" => Some(VideoKind::Webm),
            _ => None,
        }
    }
}

/// An animation being written, frame after frame.
pub enum VideoWriter {
    Gif(GifWriter<std::io::BufWriter<std::fs::File>>),
    Ffmpeg { child: Child, stdin: ChildStdin },
}

impl VideoWriter {
    /// Opens `path` for `size` px frames at `fps` (a GIF's palette from
    /// `sample`); for MP4 and WebM, checks first that `ffmpeg` runs (exit 3
    /// with the package to install if not).
    pub fn create(
        kind: VideoKind,
        path: &Path,
        size: [u32; 2],
        fps: f64,
        sample: &RgbaImage,
    ) -> Result<Self, VideoError> {
        match kind {
            VideoKind::Gif => {
                let cannot = |e: &dyn std::fmt::Display| {
                    failed(format!("cannot write {}: {e}", path.display()))
                };
                let file = std::fs::File::create(path).map_err(|e| cannot(&e))?;
                let gif = GifWriter::new(std::io::BufWriter::new(file), size, fps, sample)
                    .map_err(|e| cannot(&e))?;
                Ok(VideoWriter::Gif(gif))
            }
            VideoKind::Mp4 | VideoKind::Webm => {
                let missing = || {
                    VideoError {
                    missing_tool: true,
                    message: format!(
                        "writing {} needs ffmpeg, which is not installed (Debian/Ubuntu: apt-get install ffmpeg); \
                         or write an animated .gif, which needs nothing",
                        path.display()
                    ),
                }
                };
                let probe = Command::new("ffmpeg")
                    .arg("-version")
                    .stdout(Stdio::null())
                    .stderr(Stdio::null())
                    .status();
                if !probe.is_ok_and(|s| s.success()) {
                    return Err(missing());
                }
                let codec: &[&str] = match kind {
                    VideoKind::Webm => &["-c:v", "libvpx-vp9", "-b:v", "0", "-crf", "32"],
                    _ => &["-c:v", "libx264", "-pix_fmt", "yuv420p", "-crf", "20"],
                };
                let mut child = Command::new("ffmpeg")
                    .args([
                        "-y",
                        "-loglevel",
                        "error",
                        "-f",
                        "rawvideo",
                        "-pix_fmt",
                        "rgba",
                    ])
                    .args(["-s", &format!("{}x{}", size[0], size[1])])
                    .args(["-r", &format!("{fps}"), "-i", "-"])
                    // Even sides for yuv420p.
                    .args(["-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2"])
                    .args(codec)
                    .arg(path)
                    .stdin(Stdio::piped())
                    .spawn()
                    .map_err(|_| missing())?;
                let stdin = child.stdin.take().ok_or_else(missing)?;
                Ok(VideoWriter::Ffmpeg { child, stdin })
            }
        }
    }

    /// Appends one frame.
    pub fn push(&mut self, image: &RgbaImage) -> Result<(), VideoError> {
        match self {
            VideoWriter::Gif(g) => g.push(image),
            VideoWriter::Ffmpeg { stdin, .. } => stdin
                .write_all(&image.rgba)
                .map_err(|e| failed(format!("ffmpeg stopped reading the frames: {e}"))),
        }
    }

    /// Finishes the file.
    pub fn finish(self) -> Result<(), VideoError> {
        match self {
            VideoWriter::Gif(g) => g.finish().map(|_| ()),
            VideoWriter::Ffmpeg { mut child, stdin } => {
                drop(stdin);
                let status = child
                    .wait()
                    .map_err(|e| failed(format!("ffmpeg did not finish: {e}")))?;
                if status.success() {
                    Ok(())
                } else {
                    Err(failed(format!(
                        "ffmpeg failed ({status}); its message is above"
                    )))
                }
            }
        }
    }
}

/// An animated GIF, looping. Its one global palette (256 colours) is
/// quantised (NeuQuant) from a frame that holds what the animation shows
/// (the last one, with the whole paths drawn), so colours do not flicker
/// between frames; each pixel takes the nearest palette colour, looked up
/// through a cache of 15-bit colours.
pub struct GifWriter<W: Write> {
    encoder: gif::Encoder<W>,
    size: [u16; 2],
    /// Hundredths of a second a frame, and the rounding carried to the next
    /// frame so that the animation keeps its frame rate on average.
    delay: f64,
    carried: f64,
    palette: Vec<[u8; 3]>,
    /// 15-bit colour → palette index + 1 (0: not looked up yet).
    cache: Vec<u16>,
    /// The last frame's palette indices, whole image.
    previous: Vec<u8>,
}

impl<W: Write> GifWriter<W> {
    /// A GIF written to `out` (a file, or memory for a download) of `size`
    /// px frames at `fps`, its palette from `sample`.
    pub fn new(out: W, size: [u32; 2], fps: f64, sample: &RgbaImage) -> Result<Self, VideoError> {
        let side = |v: u32| {
            u16::try_from(v)
                .map_err(|_| failed(format!("a GIF is at most 65535 px a side, not {v} px")))
        };
        let size = [side(size[0])?, side(size[1])?];
        let quant = color_quant::NeuQuant::new(10, 256, &sample.rgba);
        let map = quant.color_map_rgb();
        let palette: Vec<[u8; 3]> = map.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
        let cannot = |e: &dyn std::fmt::Display| failed(format!("cannot write the GIF: {e}"));
        let mut encoder = gif::Encoder::new(out, size[0], size[1], &map).map_err(|e| cannot(&e))?;
        encoder
            .set_repeat(gif::Repeat::Infinite)
            .map_err(|e| cannot(&e))?;
        Ok(GifWriter {
            encoder,
            size,
            delay: 100.0 / fps,
            carried: 0.0,
            palette,
            cache: vec![0; 1 << 15],
            previous: Vec::new(),
        })
    }

    /// The palette index nearest to `rgb`.
    fn index_of(&mut self, rgb: [u8; 3]) -> u8 {
        let key = (usize::from(rgb[0] >> 3) << 10)
            | (usize::from(rgb[1] >> 3) << 5)
            | usize::from(rgb[2] >> 3);
        if self.cache[key] == 0 {
            let d = |p: &[u8; 3]| -> u32 {
                (0..3)
                    .map(|i| {
                        let e = i32::from(p[i]) - i32::from(rgb[i]);
                        (e * e) as u32
                    })
                    .sum()
            };
            let best = (0..self.palette.len())
                .min_by_key(|&i| d(&self.palette[i]))
                .unwrap_or(0);
            self.cache[key] = best as u16 + 1;
        }
        (self.cache[key] - 1) as u8
    }

    /// Appends `image`: after the first frame, only the rectangle where it
    /// differs from the previous one (drawn over it), which keeps the file
    /// small where little moves.
    pub fn push(&mut self, image: &RgbaImage) -> Result<(), VideoError> {
        let indices: Vec<u8> = image
            .rgba
            .chunks_exact(4)
            .map(|px| self.index_of([px[0], px[1], px[2]]))
            .collect();
        let (w, h) = (usize::from(self.size[0]), usize::from(self.size[1]));
        // The changed rectangle [x0, x1) × [y0, y1) (the whole first frame).
        let (mut x0, mut y0, mut x1, mut y1) = (w, h, 0, 0);
        if self.previous.len() == indices.len() {
            for y in 0..h {
                let row = y * w..(y + 1) * w;
                let (a, b) = (&indices[row.clone()], &self.previous[row]);
                if let Some(first) = a.iter().zip(b).position(|(p, q)| p != q) {
                    let last = w - a
                        .iter()
                        .rev()
                        .zip(b.iter().rev())
                        .position(|(p, q)| p != q)
                        .unwrap_or(0);
                    x0 = x0.min(first);
                    x1 = x1.max(last);
                    y0 = y0.min(y);
                    y1 = y + 1;
                }
            }
            if x1 <= x0 {
                // Nothing changed: one pixel, the same as before.
                (x0, y0, x1, y1) = (0, 0, 1, 1);
            }
        } else {
            (x0, y0, x1, y1) = (0, 0, w, h);
        }
        let crop: Vec<u8> = (y0..y1)
            .flat_map(|y| indices[y * w + x0..y * w + x1].iter().copied())
            .collect();
        let wanted = self.delay + self.carried;
        let delay = wanted.round().clamp(1.0, 65535.0);
        self.carried = wanted - delay;
        let mut frame =
            gif::Frame::from_indexed_pixels((x1 - x0) as u16, (y1 - y0) as u16, crop, None);
        frame.left = x0 as u16;
        frame.top = y0 as u16;
        frame.delay = delay as u16;
        frame.dispose = gif::DisposalMethod::Keep;
        let result = self.encoder.write_frame(&frame);
        self.previous = indices;
        result.map_err(|e| failed(format!("cannot write the GIF: {e}")))
    }

    /// Ends the GIF; returns where it was written (the bytes, for memory).
    pub fn finish(self) -> Result<W, VideoError> {
        let cannot = |e: &dyn std::fmt::Display| failed(format!("cannot finish the GIF: {e}"));
        let mut w = self.encoder.into_inner().map_err(|e| cannot(&e))?;
        w.flush().map_err(|e| cannot(&e))?;
        Ok(w)
    }
}
