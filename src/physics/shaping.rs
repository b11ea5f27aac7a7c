//! Input shaping of a start–stop slew (PHYSICS.md, "Input shaping"), the
//! residual sway it leaves (PHYSICS.md, "Residual sway"), and the exact
//! shaper for the slewing crane.
//!
//! A shaper is a few impulses A_i at t_i with Σ A_i = 1. The rate command
//! ω_c(t) of a trapezoidal move becomes Σ A_i ω_c(t − t_i)
//! ([`super::moves::Trapezoid::shaped`]), so the move still ends on its
//! target, later by the last impulse's time. Linear shapers are designed at
//! ω_n = √(g/l_design) and damping ratio ζ; with K = exp(−ζπ/√(1−ζ²)) and
//! T_d = 2π/(ω_n√(1−ζ²)):
//!
//! ```text
//! ZV    A = [1, K]/(1+K)                      t = [0, T_d/2]
//! ZVD   A = [1, 2K, K²]/(1+K)²                t = [0, T_d/2, T_d]
//! ZVDD  A = [1, 3K, 3K², K³]/(1+K)³           t = [0, T_d/2, T_d, 3T_d/2]
//! EI    A = [(1+v)/4, (1−v)K/2, (1+v)K²/4]/s  t = [0, T_d/2, T_d]   (V_tol = 5 %)
//! ```
//!
//! EI with ζ = 0 is PHYSICS.md's [0.2625, 0.475, 0.2625] (v = V_tol). For
//! ζ > 0 the damped EI here is the undamped one carried over by the same K
//! weighting that makes ZV and ZVD exact for a damped mode, with v chosen so
//! that V(ω_n) = V_tol exactly (v = V_tol (1+K)²/4 / (K² − V_tol (1−K)²/4));
//! Singhose's fitted polynomials approximate the optimum of the same
//! constraints, which we could not consult here, so damped EI can differ
//! from them in the third digit.
//!
//! The linear theory's residual vibration of a unit-impulse sequence on a
//! mode of frequency ω and damping ratio ζ (Singhose) is
//!
//! ```text
//! V(ω) = e^{−ζω t_n} √(C² + S²),  C = Σ A_i e^{ζω t_i} cos(ω_d t_i),  S = Σ A_i e^{ζω t_i} sin(ω_d t_i),
//! ```
//!
//! ω_d = ω√(1−ζ²) ([`Impulses::residual_vibration`]).
//!
//! # The exact shaper
//!
//! On a slewing crane the linear shapers are not exact: the centripetal
//! acceleration R φ̇² is quadratic in the command and the boom frame turns,
//! so the sway a shaper's impulses excite does not cancel exactly. The exact
//! shaper ([`exact`]) refines the impulses on the exact model itself.
//!
//! *What is refined*: starting from ZVD, the amplitudes A_2, A_3 (A_1 = 1 −
//! A_2 − A_3) and the times t_2, t_3 — four unknowns — so that the payload's
//! state relative to the tip is zero when the boom comes to rest: the boom
//! frame offsets x1, y1 and the velocities ẋ1/ω_n, ẏ1/ω_n (m), four
//! equations. At rest the tip is fixed, so a payload at rest below it stays
//! there: zero state means zero residual sway, at any window.
//!
//! *Why it converges*: for small slews the map is the linear theory's, where
//! ZVD is already a root; the nonlinear terms move the root by an amount of
//! the order of the centripetal share (Rφ̇²/g relative), so ZVD starts in the
//! root's basin and the Newton iteration (Jacobian by central differences on
//! the exact model, a step-halving line search on |F|, Levenberg–Marquardt
//! damping when the Jacobian is near singular) converges quadratically from
//! there. Times are kept increasing and the last no later than 1.5 T_d
//! (ZVDD's penalty).
//!
//! *What it costs*: each iteration runs the exact model over the slew 9 times
//! (F and 8 differences); 3 to 6 iterations, so a few tens of slews
//! (`cargo bench --bench shaping` gives the time and its ratio to one slew).

