//! The paper's step: one Gauss–Legendre step of the spherical pendulum
//! under a prescribed slew with a fixed pivot radius and cable (eqs 12–13),
//! written out for speed ([`SlewNodes::spin_rate`]) and solved by block
//! Gauss–Seidel sweeps from the [`Predictor`]'s guess.

use super::frames;
use super::gauss_legendre::{Nodes, Predictor, B, C, S};
use super::motions::SlewProfile;
use super::params::Params;
use glam::DVec3;

/// Most Gauss–Seidel sweeps of one step before it is split in two.
pub const MAX_ITERATIONS: usize = 40;

/// What one step of the paper's equations gives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stepped {
    /// u and Ω at the step's end (boom axes).
    pub cable: DVec3,
    pub spin: DVec3,
    /// The slew's work on the payload over the step, J.
    pub slew_work: f64,
}

/// One Gauss–Legendre step of size `h` from time `t` of the pendulum
/// (`cable` u, `spin` Ω) under the slew `profile`; `None` if the stage
/// equations did not converge. On success the step's stage derivatives
/// go to `predictor` and the number of sweeps to `sweeps_hint`.
///
/// The stage equations Z_i = h Σ_j a_ij f(y0 + Z_j) are solved by a block
/// Gauss–Seidel iteration: the cable stages are updated first and their new
/// values used at once for the spin stages. The coupling is nearly two-block
/// (u̇ depends mainly on Ω, Ω̇ mainly on u), so each sweep shrinks the error
/// about as much as two plain fixed-point sweeps would: by about 100× at
/// the default step.
///
/// (Long: one step with its stage loops in place; split, the stage arrays
/// would travel between functions in the hottest loop of the program.)
#[allow(clippy::too_many_arguments)] // the step's whole state, passed in the hot loop
pub fn step(
    p: &Params,
    profile: &SlewProfile,
    t: f64,
    h: f64,
    (u0, w0): (DVec3, DVec3),
    predictor: &mut Predictor,
    sweeps_hint: &mut usize,
) -> Option<Stepped> {
    let inv_l = 1.0 / p.length;
    let mut slew = SlewNodes {
        g_over_l: p.gravity * inv_l,
        r_over_l: p.radius * inv_l,
        ..SlewNodes::default()
    };
    let mut euler = false;
    for (i, c) in C.iter().enumerate() {
        let s = profile.state(t + c * h);
        slew.rate2[i] = s.rate * s.rate;
        slew.two_rate[i] = 2.0 * s.rate;
        slew.accel[i] = s.accel;
        euler |= s.accel != 0.0;
    }

    // First guess: the last two steps' stage derivatives extrapolated (see
    // `Predictor`), else f(t_i, y0) at every node.
    let mut untested = 0;
    let (mut zu, mut zw) = match predictor.guess(h) {
        Some(guess) => {
            untested = sweeps_hint.saturating_sub(2);
            guess
        }
        None => {
            let (u, w) = (Nodes::splat(u0), Nodes::splat(w0));
            let (mut fu, mut fw) = (Nodes::default(), Nodes::default());
            w.cross_into(&u, &mut fu);
            slew.spin_rate::<true>(&u, &w, &mut fw);
            (fu.combine(h), fw.combine(h))
        }
    };
    let (mut u, mut w) = (zu.offset(u0), zw.offset(w0));
    let (mut fu, mut fw) = (Nodes::default(), Nodes::default());

    let tol = 4.0 * f64::EPSILON * (1.0 + h * w0.abs().max_element());
    let mut prev_change = f64::INFINITY;
    let mut converged = false;
    for sweep in 0..MAX_ITERATIONS {
        // Cable stages from the current spin stages.
        w.cross_into(&u, &mut fu);
        let z = fu.combine(h);
        let change = if sweep < untested {
            0.0
        } else {
            z.max_abs_diff(&zu)
        };
        zu = z;
        u = zu.offset(u0);
        // Spin stages from the new cable stages.
        if euler {
            slew.spin_rate::<true>(&u, &w, &mut fw);
        } else {
            slew.spin_rate::<false>(&u, &w, &mut fw);
        }
        let z = fw.combine(h);
        if sweep >= untested {
            // Stop when this sweep's change of the cable stages, shrunk by
            // the observed rate of convergence, is below round-off (the next
            // sweep would change nothing), or when round-off stops further
            // progress. The spin stages follow the cable stages (a sweep
            // changes h·Z_w by a few per cent of what it changes Z_u), so
            // they are checked only then. The bar is strict: stopping with
            // a few ulp left measurably biases E_J, step after step.
            let rate = change / prev_change; // 0 on the first test: no estimate yet
            if (change <= tol
                || (rate > 0.0 && rate < 0.5 && change * rate <= 0.1 * tol)
                || (rate >= 1.0 && change < 1e3 * tol))
                && h * z.max_abs_diff(&zw) <= change.max(tol)
            {
                converged = true;
                *sweeps_hint = sweep + 1;
                break;
            }
            prev_change = change;
        }
        zw = z;
        w = zw.offset(w0);
    }
    if !converged {
        return None;
    }
    let u1 = u0 + h * fu.weighted_sum(&B);
    let w1 = w0 + h * fw.weighted_sum(&B);
    if !(u1.is_finite() && w1.is_finite()) {
        return None;
    }
    predictor.push(h, &fu, &fw);
    Some(Stepped {
        cable: u1,
        spin: w1,
        slew_work: h * p.mass * slew.power(&u, &w, p.radius, p.length),
    })
}

