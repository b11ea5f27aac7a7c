//! Feedback (PHYSICS.md, "sensors and feedback"): the controller
//! interface, the built-in controllers and the loop that runs them.
//!
//! **The interface.** A [`Controller`] is called at t = k·T_c (k times the
//! period, never a sum) with a [`ControlInput`]: the time, what the sensor
//! has delivered (or, for the ideal sensor, the exact sway), and each axis's
//! state and limits. It returns [`Deflections`] in [−1, 1] for the slew, the
//! trolley and the hoist: the *correction's* rate commands, added to the
//! run's planned motion (a start–stop slew, a move, an operator's track, a
//! shaped reference: the controller's reference). Each passes through the
//! axis's rate limiter ([`super::operator::Correction`]), which gives it only
//! what the plan leaves of the axis's speed and acceleration: over the
//! coming period the planned rate plus the correction's stays within ± the
//! axis's largest rate, and the planned acceleration plus the correction's
//! within ± its acceleration, so no controller can drive an axis beyond its
//! limits. The rate reaches its command at the next instant, at the constant
//! acceleration that takes it there (the zero-order hold the LQR is
//! designed with) where the room allows, else at the room it has
//! ([`super::operator::RateLimited::push_by`]): the run's corners are the
//! control instants. Each control instant (and each sensor sample) is a step boundary
//! of the exact model, so a controlled run replays bit for bit from the
//! commands it recorded ([`Track`]).
//!
//! **The built-in controllers** act on the slew (the tangential sway x1) and
//! the trolley (the radial sway y1), each in its lag coordinate λ (the
//! offset against the axis's direction of travel, from the static
//! equilibrium: the mean wind's deflection and the centrifugal y_dyn of
//! eq 21), with s the tip's offset from the plan (m):
//! * [`Pd`]: the tip's correction speed v = −g_p λ − g_d λ̇ − (k/5) s, the
//!   last term bringing the tip back to its plan (so the boom stops at the
//!   planned angle). Defaults: g_p = 2 ζ_c k, ζ_c = 0.5, g_d = 0
//!   ([`super::params::Control::pd_gains`]).
//! * [`Lqr`]: u = −K z, designed by [`super::lqr`] on eq 15 with the tip's
//!   accelerations as inputs: without a hook block both axes at once on
//!   [s_x, ṡ_x, λ_x, λ̇_x, s_y, ṡ_y, λ_y, λ̇_y] at the current slew rate
//!   (its Coriolis coupling 2φ̇), with one each axis's linearised double
//!   pendulum [s, ṡ, λ_h, λ̇_h, λ_p, λ̇_p] at rest; redesigned when the
//!   cable length has moved by 1 %, the radius by 5 % or the slew rate by 5 % of
//!   k, and when the plan comes to its stop. Weights ([`LQR_WEIGHTS`]):
//!   while the plan moves, the tip's offset from it, the sway and the
//!   acceleration; once it has stopped, the payload's displacement from
//!   its target instead of the tip's, so that the load arrives and hangs
//!   still. The acceleration u asks for the rate ṡ + u T_c at the next
//!   instant.
//!
//! The equilibrium both damp about is where the load hangs still below the
//! tip: under the mean wind, the slew's centrifugal pull (eq 21's y_dyn)
//! and leaning back by u/g under the plan's own tip acceleration u. Under a
//! shaped prescribed plan (without a hook block; not the operator's live
//! assist, whose end is not known ahead) the lean gives way, until the plan
//! ends, to the sway the plan itself gives the crane: the exact model of
//! the same crane on the same plan without feedback, gust or turbulence,
//! run alongside ([`ControlLoop::follows_reference`]). The shaper's own
//! sway is left to the shaper, so an undisturbed run of a shaper that
//! cancels its sway is that shaper's run; the feedback corrects what the
//! shaper does not plan (a gust, a crane other than its design) during the
//! move, and after it whatever sway is left (shaper + feedback).
//!
//! A sampled sensor's readings are turned into a sway and its rate by
//! [`super::sensor::estimate`] over the last tenth of a sway period (at
//! least three readings), extrapolated to the control instant (which also
//! covers the latency). With a hook block only the hook is measured; a
//! built-in controller then takes the payload to swing with it.

