//! The motions a run follows: the slew φ(t) ([`SlewProfile`]: the paper's
//! uniform slew, a start–stop move or an operator's rate-limited commands),
//! the hoist l(t) and the trolley R(t) ([`Motions`]), each with its rate and
//! acceleration and the corners where an integrator must end a step.
//!
//! A shaper's impulses are resolved once, into the motions
//! ([`Motions::new`] takes them; [`super::antisway::impulses`] computes them
//! for a run): the motions are the only place a shaped command exists.

use super::kinematics::{Kinematics, MoveState};
use super::moves::Trapezoid;
use super::operator::{validate, Axis, Command, Correction, RateLimited, TrackError};
use super::params::{DriveKind, Limits, Move, Params, SlewMotion, LENGTH, RADIUS};
use super::shaper::{Impulses, ShaperKind};
use std::fmt;
use std::sync::Arc;

/// A slewing motion resolved for one cruise rate ω: cheap to evaluate at any t.
// A start–stop profile holds its shaper's impulses inline (up to 16, a
// two-mode ZVDD): made once per run and read at every node, where a box
// would add an indirection to each evaluation.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum SlewProfile {
    /// φ_e = ωt (the paper's, eq 19: already turning at t = 0).
    Uniform { omega: f64 },
    /// From rest at φ = 0 at t = 0, the trapezoidal move of PHYSICS.md to the
    /// target angle (triangular when the target is too near to reach ω);
    /// at rest there afterwards.
    StartStop(Trapezoid),
    /// Driven by an operator's command track through the rate limiter
    /// (from rest at φ = 0).
    Operated(Arc<RateLimited>),
}

impl SlewProfile {
    /// Resolves the motion of `params` (assumed validated), its rate
    /// command convolved with `impulses` (a shaper's; [`Impulses::UNIT`]
    /// unshaped).
    pub fn new(params: &Params, impulses: Impulses) -> Self {
        match params.motion {
            SlewMotion::Uniform => SlewProfile::Uniform {
                omega: params.omega,
            },
            SlewMotion::StartStop {
                stop_angle,
                max_accel,
            } => SlewProfile::StartStop(
                Trapezoid::new(0.0, stop_angle, 0.0, params.omega, max_accel).shaped(impulses),
            ),
        }
    }

    /// The slew `params` plans with its shaper's design impulses (for the
    /// exact shaper, its ZVD start): what a picture can draw before any
    /// sample of the run, without running the model.
    pub fn designed(params: &Params) -> Self {
        Self::new(params, params.shaper_design())
    }

    /// φ_e, φ̇_e, φ̈_e at time `t` (s, t ≥ 0; earlier times are the start).
    pub fn state(&self, t: f64) -> MoveState {
        match self {
            SlewProfile::Uniform { omega } => MoveState {
                value: omega * t,
                rate: *omega,
                accel: 0.0,
            },
            SlewProfile::StartStop(m) => m.state(t),
            SlewProfile::Operated(r) => r.state(t),
        }
    }

    /// Times where φ̈_e jumps; an integrator should end a step on each.
    pub fn breakpoints(&self) -> Vec<f64> {
        match self {
            SlewProfile::Uniform { .. } => Vec::new(),
            SlewProfile::StartStop(m) => m.breakpoints(),
            SlewProfile::Operated(r) => r.breakpoints(),
        }
    }

    /// Time at which the boom comes to rest, s (`None` for a slew that never stops).
    pub fn stop_time(&self) -> Option<f64> {
        match self {
            SlewProfile::Uniform { .. } => None,
            SlewProfile::StartStop(m) => Some(m.stop_time()),
            SlewProfile::Operated(r) => r.rest_time(),
        }
    }

    /// The largest slew rate the motion reaches, rad/s.
    pub fn peak_rate(&self) -> f64 {
        match self {
            SlewProfile::Uniform { omega } => *omega,
            SlewProfile::StartStop(m) => m.peak_rate(),
            SlewProfile::Operated(r) => r.peak_rate(),
        }
    }