use super::machine::Motions;
use super::moves::MoveState;
use super::params::{Params, SlewMotion};
use super::{IntegrationError, NonlinearModel, ParamError};
use rayon::prelude::*;
use std::fmt;

/// Most impulses a shaper has.
pub const MAX_IMPULSES: usize = 8;

/// The residual-vibration tolerance of the EI shaper (5 %).
pub const EI_TOLERANCE: f64 = 0.05;

/// The default window of the residual sway, s (PHYSICS.md).
pub const RESIDUAL_WINDOW: f64 = 20.0;

/// A shaper's impulses: amplitudes A_i at times t_i (s, increasing, t_1 =
/// 0), Σ A_i = 1.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Impulses {
    len: usize,
    times: [f64; MAX_IMPULSES],
    amps: [f64; MAX_IMPULSES],
}

impl Default for Impulses {
    fn default() -> Self {
        Impulses::UNIT
    }
}

impl Impulses {
    /// One unit impulse at 0: no shaping.
    pub const UNIT: Impulses = Impulses {
        len: 1,
        times: [0.0; MAX_IMPULSES],
        amps: [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    };

    /// The impulses `amps` at `times` (as many of each, at most
    /// [`MAX_IMPULSES`]; extra ones are dropped).
    pub fn new(times: &[f64], amps: &[f64]) -> Self {
        let len = times.len().min(amps.len()).clamp(1, MAX_IMPULSES);
        let mut out = Impulses {
            len,
            times: [0.0; MAX_IMPULSES],
            amps: [0.0; MAX_IMPULSES],
        };
        out.times[..len].copy_from_slice(&times[..len]);
        out.amps[..len].copy_from_slice(&amps[..len]);
        out
    }

    /// How many impulses.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Never empty (a shaper has at least one impulse).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The times t_i, s.
    pub fn times(&self) -> &[f64] {
        &self.times[..self.len]
    }

    /// The amplitudes A_i.
    pub fn amps(&self) -> &[f64] {
        &self.amps[..self.len]
    }

    /// (t_i, A_i) in order.
    pub fn iter(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.times()
            .iter()
            .copied()
            .zip(self.amps().iter().copied())
    }

    /// True for the single unit impulse at 0.
    pub fn is_unit(&self) -> bool {
        self.len == 1 && self.times[0] == 0.0 && self.amps[0] == 1.0
    }

    /// The last impulse's time, s: how much later the shaped move ends.
    pub fn duration(&self) -> f64 {
        self.times[self.len - 1]
    }

    /// Σ |A_i| (1 when every amplitude is positive).
    pub fn abs_sum(&self) -> f64 {
        self.amps().iter().map(|a| a.abs()).sum()
    }

    /// `base` convolved with these impulses at time `t`: Σ A_i base(t − t_i)
    /// in value, rate and acceleration (`base` itself for the unit impulse).
    #[inline]
    pub fn convolve(&self, t: f64, base: impl Fn(f64) -> MoveState) -> MoveState {
        if self.is_unit() {
            return base(t);
        }
        let mut out = MoveState::default();
        for (ti, a) in self.iter() {
            let s = base(t - ti);
            out.value += a * s.value;
            out.rate += a * s.rate;
            out.accel += a * s.accel;
        }
        out
    }

    /// The linear theory's residual vibration V(ω, ζ) of these impulses on a
    /// mode of natural frequency `omega` (rad/s) and damping ratio `zeta`:
    /// the residual amplitude relative to a single unit impulse (module doc).
    pub fn residual_vibration(&self, omega: f64, zeta: f64) -> f64 {
        let wd = omega * (1.0 - zeta * zeta).sqrt();
        let (mut c, mut s) = (0.0, 0.0);
        for (t, a) in self.iter() {
            let e = (zeta * omega * t).exp();
            c += a * e * (wd * t).cos();
            s += a * e * (wd * t).sin();
        }
        (-zeta * omega * self.duration()).exp() * c.hypot(s)
    }
}

/// The input shapers (`none` is no shaper: `Option::None`).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize, clap::ValueEnum,
)]
#[serde(rename_all = "kebab-case")]
pub enum ShaperKind {
    /// Zero vibration: two impulses, half a period.
    Zv,
    /// Zero vibration and derivative: three impulses, one period.
    Zvd,
    /// Zero vibration and two derivatives: four impulses, 1.5 periods.
    Zvdd,
    /// Extra insensitive (5 % tolerance): three impulses, one period.
    Ei,
    /// ZVD refined on the exact model (module doc).
    Exact,
}