use super::kinematics::MoveState;
use super::lqr::{self, Design, HookModel, Weights};
use super::motions::Motions;
use super::operator::{Axis, Command, Correction};
use super::params::{Control, ControllerKind, Params};
use super::sensor::{self, Reading, Sensor};
use std::fmt;

/// A body's horizontal offset from the tip (x1, y1), m, and its rate, m/s,
/// in boom axes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Measured {
    pub offset: [f64; 2],
    pub rate: [f64; 2],
}

impl Measured {
    /// The lags λ (m) and their rates (m/s), slew and trolley, about the
    /// equilibrium `eq` (boom axes, m): λ = x1 − x_eq for the slew (x1
    /// trailing), λ = −(y1 − y_eq) for the trolley (y1 radial).
    pub fn lags(&self, eq: [f64; 2]) -> [(f64, f64); 2] {
        [
            (self.offset[0] - eq[0], self.rate[0]),
            (-(self.offset[1] - eq[1]), -self.rate[1]),
        ]
    }
}

/// One axis as a controller sees it: its state (plan plus correction), the
/// plan alone, the correction alone, and its limits.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AxisState {
    /// Value (rad or m), rate and acceleration now.
    pub now: MoveState,
    /// The planned motion's.
    pub planned: MoveState,
    /// The correction's (the controller's part).
    pub correction: MoveState,
    /// The largest rate (|d| = 1), rad/s or m/s.
    pub max_rate: f64,
    /// The acceleration limit, rad/s² or m/s².
    pub accel: f64,
}

/// What a controller is given at a control instant.
#[derive(Debug, Clone, Copy)]
pub struct ControlInput<'a> {
    /// The control instant t = k·T_c, s.
    pub t: f64,
    /// The control period T_c, s.
    pub period: f64,
    pub slew: AxisState,
    pub trolley: AxisState,
    /// `None` without hoist limits.
    pub hoist: Option<AxisState>,
    /// g, m/s².
    pub gravity: f64,
    /// The hoist cable's length now, m.
    pub length: f64,
    /// The hook block as the design sees it (`None`: none).
    pub hook: Option<HookModel>,
    /// The readings the sensor has delivered, oldest first (empty for the
    /// ideal sensor).
    pub readings: &'a [Reading],
    /// The ideal sensor: the measured body's (the hook's, else the
    /// payload's) exact offset and rate, and the payload's.
    pub exact: Option<(Measured, Measured)>,
    /// Where the measured body and the payload hang still below the tip in
    /// the mean wind and the slew's centrifugal pull, boom axes, m.
    pub equilibrium: ([f64; 2], [f64; 2]),
    /// Where the tip holds the payload still against the wind's change from
    /// its mean: the tip offsets s* the correction aims at (slew, trolley), m.
    pub hold: [f64; 2],
    /// Under a shaped plan, until it ends: the sway the plan itself gives
    /// the crane without feedback or disturbance (the lag λ_ref, m, and its
    /// rate, m/s, per axis: see [`ControlLoop::follows_reference`]), which
    /// the feedback leaves to the shaper (the equilibrium then has no lean
    /// of its own). Zero otherwise.
    pub reference: [(f64, f64); 2],
}

/// A controller's rate commands for the correction, each in [−1, 1].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Deflections {
    pub slew: f64,
    pub trolley: f64,
    pub hoist: f64,
}

/// A feedback controller, called at each control instant.
pub trait Controller: fmt::Debug + Send + Sync {
    /// The correction's deflections for `input`.
    fn command(&mut self, input: &ControlInput<'_>) -> Deflections;
    /// A copy (models are cloned to be rewound).
    fn clone_box(&self) -> Box<dyn Controller>;
}

impl Clone for Box<dyn Controller> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}

/// The built-in controller `params` names (`None`: none).
pub fn built_in(params: &Params) -> Option<Box<dyn Controller>> {
    match params.control.kind {
        ControllerKind::None => None,
        ControllerKind::Pd => {
            let k = (params.gravity / params.length).sqrt();
            let (gain_p, gain_d) = params.control.pd_gains(k);
            Some(Box::new(Pd { gain_p, gain_d }))
        }
        ControllerKind::Lqr => Some(Box::new(Lqr::default())),
    }
}

