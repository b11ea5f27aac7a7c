//! The recorded run: both models stepped forward in fixed `dt` and kept, so
//! that the frame only samples what has been computed (never frame-rate
//! dependent physics), the plots and trails read the time series, and the
//! timeline can scrub back over it.
//!
//! The exact model is stepped incrementally: each call to
//! [`History::extend_to`] continues from where the last one stopped. The
//! linear model is analytic and is evaluated exactly at any time; it is
//! recorded on the same grid for the plots, the trails and the CSV export.

use crate::physics::antisway;
use crate::physics::motions;
use crate::physics::operator::{self, Axis, Command};
use crate::physics::{
    frames, ExactModel, Kinematics, LinearModel, Motions, MoveState, ParamError, Params, Sample,
    SlewProfile, Work,
};
use glam::DVec3;

/// Recording step, s (the same grid as `slewsway simulate --dt 0.01`).
pub const RECORD_DT: f64 = 0.01;
/// Samples per second, 1 / [`RECORD_DT`].
const RECORD_RATE: f64 = 100.0;
/// Seconds of full-rate samples kept behind the recording's head: the
/// plots, the traces (at most [`crate::settings::MAX_TRAIL_SECONDS`]) and
/// the time bar's scrubbing reach back this far. Older samples are thinned
/// (see [`MAX_OLDER`]), so that a run of hours keeps a bounded memory; the
/// whole run stays reproducible from its parameters and command track
/// ([`History::replayed`]).
pub const RECENT_WINDOW: f64 = 600.0;
/// Samples moved out of the full-rate window at a time (one minute).
const THIN_CHUNK: usize = 6000;
/// Most thinned samples kept before the full-rate window; beyond it their
/// spacing doubles (so the whole run stays in the plots, ever coarser).
pub const MAX_OLDER: usize = 4000;

/// How long the anti-sway plot's rate command runs on after the shaped
/// motion comes to rest, s.
pub const COMMAND_AFTER_REST: f64 = 5.0;
/// Points of each rate command line.
const COMMAND_POINTS: usize = 600;

/// The slew's rate command (a prescribed profile, or a speed drive's
/// reference) of a shaped run and of its unshaped ghost, sampled for the
/// anti-sway plot: (t s, φ̇_c rad/s) over [0, `end`].
#[derive(Debug, Clone, PartialEq)]
pub struct CommandProfile {
    /// The last time sampled, s.
    pub end: f64,
    pub shaped: Vec<[f64; 2]>,
    pub unshaped: Vec<[f64; 2]>,
}

impl CommandProfile {
    /// Both commands over [0, `end`].
    pub fn new(shaped: &Motions, unshaped: &Motions, end: f64) -> Self {
        let sample = |m: &Motions| -> Vec<[f64; 2]> {
            (0..=COMMAND_POINTS)
                .map(|i| {
                    let t = end * i as f64 / COMMAND_POINTS as f64;
                    [t, m.reference.state(t).rate]
                })
                .collect()
        };
        CommandProfile {
            end,
            shaped: sample(shaped),
            unshaped: sample(unshaped),
        }
    }
}

/// Both models over one set of parameters, recorded on the grid `i · dt`.
#[derive(Debug, Clone)]
pub struct History {
    params: Params,
    /// Longest run recorded, s.
    max_duration: f64,
    profile: SlewProfile,
    /// The slew, hoist and trolley motions.
    motions: Motions,
    linear: Result<LinearModel, ParamError>,
    exact: ExactModel,
    /// Linear samples at `i · dt` (empty when the linear model does not apply).
    lin: Vec<Sample>,
    /// Exact samples at `i · dt`.
    nl: Vec<Sample>,
    /// With a shaper: the same run unshaped (the ghost the app draws beside
    /// the shaped payload), its motions, and its exact samples at `i · dt`.
    ghost: Option<(ExactModel, Motions)>,
    gh: Vec<Sample>,
    /// A shaped run's rate command and its ghost's, sampled once (`None`
    /// for an operated run, whose commands arrive live).
    command: Option<CommandProfile>,
    /// An operated run's command track so far (`None`: prescribed motions).
    operator: Option<Vec<Command>>,
    /// Why the recording stopped early, if it did.
    failure: Option<String>,
    /// Grid samples recorded so far (the next one is at `recorded / 100` s).
    recorded: u64,
    /// Index in `nl` (and `lin`, `gh`) of the first full-rate sample: the
    /// samples before it are thinned, one in `older_stride` grid samples.
    full_from: usize,
    older_stride: u64,
    /// Seconds of full-rate samples kept ([`RECENT_WINDOW`]; infinite for
    /// a replay that keeps every sample).
    window: f64,
}