impl ShaperKind {
    /// Every shaper, in the order of the sidebar and the CLI's help.
    pub const ALL: [ShaperKind; 5] = [
        ShaperKind::Zv,
        ShaperKind::Zvd,
        ShaperKind::Zvdd,
        ShaperKind::Ei,
        ShaperKind::Exact,
    ];

    /// The name in flags, files, links and CSV.
    pub fn name(self) -> &'static str {
        match self {
            ShaperKind::Zv => "zv",
            ShaperKind::Zvd => "zvd",
            ShaperKind::Zvdd => "zvdd",
            ShaperKind::Ei => "ei",
            ShaperKind::Exact => "exact",
        }
    }

    /// The kind called `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }

    /// The sidebar's label.
    pub fn label(self) -> &'static str {
        match self {
            ShaperKind::Zv => "ZV",
            ShaperKind::Zvd => "ZVD",
            ShaperKind::Zvdd => "ZVDD",
            ShaperKind::Ei => "EI",
            ShaperKind::Exact => "exact",
        }
    }
}

/// The shaper of a run: its kind, its design point, and its impulses once
/// resolved ([`resolve`]).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Shaping {
    pub kind: ShaperKind,
    /// The cable length the shaper is designed for, m (`None`: the actual one).
    #[serde(default)]
    pub design_length: Option<f64>,
    /// The damping ratio ζ it is designed for (0 ≤ ζ < 1).
    #[serde(default)]
    pub zeta: f64,
    /// The impulses ([`resolve`] computes them; unit until then).
    #[serde(default)]
    pub impulses: Impulses,
}

impl Shaping {
    /// A shaper of `kind` at the actual cable length, undamped.
    pub fn new(kind: ShaperKind) -> Self {
        Shaping {
            kind,
            design_length: None,
            zeta: 0.0,
            impulses: Impulses::UNIT,
        }
    }

    /// The design cable length for `params`, m.
    pub fn length(&self, params: &Params) -> f64 {
        self.design_length.unwrap_or(params.length)
    }

    /// ω_n = √(g/l_design), rad/s.
    pub fn omega_n(&self, params: &Params) -> f64 {
        (params.gravity / self.length(params)).sqrt()
    }
}

/// The linear shaper `kind` designed at `omega_n` (rad/s) and `zeta`
/// (module doc); `exact` gives its starting point, ZVD.
pub fn design(kind: ShaperKind, omega_n: f64, zeta: f64) -> Impulses {
    let root = (1.0 - zeta * zeta).sqrt();
    let k = (-zeta * std::f64::consts::PI / root).exp();
    let td = std::f64::consts::TAU / (omega_n * root);
    let half = 0.5 * td;
    let normalised = |a: &[f64], t: &[f64]| {
        let sum: f64 = a.iter().sum();
        let a: Vec<f64> = a.iter().map(|x| x / sum).collect();
        Impulses::new(t, &a)
    };
    match kind {
        ShaperKind::Zv => normalised(&[1.0, k], &[0.0, half]),
        ShaperKind::Zvd | ShaperKind::Exact => normalised(&[1.0, 2.0 * k, k * k], &[0.0, half, td]),
        ShaperKind::Zvdd => normalised(
            &[1.0, 3.0 * k, 3.0 * k * k, k * k * k],
            &[0.0, half, td, 3.0 * half],
        ),
        ShaperKind::Ei => {
            let vt = EI_TOLERANCE;
            let v = vt * (1.0 + k).powi(2) / 4.0 / (k * k - vt * (1.0 - k).powi(2) / 4.0);
            normalised(
                &[
                    (1.0 + v) / 4.0,
                    (1.0 - v) / 2.0 * k,
                    (1.0 + v) / 4.0 * k * k,
                ],
                &[0.0, half, td],
            )
        }
    }
}

