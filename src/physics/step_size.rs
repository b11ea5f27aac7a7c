//! The step rule: how finely the exact model resolves the motions a user
//! looks at, and what it steps over.
//!
//! * **The payload's sway and the boom's slew** set the step:
//!   [`STEPS_PER_PERIOD`] steps per period of the fastest motion the
//!   pendulum can have ([`sway_period`]: gravity, the slew's centrifugal
//!   and Euler accelerations, the hoist and the trolley, drag).
//! * **A driven boom's own oscillation** (the light boom swinging against
//!   the cable's horizontal stiffness, ω_b = √(g/l + m g R²/(l J)),
//!   [`boom_rate`]) is resolved, at one radian a step, while it is at most
//!   [`STEP_OVER`] times faster than that step resolves; a faster one is
//!   stepped over. Gauss–Legendre is A-stable with |R(iy)| = 1 and
//!   symplectic: the fast oscillation keeps its amplitude and its energy
//!   (a quadratic invariant of the linearised mode, kept to round-off),
//!   only its phase is not followed, and it is small (the torque over J
//!   ω_b²) and invisible at the sway's time scale.
//! * **A stiff drive's decay** (friction, the motor's slope, the speed
//!   loop's gains over J, [`transient_rate`]) is stepped over too, after a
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
//! What each output is accurate to at the default step (`tests/stiff.rs`
//! checks it against runs at a quarter of the step over the machines of
//! the parameter table): the payload's position relative to the boom
//! within 1e-6 of the cable length, the slew angle within 1e-6 rad, the
//! cable tension within 1e-5 of the weight, over 600 s; the cable length
//! (|u| = 1) and, for a uniform slew, the Jacobi integral, to round-off at
//! any step; the energy ledger's residual within 1e-9 m g l.

use super::motions::Motions;
use super::params::Params;

/// Steps per period of the fastest motion of the sway when choosing the
/// default step.
pub const STEPS_PER_PERIOD: f64 = 10.0;

/// A driven boom's oscillation up to this many times faster than the
/// sway's step is resolved (h ω_b ≤ 1); a faster one is stepped over.
pub const STEP_OVER: f64 = 4.0;

/// The first step after t = 0 or a corner of a run whose drive is stepped
/// over, in time constants of its decay (the following steps double).
pub const RAMP_START: f64 = 0.5;

/// The default largest step, s: [`STEPS_PER_PERIOD`] steps per
/// [`sway_period`], shortened to resolve a driven boom's own oscillation
/// ([`boom_rate`]) at one radian a step while that is at most
/// [`STEP_OVER`] times faster.
pub fn default_step(params: &Params, motions: &Motions) -> f64 {
    let h = sway_period(params, motions) / STEPS_PER_PERIOD;
    let fast = boom_rate(params, motions);
    if h * fast > 1.0 && h * fast <= STEP_OVER {
        1.0 / fast
    } else {
        h
    }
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
    let reach = r + l_max;
    let a_max = params.gravity + w * w * reach + profile.peak_accel() * reach + move_accel;
    let v_max = w * reach + move_rate;
    let fastest = (a_max / l).sqrt() + 2.0 * w + (v_max + 2.0 * move_rate) / l + params.drag;
    std::f64::consts::TAU / fastest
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
/// friction's smoothing, over J ([`super::params::Drive::stiffness`]).
/// `None` when the step resolves it (or there is no drive).
pub fn transient_rate(params: &Params, max_step: f64) -> Option<f64> {
    let d = params.drive?;
    let rate = d.stiffness(params.mass, params.radius);
    (rate * max_step > 1.0 && rate.is_finite()).then_some(rate)
}