    /// The largest |φ̈_e| of the motion, rad/s².
    pub fn peak_accel(&self) -> f64 {
        match self {
            SlewProfile::Uniform { .. } => 0.0,
            SlewProfile::StartStop(m) => m.accel(),
            SlewProfile::Operated(r) => r.accel(),
        }
    }
}

/// How the hoist or the trolley moves: a trapezoidal move to a target, or
/// an operator's commands through the rate limiter.
// The move holds its impulses inline, as [`SlewProfile`] does.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
enum AxisMotion {
    Move(Trapezoid),
    Operated(Arc<RateLimited>),
}

impl AxisMotion {
    fn state(&self, t: f64) -> MoveState {
        match self {
            AxisMotion::Move(m) => m.state(t),
            AxisMotion::Operated(r) => r.state(t),
        }
    }

    fn breakpoints(&self) -> Vec<f64> {
        match self {
            AxisMotion::Move(m) => m.breakpoints(),
            AxisMotion::Operated(r) => r.breakpoints(),
        }
    }

    /// When it comes to rest for good (an operated axis left moving: never).
    fn stop_time(&self) -> Option<f64> {
        match self {
            AxisMotion::Move(m) => Some(m.stop_time()),
            AxisMotion::Operated(r) => r.rest_time(),
        }
    }

    /// (smallest, largest value, largest |rate|, acceleration bound), from `v0`.
    fn extremes(&self, v0: f64) -> (f64, f64, f64, f64) {
        match self {
            AxisMotion::Move(m) => (
                v0.min(m.target()),
                v0.max(m.target()),
                m.peak_rate(),
                m.accel(),
            ),
            AxisMotion::Operated(r) => {
                let (lo, hi) = r.range();
                (lo, hi, r.peak_rate(), r.accel())
            }
        }
    }
}

/// Why an operator's command track cannot drive this crane.
#[derive(Debug, Clone, PartialEq)]
pub enum OperatorError {
    /// The track itself is malformed.
    Track(TrackError),
    /// Commands for an axis the scenario has no drive for.
    NoDrive { index: usize, axis: Axis },
    /// The hoist or the trolley driven out of the operator's bounds.
    Range {
        axis: Axis,
        value: f64,
        limits: Limits,
    },
    /// A motor drive (eq 8) has no rate to command.
    DrivenBoom,
    /// The exact shaper: it is designed for one prescribed stop.
    Shaped,
}

impl fmt::Display for OperatorError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OperatorError::Track(e) => e.fmt(f),
            OperatorError::NoDrive { index, axis } => {
                let flag = match axis {
                    Axis::Hoist => "a [hoist] table (or --hoist-speed and --hoist-accel)",
                    _ => "a [trolley] table (or --trolley-speed and --trolley-accel)",
                };
                write!(
                    f,
                    "operator command {index}: the scenario has no {} drive for its {} deflection: give {flag}",
                    axis.name(),
                    axis.name()
                )
            }
            OperatorError::Range {
                axis,
                value,
                limits: l,
            } => f.write_str(&crate::format::out_of_range(
                &format!(
                    "the operator's {} commands take the {} {}",
                    axis.name(),
                    l.name,
                    l.symbol
                ),
                *value,
                l.unit,
                l.min,
                l.max,
            )),
            OperatorError::Shaped => write!(
                f,
                "the exact shaper is designed for one prescribed stop, not for an operator's commands: give --shaper zv, zvd, zvdd or ei (the live anti-sway assist) or none"
            ),
            OperatorError::DrivenBoom => write!(
                f,
                "operator commands set a slew rate, which a motor drive (--drive motor) cannot follow: give --drive speed (its speed loop then tracks the commanded rate) or no drive"
            ),
        }
    }
}

impl std::error::Error for OperatorError {}