/// Why a shaper cannot be designed.
#[derive(Debug, Clone, PartialEq)]
pub enum ShapingError {
    /// The parameters themselves are invalid.
    Params(ParamError),
    /// The exact model failed on a candidate command.
    Integration(IntegrationError),
}

impl fmt::Display for ShapingError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ShapingError::Params(e) => e.fmt(f),
            ShapingError::Integration(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for ShapingError {}

impl From<ParamError> for ShapingError {
    fn from(e: ParamError) -> Self {
        ShapingError::Params(e)
    }
}

impl From<IntegrationError> for ShapingError {
    fn from(e: IntegrationError) -> Self {
        ShapingError::Integration(e)
    }
}

/// `params` with its shaper's impulses computed (the exact shaper by its
/// iteration on the exact model); unchanged without a shaper.
pub fn resolve(params: &Params) -> Result<Params, ParamError> {
    params.validate()?;
    let Some(s) = params.shaper else {
        return Ok(*params);
    };
    let omega_n = s.omega_n(params);
    let impulses = match s.kind {
        ShaperKind::Exact => match exact(params) {
            Ok(e) => e.impulses,
            Err(ShapingError::Params(e)) => return Err(e),
            Err(e) => {
                return Err(ParamError::ShaperFailed {
                    reason: e.to_string(),
                })
            }
        },
        kind => design(kind, omega_n, s.zeta),
    };
    let mut out = *params;
    out.shaper = Some(Shaping { impulses, ..s });
    Ok(out)
}

/// `params` with the shaper taken off.
pub fn unshaped(params: &Params) -> Params {
    Params {
        shaper: None,
        ..*params
    }
}

/// When the crane has come to rest, s: the end of the slew (or of a speed
/// drive's reference) and of the hoist and trolley moves. `None` for a
/// motion that never stops (a uniform slew, a motor drive).
pub fn rest_time(params: &Params) -> Option<f64> {
    let motions = Motions::new(params);
    let slew_end = match params.drive {
        Some(d) if d.kind == super::DriveKind::Speed => {
            super::machine::Driven::new(params).and_then(|d| d.reference.stop_time())
        }
        Some(_) => None,
        None => motions.slew.stop_time(),
    }?;
    Some(motions.stop_times().into_iter().fold(slew_end, f64::max))
}

/// What the exact model says the shaped (or unshaped) stop leaves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Residual {
    /// When the crane comes to rest, s.
    pub t_rest: f64,
    /// The largest horizontal distance between the payload and the tip's
    /// vertical over the window after t_rest, m.
    pub sway: f64,
}

/// The residual sway of `params` (PHYSICS.md): the largest horizontal
/// distance between the payload and the vertical through the tip, over
/// `window` seconds from the rest time, by the exact model, sampled at 1/400
/// of the pendulum's period and refined by a parabola through the largest
/// sample and its neighbours. `Ok(None)` for a motion that never stops.
pub fn residual(params: &Params, window: f64) -> Result<Option<Residual>, ShapingError> {
    let Some(t_rest) = rest_time(params) else {
        return Ok(None);
    };
    let mut m = NonlinearModel::new(params)?;
    m.advance_to(t_rest)?;
    let l = m.sample().length;
    let period = std::f64::consts::TAU * (l / params.gravity).sqrt();
    let n = ((window / period * 400.0).ceil() as usize).clamp(1, 4_000_000);
    let dt = window / n as f64;
    let horizontal = |m: &NonlinearModel| {
        let b = m.sample().payload_in_boom;
        b.x.hypot(b.y)
    };
    // The largest sample, or the vertex of a parabola through a local
    // maximum and its neighbours where that is larger.
    let mut prev = [f64::NAN, horizontal(&m)];
    let mut peak = prev[1];
    for i in 1..=n {
        m.advance_to(t_rest + i as f64 * dt)?;
        let now = horizontal(&m);
        let (a, b, c) = (prev[0], prev[1], now);
        let denom = a - 2.0 * b + c;
        if b >= a && b >= c && denom < 0.0 {
            peak = peak.max(b - 0.125 * (a - c) * (a - c) / denom);
        }
        peak = peak.max(now);
        prev = [b, now];
    }
    Ok(Some(Residual { t_rest, sway: peak }))
}

