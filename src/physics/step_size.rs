//! The step rule: how finely the exact model resolves the motions a user
//! looks at, and what it steps over.
//!
//! * **The payload's sway and the boom's slew** set the step:
//!   [`STEPS_PER_PERIOD`] steps per period of the fastest motion the
//!   pendulum can have ([`sway_period`]: gravity, the slew's centrifugal
//!   and Euler accelerations, the hoist and the trolley, drag).
//! * **A sway pumped past that bound** (a swinging load hoisted in: its
//!   angular momentum about the tip is kept as the cable shortens, so its
//!   angular rate grows as 1/l², faster than the slew's speed bounds):
//!   the steps follow the sway's angular rate as it is, at most
//!   [`SWAY_RADIANS_PER_STEP`] a step, judged after each step
//!   ([`super::ExactModel`]); the default step's equal steps resume where
//!   the sway is slow again.
//! * **A driven boom's own oscillation** (the light boom swinging against
//!   the cable's horizontal stiffness, ω_b = √(g/l + m g R²/(l J)),
//!   [`boom_rate`]) is resolved, at [`RADIANS_PER_STEP`], while it is at
//!   most [`STEP_OVER`] times faster than that step resolves; a faster one
//!   is stepped over. Gauss–Legendre is A-stable with |R(iy)| = 1 and
//!   symplectic: the fast oscillation keeps its amplitude and its energy
//!   (a quadratic invariant of the linearised mode, kept to round-off),
//!   only its phase is not followed, and it is small (the torque over J
//!   ω_b²) and invisible at the sway's time scale.
//! * **A hook block's second mode** (the hook swinging against the
//!   payload, ω2 of the double pendulum, [`hook_rate`]) is resolved the
//!   same way while it is at most [`STEP_OVER`] times faster; a faster one
//!   (a light hook on short rigging, bouncing between cable and slings
//!   while the payload hardly moves in it) is stepped over.
//! * **The wind**: its drag's rate joins the sway's fastest motion, a gust
//!   is resolved by at least [`STEPS_PER_GUST`] steps (and its two ends
//!   are step boundaries), and turbulence faster than the step is
//!   averaged by the step's nodes.
//! * **A drive's decay** (friction, the motor's slope, the speed loop's
//!   gains over J, [`transient_rate`]) is resolved the same way while it
//!   is at most [`STEP_OVER`] times faster; a stiffer one is stepped over
//!   too, after a
//!   **ramp**: from t = 0 and from each corner of the motions the steps
//!   start at half its time constant and double ([`RAMP_START`]), so the
//!   transient it damps is resolved before the steps grow. (Gauss–Legendre
//!   is not L-stable: R(−∞) = 1, so a decay stepped over from off its slow
//!   manifold would not decay.) On the slow manifold the collocation
//!   polynomial follows the quasi-static motion at any step.
//!
//! The stage equations of a stepped-over mode are stiff; the
//! [`super::stage_solver`] solves them by simplified Newton.
//!
//! What each output is accurate to at the default step, measured against
//! runs at a quarter of the step over 600 s on machines drawn from the
//! parameter table (`tests/stiff.rs` checks these bounds; `examples/
//! random_machines.rs` draws them):
//!
//! * **A prescribed slew** (the paper's crane, start–stop slews, operator
//!   tracks, with hoisting, trolley travel and drag): the payload's
//!   position relative to the boom within 1e-6 of the cable length, the
//!   cable tension within 1e-6 of the weight (200 drawn machines: 1.5e-7
//!   and 1.5e-7).
//! * **A driven boom**: the same sway and slew resolution while its drive
//!   stays within its torque limit; where a speed drive's reference asks
//!   for more acceleration than its torque limit gives, the drive leaves
//!   and re-enters the limit through the tanh of its gain (k_p e against
//!   M_max) in about one step, and the step does not resolve that turn:
//!   the payload's position is then within 1e-2 of the cable length, the
//!   slew angle within 1e-2 rad and the tension within 1e-2 of the weight
//!   (200 drawn machines: 7.8e-3, 2.5e-3 and 8.0e-3; below 1e-4 without
//!   such saturation). Output times are step boundaries, so a finer
//!   output step (`simulate --dt`) resolves it.
//! * **A hook block and the wind** (`tests/hook_wind.rs`): the payload
//!   within 1e-6 of l + l_r and the tension within 1e-6 (heavy-hook
//!   1.8e-7 and 1.5e-8; tower-crane-wind with its gust 1.9e-9 and 5.0e-9);
//!   with turbulence within 1e-4 (tower-crane-wind 5.0e-5 and 1.9e-5: the
//!   wind's content above the step's Nyquist frequency is sampled at the
//!   nodes, differently at a quarter step).
//! * **A sway pumped past the bound** (`tests/stiff.rs`, a 4 kg load
//!   hoisted from 30 m to 0.2 m under a tower crane's hard start, circling
//!   the tip at 330 rad/s): the payload within 1e-6 of the cable length
//!   (7e-7), the ledger at round-off (2e-11 of its largest entry; the
//!   default step alone missed by 4e-7 and 7.5e-3 of l).
//! * **At any step**: the cable length (|u| = 1) to round-off (1e-12),
//!   for a uniform slew the Jacobi integral, and the energy ledger's
//!   residual within 1e-9 of m g l or of the ledger's largest work term
//!   where a strong drive moves more energy through the boom.

