//! The crane as a machine (PHYSICS.md, "Beyond the paper"): the pivot B(t) =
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
//! [`super::nonlinear`] term for term.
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

use super::frames;
use super::motion::{SlewProfile, SlewState};
use super::moves::{MoveState, Trapezoid};
use super::operator::{validate, Axis, Command, RateLimited, TrackError};
use super::params::{
    Drive, DriveKind, Limits, Move, Params, SlewMotion, COULOMB_SMOOTHING, LENGTH, RADIUS,
};
use glam::DVec3;
use std::fmt;
use std::sync::Arc;

/// Where the pivot and the cable are at one instant: the slew, the cable
/// length and the boom radius, with their rates and accelerations.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Kinematics {
    pub slew: SlewState,
    /// l, l̇, l̈ (m, m/s, m/s²).
    pub length: MoveState,
    /// R, Ṙ, R̈ (m, m/s, m/s²).
    pub radius: MoveState,
}

/// How the hoist or the trolley moves: a trapezoidal move to a target, or
/// an operator's commands through the rate limiter.
#[derive(Debug, Clone, PartialEq)]
enum AxisMotion {
    Move(Trapezoid),
    Operated(Arc<RateLimited>),
}

impl AxisMotion {
    fn state(&self, t: f64) -> MoveState {
        match self {
            AxisMotion::Move(m) => m.state(t),
            AxisMotion::Operated(r) => r.state(t),
        }
    }

    fn breakpoints(&self) -> Vec<f64> {
        match self {
            AxisMotion::Move(m) => m.breakpoints(),
            AxisMotion::Operated(r) => r.breakpoints(),
        }
    }

    /// When it comes to rest for good (an operated axis left moving: never).
    fn stop_time(&self) -> Option<f64> {
        match self {
            AxisMotion::Move(m) => Some(m.stop_time()),
            AxisMotion::Operated(r) => r.rest_time(),
        }
    }

    /// (smallest, largest value, largest |rate|, acceleration bound), from `v0`.
    fn extremes(&self, v0: f64) -> (f64, f64, f64, f64) {
        match self {
            AxisMotion::Move(m) => (
                v0.min(m.target()),
                v0.max(m.target()),
                m.peak_rate(),
                m.accel(),
            ),
            AxisMotion::Operated(r) => {
                let (lo, hi) = r.range();
                (lo, hi, r.peak_rate(), r.accel())
            }
        }
    }
}

/// Why an operator's command track cannot drive this crane.
#[derive(Debug, Clone, PartialEq)]
pub enum OperatorError {
    /// The track itself is malformed.
    Track(TrackError),
    /// Commands for an axis the scenario has no drive for.
    NoDrive { index: usize, axis: Axis },
    /// The hoist or the trolley driven out of the operator's bounds.
    Range {
        axis: Axis,
        value: f64,
        limits: Limits,
    },
    /// A motor drive (eq 8) has no rate to command.
    DrivenBoom,
    /// The exact shaper: it is designed for one prescribed stop.
    Shaped,
}

impl fmt::Display for OperatorError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OperatorError::Track(e) => e.fmt(f),
            OperatorError::NoDrive { index, axis } => {
                let flag = match axis {
                    Axis::Hoist => "a [hoist] table (or --hoist-speed and --hoist-accel)",
                    _ => "a [trolley] table (or --trolley-speed and --trolley-accel)",
                };
                write!(
                    f,
                    "operator command {index}: the scenario has no {} drive for its {} deflection: give {flag}",
                    axis.name(),
                    axis.name()
                )
            }
            OperatorError::Range {
                axis,
                value,
                limits: l,
            } => f.write_str(&crate::format::out_of_range(
                &format!(
                    "the operator's {} commands take the {} {}",
                    axis.name(),
                    l.name,
                    l.symbol
                ),
                *value,
                l.unit,
                l.min,
                l.max,
            )),
            OperatorError::Shaped => write!(
                f,
                "the exact shaper is designed for one prescribed stop, not for an operator's commands: give --shaper zv, zvd, zvdd or ei (the live anti-sway assist) or none"
            ),
            OperatorError::DrivenBoom => write!(
                f,
                "operator commands set a slew rate, which a motor drive (--drive motor) cannot follow: give --drive speed (its speed loop then tracks the commanded rate) or no drive"
            ),
        }
    }
}

