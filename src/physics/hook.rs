//! The hook block as a second mass: a double pendulum on a moving pivot
//! (PHYSICS.md, "the hook block and the wind").
//!
//! The hoist cable of length l(t) runs from the tip B to the hook block, a
//! point mass m_h; the rigging of fixed length l_r runs from the hook to
//! the payload's mass point (mass m). Both are inextensible.
//!
//! # Equations
//!
//! The state is two unit vectors and their angular velocities relative to
//! the boom, in boom axes: u1, Ω1 along the cable (tip → hook) and u2, Ω2
//! along the rigging (hook → payload), with u̇ᵢ = Ωᵢ × uᵢ. From O2,
//!
//! ```text
//! ρ_h = (0, R, 0) + l u1,          v_h = Ṙ ŷ + l̇ u1 + l u̇1,
//! ρ_p = ρ_h + l_r u2,              v_p = v_h + l_r u̇2,
//! ```
//!
//! velocities relative to the boom. With αᵢ = Ω̇ᵢ × uᵢ (so üᵢ = αᵢ −
//! |u̇ᵢ|² uᵢ while Ωᵢ ⊥ uᵢ), the boom-frame accelerations are
//!
//! ```text
//! a_h = R̈ ŷ + l̈ u1 + 2 l̇ u̇1 + l (α1 − |u̇1|² u1),   a_p = a_h + l_r (α2 − |u̇2|² u2).
//! ```
//!
//! The cable pulls the hook towards the tip, −N1 u1; the rigging pulls the
//! hook towards the payload, +N2 u2, and the payload towards the hook,
//! −N2 u2. With g(ρ, v) gravity plus the inertia forces of eq 12 at each
//! mass ([`frames::applied_acceleration`]), c the linear drag and f_w the
//! wind's force per unit mass (both on the payload only), Newton's law for
//! each mass, divided by its mass, reads (μ = m_h/m)
//!
//! ```text
//! l α1             = q_h − n1 u1 + n2 u2,
//! l α1 + l_r α2    = q_p − μ n2 u2,
//! q_h = g(ρ_h, v_h) − R̈ ŷ − l̈ u1 − 2 l̇ u̇1 + l |u̇1|² u1,
//! q_p = g(ρ_p, v_p) − c v_p,in + f_w − R̈ ŷ − l̈ u1 − 2 l̇ u̇1 + l |u̇1|² u1 + l_r |u̇2|² u2,
//! ```
//!
//! with nᵢ = Nᵢ/m_h. The constraints α1 · u1 = 0 and α2 · u2 = 0 (each
//! length fixed) give the tensions from one 2 × 2 system (c12 = u1 · u2,
//! s1 = q_h · u1, s2 = (q_p − q_h) · u2):
//!
//! ```text
//!   n1 − c12 n2         = s1,
//! −c12 n1 + (1 + μ) n2  = s2,     det = 1 + μ − c12² ≥ μ > 0,
//! ```
//!
//! and then, since Ω̇ᵢ = uᵢ × αᵢ (Ω̇ᵢ ⊥ uᵢ),
//!
//! ```text
//! Ω̇1 = u1 × (q_h + n2 u2) / l,      Ω̇2 = u2 × (q_p − q_h + n1 u1) / l_r.
//! ```
//!
//! |uᵢ|² and Ωᵢ · uᵢ are quadratic invariants of these equations (u̇ᵢ = Ωᵢ
//! × uᵢ, Ω̇ᵢ ⊥ uᵢ), so the Gauss–Legendre method keeps both lengths to
//! round-off at any step. At rest, hanging, q_h = q_p = −g ẑ and c12 = 1:
//! N1 = (m + m_h) g, N2 = m g.
//!
//! # A driven boom
//!
//! The slew's acceleration φ̈ enters the inertia forces as −φ̈ ẑ × ρ =
//! φ̈ E(ρ), E(ρ) = (ρ_y, −ρ_x, 0), linearly: q_h, q_p gain φ̈ E(ρ_h), φ̈
//! E(ρ_p), and n1 = n1⁰ + φ̈ n1′. The boom's J φ̈ = M_d − M_f + M_cable,
//! M_cable = −R N1 u1_x, is then linear in φ̈:
//!
//! ```text
//! φ̈ (J + m_h R u1_x n1′) = M_d − M_f − m_h R u1_x n1⁰,
//! n1′ = [(1 + μ) E(ρ_h)·u1 + c12 (E(ρ_p) − E(ρ_h))·u2] / det.
//! ```
//!
//! Hanging still (c12 = 1) the bracket is J + (m + m_h) R² u1_x²: the
//! single pendulum's J + m R² u_x² with the two masses.
//!
//! # Energy
//!
//! The rigging's forces are internal (it keeps its length) and do no net
//! work; the cable's force on the hook does −N1 u1 · v_h,in, which splits as
//! for the single pendulum into the slewing boom's, the hoist's and the
//! trolley's powers with N1, and the air does −m c |v_p,in|² + m f_w · v_p,in
//! on the payload:
//!
//! ```text
//! d/dt [½ m |v_p,in|² + m g z_p + ½ m_h |v_h,in|² + m_h g z_h]
//!   = −M_cable φ̇ − N1 l̇ − N1 Ṙ u1_y − m c |v_p,in|² + m f_w · v_p,in.
//! ```

