//! A run as a front end asks for it: a preset or a scenario file, then
//! single-parameter overrides (the command line's flags, the Python
//! package's keywords). One path from the request to the validated
//! parameters, so that every front end refuses a bad value with the same
//! sentence.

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
    /// the sensor) apply to it as to a built-in one, which gives way to it;
    /// an operator's track in the scenario is refused (the controller is
    /// the operator).
    pub fn outside_controlled(&self) -> Result<Params, String> {
        let (_, source) = self.scenario().map_err(|e| e.to_string())?;
        let mut request = self.clone();
        // Checked as for a built-in controller (the same sentences), then
        // switched off: the caller's takes its place.
        request.over.controller = Some(ControllerKind::Pd);
        let (s, _) = request.scenario().map_err(|e| e.to_string())?;
        if s.operator.as_ref().is_some_and(|track| !track.is_empty()) {
            return Err(format!(
                "{source}: its [operator] track drives the crane; a controller of your own drives it instead: leave one out"
            ));
        }
        let mut p = s.params(&source).map_err(|e| e.to_string())?;
        p.control.kind = ControllerKind::None;
        Ok(p)
    }
}