use super::motions::Motions;
use super::params::Params;

/// Steps per period of the fastest motion of the sway when choosing the
/// default step.
pub const STEPS_PER_PERIOD: f64 = 10.0;

/// The most the payload's sway turns in one step where it is faster than
/// the default step's a priori bound ([`sway_period`]) allows, rad: a
/// swinging load hoisted in, whose speed relative to the tip grows as the
/// cable shortens (its angular momentum about the tip is kept, so its
/// angular rate grows as 1/l², past what the slew's speed bounds). The
/// steps then follow the sway's angular rate |Ω| (with a hook block, the
/// payload's speed relative to the tip over l + l_r), judged after each
/// step: 20 steps a turn, where the stage solver's sweeps still converge
/// quickly.
pub const SWAY_RADIANS_PER_STEP: f64 = std::f64::consts::TAU / 20.0;

/// A driven boom's oscillation or decay up to this many times faster than
/// the sway's step resolves is resolved ([`RADIANS_PER_STEP`]); a faster
/// one is stepped over.
pub const STEP_OVER: f64 = 4.0;

/// How finely a boom's own mode is resolved where it is: h ω ≤ 2, three
/// steps a period of an oscillation (Gauss–Legendre's phase error there is
/// about 4e-8 (h ω)⁹ = 2e-5 rad a step, on a mode whose amplitude is the
/// drive's torque over J ω_b²).
pub const RADIANS_PER_STEP: f64 = 2.0;

/// The first step after t = 0 or a corner of a run whose drive is stepped
/// over, in time constants of its decay (the following steps double).
pub const RAMP_START: f64 = 0.5;

/// Steps per gust: a 1 − cos gust's duration is at least this many steps.
pub const STEPS_PER_GUST: f64 = 8.0;

/// The default largest step, s: [`STEPS_PER_PERIOD`] steps per
/// [`sway_period`], shortened to resolve a driven boom's own oscillation
/// ([`boom_rate`]), its drive's decay (friction, the motor's slope, the
/// speed loop) and a hook block's second mode ([`hook_rate`]) at
/// [`RADIANS_PER_STEP`] while they are at most [`STEP_OVER`] times
/// faster, and to [`STEPS_PER_GUST`] steps over a gust.
pub fn default_step(params: &Params, motions: &Motions) -> f64 {
    let mut h = sway_period(params, motions) / STEPS_PER_PERIOD;
    if params.wind.has_gust() && params.wind.loads() {
        h = h.min(params.wind.gust_duration / STEPS_PER_GUST);
    }
    // The boom's own modes the step still resolves, at RADIANS_PER_STEP.
    let drive = params
        .drive
        .map_or(0.0, |d| d.stiffness(params.mass, params.radius));
    let resolved = RADIANS_PER_STEP;
    [
        boom_rate(params, motions),
        drive,
        hook_rate(params, motions),
    ]
    .into_iter()
    .filter(|&fast| h * fast > resolved && h * fast <= resolved * STEP_OVER)
    .fold(h, |h, fast| h.min(resolved / fast))
}

