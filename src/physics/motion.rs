//! The prescribed slewing motion φ_e(t) of the boom, with φ̇ and φ̈ (the Euler
//! term of eq 12).

use super::params::{Params, SlewMotion};

/// The boom's slew at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SlewState {
    /// Slew angle φ_e from +x2 toward +y2, rad.
    pub angle: f64,
    /// Slew rate φ̇_e, rad/s.
    pub rate: f64,
    /// Angular acceleration φ̈_e, rad/s².
    pub accel: f64,
}

/// A slewing motion resolved for one cruise rate ω: cheap to evaluate at any t.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SlewProfile {
    /// φ_e = ωt (the paper's, eq 19: already turning at t = 0).
    Uniform { omega: f64 },
    /// Trapezoidal rate (triangular when the target is too near to reach ω):
    /// accelerate on [0, t_accel], cruise on [t_accel, t_brake], brake on
    /// [t_brake, t_stop], rest at `target` afterwards.
    StartStop {
        accel: f64,
        peak_rate: f64,
        t_accel: f64,
        t_brake: f64,
        t_stop: f64,
        target: f64,
    },
}

impl SlewProfile {
    /// Resolves the motion of `params` (assumed validated).
    pub fn new(params: &Params) -> Self {
        match params.motion {
            SlewMotion::Uniform => SlewProfile::Uniform {
                omega: params.omega,
            },
            SlewMotion::StartStop {
                target_angle,
                max_accel,
            } => {
                // Angle used by accelerating to ω and braking from it again.
                let ramps = params.omega * params.omega / max_accel;
                let peak_rate = if ramps >= target_angle {
                    (max_accel * target_angle).sqrt()
                } else {
                    params.omega
                };
                let t_accel = peak_rate / max_accel;
                let cruise_angle = (target_angle - peak_rate * t_accel).max(0.0);
                let t_brake = t_accel + cruise_angle / peak_rate;
                SlewProfile::StartStop {
                    accel: max_accel,
                    peak_rate,
                    t_accel,
                    t_brake,
                    t_stop: t_brake + t_accel,
                    target: target_angle,
                }
            }
        }
    }

    /// φ_e, φ̇_e, φ̈_e at time `t` (s, t ≥ 0; earlier times are the start).
    pub fn state(&self, t: f64) -> SlewState {
        match *self {
            SlewProfile::Uniform { omega } => SlewState {
                angle: omega * t,
                rate: omega,
                accel: 0.0,
            },
            SlewProfile::StartStop {
                accel,
                peak_rate,
                t_accel,
                t_brake,
                t_stop,
                target,
            } => {
                if t <= 0.0 {
                    SlewState::default()
                } else if t < t_accel {
                    SlewState {
                        angle: 0.5 * accel * t * t,
                        rate: accel * t,
                        accel,
                    }
                } else if t < t_brake {
                    SlewState {
                        angle: 0.5 * peak_rate * t_accel + peak_rate * (t - t_accel),
                        rate: peak_rate,
                        accel: 0.0,
                    }
                } else if t < t_stop {
                    // Written backwards from the stop, so that it lands on the target exactly.
                    let left = t_stop - t;
                    SlewState {
                        angle: target - 0.5 * accel * left * left,
                        rate: accel * left,
                        accel: -accel,
                    }
                } else {
                    SlewState {
                        angle: target,
                        rate: 0.0,
                        accel: 0.0,
                    }
                }
            }
        }
    }

    /// Times where φ̈_e jumps; an integrator should end a step on each.
    pub fn breakpoints(&self) -> Vec<f64> {
        match *self {
            SlewProfile::Uniform { .. } => Vec::new(),
            SlewProfile::StartStop {
                t_accel,
                t_brake,
                t_stop,
                ..
            } => {
                let mut v = vec![t_accel, t_brake, t_stop];
                v.dedup();
                v
            }
        }
    }

    /// Time at which the boom comes to rest, s (`None` for a slew that never stops).
    pub fn stop_time(&self) -> Option<f64> {
        match *self {
            SlewProfile::Uniform { .. } => None,
            SlewProfile::StartStop { t_stop, .. } => Some(t_stop),
        }
    }

    /// The largest slew rate the motion reaches, rad/s.
    pub fn peak_rate(&self) -> f64 {
        match *self {
            SlewProfile::Uniform { omega } => omega,
            SlewProfile::StartStop { peak_rate, .. } => peak_rate,
        }
    }

    /// The largest |φ̈_e| of the motion, rad/s².
    pub fn peak_accel(&self) -> f64 {
        match *self {
            SlewProfile::Uniform { .. } => 0.0,
            SlewProfile::StartStop { accel, .. } => accel,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn start_stop_is_continuous_and_lands_on_target() {
        let p = Params {
            motion: SlewMotion::STOP_AT_180,
            ..Params::paper()
        };
        let prof = SlewProfile::new(&p);
        let stop = prof.stop_time().unwrap();
        for &tb in &prof.breakpoints() {
            let a = prof.state(tb - 1e-9);
            let b = prof.state(tb + 1e-9);
            assert!((a.angle - b.angle).abs() < 1e-8, "angle jumps at {tb}");
            assert!((a.rate - b.rate).abs() < 1e-8, "rate jumps at {tb}");
        }
        let end = prof.state(stop + 5.0);
        assert_eq!(end.angle, std::f64::consts::PI);
        assert_eq!(end.rate, 0.0);
    }

    #[test]
    fn triangular_when_target_is_near() {
        let p = Params {
            omega: 1.0,
            motion: SlewMotion::StartStop {
                target_angle: 0.1,
                max_accel: 0.1,
            },
            ..Params::paper()
        };
        let prof = SlewProfile::new(&p);
        assert!((prof.peak_rate() - 0.1).abs() < 1e-15);
        assert!((prof.state(prof.stop_time().unwrap()).angle - 0.1).abs() < 1e-15);
    }
}
