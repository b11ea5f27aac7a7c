//! A run as a front end asks for it: a preset or a scenario file, then
//! single-parameter overrides (the command line's flags, the Python
//! package's keywords). One path from the request to the validated
//! parameters, so that every front end refuses a bad value with the same
//! sentence.

use super::table::{ParamRow, Section};
use super::{preset, Scenario, ScenarioError};
use crate::physics::{ControllerKind, Motions, Params};
use std::path::PathBuf;

/// A preset or a scenario file (the paper's preset when neither), and the
/// values laid over it.
#[derive(Debug, Clone, Default)]
pub struct Request {
    /// A preset's name.
    pub preset: Option<String>,
    /// A scenario TOML file (wins over `preset`).
    pub file: Option<PathBuf>,
    /// What the front end gives on top (its kinds and its rows).
    pub over: Scenario,
}

impl Request {
    /// The scenario asked for (base, then overrides), and its name for
    /// messages ("preset 'paper' with the given flags").
    pub fn scenario(&self) -> Result<(Scenario, String), ScenarioError> {
        let (base, source) = match (&self.preset, &self.file) {
            (_, Some(path)) => (Scenario::load(path)?, path.display().to_string()),
            (Some(name), None) => (preset(name)?, format!("preset '{name}'")),
            (None, None) => (preset("paper")?, "preset 'paper'".to_string()),
        };
        let source = if self.over.is_empty() {
            source
        } else {
            format!("{source} with the given flags")
        };
        Ok((base.overridden_by(&self.over), source))
    }

    /// The validated parameters, and the scenario's name for messages.
    pub fn params(&self) -> Result<(Params, String), ScenarioError> {
        let (s, source) = self.scenario()?;
        let p = s.params(&source)?;
        Ok((p, source))
    }

    /// The validated parameters and, when the scenario has an operator's
    /// command track, the motions it gives them; the error is the sentence
    /// a user is shown.
    pub fn run(&self) -> Result<(Params, Option<Motions>), String> {
        let (s, source) = self.scenario().map_err(|e| e.to_string())?;
        let p = s.params(&source).map_err(|e| e.to_string())?;
        let motions = match &s.operator {
            Some(commands) => {
                Some(Motions::operated(&p, commands).map_err(|e| format!("{source}: {e}"))?)
            }
            None => None,
        };
        Ok((p, motions))
    }

    /// The parameters for a run driven by a controller of the caller's own
    /// ([`crate::sim::operated`]): the control section's rows (the period,
    /// the sensor) apply to it, checked as for a built-in controller (the
    /// same sentences), and a scenario's built-in controller gives way to
    /// it; an operator's track in the scenario is refused (the controller
    /// is the operator; an empty one, a boom left where it is, gives way).
    pub fn outside_controlled(&self) -> Result<Params, String> {
        let (s, source) = self.scenario().map_err(|e| e.to_string())?;
        if s.operator.as_ref().is_some_and(|track| !track.is_empty()) {
            return Err(format!(
                "{source}: its [operator] track drives the crane; a controller of your own drives it instead: leave one out"
            ));
        }
        self.outside_controlled_keeping_track()
    }

    /// [`Request::outside_controlled`] for a controller that corrects the
    /// run's plan, an operator's track included (which stays).
    pub fn outside_controlled_keeping_track(&self) -> Result<Params, String> {
        let (mut s, source) = self.scenario().map_err(|e| e.to_string())?;
        s.operator = None;
        // The crane without a built-in controller, then the control rows
        // on it, validated as the built-in controllers' are.
        let control: Vec<(&'static ParamRow, f64)> = s
            .values()
            .filter(|(r, _)| r.section == Section::Control)
            .collect();
        s.values
            .retain(|k, _| !control.iter().any(|(r, _)| r.key == *k));
        s.controller = Some(ControllerKind::None);
        let mut p = s.params(&source).map_err(|e| e.to_string())?;
        for (row, v) in control {
            (row.set)(&mut p, v);
        }
        p.validate().map_err(|e| format!("{source}: {e}"))?;
        Ok(p)
    }
}
