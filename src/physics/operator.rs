//! Operator command tracks: how a person drives the crane, as data.
//!
//! A track is a list of [`Command`]s, each setting the deflection d ∈ [−1, 1]
//! of some of the axes (slew, hoist, trolley) from its time on, held until
//! the next command that sets that axis. A deflection asks for the rate d ×
//! the axis's maximum (slew: ω; hoist and trolley: their speeds), and a rate
//! limiter moves the rate toward it at exactly ± the axis's acceleration,
//! then holds it ([`RateLimited`]). Signs: `slew` > 0 turns counterclockwise
//! seen from above (φ grows), `hoist` > 0 pays out cable (l grows, the
//! payload goes down), `trolley` > 0 moves out (R grows).
//!
//! The motion a track describes is piecewise constant acceleration, so it is
//! exact: every command time and every instant a rate reaches its target is
//! a corner ([`RateLimited::breakpoints`]), where an integrator ends a step.
//! A track built from a whole list and one built command by command as they
//! come ([`RateLimited::push`], live input) are the same numbers, so a run
//! driven live replays bit for bit.

use super::kinematics::MoveState;
use super::shaper::Impulses;
use crate::format;
use std::fmt;

/// The axes an operator drives.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Axis {
    Slew,
    Hoist,
    Trolley,
}

impl Axis {
    /// Every axis, in the order of files and the help.
    pub const ALL: [Axis; 3] = [Axis::Slew, Axis::Hoist, Axis::Trolley];

    /// The key in a command (`slew`, `hoist`, `trolley`).
    pub fn name(self) -> &'static str {
        match self {
            Axis::Slew => "slew",
            Axis::Hoist => "hoist",
            Axis::Trolley => "trolley",
        }
    }

    /// Its place in [`Axis::ALL`] (and in deflections given as `[f64; 3]`).
    pub fn index(self) -> usize {
        self as usize
    }
}

/// One entry of a command track: from `t` (s) on, the deflections it gives
/// (`None`: that axis keeps its last deflection).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Command {
    pub t: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub slew: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hoist: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trolley: Option<f64>,
}

impl Command {
    /// Sets `axis`'s deflection.
    pub fn set(&mut self, axis: Axis, d: f64) {
        match axis {
            Axis::Slew => self.slew = Some(d),
            Axis::Hoist => self.hoist = Some(d),
            Axis::Trolley => self.trolley = Some(d),
        }
    }

    /// The deflection this command gives `axis`, if any.
    pub fn get(&self, axis: Axis) -> Option<f64> {
        match axis {
            Axis::Slew => self.slew,
            Axis::Hoist => self.hoist,
            Axis::Trolley => self.trolley,
        }
    }
}

/// Why a command track cannot be used; `index` counts the entries from 0.
#[derive(Debug, Clone, PartialEq)]
pub enum TrackError {
    /// A time that is not finite, negative, or not after the previous entry's.
    Time { index: usize, t: f64, previous: f64 },
    /// A deflection outside [−1, 1] (or not finite).
    Deflection {
        index: usize,
        axis: Axis,
        value: f64,
    },
}

impl fmt::Display for TrackError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TrackError::Time { index, t, previous } if index > &0 => write!(
                f,
                "operator command {index}: t = {} s must be after the previous command's t = {} s",
                format::short(*t),
                format::short(*previous)
            ),
            TrackError::Time { index, t, .. } => write!(
                f,
                "operator command {index}: t = {} s must be a finite time of at least 0 s",
                format::short(*t)
            ),
            TrackError::Deflection { index, axis, value } => write!(
                f,
                "operator command {index}: the {} deflection {} is out of range: it must be between -1 and 1",
                axis.name(),
                format::short(*value)
            ),
        }
    }
}

impl std::error::Error for TrackError {}

/// The deflection `axis` has after all of `commands` (0 before any).
pub fn deflection(commands: &[Command], axis: Axis) -> f64 {
    commands
        .iter()
        .rev()
        .find_map(|c| c.get(axis))
        .unwrap_or(0.0)
}

/// Checks a track: times finite, from 0 on and increasing; deflections in [−1, 1].
pub fn validate(commands: &[Command]) -> Result<(), TrackError> {
    let mut previous = f64::NEG_INFINITY;
    for (index, c) in commands.iter().enumerate() {
        let ok_time = c.t.is_finite() && c.t >= 0.0 && c.t > previous;
        if !ok_time {
            return Err(TrackError::Time {
                index,
                t: c.t,
                previous,
            });
        }
        for axis in Axis::ALL {
            if let Some(v) = c.get(axis) {
                if !(v.is_finite() && (-1.0..=1.0).contains(&v)) {
                    return Err(TrackError::Deflection {
                        index,
                        axis,
                        value: v,
                    });
                }
            }
        }
        previous = c.t;
    }
    Ok(())
}