impl std::error::Error for OperatorError {}

/// The prescribed motions of a run: the slew, the hoist and the trolley.
#[derive(Debug, Clone, PartialEq)]
pub struct Motions {
    pub slew: SlewProfile,
    hoist: Option<AxisMotion>,
    trolley: Option<AxisMotion>,
    length: f64,
    radius: f64,
}

impl Motions {
    /// The motions of `params` (assumed validated).
    pub fn new(params: &Params) -> Self {
        let trapezoid = |m: Option<super::params::Move>, from: f64| -> Option<AxisMotion> {
            m.filter(|m| m.target != from).map(|m| {
                AxisMotion::Move(
                    Trapezoid::new(from, m.target, m.start, m.speed, m.accel)
                        .shaped(params.impulses()),
                )
            })
        };
        Motions {
            slew: SlewProfile::new(params),
            hoist: trapezoid(params.hoist, params.length),
            trolley: trapezoid(params.trolley, params.radius),
            length: params.length,
            radius: params.radius,
        }
    }

    /// The motions an operator's `commands` give the crane of `params`
    /// (PHYSICS.md and [`super::operator`]): the boom from rest at φ = 0,
    /// its rate up to ω at the start–stop acceleration (0.1 rad/s² unless
    /// given); the hoist and the trolley at their moves' speeds and
    /// accelerations. An axis no command names stays still.
    pub fn operated(params: &Params, commands: &[Command]) -> Result<Self, OperatorError> {
        validate(commands).map_err(OperatorError::Track)?;
        if params.drive.is_some_and(|d| d.kind == DriveKind::Motor) {
            return Err(OperatorError::DrivenBoom);
        }
        if params
            .shaper
            .is_some_and(|s| s.kind == super::shaping::ShaperKind::Exact)
        {
            return Err(OperatorError::Shaped);
        }
        // The anti-sway assist: the operator's limited rates shaped live.
        let impulses = params.impulses();
        let named = |axis: Axis| commands.iter().position(|c| c.get(axis).is_some());
        let slew_accel = match params.motion {
            SlewMotion::StartStop { max_accel, .. } => max_accel,
            SlewMotion::Uniform => DEFAULT_OPERATOR_ACCEL,
        };
        let slew = RateLimited::from_track(Axis::Slew, commands, 0.0, params.omega, slew_accel)
            .shaped(impulses);
        let axis = |axis: Axis,
                    m: Option<super::params::Move>,
                    v0: f64,
                    limits: Limits|
         -> Result<Option<AxisMotion>, OperatorError> {
            let Some(index) = named(axis) else {
                return Ok(None);
            };
            let m = m.ok_or(OperatorError::NoDrive { index, axis })?;
            let r = RateLimited::from_track(axis, commands, v0, m.speed, m.accel).shaped(impulses);
            // Within the operator's bounds up to the last command (an axis
            // left moving leaves them some time later: the run then stops
            // there, saying so).
            let (lo, hi) = r.range();
            for v in [lo, hi] {
                if limits.check(v).is_err() {
                    return Err(OperatorError::Range {
                        axis,
                        value: v,
                        limits,
                    });
                }
            }
            Ok(Some(AxisMotion::Operated(Arc::new(r))))
        };
        let (hoist_limits, trolley_limits) = operator_limits(params);
        Ok(Motions {
            slew: SlewProfile::Operated(Arc::new(slew)),
            hoist: axis(Axis::Hoist, params.hoist, params.length, hoist_limits)?,
            trolley: axis(Axis::Trolley, params.trolley, params.radius, trolley_limits)?,
            length: params.length,
            radius: params.radius,
        })
    }

