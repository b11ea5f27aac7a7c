//! The equations of motion (eqs 12–13 and PHYSICS.md, "Beyond the paper"):
//! the crane as a machine: the pivot B(t) =
//! R(t)(cos φ, sin φ, 0) moves along the boom (trolley travel), the cable
//! length l(t) changes (hoisting), and still air drags the payload (−m c v).
//!
//! # Equations
//!
//! The state stays (u, Ω): the unit cable vector from B to the payload and
//! its angular velocity relative to the boom, boom axes. The payload is at
//! ρ = (0, R, 0) + l u from the axis point O2, and its velocity relative to
//! the boom is
//!
//! ```text
//! v = Ṙ ŷ + l̇ u + l u̇,   u̇ = Ω × u.
//! ```
//!
//! In the boom frame m(Ṙ̇ ŷ + l̈ u + 2 l̇ u̇ + l ü) = m a − N u − m c v_in,
//! with a gravity plus the inertia forces of eq 12 at (ρ, v) and v_in = v +
//! φ̇ ẑ × ρ the inertial velocity. Crossing with u removes the cable force
//! and the l̈ term, and u × ü = Ω̇ for Ω ⊥ u (Ω̇ ⊥ u keeps Ω·u constant), so
//!
//! ```text
//! Ω̇ = u × (a − c v_in − R̈ ŷ − 2 l̇ Ω × u) / l,
//! N/m = u · (a − c v_in − R̈ ŷ) + l |u̇|² − l̈        (dotting with u, u·ü = −|u̇|²).
//! ```
//!
//! The last is PHYSICS.md's constraint formula [d·(g + f − B̈) + |ḋ|² − l l̈ −
//! l̇²]/l written in the boom frame. |u|² is still a quadratic invariant (u̇ =
//! Ω × u), so the Gauss–Legendre method keeps the cable length l(t) to
//! round-off. With Ṙ = l̇ = c = 0 these are the equations of
//! [`super::exact`] term for term.
//!
//! # Energy
//!
//! The payload's energy E/m = ½|v_in|² + g z2 changes at the power the cable
//! and the air put into it: the constraint force −N u does work −N u · v_in =
//! −N(−φ̇ R u_x + Ṙ u_y + l̇), so
//!
//! ```text
//! dE/dt = −M_cable φ̇ + P_hoist + P_trolley − m c |v_in|²,
//! M_cable = −R N u_x,   P_hoist = −N l̇,   P_trolley = −N Ṙ u_y,
//! ```
//!
//! M_cable the moment of the cable force about the slewing axis (the torque
//! the prescribed slew must supply against it is −M_cable). The work W = ∫ P
//! dt is integrated by the same Gauss–Legendre quadrature as the state, step
//! by step between corners, so E − E(0) − W is a check of the model at the
//! method's order.

use super::air::Air;
use super::frames;
use super::kinematics::Kinematics;
use super::motions::{Motions, SlewProfile};
use super::params::{Drive, DriveKind, Params, COULOMB_SMOOTHING};
use glam::DVec3;

/// What the equations give at one state: the spin's rate and the forces.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dynamics {
    /// Ω̇, 1/s².
    pub spin_rate: DVec3,
    /// The payload from O2, boom axes, m.
    pub from_axis: DVec3,
    /// Velocity relative to the boom, boom axes, m/s.
    pub velocity: DVec3,
    /// Inertial velocity, boom axes, m/s.
    pub inertial_velocity: DVec3,
    /// Cable tension per unit mass N/m, m/s².
    pub tension: f64,
    /// Moment of the cable force on the tip about the slewing axis, per unit
    /// payload mass, M_cable/m (m²/s²).
    pub cable_moment: f64,
    /// Power put into the payload per unit mass, P/m (W/kg): the sum of the
    /// four below.
    pub power: f64,
    /// Its parts, W/kg: the slewing boom's −M_cable φ̇/m, the hoist's −N l̇/m,
    /// the trolley's −N Ṙ u_y/m, and the air's −c |v_in|² (≤ 0).
    pub slew_power: f64,
    pub hoist_power: f64,
    pub trolley_power: f64,
    pub drag_power: f64,
    /// The wind's power on the payload per unit mass, f_w · v_in (W/kg;
    /// negative while the air brakes it).
    pub wind_power: f64,
    /// The wind's force per unit mass f_w, boom axes, m/s².
    pub wind_force: DVec3,
}