use super::air::Air;
use super::dynamics::{self, wind_force};
use super::frames;
use super::kinematics::Kinematics;
use super::params::Params;
use glam::DVec3;

/// The hook block and the rigging of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rigging {
    /// The rigging's length l_r, m.
    pub length: f64,
    /// The hook's mass over the payload's, μ = m_h/m.
    pub hook_ratio: f64,
}

impl Rigging {
    /// The rigging of `params`, if it has a hook block.
    pub fn of(params: &Params) -> Option<Self> {
        params.has_hook().then(|| Rigging {
            length: params.rigging_length,
            hook_ratio: params.hook_mass / params.mass,
        })
    }
}

/// The state of the double pendulum: the cable's and the rigging's unit
/// vectors and angular velocities relative to the boom, boom axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HookState {
    pub cable: DVec3,
    pub spin: DVec3,
    pub rigging: DVec3,
    pub rigging_spin: DVec3,
}

/// What the equations give at one state, per unit payload mass where a
/// force or an energy is meant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HookDynamics {
    /// Ω̇1 and Ω̇2, 1/s².
    pub spin_rate: DVec3,
    pub rigging_spin_rate: DVec3,
    /// The hook from O2 (m), its velocity relative to the boom and its
    /// inertial velocity (m/s), boom axes.
    pub hook: DVec3,
    pub hook_velocity: DVec3,
    pub hook_inertial_velocity: DVec3,
    /// The payload from O2 (m), its velocities (m/s), boom axes.
    pub from_axis: DVec3,
    pub velocity: DVec3,
    pub inertial_velocity: DVec3,
    /// N1/m and N2/m, m/s²: the hoist cable's and the rigging's tensions
    /// per unit payload mass.
    pub hoist_tension: f64,
    pub rigging_tension: f64,
    /// φ̈, rad/s² (the prescribed one, or a driven boom's).
    pub slew_accel: f64,
    /// M_cable/m = −R (N1/m) u1_x, m²/s².
    pub cable_moment: f64,
    /// The powers per unit payload mass, W/kg: the slewing boom's, the
    /// hoist's, the trolley's, the linear drag's (≤ 0) and the wind's.
    pub slew_power: f64,
    pub hoist_power: f64,
    pub trolley_power: f64,
    pub drag_power: f64,
    pub wind_power: f64,
    /// The wind's force per unit payload mass, boom axes, m/s².
    pub wind_force: DVec3,
}

/// A driven boom's side of the equations: its net torque M_d − M_f and its
/// inertia J, both per unit payload mass (m²/s², m²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoomLoad {
    pub torque: f64,
    pub inertia: f64,
}