/// The state of both models at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Snapshot {
    /// Time, s.
    pub t: f64,
    /// The linear model, where it applies.
    pub linear: Option<Sample>,
    /// The exact model.
    pub exact: Sample,
    /// The exact model of the same run without its shaper (with a shaper).
    pub ghost: Option<Sample>,
}

impl Snapshot {
    /// Distance between the two payloads, m (`None` without a linear model).
    pub fn difference(&self) -> Option<f64> {
        self.linear
            .map(|l| (l.payload_in_boom - self.exact.payload_in_boom).length())
    }
}

impl History {
    /// A fresh run at t = 0 that records for as long as it is asked to,
    /// in bounded memory (see [`RECENT_WINDOW`]); fails only on invalid
    /// parameters.
    pub fn new(params: &Params) -> Result<Self, ParamError> {
        Self::with_max_duration(params, f64::INFINITY)
    }

    /// A fresh run at t = 0 that records up to `max_duration` s.
    pub fn with_max_duration(params: &Params, max_duration: f64) -> Result<Self, ParamError> {
        // The shaper's impulses for these parameters (a shaper edited in
        // the sidebar, or a cable length it is designed at, changed).
        let motions = antisway::planned(params)?;
        let exact = ExactModel::new(params, motions.clone())?;
        let linear = LinearModel::new(params);
        let ghost = if params.shaper.is_on() {
            let unshaped = Motions::unshaped(params);
            Some((ExactModel::new(params, unshaped.clone())?, unshaped))
        } else {
            None
        };
        Ok(Self::start(
            params,
            max_duration,
            motions,
            (linear, exact, ghost),
        ))
    }

    /// A run of `params` following `motions` with these models, its first
    /// sample (t = 0) recorded.
    fn start(
        params: &Params,
        max_duration: f64,
        motions: Motions,
        (linear, exact, ghost): (
            Result<LinearModel, ParamError>,
            ExactModel,
            Option<(ExactModel, Motions)>,
        ),
    ) -> Self {
        let command = ghost.as_ref().and_then(|(_, unshaped)| {
            let end = motions.rest_time()? + COMMAND_AFTER_REST;
            Some(CommandProfile::new(&motions, unshaped, end))
        });
        let mut h = History {
            command,
            params: *params,
            max_duration,
            profile: motions.slew.clone(),
            motions,
            linear,
            exact,
            lin: Vec::new(),
            nl: Vec::new(),
            ghost,
            gh: Vec::new(),
            operator: None,
            failure: None,
            recorded: 0,
            full_from: 0,
            older_stride: 1,
            window: RECENT_WINDOW,
        };
        h.reserve();
        h.record_next();
        h
    }

    /// A fresh run of the crane of `params` following `motions` (an
    /// operator's command track: [`Motions::operated`]) up to
    /// `max_duration` s, on the exact model only.
    pub fn with_motions(
        params: &Params,
        motions: Motions,
        max_duration: f64,
    ) -> Result<Self, ParamError> {
        let exact = ExactModel::operated(params, motions.clone())?;
        let linear = Err(ParamError::LinearNeedsUniform);
        Ok(Self::start(
            params,
            max_duration,
            motions,
            (linear, exact, None),
        ))
    }

