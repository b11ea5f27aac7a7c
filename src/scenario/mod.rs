//! Presets and scenario files: the user-facing form of [`Params`], and the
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

pub mod table;

use crate::choices::CraneModel;
use crate::physics::operator::{Axis, Command};
use crate::physics::task::{self, Task};
use crate::physics::{Drive, DriveKind, MotionKind, ParamError, Params, ShaperKind, Shaping};
use std::collections::BTreeMap;
use std::fmt;
use std::path::Path;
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
    /// Row key → value, in the row's unit.
    values: BTreeMap<&'static str, f64>,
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
    /// Parses TOML text; `source` names it in error messages.
    pub fn parse(text: &str, source: &str) -> Result<Self, ScenarioError> {
        let malformed = |reason: String| ScenarioError::Malformed {
            source: source.to_string(),
            reason,
        };
        let doc: toml::Table =
            toml::from_str(text).map_err(|e| malformed(e.message().to_string()))?;
        let mut s = Scenario::default();
        for (key, value) in &doc {
            match (key.as_str(), value) {
                ("name", toml::Value::String(v)) => s.name = Some(v.clone()),
                ("description", toml::Value::String(v)) => s.description = Some(v.clone()),
                ("name" | "description", _) => {
                    return Err(malformed(format!("{key} must be a string")));
                }
                ("crane", v) => {
                    let names = CraneModel::ALL.map(CraneModel::name).join(", ");
                    let m = v
                        .as_str()
                        .and_then(CraneModel::from_name)
                        .ok_or_else(|| malformed(format!("crane must be one of {names}")))?;
                    s.crane = Some(m);
                }
                ("payload_size", v) => {
                    let bad = || {
                        malformed(
                            "payload_size must be [length, width, height] in m, each from 0.01 to 50"
                                .to_string(),
                        )
                    };
                    let a = v.as_array().filter(|a| a.len() == 3).ok_or_else(bad)?;
                    let mut size = [0.0; 3];
                    for (i, x) in a.iter().enumerate() {
                        let x = x
                            .as_float()
                            .or_else(|| x.as_integer().map(|i| i as f64))
                            .ok_or_else(bad)?;
                        if !(0.01..=50.0).contains(&x) {
                            return Err(bad());
                        }
                        size[i] = x;
                    }
                    s.payload_size = Some(size);
                }
                ("operator", toml::Value::Table(t)) => {
                    s.operator = Some(read_operator(t, &malformed)?);
                }
                ("task", toml::Value::Table(t)) => {
                    s.task = Some(read_task(t, &malformed)?);
                }
                (_, toml::Value::Table(t)) => {
                    let section = Section::ALL
                        .into_iter()
                        .find(|sec| sec.toml_table() == Some(key.as_str()));
                    match section {
                        Some(sec) => s.read_section(sec, t, &malformed)?,
                        None => {
                            return Err(malformed(format!(
                                "unknown table [{key}]; the keys are {}",
                                known_keys()
                            )))
                        }
                    }
                }
                _ => s.read_value(Section::Crane, key, value, &malformed)?,
            }
        }
        Ok(s)
    }

    /// Reads the keys of one TOML table.
    fn read_section(
        &mut self,
        section: Section,
        doc: &toml::Table,
        malformed: &impl Fn(String) -> ScenarioError,
    ) -> Result<(), ScenarioError> {
        for (key, value) in doc {
            if section == Section::Motion && key == "kind" {
                let kind = value.as_str().and_then(MotionKind::from_name);
                let names: Vec<&str> = MotionKind::ALL.iter().map(|k| k.name()).collect();
                self.motion = Some(kind.ok_or_else(|| {
                    malformed(format!("[motion] kind must be one of {}", names.join(", ")))
                })?);
            } else if section == Section::Drive && key == "kind" {
                let kind = value.as_str().and_then(DriveKind::from_name);
                let names: Vec<&str> = DriveKind::ALL.iter().map(|k| k.name()).collect();
                self.drive = Some(kind.ok_or_else(|| {
                    malformed(format!("[drive] kind must be one of {}", names.join(", ")))
                })?);
            } else if section == Section::Shaper && key == "kind" {
                let kind = value.as_str().and_then(ShaperKind::from_name);
                self.shaper = Some(kind.ok_or_else(|| {
                    malformed(format!(
                        "[shaper] kind must be one of {}",
                        ShaperKind::ALL.map(ShaperKind::name).join(", ")
                    ))
                })?);
            } else {
                self.read_value(section, key, value, malformed)?;
            }
        }
        Ok(())
    }

    /// Reads one number of `section`.
    fn read_value(
        &mut self,
        section: Section,
        key: &str,
        value: &toml::Value,
        malformed: &impl Fn(String) -> ScenarioError,
    ) -> Result<(), ScenarioError> {
        let place = section
            .toml_table()
            .map_or(String::new(), |t| format!("[{t}] "));
        let Some(row) = table::section(section).find(|r| r.toml == key) else {
            return Err(malformed(format!(
                "unknown key '{place}{key}'; the keys are {}",
                known_keys()
            )));
        };
        let v = match value {
            toml::Value::Float(v) => *v,
            toml::Value::Integer(v) => *v as f64,
            _ => return Err(malformed(format!("{place}{key} must be a number"))),
        };
        self.values.insert(row.key, v);
        Ok(())
    }

    /// Reads and parses a scenario file.
    pub fn load(path: &Path) -> Result<Self, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError::Unreadable {
            path: path.display().to_string(),
            reason: e.to_string(),
        })?;
        Self::parse(&text, &path.display().to_string())
    }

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
            && self.operator.is_none()
            && self.task.is_none()
            && self.crane.is_none()
            && self.payload_size.is_none()
            && self.values.is_empty()
    }

    /// The scenario describing `params` exactly: every row that applies,
    /// the first of rows that set the same parameter (ω, not T).
    pub fn from_params(params: &Params) -> Self {
        let mut s = Scenario {
            motion: Some(params.motion.kind()),
            drive: params.drive.map(|d| d.kind),
            shaper: params.shaper.is_on().then_some(params.shaper.kind),
            ..Scenario::default()
        };
        for row in table::ROWS {
            let taken = row.excludes.iter().any(|k| s.values.contains_key(k));
            if let (Some(v), false) = (row.written(params), taken) {
                s.values.insert(row.key, v);
            }
        }
        s
    }

    /// TOML text of this scenario, in table order.
    pub fn to_toml(&self) -> String {
        let mut out = String::new();
        for (key, text) in [("name", &self.name), ("description", &self.description)] {
            if let Some(t) = text {
                out.push_str(&format!("{key} = {}\n", toml::Value::from(t.as_str())));
            }
        }
        if let Some(m) = self.crane {
            out.push_str(&format!("crane = \"{}\"\n", m.name()));
        }
        if let Some([l, w, h]) = self.payload_size {
            out.push_str(&format!(
                "payload_size = [{}, {}, {}]   # m: length, width, height\n",
                toml_number(l),
                toml_number(w),
                toml_number(h)
            ));
        }
        for section in Section::ALL {
            let mut lines = String::new();
            let kind = match section {
                Section::Motion => self.motion.map(MotionKind::name),
                Section::Drive => self.drive.map(DriveKind::name),
                Section::Shaper => self.shaper.map(ShaperKind::name),
                _ => None,
            };
            if let Some(kind) = kind {
                lines.push_str(&format!("kind = \"{kind}\"\n"));
            }
            for row in table::section(section) {
                if let Some(v) = self.get(row.key) {
                    lines.push_str(&format!("{} = {}\n", row.toml, toml_number(v)));
                }
            }
            match section.toml_table() {
                Some(t) if !lines.is_empty() => out.push_str(&format!("\n[{t}]\n{lines}")),
                _ => out.push_str(&lines),
            }
        }
        if let Some(task) = &self.task {
            out.push_str(
                "\n[task]   # the target zone: bring the payload there and hold it still\n",
            );
            for f in &task::FIELDS {
                out.push_str(&format!("{} = {}\n", f.key, toml_number((f.get)(task))));
            }
        }
        if let Some(commands) = &self.operator {
            out.push_str(&operator_toml(commands));
        }
        out
    }

    /// Lays `over` on top of `self`: every value `over` gives wins (and
    /// clears the rows that set the same parameter another way). A uniform
    /// slew in `over` drops the base's start–stop details; a start–stop
    /// detail in `over` makes the motion start–stop.
    pub fn overridden_by(mut self, over: &Scenario) -> Scenario {
        if over.name.is_some() {
            self.name.clone_from(&over.name);
        }
        if over.description.is_some() {
            self.description.clone_from(&over.description);
        }
        match over.motion {
            Some(MotionKind::Uniform) => {
                self.values
                    .retain(|k, _| !table::row(k).is_some_and(|r| r.start_stop));
                self.motion = Some(MotionKind::Uniform);
            }
            Some(kind) => self.motion = Some(kind),
            None if over.start_stop_detail().is_some() => {
                self.motion = Some(MotionKind::StartStop);
            }
            None => {}
        }
        if over.drive.is_some() {
            self.drive = over.drive;
        }
        if over.operator.is_some() {
            self.operator.clone_from(&over.operator);
        }
        if over.task.is_some() {
            self.task = over.task;
        }
        if over.crane.is_some() {
            self.crane = over.crane;
        }
        if over.payload_size.is_some() {
            self.payload_size = over.payload_size;
        }
        if let Some(shaper) = over.shaper {
            self.shaper = Some(shaper);
            if shaper == ShaperKind::None {
                self.values
                    .retain(|k, _| !table::row(k).is_some_and(|r| r.section == Section::Shaper));
            }
        }
        for (row, v) in over.values() {
            self.set(row, v);
        }
        self
    }

    /// The first start–stop detail given, if any.
    fn start_stop_detail(&self) -> Option<&'static ParamRow> {
        self.values().map(|(r, _)| r).find(|r| r.start_stop)
    }

    /// The slewing motion's kind, by the one rule every front end follows:
    /// the kind given; else start–stop when a start–stop detail (stop
    /// angle, acceleration) is given; else uniform. A detail given with an
    /// explicit uniform slew is refused.
    pub fn motion_kind(&self, source: &str) -> Result<MotionKind, ScenarioError> {
        match (self.motion, self.start_stop_detail()) {
            (Some(MotionKind::Uniform), Some(detail)) => Err(ScenarioError::DetailWithUniform {
                source: source.to_string(),
                detail,
            }),
            (Some(kind), _) => Ok(kind),
            (None, Some(_)) => Ok(MotionKind::StartStop),
            (None, None) => Ok(MotionKind::Uniform),
        }
    }

    /// Drops what [`Scenario::motion_kind`] refuses (start–stop details given
    /// with a uniform slew), for a front end that reports and goes on.
    pub fn without_conflicts(mut self) -> Scenario {
        if self.motion == Some(MotionKind::Uniform) {
            self.values
                .retain(|k, _| !table::row(k).is_some_and(|r| r.start_stop));
        }
        self
    }

    /// The validated parameters; unset ones are the paper's (a start–stop
    /// motion's details: the paper's experiment, 180° at 0.1 rad/s²).
    pub fn params(&self, source: &str) -> Result<Params, ScenarioError> {
        for (row, _) in self.values() {
            if let Some(second) = row
                .excludes
                .iter()
                .find_map(|k| self.values.contains_key(k).then(|| table::row(k)).flatten())
            {
                return Err(ScenarioError::Twice {
                    source: source.to_string(),
                    first: row,
                    second,
                });
            }
        }
        let param_error = |error| ScenarioError::Param {
            source: source.to_string(),
            error,
        };
        let mut params = Params {
            motion: self.motion_kind(source)?.default_motion(),
            ..Params::paper()
        };
        for (row, v) in self.values() {
            row.limits.check(v).map_err(param_error)?;
        }
        if let (None, Some((detail, _))) = (self.drive, self.values().find(|(r, _)| r.drive_detail))
        {
            return Err(ScenarioError::DetailWithoutDrive {
                source: source.to_string(),
                detail,
            });
        }
        let shaper = self.shaper.unwrap_or_default();
        if let (ShaperKind::None, Some((detail, _))) = (
            shaper,
            self.values().find(|(r, _)| r.section == Section::Shaper),
        ) {
            return Err(ScenarioError::DetailWithoutShaper {
                source: source.to_string(),
                detail,
            });
        }
        params.shaper = Shaping::new(shaper);
        // The crane, the motion, the moves, the shaper; then the drive, on the final ω.
        for (row, v) in self.values().filter(|(r, _)| !r.drive_detail) {
            (row.set)(&mut params, v);
        }
        if let Some(kind) = self.drive {
            let inertia =
                self.get("boom_inertia")
                    .ok_or_else(|| ScenarioError::DriveNeedsInertia {
                        source: source.to_string(),
                    })?;
            params.drive = Some(Drive::new(kind, inertia, params.omega));
            for (row, v) in self.values().filter(|(r, _)| r.drive_detail) {
                (row.set)(&mut params, v);
            }
        }
        params.validated().map_err(param_error)
    }
}