/// From `t` on: value, rate and a constant acceleration.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Segment {
    t: f64,
    value: f64,
    rate: f64,
    accel: f64,
}

/// One axis driven through a rate limiter: the rate moves toward the
/// commanded one at exactly ± `accel`, then holds. Piecewise constant
/// acceleration, from rest at `value0` at t = 0.
#[derive(Debug, Clone, PartialEq)]
pub struct RateLimited {
    value0: f64,
    /// The largest rate (|d| = 1), in the value's unit per second.
    max_rate: f64,
    /// The acceleration limit, in the value's unit per second².
    accel: f64,
    /// In time order; the last one lasts for ever.
    segments: Vec<Segment>,
    /// An anti-sway assist: the limited rate convolved with these impulses
    /// (causal: they are at t_i ≥ 0, so only the command's past counts).
    impulses: Impulses,
}

impl RateLimited {
    /// At rest at `value0`, no command yet.
    pub fn new(value0: f64, max_rate: f64, accel: f64) -> Self {
        RateLimited {
            value0,
            max_rate,
            accel,
            segments: Vec::new(),
            impulses: Impulses::UNIT,
        }
    }

    /// The axis with its limited rate passed through a shaper's impulses
    /// (the anti-sway assist): value, rate and acceleration become Σ A_i
    /// x(t − t_i), the unshaped axis's at the earlier times.
    pub fn shaped(mut self, impulses: Impulses) -> Self {
        self.impulses = impulses;
        self
    }

    /// The axis of `commands` (assumed valid: [`validate`]).
    pub fn from_track(
        axis: Axis,
        commands: &[Command],
        value0: f64,
        max_rate: f64,
        accel: f64,
    ) -> Self {
        let mut r = RateLimited::new(value0, max_rate, accel);
        for c in commands {
            if let Some(d) = c.get(axis) {
                r.push(c.t, d);
            }
        }
        r
    }

    /// A new deflection `d` from time `t` on (`t` at or after the last
    /// command's time; a plan the previous command made beyond `t` is
    /// replaced).
    pub fn push(&mut self, t: f64, d: f64) {
        self.push_within(t, d, self.accel);
    }

    /// [`RateLimited::push`] with the rate moving at ± `accel` (at most the
    /// axis's acceleration; a controller's correction gets what the planned
    /// motion leaves of it). Returns when the rate reaches its target, if
    /// after `t` (the corners are `t` and that).
    pub fn push_within(&mut self, t: f64, d: f64, accel: f64) -> Option<f64> {
        let now = self.base_state(t);
        self.drop_from(t);
        let target = d * self.max_rate;
        let accel_limit = accel.min(self.accel);
        if now.rate == target || self.accel <= 0.0 || accel_limit <= 0.0 {
            // No limiter: the rate jumps to its target; no acceleration
            // left: it holds.
            let rate = if accel_limit <= 0.0 && self.accel > 0.0 {
                now.rate
            } else {
                target
            };
            self.segments.push(Segment {
                t,
                value: now.value,
                rate,
                accel: 0.0,
            });
            return None;
        }
        let accel = if target > now.rate {
            accel_limit
        } else {
            -accel_limit
        };
        let span = (target - now.rate) / accel;
        self.segments.push(Segment {
            t,
            value: now.value,
            rate: now.rate,
            accel,
        });
        self.segments.push(Segment {
            t: t + span,
            value: now.value + now.rate * span + 0.5 * accel * span * span,
            rate: target,
            accel: 0.0,
        });
        Some(t + span)
    }

    /// Value, rate and acceleration at time `t` (s).
    pub fn state(&self, t: f64) -> MoveState {
        self.impulses.convolve(t, |s| self.base_state(s))
    }

