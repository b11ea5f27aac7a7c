//! Anti-sway analysis: everything about shaping that runs the exact model.
//! The one place a run's shaper impulses are resolved ([`impulses`], and
//! the motions they shape, [`planned`]); the residual sway a stop leaves
//! (PHYSICS.md, "Residual sway"); the exact shaper; sensitivity curves. The
//! shapers themselves, pure formulas, are [`super::shaper`]'s.
//!
//! # The exact shaper
//!
//! On a slewing crane the linear shapers are not exact: the centripetal
//! acceleration R φ̇² is quadratic in the command and the boom frame turns,
//! so the sway a shaper's impulses excite does not cancel exactly. The exact
//! shaper ([`exact_shaper`]) refines the impulses on the exact model itself.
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
//! root's basin and the Newton iteration (Jacobian by forward differences on
//! the exact model, a step-halving line search on |F|, Levenberg–Marquardt
//! damping when the Jacobian is near singular) converges from there, about
//! six digits an iteration. A design point the four unknowns cannot reach (a
//! hoist that changes the sway's frequency during the slew) stalls; after
//! three iterations that take less than a fifth off |F| the best impulses
//! found stand. Times are kept increasing and the last no later than 1.5 T_d
//! (ZVDD's penalty).
//!
//! *On a driven boom* the state is taken when the boom has come to rest
//! ([`Motions::rest_time`]: the speed loop's creep after its reference
//! included), so the design sees the whole driven run.
//!
//! *What it costs*: each iteration runs the exact model over the slew 5
//! times (F and 4 differences, on all cores); 3 to 6 iterations, so a few
//! tens of slews (`cargo bench --bench shaping` gives the time and its
//! ratio to one slew).

use super::exact::{ExactModel, IntegrationError};
use super::motions::Motions;
use super::params::{ParamError, Params};
use super::shaper::{design, Impulses, ShaperKind, Shaping};
use rayon::prelude::*;
use std::fmt;

/// The default window of the residual sway, s (PHYSICS.md).
pub const RESIDUAL_WINDOW: f64 = 20.0;

/// Most Levenberg–Marquardt iterations of the exact shaper's design.
const MAX_DESIGN_ITERATIONS: usize = 20;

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

/// The impulses `params`' shaper gives its run: a linear shaper's design
/// formulas at its design point, the exact shaper by its iteration on the
/// exact model ([`exact_shaper`]), the unit impulse without a shaper. The one
/// place a run's impulses are resolved.
pub fn impulses(params: &Params) -> Result<Impulses, ParamError> {
    params.validate()?;
    let s = params.shaper;
    match s.kind {
        ShaperKind::Exact => match exact_shaper(params) {
            Ok(e) => Ok(e.impulses),
            Err(ShapingError::Params(e)) => Err(e),
            Err(e) => Err(ParamError::ShaperFailed {
                reason: e.to_string(),
            }),
        },
        _ => Ok(params.shaper_design()),
    }
}

/// The motions `params` plans, shaped by its shaper's [`impulses`].
pub fn planned(params: &Params) -> Result<Motions, ParamError> {
    Ok(Motions::new(params, impulses(params)?))
}

/// The exact model of `params` following its [`planned`] motions.
pub fn model(params: &Params) -> Result<ExactModel, ParamError> {
    ExactModel::new(params, planned(params)?)
}

