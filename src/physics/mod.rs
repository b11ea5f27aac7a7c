//! The mechanics of a payload on a cable under a slewing boom, after Perig,
//! Stadnik & Deriglazov (2014). Nothing graphical lives here.
//!
//! * [`params`]: the crane, the slewing motion and their validation.
//! * [`motion`]: the prescribed slew φ_e(t).
//! * [`moves`]: the trapezoidal move every start–stop motion follows.
//! * [`frames`]: boom and inertial frames (eq 22), tension, Jacobi integral.
//! * [`linear`]: the paper's analytic solution (eqs 15–23).
//! * [`nonlinear`]: the exact spherical pendulum with a moving pivot (eqs 12–13).
//! * [`machine`]: its equations for a moving pivot, a changing cable and drag.
//! * [`operator`]: operator command tracks through a rate limiter.
//! * [`shaping`]: input shapers, residual sway and the exact shaper.
//! * [`sweep`]: the amplitude–frequency characteristic.

pub mod frames;
pub mod linear;
pub mod machine;
pub mod motion;
pub mod moves;
pub mod nonlinear;
pub mod operator;
pub mod params;
pub mod shaping;
pub mod sweep;
pub mod task;

pub use linear::{LinearConstants, LinearModel};
pub use motion::{SlewProfile, SlewState};
pub use nonlinear::{IntegrationError, NonlinearModel};
pub use params::{Drive, DriveKind, MotionKind, Move, ParamError, Params, SlewMotion};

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
        ]
        .iter()
        .chain(self.work.unwrap_or_default().as_array().iter())
        .all(|v| v.is_finite())
            && self.payload_in_boom.is_finite()
            && self.velocity_in_boom.is_finite()
            && self.payload_in_world.is_finite()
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
}

impl Work {
    /// The net work put into the system: what went in less what was lost.
    pub fn net(&self) -> f64 {
        self.slew + self.drive + self.hoist + self.trolley - self.friction - self.drag
    }

    /// The powers of one instant (W), in the ledger's order and signs.
    pub fn as_array(&self) -> [f64; 6] {
        [
            self.slew,
            self.drive,
            self.friction,
            self.drag,
            self.hoist,
            self.trolley,
        ]
    }

    /// The ledger from its entries in the order of [`Work::as_array`].
    pub fn from_array(a: [f64; 6]) -> Self {
        let [slew, drive, friction, drag, hoist, trolley] = a;
        Work {
            slew,
            drive,
            friction,
            drag,
            hoist,
            trolley,
        }
    }
}

/// Which model computes the motion (one of them).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize, clap::ValueEnum,
)]
#[serde(rename_all = "kebab-case")]
pub enum ModelKind {
    /// The paper's analytic solution (eqs 18–23; a uniform slew, ω < k).
    Linear,
    /// The exact spherical pendulum (eqs 12–13).
    #[value(alias = "exact")]
    Nonlinear,
}

impl ModelKind {
    /// Both, in the order a scene draws them (the exact one on top).
    pub const ALL: [ModelKind; 2] = [ModelKind::Linear, ModelKind::Nonlinear];

    /// Lower-case name, as on the command line.
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Linear => "linear",
            ModelKind::Nonlinear => "nonlinear",
        }
    }

    /// As a user reads it: "linear", "exact".
    pub fn label(self) -> &'static str {
        match self {
            ModelKind::Linear => "linear",
            ModelKind::Nonlinear => "exact",
        }
    }
}

/// Which models are computed or shown: one, or both side by side.
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Hash,
    Default,
    serde::Serialize,
    serde::Deserialize,
    clap::ValueEnum,
)]
#[serde(rename_all = "kebab-case")]
pub enum Models {
    /// The paper's analytic solution only (eqs 18–23).
    Linear,
    /// The exact model only (eqs 12–13).
    #[value(alias = "exact")]
    Nonlinear,
    /// Both, overlaid.
    #[default]
    Both,
}

impl Models {
    /// Every choice, in the order of the sidebar.
    pub const ALL: [Models; 3] = [Models::Linear, Models::Nonlinear, Models::Both];

    /// Lower-case name, as on the command line and in links.
    pub fn name(self) -> &'static str {
        match self {
            Models::Linear => "linear",
            Models::Nonlinear => "nonlinear",
            Models::Both => "both",
        }
    }

    /// The choice from a name (`exact` is the nonlinear model too).
    pub fn from_name(name: &str) -> Option<Models> {
        match name {
            "exact" => Some(Models::Nonlinear),
            _ => Models::ALL.into_iter().find(|m| m.name() == name),
        }
    }

    /// Includes the linear model.
    pub fn linear(self) -> bool {
        self != Models::Nonlinear
    }

    /// Includes the exact model.
    pub fn nonlinear(self) -> bool {
        self != Models::Linear
    }

    /// Includes `kind`.
    pub fn includes(self, kind: ModelKind) -> bool {
        match kind {
            ModelKind::Linear => self.linear(),
            ModelKind::Nonlinear => self.nonlinear(),
        }
    }

    /// The models included, linear first.
    pub fn kinds(self) -> impl Iterator<Item = ModelKind> {
        ModelKind::ALL
            .into_iter()
            .filter(move |k| self.includes(*k))
    }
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
