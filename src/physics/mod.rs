//! The mechanics of a payload on a cable under a slewing boom, after Perig,
//! Stadnik & Deriglazov (2014). Nothing graphical lives here.
//!
//! The files import each other one way (`tests/architecture.rs` checks it),
//! from the bottom up:
//!
//! * plain data and geometry: [`kinematics`] (the one move state, the
//!   pivot's kinematics), [`frames`] (eq 22, tension, Jacobi), [`sample`]
//!   (what a model reports, the energy ledger), [`task`] (the task mode's
//!   zone);
//! * [`shaper`]: input shapers as impulses, pure formulas;
//! * [`params`] (the crane, its motion and their validation), [`moves`]
//!   (the trapezoidal move), [`linear`] (the paper's analytic solution,
//!   eqs 15–23);
//! * [`operator`]: command tracks through a rate limiter;
//! * [`motions`]: the slew, hoist and trolley a run follows, shaped;
//! * [`dynamics`]: the equations of motion (eqs 8, 12–13 and beyond);
//! * the integrator: [`gauss_legendre`] (the method), [`linalg`] (the LU of
//!   the Newton systems) ← [`stage_solver`] (sweeps or simplified Newton,
//!   chosen per step), [`step_size`] ← [`paper_step`], [`general_step`] ←
//!   [`exact`] (the exact model);
//! * analyses that simulate: [`antisway`] (impulses resolved, residual sway,
//!   the exact shaper, sensitivity) and [`sweep`] (the amplitude–frequency
//!   characteristic).

pub mod air;
pub mod antisway;
pub mod control;
pub mod dynamics;
pub mod exact;
pub mod frames;
pub mod gauss_legendre;
pub mod general_step;
pub mod hook;
pub mod kinematics;
pub mod linalg;
pub mod linear;
pub mod lqr;
pub mod motions;
pub mod moves;
pub mod operator;
pub mod paper_step;
pub mod params;
pub mod sample;
pub mod sensor;
pub mod shaper;
pub mod stage_solver;
pub mod step_size;
pub mod sweep;
pub mod task;
pub mod wind_field;

pub use dynamics::exact_equilibrium;
pub use exact::{ExactModel, IntegrationError};
pub use kinematics::{Kinematics, MoveState};
pub use linear::{LinearConstants, LinearModel};
pub use motions::{Motions, SlewProfile};
pub use params::{
    Control, ControllerKind, Drive, DriveKind, MotionKind, Move, ParamError, Params, SensorSpec,
    SlewMotion,
};
pub use sample::{Sample, Work};
pub use shaper::{ShaperKind, Shaping};

/// Which model computes the motion (one of them).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize, clap::ValueEnum,
)]
#[serde(rename_all = "kebab-case")]
pub enum ModelKind {
    /// The paper's analytic solution (eqs 18–23; a uniform slew, ω < k).
    Linear,
    /// The exact spherical pendulum (eqs 12–13); "nonlinear" on the command
    /// line, in files and links ("exact" is accepted too).
    #[value(name = "nonlinear", alias = "exact")]
    #[serde(rename = "nonlinear", alias = "exact")]
    Exact,
}

impl ModelKind {
    /// Both, in the order a scene draws them (the exact one on top).
    pub const ALL: [ModelKind; 2] = [ModelKind::Linear, ModelKind::Exact];

    /// Lower-case name, as on the command line.
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Linear => "linear",
            ModelKind::Exact => "nonlinear",
        }
    }

    /// As a user reads it: "linear", "exact".
    pub fn label(self) -> &'static str {
        match self {
            ModelKind::Linear => "linear",
            ModelKind::Exact => "exact",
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
    /// The exact model only (eqs 12–13); "nonlinear" on the command line,
    /// in files and links ("exact" is accepted too).
    #[value(name = "nonlinear", alias = "exact")]
    #[serde(rename = "nonlinear", alias = "exact")]
    Exact,
    /// Both, overlaid.
    #[default]
    Both,
}

impl Models {
    /// Every choice, in the order of the sidebar.
    pub const ALL: [Models; 3] = [Models::Linear, Models::Exact, Models::Both];

    /// Lower-case name, as on the command line and in links.
    pub fn name(self) -> &'static str {
        match self {
            Models::Linear => "linear",
            Models::Exact => "nonlinear",
            Models::Both => "both",
        }
    }

    /// The choice from a name (`exact` is the nonlinear model too).
    pub fn from_name(name: &str) -> Option<Models> {
        match name {
            "exact" => Some(Models::Exact),
            _ => Models::ALL.into_iter().find(|m| m.name() == name),
        }
    }

    /// Includes the linear model.
    pub fn linear(self) -> bool {
        self != Models::Exact
    }

    /// Includes the exact model.
    pub fn exact(self) -> bool {
        self != Models::Linear
    }

    /// Includes `kind`.
    pub fn includes(self, kind: ModelKind) -> bool {
        match kind {
            ModelKind::Linear => self.linear(),
            ModelKind::Exact => self.exact(),
        }
    }

    /// The models included, linear first.
    pub fn kinds(self) -> impl Iterator<Item = ModelKind> {
        ModelKind::ALL
            .into_iter()
            .filter(move |k| self.includes(*k))
    }
}
