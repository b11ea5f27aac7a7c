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
//! state relative to the tip is zero when the crane comes to rest: the boom
//! frame offsets x1, y1 and the velocities ẋ1/ω, ẏ1/ω (m; ω the pendulum's
//! at the length at rest, so that |F| is the amplitude of the sway left),
//! four equations. At rest the tip is fixed, so a payload at rest below it
//! stays there: zero state means zero residual sway, at any window.
//!
//! *Why it converges*: for small slews the map is the linear theory's, where
//! ZVD is already a root; the nonlinear terms move the root by an amount of
//! the order of the centripetal share (Rφ̇²/g relative), so ZVD starts in the
//! root's basin and the Levenberg–Marquardt iteration (`refine`: Jacobian
//! by one-sided differences on the exact model, light damping, a few step
//! lengths on |F|, unknowns at a bound held) converges from there, about
//! six digits an iteration, until |F| is a hundred-thousandth of the
//! unshaped stop's or at round-off. A design point the four unknowns cannot
//! reach (a hoist that changes the sway's frequency during the slew)
//! stalls; after three iterations that take less than a fifth off |F| the
//! best impulses found stand. Each candidate is moved onto the positive
//! shapers (`project`): amplitudes in [0, 1], times increasing and the last
//! no later than 1.5 T_d (ZVDD's penalty).
//!
//! *With a hook block* the payload and the hook must both arrive at rest
//! (eight residuals): the single-mode design at the first mode, convolved
//! with ZV at the second, then, where that is not enough, all six
//! convolved impulses refined together (`exact_double`).
//!
//! *At the design point*: the design length, and still air: the wind is a
//! disturbance the design does not plan for, but the air's drag on the
//! moving load (its area and force coefficient) is part of the crane's own
//! motion and stays. (Designing without it left 8.9 % of the unshaped
//! residual on tower-crane-wind in still air.)
//!
//! *On a driven boom* the state is taken when the boom has come to rest
//! ([`Motions::rest_time`]: the speed loop's creep after its reference
//! included), so the design sees the whole driven run.
//!
//! *What it costs*: each iteration runs the exact model over the slew once
//! per unknown and once more (F and its differences, on all cores), and
//! once per halving of its line search; 3 to 6 iterations for one mode, up
//! to 10 over both stages with a hook block, so a few tens of slews
//! (`cargo bench --bench shaping` gives the time and its ratio to one slew:
//! 0.7–1.7 ms for one mode, 204 ms for the tower crane with a hook).

use super::exact::{ExactModel, IntegrationError};
use super::motions::Motions;
use super::params::{ParamError, Params, HOOK_MASS, LENGTH, RIGGING_LENGTH, RIGGING_MIN};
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
    /// Levenberg–Marquardt iterations taken.
    pub iterations: usize,
    /// |F| at the end: the payload's state relative to the tip at rest,
    /// positions and velocities over the pendulum's frequency at rest, m.
    pub state_norm: f64,
}