/// E(ρ) = (ρ_y, −ρ_x, 0): the Euler acceleration −φ̈ ẑ × ρ per unit φ̈.
#[inline(always)]
fn euler(rho: DVec3) -> DVec3 {
    DVec3::new(rho.y, -rho.x, 0.0)
}

/// The equations of the module doc at time `k` for the state `s`;
/// `gravity` g (m/s²), `drag` c (1/s), `air` the wind. With `boom` the
/// slew is driven and k's slew acceleration is ignored: φ̈ is solved with
/// the tensions.
#[inline]
pub fn hook_dynamics(
    k: &Kinematics,
    gravity: f64,
    drag: f64,
    air: &Air,
    rig: &Rigging,
    s: &HookState,
    boom: Option<BoomLoad>,
) -> HookDynamics {
    let (l, lr, mu) = (k.length.value, rig.length, rig.hook_ratio);
    let (ldot, rate) = (k.length.rate, k.slew.rate);
    let accel = if boom.is_some() { 0.0 } else { k.slew.accel };
    let (u1, u2) = (s.cable, s.rigging);
    let (u1dot, u2dot) = (s.spin.cross(u1), s.rigging_spin.cross(u2));
    let hook = DVec3::new(0.0, k.radius.value, 0.0) + l * u1;
    let hook_velocity = DVec3::new(0.0, k.radius.rate, 0.0) + ldot * u1 + l * u1dot;
    let from_axis = hook + lr * u2;
    let velocity = hook_velocity + lr * u2dot;
    let spun = |rho: DVec3| rate * DVec3::new(-rho.y, rho.x, 0.0);
    let hook_inertial_velocity = hook_velocity + spun(hook);
    let inertial_velocity = velocity + spun(from_axis);
    let wind = wind_force(air, k.slew.value, inertial_velocity);
    // The cable's own motion, shared by both masses.
    let carried = DVec3::new(0.0, k.radius.accel, 0.0) + k.length.accel * u1 + 2.0 * ldot * u1dot
        - l * u1dot.length_squared() * u1;
    let q_h = frames::applied_acceleration(gravity, rate, accel, hook, hook_velocity) - carried;
    let q_p = frames::applied_acceleration(gravity, rate, accel, from_axis, velocity)
        - drag * inertial_velocity
        + wind
        - carried
        + lr * u2dot.length_squared() * u2;
    let c12 = u1.dot(u2);
    let det = 1.0 + mu - c12 * c12;
    let tensions = |q_h: DVec3, q_p: DVec3| {
        let (s1, s2) = (q_h.dot(u1), (q_p - q_h).dot(u2));
        (((1.0 + mu) * s1 + c12 * s2) / det, (s2 + c12 * s1) / det)
    };
    let (mut q_h, mut q_p) = (q_h, q_p);
    let (mut n1, mut n2) = tensions(q_h, q_p);
    let r = k.radius.value;
    let slew_accel = match boom {
        None => accel,
        Some(b) => {
            let (e_h, e_p) = (euler(hook), euler(from_axis));
            let (dn1, dn2) = tensions(e_h, e_p);
            let phi_ddot = (b.torque - mu * r * u1.x * n1) / (b.inertia + mu * r * u1.x * dn1);
            q_h += phi_ddot * e_h;
            q_p += phi_ddot * e_p;
            n1 += phi_ddot * dn1;
            n2 += phi_ddot * dn2;
            phi_ddot
        }
    };
    let spin_rate = u1.cross(q_h + n2 * u2) / l;
    let rigging_spin_rate = u2.cross(q_p - q_h + n1 * u1) / lr;
    let hoist_tension = mu * n1;
    let cable_moment = -r * hoist_tension * u1.x;
    HookDynamics {
        spin_rate,
        rigging_spin_rate,
        hook,
        hook_velocity,
        hook_inertial_velocity,
        from_axis,
        velocity,
        inertial_velocity,
        hoist_tension,
        rigging_tension: mu * n2,
        slew_accel,
        cable_moment,
        slew_power: -cable_moment * rate,
        hoist_power: -hoist_tension * ldot,
        trolley_power: -hoist_tension * k.radius.rate * u1.y,
        drag_power: -drag * inertial_velocity.length_squared(),
        wind_power: wind.dot(inertial_velocity),
        wind_force: wind,
    }
}