/// The `[task]` table: every key of [`task::FIELDS`] (those left out keep
/// [`Task::default`]'s), each checked against its range.
fn read_task(
    doc: &toml::Table,
    malformed: &impl Fn(String) -> ScenarioError,
) -> Result<Task, ScenarioError> {
    let mut task = Task::default();
    for (key, value) in doc {
        let Some(field) = task::FIELDS.iter().find(|f| f.key == key) else {
            let keys: Vec<_> = task::FIELDS.iter().map(|f| f.key).collect();
            return Err(malformed(format!(
                "unknown key '[task] {key}'; the keys are {}",
                keys.join(", ")
            )));
        };
        let v = match value {
            toml::Value::Float(x) => *x,
            toml::Value::Integer(x) => *x as f64,
            _ => return Err(malformed(format!("[task] {key} must be a number"))),
        };
        (field.set)(&mut task, v);
    }
    task.validate().map_err(malformed)?;
    Ok(task)
}

/// The `[operator]` table: `commands`, an array of tables with `t` and any
/// of the axes' deflections; the messages name the entry.
fn read_operator(
    doc: &toml::Table,
    malformed: &impl Fn(String) -> ScenarioError,
) -> Result<Vec<Command>, ScenarioError> {
    let number = |v: &toml::Value| match v {
        toml::Value::Float(x) => Some(*x),
        toml::Value::Integer(x) => Some(*x as f64),
        _ => None,
    };
    let mut out = Vec::new();
    for (key, value) in doc {
        let toml::Value::Array(entries) = value else {
            return Err(malformed(format!(
                "[operator] {key}: the table holds only commands = [ {{ t = 0.0, slew = 1.0 }}, … ]"
            )));
        };
        if key != "commands" {
            return Err(malformed(format!(
                "unknown key '[operator] {key}'; the key is commands"
            )));
        }
        for (index, entry) in entries.iter().enumerate() {
            let toml::Value::Table(t) = entry else {
                return Err(malformed(format!(
                    "operator command {index} must be a table such as {{ t = 0.0, slew = 1.0 }}"
                )));
            };
            let mut c = Command {
                t: f64::NAN,
                ..Command::default()
            };
            for (k, v) in t {
                let x = number(v).ok_or_else(|| {
                    malformed(format!("operator command {index}: {k} must be a number"))
                })?;
                match k.as_str() {
                    "t" => c.t = x,
                    "slew" => c.slew = Some(x),
                    "hoist" => c.hoist = Some(x),
                    "trolley" => c.trolley = Some(x),
                    _ => {
                        return Err(malformed(format!(
                            "operator command {index}: unknown axis '{k}'; the keys are t, slew, hoist, trolley"
                        )))
                    }
                }
            }
            if c.t.is_nan() && !t.contains_key("t") {
                return Err(malformed(format!("operator command {index} has no time t")));
            }
            out.push(c);
        }
    }
    crate::physics::operator::validate(&out).map_err(|e| malformed(e.to_string()))?;
    Ok(out)
}

/// The `[operator]` table of `commands`, one command a line, every number exact.
fn operator_toml(commands: &[Command]) -> String {
    let mut out = String::from(
        "\n[operator]   # deflections in [-1, 1], each held until the next entry\ncommands = [\n",
    );
    for c in commands {
        out.push_str(&format!("  {{ t = {}", toml_number(c.t)));
        for axis in Axis::ALL {
            if let Some(d) = c.get(axis) {
                out.push_str(&format!(", {} = {}", axis.name(), toml_number(d)));
            }
        }
        out.push_str(" },\n");
    }
    out.push_str("]\n");
    out
}

/// A number as TOML reads it back exactly (a float always has a `.` or an exponent).
fn toml_number(v: f64) -> String {
    let s = crate::format::round_trip(v);
    if s.contains(['.', 'e', 'E']) || !v.is_finite() {
        s
    } else {
        format!("{s}.0")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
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