/// `params` with the shaper taken off.
pub fn unshaped(params: &Params) -> Params {
    Params {
        shaper: Shaping::NONE,
        ..*params
    }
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
/// `window` seconds from the rest time, by the exact model following
/// `motions`, sampled at 1/400 of the pendulum's period and refined by a
/// parabola through the largest sample and its neighbours. `Ok(None)` for a
/// motion that never stops.
pub fn residual(
    params: &Params,
    motions: &Motions,
    window: f64,
) -> Result<Option<Residual>, ShapingError> {
    let Some(t_rest) = motions.rest_time() else {
        return Ok(None);
    };
    let mut m = ExactModel::new(params, motions.clone())?;
    m.advance_to(t_rest)?;
    let l = m.sample().length;
    let period = std::f64::consts::TAU * (l / params.gravity).sqrt();
    let n = ((window / period * 400.0).ceil() as usize).clamp(1, 4_000_000);
    let dt = window / n as f64;
    let horizontal = |m: &ExactModel| {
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

/// The payload's state relative to the tip when the crane of `params`,
/// its commands shaped by the candidate `impulses`, comes to rest: (x1,
/// y1, ẋ1/ω_n, ẏ1/ω_n), m.
fn state_at_rest(
    params: &Params,
    impulses: Impulses,
    omega_n: f64,
) -> Result<[f64; 4], ShapingError> {
    let motions = Motions::new(params, impulses);
    let t_rest = motions
        .rest_time()
        .ok_or(ShapingError::Params(ParamError::ShaperNeedsStartStop))?;
    let mut m = ExactModel::new(params, motions)?;
    m.advance_to(t_rest)?;
    let s = m.sample();
    let (p, v) = (s.payload_in_boom, s.velocity_in_boom);
    Ok([p.x, p.y, v.x / omega_n, v.y / omega_n])
}

/// The exact shaper for `params` (its shaper's design length and ζ; the
/// module doc says what is refined and why it converges).
///
/// Long: one Levenberg–Marquardt iteration (Jacobian on all cores, a damped
/// step with a backtracking line search, the stall test) kept in one place so
/// that its stopping rules read together.
pub fn exact_shaper(params: &Params) -> Result<ExactShaper, ShapingError> {
    if params.has_hook() {
        return exact_double(params);
    }
    let spec = match params.shaper.kind {
        ShaperKind::None => Shaping::new(ShaperKind::Exact),
        _ => params.shaper,
    };
    let omega_n = spec.omega_n(params.gravity, params.length);
    let start = design(ShaperKind::Zvd, omega_n, spec.zeta);
    let td = start.duration();
    // At the design point: the design length is the actual one.
    // (The wind is a disturbance the design does not plan for.)
    let design_params = Params {
        length: spec.length(params.length),
        wind: super::params::Wind::default(),
        ..*params
    };
    let with = |x: &[f64; 4]| -> Impulses {
        let [a2, a3, t2, t3] = *x;
        Impulses::new(&[0.0, t2, t3], &[1.0 - a2 - a3, a2, a3])
    };
    let eval = |x: &[f64; 4]| state_at_rest(&design_params, with(x), omega_n);
    let norm = |f: &[f64; 4]| f.iter().map(|v| v * v).sum::<f64>().sqrt();
    let a = start.amps();
    let mut x = [a[1], a[2], start.times()[1], start.times()[2]];
    let mut f = eval(&x)?;
    let unshaped_scale = { norm(&state_at_rest(&design_params, Impulses::UNIT, omega_n)?) };
    let goal = 1e-5 * unshaped_scale.max(1e-12);
    // A positive shaper: its impulses in order, within 1.5 ZVD durations,
    // and every amplitude in [0, 1], so the shaped command is an average of
    // delayed copies of the reference and never outruns its rate or its
    // acceleration (a drive too weak to follow would otherwise pull the
    // design to impulses of any size).
    let feasible = |x: &[f64; 4]| {
        x[2] > 0.0
            && x[3] > x[2]
            && x[3] <= 1.5 * td
            && x[0] >= 0.0
            && x[1] >= 0.0
            && x[0] + x[1] <= 1.0
    };
    let mut iterations = 0;
    let mut lambda = 0.0;
    // |F| after each iteration: a design that stops improving ends.
    let mut history = vec![norm(&f)];
    while norm(&f) > goal && iterations < MAX_DESIGN_ITERATIONS {
        iterations += 1;
        // Jacobian by forward differences, its columns on all cores (one
        // thread in the browser).
        let columns: Vec<Result<[f64; 4], ShapingError>> = (0..4)
            .into_par_iter()
            .map(|c| {
                let h = if c < 2 { 1e-6 } else { 1e-6 * td };
                let mut xp = x;
                xp[c] += h;
                let fp = eval(&xp)?;
                Ok(std::array::from_fn(|r| (fp[r] - f[r]) / h))
            })
            .collect();
        let mut jac = [[0.0; 4]; 4];
        for (c, column) in columns.into_iter().enumerate() {
            let column = column?;
            for r in 0..4 {
                jac[r][c] = column[r];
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
                // A candidate the exact model cannot run is no better.
                if feasible(&cand) {
                    if let Ok(fc) = eval(&cand) {
                        if norm(&fc) < norm(&f) {
                            accepted = Some((cand, fc));
                            break;
                        }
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
        // Stalled: three iterations that took less than a fifth off |F| (a
        // design point the four unknowns cannot reach, e.g. a hoist that
        // changes the sway's frequency during the slew); the best so far
        // stands.
        history.push(norm(&f));
        if history.len() > 3 && history[history.len() - 1] > 0.8 * history[history.len() - 4] {
            break;
        }
    }
    Ok(ExactShaper {
        impulses: with(&x),
        iterations,
        state_norm: norm(&f),
    })
}

/// The payload's and the hook's states relative to the tip when the crane
/// of `params` (with a hook block), its commands shaped by `impulses`,
/// comes to rest: each (x1, y1, ẋ1/ω1, ẏ1/ω1), m.
fn double_state_at_rest(
    params: &Params,
    impulses: Impulses,
    omega: f64,
) -> Result<[f64; 8], ShapingError> {
    let motions = Motions::new(params, impulses);
    let t_rest = motions
        .rest_time()
        .ok_or(ShapingError::Params(ParamError::ShaperNeedsStartStop))?;
    let mut m = ExactModel::new(params, motions)?;
    m.advance_to(t_rest)?;
    let s = m.sample();
    let (p, v) = (s.payload_in_boom, s.velocity_in_boom);
    let (h, hv) = m.hook_in_boom().unwrap_or_default();
    Ok([
        p.x,
        p.y,
        v.x / omega,
        v.y / omega,
        h.x,
        h.y,
        hv.x / omega,
        hv.y / omega,
    ])
}

/// The exact shaper on a double pendulum (a hook block): ZVD at the first
/// mode ω1 convolved with ZV at the second ω2 (six impulses, a period of
/// ω1 and half of ω2 long: shorter than two-mode ZVD), refined by
/// Levenberg–Marquardt over its ten amplitudes and times until the payload
/// and the hook both arrive at rest relative to the tip (eight residuals),
/// under the same positivity and length bounds as the single-mode design.
/// (`tests/hook_wind.rs`: heavy-hook's residual 2e-7 of the unshaped, its
/// time penalty 2.50 s against two-mode ZVD's 2.86 s.)
///
/// Long: the same iteration as [`exact_shaper`]'s, over vectors.
fn exact_double(params: &Params) -> Result<ExactShaper, ShapingError> {
    let spec = match params.shaper.kind {
        ShaperKind::None => Shaping::new(ShaperKind::Exact),
        _ => params.shaper,
    };
    let p = params;
    let design_length = spec.length(p.length);
    let (w1, w2) = super::shaper::pendulum_modes(
        p.gravity,
        design_length,
        p.rigging_length,
        p.hook_mass,
        p.mass,
    );
    let start = design(ShaperKind::Zvd, w1, spec.zeta).then(&design(ShaperKind::Zv, w2, spec.zeta));
    let n = start.len();
    let unknowns = 2 * (n - 1);
    let td = start.duration();
    // The design is for the crane's own sway; the wind is a disturbance
    // it does not plan for.
    let design_params = Params {
        length: design_length,
        wind: super::params::Wind::default(),
        ..*params
    };
    // x = (A_2 … A_n, t_2 … t_n); A_1 = 1 − Σ.
    let with = |x: &[f64]| -> Impulses {
        let amps: Vec<f64> = std::iter::once(1.0 - x[..n - 1].iter().sum::<f64>())
            .chain(x[..n - 1].iter().copied())
            .collect();
        let times: Vec<f64> = std::iter::once(0.0)
            .chain(x[n - 1..].iter().copied())
            .collect();
        Impulses::new(&times, &amps)
    };
    let eval = |x: &[f64]| double_state_at_rest(&design_params, with(x), w1);
    let norm = |f: &[f64; 8]| f.iter().map(|v| v * v).sum::<f64>().sqrt();
    let mut x: Vec<f64> = start.amps()[1..]
        .iter()
        .chain(start.times()[1..].iter())
        .copied()
        .collect();
    let mut f = eval(&x)?;
    let unshaped = norm(&double_state_at_rest(&design_params, Impulses::UNIT, w1)?);
    let goal = 1e-5 * unshaped.max(1e-12);
    let feasible = |x: &[f64]| {
        let (amps, times) = x.split_at(n - 1);
        amps.iter().all(|&a| a >= 0.0)
            && amps.iter().sum::<f64>() <= 1.0
            && times[0] > 0.0
            && times.windows(2).all(|w| w[1] > w[0])
            && times[n - 2] <= 1.5 * td
    };
    let scale: Vec<f64> = (0..unknowns)
        .map(|c| if c < n - 1 { 1.0 } else { td })
        .collect();
    let mut iterations = 0;
    let mut lambda = 1e-3;
    let mut history = vec![norm(&f)];
    while norm(&f) > goal && iterations < MAX_DESIGN_ITERATIONS {
        iterations += 1;
        let columns: Vec<Result<[f64; 8], ShapingError>> = (0..unknowns)
            .into_par_iter()
            .map(|c| {
                let h = 1e-6 * scale[c];
                let mut xp = x.clone();
                xp[c] += h;
                let fp = eval(&xp)?;
                Ok(std::array::from_fn(|r| (fp[r] - f[r]) / h))
            })
            .collect();
        let mut jac = vec![[0.0; 8]; unknowns];
        for (c, column) in columns.into_iter().enumerate() {
            jac[c] = column?;
        }
        let mut improved = false;
        for _ in 0..12 {
            let Some(step) = lm_step_n(&jac, &f, &scale, lambda) else {
                lambda = lambda.max(1e-9) * 10.0;
                continue;
            };
            let mut t = 1.0;
            let mut accepted = None;
            for _ in 0..8 {
                let cand: Vec<f64> = x.iter().zip(&step).map(|(a, d)| a + t * d).collect();
                // A candidate the exact model cannot run is no better.
                if feasible(&cand) {
                    if let Ok(fc) = eval(&cand) {
                        if norm(&fc) < norm(&f) {
                            accepted = Some((cand, fc));
                            break;
                        }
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
        history.push(norm(&f));
        if history.len() > 3 && history[history.len() - 1] > 0.8 * history[history.len() - 4] {
            break;
        }
    }
    Ok(ExactShaper {
        impulses: with(&x),
        iterations,
        state_norm: norm(&f),
    })
}

/// The Levenberg–Marquardt step for any number of unknowns (the columns
/// of `jac`, eight residuals each), as [`lm_step`]: (JᵀJ + λ diag(JᵀJ)) δ
/// = −Jᵀ F, the unknowns scaled by `scale`.
fn lm_step_n(jac: &[[f64; 8]], f: &[f64; 8], scale: &[f64], lambda: f64) -> Option<Vec<f64>> {
    let n = jac.len();
    let j: Vec<[f64; 8]> = jac
        .iter()
        .zip(scale)
        .map(|(col, s)| col.map(|v| v * s))
        .collect();
    let dot = |a: &[f64; 8], b: &[f64; 8]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let mut lu = super::linalg::Lu::new(n);
    let m = lu.matrix_mut();
    for r in 0..n {
        for c in 0..n {
            m[r * n + c] = dot(&j[r], &j[c]);
        }
        // A floor under the damping, for unknowns the residuals barely see.
        m[r * n + r] = m[r * n + r] * (1.0 + lambda) + 1e-14 * lambda;
    }
    if !lu.factor() {
        return None;
    }
    let mut b: Vec<f64> = j.iter().map(|col| -dot(col, f)).collect();
    if !lu.solve(&mut b) {
        return None;
    }
    Some(b.iter().zip(scale).map(|(d, s)| d * s).collect())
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
    /// The point's crane's rigging length l_r, m, and hook mass m_h, kg
    /// (0 without a hook block).
    pub rigging_length: f64,
    pub hook_mass: f64,
}

/// What a sensitivity curve varies away from the shaper's design point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum SensitivityAxis {
    /// The hoist cable: l = l_d / ratio² (the ratio is the frequency's,
    /// √(l_d / l)).
    #[default]
    Length,
    /// The rigging from the hook to the load: l_r = ratio · l_r,d.
    RiggingLength,
    /// The hook block: m_h = ratio · m_h,d.
    HookMass,
}

impl SensitivityAxis {
    pub const ALL: [SensitivityAxis; 3] = [
        SensitivityAxis::Length,
        SensitivityAxis::RiggingLength,
        SensitivityAxis::HookMass,
    ];

    /// The name in flags and keywords.
    pub fn name(self) -> &'static str {
        match self {
            SensitivityAxis::Length => "length",
            SensitivityAxis::RiggingLength => "rigging-length",
            SensitivityAxis::HookMass => "hook-mass",
        }
    }

    /// The axis called `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|a| a.name() == name)
    }

    /// The crane of `params` at `ratio` along the axis, the cable's design
    /// length being `design_length` (m).
    fn crane(self, params: &Params, design_length: f64, ratio: f64) -> Params {
        match self {
            SensitivityAxis::Length => Params {
                length: design_length / (ratio * ratio),
                ..*params
            },
            SensitivityAxis::RiggingLength => Params {
                rigging_length: params.rigging_length * ratio,
                ..*params
            },
            SensitivityAxis::HookMass => Params {
                hook_mass: params.hook_mass * ratio,
                ..*params
            },
        }
    }
}

/// A sensitivity curve to compute, point by point ([`SensitivityPlan::point`])
/// or all at once ([`sensitivity`]): shaper `kind` designed once at the
/// design length (its shaper's, else the actual cable length) and ζ, then
/// applied to the same crane with the cable length l_d / ratio² for each
/// ratio; residual sways over `window` s by the exact model.
#[derive(Debug, Clone)]
pub struct SensitivityPlan {
    axis: SensitivityAxis,
    kind: ShaperKind,
    zeta: f64,
    omega_n: f64,
    design_length: f64,
    impulses: Impulses,
    window: f64,
    /// (ratio, the crane at that cable length).
    cases: Vec<(f64, Params)>,
}

impl SensitivityPlan {
    /// Designs the shaper and checks every point's crane.
    pub fn new(
        params: &Params,
        kind: ShaperKind,
        ratios: &[f64],
        window: f64,
    ) -> Result<Self, ParamError> {
        Self::along(params, kind, SensitivityAxis::Length, ratios, window)
    }

    /// [`SensitivityPlan::new`] varying `axis` instead of the cable's
    /// length: the shaper designed once at `params` (its hook block and
    /// rigging, with two modes both), applied to the crane with the rigging
    /// length or the hook mass at ratio × `params`' (those need a hook block).
    pub fn along(
        params: &Params,
        kind: ShaperKind,
        axis: SensitivityAxis,
        ratios: &[f64],
        window: f64,
    ) -> Result<Self, ParamError> {
        if axis != SensitivityAxis::Length && !params.has_hook() {
            return Err(ParamError::Combination(format!(
                "the {} axis varies the hook block's {}: give the crane a hook block (--hook-mass KG and --rigging-length M)",
                axis.name(),
                if axis == SensitivityAxis::HookMass { "mass" } else { "rigging" }
            )));
        }
        let spec = Shaping {
            kind,
            design_length: Some(params.shaper.length(params.length)),
            zeta: params.shaper.zeta,
            modes: params.shaper.modes,
        };
        let design_length = spec.length(params.length);
        let impulses = impulses(&Params {
            length: design_length,
            shaper: spec,
            ..*params
        })?;
        let cases = ratios
            .iter()
            .map(|&r| {
                let p = Params {
                    shaper: spec,
                    ..axis.crane(params, design_length, r)
                };
                p.validated().map(|p| (r, p))
            })
            .collect::<Result<_, _>>()?;
        Ok(SensitivityPlan {
            axis,
            kind,
            zeta: spec.zeta,
            omega_n: spec.omega_n(params.gravity, params.length),
            design_length,
            impulses,
            window,
            cases,
        })
    }

    /// How many points the curve has.
    pub fn len(&self) -> usize {
        self.cases.len()
    }

    /// Whether the curve has no points.
    pub fn is_empty(&self) -> bool {
        self.cases.is_empty()
    }

    /// Point `i` (two exact runs: shaped and unshaped).
    pub fn point(&self, i: usize) -> Result<SensitivityPoint, ParamError> {
        let (r, p) = &self.cases[i];
        let failed = |e: ShapingError| match e {
            ShapingError::Params(e) => e,
            e => ParamError::ShaperFailed {
                reason: e.to_string(),
            },
        };
        let stop = ParamError::ShaperNeedsStartStop;
        let shaped = residual(p, &Motions::new(p, self.impulses), self.window)
            .map_err(failed)?
            .ok_or(stop.clone())?;
        let plain = residual(p, &Motions::unshaped(p), self.window)
            .map_err(failed)?
            .ok_or(stop)?;
        Ok(SensitivityPoint {
            ratio: *r,
            design_length: self.design_length,
            length: p.length,
            shaper: self.kind,
            residual_sway: shaped.sway,
            residual_ratio: if plain.sway > 0.0 {
                shaped.sway / plain.sway
            } else {
                0.0
            },
            linear_v: self.linear_v(p, *r),
            t_rest: shaped.t_rest,
            rigging_length: p.rigging_length,
            hook_mass: p.hook_mass,
        })
    }

    /// The linear theory's residual V of the impulses on the point's crane
    /// `p`: at r ω_n along the cable; along the rigging or the hook mass at
    /// the crane's first mode ω1 (the larger of its two modes' with a
    /// two-mode shaper).
    fn linear_v(&self, p: &Params, r: f64) -> f64 {
        if self.axis == SensitivityAxis::Length {
            return self
                .impulses
                .residual_vibration(r * self.omega_n, self.zeta);
        }
        let (w1, w2) = super::shaper::pendulum_modes(
            p.gravity,
            p.length,
            p.rigging_length,
            p.hook_mass,
            p.mass,
        );
        let v1 = self.impulses.residual_vibration(w1, self.zeta);
        if p.shaper.modes == 2 {
            v1.max(self.impulses.residual_vibration(w2, self.zeta))
        } else {
            v1
        }
    }
}

/// The sensitivity curve of shaper `kind` for `params`' stop
/// ([`SensitivityPlan`]), its points on all cores (rayon: in the calling
/// thread in the browser), as the sweep.
pub fn sensitivity(
    params: &Params,
    kind: ShaperKind,
    ratios: &[f64],
    window: f64,
) -> Result<Vec<SensitivityPoint>, ParamError> {
    sensitivity_along(params, kind, SensitivityAxis::Length, ratios, window)
}

/// [`sensitivity`] along `axis` ([`SensitivityPlan::along`]).
pub fn sensitivity_along(
    params: &Params,
    kind: ShaperKind,
    axis: SensitivityAxis,
    ratios: &[f64],
    window: f64,
) -> Result<Vec<SensitivityPoint>, ParamError> {
    let plan = SensitivityPlan::along(params, kind, axis, ratios, window)?;
    (0..plan.len())
        .into_par_iter()
        .map(|i| plan.point(i))
        .collect()
}

/// The band of ratios (low, high) around the design point where a
/// sensitivity curve stays under `limit` (a fraction of the unshaped
/// residual): the contiguous run of points containing the one nearest ratio
/// 1, its ends at the neighbouring points' linear interpolation. `None` when
/// the curve is over the limit at its design point. Along the cable the
/// ratio is the frequency's: l / l_d = 1 / ratio².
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
    Some((r_lo, r_hi))
}