/// The exact shaper's result: its impulses and what it reached.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExactShaper {
    pub impulses: Impulses,
    /// Newton iterations taken.
    pub iterations: usize,
    /// |F| at the end: the payload's state relative to the tip at rest,
    /// positions and velocities over ω_n, m.
    pub state_norm: f64,
}

/// The payload's state relative to the tip when the crane comes to rest:
/// (x1, y1, ẋ1/ω_n, ẏ1/ω_n), m; `params` must have a shaper whose impulses
/// are the candidate.
fn state_at_rest(params: &Params, omega_n: f64) -> Result<[f64; 4], ShapingError> {
    let t_rest = rest_time(params).ok_or(ShapingError::Params(ParamError::ShaperNeedsStartStop))?;
    let mut m = NonlinearModel::new(params)?;
    m.advance_to(t_rest)?;
    let s = m.sample();
    let (p, v) = (s.payload_in_boom, s.velocity_in_boom);
    Ok([p.x, p.y, v.x / omega_n, v.y / omega_n])
}

/// The exact shaper for `params` (its shaper's design length and ζ; the
/// module doc says what is refined and why it converges).
pub fn exact(params: &Params) -> Result<ExactShaper, ShapingError> {
    let spec = params
        .shaper
        .unwrap_or_else(|| Shaping::new(ShaperKind::Exact));
    let omega_n = spec.omega_n(params);
    let start = design(ShaperKind::Zvd, omega_n, spec.zeta);
    let td = start.duration();
    // At the design point: the design length is the actual one.
    let design_params = Params {
        length: spec.length(params),
        ..*params
    };
    let with = |x: &[f64; 4]| -> Impulses {
        let [a2, a3, t2, t3] = *x;
        Impulses::new(&[0.0, t2, t3], &[1.0 - a2 - a3, a2, a3])
    };
    let eval = |x: &[f64; 4]| -> Result<[f64; 4], ShapingError> {
        let p = Params {
            shaper: Some(Shaping {
                impulses: with(x),
                ..spec
            }),
            ..design_params
        };
        state_at_rest(&p, omega_n)
    };
    let norm = |f: &[f64; 4]| f.iter().map(|v| v * v).sum::<f64>().sqrt();
    let a = start.amps();
    let mut x = [a[1], a[2], start.times()[1], start.times()[2]];
    let mut f = eval(&x)?;
    let unshaped_scale = {
        let p = unshaped(&design_params);
        norm(&state_at_rest(&p, omega_n)?)
    };
    let goal = 1e-5 * unshaped_scale.max(1e-12);
    let feasible = |x: &[f64; 4]| x[2] > 0.0 && x[3] > x[2] && x[3] <= 1.5 * td;
    let mut iterations = 0;
    let mut lambda = 0.0;
    while norm(&f) > goal && iterations < 30 {
        iterations += 1;
        // Jacobian by central differences.
        let mut jac = [[0.0; 4]; 4];
        for c in 0..4 {
            let h = if c < 2 { 1e-6 } else { 1e-6 * td };
            let (mut xp, mut xm) = (x, x);
            xp[c] += h;
            xm[c] -= h;
            let (fp, fm) = (eval(&xp)?, eval(&xm)?);
            for r in 0..4 {
                jac[r][c] = (fp[r] - fm[r]) / (2.0 * h);
            }
        }
        // Scale the time columns to periods, so that λ treats the unknowns alike.
        let scale = [1.0, 1.0, td, td];
        let mut improved = false;
        for _ in 0..12 {
            let Some(step) = lm_step(&jac, &f, &scale, lambda) else {
                lambda = lambda.max(1e-9) * 10.0;
                continue;
            };
            let mut t = 1.0;
            let mut accepted = None;
            for _ in 0..8 {
                let cand: [f64; 4] = std::array::from_fn(|i| x[i] + t * step[i]);
                if feasible(&cand) {
                    let fc = eval(&cand)?;
                    if norm(&fc) < norm(&f) {
                        accepted = Some((cand, fc));
                        break;
                    }
                }
                t *= 0.5;
            }
            if let Some((cand, fc)) = accepted {
                x = cand;
                f = fc;
                lambda *= 0.1;
                improved = true;
                break;
            }
            lambda = lambda.max(1e-9) * 10.0;
        }
        if !improved {
            break;
        }
    }
    Ok(ExactShaper {
        impulses: with(&x),
        iterations,
        state_norm: norm(&f),
    })
}

