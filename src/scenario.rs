//! Presets and scenario files: the user-facing TOML form of [`Params`].
//!
//! A scenario file names any of the parameters; those it leaves out take the
//! paper's values. The slewing rate is given as `omega` (rad/s) or `period`
//! (s), not both; a start–stop motion's stop angle is in degrees, as a crane
//! driver would say it.
//!
//! ```toml
//! radius = 0.492   # m, boom radius R
//! length = 0.825   # m, cable length l
//! period = 30.0    # s, slewing period T = 2π/ω
//! gravity = 9.81   # m/s²
//! mass = 1.0       # kg
//! [motion]
//! kind = "start-stop"
//! stop_angle_deg = 180.0
//! accel = 0.1      # rad/s²
//! ```

use crate::physics::{ParamError, Params, SlewMotion};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::path::Path;

/// Presets shipped in `assets/`, embedded in the binary: (name, TOML text).
pub const PRESETS: &[(&str, &str)] = &[
    ("paper", include_str!("../assets/paper.toml")),
    ("fig2-a", include_str!("../assets/fig2-a.toml")),
    ("fig2-b", include_str!("../assets/fig2-b.toml")),
    ("fig2-c", include_str!("../assets/fig2-c.toml")),
    ("fig2-d", include_str!("../assets/fig2-d.toml")),
    ("stop-at-180", include_str!("../assets/stop-at-180.toml")),
];

/// Default angular acceleration of a start–stop motion, rad/s².
pub const DEFAULT_ACCEL: f64 = 0.1;
/// Default stop angle of a start–stop motion, degrees (the paper's experiment).
pub const DEFAULT_STOP_DEG: f64 = 180.0;

/// A scenario as written in a TOML file; every field optional.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Short name.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// One line saying what it shows.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// Boom radius R, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
    /// Cable length l, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub length: Option<f64>,
    /// Slewing rate ω, rad/s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub omega: Option<f64>,
    /// Slewing period T = 2π/ω, s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub period: Option<f64>,
    /// Gravity g, m/s².
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gravity: Option<f64>,
    /// Payload mass m, kg.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mass: Option<f64>,
    /// The slewing motion.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub motion: Option<MotionSpec>,
}

/// The slewing motion as written in a scenario file.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum MotionSpec {
    /// φ_e = ωt from t = 0.
    Uniform,
    /// Accelerate, cruise at ω, brake to rest at a stop angle.
    StartStop {
        /// Stop angle, degrees (default 180).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        stop_angle_deg: Option<f64>,
        /// Bounded angular acceleration, rad/s² (default 0.1).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        accel: Option<f64>,
    },
}

impl MotionSpec {
    /// A start–stop motion with this stop angle (degrees) and acceleration
    /// (rad/s²); each one not given is `base`'s where `base` is start–stop too,
    /// else left to the defaults.
    pub fn start_stop_over(
        base: Option<MotionSpec>,
        stop_angle_deg: Option<f64>,
        accel: Option<f64>,
    ) -> MotionSpec {
        let (base_stop, base_accel) = match base {
            Some(MotionSpec::StartStop {
                stop_angle_deg,
                accel,
            }) => (stop_angle_deg, accel),
            _ => (None, None),
        };
        MotionSpec::StartStop {
            stop_angle_deg: stop_angle_deg.or(base_stop),
            accel: accel.or(base_accel),
        }
    }
}

/// Why a scenario cannot be used.
#[derive(Debug, Clone, PartialEq)]
pub enum ScenarioError {
    /// No preset of that name.
    UnknownPreset(String),
    /// The file could not be read.
    Unreadable { path: String, reason: String },
    /// The TOML is malformed or has unknown keys.
    Malformed { source: String, reason: String },
    /// Both ω and T were given.
    OmegaAndPeriod { source: String },
    /// A parameter is invalid.
    Param { source: String, error: ParamError },
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ScenarioError::UnknownPreset(name) => write!(
                f,
                "unknown preset '{name}'; the presets are: {}",
                preset_names().join(", ")
            ),
            ScenarioError::Unreadable { path, reason } => {
                write!(f, "cannot read scenario file {path}: {reason}")
            }
            ScenarioError::Malformed { source, reason } => {
                write!(f, "scenario {source} is not valid: {}", reason.trim_end())
            }
            ScenarioError::OmegaAndPeriod { source } => write!(
                f,
                "{source} gives both the slewing rate omega and the period; give one of them (T = 2π/ω)"
            ),
            ScenarioError::Param { source, error } => write!(f, "{source}: {error}"),
        }
    }
}

impl std::error::Error for ScenarioError {}

/// Names of the presets.
pub fn preset_names() -> Vec<&'static str> {
    PRESETS.iter().map(|(n, _)| *n).collect()
}