/// The sway state a controller acts on: each axis's lag λ and rate λ̇ of
/// the measured body and of the payload (`[slew, trolley]`), from the
/// exact state or the readings.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Lags {
    pub measured: [(f64, f64); 2],
    pub payload: [(f64, f64); 2],
}

impl ControlInput<'_> {
    /// The sway √(g/l) of the hoist cable now, rad/s.
    pub fn sway_frequency(&self) -> f64 {
        (self.gravity / self.length).sqrt()
    }

    /// The lags (PHYSICS.md's x1 trailing, y1 radial, from the equilibrium):
    /// λ = x1 − x_eq for the slew, λ = −(y1 − y_eq) for the trolley.
    pub fn lags(&self) -> Lags {
        let (eq_m, eq_p) = self.equilibrium;
        let lag = |m: &Measured, eq: [f64; 2]| {
            let own = m.lags(eq);
            [0, 1].map(|i| {
                let (r, r_rate) = self.reference[i];
                (own[i].0 - r, own[i].1 - r_rate)
            })
        };
        match self.exact {
            Some((measured, payload)) => Lags {
                measured: lag(&measured, eq_m),
                payload: lag(&payload, eq_p),
            },
            None => {
                let window = (0.1 * std::f64::consts::TAU / self.sway_frequency()).max(
                    self.readings
                        .len()
                        .checked_sub(3)
                        .and_then(|i| self.readings.last().map(|l| l.t - self.readings[i].t))
                        .unwrap_or(0.0),
                );
                let r = self.trolley.now;
                let tip = [self.slew.now.value, r.value];
                let tip_rate = [self.slew.now.rate, r.rate];
                let m = sensor::estimate(self.readings, self.t, window, tip, tip_rate)
                    .map(|(offset, rate)| Measured { offset, rate })
                    .unwrap_or(Measured {
                        offset: eq_m,
                        rate: [0.0; 2],
                    });
                let measured = lag(&m, eq_m);
                Lags {
                    measured,
                    payload: measured,
                }
            }
        }
    }

    /// The tip's correction offset s (m) and its rate (m/s) on the slew
    /// (R times the correction's angle) and on the trolley.
    pub fn tip_offsets(&self) -> [(f64, f64); 2] {
        let r = self.trolley.now.value;
        [
            (
                r * self.slew.correction.value - self.hold[0],
                r * self.slew.correction.rate,
            ),
            (
                self.trolley.correction.value - self.hold[1],
                self.trolley.correction.rate,
            ),
        ]
    }

    /// The largest tip speed of the slew (ω R) and the trolley, m/s.
    pub fn tip_speeds(&self) -> [f64; 2] {
        [
            self.slew.max_rate * self.trolley.now.value,
            self.trolley.max_rate,
        ]
    }

    /// The acceleration limits at the tip: the slew's ε R and the trolley's, m/s².
    pub fn tip_accels(&self) -> [f64; 2] {
        [self.slew.accel * self.trolley.now.value, self.trolley.accel]
    }
}

/// Sway-damping PD feedback (see the module's doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pd {
    /// g_p, 1/s.
    pub gain_p: f64,
    /// g_d.
    pub gain_d: f64,
}

impl Controller for Pd {
    fn command(&mut self, input: &ControlInput<'_>) -> Deflections {
        let lags = input.lags();
        let tip = input.tip_offsets();
        let speeds = input.tip_speeds();
        let back = input.sway_frequency() / 5.0;
        let d = |i: usize| {
            let (lag, lag_rate) = lags.measured[i];
            let v = -self.gain_p * lag - self.gain_d * lag_rate - back * tip[i].0;
            v / speeds[i]
        };
        Deflections {
            slew: d(0),
            trolley: d(1),
            hoist: 0.0,
        }
    }

    fn clone_box(&self) -> Box<dyn Controller> {
        Box::new(*self)
    }
}

/// How far the cable length may move before the LQR is redesigned
/// (relative).
pub const REDESIGN: f64 = 0.01;
/// How far the radius may move before the LQR is redesigned (relative):
/// it enters the design only through the slew's acceleration limit at the
/// tip, a Bryson weight (the largest acceptable acceleration), which a few
/// per cent do not change in any sense that matters.
pub const REDESIGN_RADIUS: f64 = 0.05;
/// How far the slew rate may move before the LQR is redesigned, as a
/// fraction of the sway frequency k.
pub const REDESIGN_RATE: f64 = 0.05;