impl HookDynamics {
    /// The power put into the system per unit payload mass, W/kg.
    pub fn power(&self) -> f64 {
        self.slew_power + self.hoist_power + self.trolley_power + self.drag_power + self.wind_power
    }

    /// The energy per unit payload mass, m²/s²: the payload's ½|v|² + g z
    /// and μ times the hook's; and its kinetic part.
    pub fn energy_per_mass(&self, gravity: f64, hook_ratio: f64) -> (f64, f64) {
        let kinetic = 0.5 * self.inertial_velocity.length_squared()
            + 0.5 * hook_ratio * self.hook_inertial_velocity.length_squared();
        let potential = gravity * (self.from_axis.z + hook_ratio * self.hook.z);
        (kinetic + potential, kinetic)
    }

    /// The angular momentum about the slewing axis per unit payload mass,
    /// m²/s: (ρ_p × v_p,in)_z + μ (ρ_h × v_h,in)_z.
    pub fn axial_momentum_per_mass(&self, hook_ratio: f64) -> f64 {
        let z = |rho: DVec3, v: DVec3| rho.x * v.y - rho.y * v.x;
        z(self.from_axis, self.inertial_velocity)
            + hook_ratio * z(self.hook, self.hook_inertial_velocity)
    }

    /// The moment of the air's forces on the payload about the slewing
    /// axis per unit payload mass, m²/s²: (ρ_p × (f_w − c v_p,in))_z.
    pub fn air_moment(&self, drag: f64) -> f64 {
        dynamics::axial_moment(
            self.from_axis,
            self.wind_force - drag * self.inertial_velocity,
        )
    }
}

/// The small-sway angular frequencies (ω1, ω2) of the double pendulum
/// hanging from a fixed pivot, rad/s: [`super::shaper::pendulum_modes`]
/// (the shaper designs at them).
pub use super::shaper::pendulum_modes as modes;