    /// A fresh run driven live by an operator: the crane at rest, no command
    /// yet ([`History::command`] gives them).
    /// With a linear shaper the commands pass through it (the anti-sway
    /// assist), and the unassisted run is the ghost.
    pub fn operated(params: &Params, max_duration: f64) -> Result<Self, String> {
        params.validate().map_err(|e| e.to_string())?;
        let motions = Motions::operated(params, &[]).map_err(|e| e.to_string())?;
        let mut h = Self::with_motions(params, motions, max_duration).map_err(|e| e.to_string())?;
        h.operator = Some(Vec::new());
        if params.shaper.is_on() {
            let plain = antisway::unshaped(params);
            let motions = Motions::operated(&plain, &[]).map_err(|e| e.to_string())?;
            let mut g = ExactModel::operated(&plain, motions.clone()).map_err(|e| e.to_string())?;
            h.gh.push(g.sample());
            g.advance_to(h.recorded_until())
                .map_err(|e| e.to_string())?;
            h.ghost = Some((g, motions));
            h.reserve();
        }
        Ok(h)
    }

    /// The command track so far, for an operated run.
    pub fn commands(&self) -> Option<&[Command]> {
        self.operator.as_deref()
    }

    /// Gives `axis` the deflection `d` from the head of the recording on
    /// (the last recorded sample's time, where a step ends), for an operated
    /// run; the hoist and the trolley are held at the operator's bounds
    /// (a deflection toward a bound they are at is 0).
    pub fn command(&mut self, axis: Axis, d: f64) -> Result<(), String> {
        let Some(commands) = &self.operator else {
            return Err("this run follows prescribed motions, not commands".to_string());
        };
        let t = self.recorded_until();
        let d = if self.braking_distance_reached(axis, d, 0.0) {
            0.0
        } else {
            d
        };
        if operator::deflection(commands, axis) == d {
            return Ok(());
        }
        let mut next = commands.clone();
        match next.last_mut() {
            Some(c) if c.t == t => c.set(axis, d),
            _ => {
                let mut c = Command {
                    t,
                    ..Command::default()
                };
                c.set(axis, d);
                next.push(c);
            }
        }
        let motions = Motions::operated(&self.params, &next).map_err(|e| e.to_string())?;
        if let Some((g, gm)) = &mut self.ghost {
            let plain = antisway::unshaped(&self.params);
            let m = Motions::operated(&plain, &next).map_err(|e| e.to_string())?;
            g.set_motions(m.clone());
            *gm = m;
            if let Some(last) = self.gh.last_mut() {
                *last = g.sample();
            }
        }
        self.exact.set_motions(motions.clone());
        self.profile = motions.slew.clone();
        self.motions = motions;
        self.operator = Some(next);
        // The sample at the command's time as a replay reports it: with the
        // new command's acceleration (the motion itself is continuous).
        if let Some(last) = self.nl.last_mut() {
            *last = self.exact.sample();
        }
        Ok(())
    }

    /// Whether the hoist or the trolley, moving toward its bound under the
    /// deflection `d`, must brake now to stop before it (with `margin` s of
    /// travel at its rate to spare, for the next grid step).
    fn braking_distance_reached(&self, axis: Axis, d: f64, margin: f64) -> bool {
        let t = self.recorded_until();
        // The commanded (unassisted) motion: an assist only lags it.
        let k = self.ghost.as_ref().map_or(&self.motions, |(_, m)| m).at(t);
        motions::must_brake(&self.params, &k, axis, d, margin)
    }

    /// The parameters of this run.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The slewing motion of this run.
    pub fn profile(&self) -> &SlewProfile {
        &self.profile
    }

    /// The motions this run follows (shaped, with a shaper).
    pub fn motions(&self) -> &Motions {
        &self.motions
    }

    /// The unshaped run's motions (with a shaper).
    pub fn ghost_motions(&self) -> Option<&Motions> {
        self.ghost.as_ref().map(|(_, m)| m)
    }