/// The preset `name`, parsed.
pub fn preset(name: &str) -> Result<Scenario, ScenarioError> {
    let (_, text) = PRESETS
        .iter()
        .find(|(n, _)| *n == name)
        .ok_or_else(|| ScenarioError::UnknownPreset(name.to_string()))?;
    Scenario::parse(text, &format!("preset '{name}'"))
}

impl Scenario {
    /// Parses TOML text; `source` names it in error messages.
    pub fn parse(text: &str, source: &str) -> Result<Self, ScenarioError> {
        toml::from_str(text).map_err(|e| ScenarioError::Malformed {
            source: source.to_string(),
            reason: e.message().to_string(),
        })
    }

    /// Reads and parses a scenario file.
    pub fn load(path: &Path) -> Result<Self, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError::Unreadable {
            path: path.display().to_string(),
            reason: e.to_string(),
        })?;
        Self::parse(&text, &path.display().to_string())
    }

    /// The scenario describing `params` exactly (ω written as given, not as T).
    pub fn from_params(params: &Params) -> Self {
        Scenario {
            name: None,
            description: None,
            radius: Some(params.radius),
            length: Some(params.length),
            omega: Some(params.omega),
            period: None,
            gravity: Some(params.gravity),
            mass: Some(params.mass),
            motion: Some(match params.motion {
                SlewMotion::Uniform => MotionSpec::Uniform,
                SlewMotion::StartStop {
                    target_angle,
                    max_accel,
                } => MotionSpec::StartStop {
                    stop_angle_deg: Some(target_angle.to_degrees()),
                    accel: Some(max_accel),
                },
            }),
        }
    }

    /// TOML text of this scenario.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }

    /// Lays `over` on top of `self`: every field `over` sets wins. Setting ω
    /// clears T and the other way round.
    pub fn overridden_by(mut self, over: &Scenario) -> Scenario {
        macro_rules! take {
            ($($f:ident),*) => { $( if over.$f.is_some() { self.$f = over.$f.clone(); } )* };
        }
        take!(name, description, radius, length, gravity, mass, motion);
        if over.omega.is_some() || over.period.is_some() {
            self.omega = over.omega;
            self.period = over.period;
        }
        self
    }

    /// The validated parameters; unset fields are the paper's.
    pub fn params(&self, source: &str) -> Result<Params, ScenarioError> {
        let paper = Params::paper();
        let omega = match (self.omega, self.period) {
            (Some(_), Some(_)) => {
                return Err(ScenarioError::OmegaAndPeriod {
                    source: source.to_string(),
                })
            }
            (Some(w), None) => w,
            (None, Some(t)) => {
                crate::physics::params::PERIOD
                    .check(t)
                    .map_err(|error| ScenarioError::Param {
                        source: source.to_string(),
                        error,
                    })?;
                std::f64::consts::TAU / t
            }
            (None, None) => paper.omega,
        };
        let motion = match self.motion {
            None | Some(MotionSpec::Uniform) => SlewMotion::Uniform,
            Some(MotionSpec::StartStop {
                stop_angle_deg,
                accel,
            }) => SlewMotion::StartStop {
                target_angle: stop_angle_deg.unwrap_or(DEFAULT_STOP_DEG).to_radians(),
                max_accel: accel.unwrap_or(DEFAULT_ACCEL),
            },
        };
        Params {
            radius: self.radius.unwrap_or(paper.radius),
            length: self.length.unwrap_or(paper.length),
            omega,
            gravity: self.gravity.unwrap_or(paper.gravity),
            mass: self.mass.unwrap_or(paper.mass),
            motion,
        }
        .validated()
        .map_err(|error| ScenarioError::Param {
            source: source.to_string(),
            error,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_preset_parses_and_is_valid() {
        for name in preset_names() {
            let s = preset(name).unwrap();
            s.params(name).unwrap();
        }
    }

    #[test]
    fn round_trip_through_toml() {
        let p = preset("stop-at-180").unwrap().params("x").unwrap();
        let text = Scenario::from_params(&p).to_toml();
        let back = Scenario::parse(&text, "x").unwrap().params("x").unwrap();
        assert_eq!(back.radius, p.radius);
        assert_eq!(back.omega, p.omega);
        match (back.motion, p.motion) {
            (
                SlewMotion::StartStop {
                    target_angle: a, ..
                },
                SlewMotion::StartStop {
                    target_angle: b, ..
                },
            ) => assert!((a - b).abs() < 1e-15),
            _ => panic!("motion lost"),
        }
    }

    #[test]
    fn unknown_key_is_reported() {
        let e = Scenario::parse("lenght = 1.0", "f.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("lenght"), "{e}");
    }
}
