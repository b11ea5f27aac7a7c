//! The state of anything that moves along one axis, and where the pivot and
//! the cable are at one instant. Plain data at the bottom of the physics:
//! the moves, the operator's rate limiter, the slew and the models all
//! speak it.

/// The state of a moving quantity at one instant: a slew angle (rad), a
/// cable length or a boom radius (m), with its rate and acceleration.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MoveState {
    /// The value (rad, or m).
    pub value: f64,
    /// Its rate (rad/s, or m/s).
    pub rate: f64,
    /// Its acceleration (rad/s², or m/s²).
    pub accel: f64,
}

impl MoveState {
    /// At rest at `value`.
    pub const fn at_rest(value: f64) -> Self {
        MoveState {
            value,
            rate: 0.0,
            accel: 0.0,
        }
    }

    /// The state `dt` (s) later at this constant acceleration: exact
    /// between two corners of a motion whose acceleration is piecewise
    /// constant (every prescribed motion's; a rate limiter's segment).
    #[inline]
    pub fn after(self, dt: f64) -> Self {
        MoveState {
            value: self.value + self.rate * dt + 0.5 * self.accel * dt * dt,
            rate: self.rate + dt * self.accel,
            accel: self.accel,
        }
    }
}

/// Where the pivot and the cable are at one instant: the slew (φ from +x2
/// toward +y2, its rate and acceleration), the cable length and the boom
/// radius, with their rates and accelerations.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Kinematics {
    /// φ, φ̇, φ̈ (rad, rad/s, rad/s²).
    pub slew: MoveState,
    /// l, l̇, l̈ (m, m/s, m/s²).
    pub length: MoveState,
    /// R, Ṙ, R̈ (m, m/s, m/s²).
    pub radius: MoveState,
}

impl Kinematics {
    /// Every axis `dt` (s) later at its constant acceleration
    /// ([`MoveState::after`]).
    #[inline]
    pub fn after(self, dt: f64) -> Self {
        Kinematics {
            slew: self.slew.after(dt),
            length: self.length.after(dt),
            radius: self.radius.after(dt),
        }
    }
}