    /// With a shaper, the rate commands shaped and unshaped: sampled when
    /// the run was made, or (an operated run, its commands arriving live)
    /// up to what is recorded.
    pub fn command_profile(&self) -> Option<std::borrow::Cow<'_, CommandProfile>> {
        if let Some(c) = &self.command {
            return Some(std::borrow::Cow::Borrowed(c));
        }
        let unshaped = self.ghost_motions()?;
        let end = self.recorded_until() + COMMAND_AFTER_REST;
        Some(std::borrow::Cow::Owned(CommandProfile::new(
            &self.motions,
            unshaped,
            end,
        )))
    }

    /// The linear model, or why it does not apply.
    pub fn linear_model(&self) -> &Result<LinearModel, ParamError> {
        &self.linear
    }

    /// Recording step, s.
    pub fn dt(&self) -> f64 {
        RECORD_DT
    }

    /// Time of the last recorded sample, s.
    pub fn recorded_until(&self) -> f64 {
        self.nl.last().map_or(0.0, |s| s.t)
    }

    /// True when nothing more will be recorded (the duration limit or a failure).
    pub fn is_complete(&self) -> bool {
        self.failure.is_some() || self.recorded_until() >= self.max_duration
    }

    /// Why the recording stopped before its end, if it did.
    pub fn failure(&self) -> Option<&str> {
        self.failure.as_deref()
    }

    /// Exact samples on the grid, oldest first.
    pub fn exact_samples(&self) -> &[Sample] {
        &self.nl
    }

    /// Linear samples on the grid, oldest first (empty when the model does not apply).
    pub fn linear_samples(&self) -> &[Sample] {
        &self.lin
    }

    /// Records samples until `t` (s) is covered, at most `budget` of them;
    /// returns how many were added.
    pub fn extend_to(&mut self, t: f64, budget: usize) -> usize {
        let t = t.min(self.max_duration);
        let mut added = 0;
        while added < budget && !self.is_complete() && self.recorded_until() < t {
            if !self.record_next() {
                break;
            }
            added += 1;
        }
        added
    }

    /// Records the next grid sample of both models; false on failure.
    fn record_next(&mut self) -> bool {
        let i = self.recorded;
        // As `TimeGrid` writes i·dt (i / 100, the double nearest to it), so
        // that a recorded run and `slewsway simulate --dt 0.01` step alike.
        let t = i as f64 / RECORD_RATE;
        if let Err(e) = self.exact.advance_to(t) {
            self.failure = Some(e.to_string());
            return false;
        }
        let s = self.exact.sample();
        if !s.is_finite() {
            self.failure = Some(format!(
                "the nonlinear model left the range of finite numbers at t = {t:.3} s"
            ));
            return false;
        }
        if let Ok(m) = &self.linear {
            let l = m.sample(t);
            if l.is_finite() {
                self.lin.push(l);
            } else {
                // Cannot happen for parameters the linear model accepts; stop showing it.
                self.lin.clear();
                self.linear = Err(ParamError::LinearSwayNotSmall {
                    sway: f64::INFINITY,
                    length: self.params.length,
                });
            }
        }
        self.nl.push(s);
        self.recorded += 1;
        // An operated hoist or trolley stops at its bound by itself.
        if self.operator.is_some() {
            for axis in [Axis::Hoist, Axis::Trolley] {
                let d = self
                    .commands()
                    .map_or(0.0, |c| operator::deflection(c, axis));
                if d != 0.0 && self.braking_distance_reached(axis, d, 2.0 * RECORD_DT) {
                    // Cannot fail: a stop keeps the axis inside its bounds.
                    let _ = self.command(axis, 0.0);
                }
            }
        }
        if let Some((g, _)) = &mut self.ghost {
            match g.advance_to(t).map(|()| g.sample()) {
                Ok(s) if s.is_finite() => self.gh.push(s),
                // The unshaped run is only shown beside: stop showing it.
                _ => {
                    self.ghost = None;
                    self.gh.clear();
                }
            }
        }
        self.thin_older();
        true
    }

    /// Reserves the most samples a windowed run holds (the window, a chunk
    /// and the thinned part), so that the series never reallocate to twice
    /// that; untouched pages cost nothing.
    fn reserve(&mut self) {
        let window = (self.window * RECORD_RATE) as usize;
        let most = window + THIN_CHUNK + MAX_OLDER + 1;
        let (lin, ghost) = (self.linear.is_ok(), self.ghost.is_some());
        for (v, used) in [
            (&mut self.nl, true),
            (&mut self.lin, lin),
            (&mut self.gh, ghost),
        ] {
            if used {
                v.reserve_exact(most.saturating_sub(v.len()));
            }
        }
    }

    /// Keeps memory bounded: once the full-rate window holds a chunk more
    /// than [`RECENT_WINDOW`], its oldest chunk is thinned to one sample in
    /// `older_stride`; once more than [`MAX_OLDER`] thinned samples are
    /// kept, their stride doubles. The three series are thinned alike (they
    /// hold the same times).
    fn thin_older(&mut self) {
        let window = (self.window * RECORD_RATE).min(usize::MAX as f64) as usize;
        if self.nl.len() - self.full_from <= window.saturating_add(THIN_CHUNK) {
            return;
        }
        let (from, to) = (self.full_from, self.full_from + THIN_CHUNK);
        let stride = self.older_stride;
        let mut end = keep_every(&mut self.nl, from, to, stride);
        let rethin = end > MAX_OLDER;
        if rethin {
            self.older_stride *= 2;
            end = keep_every(&mut self.nl, 0, end, self.older_stride);
        }
        for v in [&mut self.lin, &mut self.gh] {
            if v.len() > from {
                let kept = keep_every(v, from, to, stride);
                if rethin {
                    keep_every(v, 0, kept, 2 * stride);
                }
            }
        }
        self.full_from = end;
    }

    /// Time of the first full-rate sample, s: the earliest time the
    /// snapshots, the traces and the time bar reach (0 until the run is
    /// longer than [`RECENT_WINDOW`]).
    pub fn recorded_from(&self) -> f64 {
        self.nl.get(self.full_from).map_or(0.0, |s| s.t)
    }

    /// Bytes the recorded samples hold (their capacity): bounded, however
    /// long the run. (The command track is kept whole; it grows by one
    /// entry per change of the operator's input.)
    pub fn sample_bytes(&self) -> usize {
        let per = std::mem::size_of::<Sample>();
        (self.nl.capacity() + self.lin.capacity() + self.gh.capacity()) * per
    }

    /// This run on its exact model only (no linear model, no unshaped
    /// ghost): a copy that records onward exactly as this one would, at a
    /// third of the cost (a pinned run, [`super::pinned`]).
    pub fn exact_only(&self) -> History {
        let mut h = self.clone();
        h.linear = Err(ParamError::LinearNeedsUniform);
        h.lin = Vec::new();
        h.ghost = None;
        h.gh = Vec::new();
        h.command = None;
        h
    }

    /// The same run recomputed from its start up to [`Self::recorded_until`],
    /// keeping every sample at full rate: bit for bit the samples this
    /// history recorded (its parameters, and an operated run's command
    /// track, determine them), for the CSV of a run longer than its window.
    pub fn replayed(&self) -> Result<History, String> {
        let until = self.recorded_until();
        let mut h = match &self.operator {
            Some(commands) => {
                let motions =
                    Motions::operated(&self.params, commands).map_err(|e| e.to_string())?;
                History::with_motions(&self.params, motions, until).map_err(|e| e.to_string())?
            }
            None => History::with_max_duration(&self.params, until).map_err(|e| e.to_string())?,
        };
        h.window = f64::INFINITY;
        h.extend_to(until, usize::MAX);
        Ok(h)
    }

    /// The unshaped run's exact samples on the grid (empty without a shaper).
    pub fn ghost_samples(&self) -> &[Sample] {
        &self.gh
    }

    /// Both models at time `t`, clamped to what has been recorded. The linear
    /// model is evaluated exactly; the exact model is interpolated between
    /// its two neighbouring grid samples (cubic Hermite in position, using the
    /// recorded velocity), so playback is smooth at any speed.
    pub fn snapshot(&self, t: f64) -> Snapshot {
        let t = if t.is_finite() {
            t.clamp(self.recorded_from(), self.recorded_until())
        } else {
            self.recorded_from()
        };
        let linear = match &self.linear {
            Ok(m) if !self.lin.is_empty() => Some(m.sample(t)),
            _ => None,
        };
        let driven = self.params.drive.is_some();
        Snapshot {
            t,
            linear,
            exact: interpolate(&self.nl, self.full_from, &self.motions, driven, t),
            ghost: match &self.ghost {
                Some((_, motions)) if !self.gh.is_empty() => {
                    Some(interpolate(&self.gh, self.full_from, motions, driven, t))
                }
                _ => None,
            },
        }
    }
}

