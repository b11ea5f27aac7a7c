//! The scenario file: TOML text to a [`Scenario`] and back (every number
//! exact), with the `[task]` and `[operator]` tables.

use super::table::{self, Section};
use super::{known_keys, Scenario, ScenarioError};
use crate::choices::{CraneModel, PAYLOAD_SIDE};
use crate::physics::operator::{Axis, Command};
use crate::physics::task::Task;
use crate::physics::{ControllerKind, DriveKind, MotionKind, ShaperKind};
use std::path::Path;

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
                    let l = PAYLOAD_SIDE;
                    let bad = || {
                        malformed(format!(
                            "payload_size must be [length, width, height] in {}, each from {} to {}",
                            l.unit, l.min, l.max
                        ))
                    };
                    let a = v.as_array().filter(|a| a.len() == 3).ok_or_else(bad)?;
                    let mut size = [0.0; 3];
                    for (i, x) in a.iter().enumerate() {
                        let x = x
                            .as_float()
                            .or_else(|| x.as_integer().map(|i| i as f64))
                            .ok_or_else(bad)?;
                        if l.check(x).is_err() {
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
                ("display", toml::Value::Table(t)) => {
                    for (k, v) in t {
                        let text = match v {
                            toml::Value::String(x) => x.clone(),
                            toml::Value::Boolean(b) => if *b { "on" } else { "off" }.to_string(),
                            toml::Value::Float(x) => crate::format::round_trip(*x),
                            toml::Value::Integer(x) => crate::format::round_trip(*x as f64),
                            _ => {
                                return Err(malformed(format!(
                                    "[display] {k} must be a name, a number or true/false"
                                )))
                            }
                        };
                        s.display.insert(k.clone(), text);
                    }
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
            } else if section == Section::Control && key == "kind" {
                let kind = value.as_str().and_then(ControllerKind::from_name);
                let names: Vec<&str> = ControllerKind::ALL.iter().map(|k| k.name()).collect();
                self.controller = Some(kind.ok_or_else(|| {
                    malformed(format!(
                        "[control] kind must be one of {}",
                        names.join(", ")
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
                Section::Control => self.controller.map(ControllerKind::name),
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
            for row in table::TASK_ROWS {
                if let Some(v) = (row.get)(task) {
                    out.push_str(&format!("{} = {}\n", row.toml, toml_number(v)));
                }
            }
        }
        if !self.display.is_empty() {
            out.push_str("\n[display]   # how it is shown (the app's and render's defaults)\n");
            for (k, v) in &self.display {
                let value = match v.as_str() {
                    "on" => "true".to_string(),
                    "off" => "false".to_string(),
                    _ => match v.parse::<f64>() {
                        Ok(x) if x.is_finite() => toml_number(x),
                        _ => toml::Value::from(v.as_str()).to_string(),
                    },
                };
                out.push_str(&format!("{k} = {value}\n"));
            }
        }
        if let Some(commands) = &self.operator {
            out.push_str(&operator_toml(commands));
        }
        out
    }
}

/// The `[task]` table: every key of [`table::TASK_ROWS`] (those left out
/// keep [`Task::default`]'s), each checked against its range.
fn read_task(
    doc: &toml::Table,
    malformed: &impl Fn(String) -> ScenarioError,
) -> Result<Task, ScenarioError> {
    let mut task = Task::default();
    for (key, value) in doc {
        let Some(row) = table::TASK_ROWS.iter().find(|r| r.toml == key) else {
            let keys: Vec<_> = table::TASK_ROWS.iter().map(|r| r.toml).collect();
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
        let l = &row.limits;
        l.check(v).map_err(|_| {
            malformed(crate::format::out_of_range(
                &format!("[task] {key}"),
                v,
                l.unit,
                l.min,
                l.max,
            ))
        })?;
        (row.set)(&mut task, v);
    }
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