/// The point an LQR was designed at: cable length (m), radius (m), slew
/// rate (rad/s).
#[derive(Debug, Clone, Copy, PartialEq)]
struct DesignPoint {
    length: f64,
    radius: f64,
    rate: f64,
    /// Whether the plan still moves (or has come to its stop).
    moving: bool,
}

impl DesignPoint {
    fn near(&self, other: &DesignPoint, k: f64) -> bool {
        (self.length - other.length).abs() <= REDESIGN * other.length
            && (self.radius - other.radius).abs() <= REDESIGN_RADIUS * other.radius
            && (self.rate - other.rate).abs() <= REDESIGN_RATE * k
            && self.moving == other.moving
    }
}

/// The LQR of the slew and of the trolley (see the module's doc).
#[derive(Debug, Clone, Default)]
pub struct Lqr {
    /// The design and its point: both axes coupled (eq 15 at the slew rate)
    /// without a hook block; with one, each axis's double pendulum at rest.
    designs: Vec<(DesignPoint, Design)>,
    /// Designs made before, the latest last (at most [`KEPT_DESIGNS`]): a
    /// slew braking passes the rates it accelerated through, and the
    /// design of each is kept rather than made again.
    kept: Vec<Vec<(DesignPoint, Design)>>,
}

/// Most earlier LQR designs kept for reuse.
const KEPT_DESIGNS: usize = 32;

/// One axis's LQR weights, by Bryson's rule (the largest acceptable value
/// of each term).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisWeights {
    /// While the plan moves: the tip's offset from the plan, m.
    pub offset: f64,
    /// The sway, m (its rate: k times that).
    pub sway: f64,
    /// The acceleration, as a multiple of the axis's limit at the tip.
    pub accel: f64,
    /// Once the plan has stopped: the payload's own displacement s − λ
    /// from where the plan has it, m (the tip's offset is then free: the
    /// load must arrive and hang still).
    pub payload: f64,
}

/// The LQR's default weights of the slew and the trolley (tuned on
/// `feedback-stop` and `gust-rejection`). The trolley's acceleration is
/// weighted at four times its limit: it saturates for moments, and the
/// radial sway the slew's centrifugal pull leaves settles sooner.
pub const LQR_WEIGHTS: [AxisWeights; 2] = [
    AxisWeights {
        offset: 1.0,
        sway: 0.2,
        accel: 1.0,
        payload: 1.0,
    },
    AxisWeights {
        offset: 1.2,
        sway: 0.3,
        accel: 4.0,
        payload: 0.3,
    },
];

impl Lqr {
    /// The designs for `input` now: one (coupled) or two (an axis each, with
    /// a hook block).
    fn designs(&mut self, input: &ControlInput<'_>) -> &[(DesignPoint, Design)] {
        let k = input.sway_frequency();
        let point = DesignPoint {
            length: input.length,
            radius: input.trolley.now.value,
            rate: if input.hook.is_some() {
                0.0
            } else {
                input.slew.now.rate
            },
            moving: [input.slew, input.trolley]
                .iter()
                .chain(input.hoist.as_ref())
                .any(|a| a.planned.rate != 0.0 || a.planned.accel != 0.0),
        };
        if self.designs.first().is_some_and(|(p, _)| p.near(&point, k)) {
            return &self.designs;
        }
        if let Some(i) = self
            .kept
            .iter()
            .rposition(|d| d.first().is_some_and(|(p, _)| p.near(&point, k)))
        {
            let found = self.kept.remove(i);
            let old = std::mem::replace(&mut self.designs, found);
            self.keep(old);
            return &self.designs;
        }
        let accels = input.tip_accels();
        let weights = [0, 1].map(|i| {
            let w = LQR_WEIGHTS[i];
            let (offset, payload) = if point.moving {
                (w.offset, f64::INFINITY)
            } else {
                (f64::INFINITY, w.payload)
            };
            Weights {
                offset,
                sway: w.sway,
                accel: w.accel * accels[i],
                payload,
            }
        });
        let old = std::mem::take(&mut self.designs);
        self.keep(old);
        self.designs = match input.hook {
            None => lqr::design_coupled(
                input.gravity,
                point.length,
                point.rate,
                input.period,
                weights,
            )
            .map(|d| vec![(point, d)])
            .unwrap_or_default(),
            Some(hook) => weights
                .iter()
                .filter_map(|w| {
                    lqr::design(input.gravity, point.length, Some(hook), input.period, *w)
                })
                .map(|d| (point, d))
                .collect(),
        };
        &self.designs
    }
}