/// The Levenberg–Marquardt step δ of (JᵀJ + λ diag(JᵀJ)) δ = −Jᵀ F, with
/// the unknowns scaled by `scale`; `None` when the system is singular.
fn lm_step(jac: &[[f64; 4]; 4], f: &[f64; 4], scale: &[f64; 4], lambda: f64) -> Option<[f64; 4]> {
    // J' = J diag(scale): unknowns in comparable units.
    let j: [[f64; 4]; 4] = std::array::from_fn(|r| std::array::from_fn(|c| jac[r][c] * scale[c]));
    let mut a = [[0.0; 5]; 4];
    for r in 0..4 {
        for c in 0..4 {
            a[r][c] = (0..4).map(|k| j[k][r] * j[k][c]).sum();
        }
        a[r][4] = -(0..4).map(|k| j[k][r] * f[k]).sum::<f64>();
    }
    for (r, row) in a.iter_mut().enumerate() {
        row[r] *= 1.0 + lambda;
    }
    let d = solve4(a)?;
    Some(std::array::from_fn(|i| d[i] * scale[i]))
}

/// Gaussian elimination with partial pivoting on the augmented 4 × 5 matrix.
fn solve4(mut a: [[f64; 5]; 4]) -> Option<[f64; 4]> {
    for col in 0..4 {
        let pivot = (col..4).max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))?;
        if a[pivot][col].abs() <= 1e-300 || a[pivot][col].is_nan() {
            return None;
        }
        a.swap(col, pivot);
        let top = a[col];
        for row in a.iter_mut().skip(col + 1) {
            let k = row[col] / top[col];
            for (x, t) in row.iter_mut().zip(top).skip(col) {
                *x -= k * t;
            }
        }
    }
    let mut x = [0.0; 4];
    for r in (0..4).rev() {
        let s: f64 = (r + 1..4).map(|c| a[r][c] * x[c]).sum();
        x[r] = (a[r][4] - s) / a[r][r];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// Whether `params`' motion can be shaped: a start–stop slew, or a speed
/// drive (which tracks one).
pub fn can_shape(params: &Params) -> bool {
    match params.drive {
        Some(d) => d.kind == super::DriveKind::Speed,
        None => matches!(params.motion, SlewMotion::StartStop { .. }),
    }
}

/// One point of a sensitivity curve: a shaper designed at `design_length`
/// on a crane whose cable is `length`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensitivityPoint {
    /// Actual over design frequency, √(l_d / l).
    pub ratio: f64,
    /// l_d, m.
    pub design_length: f64,
    /// l, m.
    pub length: f64,
    pub shaper: ShaperKind,
    /// The shaped stop's residual sway, m (exact model).
    pub residual_sway: f64,
    /// Over the unshaped stop's at the same length.
    pub residual_ratio: f64,
    /// The linear theory's V at the ratio (the shaper's ζ).
    pub linear_v: f64,
    /// When the shaped motion comes to rest, s.
    pub t_rest: f64,
}