    /// [`RateLimited::push_within`] for a controller's period from `t` to
    /// `until`: the rate reaches the deflection's at `until` exactly, at
    /// the constant acceleration that takes it there (the zero-order hold
    /// of an acceleration, as the LQR is designed), if that is within
    /// ± `accel`; else it moves at ± `accel` and has not arrived by
    /// `until`. The only corners are `t` and `until`, which the next
    /// command replaces from (so the run steps at the control instants).
    pub fn push_by(&mut self, t: f64, until: f64, d: f64, accel: f64) {
        let span = until - t;
        let now = self.base_state(t);
        let target = d * self.max_rate;
        let needed = (target - now.rate).abs() / span;
        if !(span > 0.0 && needed <= accel.min(self.accel) && needed > 0.0) {
            // Not reachable within the period (or nothing to do): at the
            // limit, its corner beyond `until` (replaced by then).
            self.push_within(t, d, accel);
            return;
        }
        self.drop_from(t);
        let a = (target - now.rate) / span;
        self.segments.push(Segment {
            t,
            value: now.value,
            rate: now.rate,
            accel: a,
        });
        self.segments.push(Segment {
            t: until,
            value: now.value + now.rate * span + 0.5 * a * span * span,
            rate: target,
            accel: 0.0,
        });
    }

    /// Drops the segments from `t` (s) on. They are in time order and a
    /// command comes at the run's head: look from the end (a search over
    /// the whole track would touch memory a long run left behind).
    fn drop_from(&mut self, t: f64) {
        let keep = self.first_from(t);
        self.segments.truncate(keep);
    }

    /// The index of the first segment from `t` (s) on (`partition_point`
    /// of `s.t < t`), found from the end: the segments asked about are the
    /// latest.
    fn first_from(&self, t: f64) -> usize {
        let mut i = self.segments.len();
        while i > 0 && self.segments[i - 1].t.partial_cmp(&t) != Some(std::cmp::Ordering::Less) {
            i -= 1;
        }
        i
    }

    /// The unshaped axis at time `t` (s; at rest at its start before 0).
    fn base_state(&self, t: f64) -> MoveState {
        // A run asks about its latest segments (a controller pushes at the
        // run's head): look there first, then search the rest.
        // The segment in effect is the last from at or before `t` (none
        // for a NaN `t`).
        let segments = &self.segments;
        let recent = segments.len().saturating_sub(3);
        let in_effect = match segments[recent..].iter().rposition(|s| s.t <= t) {
            Some(j) => Some(&segments[recent + j]),
            None => segments[..recent]
                .partition_point(|s| s.t <= t)
                .checked_sub(1)
                .map(|i| &segments[i]),
        };
        let Some(s) = in_effect else {
            return MoveState {
                value: self.value0,
                ..MoveState::default()
            };
        };
        MoveState {
            value: s.value,
            rate: s.rate,
            accel: s.accel,
        }
        .after(t - s.t)
    }

    /// The unshaped acceleration just before `t` (s): that of the last
    /// segment from before `t` (0 before the first).
    pub fn accel_before(&self, t: f64) -> f64 {
        let i = self.first_from(t);
        i.checked_sub(1).map_or(0.0, |i| self.segments[i].accel)
    }

    /// Every corner (a command, a rate reaching its target), in order.
    pub fn breakpoints(&self) -> Vec<f64> {
        let mut v = Vec::new();
        self.extend_breakpoints_after(0.0, &mut v);
        v.sort_by(f64::total_cmp);
        v.dedup();
        v
    }

    /// Forgets the segments no time from `t` (s) on looks at (those that
    /// ended, shaped impulses' delays included, before it): a run that
    /// only goes forward keeps what it needs, its state from `t` on the
    /// same to the bit. Before `t` it is no longer the track's.
    pub fn forget_before(&mut self, t: f64) {
        let latest = self.impulses.iter().map(|(ti, _)| ti).fold(0.0, f64::max);
        // The segment in effect at t − latest stays, and all after it.
        let in_effect = self.segments.partition_point(|s| s.t <= t - latest);
        let drop = in_effect.saturating_sub(1);
        if drop > 64 {
            self.segments.drain(..drop);
        }
    }

    /// Appends the corners after `t` (s) to `out`, unsorted: those of
    /// [`RateLimited::breakpoints`] from `t` on, found without going over
    /// the older segments.
    pub fn extend_breakpoints_after(&self, t: f64, out: &mut Vec<f64>) {
        let latest = self.impulses.iter().map(|(ti, _)| ti).fold(0.0, f64::max);
        let from = self.segments.partition_point(|s| s.t + latest <= t);
        let recent = &self.segments[from..];
        for (ti, _) in self.impulses.iter() {
            out.extend(recent.iter().map(|s| s.t + ti).filter(|&c| c > t));
        }
    }