/// The exact model's `samples` (on the grid `i · dt` from index
/// `full_from` on, not empty) at time `t` (not before `samples[full_from]`),
/// interpolated between the two neighbouring samples: cubic Hermite in
/// position (with the recorded velocity, less the boom frame's origin's own
/// rate under `motions`), and in a `driven` boom's angle.
fn interpolate(
    samples: &[Sample],
    full_from: usize,
    motions: &Motions,
    driven: bool,
    t: f64,
) -> Sample {
    let n = samples.len();
    let base = samples.get(full_from).map_or(0, |s| grid_index(s.t));
    let pos = (t / RECORD_DT).floor().max(0.0) as u64;
    let i = (full_from + pos.saturating_sub(base) as usize).min(n.saturating_sub(1));
    let a = samples[i];
    if i + 1 >= n || t <= a.t {
        return a;
    }
    let b = samples[i + 1];
    let h = b.t - a.t;
    let s = ((t - a.t) / h).clamp(0.0, 1.0);
    // The boom frame's origin A_st moves with l and R: the position's rate
    // there is the relative velocity less (0, Ṙ, −l̇).
    let origin_rate = |k: Kinematics| DVec3::new(0.0, k.radius.rate, -k.length.rate);
    let (ka, kb, k) = (motions.at(a.t), motions.at(b.t), motions.at(t));
    let (p, dp) = hermite(
        a.payload_in_boom,
        a.velocity_in_boom - origin_rate(ka),
        b.payload_in_boom,
        b.velocity_in_boom - origin_rate(kb),
        h,
        s,
    );
    let lerp = |x: f64, y: f64| x + (y - x) * s;
    let slew = if driven {
        // A driven boom's slew is the model's state: interpolated too
        // (cubic Hermite in the angle, with the rates).
        let h00 = (1.0 + 2.0 * s) * (1.0 - s) * (1.0 - s);
        let h10 = s * (1.0 - s) * (1.0 - s);
        let h01 = s * s * (3.0 - 2.0 * s);
        let h11 = s * s * (s - 1.0);
        MoveState {
            value: h00 * a.slew_angle
                + h10 * h * a.slew_rate
                + h01 * b.slew_angle
                + h11 * h * b.slew_rate,
            rate: lerp(a.slew_rate, b.slew_rate),
            accel: lerp(a.slew_accel, b.slew_accel),
        }
    } else {
        k.slew
    };
    let (length, radius) = (k.length.value, k.radius.value);
    Sample {
        t,
        slew_angle: slew.value,
        slew_rate: slew.rate,
        payload_in_boom: p,
        velocity_in_boom: dp + origin_rate(k),
        payload_in_world: frames::world_from_boom(slew.value, radius, length, p),
        tension_ratio: lerp(a.tension_ratio, b.tension_ratio),
        jacobi: lerp(a.jacobi, b.jacobi),
        length,
        radius,
        slew_accel: slew.accel,
        drive_torque: lerp(a.drive_torque, b.drive_torque),
        energy: lerp(a.energy, b.energy),
        kinetic: lerp(a.kinetic, b.kinetic),
        work: a.work.zip(b.work).map(|(x, y)| {
            let (x, y) = (x.as_array(), y.as_array());
            Work::from_array(std::array::from_fn(|i| lerp(x[i], y[i])))
        }),
        energy_residual: a
            .energy_residual
            .zip(b.energy_residual)
            .map(|(x, y)| lerp(x, y)),
        hook_in_world: a
            .hook_in_world
            .zip(b.hook_in_world)
            .map(|(x, y)| x.lerp(y, s)),
        rigging_tension_ratio: a
            .rigging_tension_ratio
            .zip(b.rigging_tension_ratio)
            .map(|(x, y)| lerp(x, y)),
        wind_speed: lerp(a.wind_speed, b.wind_speed),
    }
}

