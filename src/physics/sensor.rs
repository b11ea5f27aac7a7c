//! The sway sensor (PHYSICS.md, "sensors and feedback"): what a crane
//! measures of its load. It reads the hook's (without a hook block, the
//! payload's) horizontal offset from the tip in boom axes (x1 trailing, y1
//! radial), m, at t_j = j/f_s (each computed as j divided by the rate, never
//! accumulated), adds seeded white noise of standard deviation σ on each
//! axis, rounds to the resolution q, and delivers the reading τ later.
//!
//! The noise is Box–Muller on SplitMix64, with libm's logarithm and cosine:
//! one seed gives the same readings on every platform and in the browser.

use super::params::SensorSpec;

/// Readings past a sensor's memory are dropped once this many have
/// gathered (the rest stay in place, in one slice).
const FORGET_BATCH: usize = 64;

/// One reading: when it was taken (s) and what it says (x1, y1), m, with
/// where the tip was then along the slew and the boom (its slew angle φ and its
/// radius R: the crane knows its own axes exactly), rad and m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reading {
    pub t: f64,
    pub offset: [f64; 2],
    pub tip: [f64; 2],
}

/// The sensor of a run: its samples not yet delivered and those delivered
/// recently (the controllers' estimators look back over a window).
#[derive(Debug, Clone, PartialEq)]
pub struct Sensor {
    spec: SensorSpec,
    /// The next sample's index j (taken at j / f_s).
    next: u64,
    rng: u64,
    /// A second normal deviate Box–Muller made and not yet used.
    spare: Option<f64>,
    /// Taken, in time order (delivered once t ≥ t_j + τ); those older
    /// than `memory` are dropped in batches of [`FORGET_BATCH`].
    readings: Vec<Reading>,
    /// How far back delivered readings are kept, s.
    memory: f64,
}

impl Sensor {
    /// The sensor of `spec`, keeping delivered readings for `memory` seconds.
    pub fn new(spec: SensorSpec, memory: f64) -> Self {
        Sensor {
            spec,
            next: 0,
            // SplitMix64's state: the seed, mixed once so that seed 0 works.
            rng: (spec.seed as u64) ^ 0x5EED_5EED_5EED_5EED,
            spare: None,
            readings: Vec::new(),
            memory: memory + spec.latency,
        }
    }

    /// Its settings.
    pub fn spec(&self) -> &SensorSpec {
        &self.spec
    }

    /// When the next sample is taken, s (`None` for the ideal sensor, which
    /// is read at the control instants).
    pub fn next_sample(&self) -> Option<f64> {
        (self.spec.rate > 0.0).then(|| self.next as f64 / self.spec.rate)
    }

    /// Takes the sample due at `t` (the time [`Sensor::next_sample`] gave)
    /// of the true offset `offset`: noise, then the resolution.
    pub fn take(&mut self, t: f64, offset: [f64; 2], tip: [f64; 2]) {
        let mut out = offset;
        for v in &mut out {
            if self.spec.noise > 0.0 {
                *v += self.spec.noise * self.normal();
            }
            *v = self.quantise(*v);
        }
        self.readings.push(Reading {
            t,
            offset: out,
            tip,
        });
        self.next += 1;
        // Forget what no estimator looks at any more (the last three
        // stay), a batch at a time.
        let old = self
            .readings
            .partition_point(|r| r.t < t - self.memory - 1.0)
            .min(self.readings.len().saturating_sub(3));
        if old >= FORGET_BATCH {
            self.readings.drain(..old);
        }
    }

    /// The ideal sensor's reading of `offset` at `t`: exact, or with the
    /// noise and resolution set (a sensor with no rate of its own is read
    /// at each control instant, without delay).
    pub fn read_now(&mut self, t: f64, offset: [f64; 2], tip: [f64; 2]) -> Reading {
        self.take(t, offset, tip);
        *self.readings.last().expect("just taken")
    }

    /// `v` rounded to the resolution (half away from zero).
    pub fn quantise(&self, v: f64) -> f64 {
        let q = self.spec.resolution;
        if q > 0.0 {
            (v / q).round() * q
        } else {
            v
        }
    }

    /// The readings delivered by `t` (taken at or before t − τ), oldest first.
    pub fn delivered(&self, t: f64) -> &[Reading] {
        let latency = self.spec.latency;
        &self.readings[..self.readings.partition_point(|r| r.t + latency <= t)]
    }

    /// A standard normal deviate (Box–Muller).
    fn normal(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        // u1 in (0, 1], u2 in [0, 1): 53-bit uniforms.
        let u1 = ((self.next_u64() >> 11) as f64 + 1.0) / (1u64 << 53) as f64;
        let u2 = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        let radius = (-2.0 * libm::log(u1)).sqrt();
        let angle = std::f64::consts::TAU * u2;
        self.spare = Some(radius * libm::sin(angle));
        radius * libm::cos(angle)
    }