    /// The largest |rate| the axis can reach.
    pub fn max_rate(&self) -> f64 {
        self.max_rate
    }

    /// The acceleration limit.
    pub fn accel(&self) -> f64 {
        self.accel
    }

    /// A bound on the largest |rate| the track reaches.
    pub fn peak_rate(&self) -> f64 {
        self.impulses.abs_sum()
            * self
                .segments
                .iter()
                .map(|s| s.rate.abs())
                .fold(0.0, f64::max)
    }

    /// When the axis comes to rest for good (`None` while its last segment
    /// still moves; 0 for a track that never moves it).
    pub fn rest_time(&self) -> Option<f64> {
        match self.segments.last() {
            None => Some(0.0),
            Some(s) if s.rate == 0.0 && s.accel == 0.0 => Some(s.t + self.impulses.duration()),
            Some(_) => None,
        }
    }

    /// The smallest and largest value the axis takes up to its last corner
    /// (for a track that ends at rest: at all times; shaped by positive
    /// impulses, the values are averages of these, so inside the same range).
    pub fn range(&self) -> (f64, f64) {
        self.range_from(f64::NEG_INFINITY)
    }

    /// [`RateLimited::range`] from time `t` (s) on: the values of the
    /// segments that start at or after it, and the value at `t`.
    pub fn range_from(&self, t: f64) -> (f64, f64) {
        let start = if t.is_finite() {
            self.base_state(t).value
        } else {
            self.value0
        };
        let (mut lo, mut hi) = (start, start);
        let from = self.first_from(t);
        for (i, s) in self.segments.iter().enumerate().skip(from) {
            let end = self.segments.get(i + 1).map_or(s.t, |n| n.t);
            let mut probe = |t: f64| {
                let v = self.base_state(t).value;
                lo = lo.min(v);
                hi = hi.max(v);
            };
            probe(s.t);
            probe(end);
            // Where the rate passes through 0 inside the segment.
            if s.accel != 0.0 {
                let turn = s.t - s.rate / s.accel;
                if turn > s.t && turn < end {
                    let v = s.value + s.rate * (turn - s.t) + 0.5 * s.accel * (turn - s.t).powi(2);
                    lo = lo.min(v);
                    hi = hi.max(v);
                }
            }
        }
        (lo, hi)
    }
}

/// A controller's correction of a run's planned motion: each axis's own
/// rate-limited track from rest at 0 (the slew's in rad, the trolley's and
/// the hoist's in m), added to the planned value, rate and acceleration
/// ([`super::motions::Motions::at`]). A controller pushes a deflection on
/// each axis at each control instant ([`RateLimited::push_within`], with
/// the acceleration the plan leaves).
#[derive(Debug, Clone, PartialEq)]
pub struct Correction {
    pub slew: RateLimited,
    pub trolley: RateLimited,
    pub hoist: RateLimited,
}

impl Correction {
    /// At rest at 0, with each axis's largest rate and acceleration
    /// (`[slew, trolley, hoist]`: (rate, accel)).
    pub fn new(limits: [(f64, f64); 3]) -> Self {
        let axis = |(rate, accel): (f64, f64)| RateLimited::new(0.0, rate, accel);
        Correction {
            slew: axis(limits[0]),
            trolley: axis(limits[1]),
            hoist: axis(limits[2]),
        }
    }

    /// The axis `axis`'s correction.
    pub fn axis(&self, axis: Axis) -> &RateLimited {
        match axis {
            Axis::Slew => &self.slew,
            Axis::Trolley => &self.trolley,
            Axis::Hoist => &self.hoist,
        }
    }