/// The prescribed motions of a run: the slew, the hoist and the trolley,
/// with the shaper's impulses they were shaped by.
#[derive(Debug, Clone, PartialEq)]
pub struct Motions {
    pub slew: SlewProfile,
    hoist: Option<AxisMotion>,
    trolley: Option<AxisMotion>,
    length: f64,
    radius: f64,
    /// The slew a speed drive tracks (its reference): the planned slew, or
    /// for a boom driven on a uniform slew, which has no stop, the paper's
    /// 180° stop.
    pub reference: SlewProfile,
    /// How the boom is driven (`None`: the slew is prescribed).
    drive: Option<DriveKind>,
    /// A speed drive's creep: how long its loop goes on moving the boom
    /// after the reference has stopped ([`settle_time`]), s.
    settle: f64,
    /// The impulses every rate command here is convolved with.
    impulses: Impulses,
    /// A controller's correction, added to the slew, the trolley and the
    /// hoist (`None`: the motions as planned).
    correction: Option<Arc<Correction>>,
}

impl Motions {
    /// The motions of `params` (assumed validated), every rate command (the
    /// slew's, the hoist's, the trolley's) convolved with `impulses`.
    pub fn new(params: &Params, impulses: Impulses) -> Self {
        let trapezoid = |m: Option<Move>, from: f64| -> Option<AxisMotion> {
            m.filter(|m| m.target != from).map(|m| {
                AxisMotion::Move(
                    Trapezoid::new(from, m.target, m.start, m.speed, m.accel).shaped(impulses),
                )
            })
        };
        let slew = SlewProfile::new(params, impulses);
        let reference = match (params.drive, params.motion) {
            (Some(_), SlewMotion::Uniform) => SlewProfile::new(
                &Params {
                    motion: SlewMotion::STOP_AT_180,
                    ..*params
                },
                impulses,
            ),
            _ => slew.clone(),
        };
        Motions {
            slew,
            reference,
            hoist: trapezoid(params.hoist, params.length),
            trolley: trapezoid(params.trolley, params.radius),
            length: params.length,
            radius: params.radius,
            drive: params.drive.map(|d| d.kind),
            settle: settle_time(params),
            impulses,
            correction: None,
        }
    }

    /// The motions of `params` unshaped (as if it had no shaper).
    pub fn unshaped(params: &Params) -> Self {
        Self::new(params, Impulses::UNIT)
    }

    /// The motions an operator's `commands` give the crane of `params`
    /// (PHYSICS.md and [`super::operator`]): the boom from rest at φ = 0,
    /// its rate up to ω at the start–stop acceleration (0.1 rad/s² unless
    /// given); the hoist and the trolley at their moves' speeds and
    /// accelerations. An axis no command names stays still. With a linear
    /// shaper (the anti-sway assist) the limited rates are convolved with
    /// its impulses, `params`' shaper designed at its design point.
    pub fn operated(params: &Params, commands: &[Command]) -> Result<Self, OperatorError> {
        validate(commands).map_err(OperatorError::Track)?;
        if params.drive.is_some_and(|d| d.kind == DriveKind::Motor) {
            return Err(OperatorError::DrivenBoom);
        }
        if params.shaper.kind == ShaperKind::Exact {
            return Err(OperatorError::Shaped);
        }
        // The anti-sway assist: the operator's limited rates shaped live.
        let impulses = params.shaper_design();
        let named = |axis: Axis| commands.iter().position(|c| c.get(axis).is_some());
        let slew_accel = operator_slew_accel(params);
        let slew = RateLimited::from_track(Axis::Slew, commands, 0.0, params.omega, slew_accel)
            .shaped(impulses);
        let axis = |axis: Axis,
                    m: Option<Move>,
                    v0: f64,
                    limits: Limits|
         -> Result<Option<AxisMotion>, OperatorError> {
            let Some(index) = named(axis) else {
                return Ok(None);
            };
            let m = m.ok_or(OperatorError::NoDrive { index, axis })?;
            let r = RateLimited::from_track(axis, commands, v0, m.speed, m.accel).shaped(impulses);
            // Within the operator's bounds up to the last command (an axis
            // left moving leaves them some time later: the run then stops
            // there, saying so).
            let (lo, hi) = r.range();
            for v in [lo, hi] {
                if limits.check(v).is_err() {
                    return Err(OperatorError::Range {
                        axis,
                        value: v,
                        limits,
                    });
                }
            }
            Ok(Some(AxisMotion::Operated(Arc::new(r))))
        };
        let (hoist_limits, trolley_limits) = operator_limits(params);
        let slew = SlewProfile::Operated(Arc::new(slew));
        Ok(Motions {
            reference: slew.clone(),
            slew,
            drive: params.drive.map(|d| d.kind),
            settle: settle_time(params),
            hoist: axis(Axis::Hoist, params.hoist, params.length, hoist_limits)?,
            trolley: axis(Axis::Trolley, params.trolley, params.radius, trolley_limits)?,
            length: params.length,
            radius: params.radius,
            impulses,
            correction: None,
        })
    }

