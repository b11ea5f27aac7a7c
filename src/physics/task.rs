//! The task mode, for teaching: bring the payload into a target zone and
//! hold it there, still. A [`Task`] is a zone (a vertical cylinder around a
//! point given by its slew angle, its distance from the slewing axis and its
//! height) and a sway threshold; a [`TaskRun`] watches a run's samples and
//! says when the task is done: the payload inside the zone with its sway
//! under the threshold for [`Task::hold`] seconds without a break.
//!
//! Heights are the inertial frame's z2 (PHYSICS.md): 0 at the boom tip's
//! height, −l for a payload hanging at rest on a cable of length l. The sway
//! is PHYSICS.md's: the horizontal distance between the payload and the
//! tip's vertical.

use super::params::{Limits, ParamError};
use super::sample::Sample;
use glam::DVec2;

/// A target zone and what "still" means there.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Task {
    /// Slew angle of the zone's centre, rad (counterclockwise from +x2).
    pub angle: f64,
    /// Distance of the zone's centre from the slewing axis, m.
    pub radius: f64,
    /// Height z2 of the zone's centre, m (0 at the boom tip, −l hanging).
    pub height: f64,
    /// The zone's size, m: its horizontal radius and its vertical half-height.
    pub size: f64,
    /// The sway threshold, m.
    pub sway: f64,
    /// How long the payload must stay inside and still, s.
    pub hold: f64,
}

/// The zone's slew angle, degrees (as typed; stored in radians).
pub const TASK_ANGLE: Limits = Limits {
    name: "zone angle",
    symbol: "φ_z",
    unit: "°",
    min: -3600.0,
    max: 3600.0,
};
/// The zone's distance from the slewing axis, m.
pub const TASK_RADIUS: Limits = Limits {
    name: "zone radius from the axis",
    symbol: "R_z",
    unit: "m",
    min: 0.0,
    max: 200.0,
};
/// The zone's height z2, m (0 at the boom tip, −l hanging).
pub const TASK_HEIGHT: Limits = Limits {
    name: "zone height",
    symbol: "z_z",
    unit: "m",
    min: -200.0,
    max: 0.0,
};
/// The zone's size: its horizontal radius and vertical half-height, m.
pub const TASK_SIZE: Limits = Limits {
    name: "zone size",
    symbol: "r_z",
    unit: "m",
    min: 1e-3,
    max: 50.0,
};
/// The sway threshold, m.
pub const TASK_SWAY: Limits = Limits {
    name: "sway threshold",
    symbol: "s_z",
    unit: "m",
    min: 1e-4,
    max: 10.0,
};
/// How long the payload must stay inside and still, s.
pub const TASK_HOLD: Limits = Limits {
    name: "hold time",
    symbol: "t_h",
    unit: "s",
    min: 0.1,
    max: 60.0,
};

impl Default for Task {
    /// The paper's crane: the payload carried a quarter turn and lowered by
    /// 10 cm, within 3 cm, its sway under 1 cm for 2 s.
    fn default() -> Self {
        Task {
            angle: std::f64::consts::FRAC_PI_2,
            radius: 0.492,
            height: -0.925,
            size: 0.03,
            sway: 0.01,
            hold: 2.0,
        }
    }
}

impl Task {
    /// A task for the crane of boom radius `radius` and cable `length` (m):
    /// the payload a quarter turn round, at its radius and height, within a
    /// zone of a twentieth of the cable, swaying under a third of that.
    pub fn for_crane(radius: f64, length: f64) -> Self {
        let size = (0.05 * length).clamp(TASK_SIZE.min, TASK_SIZE.max);
        Task {
            angle: std::f64::consts::FRAC_PI_2,
            radius,
            height: -length,
            size,
            sway: size / 3.0,
            hold: 2.0,
        }
    }

    /// Checks every number against its range; the error names it and the range.
    pub fn validate(&self) -> Result<(), ParamError> {
        for (limits, v) in [
            (TASK_ANGLE, self.angle.to_degrees()),
            (TASK_RADIUS, self.radius),
            (TASK_HEIGHT, self.height),
            (TASK_SIZE, self.size),
            (TASK_SWAY, self.sway),
            (TASK_HOLD, self.hold),
        ] {
            limits.check(v)?;
        }
        Ok(())
    }

    /// The zone's centre in the inertial frame, m.
    pub fn centre(&self) -> glam::DVec3 {
        glam::DVec3::new(
            self.radius * self.angle.cos(),
            self.radius * self.angle.sin(),
            self.height,
        )
    }

    /// Whether the payload of `s` is inside the zone.
    pub fn contains(&self, s: &Sample) -> bool {
        let c = self.centre();
        let p = s.payload_in_world;
        let horizontal = DVec2::new(p.x - c.x, p.y - c.y).length();
        horizontal <= self.size && (p.z - c.z).abs() <= self.size
    }
}

/// The sway of a sample: the payload's horizontal distance from the tip's
/// vertical, m.
pub fn sway(s: &Sample) -> f64 {
    DVec2::new(s.payload_in_boom.x, s.payload_in_boom.y).length()
}

/// How a finished task went.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TaskOutcome {
    /// When the task was done (the hold completed), s from the start.
    pub time: f64,
    /// The largest sway on the way, until the payload arrived to stay, m.
    pub max_sway: f64,
    /// The largest sway while it was held in the zone, m (under the threshold).
    pub arrival_sway: f64,
}

