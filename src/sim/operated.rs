//! A run driven from outside, one control period at a time: a controller
//! of the caller's own (a Python function, a learning agent) acts as the
//! crane's operator. At each control instant t = k·T_c (k times the
//! period, never a sum) it is given a [`Measurement`] (the sensor's
//! reading of the hook's offset, else the payload's, in boom axes, and each
//! axis's state and limits) and returns [`Deflections`] for the slew, the
//! trolley and the hoist, which become the operator's command at that
//! instant and pass through the axes' rate limiters
//! ([`crate::physics::operator`]), so no command can exceed an axis's speed
//! or acceleration. A deflection that would carry the hoist or the trolley
//! past its operator bound before the next instant becomes 0 (the axis
//! brakes in time, [`crate::physics::motions::must_brake`]).
//!
//! The commands given are recorded ([`OperatedRun::commands`]): the run is
//! the replay of that track as an `[operator]` table, bit for bit (the
//! model steps to every command and every output time, and a command
//! changes the motions exactly as [`Motions::operated`] builds them).
//!
//! The sensor: without a rate of its own (the only one a run driven from
//! outside takes) it is read at each control instant, with the noise and
//! resolution set, and a reading is delivered after the latency.

use crate::physics::control::{self, Deflections, Measured};
use crate::physics::motions::{self, Motions};
use crate::physics::operator::{Axis, Command};
use crate::physics::params::{Limits, Move};
use crate::physics::sensor::{Reading, Sensor};
use crate::physics::{ExactModel, MoveState, Params, Sample};

/// One axis as the controller sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisReading {
    /// Value (rad or m), rate and acceleration now.
    pub now: MoveState,
    /// The largest rate (|d| = 1), rad/s or m/s.
    pub max_rate: f64,
    /// The acceleration limit, rad/s² or m/s².
    pub accel: f64,
    /// The operator's bounds (m; the slew has none: ±∞).
    pub bounds: (f64, f64),
}

/// What the controller is given at a control instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement {
    /// The control instant t = k·T_c, s.
    pub t: f64,
    /// The sensor's latest delivered reading of the measured body (the
    /// hook, else the payload): its offset from the tip in boom axes
    /// (x1, y1), m, and when it was taken (`None` before the first
    /// reading arrives).
    pub reading: Option<Reading>,
    /// With the ideal sensor, the measured body's exact offset and rate.
    pub exact: Option<Measured>,
    pub slew: AxisReading,
    /// `None` without a trolley (or hoist) drive.
    pub trolley: Option<AxisReading>,
    pub hoist: Option<AxisReading>,
}

/// A run driven by an outside controller, one control period at a time.
#[derive(Debug, Clone)]
pub struct OperatedRun {
    params: Params,
    model: ExactModel,
    commands: Vec<Command>,
    period: f64,
    /// The next control instant's index k (at k·T_c).
    next: u64,
    sensor: Sensor,
}

/// The sentence for a sensor with a rate of its own on a run driven from outside.
pub const SAMPLED_SENSOR: &str = "sensor_rate: a controller of your own reads the sensor at its control instants; leave sensor_rate at 0 (the reading's rate is then the control rate)";

impl OperatedRun {
    /// The crane of `params` at rest, no command yet; its controller acts
    /// every `period` s (from `params`' control period).
    pub fn new(params: &Params) -> Result<Self, String> {
        params.validate().map_err(|e| e.to_string())?;
        if params.control.sensor.rate > 0.0 {
            return Err(SAMPLED_SENSOR.to_string());
        }
        if params.control.is_on() {
            return Err(format!(
                "controller: the run is driven by a controller of your own; the built-in '{}' cannot act as well",
                params.control.kind.name()
            ));
        }
        let motions = Motions::operated(params, &[]).map_err(|e| e.to_string())?;
        let model = ExactModel::operated(params, motions).map_err(|e| e.to_string())?;
        Ok(OperatedRun {
            params: *params,
            model,
            commands: Vec::new(),
            period: params.control.period,
            next: 0,
            sensor: Sensor::new(params.control.sensor, 0.0),
        })
    }

    /// The parameters of this run.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The control period T_c, s.
    pub fn period(&self) -> f64 {
        self.period
    }

    /// The model's time, s.
    pub fn time(&self) -> f64 {
        self.model.time()
    }

    /// The next control instant k·T_c, s.
    pub fn next_instant(&self) -> f64 {
        control::instant(self.period, self.next)
    }

