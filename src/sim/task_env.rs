//! The task mode as an environment for controllers and learning agents
//! (the Python package's Gymnasium environment, `slewsway/SlewingCrane-v0`):
//! bring the payload into the task's zone and hold it there, its sway under
//! the threshold, for the task's hold time ([`crate::physics::task`]).
//!
//! One step is one control period T_c of a run driven from outside
//! ([`super::operated`]): the action's deflections (slew, trolley, hoist,
//! each clamped to [−1, 1]) are the operator's command at the step's start
//! and pass through the axes' rate limiters.
//!
//! **The observation** ([`OBSERVATION`], boom axes: x1 the trailing side,
//! y1 radial outward, z up; SI units):
//! `[φ, φ̇, R, Ṙ, l, l̇, x1, y1, ẋ1, ẏ1, hx1, hy1, tx1, ty1, tz]`: the slew
//! angle and rate, the trolley's radius and rate, the hoist cable's length
//! and rate; the payload's horizontal offset from below the tip (the
//! sensor's reading, with its noise and resolution, where the payload is
//! the measured body) and its velocity (exact); the hook block's offset
//! (the sensor's reading; 0 without a hook block); and the zone's centre
//! seen from the payload (centre − payload, boom axes, m).
//!
//! **The reward** of a step, with d the payload's distance from the zone's
//! centre, d0 that distance at the reset, s the sway and σ the task's
//! threshold: `T_c (1[held] − d/d0 − 0.1 s/σ) + 10·1[done]`, where held is
//! the payload inside the zone with its sway under σ, and done the task
//! completed (the hold time reached): it pays to get there, to get there
//! still, and to stay.
//!
//! `terminated`: the task done (or the exact model failed, which the info
//! says); `truncated`: the episode's time limit reached.
//!
//! **Randomisation** ([`Randomize`]): at each reset, from the environment's
//! own seeded generator (SplitMix64, integer arithmetic, the same draw on
//! every platform), the payload's mass and the cable's length scaled by 1 +
//! u·r (u uniform in [−1, 1]), a mean wind uniform in [0, V] (from the
//! scenario's direction, on its area and force coefficient, else 1 m² and
//! 1.2), and the sensor's noise uniform in [0, σ_n] with a fresh seed.

use super::operated::OperatedRun;
use crate::physics::control::Deflections;
use crate::physics::frames;
use crate::physics::task::{self, Task, TaskRun};
use crate::physics::wind_field::SplitMix64;
use crate::physics::{Params, Sample};
use glam::DVec3;

/// The observation's entries, in order.
pub const OBSERVATION: [&str; 15] = [
    "slew_angle",
    "slew_rate",
    "radius",
    "radius_rate",
    "length",
    "length_rate",
    "payload_x1",
    "payload_y1",
    "payload_vx1",
    "payload_vy1",
    "hook_x1",
    "hook_y1",
    "target_x1",
    "target_y1",
    "target_z",
];

/// The bonus for completing the task.
pub const DONE_BONUS: f64 = 10.0;

/// What a reset may draw ([`TaskEnv`]'s doc): each 0 for none.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Randomize {
    /// The mass's relative spread r (0 to 0.9).
    pub mass: f64,
    /// The cable length's relative spread r (0 to 0.9).
    pub length: f64,
    /// The largest mean wind, m/s.
    pub wind_speed: f64,
    /// The largest sensor noise σ, m.
    pub sensor_noise: f64,
}

impl Randomize {
    /// Checks the spreads; the sentence names the option and its range.
    pub fn check(&self) -> Result<(), String> {
        for (name, v, max) in [
            ("mass", self.mass, 0.9),
            ("length", self.length, 0.9),
            ("wind_speed", self.wind_speed, 50.0),
            ("sensor_noise", self.sensor_noise, 10.0),
        ] {
            if !(v.is_finite() && (0.0..=max).contains(&v)) {
                return Err(format!(
                    "randomize {name} = {v} is out of range: it must be from 0 to {max}"
                ));
            }
        }
        Ok(())
    }
}

/// One step's outcome.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Step {
    pub reward: f64,
    pub terminated: bool,
    pub truncated: bool,
}

/// The environment: the crane, its task, the episode's run.
#[derive(Debug, Clone)]
pub struct TaskEnv {
    base: Params,
    task: Task,
    randomize: Randomize,
    /// The episode's time limit, s.
    time_limit: f64,
    rng: SplitMix64,
    params: Params,
    run: OperatedRun,
    watch: TaskRun,
    /// The payload's distance from the zone's centre at the reset, m.
    d0: f64,
    /// The measured bodies' readings at the step's start (payload, hook).
    readings: ([f64; 2], [f64; 2]),
    /// The sample at the step's start.
    now: Sample,
    failure: Option<String>,
}

impl TaskEnv {
    /// The crane of `base` (for a controller of its own: its control
    /// period is the step) and its `task`, episodes of `time_limit` s.
    pub fn new(
        base: &Params,
        task: Task,
        randomize: Randomize,
        time_limit: f64,
        seed: u64,
    ) -> Result<Self, String> {
        task.validate().map_err(|e| e.to_string())?;
        randomize.check()?;
        if !(time_limit.is_finite() && time_limit > 0.0 && time_limit <= 1e5) {
            return Err(format!(
                "time_limit = {time_limit} s is out of range: it must be above 0 and at most 100000 s"
            ));
        }
        let run = OperatedRun::new(base)?;
        let mut env = TaskEnv {
            base: *base,
            task,
            randomize,
            time_limit,
            rng: SplitMix64(seed),
            params: *base,
            run,
            watch: TaskRun::new(task),
            d0: 1.0,
            readings: ([0.0; 2], [0.0; 2]),
            now: Sample::default(),
            failure: None,
        };
        env.reset(Some(seed))?;
        Ok(env)
    }