    /// The bound an operated run's step is set for ([`operator_limits`]): the
    /// hoist hauling in to its lower limit and the trolley out to its upper
    /// one, at their speeds and accelerations.
    pub fn operator_bound(params: &Params) -> Self {
        let (l, r) = operator_limits(params);
        Motions::new(&Params {
            hoist: params.hoist.map(|h| Move {
                target: l.min,
                start: 0.0,
                ..h
            }),
            trolley: params.trolley.map(|m| Move {
                target: r.max,
                start: 0.0,
                ..m
            }),
            shaper: None,
            ..*params
        })
    }

    /// The motions of `params` with the boom held still (φ = 0 throughout):
    /// a crane that only hoists or moves its trolley.
    pub fn without_slew(params: &Params) -> Self {
        Motions {
            slew: SlewProfile::Uniform { omega: 0.0 },
            ..Self::new(params)
        }
    }

    /// Where everything is at time `t` (s).
    pub fn at(&self, t: f64) -> Kinematics {
        let hold = |v: f64| MoveState {
            value: v,
            ..MoveState::default()
        };
        Kinematics {
            slew: self.slew.state(t),
            length: self
                .hoist
                .as_ref()
                .map_or(hold(self.length), |m| m.state(t)),
            radius: self
                .trolley
                .as_ref()
                .map_or(hold(self.radius), |m| m.state(t)),
        }
    }

    /// True when neither the cable length nor the radius moves.
    pub fn is_rigid(&self) -> bool {
        self.hoist.is_none() && self.trolley.is_none()
    }

    /// Every time an acceleration jumps, sorted: the corners of all the moves.
    pub fn breakpoints(&self) -> Vec<f64> {
        let mut v = self.slew.breakpoints();
        for m in [&self.hoist, &self.trolley].into_iter().flatten() {
            v.extend(m.breakpoints());
        }
        v.sort_by(f64::total_cmp);
        v.dedup();
        v
    }

    /// When the hoist and the trolley come to rest, s (those that move; an
    /// operated axis left moving has none).
    pub fn stop_times(&self) -> Vec<f64> {
        [&self.hoist, &self.trolley]
            .into_iter()
            .flatten()
            .filter_map(|m| m.stop_time())
            .collect()
    }

    /// The shortest and the longest cable and the largest radius of the
    /// run, m, and the hoist's and the trolley's largest rates and
    /// accelerations, added.
    pub fn extremes(&self) -> (f64, f64, f64, f64, f64) {
        let range =
            |m: &Option<AxisMotion>, v: f64| m.as_ref().map_or((v, v, 0.0, 0.0), |m| m.extremes(v));
        let (l_min, l_max, hoist_rate, hoist_accel) = range(&self.hoist, self.length);
        let (_, r_max, trolley_rate, trolley_accel) = range(&self.trolley, self.radius);
        (
            l_min,
            l_max,
            r_max,
            hoist_rate + trolley_rate,
            hoist_accel + trolley_accel,
        )
    }
}

/// Where an operator may take the cable and the trolley: the cable down to
/// half the shorter of its initial length and the hoist's target, the
/// trolley out to 1.5 times the larger of its initial radius and its target
/// (within the parameters' own ranges). An operated run's step is set for
/// these bounds before any command is known, so a run driven live and its
/// replay step alike.
pub fn operator_limits(params: &Params) -> (Limits, Limits) {
    let l_lo = params
        .hoist
        .map_or(params.length, |h| h.target.min(params.length));
    let r_hi = params
        .trolley
        .map_or(params.radius, |m| m.target.max(params.radius));
    (
        Limits {
            min: (0.5 * l_lo).max(LENGTH.min),
            ..LENGTH
        },
        Limits {
            max: (1.5 * r_hi).min(RADIUS.max),
            ..RADIUS
        },
    )
}

/// The slew's acceleration limit under operator commands when no start–stop
/// acceleration is given, rad/s² (the paper's experiment's).
pub const DEFAULT_OPERATOR_ACCEL: f64 = 0.1;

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
}

