//! What a model reports at one instant ([`Sample`]) and the energy ledger
//! of a run ([`Work`]): plain records at the bottom of the physics.

use glam::DVec3;

/// The state of the payload at one instant, as either model reports it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sample {
    /// Time, s.
    pub t: f64,
    /// Slew angle φ_e, rad.
    pub slew_angle: f64,
    /// Slew rate φ̇_e, rad/s.
    pub slew_rate: f64,
    /// Payload (x1, y1, z1) in the boom frame, origin A_st, m.
    pub payload_in_boom: DVec3,
    /// Payload velocity relative to the boom, in boom axes, m/s.
    pub velocity_in_boom: DVec3,
    /// Payload (x2, y2, z2) in the inertial frame, origin O2, z2 from the pivot height, m.
    pub payload_in_world: DVec3,
    /// Cable tension over payload weight, N/(m g).
    pub tension_ratio: f64,
    /// Jacobi integral E_J with the current slew rate, m²/s² (conserved for a uniform slew).
    pub jacobi: f64,
    /// Cable length l now, m.
    pub length: f64,
    /// Boom radius R now (the trolley's), m.
    pub radius: f64,
    /// Slew acceleration φ̈, rad/s².
    pub slew_accel: f64,
    /// The torque the slew needs against the cable, −M_cable = R N u_x, N·m
    /// (the boom's own inertia excluded).
    pub drive_torque: f64,
    /// The system's energy, J: the payload's ½m|v|² + m g z2 (v inertial),
    /// and a driven boom's ½Jφ̇².
    pub energy: f64,
    /// Its kinetic part, ½m|v|² (+ ½Jφ̇²), J; the rest is potential.
    pub kinetic: f64,
    /// The work done on the system since t = 0 (`None` for the analytic
    /// model, which keeps no record).
    pub work: Option<Work>,
    /// E − E(0) − W, the energy balance's residual, J (W the work of the cable
    /// and the air, integrated by the model's own steps); `None` for the
    /// analytic model, which has no such record.
    pub energy_residual: Option<f64>,
    /// The hook block (x2, y2, z2) in the inertial frame, m (`None`
    /// without one).
    pub hook_in_world: Option<DVec3>,
    /// The rigging's tension over the payload's weight, N_rigging/(m g)
    /// (`None` without a hook block).
    pub rigging_tension_ratio: Option<f64>,
    /// The wind speed V(t) at the payload, m/s (0 in still air).
    pub wind_speed: f64,
}

impl Sample {
    /// True when every number in the sample is finite.
    pub fn is_finite(&self) -> bool {
        [
            self.t,
            self.slew_angle,
            self.slew_rate,
            self.tension_ratio,
            self.jacobi,
            self.length,
            self.radius,
            self.slew_accel,
            self.drive_torque,
            self.energy,
            self.kinetic,
            self.energy_residual.unwrap_or(0.0),
            self.rigging_tension_ratio.unwrap_or(0.0),
            self.wind_speed,
        ]
        .iter()
        .chain(self.work.unwrap_or_default().as_array().iter())
        .all(|v| v.is_finite())
            && self.payload_in_boom.is_finite()
            && self.velocity_in_boom.is_finite()
            && self.payload_in_world.is_finite()
            && self.hook_in_world.is_none_or(|h| h.is_finite())
    }
}

/// The energy ledger of a run since t = 0, J: each power of PHYSICS.md's
/// energy balance integrated by the model's own steps. The balance is E −
/// E(0) = [`Work::net`], up to [`Sample::energy_residual`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Work {
    /// Done on the payload by a prescribed slew, −∫ M_cable φ̇ dt.
    pub slew: f64,
    /// Done by a driven boom's drive, ∫ M_drive φ̇ dt.
    pub drive: f64,
    /// Lost to the slewing friction, ∫ M_friction φ̇ dt (≥ 0).
    pub friction: f64,
    /// Lost to the air, ∫ m c |v|² dt (≥ 0).
    pub drag: f64,
    /// Done by the hoist, −∫ N l̇ dt.
    pub hoist: f64,
    /// Done by the trolley drive, −∫ N Ṙ (d·e_r)/l dt.
    pub trolley: f64,
    /// Done by the wind on the payload, ∫ F·v dt (negative while the air
    /// brakes it; with no wind, the quadratic drag's loss).
    pub wind: f64,
}

impl Work {
    /// The net work put into the system: what went in less what was lost.
    pub fn net(&self) -> f64 {
        self.slew + self.drive + self.hoist + self.trolley + self.wind - self.friction - self.drag
    }

    /// The powers of one instant (W), in the ledger's order and signs.
    pub fn as_array(&self) -> [f64; 7] {
        [
            self.slew,
            self.drive,
            self.friction,
            self.drag,
            self.hoist,
            self.trolley,
            self.wind,
        ]
    }

    /// The ledger from its entries in the order of [`Work::as_array`].
    pub fn from_array(a: [f64; 7]) -> Self {
        let [slew, drive, friction, drag, hoist, trolley, wind] = a;
        Work {
            slew,
            drive,
            friction,
            drag,
            hoist,
            trolley,
            wind,
        }
    }
}
