//! A frame-rate meter for the benchmark (`scripts/app-fps.sh`): counts the
//! frames drawn over a window of egui's clock, after a warm-up. On Linux it
//! also reads the CPU time the process used over the window (all threads,
//! lavapipe's included), so that the cost of a frame can be compared on a
//! machine busy with other work, where the wall-clock rate is noisy.

/// Seconds skipped before counting (start-up, shader compilation, first layouts).
pub const WARMUP: f64 = 2.0;

/// How often the benchmark's operator moves a lever, s of simulated time.
pub const SCRIPT_STEP: f64 = 0.25;
/// The deflections each lever goes through in turn.
const CYCLE: [f64; 4] = [1.0, 0.0, -1.0, 0.0];

/// The benchmark's operator at simulated time `t` (slew, hoist, trolley):
/// every [`SCRIPT_STEP`] one axis (slew, hoist, trolley in turn) moves to
/// the next deflection of a cycle, so that live input costs what it costs
/// while the app is measured.
pub fn scripted_input(t: f64) -> [f64; 3] {
    let k = (t / SCRIPT_STEP).floor().max(0.0) as u64;
    std::array::from_fn(|axis| {
        // The last step at or before k that moved this axis.
        let axis = axis as u64;
        match k.checked_sub((k + 3 - axis) % 3) {
            Some(j) if j >= 1 => CYCLE[((j / 3) % 4) as usize],
            _ => 0.0,
        }
    })
}

/// The same operator as a command track up to `until` s: the motion the
/// live benchmark drives, for the baseline that replays it.
pub fn scripted_track(until: f64) -> Vec<crate::physics::operator::Command> {
    use crate::physics::operator::{Axis, Command};
    let n = (until / SCRIPT_STEP).floor() as u64;
    (1..=n)
        .map(|k| {
            let mut c = Command {
                t: k as f64 * SCRIPT_STEP,
                ..Command::default()
            };
            c.set(Axis::ALL[(k % 3) as usize], CYCLE[((k / 3) % 4) as usize]);
            c
        })
        .collect()
}

/// The outcome of a measurement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FpsReport {
    /// Frames per wall-clock second.
    pub fps: f64,
    /// Frames per second of CPU time used by the process, when known.
    pub frames_per_cpu_second: Option<f64>,
}

impl std::fmt::Display for FpsReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:.1} fps", self.fps)?;
        if let Some(c) = self.frames_per_cpu_second {
            write!(f, ", {c:.1} frames per CPU-second")?;
        }
        Ok(())
    }
}

/// Counts frames; see [`FpsMeter::frame`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FpsMeter {
    window: f64,
    first: Option<f64>,
    counting_since: Option<(f64, Option<f64>)>,
    frames: u64,
    reported: bool,
}

impl FpsMeter {
    /// Measures over `window` seconds after [`WARMUP`].
    pub fn new(window: f64) -> Self {
        FpsMeter {
            window: if window.is_finite() && window > 0.0 {
                window
            } else {
                5.0
            },
            first: None,
            counting_since: None,
            frames: 0,
            reported: false,
        }
    }

    /// Call once per frame with egui's time (s); returns the measurement
    /// once, when the window is over.
    pub fn frame(&mut self, now: f64) -> Option<FpsReport> {
        let first = *self.first.get_or_insert(now);
        if now - first < WARMUP || self.reported {
            return None;
        }
        let (since, cpu_since) = *self.counting_since.get_or_insert((now, cpu_seconds()));
        let elapsed = now - since;
        if elapsed >= self.window {
            self.reported = true;
            let frames = self.frames as f64;
            let cpu = match (cpu_since, cpu_seconds()) {
                (Some(a), Some(b)) if b > a => Some(frames / (b - a)),
                _ => None,
            };
            return Some(FpsReport {
                fps: frames / elapsed,
                frames_per_cpu_second: cpu,
            });
        }
        self.frames += 1;
        None
    }
}

/// CPU time used by this process so far (user + system, all threads), s.
#[cfg(target_os = "linux")]
pub fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // The fields after the command name (which is in parentheses and may hold spaces).
    let rest = stat.rsplit_once(')')?.1;
    let fields: Vec<&str> = rest.split_whitespace().collect();
    // utime and stime are fields 14 and 15 of the whole line: 12 and 13 after the name.
    let ticks: f64 = fields.get(11)?.parse::<f64>().ok()? + fields.get(12)?.parse::<f64>().ok()?;
    // The kernel's USER_HZ is 100 on every Linux platform Rust targets.
    Some(ticks / 100.0)
}

/// CPU time used by this process: not measured off Linux.
#[cfg(not(target_os = "linux"))]
pub fn cpu_seconds() -> Option<f64> {
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::operator::{deflection, Axis};

    #[test]
    fn the_scripted_track_is_the_scripted_input() {
        let track = scripted_track(20.0);
        for i in 0..2000 {
            let t = f64::from(i) * 0.01;
            let upto = track.partition_point(|c| c.t <= t + 1e-12);
            let held = Axis::ALL.map(|a| deflection(&track[..upto], a));
            assert_eq!(held, scripted_input(t), "t = {t}");
        }
    }

    #[test]
    fn counts_after_the_warmup() {
        let mut m = FpsMeter::new(1.0);
        let mut out = None;
        for i in 0..400 {
            if let Some(f) = m.frame(f64::from(i) / 100.0) {
                out = Some(f);
            }
        }
        assert!((out.unwrap().fps - 100.0).abs() < 1e-9);
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn reads_the_cpu_time() {
        let a = cpu_seconds().unwrap();
        let mut x = 0u64;
        for i in 0..20_000_000u64 {
            x = x.wrapping_mul(31).wrapping_add(i);
        }
        std::hint::black_box(x);
        assert!(cpu_seconds().unwrap() >= a);
    }
}