/// Ω̇ alone at time `k`, for `cable` u and `spin` Ω (the first equation
/// of the module doc, without the tension and the powers of
/// [`dynamics`]); `gravity` g (m/s²), `drag` c (1/s), `air` the wind.
#[inline]
pub fn spin_rate(
    k: &Kinematics,
    gravity: f64,
    drag: f64,
    air: &Air,
    cable: DVec3,
    spin: DVec3,
) -> DVec3 {
    let (l, r) = (k.length.value, k.radius.value);
    let ldot = k.length.rate;
    let u = cable;
    let udot = spin.cross(u);
    let from_axis = DVec3::new(0.0, r, 0.0) + l * u;
    let velocity = DVec3::new(0.0, k.radius.rate, 0.0) + ldot * u + l * udot;
    let a = frames::applied_acceleration(gravity, k.slew.rate, k.slew.accel, from_axis, velocity);
    let pushed = if drag == 0.0 && !air.loads() {
        a
    } else {
        let inertial_velocity = velocity + k.slew.rate * DVec3::new(-from_axis.y, from_axis.x, 0.0);
        a - drag * inertial_velocity + wind_force(air, k.slew.value, inertial_velocity)
    } - DVec3::new(0.0, k.radius.accel, 0.0);
    u.cross(pushed - 2.0 * ldot * udot) / l
}

/// The wind's force per unit payload mass (boom axes, m/s²), zero in air
/// that does not load the payload (so that it adds nothing, not even a
/// signed zero's rounding, to the equations without wind).
#[inline(always)]
pub fn wind_force(air: &Air, slew_angle: f64, inertial_velocity: DVec3) -> DVec3 {
    if air.loads() {
        air.force(slew_angle, inertial_velocity)
    } else {
        DVec3::ZERO
    }
}

/// The equations of the module doc at time `k`, for `cable` u and `spin` Ω;
/// `gravity` g (m/s²), `drag` c (1/s), `air` the wind's force.
#[inline]
pub fn dynamics(
    k: &Kinematics,
    gravity: f64,
    drag: f64,
    air: &Air,
    cable: DVec3,
    spin: DVec3,
) -> Dynamics {
    let (l, r) = (k.length.value, k.radius.value);
    let (ldot, rdot) = (k.length.rate, k.radius.rate);
    let u = cable;
    let udot = spin.cross(u);
    let from_axis = DVec3::new(0.0, r, 0.0) + l * u;
    let velocity = DVec3::new(0.0, rdot, 0.0) + ldot * u + l * udot;
    let a = frames::applied_acceleration(gravity, k.slew.rate, k.slew.accel, from_axis, velocity);
    // ẑ × ρ = (−ρ_y, ρ_x, 0)
    let inertial_velocity = velocity + k.slew.rate * DVec3::new(-from_axis.y, from_axis.x, 0.0);
    let wind = wind_force(air, k.slew.value, inertial_velocity);
    let pushed = if air.loads() {
        a - drag * inertial_velocity + wind
    } else {
        a - drag * inertial_velocity
    } - DVec3::new(0.0, k.radius.accel, 0.0);
    let spin_rate = u.cross(pushed - 2.0 * ldot * udot) / l;
    let tension = u.dot(pushed) + l * udot.length_squared() - k.length.accel;
    let drag_power = -drag * inertial_velocity.length_squared();
    let wind_power = wind.dot(inertial_velocity);
    let mut d = Dynamics {
        spin_rate,
        from_axis,
        velocity,
        inertial_velocity,
        tension,
        cable_moment: 0.0,
        power: 0.0,
        slew_power: 0.0,
        hoist_power: 0.0,
        trolley_power: 0.0,
        drag_power,
        wind_power,
        wind_force: wind,
    };
    d.book_powers(k, u);
    d
}

impl Dynamics {
    /// The cable's moment and the powers from the tension (the drag's is
    /// the air's and stays).
    #[inline]
    fn book_powers(&mut self, k: &Kinematics, cable: DVec3) {
        let tension = self.tension;
        self.cable_moment = -k.radius.value * tension * cable.x;
        self.slew_power = -self.cable_moment * k.slew.rate;
        self.hoist_power = -tension * k.length.rate;
        self.trolley_power = -tension * k.radius.rate * cable.y;
        self.power = self.slew_power
            + self.hoist_power
            + self.trolley_power
            + self.drag_power
            + self.wind_power;
    }
}