/// The grid index of a recorded time (`i / 100` s).
fn grid_index(t: f64) -> u64 {
    (t * RECORD_RATE).round() as u64
}

/// Keeps, of `v[from..to]`, the samples whose grid index is a multiple of
/// `stride` (in order, the rest of `v` after them); returns where the kept
/// ones end.
fn keep_every(v: &mut Vec<Sample>, from: usize, to: usize, stride: u64) -> usize {
    let to = to.min(v.len());
    let mut kept = from;
    for r in from..to {
        if grid_index(v[r].t).is_multiple_of(stride) {
            v[kept] = v[r];
            kept += 1;
        }
    }
    v.drain(kept..to);
    kept
}

/// Index of the last sample at or before `t` (s) in samples on the grid
/// `i · dt` (0 before the first; the last one after the end).
pub fn index_at(samples: &[Sample], t: f64) -> usize {
    if samples.is_empty() {
        return 0;
    }
    let i = samples.partition_point(|s| s.t <= t + 1e-9);
    i.saturating_sub(1).min(samples.len() - 1)
}

/// Cubic Hermite interpolation over a step of `h` seconds at fraction `s`:
/// position and its time derivative.
fn hermite(p0: DVec3, v0: DVec3, p1: DVec3, v1: DVec3, h: f64, s: f64) -> (DVec3, DVec3) {
    let s2 = s * s;
    let s3 = s2 * s;
    let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
    let h10 = s3 - 2.0 * s2 + s;
    let h01 = -2.0 * s3 + 3.0 * s2;
    let h11 = s3 - s2;
    let p = p0 * h00 + v0 * (h10 * h) + p1 * h01 + v1 * (h11 * h);
    let d00 = 6.0 * s2 - 6.0 * s;
    let d10 = 3.0 * s2 - 4.0 * s + 1.0;
    let d01 = -6.0 * s2 + 6.0 * s;
    let d11 = 3.0 * s2 - 2.0 * s;
    let v = (p0 * d00 + p1 * d01) / h + v0 * d10 + v1 * d11;
    (p, v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::SlewMotion;

    #[test]
    fn records_on_the_grid_incrementally() {
        let mut h = History::new(&Params::paper()).unwrap();
        assert_eq!(h.exact_samples().len(), 1);
        h.extend_to(1.0, usize::MAX);
        assert_eq!(h.exact_samples().len(), 101);
        assert_eq!(h.linear_samples().len(), 101);
        assert!((h.recorded_until() - 1.0).abs() < 1e-12);
        // A budget bounds the work of one call.
        assert_eq!(h.extend_to(2.0, 10), 10);
        assert_eq!(h.exact_samples().len(), 111);
    }

    #[test]
    fn recording_matches_a_fresh_run() {
        let p = Params::paper();
        let mut h = History::new(&p).unwrap();
        for k in 1..=30 {
            h.extend_to(f64::from(k) * 0.1, 3);
        }
        let grid = crate::sim::TimeGrid::new(0.5, RECORD_DT).unwrap();
        let fresh = crate::sim::run(crate::physics::ModelKind::Exact, &p, &grid).unwrap();
        for (a, b) in fresh.iter().zip(h.exact_samples()) {
            assert!((a.payload_in_boom - b.payload_in_boom).length() < 1e-12);
        }
    }

    #[test]
    fn interpolation_is_close_to_the_model() {
        let p = Params::paper();
        let mut h = History::new(&p).unwrap();
        h.extend_to(3.0, usize::MAX);
        let mut exact = antisway::model(&p).unwrap();
        for t in [0.004, 1.2345, 2.999] {
            exact.advance_to(t).unwrap();
            let e = exact.sample();
            let s = h.snapshot(t).exact;
            assert!(
                (s.payload_in_boom - e.payload_in_boom).length() < 1e-8,
                "{t}"
            );
            assert!(
                (s.payload_in_world - e.payload_in_world).length() < 1e-8,
                "{t}"
            );
        }
        // Beyond the recording the snapshot is clamped.
        assert!((h.snapshot(99.0).t - 3.0).abs() < 1e-12);
        assert_eq!(h.snapshot(f64::NAN).t, 0.0);
    }

    #[test]
    fn linear_is_absent_for_start_stop() {
        let p = Params {
            motion: SlewMotion::STOP_AT_180,
            ..Params::paper()
        };
        let mut h = History::new(&p).unwrap();
        h.extend_to(1.0, usize::MAX);
        assert!(h.linear_model().is_err());
        assert!(h.linear_samples().is_empty());
        assert!(h.snapshot(0.5).linear.is_none());
        assert!(h.snapshot(0.5).difference().is_none());
    }
}