/// The slew at the nodes of a step, and the crane per unit cable length.
#[derive(Debug, Clone, Copy, Default)]
pub struct SlewNodes {
    /// φ̇², rad²/s².
    pub rate2: [f64; S],
    /// 2 φ̇, rad/s.
    pub two_rate: [f64; S],
    /// φ̈, rad/s².
    pub accel: [f64; S],
    /// g / l, 1/s².
    pub g_over_l: f64,
    /// R / l.
    pub r_over_l: f64,
}

impl SlewNodes {
    /// Σ b_i P_i/m at the stage values: the power the cable puts into the
    /// payload per unit mass, −M_cable φ̇ / m = R N u_x φ̇ / m (a rigid crane
    /// without drag; [`super::dynamics::dynamics`] in general), N/m = u·a + l|Ω × u|².
    pub fn power(&self, u: &Nodes, w: &Nodes, radius: f64, length: f64) -> f64 {
        let g = self.g_over_l * length;
        let mut sum = 0.0;
        for (i, b) in B.iter().enumerate() {
            let c = DVec3::new(u.x[i], u.y[i], u.z[i]);
            let udot = DVec3::new(w.x[i], w.y[i], w.z[i]).cross(c);
            let rate = 0.5 * self.two_rate[i];
            let from_axis = DVec3::new(0.0, radius, 0.0) + length * c;
            let velocity = length * udot;
            let a = frames::applied_acceleration(g, rate, self.accel[i], from_axis, velocity);
            let tension = frames::tension_per_mass(c, a, velocity, length);
            sum += b * radius * tension * c.x * rate;
        }
        sum
    }

    /// Ω̇ = u × a / l at every node, with a the applied acceleration of
    /// [`frames::applied_acceleration`] and v / l = Ω × u. Written out with two
    /// identities that hold for every u and Ω (not only on the sphere):
    /// u × (u_x, u_y, 0) = −u_z (u × ẑ), and, since u · (Ω × u) = 0, the
    /// Coriolis term u × (−2φ̇ ẑ × v) / l = 2φ̇ u_z (Ω × u). So
    ///
    /// ```text
    /// Ω̇ = (g/l + φ̇² u_z)(−u_y, u_x, 0) + φ̇² R/l (−u_z, 0, u_x) + 2φ̇ u_z (Ω × u)
    ///      + φ̈ (u_x u_z, u_z (R/l + u_y), −u_x² − u_y (R/l + u_y)),
    /// ```
    ///
    /// about half the arithmetic of forming a and crossing it with u.
    /// `EULER` keeps the φ̈ term (false where φ̈ = 0 at every node).
    #[inline(always)]
    pub fn spin_rate<const EULER: bool>(&self, u: &Nodes, w: &Nodes, out: &mut Nodes) {
        for i in 0..S {
            let (ux, uy, uz) = (u.x[i], u.y[i], u.z[i]);
            let vx = w.y[i] * uz - w.z[i] * uy;
            let vy = w.z[i] * ux - w.x[i] * uz;
            let vz = w.x[i] * uy - w.y[i] * ux;
            let s = self.g_over_l + self.rate2[i] * uz;
            let c = self.rate2[i] * self.r_over_l;
            let q = self.two_rate[i] * uz;
            let mut fx = q * vx - s * uy - c * uz;
            let mut fy = q * vy + s * ux;
            let mut fz = q * vz + c * ux;
            if EULER {
                let e = self.accel[i];
                let radial = self.r_over_l + uy;
                fx += e * (ux * uz);
                fy += e * (uz * radial);
                fz -= e * (ux * ux + uy * radial);
            }
            out.x[i] = fx;
            out.y[i] = fy;
            out.z[i] = fz;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The written-out Ω̇ of `SlewNodes::spin_rate` against u × a / l formed
    /// from `frames::applied_acceleration`, at vectors off the sphere.
    #[test]
    fn spin_rate_matches_the_applied_acceleration() {
        let (g, radius, length) = (9.81, 0.492, 0.825);
        let cases = [
            (
                DVec3::new(0.1, -0.2, -0.97),
                DVec3::new(0.3, -0.15, 0.05),
                0.21,
                0.0,
            ),
            (
                DVec3::new(-0.6, 0.5, -0.4),
                DVec3::new(-1.2, 0.7, 2.0),
                1.7,
                0.35,
            ),
            (
                DVec3::new(1.3, 0.2, 0.4),
                DVec3::new(0.0, 0.0, -3.0),
                -0.8,
                -2.5,
            ),
        ];
        for (u, w, rate, accel) in cases {
            let slew = SlewNodes {
                rate2: [rate * rate; S],
                two_rate: [2.0 * rate; S],
                accel: [accel; S],
                g_over_l: g / length,
                r_over_l: radius / length,
            };
            let mut out = Nodes::default();
            slew.spin_rate::<true>(&Nodes::splat(u), &Nodes::splat(w), &mut out);
            let from_axis = DVec3::new(length * u.x, radius + length * u.y, length * u.z);
            let velocity = length * w.cross(u);
            let a = frames::applied_acceleration(g, rate, accel, from_axis, velocity);
            let want = u.cross(a) / length;
            for i in 0..S {
                let got = DVec3::new(out.x[i], out.y[i], out.z[i]);
                assert!(
                    (got - want).length() < 1e-13 * (1.0 + want.length()),
                    "u {u}, Ω {w}: {got} vs {want}"
                );
            }
            if accel == 0.0 {
                let mut without = Nodes::default();
                slew.spin_rate::<false>(&Nodes::splat(u), &Nodes::splat(w), &mut without);
                assert_eq!(without, out);
            }
        }
    }
}