impl Dynamics {
    /// The moment of the air's forces on the payload about the slewing
    /// axis per unit mass, m²/s²: (ρ × (f_w − c v_in))_z for drag `drag`
    /// (1/s).
    pub fn air_moment(&self, drag: f64) -> f64 {
        axial_moment(
            self.from_axis,
            self.wind_force - drag * self.inertial_velocity,
        )
    }
}

/// (ρ × f)_z: the moment of a force `force` (per unit mass) at `from_axis`
/// about the slewing axis, m²/s².
#[inline]
pub fn axial_moment(from_axis: DVec3, force: DVec3) -> f64 {
    from_axis.x * force.y - from_axis.y * force.x
}

/// The payload's energy per unit mass, ½|v_in|² + g z2 (z2 = ρ_z), m²/s².
pub fn energy_per_mass(gravity: f64, d: &Dynamics) -> f64 {
    0.5 * d.inertial_velocity.length_squared() + gravity * d.from_axis.z
}

/// A boom driven through its inertia (eq 8 in full): the drive's and the
/// friction's torques, the speed drive's reference, and φ̈ solved together
/// with the tension.
///
/// With M_cable = −R N u_x and the Euler term's share of the tension, N/m =
/// N0/m + φ̈ R u_x (u · (−φ̈ ẑ × ρ) = φ̈ R u_x), J φ̈ = M_d − M_f + M_cable is
/// linear in φ̈:
///
/// ```text
/// φ̈ (J + m R² u_x²) = M_d − M_f − m R u_x N0/m.
/// ```
///
/// The paper's eq 8 writes the payload's share of the angular momentum as
/// m (x1² + (R + y1)²) φ̇, leaving out its motion relative to the boom;
/// [`paper_eq8_momentum`] is that form, to compare with the full one.
#[derive(Debug, Clone, PartialEq)]
pub struct Driven {
    pub drive: Drive,
    /// The rate profile a speed drive tracks: from rest to the stop angle,
    /// or an operator's limited rate command ([`Motions::reference`]).
    pub reference: SlewProfile,
    /// (kp, ki) of the speed loop.
    pub gains: (f64, f64),
    /// m, kg.
    pub mass: f64,
}

impl Driven {
    /// The drive of `params`, if the boom is driven, its speed loop
    /// tracking the reference of `motions` (the planned slew, or an
    /// operator's limited, maybe shaped, rate command).
    pub fn new(params: &Params, motions: &Motions) -> Option<Self> {
        let drive = params.drive?;
        Some(Driven {
            drive,
            reference: motions.reference.clone(),
            gains: drive.gains(params.mass, params.radius),
            mass: params.mass,
        })
    }

    /// The same drive tracking the reference of `motions` (new commands).
    pub fn following(mut self, motions: &Motions) -> Self {
        self.reference = motions.reference.clone();
        self
    }

    /// M_drive at time `t` for the boom's rate `rate` and the speed loop's
    /// integral of its rate error `integral` (rad), N·m.
    pub fn drive_torque(&self, t: f64, rate: f64, integral: f64) -> f64 {
        let reference = match self.drive.kind {
            DriveKind::Motor => 0.0,
            DriveKind::Speed => self.reference.state(t).rate,
        };
        self.drive_torque_at(reference, rate, integral)
    }

    /// M_drive when the speed loop's reference rate is `reference` (rad/s;
    /// a motor has none), for the boom's rate `rate` and the loop's integral
    /// of its rate error `integral` (rad), N·m.
    #[inline]
    pub fn drive_torque_at(&self, reference: f64, rate: f64, integral: f64) -> f64 {
        let d = &self.drive;
        match d.kind {
            DriveKind::Motor => d.stall_torque * (1.0 - rate / d.no_load_rate),
            DriveKind::Speed => {
                let (kp, ki) = self.gains;
                let wanted = kp * (reference - rate) + ki * integral;
                d.torque_limit * (wanted / d.torque_limit).tanh()
            }
        }
    }

    /// M_friction = b φ̇ + M_c tanh(φ̇ / 0.01 rad/s), N·m.
    pub fn friction_torque(&self, rate: f64) -> f64 {
        let viscous = self.drive.friction * rate;
        if self.drive.coulomb == 0.0 {
            viscous
        } else {
            viscous + self.drive.coulomb * (rate / COULOMB_SMOOTHING).tanh()
        }
    }