impl Lqr {
    /// Keeps `designs` for reuse (the oldest kept goes beyond
    /// [`KEPT_DESIGNS`]).
    fn keep(&mut self, designs: Vec<(DesignPoint, Design)>) {
        if designs.is_empty() {
            return;
        }
        if self.kept.len() >= KEPT_DESIGNS {
            self.kept.remove(0);
        }
        self.kept.push(designs);
    }
}

impl Controller for Lqr {
    fn command(&mut self, input: &ControlInput<'_>) -> Deflections {
        let lags = input.lags();
        let tip = input.tip_offsets();
        let speeds = input.tip_speeds();
        let period = input.period;
        let hook = input.hook.is_some();
        let designs = self.designs(input);
        // Axis i's state: [s, ṡ, λ, λ̇], and with a hook block the
        // payload's [λ_p, λ̇_p] after.
        let state = |i: usize| {
            let (s, s_rate) = tip[i];
            let (lag, lag_rate) = lags.measured[i];
            let (p, p_rate) = lags.payload[i];
            [s, s_rate, lag, lag_rate, p, p_rate]
        };
        let apply = |gain: &lqr::Mat, row: usize, z: &[f64]| -> f64 {
            let n = gain.cols;
            -gain.data[row * n..(row + 1) * n]
                .iter()
                .zip(z)
                .map(|(k, z)| k * z)
                .sum::<f64>()
        };
        let mut u = [0.0; 2];
        match designs {
            [(_, d)] if !hook => {
                let (x, y) = (state(0), state(1));
                let z = [x[0], x[1], x[2], x[3], y[0], y[1], y[2], y[3]];
                u = [apply(&d.gain, 0, &z), apply(&d.gain, 1, &z)];
            }
            [(_, dx), (_, dy)] => {
                u = [apply(&dx.gain, 0, &state(0)), apply(&dy.gain, 0, &state(1))];
            }
            _ => {}
        }
        let d = |i: usize| (tip[i].1 + u[i] * period) / speeds[i];
        Deflections {
            slew: d(0),
            trolley: d(1),
            hoist: 0.0,
        }
    }

    fn clone_box(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
}

/// The control instant k·T_c of the period `period` (s): k/q when T_c =
/// 1/q for a whole q (so that 20 Hz gives 0.15, on the output grid and the
/// sensor's j/f_s, not 0.15000000000000002), else k times T_c; never a sum.
pub fn instant(period: f64, k: u64) -> f64 {
    let q = (1.0 / period).round();
    if q >= 1.0 && (q * period - 1.0).abs() < 1e-12 {
        k as f64 / q
    } else {
        k as f64 * period
    }
}

/// A recorded command track played back as a controller: at each control
/// instant the deflections the track holds there (the replay of a
/// controlled run, without its controller).
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    commands: Vec<Command>,
    /// The next command not yet taken, and the deflections held.
    next: usize,
    held: Deflections,
}

impl Track {
    pub fn new(commands: Vec<Command>) -> Self {
        Track {
            commands,
            next: 0,
            held: Deflections::default(),
        }
    }
}

impl Controller for Track {
    fn command(&mut self, input: &ControlInput<'_>) -> Deflections {
        while let Some(c) = self.commands.get(self.next).filter(|c| c.t <= input.t) {
            let h = &mut self.held;
            h.slew = c.slew.unwrap_or(h.slew);
            h.trolley = c.trolley.unwrap_or(h.trolley);
            h.hoist = c.hoist.unwrap_or(h.hoist);
            self.next += 1;
        }
        self.held
    }