/// The equations of the module doc at time `k`, for `cable` u and `spin` Ω;
/// `gravity` g (m/s²), `drag` c (1/s).
#[inline]
pub fn dynamics(k: &Kinematics, gravity: f64, drag: f64, cable: DVec3, spin: DVec3) -> Dynamics {
    let (l, r) = (k.length.value, k.radius.value);
    let (ldot, rdot) = (k.length.rate, k.radius.rate);
    let u = cable;
    let udot = spin.cross(u);
    let from_axis = DVec3::new(0.0, r, 0.0) + l * u;
    let velocity = DVec3::new(0.0, rdot, 0.0) + ldot * u + l * udot;
    let a = frames::applied_acceleration(gravity, k.slew.rate, k.slew.accel, from_axis, velocity);
    // ẑ × ρ = (−ρ_y, ρ_x, 0)
    let inertial_velocity = velocity + k.slew.rate * DVec3::new(-from_axis.y, from_axis.x, 0.0);
    let pushed = a - drag * inertial_velocity - DVec3::new(0.0, k.radius.accel, 0.0);
    let spin_rate = u.cross(pushed - 2.0 * ldot * udot) / l;
    let tension = u.dot(pushed) + l * udot.length_squared() - k.length.accel;
    let drag_power = -drag * inertial_velocity.length_squared();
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
        self.power = self.slew_power + self.hoist_power + self.trolley_power + self.drag_power;
    }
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
    /// or an operator's limited rate command ([`Driven::operated_by`]).
    pub reference: SlewProfile,
    /// (kp, ki) of the speed loop.
    pub gains: (f64, f64),
    /// m, kg.
    pub mass: f64,
}

impl Driven {
    /// The drive of `params`, if the boom is driven.
    pub fn new(params: &Params) -> Option<Self> {
        let drive = params.drive?;
        let (target, accel) = match params.motion {
            SlewMotion::StartStop {
                target_angle,
                max_accel,
            } => (target_angle, max_accel),
            SlewMotion::Uniform => match SlewMotion::STOP_AT_180 {
                SlewMotion::StartStop {
                    target_angle,
                    max_accel,
                } => (target_angle, max_accel),
                SlewMotion::Uniform => (std::f64::consts::PI, 0.1),
            },
        };
        Some(Driven {
            drive,
            reference: SlewProfile::StartStop(
                Trapezoid::new(0.0, target, 0.0, params.omega, accel).shaped(params.impulses()),
            ),
            gains: drive.gains(params.mass, params.radius),
            mass: params.mass,
        })
    }

    /// The same drive tracking the slew of `motions` when an operator's
    /// commands give it (a speed drive's reference is then the limited,
    /// maybe shaped, rate command).
    pub fn operated_by(mut self, motions: &Motions) -> Self {
        if let SlewProfile::Operated(r) = &motions.slew {
            self.reference = SlewProfile::Operated(Arc::clone(r));
        }
        self
    }

    /// M_drive at time `t` for the boom's rate `rate` and the speed loop's
    /// integral of its rate error `integral` (rad), N·m.
    pub fn drive_torque(&self, t: f64, rate: f64, integral: f64) -> f64 {
        let d = &self.drive;
        match d.kind {
            DriveKind::Motor => d.stall_torque * (1.0 - rate / d.no_load_rate),
            DriveKind::Speed => {
                let (kp, ki) = self.gains;
                let error = self.reference.state(t).rate - rate;
                let wanted = kp * error + ki * integral;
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
    pub fn slew_accel(
        &self,
        torque: f64,
        k: &Kinematics,
        gravity: f64,
        drag: f64,
        cable: DVec3,
        spin: DVec3,
    ) -> f64 {
        self.dynamics(torque, k, gravity, drag, cable, spin).1
    }

    /// The equations of the module doc for this driven boom, with its φ̈ for
    /// the net torque `torque` (N·m), from one evaluation: at φ̈ = 0, then
    /// with the Euler acceleration −φ̈ ẑ × ρ added (Ω̇ and N are linear in φ̈).
    #[inline]
    pub fn dynamics(
        &self,
        torque: f64,
        k: &Kinematics,
        gravity: f64,
        drag: f64,
        cable: DVec3,
        spin: DVec3,
    ) -> (Dynamics, f64) {
        let mut k0 = *k;
        k0.slew.accel = 0.0;
        let mut d = dynamics(&k0, gravity, drag, cable, spin);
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