    /// SplitMix64.
    fn next_u64(&mut self) -> u64 {
        self.rng = self.rng.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.rng;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
}

/// The offset and its rate at `t` estimated from `readings` (oldest first)
/// over the last `window` seconds, with the tip now at `tip` (its slew
/// angle φ, rad, and radius R, m) moving at `tip_rate` (rad/s, m/s). The
/// body's own position along each axis, P_x = R φ − x1 (R the radius now)
/// and P_y = R + y1, moves smoothly
/// whatever the drives do (its acceleration follows from the cable's lean),
/// so it is what is fitted: a least-squares quadratic in time (a line with
/// two readings, the reading itself with one), extrapolated to `t` (over
/// the latency and the readings' age), and the offset is then taken from
/// the tip's exact position now. `None` without a reading.
pub fn estimate(
    readings: &[Reading],
    t: f64,
    window: f64,
    tip: [f64; 2],
    tip_rate: [f64; 2],
) -> Option<([f64; 2], [f64; 2])> {
    let last = readings.last()?;
    // Those from the window's start on: a suffix (oldest first).
    let used = &readings[readings.partition_point(|r| r.t < last.t - window)..];
    let degree = (used.len() - 1).min(2);
    // The arc along the slew at the radius now.
    let scale = [tip[1], 1.0];
    // Normal equations in τ = t_i − t (so the fit is evaluated at 0): the
    // matrix is both axes' (the quadratic's sums, of which the fit takes
    // the degree's), the right sides one an axis.
    let mut m = [[0.0; 3]; 3];
    let mut b = [[0.0; 3]; 2];
    for r in used {
        let tau = r.t - t;
        let powers = [1.0, tau, tau * tau];
        for (axis, b) in b.iter_mut().enumerate() {
            let y = body(axis, scale[axis] * r.tip[axis], r.offset[axis]);
            for (b, p) in b.iter_mut().zip(powers) {
                *b += p * y;
            }
        }
        for (row, p) in m.iter_mut().zip(powers) {
            for (x, q) in row.iter_mut().zip(powers) {
                *x += p * q;
            }
        }
    }
    let mut value = [0.0; 2];
    let mut rate = [0.0; 2];
    for axis in 0..2 {
        let c = solve(&mut m.clone(), &mut b[axis], degree + 1)?;
        // Back to the offset from the tip: x1 = R φ − P_x, y1 = P_y − R.
        let sign = if axis == 0 { -1.0 } else { 1.0 };
        value[axis] = sign * (c[0] - scale[axis] * tip[axis]);
        rate[axis] = sign * (c[1] - scale[axis] * tip_rate[axis]);
    }
    Some((value, rate))
}

/// The body's position along `axis` (0: the arc, 1: the radius) from the
/// tip's and the offset: R φ − x1, or R + y1.
fn body(axis: usize, tip: f64, offset: f64) -> f64 {
    if axis == 0 {
        tip - offset
    } else {
        tip + offset
    }
}

/// Solves the n × n system in place (Gaussian elimination, partial pivoting).
fn solve(m: &mut [[f64; 3]; 3], b: &mut [f64; 3], n: usize) -> Option<[f64; 3]> {
    for c in 0..n {
        let p = (c..n).max_by(|&i, &j| m[i][c].abs().total_cmp(&m[j][c].abs()))?;
        m.swap(c, p);
        b.swap(c, p);
        if m[c][c] == 0.0 {
            return None;
        }
        for i in c + 1..n {
            let f = m[i][c] / m[c][c];
            let pivot = m[c];
            for (x, p) in m[i].iter_mut().zip(pivot).take(n).skip(c) {
                *x -= f * p;
            }
            b[i] -= f * b[c];
        }
    }
    let mut x = [0.0; 3];
    for i in (0..n).rev() {
        let s: f64 = (i + 1..n).map(|j| m[i][j] * x[j]).sum();
        x[i] = (b[i] - s) / m[i][i];
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_quadratic_is_estimated_exactly() {
        let readings: Vec<Reading> = (0..10)
            .map(|i| {
                let t = 0.05 * f64::from(i);
                Reading {
                    t,
                    offset: [1.0 + 2.0 * t - 0.5 * t * t, -t * t],
                    tip: [0.0, 0.0],
                }
            })
            .collect();
        let (v, r) = estimate(&readings, 0.6, 1.0, [0.0; 2], [0.0; 2]).unwrap();
        assert!((v[0] - (1.0 + 1.2 - 0.18)).abs() < 1e-12);
        assert!((r[0] - (2.0 - 0.6)).abs() < 1e-11);
        assert!((r[1] + 1.2).abs() < 1e-11);
    }
}