    fn clone_box(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
}

/// The control loop of a run: the controller, its sensor, the instants and
/// the commands it gave.
#[derive(Debug, Clone)]
pub struct ControlLoop {
    period: f64,
    /// The next control instant's index k (at k·T_c).
    next: u64,
    sensor: Sensor,
    controller: Box<dyn Controller>,
    /// The deflections the controller gave at each instant, clamped to [−1, 1].
    record: Vec<Command>,
    /// Whether the hoist has limits a controller may use.
    hoist: bool,
    /// The plan's corners per axis (slew, trolley, hoist).
    corners: [Vec<f64>; 3],
    /// Whether the feedback leaves a shaped plan's own sway to the shaper
    /// (a shaped plan on a single pendulum).
    follows: bool,
}

/// The axes a correction acts on, in the order of [`Correction::new`]'s limits.
const AXES: [Axis; 3] = [Axis::Slew, Axis::Trolley, Axis::Hoist];

impl ControlLoop {
    /// The loop of `controller` on the run of `params` following `motions`.
    pub fn new(params: &Params, motions: &Motions, controller: Box<dyn Controller>) -> Self {
        let c: &Control = &params.control;
        let sway_period = std::f64::consts::TAU * (params.length / params.gravity).sqrt();
        ControlLoop {
            period: c.period,
            next: 0,
            sensor: Sensor::new(c.sensor, sway_period),
            controller,
            record: Vec::new(),
            hoist: params.hoist.is_some(),
            corners: AXES.map(|a| motions.axis_breakpoints(a)),
            follows: Self::follows(params, motions),
        }
    }

    /// Whether the feedback leaves a shaped plan's own sway to the shaper:
    /// until the plan ends it acts on the sway less the sway the plan
    /// gives the crane by itself (without feedback, gust or turbulence;
    /// [`ControlInput::reference`], which the model runs alongside), so
    /// that it corrects only what the shaper does not plan (a disturbance,
    /// a crane other than the design's) and leaves what the shaper cancels
    /// to the shaper; after the plan ends, whatever sway is left. Otherwise
    /// the equilibrium leans back by the plan's acceleration over g.
    pub fn follows_reference(&self) -> bool {
        self.follows
    }

    /// Whether a run of `params` on `motions` follows its plan's own sway
    /// ([`ControlLoop::follows_reference`]): a shaped plan without a hook
    /// block, prescribed rather than an operator's (whose end is not known
    /// before the operator stops: a live run and its replay must give the
    /// same commands).
    pub fn follows(params: &Params, motions: &Motions) -> bool {
        params.shaper.is_on()
            && params.hook_mass == 0.0
            && !matches!(motions.slew, super::motions::SlewProfile::Operated(_))
    }

    /// The correction `params`' axes allow: the slew at ω and its
    /// acceleration, the trolley's and the hoist's speeds and accelerations.
    pub fn correction(params: &Params) -> Correction {
        let slew_accel = super::motions::operator_slew_accel(params);
        let axis = |m: Option<super::params::Move>| m.map_or((0.0, 0.0), |m| (m.speed, m.accel));
        Correction::new([
            (params.omega, slew_accel),
            axis(params.trolley),
            axis(params.hoist),
        ])
    }

    /// The plan changed (an operator's new command): its corners.
    pub fn replanned(&mut self, motions: &Motions) {
        self.corners = AXES.map(|a| motions.axis_breakpoints(a));
    }

    /// The control period, s.
    pub fn period(&self) -> f64 {
        self.period
    }

    /// The control instant k·T_c, s: k/q when T_c = 1/q for a whole q (so
    /// that 20 Hz gives 0.15, on the output grid and the sensor's j/f_s,
    /// not 0.15000000000000002), else k times T_c; never a sum.
    pub fn instant(&self, k: u64) -> f64 {
        instant(self.period, k)
    }

    /// The next event after the last handled: a control instant or a
    /// sensor sample, s.
    pub fn next_event(&self) -> f64 {
        let control = self.instant(self.next);
        self.sensor
            .next_sample()
            .map_or(control, |s| s.min(control))
    }

    /// The sensor.
    pub fn sensor(&self) -> &Sensor {
        &self.sensor
    }

    /// The deflections given so far, one command per control instant.
    pub fn record(&self) -> &[Command] {
        &self.record
    }

    /// Takes the sensor's sample if one is due at `t`, with the measured
    /// body's offset `offset` (boom axes, m).
    pub fn sample(&mut self, t: f64, offset: [f64; 2], tip: [f64; 2]) {
        if self.sensor.next_sample() == Some(t) {
            self.sensor.take(t, offset, tip);
        }
    }

    /// Whether `t` is the next control instant.
    pub fn is_instant(&self, t: f64) -> bool {
        t == self.instant(self.next)
    }