    /// The commands given so far: the run's `[operator]` track.
    pub fn commands(&self) -> &[Command] {
        &self.commands
    }

    /// The exact model (its state, its sample).
    pub fn model(&self) -> &ExactModel {
        &self.model
    }

    /// The sample now.
    pub fn sample(&self) -> Sample {
        self.model.sample()
    }

    /// Advances to `t` (s, at or before the next control instant).
    pub fn advance_to(&mut self, t: f64) -> Result<(), String> {
        self.model.advance_to(t).map_err(|e| e.to_string())
    }

    /// Runs over `grid`: at each control instant the controller is given
    /// the measurement and its deflections are commanded; `row` is called
    /// for each output sample (at a time that is also a control instant,
    /// after the command, as the replay reports it). Stops at the first
    /// error, the controller's own included.
    pub fn run<E: From<String>>(
        &mut self,
        grid: &super::TimeGrid,
        mut controller: impl FnMut(&Measurement) -> Result<Deflections, E>,
        mut row: impl FnMut(&Sample),
    ) -> Result<(), E> {
        for t in grid.times() {
            while self.next_instant() <= t {
                self.advance_to(self.next_instant())?;
                let m = self.measure();
                let d = controller(&m)?;
                self.command(d)?;
            }
            self.advance_to(t)?;
            let s = self.sample();
            if !s.is_finite() {
                return Err(E::from(format!(
                    "the exact model failed at t = {t} s (the run left the range it can be integrated in)"
                )));
            }
            row(&s);
        }
        Ok(())
    }

    /// At the next control instant (the model must be there): the sensor
    /// reads, and the measurement the controller is given.
    pub fn measure(&mut self) -> Measurement {
        let t = self.model.time();
        let (reading, (measured, _)) = self.read();
        let k = self.model.motions().at(t);
        let (hoist_bounds, trolley_bounds) = motions::operator_limits(&self.params);
        let p = &self.params;
        let axis = |now: MoveState, m: Option<Move>, bounds: Limits| {
            m.map(|m| AxisReading {
                now,
                max_rate: m.speed,
                accel: m.accel,
                bounds: (bounds.min, bounds.max),
            })
        };
        Measurement {
            t,
            reading,
            exact: self.params.control.sensor.is_ideal().then_some(measured),
            slew: AxisReading {
                now: k.slew,
                max_rate: p.omega,
                accel: motions::operator_slew_accel(p),
                bounds: (f64::NEG_INFINITY, f64::INFINITY),
            },
            trolley: axis(k.radius, p.trolley, trolley_bounds),
            hoist: axis(k.length, p.hoist, hoist_bounds),
        }
    }

    /// At the next control instant (the model must be there): the sensor
    /// reads, and the reading delivered by now ([`OperatedRun::measure`]
    /// without the axes), with the measured body's and the payload's
    /// exact offsets and rates.
    pub fn read(&mut self) -> (Option<Reading>, (Measured, Measured)) {
        let t = self.model.time();
        let bodies = self.model.bodies();
        let k = self.model.motions().at(t);
        self.sensor
            .read_now(t, bodies.0.offset, [k.slew.value, k.radius.value]);
        (self.sensor.delivered(t).last().copied(), bodies)
    }

    /// The controller's deflections at the control instant the model is
    /// at (each clamped to [−1, 1]; NaN is refused), recorded as the
    /// operator's command there; then the instant after is the next.
    pub fn command(&mut self, d: Deflections) -> Result<(), String> {
        let t = self.model.time();
        let k = self.model.motions().at(t);
        let mut c = Command {
            t,
            ..Command::default()
        };
        for (axis, v, has) in [
            (Axis::Slew, d.slew, true),
            (Axis::Trolley, d.trolley, self.params.trolley.is_some()),
            (Axis::Hoist, d.hoist, self.params.hoist.is_some()),
        ] {
            if v.is_nan() {
                return Err(format!(
                    "the controller's {} deflection at t = {t} s is not a number: it must be in [-1, 1]",
                    axis.name()
                ));
            }
            if !has {
                continue;
            }
            let v = v.clamp(-1.0, 1.0);
            let v = if motions::must_brake(&self.params, &k, axis, v, self.period) {
                0.0
            } else {
                v
            };
            c.set(axis, v);
        }
        let index = self.commands.len();
        self.model.command(&c, index).map_err(|e| e.to_string())?;
        self.commands.push(c);
        self.next += 1;
        Ok(())
    }
}