    /// A new episode: the generator reseeded when `seed` is given, the
    /// crane drawn, at rest.
    pub fn reset(&mut self, seed: Option<u64>) -> Result<(), String> {
        if let Some(seed) = seed {
            self.rng = SplitMix64(seed);
        }
        let mut p = self.base;
        let r = self.randomize;
        // u uniform in [−1, 1).
        let spread = |rng: &mut SplitMix64| 2.0 * rng.next_unit() - 1.0;
        if r.mass > 0.0 {
            p.mass *= 1.0 + r.mass * spread(&mut self.rng);
        }
        if r.length > 0.0 {
            p.length *= 1.0 + r.length * spread(&mut self.rng);
        }
        if r.wind_speed > 0.0 {
            p.wind.speed = r.wind_speed * self.rng.next_unit();
            if p.wind.area == 0.0 {
                p.wind.area = 1.0;
            }
            if p.wind.cd == 0.0 {
                p.wind.cd = crate::physics::params::DEFAULT_WIND_CD;
            }
        }
        if r.sensor_noise > 0.0 {
            p.control.sensor.noise = r.sensor_noise * self.rng.next_unit();
            p.control.sensor.seed = (self.rng.next_u64() >> 32) as f64;
        }
        self.run = OperatedRun::new(&p)?;
        self.params = p;
        self.watch = TaskRun::new(self.task);
        let s = self.run.sample();
        self.watch.push(&s);
        self.now = s;
        self.d0 = (self.task.centre() - s.payload_in_world)
            .length()
            .max(self.task.size);
        self.failure = None;
        self.measure();
        Ok(())
    }

    /// What the next resets draw.
    pub fn set_randomize(&mut self, randomize: Randomize) -> Result<(), String> {
        randomize.check()?;
        self.randomize = randomize;
        Ok(())
    }

    /// The parameters of this episode (as drawn).
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The task.
    pub fn task(&self) -> &Task {
        &self.task
    }

    /// The episode's run (its commands, its model).
    pub fn run(&self) -> &OperatedRun {
        &self.run
    }

    /// Why the episode ended early, if the exact model failed.
    pub fn failure(&self) -> Option<&str> {
        self.failure.as_deref()
    }

    /// Where the task stands.
    pub fn status(&self) -> task::TaskStatus {
        self.watch.status()
    }

    /// The sensor's readings now (the step's start).
    fn measure(&mut self) {
        let (reading, exact) = self.run.read();
        let read = reading.map_or([0.0; 2], |r| r.offset);
        self.readings = if self.params.hook_mass > 0.0 {
            (exact.1.offset, read)
        } else {
            (read, [0.0; 2])
        };
    }

    /// The observation ([`OBSERVATION`]) into `out`.
    pub fn observe(&self, out: &mut [f64]) {
        let s = &self.now;
        let k = self.run.model().motions().at(s.t);
        let to_target = target_offset(&self.task, s);
        let (payload, hook) = self.readings;
        let v = s.velocity_in_boom;
        let values = [
            k.slew.value,
            k.slew.rate,
            k.radius.value,
            k.radius.rate,
            k.length.value,
            k.length.rate,
            payload[0],
            payload[1],
            v.x,
            v.y,
            hook[0],
            hook[1],
            to_target.x,
            to_target.y,
            to_target.z,
        ];
        for (o, x) in out.iter_mut().zip(values) {
            *o = if x.is_finite() { x } else { 0.0 };
        }
    }

    /// One control period under `action` (slew, trolley, hoist).
    pub fn step(&mut self, action: [f64; 3]) -> Step {
        if self.failure.is_some() {
            return Step {
                terminated: true,
                ..Step::default()
            };
        }
        let d = Deflections {
            slew: action[0],
            trolley: action[1],
            hoist: action[2],
        };
        let result = self
            .run
            .command(d)
            .and_then(|()| self.run.advance_to(self.run.next_instant()));
        let s = self.run.sample();
        if let Err(e) = result.and_then(|()| {
            if s.is_finite() {
                Ok(())
            } else {
                Err(format!("the exact model failed at t = {} s", s.t))
            }
        }) {
            self.failure = Some(e);
            return Step {
                reward: -DONE_BONUS,
                terminated: true,
                truncated: false,
            };
        }
        self.watch.push(&s);
        self.now = s;
        self.measure();
        let status = self.watch.status();
        let sway = task::sway(&s);
        let distance = (self.task.centre() - s.payload_in_world).length();
        let held = status.inside && sway <= self.task.sway;
        let done = status.outcome.is_some();
        let tc = self.run.period();
        let reward = tc
            * (f64::from(u8::from(held)) - distance / self.d0 - 0.1 * sway / self.task.sway)
            + if done { DONE_BONUS } else { 0.0 };
        Step {
            reward,
            terminated: done,
            truncated: !done && s.t >= self.time_limit - 1e-9,
        }
    }

    /// The sample now.
    pub fn sample(&self) -> &Sample {
        &self.now
    }
}

/// The zone's centre seen from `s`'s payload, boom axes, m.
pub fn target_offset(task: &Task, s: &Sample) -> DVec3 {
    frames::boom_from_world_vector(s.slew_angle, task.centre() - s.payload_in_world)
}