/// The payload's and the hook's states relative to the tip when the crane
/// of `params`, its commands shaped by the candidate `impulses`, comes to
/// rest: the payload's (x1, y1, ẋ1/ω, ẏ1/ω), then the hook's (zero without
/// a hook block), m. ω is the pendulum's (first) frequency at the cable's
/// length at rest, so that |F| is the amplitude of the sway left there (a
/// hoist may have changed the length from the design length's).
fn state_at_rest(params: &Params, impulses: Impulses) -> Result<[f64; 8], ShapingError> {
    let motions = Motions::new(params, impulses);
    let t_rest = motions
        .rest_time()
        .ok_or(ShapingError::Params(ParamError::ShaperNeedsStartStop))?;
    let mut m = ExactModel::new(params, motions)?;
    m.advance_to(t_rest)?;
    let s = m.sample();
    let omega = if params.has_hook() {
        let (g, l_r) = (params.gravity, params.rigging_length);
        super::shaper::pendulum_modes(g, s.length, l_r, params.hook_mass, params.mass).0
    } else {
        (params.gravity / s.length).sqrt()
    };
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

/// The exact shaper for `params` (its shaper's design length and ζ; the
/// module doc says what is refined and why it converges).
pub fn exact_shaper(params: &Params) -> Result<ExactShaper, ShapingError> {
    let spec = match params.shaper.kind {
        ShaperKind::None => Shaping::new(ShaperKind::Exact),
        _ => params.shaper,
    };
    // At the design point: the design length is the actual one. The wind is
    // a disturbance the design does not plan for; the air's drag on the
    // moving load is the crane's own, and stays.
    let design_params = Params {
        length: spec.length(params.length),
        wind: params.wind.still(),
        ..*params
    };
    if params.has_hook() {
        return exact_double(&design_params, spec);
    }
    let omega_n = spec.omega_n(params.gravity, params.length);
    let start = design(ShaperKind::Zvd, omega_n, spec.zeta);
    // The payload's state alone: four unknowns, four residuals.
    let state = |impulses: Impulses| -> Result<[f64; 4], ShapingError> {
        let s = state_at_rest(&design_params, impulses)?;
        Ok([s[0], s[1], s[2], s[3]])
    };
    let eval = |x: &[f64]| state(with_unknowns(x));
    let x = unknowns(&start);
    // The unshaped stop (for the goal) and ZVD's, side by side.
    let (unshaped, f) = rayon::join(|| state(Impulses::UNIT), || eval(&x));
    let goal = design_goal(norm(&unshaped?), &design_params);
    let (x, f, iterations) = refine((x, f?), &eval, 1.5 * start.duration(), goal)?;
    Ok(ExactShaper {
        impulses: with_unknowns(&x),
        iterations,
        state_norm: norm(&f),
    })
}

/// The exact shaper on a double pendulum (a hook block) at its design
/// point `design_params`, in two stages, until the payload and the hook
/// both arrive at rest relative to the tip (eight residuals):
///
/// 1. ZVD at the first mode ω1, its four amplitudes and times refined on
///    the exact model as the single-mode design's are, convolved with ZV at
///    the second mode ω2 as it is. The second mode is fast and its sway
///    small, so the linear ZV cancels it to the order of its own
///    nonlinearity, whatever the first shaper; the four unknowns then meet
///    the eight residuals in the least-squares sense;
/// 2. where that leaves more than the goal, all ten amplitudes and times of
///    the six convolved impulses refined together from there (the better
///    of the two stands).
///
/// Refining the six impulses from ZVD ⊗ ZV directly stalls on a slewing
/// tower crane (8.9 % of the unshaped residual on tower-crane-wind in still
/// air): one amplitude runs into its bound at zero. (`tests/hook_wind.rs`:
/// heavy-hook's and the tower crane's residuals, the time penalties.)
fn exact_double(design_params: &Params, spec: Shaping) -> Result<ExactShaper, ShapingError> {
    let p = design_params;
    let (w1, w2) =
        super::shaper::pendulum_modes(p.gravity, p.length, p.rigging_length, p.hook_mass, p.mass);
    let first = design(ShaperKind::Zvd, w1, spec.zeta);
    let second = design(ShaperKind::Zv, w2, spec.zeta);
    let state = |impulses: Impulses| state_at_rest(p, impulses);
    let nested = |x: &[f64]| state(with_unknowns(x).then(&second));
    let x = unknowns(&first);
    let (unshaped, f) = rayon::join(|| state(Impulses::UNIT), || nested(&x));
    let goal = design_goal(norm(&unshaped?), p);
    let (x, f, nested_iterations) = refine((x, f?), &nested, 1.5 * first.duration(), goal)?;
    let mut best = ExactShaper {
        impulses: with_unknowns(&x).then(&second),
        iterations: nested_iterations,
        state_norm: norm(&f),
    };
    if best.state_norm > goal {
        let whole = |x: &[f64]| state(with_unknowns(x));
        let top = 1.5 * first.then(&second).duration();
        // Its F is the first stage's: the same impulses.
        let (x, f, iterations) = refine((unknowns(&best.impulses), f), &whole, top, goal)?;
        if norm(&f) < best.state_norm {
            best = ExactShaper {
                impulses: with_unknowns(&x),
                iterations: nested_iterations + iterations,
                state_norm: norm(&f),
            };
        }
    }
    Ok(best)
}

/// The unknowns of a shaper's design: (A_2 … A_n, t_2 … t_n) of its n
/// impulses (A_1 = 1 − Σ, t_1 = 0).
fn unknowns(impulses: &Impulses) -> Vec<f64> {
    impulses.amps()[1..]
        .iter()
        .chain(&impulses.times()[1..])
        .copied()
        .collect()
}

/// The impulses of the [`unknowns`] `x`.
fn with_unknowns(x: &[f64]) -> Impulses {
    let n = x.len() / 2 + 1;
    let amps: Vec<f64> = std::iter::once(1.0 - x[..n - 1].iter().sum::<f64>())
        .chain(x[..n - 1].iter().copied())
        .collect();
    let times: Vec<f64> = std::iter::once(0.0)
        .chain(x[n - 1..].iter().copied())
        .collect();
    Impulses::new(&times, &amps)
}

/// |F|.
fn norm(f: &[f64]) -> f64 {
    f.iter().map(|v| v * v).sum::<f64>().sqrt()
}

/// `x` ([`unknowns`]) moved onto the positive shapers no longer than `top`
/// (s): every amplitude in [0, 1] and their sum at most 1, so the shaped
/// command is an average of delayed copies of the reference and never
/// outruns its rate or its acceleration (a drive too weak to follow would
/// otherwise pull the design to impulses of any size); the times in
/// order, after 0 and no later than `top`.
fn project(x: &mut [f64], top: f64) {
    let n = x.len() / 2 + 1;
    let (amps, times) = x.split_at_mut(n - 1);
    for a in amps.iter_mut() {
        *a = a.clamp(0.0, 1.0);
    }
    let sum: f64 = amps.iter().sum();
    if sum > 1.0 {
        for a in amps.iter_mut() {
            *a /= sum;
        }
    }
    // Apart by at least a billionth of the length, so that no two merge.
    let gap = 1e-9 * top;
    let mut next = top + gap;
    for t in times.iter_mut().rev() {
        *t = t.min(next - gap);
        next = *t;
    }
    let mut last = 0.0;
    for t in times.iter_mut() {
        *t = t.max(last + gap);
        last = *t;
    }
}

/// A design's residuals F(x) at the [`unknowns`] x, m.
type Residuals<'a, const R: usize> = dyn Fn(&[f64]) -> Result<[f64; R], ShapingError> + Sync + 'a;

/// |F| a design need not go below, over the size of its crane (the boom's
/// radius plus the cable's and the rigging's lengths): about the round-off
/// a long run leaves in the payload's position relative to the tip. A
/// stop whose unshaped residual is at that level already has nothing to
/// cancel; refining it chased round-off for the whole iteration budget.
const ROUND_OFF: f64 = 1e-11;

/// The goal of a design on `params`' crane whose unshaped stop leaves
/// |F| = `unshaped` (m): a hundred-thousandth of that, or the round-off
/// level ([`ROUND_OFF`]), whichever is larger.
fn design_goal(unshaped: f64, params: &Params) -> f64 {
    let size = params.radius + params.length + params.rigging_length;
    (1e-5 * unshaped).max(ROUND_OFF * size)
}

/// Damping increases tried in one iteration of [`refine`] before it gives up.
const DAMPING_TRIES: usize = 12;

/// Step lengths tried along each damped step of [`refine`].
const STEP_LENGTHS: [f64; 3] = [1.0, 0.5, 0.25];

/// Refines the shaper unknowns (amplitudes, then times; [`unknowns`]) from
/// `start`, x and F(x), until |F| = |`eval`(x)| (R residuals, m) is below
/// `goal`, by Levenberg–Marquardt: the Jacobian by one-sided differences
/// that stay feasible ([`difference_point`]; its columns on all cores, one
/// thread in the browser), a damped step
/// ([`lm_step`]) that holds an unknown at a bound it would leave
/// ([`held_at_bounds`]), tried at a few lengths ([`STEP_LENGTHS`]) and,
/// where none lowers |F|, at ten times the damping ([`DAMPING_TRIES`]).
/// The candidates are evaluated as many at a time as there are cores and
/// the first in that order that lowers |F| is taken, so the result is the
/// same on any number of cores. Each candidate is moved onto the feasible
/// shapers ([`project`], times up to `top`); one the exact model cannot
/// run is taken as no better. It ends at the goal, after
/// [`MAX_DESIGN_ITERATIONS`], when no damping lowers |F|, or when three
/// iterations took less than a fifth off it (a design point the unknowns
/// cannot reach, e.g. a hoist that changes the sway's frequency during the
/// slew); the best point found stands. Returns it, F there and the
/// iterations taken.
///
/// Long: one iteration kept in one place, so that its stopping rules read
/// together.
fn refine<const R: usize>(
    start: (Vec<f64>, [f64; R]),
    eval: &Residuals<'_, R>,
    top: f64,
    goal: f64,
) -> Result<(Vec<f64>, [f64; R], usize), ShapingError> {
    let (mut x, mut f) = start;
    let n = x.len() / 2 + 1;
    // The times in periods, so that λ treats the unknowns alike.
    let scale: Vec<f64> = (0..x.len())
        .map(|c| if c < n - 1 { 1.0 } else { top / 1.5 })
        .collect();
    let mut iterations = 0;
    // Lightly damped from the start: undamped Gauss–Newton stalls on some
    // cranes (shaped-stop's exact shaper at 0.8 % of the unshaped).
    let mut lambda = 1e-3;
    let mut history = vec![norm(&f)];
    let at_once = rayon::current_num_threads().max(1);
    while norm(&f) > goal && iterations < MAX_DESIGN_ITERATIONS {
        iterations += 1;
        let columns: Vec<Result<[f64; R], ShapingError>> = (0..x.len())
            .into_par_iter()
            .map(|c| {
                let h = 1e-6 * scale[c];
                let Some((xp, h)) =
                    difference_point(&x, c, h, top).or_else(|| difference_point(&x, c, -h, top))
                else {
                    // Pinned between its neighbours: held ([`lm_step`]).
                    return Ok([0.0; R]);
                };
                let fp = eval(&xp)?;
                Ok(std::array::from_fn(|r| (fp[r] - f[r]) / h))
            })
            .collect();
        let jac = columns.into_iter().collect::<Result<Vec<_>, _>>()?;
        // The candidates in the order they are tried, each with its damping.
        let mut candidates = Vec::new();
        let mut damping = lambda;
        for _ in 0..DAMPING_TRIES {
            if let Some(step) = bounded_step(&jac, &f, &scale, damping, &x, top) {
                for t in STEP_LENGTHS {
                    let mut cand: Vec<f64> = x.iter().zip(&step).map(|(a, d)| a + t * d).collect();
                    project(&mut cand, top);
                    candidates.push((damping, cand));
                }
            }
            damping = damping.max(1e-9) * 10.0;
        }
        let mut accepted = None;
        for group in candidates.chunks(at_once) {
            let tried: Vec<Option<[f64; R]>> = group
                .par_iter()
                .map(|(_, cand)| eval(cand).ok().filter(|fc| norm(fc) < norm(&f)))
                .collect();
            accepted = group
                .iter()
                .zip(tried)
                .find_map(|(c, t)| Some((c.clone(), t?)));
            if accepted.is_some() {
                break;
            }
        }
        let Some(((damping, cand), fc)) = accepted else {
            break;
        };
        x = cand;
        f = fc;
        lambda = damping * 0.1;
        history.push(norm(&f));
        if history.len() > 3 && history[history.len() - 1] > 0.8 * history[history.len() - 4] {
            break;
        }
    }
    Ok((x, f, iterations))
}

/// `x` with unknown `c` moved by `h`, where that is a feasible shaper
/// ([`project`] leaves it as it is): a forward difference must not cross a
/// bound (times out of order make no motion at all).
fn difference_point(x: &[f64], c: usize, h: f64, top: f64) -> Option<(Vec<f64>, f64)> {
    let mut moved = x.to_vec();
    moved[c] += h;
    let mut projected = moved.clone();
    project(&mut projected, top);
    (projected == moved).then_some((moved, h))
}

/// Which unknowns `x` ([`unknowns`]) are at a bound of [`project`] that
/// `step` would take them past: an amplitude at 0 or 1, the first time at
/// 0, the last at `top`. Projecting such a step moves those unknowns back
/// and leaves the others where the unbounded step put them, which need
/// not lower |F| at any length: the step is taken again without them.
fn held_at_bounds(x: &[f64], step: &[f64], top: f64) -> Vec<bool> {
    let n = x.len() / 2 + 1;
    let edge = 2e-9 * top;
    (0..x.len())
        .map(|c| {
            let (v, d) = (x[c], step[c]);
            if c < n - 1 {
                (v <= 0.0 && d < 0.0) || (v >= 1.0 && d > 0.0)
            } else {
                (c == n - 1 && v <= edge && d < 0.0)
                    || (c == x.len() - 1 && v >= top - edge && d > 0.0)
            }
        })
        .collect()
}

/// The damped step of [`lm_step`] with the unknowns it would take past
/// their bounds held ([`held_at_bounds`]).
fn bounded_step<const R: usize>(
    jac: &[[f64; R]],
    f: &[f64; R],
    scale: &[f64],
    lambda: f64,
    x: &[f64],
    top: f64,
) -> Option<Vec<f64>> {
    let free = vec![false; x.len()];
    let step = lm_step(jac, f, scale, lambda, &free)?;
    let held = held_at_bounds(x, &step, top);
    if held.iter().any(|&h| h) {
        lm_step(jac, f, scale, lambda, &held)
    } else {
        Some(step)
    }
}

/// The Levenberg–Marquardt step δ of (JᵀJ + λ diag(JᵀJ)) δ = −Jᵀ F for the
/// columns of `jac` (R residuals each), the unknowns scaled by `scale`,
/// those `held` kept where they are (δ = 0); `None` when the system is
/// singular.
fn lm_step<const R: usize>(
    jac: &[[f64; R]],
    f: &[f64; R],
    scale: &[f64],
    lambda: f64,
    held: &[bool],
) -> Option<Vec<f64>> {
    let n = jac.len();
    let j: Vec<[f64; R]> = jac
        .iter()
        .zip(scale)
        .zip(held)
        .map(|((col, s), &h)| if h { [0.0; R] } else { col.map(|v| v * s) })
        .collect();
    let dot = |a: &[f64; R], b: &[f64; R]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let mut lu = super::linalg::Lu::new(n);
    let m = lu.matrix_mut();
    for r in 0..n {
        for c in 0..n {
            m[r * n + c] = dot(&j[r], &j[c]);
        }
        // A floor under the damping, for unknowns the residuals barely see
        // (and those held, whose rows are then δ = 0).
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

    /// What the axis varies, in words.
    pub fn label(self) -> &'static str {
        match self {
            SensitivityAxis::Length => "cable length",
            SensitivityAxis::RiggingLength => "rigging length",
            SensitivityAxis::HookMass => "hook mass",
        }
    }

    /// The ratio the axis plots, in symbols.
    pub fn ratio_symbol(self) -> &'static str {
        match self {
            SensitivityAxis::Length => "ω / ω_d",
            SensitivityAxis::RiggingLength => "l_r / l_r,d",
            SensitivityAxis::HookMass => "m_h / m_h,d",
        }
    }

    /// The axes a crane has: the cable's, and with a hook block the
    /// rigging's and the hook's.
    pub fn of(params: &Params) -> &'static [SensitivityAxis] {
        if params.has_hook() {
            &Self::ALL
        } else {
            &Self::ALL[..1]
        }
    }

    /// This axis on the crane of `params`, where it has it; else the
    /// cable's (a crane without a hook block has no rigging or hook mass).
    pub fn on(self, params: &Params) -> SensitivityAxis {
        if Self::of(params).contains(&self) {
            self
        } else {
            SensitivityAxis::Length
        }
    }

    /// The part of the ratios [`lo`, `hi`] whose cranes the parameter table
    /// allows around `params`' design point: the cable l_d / ratio² within
    /// its row, the rigging ratio · l_r,d from [`RIGGING_MIN`] to its row's
    /// top, the hook mass ratio · m_h,d up to its row's top.
    pub fn allowed(self, params: &Params, lo: f64, hi: f64) -> (f64, f64) {
        let (min, max) = match self {
            SensitivityAxis::Length => {
                let l_d = params.shaper.length(params.length);
                ((l_d / LENGTH.max).sqrt(), (l_d / LENGTH.min).sqrt())
            }
            SensitivityAxis::RiggingLength => {
                let l_r = params.rigging_length;
                (RIGGING_MIN / l_r, RIGGING_LENGTH.max / l_r)
            }
            SensitivityAxis::HookMass => (0.0, HOOK_MASS.max / params.hook_mass),
        };
        (lo.max(min), hi.min(max))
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

#[cfg(test)]
mod tests {
    use super::*;

    /// ZVD's unknowns with its last two impulses run together, as a
    /// design that merges them leaves them: A_3 = 0, t_3 a gap after t_2.
    fn merged() -> (Vec<f64>, f64) {
        let top = 2.68;
        let t2 = 1.616_128_258_6;
        (vec![0.62, 0.0, t2, t2 + 1e-9 * top], top)
    }

    #[test]
    fn a_difference_never_crosses_a_bound() {
        let (x, top) = merged();
        let h = 1e-6;
        // t_2 forward would pass t_3; backward it stays in order.
        assert!(difference_point(&x, 2, h, top).is_none());
        let (back, step) = difference_point(&x, 2, -h, top).unwrap();
        assert_eq!(step, -h);
        assert!(back[2] < back[3]);
        // t_3 backward would pass t_2; forward it is free.
        assert!(difference_point(&x, 3, -h, top).is_none());
        assert!(difference_point(&x, 3, h, top).is_some());
        // A_3 at 0: up, not down.
        assert!(difference_point(&x, 1, -h, top).is_none());
        assert!(difference_point(&x, 1, h, top).is_some());
    }

    #[test]
    fn a_step_out_through_a_bound_holds_that_unknown() {
        let (x, top) = merged();
        // A_3 pushed below 0 and t_2 later: A_3 held, t_2 free (its bound
        // is t_3, which moves as well).
        let held = held_at_bounds(&x, &[0.1, -0.2, 0.3, 0.3], top);
        assert_eq!(held, [false, true, false, false]);
        // The first time pushed below 0 and the last past the top.
        let held = held_at_bounds(&[0.5, 0.25, 0.0, top], &[0.0, 0.0, -1.0, 1.0], top);
        assert_eq!(held, [false, false, true, true]);
        // A held unknown's step is zero; the others' solve the rest.
        let jac = [[1.0, 0.0], [0.0, 1.0], [1.0, 1.0], [0.5, -0.5]];
        let f = [0.3, -0.2];
        let step = lm_step(&jac, &f, &[1.0; 4], 1e-3, &[false, true, false, false]).unwrap();
        assert_eq!(step[1], 0.0);
        assert!(step.iter().all(|d| d.is_finite()));
    }

    #[test]
    fn the_goal_is_never_below_round_off() {
        let p = Params::paper();
        let size = p.radius + p.length;
        assert_eq!(design_goal(1.0, &p), 1e-5);
        assert_eq!(design_goal(1e-15, &p), ROUND_OFF * size);
    }
}