/// The sensitivity curve of shaper `kind` for `params`' stop: designed once
/// at the design length (its shaper's, else the actual cable length) and
/// ζ, then applied to the same crane with the cable length l_d / ratio² for
/// each of `ratios`; residual sways over `window` s by the exact model, on
/// all cores.
pub fn sensitivity(
    params: &Params,
    kind: ShaperKind,
    ratios: &[f64],
    window: f64,
) -> Result<Vec<SensitivityPoint>, ParamError> {
    let spec = params.shaper.unwrap_or_else(|| Shaping::new(kind));
    let design_length = spec.length(params);
    let spec = Shaping {
        kind,
        design_length: Some(design_length),
        ..spec
    };
    let designed = resolve(&Params {
        length: design_length,
        shaper: Some(spec),
        ..*params
    })?;
    let impulses = designed.impulses();
    let omega_n = spec.omega_n(params);
    let cases: Vec<Params> = ratios
        .iter()
        .map(|&r| {
            let p = Params {
                length: design_length / (r * r),
                shaper: Some(Shaping { impulses, ..spec }),
                ..*params
            };
            p.validated()
        })
        .collect::<Result<_, _>>()?;
    let point = |(r, p): (f64, &Params)| -> Result<SensitivityPoint, ParamError> {
        let failed = |e: ShapingError| match e {
            ShapingError::Params(e) => e,
            e => ParamError::ShaperFailed {
                reason: e.to_string(),
            },
        };
        let stop = ParamError::ShaperNeedsStartStop;
        let shaped = residual(p, window).map_err(failed)?.ok_or(stop.clone())?;
        let plain = residual(&unshaped(p), window)
            .map_err(failed)?
            .ok_or(stop)?;
        Ok(SensitivityPoint {
            ratio: r,
            design_length,
            length: p.length,
            shaper: kind,
            residual_sway: shaped.sway,
            residual_ratio: if plain.sway > 0.0 {
                shaped.sway / plain.sway
            } else {
                0.0
            },
            linear_v: impulses.residual_vibration(r * omega_n, spec.zeta),
            t_rest: shaped.t_rest,
        })
    };
    // On all cores (rayon: in the calling thread in the browser), as the sweep.
    ratios
        .par_iter()
        .copied()
        .zip(cases.par_iter())
        .map(point)
        .collect()
}

