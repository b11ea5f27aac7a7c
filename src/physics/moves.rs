//! A trapezoidal move (PHYSICS.md, "Moves"): from `start` (s) a quantity
//! accelerates at `accel` up to `speed`, cruises, brakes at `accel` and rests
//! exactly at its target; triangular (peak √(accel · distance)) when the
//! distance is too short to reach `speed`. Before `start` it holds its initial
//! value. One shape for the start–stop slew (angle), hoisting (cable length)
//! and trolley travel (boom radius).

use super::kinematics::MoveState;
use super::shaper::Impulses;

/// A trapezoidal move from `from` to `to`, resolved: cheap to evaluate at any t.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trapezoid {
    from: f64,
    to: f64,
    /// +1 when `to` ≥ `from`, else −1.
    direction: f64,
    accel: f64,
    peak_rate: f64,
    /// Start of the move, s.
    start: f64,
    /// Durations from the start, s: end of the acceleration, start of the braking, rest.
    t_accel: f64,
    t_brake: f64,
    t_stop: f64,
    /// The input shaper's impulses the rate command is convolved with
    /// (a single unit impulse at 0: unshaped).
    impulses: Impulses,
}

impl Trapezoid {
    /// The move from `from` to `to` starting at `start` (s) with the largest
    /// rate `speed` and acceleration `accel` (both > 0, finite).
    pub fn new(from: f64, to: f64, start: f64, speed: f64, accel: f64) -> Self {
        let distance = (to - from).abs();
        // Distance used by accelerating to `speed` and braking from it again.
        let ramps = speed * speed / accel;
        let peak_rate = if ramps >= distance {
            (accel * distance).sqrt()
        } else {
            speed
        };
        let t_accel = if peak_rate > 0.0 {
            peak_rate / accel
        } else {
            0.0
        };
        let cruise = (distance - peak_rate * t_accel).max(0.0);
        let t_brake = if peak_rate > 0.0 {
            t_accel + cruise / peak_rate
        } else {
            0.0
        };
        Trapezoid {
            from,
            to,
            direction: if to >= from { 1.0 } else { -1.0 },
            accel,
            peak_rate,
            start,
            t_accel,
            t_brake,
            t_stop: t_brake + t_accel,
            impulses: Impulses::UNIT,
        }
    }

    /// The move with its rate command convolved with `impulses` (input
    /// shaping, PHYSICS.md): value, rate and acceleration become Σ A_i
    /// x(t − t_i). With Σ A_i = 1 it still ends exactly on its target.
    pub fn shaped(mut self, impulses: Impulses) -> Self {
        self.impulses = impulses;
        self
    }

    /// The move without its shaper.
    pub fn unshaped(mut self) -> Self {
        self.impulses = Impulses::UNIT;
        self
    }

    /// The impulses its rate command is convolved with.
    pub fn impulses(&self) -> &Impulses {
        &self.impulses
    }

    /// Value, rate and acceleration at time `t` (s): the unshaped move's,
    /// or Σ A_i of them at t − t_i when shaped.
    pub fn state(&self, t: f64) -> MoveState {
        if self.impulses.is_unit() {
            return self.base_state(t);
        }
        let mut out = self.impulses.convolve(t, |s| self.base_state(s));
        // Exactly on the target once every shifted move has ended.
        if t >= self.stop_time() {
            out = MoveState {
                value: self.to,
                ..MoveState::default()
            };
        }
        out
    }

    /// The value, its rate and its acceleration at time `t` (s).
    fn base_state(&self, t: f64) -> MoveState {
        let (d, a, v) = (self.direction, self.accel, self.peak_rate);
        let s = t - self.start;
        if s <= 0.0 || self.t_stop <= 0.0 {
            let value = if s <= 0.0 { self.from } else { self.to };
            return MoveState {
                value,
                ..MoveState::default()
            };
        }
        if s < self.t_accel {
            MoveState {
                value: self.from + d * (0.5 * a * s * s),
                rate: d * a * s,
                accel: d * a,
            }
        } else if s < self.t_brake {
            MoveState {
                value: self.from + d * (0.5 * v * self.t_accel + v * (s - self.t_accel)),
                rate: d * v,
                accel: 0.0,
            }
        } else if s < self.t_stop {
            // Written backwards from the stop, so that it lands on the target exactly.
            let left = self.t_stop - s;
            MoveState {
                value: self.to - d * (0.5 * a * left * left),
                rate: d * a * left,
                accel: -d * a,
            }
        } else {
            MoveState {
                value: self.to,
                rate: 0.0,
                accel: 0.0,
            }
        }
    }