    /// The bound an operated run's step is set for ([`operator_limits`]): the
    /// hoist hauling in to its lower limit and the trolley out to its upper
    /// one, at their speeds and accelerations.
    pub fn operator_bound(params: &Params) -> Self {
        let (l, r) = operator_limits(params);
        Motions::unshaped(&Params {
            hoist: params.hoist.map(|h| Move {
                target: l.min,
                start: 0.0,
                ..h
            }),
            trolley: params.trolley.map(|m| Move {
                target: r.max,
                start: 0.0,
                ..m
            }),
            ..*params
        })
    }

    /// The impulses the rate commands are convolved with.
    pub fn impulses(&self) -> &Impulses {
        &self.impulses
    }

    /// The motions of `params` with the boom held still (φ = 0 throughout):
    /// a crane that only hoists or moves its trolley.
    pub fn without_slew(params: &Params) -> Self {
        let still = SlewProfile::Uniform { omega: 0.0 };
        Motions {
            slew: still.clone(),
            reference: still,
            ..Self::unshaped(params)
        }
    }

    /// Where everything is at time `t` (s): as planned, plus a
    /// controller's correction.
    pub fn at(&self, t: f64) -> Kinematics {
        let mut k = self.planned_at(t);
        if let Some(c) = &self.correction {
            // A correction still at rest at 0 adds nothing (not even the
            // sign of a zero): a controller that never acts leaves the run
            // as planned, bit for bit.
            let add = |m: &mut MoveState, r: &RateLimited| {
                let d = r.state(t);
                if d.value != 0.0 || d.rate != 0.0 || d.accel != 0.0 {
                    m.value += d.value;
                    m.rate += d.rate;
                    m.accel += d.accel;
                }
            };
            add(&mut k.slew, &c.slew);
            add(&mut k.radius, &c.trolley);
            add(&mut k.length, &c.hoist);
        }
        k
    }

    /// Where everything is planned to be at time `t` (s): the reference a
    /// controller corrects.
    pub fn planned_at(&self, t: f64) -> Kinematics {
        let hold = MoveState::at_rest;
        Kinematics {
            slew: self.slew.state(t),
            length: self
                .hoist
                .as_ref()
                .map_or(hold(self.length), |m| m.state(t)),
            radius: self
                .trolley
                .as_ref()
                .map_or(hold(self.radius), |m| m.state(t)),
        }
    }

    /// The controller's correction, if any.
    pub fn correction(&self) -> Option<&Correction> {
        self.correction.as_deref()
    }

    /// The same motions with a controller's `correction` added.
    pub fn with_correction(mut self, correction: Option<Arc<Correction>>) -> Self {
        self.correction = correction;
        self
    }

    /// The correction, to push to (shared ones are copied first).
    pub fn correction_mut(&mut self) -> Option<&mut Correction> {
        self.correction.as_mut().map(Arc::make_mut)
    }

    /// The planned corners of `axis` (a driven boom's reference's for the
    /// slew, too), sorted.
    pub fn axis_breakpoints(&self, axis: Axis) -> Vec<f64> {
        let mut v = match axis {
            Axis::Slew => {
                let mut v = self.slew.breakpoints();
                if self.drive.is_some() {
                    v.extend(self.reference.breakpoints());
                }
                v
            }
            Axis::Hoist => self.hoist.as_ref().map_or(Vec::new(), |m| m.breakpoints()),
            Axis::Trolley => self
                .trolley
                .as_ref()
                .map_or(Vec::new(), |m| m.breakpoints()),
        };
        v.sort_by(f64::total_cmp);
        v.dedup();
        v
    }