    /// The axis `axis`'s correction, to push to.
    pub fn axis_mut(&mut self, axis: Axis) -> &mut RateLimited {
        match axis {
            Axis::Slew => &mut self.slew,
            Axis::Trolley => &mut self.trolley,
            Axis::Hoist => &mut self.hoist,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_controller_period_reaches_its_rate_at_the_next_instant() {
        // 0.5 m/s at most, 0.3 m/s² at most.
        let mut r = RateLimited::new(25.0, 0.5, 0.3);
        r.push_by(0.0, 0.05, 0.02, 0.3);
        // 0.01 m/s in 0.05 s: 0.2 m/s², held all period, arriving at 0.05.
        let mid = r.state(0.025);
        assert!((mid.accel - 0.2).abs() < 1e-12, "{mid:?}");
        let end = r.state(0.05);
        assert_eq!(end.rate, 0.01);
        assert_eq!(end.accel, 0.0);
        assert!((end.value - (25.0 + 0.5 * 0.2 * 0.05 * 0.05)).abs() < 1e-15);
        assert_eq!(r.breakpoints(), vec![0.05]);
        // Too far for the period: at the room given, not arrived by then;
        // the next period replaces the rest from its start.
        r.push_by(0.05, 0.1, 1.0, 0.1);
        assert!((r.state(0.07).accel - 0.1).abs() < 1e-12);
        assert!(r.state(0.1).rate < 0.5);
        r.push_by(0.1, 0.15, 0.01, 0.3);
        let s = r.state(0.15);
        assert!(s.rate == 0.005 && s.accel == 0.0, "{s:?}");
        assert!(r.breakpoints().iter().all(|&c| c <= 0.15 + 1e-12));
    }

    fn cmd(t: f64, slew: Option<f64>, hoist: Option<f64>) -> Command {
        Command {
            t,
            slew,
            hoist,
            trolley: None,
        }
    }

    #[test]
    fn the_rate_follows_at_the_acceleration_limit_then_holds() {
        let track = [
            cmd(0.0, Some(1.0), None),
            cmd(8.0, Some(0.0), Some(-0.5)),
            cmd(12.0, None, Some(0.0)),
        ];
        validate(&track).unwrap();
        let slew = RateLimited::from_track(Axis::Slew, &track, 0.0, 0.2, 0.1);
        // Up to 0.2 rad/s in 2 s at 0.1 rad/s², cruise, down in 2 s from t = 8.
        assert_eq!(slew.breakpoints(), vec![2.0, 8.0, 10.0]);
        assert!((slew.state(1.0).rate - 0.1).abs() < 1e-15);
        assert_eq!(slew.state(5.0).rate, 0.2);
        assert_eq!(slew.state(11.0).rate, 0.0);
        // φ grows for slew > 0: ½·0.1·2² + 0.2·6 + ½·0.2·2 = 1.6 rad.
        assert!((slew.state(20.0).value - 1.6).abs() < 1e-14);
        let hoist = RateLimited::from_track(Axis::Hoist, &track, 0.825, 0.1, 0.2);
        // hoist < 0 hauls in: l shrinks.
        assert!(hoist.state(12.0).value < 0.825);
        assert_eq!(hoist.state(30.0).rate, 0.0);
        // Continuous value and rate at every corner.
        for r in [&slew, &hoist] {
            for b in r.breakpoints() {
                let (x, y) = (r.state(b - 1e-9), r.state(b));
                assert!((x.value - y.value).abs() < 1e-9 && (x.rate - y.rate).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn a_command_before_the_target_is_reached_replans_from_there() {
        let track = [cmd(0.0, Some(1.0), None), cmd(1.0, Some(-1.0), None)];
        let r = RateLimited::from_track(Axis::Slew, &track, 0.0, 0.2, 0.1);
        // At t = 1 the rate is 0.1; it goes to −0.2 at −0.1 rad/s² in 3 s.
        assert_eq!(r.breakpoints(), vec![1.0, 4.0]);
        assert!((r.state(1.0).rate - 0.1).abs() < 1e-15);
        assert_eq!(r.state(4.0).rate, -0.2);
    }

    #[test]
    fn live_pushes_equal_the_whole_track() {
        let track = [
            cmd(0.0, Some(0.7), None),
            cmd(0.5, Some(-0.3), None),
            cmd(3.25, Some(1.0), None),
            cmd(9.0, Some(0.0), None),
        ];
        let whole = RateLimited::from_track(Axis::Slew, &track, 0.0, 0.3, 0.07);
        let mut live = RateLimited::new(0.0, 0.3, 0.07);
        for c in &track {
            live.push(c.t, c.slew.unwrap());
        }
        assert_eq!(whole, live);
    }

    #[test]
    fn bad_tracks_name_the_entry() {
        let e = validate(&[cmd(0.0, Some(1.0), None), cmd(0.0, Some(0.0), None)]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "operator command 1: t = 0 s must be after the previous command's t = 0 s"
        );
        let e = validate(&[cmd(0.0, None, Some(1.5))]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "operator command 0: the hoist deflection 1.5 is out of range: it must be between -1 and 1"
        );
        assert!(validate(&[cmd(f64::NAN, None, None)]).is_err());
        assert!(validate(&[cmd(-1.0, None, None)]).is_err());
    }
}