    /// φ̈ for the net torque `torque` = M_d − M_f, with the kinematics `k`
    /// (its slew acceleration unused) and the state (u, Ω), rad/s².
    #[allow(clippy::too_many_arguments)] // the equations' whole input
    pub fn slew_accel(
        &self,
        torque: f64,
        k: &Kinematics,
        gravity: f64,
        drag: f64,
        air: &Air,
        cable: DVec3,
        spin: DVec3,
    ) -> f64 {
        self.dynamics(torque, k, gravity, drag, air, cable, spin).1
    }

    /// The equations of the module doc for this driven boom, with its φ̈ for
    /// the net torque `torque` (N·m), from one evaluation: at φ̈ = 0, then
    /// with the Euler acceleration −φ̈ ẑ × ρ added (Ω̇ and N are linear in φ̈).
    #[inline]
    #[allow(clippy::too_many_arguments)] // the equations' whole input
    pub fn dynamics(
        &self,
        torque: f64,
        k: &Kinematics,
        gravity: f64,
        drag: f64,
        air: &Air,
        cable: DVec3,
        spin: DVec3,
    ) -> (Dynamics, f64) {
        let mut k0 = *k;
        k0.slew.accel = 0.0;
        let mut d = dynamics(&k0, gravity, drag, air, cable, spin);
        let r = k.radius.value;
        let accel = (torque - self.mass * r * cable.x * d.tension)
            / (self.drive.inertia + self.mass * r * r * cable.x * cable.x);
        // −φ̈ ẑ × ρ = φ̈ (ρ_y, −ρ_x, 0); its component along u is φ̈ R u_x.
        let euler = accel * DVec3::new(d.from_axis.y, -d.from_axis.x, 0.0);
        d.spin_rate += cable.cross(euler) / k.length.value;
        d.tension += accel * r * cable.x;
        k0.slew.accel = accel;
        d.book_powers(&k0, cable);
        (d, accel)
    }
}

impl Driven {
    /// Ω̇ and φ̈ alone for the net torque `torque` (N·m), the same numbers
    /// as [`Driven::dynamics`] without its powers: the step's inner loop.
    #[inline]
    #[allow(clippy::too_many_arguments)] // the equations' whole input
    pub fn rates(
        &self,
        torque: f64,
        k: &Kinematics,
        gravity: f64,
        drag: f64,
        air: &Air,
        cable: DVec3,
        spin: DVec3,
    ) -> (DVec3, f64) {
        let (l, r) = (k.length.value, k.radius.value);
        let ldot = k.length.rate;
        let u = cable;
        let udot = spin.cross(u);
        let from_axis = DVec3::new(0.0, r, 0.0) + l * u;
        let velocity = DVec3::new(0.0, k.radius.rate, 0.0) + ldot * u + l * udot;
        let a = frames::applied_acceleration(gravity, k.slew.rate, 0.0, from_axis, velocity);
        let pushed = if drag == 0.0 && !air.loads() {
            a
        } else {
            let v_in = velocity + k.slew.rate * DVec3::new(-from_axis.y, from_axis.x, 0.0);
            a - drag * v_in + wind_force(air, k.slew.value, v_in)
        } - DVec3::new(0.0, k.radius.accel, 0.0);
        let tension = u.dot(pushed) + l * udot.length_squared() - k.length.accel;
        let accel = (torque - self.mass * r * u.x * tension)
            / (self.drive.inertia + self.mass * r * r * u.x * u.x);
        // −φ̈ ẑ × ρ = φ̈ (ρ_y, −ρ_x, 0).
        let euler = accel * DVec3::new(from_axis.y, -from_axis.x, 0.0);
        (u.cross(pushed - 2.0 * ldot * udot + euler) / l, accel)
    }
}

/// (ρ × v_in)_z: the payload's angular momentum about the slewing axis per
/// unit mass, m²/s (a rotation about z keeps it).
pub fn axial_momentum_per_mass(d: &Dynamics) -> f64 {
    d.from_axis.x * d.inertial_velocity.y - d.from_axis.y * d.inertial_velocity.x
}

/// The paper's eq 8 form of the payload's angular momentum per unit mass,
/// (x1² + (R + y1)²) φ̇, m²/s: the payload carried round rigidly.
pub fn paper_eq8_momentum(d: &Dynamics, rate: f64) -> f64 {
    (d.from_axis.x * d.from_axis.x + d.from_axis.y * d.from_axis.y) * rate
}

