//! The rules that combine scenarios (a file under the command line's flags
//! or a link's keys) and the conversion to and from [`Params`].

use super::table::{self, ParamRow, Section};
use super::{Scenario, ScenarioError};
use crate::physics::task::Task;
use crate::physics::{Control, ControllerKind, Drive, MotionKind, Params, ShaperKind, Shaping};

impl Scenario {
    /// The scenario describing `params` exactly: every row that applies,
    /// the first of rows that set the same parameter (ω, not T).
    pub fn from_params(params: &Params) -> Self {
        let mut s = Scenario {
            motion: Some(params.motion.kind()),
            drive: params.drive.map(|d| d.kind),
            shaper: params.shaper.is_on().then_some(params.shaper.kind),
            controller: params.control.is_on().then_some(params.control.kind),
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
        for (k, v) in &over.display {
            self.display.insert(k.clone(), v.clone());
        }
        if let Some(shaper) = over.shaper {
            self.shaper = Some(shaper);
            if shaper == ShaperKind::None {
                self.values
                    .retain(|k, _| !table::row(k).is_some_and(|r| r.section == Section::Shaper));
            }
        }
        if let Some(controller) = over.controller {
            self.controller = Some(controller);
            if controller == ControllerKind::None {
                self.values
                    .retain(|k, _| !table::row(k).is_some_and(|r| r.section == Section::Control));
            }
        }
        for (row, v) in over.values() {
            self.set(row, v);
        }
        if over.task_values.is_empty() {
            return self;
        }
        // Numbers of the task given alone: on the scenario's task, else on
        // the zone that suits this crane (the paper's where it is refused).
        let mut task = self.task.unwrap_or_else(|| {
            let p = self.params("").unwrap_or_else(|_| Params::paper());
            Task::for_crane(p.radius, p.length)
        });
        for (row, v) in over.task_values() {
            (row.set)(&mut task, v);
        }
        self.task = Some(task);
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
        let controller = self.controller.unwrap_or_default();
        if let (ControllerKind::None, Some((detail, _))) = (
            controller,
            self.values().find(|(r, _)| r.section == Section::Control),
        ) {
            return Err(ScenarioError::DetailWithoutController {
                source: source.to_string(),
                detail,
            });
        }
        params.control = Control {
            kind: controller,
            ..Control::default()
        };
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
        if let Some(task) = &self.task {
            task.validate().map_err(param_error)?;
        }
        params.validated().map_err(param_error)
    }
}
