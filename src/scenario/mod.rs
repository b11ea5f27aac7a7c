//! Presets and scenario files: the user-facing form of [`crate::physics::Params`], and the
//! parameter table ([`table`]) that every front end reads.
//!
//! A scenario names any of the parameters; those it leaves out take the
//! paper's values. The slewing rate is given as `omega` (rad/s) or `period`
//! (s), not both; a start–stop motion's stop angle is in degrees, as a crane
//! driver would say it. A scenario is what a file, a set of command-line
//! flags and a link all come down to: the rules for combining them
//! ([`Scenario::overridden_by`], [`Scenario::motion_kind`]) live here once.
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

mod file;
mod request;
mod rules;
pub mod table;

pub use request::Request;

use crate::choices::CraneModel;
use crate::physics::operator::Command;
use crate::physics::task::Task;
use crate::physics::{ControllerKind, DriveKind, MotionKind, ParamError, ShaperKind};
use std::collections::BTreeMap;
use std::fmt;
use table::{ParamRow, Section};

/// Presets shipped in `assets/`, embedded in the binary: (name, TOML text).
pub const PRESETS: &[(&str, &str)] = &[
    ("paper", include_str!("../../assets/paper.toml")),
    ("fig2-a", include_str!("../../assets/fig2-a.toml")),
    ("fig2-b", include_str!("../../assets/fig2-b.toml")),
    ("fig2-c", include_str!("../../assets/fig2-c.toml")),
    ("fig2-d", include_str!("../../assets/fig2-d.toml")),
    ("stop-at-180", include_str!("../../assets/stop-at-180.toml")),
    (
        "hoist-while-slewing",
        include_str!("../../assets/hoist-while-slewing.toml"),
    ),
    ("motor-start", include_str!("../../assets/motor-start.toml")),
    ("tower-crane", include_str!("../../assets/tower-crane.toml")),
    ("shaped-stop", include_str!("../../assets/shaped-stop.toml")),
    (
        "tower-crane-shaped",
        include_str!("../../assets/tower-crane-shaped.toml"),
    ),
    (
        "tower-crane-wind",
        include_str!("../../assets/tower-crane-wind.toml"),
    ),
    ("heavy-hook", include_str!("../../assets/heavy-hook.toml")),
    (
        "feedback-stop",
        include_str!("../../assets/feedback-stop.toml"),
    ),
    (
        "gust-rejection",
        include_str!("../../assets/gust-rejection.toml"),
    ),
    ("task-paper", include_str!("../../assets/task-paper.toml")),
    ("task-tower", include_str!("../../assets/task-tower.toml")),
    (
        "task-long-cable",
        include_str!("../../assets/task-long-cable.toml"),
    ),
];

