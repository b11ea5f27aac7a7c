//! The default step: how finely the exact model resolves the fastest
//! motion a run can have.

use super::motions::Motions;
use super::params::Params;

/// Steps per period of the fastest natural motion when choosing the default step.
pub const STEPS_PER_PERIOD: f64 = 10.0;

/// The default largest step, s: [`STEPS_PER_PERIOD`] steps per
/// [`fastest_period`].
pub fn default_step(params: &Params, motions: &Motions) -> f64 {
    fastest_period(params, motions) / STEPS_PER_PERIOD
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
/// it at), and drag adds its rate c.
pub fn fastest_period(params: &Params, motions: &Motions) -> f64 {
    let profile = &motions.slew;
    let (l, l_max, r, move_rate, move_accel) = motions.extremes();
    // A driven boom: its rate is bounded by the faster of the reference and
    // the motor's no-load rate.
    let w = params.drive.map_or(profile.peak_rate(), |d| {
        profile.peak_rate().max(d.no_load_rate)
    });
    let reach = r + l_max;
    let a_max = params.gravity + w * w * reach + profile.peak_accel() * reach + move_accel;
    let v_max = w * reach + move_rate;
    // A driven boom's own rate: friction, the motor's slope and the speed
    // loop over the inertia they act on (J + m R²).
    let drive_rate = params.drive.map_or(0.0, |d| d.stiffness(params.mass, r));
    let fastest =
        (a_max / l).sqrt() + 2.0 * w + (v_max + 2.0 * move_rate) / l + params.drag + drive_rate;
    std::f64::consts::TAU / fastest
}