    /// True when neither the cable length nor the radius moves (nor can a
    /// controller move them).
    pub fn is_rigid(&self) -> bool {
        self.hoist.is_none() && self.trolley.is_none() && self.correction.is_none()
    }

    /// Every time an acceleration jumps, sorted: the corners of all the moves
    /// (and of a driven boom's reference).
    pub fn breakpoints(&self) -> Vec<f64> {
        let mut v = self.slew.breakpoints();
        if self.drive.is_some() {
            v.extend(self.reference.breakpoints());
        }
        for m in [&self.hoist, &self.trolley].into_iter().flatten() {
            v.extend(m.breakpoints());
        }
        if let Some(c) = &self.correction {
            for axis in Axis::ALL {
                v.extend(c.axis(axis).breakpoints());
            }
        }
        v.sort_by(f64::total_cmp);
        v.dedup();
        v
    }

    /// An operator's next command `c` on operated motions
    /// ([`Motions::operated`]), taken where the track ends: the same
    /// motions as [`Motions::operated`] of the track with `c` appended
    /// (each axis pushed the same way), without going over the track
    /// again. `index` is the command's place in the track (for messages);
    /// `params` the crane's (its moves and the operator's bounds).
    pub fn push_command(
        &mut self,
        params: &Params,
        c: &Command,
        index: usize,
    ) -> Result<(), OperatorError> {
        let limits = operator_limits(params);
        if let Some(d) = c.get(Axis::Slew) {
            // The reference is the same track: let go of it so that the
            // slew's limiter is not copied, then share it again.
            self.reference = SlewProfile::Uniform { omega: 0.0 };
            if let SlewProfile::Operated(r) = &mut self.slew {
                Arc::make_mut(r).push(c.t, d);
            }
            self.reference = self.slew.clone();
        }
        for (axis, m, bounds, drive, v0) in [
            (
                Axis::Hoist,
                &mut self.hoist,
                limits.0,
                params.hoist,
                self.length,
            ),
            (
                Axis::Trolley,
                &mut self.trolley,
                limits.1,
                params.trolley,
                self.radius,
            ),
        ] {
            let Some(d) = c.get(axis) else { continue };
            // The first command naming the axis starts its limiter, as
            // [`Motions::operated`] does.
            if m.is_none() {
                let drive = drive.ok_or(OperatorError::NoDrive { index, axis })?;
                let r = RateLimited::new(v0, drive.speed, drive.accel).shaped(self.impulses);
                *m = Some(AxisMotion::Operated(Arc::new(r)));
            }
            let Some(AxisMotion::Operated(r)) = m else {
                return Err(OperatorError::NoDrive { index, axis });
            };
            let r = Arc::make_mut(r);
            r.push(c.t, d);
            let (lo, hi) = r.range_from(c.t);
            for v in [lo, hi] {
                if bounds.check(v).is_err() {
                    return Err(OperatorError::Range {
                        axis,
                        value: v,
                        limits: bounds,
                    });
                }
            }
        }
        Ok(())
    }

    /// Forgets what no time from `t` (s) on looks at, for operated motions
    /// that only go forward ([`RateLimited::forget_before`]): their state
    /// from `t` on is the same to the bit; before `t` they are no longer
    /// the track's (what a replay of the whole track gives there).
    pub fn forget_before(&mut self, t: f64) {
        self.reference = SlewProfile::Uniform { omega: 0.0 };
        if let SlewProfile::Operated(r) = &mut self.slew {
            Arc::make_mut(r).forget_before(t);
        }
        self.reference = self.slew.clone();
        for m in [&mut self.hoist, &mut self.trolley].into_iter().flatten() {
            if let AxisMotion::Operated(r) = m {
                Arc::make_mut(r).forget_before(t);
            }
        }
    }

