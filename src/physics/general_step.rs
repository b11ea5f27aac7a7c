//! The general step: one Gauss–Legendre step of the equations of
//! [`super::dynamics`] (hoisting, trolley travel, drag, a boom driven
//! through its inertia), with the work ledger's powers and a driven boom's
//! angular impulse integrated by the same quadrature.

use super::dynamics::{self, Driven};
use super::gauss_legendre::{Nodes, Predictor, A, B, C, S};
use super::kinematics::{Kinematics, MoveState};
use super::motions::Motions;
use super::params::Params;
use glam::DVec3;

/// What one general step gives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stepped {
    /// u and Ω at the step's end (boom axes).
    pub cable: DVec3,
    pub spin: DVec3,
    /// A driven boom's (φ, φ̇, ∫ rate error) at the step's end.
    pub boom: [f64; 3],
    /// The work of each power over the step, J, in the order of [`super::Work`].
    pub work: [f64; 6],
    /// The angular impulse of the external torques over the step, N·m·s.
    pub impulse: f64,
}

/// One Gauss–Legendre step of size `h` from time `t` of the general
/// equations of [`super::dynamics`] (a moving pivot, a changing cable,
/// drag, a boom `driven` through its inertia) for the state (u, Ω, boom),
/// by the same block Gauss–Seidel iteration as the paper's step (the
/// cable stages, then the rest), from the predictors' guess or f(t_i, y0)
/// at the nodes; the work (and for a driven boom the angular impulse) is
/// integrated by the same quadrature. `None` if the stage equations did
/// not converge.
///
/// (Long: one step with its stage loops in place, as `step`.)
#[allow(clippy::too_many_arguments)] // the step's whole state, passed in the hot loop
pub fn step(
    p: &Params,
    motions: &Motions,
    driven: Option<&Driven>,
    t: f64,
    h: f64,
    (u0, w0, b0): (DVec3, DVec3, [f64; 3]),
    predictor: &mut Predictor,
    boom_predictor: &mut Predictor,
) -> Option<Stepped> {
    let prescribed: [Kinematics; S] = std::array::from_fn(|i| motions.at(t + C[i] * h));
    // Everything but u̇ at node i for the stage values (u, Ω, boom):
    // (Ω̇, boom rates, powers in the order of `Work`, external torque).
    let rest = |i: usize, u: DVec3, w: DVec3, boom: [f64; 3]| {
        let mut k = prescribed[i];
        let (mut drive, mut friction) = (0.0, 0.0);
        let ti = t + C[i] * h;
        if let Some(dr) = driven {
            drive = dr.drive_torque(ti, boom[1], boom[2]);
            friction = dr.friction_torque(boom[1]);
            k.slew = MoveState {
                value: boom[0],
                rate: boom[1],
                accel: 0.0,
            };
        }
        let d = match driven {
            Some(dr) => {
                let (d, accel) = dr.dynamics(drive - friction, &k, p.gravity, p.drag, u, w);
                k.slew.accel = accel;
                d
            }
            None => dynamics::dynamics(&k, p.gravity, p.drag, u, w),
        };
        let m = p.mass;
        let mut power = [
            m * d.slew_power,
            0.0,
            0.0,
            -m * d.drag_power,
            m * d.hoist_power,
            m * d.trolley_power,
        ];
        let (boom_rate, external) = match driven {
            None => ([0.0; 3], 0.0),
            Some(dr) => {
                // The cable's work on the payload and on the boom cancel:
                // the drive and the friction act on the system instead.
                let rate = k.slew.rate;
                power[0] = 0.0;
                power[1] = drive * rate;
                power[2] = friction * rate;
                let reference = dr.reference.state(ti).rate;
                let drag_torque = -m * p.drag * dynamics::axial_momentum_per_mass(&d);
                (
                    [rate, k.slew.accel, reference - rate],
                    drive - friction + drag_torque,
                )
            }
        };
        (d.spin_rate, boom_rate, power, external)
    };
    let mut fu = [w0.cross(u0); S];
    let mut fw = [DVec3::ZERO; S];
    let mut fb = [[0.0; 3]; S];
    let mut fp = [[0.0; 6]; S];
    let mut fh = [0.0; S];
    // First guess: the last two steps' stage derivatives extrapolated, as
    // in `step` (the boom's by a predictor of its own), else f(t_i, y0).
    let guess = predictor.guess(h).zip(boom_predictor.guess(h));
    if guess.is_none() {
        for i in 0..S {
            (fw[i], fb[i], fp[i], fh[i]) = rest(i, u0, w0, b0);
        }
    }
    let combine = |f: &[DVec3; S]| -> [DVec3; S] {
        std::array::from_fn(|i| h * (0..S).map(|j| A[i][j] * f[j]).sum::<DVec3>())
    };
    let combine_boom = |f: &[[f64; 3]; S]| -> [[f64; 3]; S] {
        std::array::from_fn(|i| {
            std::array::from_fn(|c| h * (0..S).map(|j| A[i][j] * f[j][c]).sum::<f64>())
        })
    };
    let max_diff = |a: &[DVec3; S], b: &[DVec3; S]| {
        (0..S).fold(0.0_f64, |m, i| m.max((a[i] - b[i]).abs().max_element()))
    };
    let (mut zu, mut zw, mut zb) = match guess {
        Some(((gu, gw), (gb, _))) => (gu.to_vecs(), gw.to_vecs(), gb.to_boom()),
        None => (combine(&fu), combine(&fw), combine_boom(&fb)),
    };
    let tol = 4.0 * f64::EPSILON * (1.0 + h * w0.abs().max_element());
    let mut prev_change = f64::INFINITY;
    let mut prev_boom = f64::INFINITY;
    let mut converged = false;
    for sweep in 0..2 * super::paper_step::MAX_ITERATIONS {
        let w: [DVec3; S] = std::array::from_fn(|i| w0 + zw[i]);
        let u: [DVec3; S] = std::array::from_fn(|i| u0 + zu[i]);
        fu = std::array::from_fn(|i| w[i].cross(u[i]));
        let z = combine(&fu);
        let change = max_diff(&z, &zu);
        zu = z;
        for i in 0..S {
            let boom = std::array::from_fn(|c| b0[c] + zb[i][c]);
            (fw[i], fb[i], fp[i], fh[i]) = rest(i, u0 + zu[i], w[i], boom);
        }
        let z = combine(&fw);
        let zbn = combine_boom(&fb);
        let boom_change = (0..S)
            .flat_map(|i| (0..3).map(move |c| (i, c)))
            .fold(0.0_f64, |m, (i, c)| m.max((zbn[i][c] - zb[i][c]).abs()));
        let spin_change = h * max_diff(&z, &zw);
        zw = z;
        zb = zbn;
        let rate_of = change / prev_change;
        // The boom's stages converge to round-off, or stop improving there
        // (a drive whose torques nearly cancel leaves a floor of their size).
        let boom_done = boom_change <= 1e3 * tol * (1.0 + boom_scale(&b0, &zb))
            || (sweep > 2 && boom_change >= 0.5 * prev_boom);
        if (change <= tol
            || (rate_of > 0.0 && rate_of < 0.5 && change * rate_of <= 0.1 * tol)
            || (rate_of >= 1.0 && change < 1e3 * tol))
            && spin_change <= change.max(tol)
            && boom_done
        {
            converged = true;
            break;
        }
        prev_change = change;
        prev_boom = boom_change;
    }
    if !converged {
        return None;
    }
    let sum = |f: &[DVec3; S]| (0..S).map(|i| B[i] * f[i]).sum::<DVec3>();
    let quad = |f: &[f64; S]| h * (0..S).map(|i| B[i] * f[i]).sum::<f64>();
    let u1 = u0 + h * sum(&fu);
    let w1 = w0 + h * sum(&fw);
    let b1: [f64; 3] =
        std::array::from_fn(|c| b0[c] + h * (0..S).map(|i| B[i] * fb[i][c]).sum::<f64>());
    let work: [f64; 6] = std::array::from_fn(|c| h * (0..S).map(|i| B[i] * fp[i][c]).sum::<f64>());
    let impulse = quad(&fh);
    if !(u1.is_finite()
        && w1.is_finite()
        && work.iter().all(|v| v.is_finite())
        && b1.iter().all(|v| v.is_finite()))
    {
        return None;
    }
    predictor.push(h, &Nodes::from_vecs(&fu), &Nodes::from_vecs(&fw));
    let fb = Nodes::from_boom(&fb);
    boom_predictor.push(h, &fb, &fb);
    Some(Stepped {
        cable: u1,
        spin: w1,
        boom: b1,
        work,
        impulse,
    })
}

/// The size of a driven boom's state and its stage increments (rad, rad/s),
/// against which their convergence is judged.
fn boom_scale(b0: &[f64; 3], zb: &[[f64; 3]; S]) -> f64 {
    let mut m: f64 = 0.0;
    for c in 0..3 {
        let stages = zb.iter().fold(0.0_f64, |a, z| a.max(z[c].abs()));
        m = m.max(b0[c].abs() + stages);
    }
    m
}