/// A scenario as written in a TOML file, a set of flags or a link: a name,
/// the slewing motion's kind and any of the parameters of [`table::ROWS`],
/// each in its row's unit. Whatever it leaves out takes the paper's value.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Scenario {
    /// Short name.
    pub name: Option<String>,
    /// One line saying what it shows.
    pub description: Option<String>,
    /// The slewing motion's kind; `None`: uniform, or start–stop when a
    /// start–stop detail is given ([`Scenario::motion_kind`]).
    pub motion: Option<MotionKind>,
    /// The boom's drive (`None`: the slewing motion is prescribed). A drive
    /// replaces the prescribed slew; a speed drive tracks the start–stop
    /// profile its stop angle and acceleration give.
    pub drive: Option<DriveKind>,
    /// The input shaper: `Some(ShaperKind::None)` switches a base's shaper
    /// off (`--shaper none`), `None` leaves it as the base has it.
    pub shaper: Option<ShaperKind>,
    /// The controller: `Some(ControllerKind::None)` switches a base's
    /// controller off (`--controller none`), `None` leaves it as the base
    /// has it.
    pub controller: Option<ControllerKind>,
    /// An operator's command track (`[operator] commands = [...]`): it
    /// replaces the prescribed slewing motion.
    pub operator: Option<Vec<Command>>,
    /// The task mode's target zone (`[task]`): bring the payload there and
    /// hold it still.
    pub task: Option<Task>,
    /// The crane model drawn (`crane = "tower"`).
    pub crane: Option<CraneModel>,
    /// The load's size on a tower crane, m (`payload_size = [l, w, h]`).
    pub payload_size: Option<[f64; 3]>,
    /// How it is shown (`[display] view = "boom"`, …): each key of the
    /// display table and its value as text, as written; the settings
    /// check them (`settings::Settings::show_scenario`).
    pub display: BTreeMap<String, String>,
    /// Row key → value, in the row's unit.
    values: BTreeMap<&'static str, f64>,
    /// Task row key → value, given one by one (a flag, a link's key): laid
    /// over the scenario's task, or the crane's own zone
    /// ([`Task::for_crane`]) when it has none.
    task_values: BTreeMap<&'static str, f64>,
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
    /// Two rows that set the same parameter were both given (ω and T).
    Twice {
        source: String,
        first: &'static ParamRow,
        second: &'static ParamRow,
    },
    /// A start–stop detail was given with a uniform slew.
    DetailWithUniform {
        source: String,
        detail: &'static ParamRow,
    },
    /// A detail of the boom's drive was given without a drive.
    DetailWithoutDrive {
        source: String,
        detail: &'static ParamRow,
    },
    /// A drive was given without the boom's inertia.
    DriveNeedsInertia { source: String },
    /// A detail of the input shaper was given without a shaper.
    DetailWithoutShaper {
        source: String,
        detail: &'static ParamRow,
    },
    /// A detail of the feedback was given without a controller.
    DetailWithoutController {
        source: String,
        detail: &'static ParamRow,
    },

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
            ScenarioError::Twice {
                source,
                first,
                second,
            } => write!(
                f,
                "{source} gives both the {} and the {}; give one of them",
                first.limits.name, second.limits.name
            ),
            ScenarioError::DetailWithUniform { source, detail } => write!(
                f,
                "{source}: the {} describes a start-stop motion; it cannot go with a uniform slew",
                detail.limits.name
            ),
            ScenarioError::DetailWithoutDrive { source, detail } => write!(
                f,
                "{source}: the {} belongs to a driven boom; give the drive (motor or speed) too",
                detail.limits.name
            ),
            ScenarioError::DetailWithoutShaper { source, detail } => write!(
                f,
                "{source}: the {} belongs to an input shaper; give the shaper too (--shaper {})",
                detail.limits.name,
                ShaperKind::listed(&ShaperKind::SHAPERS)
            ),
            ScenarioError::DetailWithoutController { source, detail } => write!(
                f,
                "{source}: the {} belongs to a feedback controller; give the controller too \
                 (--controller pd or lqr)",
                detail.limits.name
            ),
            ScenarioError::DriveNeedsInertia { source } => write!(
                f,
                "{source}: a driven boom needs its moment of inertia J (boom inertia, kg·m²), which eq 8 divides by"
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

/// Every key a scenario file may hold, for the message about an unknown one.
fn known_keys() -> String {
    let mut keys = vec!["name".to_string(), "description".to_string()];
    for section in Section::ALL {
        let prefix = section
            .toml_table()
            .map_or(String::new(), |t| format!("{t}."));
        if matches!(section, Section::Motion | Section::Drive | Section::Shaper) {
            keys.push(format!("{prefix}kind"));
        }
        keys.extend(table::section(section).map(|r| format!("{prefix}{}", r.toml)));
    }
    keys.join(", ")
}

impl Scenario {
    /// The value of the row `key`, if given.
    pub fn get(&self, key: &str) -> Option<f64> {
        self.values.get(key).copied()
    }

    /// Gives `row` the value `v` (in its unit); rows that set the same
    /// parameter another way are cleared.
    pub fn set(&mut self, row: &'static ParamRow, v: f64) {
        for other in row.excludes {
            self.values.remove(other);
        }
        self.values.insert(row.key, v);
    }

    /// Gives the task's `row` the value `v` (in its unit).
    pub fn set_task(&mut self, row: &'static table::TaskRow, v: f64) {
        self.task_values.insert(row.key, v);
    }

    /// The task's numbers given one by one, in table order.
    pub fn task_values(&self) -> impl Iterator<Item = (&'static table::TaskRow, f64)> + '_ {
        table::TASK_ROWS
            .iter()
            .filter_map(|r| self.task_values.get(r.key).map(|&v| (r, v)))
    }

    /// The values given, in table order.
    pub fn values(&self) -> impl Iterator<Item = (&'static ParamRow, f64)> + '_ {
        table::ROWS
            .iter()
            .filter_map(|r| self.values.get(r.key).map(|&v| (r, v)))
    }

    /// True when nothing but the name and description is given.
    pub fn is_empty(&self) -> bool {
        self.motion.is_none()
            && self.drive.is_none()
            && self.shaper.is_none()
            && self.controller.is_none()
            && self.operator.is_none()
            && self.task.is_none()
            && self.crane.is_none()
            && self.payload_size.is_none()
            && self.display.is_empty()
            && self.values.is_empty()
            && self.task_values.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::Params;
    use crate::physics::SlewMotion;

    fn over(pairs: &[(&str, f64)], motion: Option<MotionKind>) -> Scenario {
        let mut s = Scenario {
            motion,
            ..Scenario::default()
        };
        for (k, v) in pairs {
            s.set(table::row(k).unwrap(), *v);
        }
        s
    }

    #[test]
    fn start_stop_details_imply_start_stop_over_any_base() {
        let base = preset("paper").unwrap();
        let p = base
            .clone()
            .overridden_by(&over(&[("stop_angle_deg", 90.0)], None))
            .params("x")
            .unwrap();
        assert_eq!(
            p.motion,
            SlewMotion::StartStop {
                stop_angle: 90f64.to_radians(),
                max_accel: 0.1
            }
        );
        // A uniform slew over a start–stop base drops its details.
        let p = preset("stop-at-180")
            .unwrap()
            .overridden_by(&over(&[], Some(MotionKind::Uniform)))
            .params("x")
            .unwrap();
        assert_eq!(p.motion, SlewMotion::Uniform);
        // Both at once is refused, once, here.
        let both = base.overridden_by(&over(&[("accel", 0.2)], Some(MotionKind::Uniform)));
        let e = both.params("the flags").unwrap_err().to_string();
        assert!(
            e.contains("slewing acceleration") && e.contains("uniform"),
            "{e}"
        );
        assert!(both.without_conflicts().params("x").is_ok());
    }

    #[test]
    fn omega_and_period_are_one_parameter() {
        let p = preset("paper")
            .unwrap()
            .overridden_by(&over(&[("omega", 0.3)], None))
            .params("x")
            .unwrap();
        assert_eq!(p.omega, 0.3);
        let e = Scenario::parse("omega = 0.3\nperiod = 20", "f.toml")
            .unwrap()
            .params("f.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("gives both"), "{e}");
    }

    #[test]
    fn every_valid_params_round_trip_through_a_file() {
        let p = Params {
            radius: 12.5,
            length: 3.0,
            omega: 0.15,
            gravity: 9.8,
            mass: 2500.0,
            motion: SlewMotion::StartStop {
                stop_angle: 2.0,
                max_accel: 0.05,
            },
            ..Params::paper()
        };
        let text = Scenario::from_params(&p).to_toml();
        let back = Scenario::parse(&text, "x").unwrap().params("x").unwrap();
        assert_eq!(back.radius, p.radius);
        assert_eq!(back.omega, p.omega);
        assert_eq!(back.mass, p.mass);
        assert!(text.contains("[motion]\nkind = \"start-stop\""), "{text}");
        let e = Scenario::parse("[motion]\nkind = \"spin\"", "f")
            .unwrap_err()
            .to_string();
        assert!(e.contains("uniform, start-stop"), "{e}");
        let e = Scenario::parse("radius = \"big\"", "f")
            .unwrap_err()
            .to_string();
        assert!(e.contains("radius must be a number"), "{e}");
    }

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
                SlewMotion::StartStop { stop_angle: a, .. },
                SlewMotion::StartStop { stop_angle: b, .. },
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