    /// Appends the corners after `t` (s) to `out`, unsorted: those of
    /// [`Motions::breakpoints`] from `t` on, for operated motions without
    /// going over their past.
    pub fn extend_breakpoints_after(&self, t: f64, out: &mut Vec<f64>) {
        let profile = |p: &SlewProfile, out: &mut Vec<f64>| match p {
            SlewProfile::Operated(r) => r.extend_breakpoints_after(t, out),
            other => out.extend(other.breakpoints().into_iter().filter(|&b| b > t)),
        };
        profile(&self.slew, out);
        if self.drive.is_some() {
            profile(&self.reference, out);
        }
        for m in [&self.hoist, &self.trolley].into_iter().flatten() {
            match m {
                AxisMotion::Operated(r) => r.extend_breakpoints_after(t, out),
                other => out.extend(other.breakpoints().into_iter().filter(|&b| b > t)),
            }
        }
        if let Some(c) = &self.correction {
            for axis in Axis::ALL {
                c.axis(axis).extend_breakpoints_after(t, out);
            }
        }
    }

    /// When the crane has come to rest, s: the end of the slew (for a
    /// speed drive, of its reference and the creep after it,
    /// [`settle_time`]) and of the hoist and trolley moves. `None` for a
    /// motion that never stops (a uniform slew, a motor drive).
    pub fn rest_time(&self) -> Option<f64> {
        let slew_end = match self.drive {
            None => self.slew.stop_time(),
            Some(DriveKind::Speed) => self.reference.stop_time().map(|t| t + self.settle),
            Some(DriveKind::Motor) => None,
        }?;
        Some(self.stop_times().into_iter().fold(slew_end, f64::max))
    }

    /// When the hoist and the trolley come to rest, s (those that move; an
    /// operated axis left moving has none).
    pub fn stop_times(&self) -> Vec<f64> {
        [&self.hoist, &self.trolley]
            .into_iter()
            .flatten()
            .filter_map(|m| m.stop_time())
            .collect()
    }

    /// The shortest and the longest cable and the largest radius of the
    /// run, m, and the hoist's and the trolley's largest rates and
    /// accelerations, added.
    pub fn extremes(&self) -> (f64, f64, f64, f64, f64) {
        let range =
            |m: &Option<AxisMotion>, v: f64| m.as_ref().map_or((v, v, 0.0, 0.0), |m| m.extremes(v));
        let (l_min, l_max, hoist_rate, hoist_accel) = range(&self.hoist, self.length);
        let (_, r_max, trolley_rate, trolley_accel) = range(&self.trolley, self.radius);
        (
            l_min,
            l_max,
            r_max,
            hoist_rate + trolley_rate,
            hoist_accel + trolley_accel,
        )
    }
}

/// How long a speed drive's loop goes on moving the boom after its
/// reference has stopped (the creep), s: until the slowest pole of its
/// closed loop, J s² + (k_p + b) s + k_i = 0, has decayed by 1e-6, with J
/// the boom's inertia alone and with the payload carried rigidly (J + m R²),
/// the slower of the two, and at most ten sway periods 2π√(l/g); 0 for a
/// prescribed slew or a motor.
pub fn settle_time(params: &Params) -> f64 {
    let Some(d) = params.drive.filter(|d| d.kind == DriveKind::Speed) else {
        return 0.0;
    };
    let (kp, ki) = d.gains(params.mass, params.radius);
    let slowest = |j: f64| {
        let (a, c) = ((kp + d.friction) / j, ki / j);
        let disc = a * a - 4.0 * c;
        if c <= 0.0 {
            // No integral action: the rate's decay.
            a
        } else if disc >= 0.0 {
            0.5 * (a - disc.sqrt())
        } else {
            0.5 * a
        }
    };
    let rate = slowest(d.inertia).min(slowest(
        d.inertia + params.mass * params.radius * params.radius,
    ));
    // A loop so lightly damped that it rings for longer than ten sway
    // periods never really stops: its rest is taken after those.
    let cap = 10.0 * std::f64::consts::TAU * (params.length / params.gravity).sqrt();
    if rate > 0.0 && rate.is_finite() {
        (1e6_f64.ln() / rate).min(cap)
    } else {
        cap
    }
}