    /// The controller's turn at the control instant `t`: `input` without
    /// its readings (filled in here), the plan `motions` with the
    /// correction, to push to. Returns the new corner (s): `t` where an
    /// axis's correction changes its acceleration there, else none (a
    /// command that changes nothing leaves the run as it was, and the next
    /// instant is a step boundary anyway).
    pub fn act(&mut self, input: ControlInput<'_>, motions: &mut Motions) -> Option<f64> {
        let t = input.t;
        self.next += 1;
        let spec = *self.sensor.spec();
        let now: [Reading; 1];
        let readings: &[Reading] = if spec.rate > 0.0 {
            self.sensor.delivered(t)
        } else {
            match input.exact {
                // A sensor without a rate of its own but with noise or a
                // resolution: read now.
                Some((m, _)) if !spec.is_ideal() => {
                    let tip = [input.slew.now.value, input.trolley.now.value];
                    now = [self.sensor.read_now(t, m.offset, tip)];
                    &now
                }
                _ => &[],
            }
        };
        let exact = if spec.is_ideal() { input.exact } else { None };
        let input = ControlInput {
            readings,
            exact,
            ..input
        };
        let d = self.controller.command(&input);
        let clean = |v: f64| {
            if v.is_finite() {
                v.clamp(-1.0, 1.0)
            } else {
                0.0
            }
        };
        let d = [clean(d.slew), clean(d.trolley), clean(d.hoist)];
        let mut command = Command {
            t,
            ..Command::default()
        };
        for (axis, v) in AXES.into_iter().zip(d) {
            command.set(axis, v);
        }
        self.record.push(command);
        let t_end = self.instant(self.next);
        let mut pushes: [Option<(Axis, f64, f64)>; 3] = [None; 3];
        let correction = motions.correction()?;
        for (i, (axis, v)) in AXES.into_iter().zip(d).enumerate() {
            if axis == Axis::Hoist && !self.hoist {
                continue;
            }
            let r = correction.axis(axis);
            let (max_rate, accel) = (r.max_rate(), r.accel());
            if max_rate <= 0.0 {
                continue;
            }
            // The plan over the coming period: its rate at each corner and at
            // the end, its largest acceleration.
            let planned = |s: f64| axis_state(&motions.planned_at(s), axis);
            let inside = self.corners[i]
                .iter()
                .copied()
                .filter(|&c| c > t && c < t_end);
            let mut lo = -max_rate;
            let mut hi = max_rate;
            let first = planned(t).accel;
            let (mut accel_lo, mut accel_hi) = (first, first);
            let mut from = t;
            for c in inside.chain([t_end]) {
                let rate = planned(c).rate;
                lo = lo.max(-max_rate - rate);
                hi = hi.min(max_rate - rate);
                let a = planned(0.5 * (from + c)).accel;
                accel_lo = accel_lo.min(a);
                accel_hi = accel_hi.max(a);
                from = c;
            }
            let now = r.state(t).rate;
            // The plan at its cruise may sit a rounding above the largest
            // rate: that is no reason to move.
            let slack = 1e-12 * max_rate;
            let (lo, hi) = (lo - slack, hi + slack);
            let target = if lo <= hi {
                (v * max_rate).clamp(lo, hi)
            } else {
                now
            };
            // Speeding the correction up leaves the plan's largest
            // acceleration under the limit; slowing it, the plan's smallest.
            let room = if target > now {
                accel - accel_hi
            } else {
                accel + accel_lo
            };
            pushes[i] = Some((axis, target / max_rate, room));
        }
        // Each axis's rate reaches its command at the next instant (or moves
        // at its room all period): the corners are at the instants.
        let mut corner = false;
        if let Some(c) = motions.correction_mut() {
            for (axis, d, accel) in pushes.into_iter().flatten() {
                let r = c.axis_mut(axis);
                let before = r.accel_before(t);
                r.push_by(t, t_end, d, accel);
                corner |= r.state(t).accel != before;
            }
        }
        corner.then_some(t)
    }
}

/// The state of `axis` in `k`.
fn axis_state(k: &super::kinematics::Kinematics, axis: Axis) -> MoveState {
    match axis {
        Axis::Slew => k.slew,
        Axis::Trolley => k.radius,
        Axis::Hoist => k.length,
    }
}