    /// Times where the acceleration jumps; an integrator should end a step on each.
    pub fn breakpoints(&self) -> Vec<f64> {
        if self.t_stop <= 0.0 {
            return Vec::new();
        }
        let mut v: Vec<f64> = self
            .impulses
            .iter()
            .flat_map(|(ti, _)| {
                [0.0, self.t_accel, self.t_brake, self.t_stop].map(|d| self.start + ti + d)
            })
            .filter(|&b| b > 0.0)
            .collect();
        v.sort_by(f64::total_cmp);
        v.dedup();
        v
    }

    /// When the move comes to rest, s.
    pub fn stop_time(&self) -> f64 {
        self.start + self.t_stop + self.impulses.duration()
    }

    /// When the unshaped move would come to rest, s.
    pub fn unshaped_stop_time(&self) -> f64 {
        self.start + self.t_stop
    }

    /// A bound on the largest |rate| (Σ |A_i| times the unshaped peak).
    pub fn peak_rate(&self) -> f64 {
        self.peak_rate * self.impulses.abs_sum()
    }

    /// A bound on |acceleration| (Σ |A_i| times the unshaped one).
    pub fn accel(&self) -> f64 {
        self.accel * self.impulses.abs_sum()
    }

    /// The value it ends at.
    pub fn target(&self) -> f64 {
        self.to
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lands_on_its_target_both_ways() {
        for (from, to) in [(0.0, 3.0), (5.0, 2.0), (1.0, 1.0), (0.0, 0.01)] {
            let m = Trapezoid::new(from, to, 2.0, 0.5, 0.2);
            assert_eq!(m.state(0.0).value, from);
            assert_eq!(m.state(1.99).value, from);
            assert_eq!(m.state(m.stop_time() + 1.0).value, to);
            assert_eq!(m.state(m.stop_time() + 1.0).rate, 0.0);
            // Continuous value and rate at every corner.
            for b in m.breakpoints() {
                let (x, y) = (m.state(b - 1e-9), m.state(b + 1e-9));
                assert!((x.value - y.value).abs() < 1e-8, "{from} → {to} at {b}");
                assert!((x.rate - y.rate).abs() < 1e-8, "{from} → {to} at {b}");
            }
            // The rate integrates to the distance (trapezoid rule, fine grid).
            let n = 200_000;
            let (t0, t1) = (2.0, m.stop_time());
            let h = (t1 - t0) / n as f64;
            let moved: f64 = (0..n)
                .map(|i| {
                    0.5 * h
                        * (m.state(t0 + i as f64 * h).rate + m.state(t0 + (i + 1) as f64 * h).rate)
                })
                .sum();
            assert!((moved - (to - from)).abs() < 1e-6, "{from} → {to}: {moved}");
        }
    }

    #[test]
    fn a_shaped_move_ends_on_its_target() {
        use super::super::shaper::{design, ShaperKind};
        for kind in ShaperKind::ALL {
            let m = Trapezoid::new(0.0, 2.0, 0.0, 0.2, 0.1).shaped(design(kind, 3.0, 0.1));
            let end = m.state(m.stop_time());
            assert_eq!(end.value, 2.0);
            assert_eq!(end.rate, 0.0);
            // And just before, it is there to round-off (continuity).
            let before = m.state(m.stop_time() - 1e-9);
            assert!((before.value - 2.0).abs() < 1e-12);
        }
    }

    #[test]
    fn triangular_when_short() {
        let m = Trapezoid::new(0.0, 0.1, 0.0, 1.0, 0.1);
        assert!((m.peak_rate() - 0.1).abs() < 1e-15);
        assert!((m.state(m.stop_time()).value - 0.1).abs() < 1e-15);
    }
}