/// The static equilibrium under a horizontal force per unit payload mass
/// `force` (boom axes, m/s²) on the payload: the rigging along m g + F, the
/// cable along (m + m_h) g + F (PHYSICS.md, "start in the wind"), as unit
/// vectors (cable, rigging) from the tip and from the hook.
pub fn hanging(gravity: f64, hook_ratio: f64, force: DVec3) -> (DVec3, DVec3) {
    let rigging = (force - DVec3::new(0.0, 0.0, gravity)).normalize();
    let cable = (force - DVec3::new(0.0, 0.0, (1.0 + hook_ratio) * gravity)).normalize();
    (cable, rigging)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::MoveState;

    fn states() -> Vec<(Kinematics, HookState)> {
        let m = |value: f64, rate: f64, accel: f64| MoveState { value, rate, accel };
        (0..30)
            .map(|i| {
                let x = f64::from(i);
                let unit =
                    |a: f64, b: f64| DVec3::new(a.sin(), b.cos(), -1.2 - 0.3 * a.cos()).normalize();
                let (u1, u2) = (unit(0.7 * x, 1.3 * x), unit(0.4 * x + 1.0, 0.9 * x));
                let perp = |w: DVec3, u: DVec3| w - w.dot(u) * u;
                let k = Kinematics {
                    slew: m(0.1 * x, 0.3 * (0.2 * x).sin(), 0.05 * (0.3 * x).cos()),
                    length: m(0.5 + 0.1 * x, 0.02 * (0.4 * x).sin(), 0.01 * x.cos()),
                    radius: m(1.0 + 0.05 * x, 0.03 * (0.6 * x).cos(), 0.02 * x.sin()),
                };
                let s = HookState {
                    cable: u1,
                    spin: perp(DVec3::new(0.4 * (0.9 * x).cos(), -0.3, 0.2), u1),
                    rigging: u2,
                    rigging_spin: perp(DVec3::new(-0.2, 0.5 * (0.3 * x).sin(), 0.1), u2),
                };
                (k, s)
            })
            .collect()
    }

    /// Newton's law for each mass holds with the tensions found, and both
    /// constraints' accelerations vanish: an independent check of the 2 × 2
    /// solve (a wrong sign in it breaks one of these).
    #[test]
    fn each_mass_obeys_newton_with_the_tensions() {
        let air = Air {
            coefficient: 0.03,
            wind: [4.0, 1.0],
        };
        let rig = Rigging {
            length: 0.7,
            hook_ratio: 0.4,
        };
        for (k, s) in states() {
            for boom in [
                None,
                Some(BoomLoad {
                    torque: 0.3,
                    inertia: 2.0,
                }),
            ] {
                let d = hook_dynamics(&k, 9.81, 0.05, &air, &rig, &s, boom);
                let (u1, u2) = (s.cable, s.rigging);
                let (u1dot, u2dot) = (s.spin.cross(u1), s.rigging_spin.cross(u2));
                let u1ddot = d.spin_rate.cross(u1) + s.spin.cross(u1dot);
                let u2ddot = d.rigging_spin_rate.cross(u2) + s.rigging_spin.cross(u2dot);
                let (l, ld, ldd) = (k.length.value, k.length.rate, k.length.accel);
                let a_h =
                    DVec3::new(0.0, k.radius.accel, 0.0) + ldd * u1 + 2.0 * ld * u1dot + l * u1ddot;
                let a_p = a_h + rig.length * u2ddot;
                let g =
                    |rho, v| frames::applied_acceleration(9.81, k.slew.rate, d.slew_accel, rho, v);
                let mu = rig.hook_ratio;
                // m_h a_h = m_h g − N1 u1 + N2 u2, per unit payload mass.
                let hook_residual = mu * a_h - mu * g(d.hook, d.hook_velocity)
                    + d.hoist_tension * u1
                    - d.rigging_tension * u2;
                let payload_residual =
                    a_p - g(d.from_axis, d.velocity) + 0.05 * d.inertial_velocity - d.wind_force
                        + d.rigging_tension * u2;
                assert!(hook_residual.length() < 1e-10, "{hook_residual}");
                assert!(payload_residual.length() < 1e-10, "{payload_residual}");
                if let Some(b) = boom {
                    // J φ̈ = torque + M_cable.
                    let r = b.inertia * d.slew_accel - b.torque - d.cable_moment;
                    assert!(r.abs() < 1e-10, "{r}");
                }
            }
        }
    }

    /// At rest, hanging: N1 = (m + m_h) g, N2 = m g.
    #[test]
    fn hanging_still_the_cable_carries_both_masses() {
        let k = Kinematics {
            length: MoveState::at_rest(2.0),
            radius: MoveState::at_rest(3.0),
            ..Kinematics::default()
        };
        let rig = Rigging {
            length: 1.5,
            hook_ratio: 0.25,
        };
        let down = DVec3::new(0.0, 0.0, -1.0);
        let s = HookState {
            cable: down,
            spin: DVec3::ZERO,
            rigging: down,
            rigging_spin: DVec3::ZERO,
        };
        let d = hook_dynamics(&k, 9.81, 0.0, &Air::STILL, &rig, &s, None);
        assert!((d.hoist_tension - 1.25 * 9.81).abs() < 1e-12);
        assert!((d.rigging_tension - 9.81).abs() < 1e-12);
        assert!(d.spin_rate.length() < 1e-15 && d.rigging_spin_rate.length() < 1e-15);
    }

    /// Equal masses and lengths: (g/l)(2 ∓ √2).
    #[test]
    fn the_modes_of_equal_masses_and_lengths() {
        let (w1, w2) = modes(9.81, 2.0, 2.0, 5.0, 5.0);
        let s2 = std::f64::consts::SQRT_2;
        assert!((w1 * w1 - 9.81 / 2.0 * (2.0 - s2)).abs() < 1e-12);
        assert!((w2 * w2 - 9.81 / 2.0 * (2.0 + s2)).abs() < 1e-12);
    }
}