/// The band of cable lengths, as l / l_d, around the design point where a
/// sensitivity curve stays under `limit` (a fraction of the unshaped
/// residual): the contiguous run of points containing the one nearest ratio
/// 1, its ends at the neighbouring points' linear interpolation. `None` when
/// the curve is over the limit at its design point.
pub fn robust_band(curve: &[SensitivityPoint], limit: f64) -> Option<(f64, f64)> {
    let centre = curve
        .iter()
        .enumerate()
        .min_by(|a, b| (a.1.ratio - 1.0).abs().total_cmp(&(b.1.ratio - 1.0).abs()))?
        .0;
    if curve[centre].residual_ratio >= limit {
        return None;
    }
    let cross = |a: &SensitivityPoint, b: &SensitivityPoint| {
        let f = (limit - a.residual_ratio) / (b.residual_ratio - a.residual_ratio);
        a.ratio + f * (b.ratio - a.ratio)
    };
    let mut lo = centre;
    while lo > 0 && curve[lo - 1].residual_ratio < limit {
        lo -= 1;
    }
    let mut hi = centre;
    while hi + 1 < curve.len() && curve[hi + 1].residual_ratio < limit {
        hi += 1;
    }
    let r_lo = if lo > 0 {
        cross(&curve[lo], &curve[lo - 1])
    } else {
        curve[lo].ratio
    };
    let r_hi = if hi + 1 < curve.len() {
        cross(&curve[hi], &curve[hi + 1])
    } else {
        curve[hi].ratio
    };
    // l / l_d = 1 / ratio²: the high frequency end is the short cable.
    Some((1.0 / (r_hi * r_hi), 1.0 / (r_lo * r_lo)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn amplitudes_sum_to_one_and_times_increase() {
        for kind in ShaperKind::ALL {
            for zeta in [0.0, 0.1, 0.3] {
                let s = design(kind, 3.0, zeta);
                let sum: f64 = s.amps().iter().sum();
                assert!((sum - 1.0).abs() < 1e-15, "{kind:?} ζ = {zeta}: {sum}");
                assert!(s.times().windows(2).all(|w| w[1] > w[0]));
                assert_eq!(s.times()[0], 0.0);
            }
        }
    }

    #[test]
    fn zero_vibration_at_the_design_frequency() {
        for zeta in [0.0, 0.05, 0.2] {
            for kind in [ShaperKind::Zv, ShaperKind::Zvd, ShaperKind::Zvdd] {
                let v = design(kind, 2.0, zeta).residual_vibration(2.0, zeta);
                assert!(v < 1e-14, "{kind:?} ζ = {zeta}: V = {v}");
            }
            // EI: exactly the tolerance at ω_n, and a local minimum there.
            let ei = design(ShaperKind::Ei, 2.0, zeta);
            let v = ei.residual_vibration(2.0, zeta);
            assert!((v - EI_TOLERANCE).abs() < 1e-12, "ζ = {zeta}: {v}");
        }
        // Robustness grows with the derivatives: 10 % off the design
        // frequency ZV leaves more than ZVD, ZVD more than ZVDD.
        let off = |k| design(k, 2.0, 0.0).residual_vibration(2.2, 0.0);
        assert!(off(ShaperKind::Zv) > off(ShaperKind::Zvd));
        assert!(off(ShaperKind::Zvd) > off(ShaperKind::Zvdd));
        // Undamped ZV: V(ω) = |cos(π ω / 2 ω_n)|.
        let v = design(ShaperKind::Zv, 2.0, 0.0).residual_vibration(2.2, 0.0);
        assert!((v - (std::f64::consts::PI * 1.1 / 2.0).cos().abs()).abs() < 1e-14);
    }

    #[test]
    fn ei_matches_physics_md_and_has_its_hump() {
        let ei = design(ShaperKind::Ei, 1.0, 0.0);
        for (a, b) in ei.amps().iter().zip([0.2625, 0.475, 0.2625]) {
            assert!((a - b).abs() < 1e-15);
        }
        // V dips to 0 on both sides of ω_n and comes back to 5 % at ω_n: the
        // hump between the two zeros.
        let v: Vec<f64> = (0..=2000)
            .map(|i| ei.residual_vibration(0.5 + i as f64 * 0.0005, 0.0))
            .collect();
        let centre = v[1000];
        assert!((centre - 0.05).abs() < 1e-12);
        let left = v[..1000].iter().cloned().fold(f64::INFINITY, f64::min);
        let right = v[1001..].iter().cloned().fold(f64::INFINITY, f64::min);
        assert!(left < 1e-3 && right < 1e-3, "{left} {right}");
    }

    #[test]
    fn a_shaped_move_ends_on_its_target() {
        use super::super::moves::Trapezoid;
        for kind in ShaperKind::ALL {
            let m = Trapezoid::new(0.0, 2.0, 0.0, 0.2, 0.1).shaped(design(kind, 3.0, 0.1));
            let end = m.state(m.stop_time());
            assert_eq!(end.value, 2.0);
            assert_eq!(end.rate, 0.0);
            // And just before, it is there to round-off (continuity).
            let before = m.state(m.stop_time() - 1e-9);
            assert!((before.value - 2.0).abs() < 1e-12);
        }
    }
}