/// The boom's acceleration limit under an operator, rad/s²: the
/// start–stop slew's, else [`DEFAULT_OPERATOR_ACCEL`].
pub fn operator_slew_accel(params: &Params) -> f64 {
    match params.motion {
        SlewMotion::StartStop { max_accel, .. } => max_accel,
        SlewMotion::Uniform => DEFAULT_OPERATOR_ACCEL,
    }
}

/// Whether the hoist or the trolley of `params`, where `k` has it and
/// moving toward its operator bound ([`operator_limits`]) under the
/// deflection `d`, must brake now to stop before it, with `margin` s of
/// travel at its rate to spare (the time until the next command). The
/// slew has no bound.
pub fn must_brake(params: &Params, k: &Kinematics, axis: Axis, d: f64, margin: f64) -> bool {
    let (hoist, trolley) = operator_limits(params);
    let (state, limits, m) = match axis {
        Axis::Slew => return false,
        Axis::Hoist => (k.length, hoist, params.hoist),
        Axis::Trolley => (k.radius, trolley, params.trolley),
    };
    let Some(m) = m else { return false };
    let rate = if d == 0.0 { state.rate } else { d * m.speed };
    let dir = rate.signum();
    if rate == 0.0 {
        return false;
    }
    let room = if dir > 0.0 {
        limits.max - state.value
    } else {
        state.value - limits.min
    };
    let v = rate.abs().max(state.rate.abs());
    room <= v * v / (2.0 * m.accel) + v * margin
}

/// Where an operator may take the cable and the trolley: the cable down to
/// half the shorter of its initial length and the hoist's target, the
/// trolley out to 1.5 times the larger of its initial radius and its target
/// (within the parameters' own ranges). An operated run's step is set for
/// these bounds before any command is known, so a run driven live and its
/// replay step alike.
pub fn operator_limits(params: &Params) -> (Limits, Limits) {
    let l_lo = params
        .hoist
        .map_or(params.length, |h| h.target.min(params.length));
    let r_hi = params
        .trolley
        .map_or(params.radius, |m| m.target.max(params.radius));
    (
        Limits {
            min: (0.5 * l_lo).max(LENGTH.min),
            ..LENGTH
        },
        Limits {
            max: (1.5 * r_hi).min(RADIUS.max),
            ..RADIUS
        },
    )
}

/// The slew's acceleration limit under operator commands when no start–stop
/// acceleration is given, rad/s² (the paper's experiment's).
pub const DEFAULT_OPERATOR_ACCEL: f64 = 0.1;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn start_stop_is_continuous_and_lands_on_target() {
        let p = Params {
            motion: SlewMotion::STOP_AT_180,
            ..Params::paper()
        };
        let prof = SlewProfile::new(&p, Impulses::UNIT);
        let stop = prof.stop_time().unwrap();
        for &tb in &prof.breakpoints() {
            let a = prof.state(tb - 1e-9);
            let b = prof.state(tb + 1e-9);
            assert!((a.value - b.value).abs() < 1e-8, "angle jumps at {tb}");
            assert!((a.rate - b.rate).abs() < 1e-8, "rate jumps at {tb}");
        }
        let end = prof.state(stop + 5.0);
        assert_eq!(end.value, std::f64::consts::PI);
        assert_eq!(end.rate, 0.0);
    }

    #[test]
    fn triangular_when_target_is_near() {
        let p = Params {
            omega: 1.0,
            motion: SlewMotion::StartStop {
                stop_angle: 0.1,
                max_accel: 0.1,
            },
            ..Params::paper()
        };
        let prof = SlewProfile::new(&p, Impulses::UNIT);
        assert!((prof.peak_rate() - 0.1).abs() < 1e-15);
        assert!((prof.state(prof.stop_time().unwrap()).value - 0.1).abs() < 1e-15);
    }
}