/// The exact relative equilibrium of the payload under a uniform slew at rate
/// ω: the cable at angle α from the vertical with tan α = ω²(R + l sin α)/g
/// (the conical pendulum about the slewing axis). Returns (α, l sin α), the
/// exact counterparts of α_dyn and y_dyn; valid for every ω, also ω ≥ k.
pub fn exact_equilibrium(params: &Params) -> (f64, f64) {
    let (r, l, g) = (params.radius, params.length, params.gravity);
    let w2 = params.omega * params.omega;
    // f(α) = g sin α − ω² (R + l sin α) cos α, increasing on [0, π/2): Newton from the
    // linear estimate, bisection-safeguarded.
    let f = |a: f64| g * a.sin() - w2 * (r + l * a.sin()) * a.cos();
    let df = |a: f64| g * a.cos() + w2 * r * a.sin() - w2 * l * (2.0 * a).cos();
    let (mut lo, mut hi) = (0.0_f64, std::f64::consts::FRAC_PI_2);
    let mut a = (w2 * r / g).atan().min(1.5);
    for _ in 0..100 {
        let fa = f(a);
        if fa > 0.0 {
            hi = a;
        } else {
            lo = a;
        }
        let d = df(a);
        let mut next = a - fa / d;
        if !(next > lo && next < hi && d.is_finite()) {
            next = 0.5 * (lo + hi);
        }
        if (next - a).abs() <= 1e-16 * a.max(1e-300) {
            a = next;
            break;
        }
        a = next;
    }
    (a, l * a.sin())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::{Drive, DriveKind, MoveState, Params};

    /// States spread over the sphere with slews, hoists and trolleys in
    /// motion: (kinematics, u, Ω).
    fn states() -> Vec<(Kinematics, DVec3, DVec3)> {
        let m = |value: f64, rate: f64, accel: f64| MoveState { value, rate, accel };
        (0..40)
            .map(|i| {
                let x = f64::from(i);
                let u =
                    DVec3::new((0.7 * x).sin(), (1.3 * x).cos(), -1.0 - 0.3 * x.cos()).normalize();
                let w = DVec3::new(0.4 * (0.9 * x).cos(), -0.3 * (0.5 * x).sin(), 0.2);
                let spin = w - w.dot(u) * u;
                let k = Kinematics {
                    slew: m(0.1 * x, 0.3 * (0.2 * x).sin(), 0.05 * (0.3 * x).cos()),
                    length: m(0.5 + 0.1 * x, 0.02 * (0.4 * x).sin(), 0.01 * x.cos()),
                    radius: m(1.0 + 0.05 * x, 0.03 * (0.6 * x).cos(), 0.02 * x.sin()),
                };
                (k, u, spin)
            })
            .collect()
    }

    /// A gusty wind from the south-west on a light payload.
    const WINDY: Air = Air {
        coefficient: 0.02,
        wind: [3.0, -2.0],
    };

    /// The lean copies the steps evaluate ([`spin_rate`], [`Driven::rates`])
    /// are the full equations' numbers: a wrong sign or factor in either
    /// would differ here.
    #[test]
    fn the_lean_rates_are_the_full_equations() {
        let close = |a: DVec3, b: DVec3| (a - b).length() <= 1e-12 * (1.0 + b.length());
        let params = Params {
            drive: Some(Drive::new(DriveKind::Motor, 0.05, 0.2)),
            drag: 0.05,
            ..Params::paper()
        };
        let motions = crate::physics::Motions::unshaped(&params);
        let driven = Driven::new(&params, &motions).expect("a drive");
        for (k, u, spin) in states() {
            for drag in [0.0, 0.05] {
                for air in [Air::STILL, WINDY] {
                    let full = dynamics(&k, 9.81, drag, &air, u, spin);
                    assert!(close(
                        spin_rate(&k, 9.81, drag, &air, u, spin),
                        full.spin_rate
                    ));
                    for torque in [-0.3, 0.0, 0.7] {
                        let (d, accel) = driven.dynamics(torque, &k, 9.81, drag, &air, u, spin);
                        let (lean_spin, lean_accel) =
                            driven.rates(torque, &k, 9.81, drag, &air, u, spin);
                        assert!(
                            close(lean_spin, d.spin_rate),
                            "{lean_spin} vs {}",
                            d.spin_rate
                        );
                        assert!((lean_accel - accel).abs() <= 1e-12 * (1.0 + accel.abs()));
                    }
                }
            }
        }
    }
}