/// The period of the fastest motion the pendulum can have, s: 2π over
/// √(a_max / l) + 2 φ̇_max + v_max / l, with a_max bounding gravity plus the
/// centrifugal and Euler accelerations at the payload, and v_max = φ̇_max (R + l)
/// bounding its speed relative to the boom (for a uniform slew this follows
/// from the Jacobi integral, E_J(0) = −g l).
///
/// With hoisting and trolley travel the shortest cable and the largest
/// radius count, the moves' accelerations join a_max and their rates v_max
/// (and twice the hoist rate over l, the rate the cable's own speed turns
/// it at), and drag adds its rate c. A driven boom's rate is bounded by the
/// faster of its reference and its motor's no-load rate.
pub fn sway_period(params: &Params, motions: &Motions) -> f64 {
    let profile = &motions.slew;
    let (l, l_max, r, move_rate, move_accel) = motions.extremes();
    let w = params.drive.map_or(profile.peak_rate(), |d| {
        profile.peak_rate().max(d.no_load_rate)
    });
    let reach = r + l_max + params.rigging_length;
    let a_max = params.gravity + w * w * reach + profile.peak_accel() * reach + move_accel;
    let v_max = w * reach + move_rate;
    let air = params.wind.rate(params.mass, v_max);
    let fastest = (a_max / l).sqrt() + 2.0 * w + (v_max + 2.0 * move_rate) / l + params.drag + air;
    std::f64::consts::TAU / fastest
}

/// A hook block's second sway mode, rad/s (0 without one): the double
/// pendulum's ω2 at the shortest cable of the run
/// ([`super::shaper::pendulum_modes`]).
pub fn hook_rate(params: &Params, motions: &Motions) -> f64 {
    if !params.has_hook() {
        return 0.0;
    }
    let (l, _, _, _, _) = motions.extremes();
    let p = params;
    super::shaper::pendulum_modes(p.gravity, l, p.rigging_length, p.hook_mass, p.mass).1
}

/// A driven boom's own oscillation, rad/s (0 for a prescribed slew): the
/// boom of inertia J against the horizontal stiffness of the cable at the
/// tip, m g R²/l, with the pendulum's own g/l: √(g/l + m g R²/(l J)), at
/// the shortest cable and the largest radius of the run.
pub fn boom_rate(params: &Params, motions: &Motions) -> f64 {
    let Some(d) = params.drive else {
        return 0.0;
    };
    let (l, _, r, _, _) = motions.extremes();
    let g = params.gravity;
    (g / l + params.mass * g * r * r / (l * d.inertia)).sqrt()
}

/// The rate at which a stiff drive damps the boom's motion, 1/s, when the
/// default step steps over it (its ramp's time constant is the inverse):
/// friction, the motor's slope or the speed loop's gains, and the Coulomb
/// friction's smoothing, over J ([`super::params::Drive::stiffness`]); and
/// for a speed drive the rate at which its rate error crosses the band where
/// the torque limit's tanh turns (k_p e ≈ M_max) when the reference
/// accelerates, a_ref k_p / M_max. `None` when the step resolves both (or
/// there is no drive).
pub fn transient_rate(params: &Params, motions: &Motions, max_step: f64) -> Option<f64> {
    let d = params.drive?;
    let mut rate = d.stiffness(params.mass, params.radius);
    if d.kind == super::params::DriveKind::Speed {
        let (kp, _) = d.gains(params.mass, params.radius);
        rate = rate.max(motions.reference.peak_accel() * kp / d.torque_limit);
    }
    (rate * max_step > 1.0 && rate.is_finite()).then_some(rate)
}