/// A task watched over a run: fed the run's samples in time order.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskRun {
    pub task: Task,
    /// Time of the last sample taken, s.
    last_t: f64,
    /// Since when the payload has been inside and still, s.
    inside_since: Option<f64>,
    /// The largest sway before the current stay, and during it, m.
    max_sway: f64,
    stay_sway: f64,
    /// Whether the last sample was inside the zone (still or not).
    inside: bool,
    outcome: Option<TaskOutcome>,
}

/// Where a task stands at the last sample taken.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaskStatus {
    /// Time of the last sample, s.
    pub elapsed: f64,
    /// Whether the payload is in the zone now.
    pub inside: bool,
    /// How long it has been inside and still, s.
    pub held: f64,
    /// The largest sway so far (until arrival once done), m.
    pub max_sway: f64,
    /// The task's result, once done.
    pub outcome: Option<TaskOutcome>,
}

impl TaskRun {
    /// A task not started.
    pub fn new(task: Task) -> Self {
        TaskRun {
            task,
            last_t: f64::NEG_INFINITY,
            inside_since: None,
            max_sway: 0.0,
            stay_sway: 0.0,
            inside: false,
            outcome: None,
        }
    }

    /// Takes the next sample (older or repeated ones are ignored; nothing
    /// changes once the task is done).
    pub fn push(&mut self, s: &Sample) {
        if s.t <= self.last_t || self.outcome.is_some() || !s.is_finite() {
            return;
        }
        self.last_t = s.t;
        let sway = sway(s);
        self.inside = self.task.contains(s);
        if self.inside && sway <= self.task.sway {
            let since = *self.inside_since.get_or_insert(s.t);
            self.stay_sway = self.stay_sway.max(sway);
            // On the 0.01 s grid, 2 s is 200 steps: a hair of round-off allowed.
            if s.t - since >= self.task.hold - 1e-9 {
                self.outcome = Some(TaskOutcome {
                    time: s.t,
                    max_sway: self.max_sway,
                    arrival_sway: self.stay_sway,
                });
            }
        } else {
            // The stay is broken: its sway counts as on the way.
            self.max_sway = self.max_sway.max(self.stay_sway).max(sway);
            self.stay_sway = 0.0;
            self.inside_since = None;
        }
    }

    /// Takes every sample of `samples` after the last one taken.
    pub fn extend(&mut self, samples: &[Sample]) {
        let from = samples.partition_point(|s| s.t <= self.last_t);
        for s in &samples[from..] {
            self.push(s);
        }
    }

    /// Where the task stands.
    pub fn status(&self) -> TaskStatus {
        TaskStatus {
            elapsed: self.last_t.max(0.0),
            inside: self.inside,
            held: self.inside_since.map_or(0.0, |t0| self.last_t - t0),
            max_sway: self.max_sway.max(self.stay_sway),
            outcome: self.outcome,
        }
    }

    /// The result, once done.
    pub fn outcome(&self) -> Option<TaskOutcome> {
        self.outcome
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    /// A sample with the payload at `world`, swaying `sway` m (along x1).
    fn at(t: f64, world: DVec3, sway: f64) -> Sample {
        Sample {
            t,
            payload_in_world: world,
            payload_in_boom: DVec3::new(sway, 0.0, 0.0),
            ..Sample::default()
        }
    }

    #[test]
    fn done_after_holding_still_in_the_zone() {
        let task = Task::default();
        let c = task.centre();
        let mut run = TaskRun::new(task);
        // On the way: far off, swinging 5 cm.
        for i in 0..100 {
            run.push(&at(f64::from(i) * 0.01, DVec3::ZERO, 0.05));
        }
        // Arrives, but sways too much for 1 s; then still.
        for i in 100..200 {
            run.push(&at(f64::from(i) * 0.01, c, 0.02));
        }
        assert_eq!(run.status().held, 0.0);
        for i in 200..=400 {
            run.push(&at(f64::from(i) * 0.01, c, 0.004));
        }
        let o = run.outcome().unwrap();
        assert!((o.time - 4.0).abs() < 1e-9, "{o:?}");
        assert_eq!(o.max_sway, 0.05);
        assert_eq!(o.arrival_sway, 0.004);
    }

    #[test]
    fn leaving_the_zone_restarts_the_hold() {
        let task = Task::default();
        let c = task.centre();
        let mut run = TaskRun::new(task);
        for i in 0..150 {
            run.push(&at(f64::from(i) * 0.01, c, 0.0));
        }
        // Out by more than the zone's size, vertically.
        run.push(&at(1.5, c - DVec3::Z * 0.05, 0.0));
        assert!(!run.status().inside);
        for i in 151..300 {
            run.push(&at(f64::from(i) * 0.01, c, 0.0));
        }
        assert!(run.outcome().is_none(), "only 1.49 s since it came back");
        for i in 300..400 {
            run.push(&at(f64::from(i) * 0.01, c, 0.0));
        }
        assert!((run.outcome().unwrap().time - 3.51).abs() < 1e-9);
    }

    #[test]
    fn bad_numbers_are_refused_by_name() {
        let task = Task {
            sway: 0.0,
            ..Task::default()
        };
        let e = task.validate().unwrap_err().to_string();
        assert!(e.contains("sway threshold") && e.contains("0.0001"), "{e}");
    }
}
