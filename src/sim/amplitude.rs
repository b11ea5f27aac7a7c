//! The amplitude–frequency characteristic (x_max against ω) of a crane, as
//! the app shows it: it depends on R, l, g and the motion, not on ω (the
//! current ω is only marked on it), so a [`CurveKey`] leaves ω out. Computed
//! all at once ([`compute`], on all cores) or a few points at a time
//! ([`Progress`], for a frame budget in the browser).

use crate::physics::params::OMEGA;
use crate::physics::sweep::{self, SweepPoint, SweepVariable};
use crate::physics::{Models, Params};

/// Points of the curve.
pub const POINTS: usize = 64;
/// Window over which the largest sway is taken, s (as `slewsway sweep`).
pub const WINDOW: f64 = 60.0;

/// What the curve was computed for: everything but ω, and the ω range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurveKey {
    params: Params,
    omega_to: f64,
}

impl CurveKey {
    /// The key for `params`: ω runs from near 0 to 0.9 k, or past the current ω when it is higher.
    pub fn new(params: &Params) -> Self {
        let k = (params.gravity / params.length).sqrt();
        let mut omega_to = 0.9 * k;
        if params.omega > omega_to {
            omega_to = 1.25 * params.omega;
        }
        let omega_to = omega_to.clamp(OMEGA.min * 10.0, OMEGA.max);
        CurveKey {
            params: Params {
                omega: omega_to,
                ..*params
            },
            omega_to,
        }
    }

    /// The swept ω values, rad/s.
    pub fn omegas(&self) -> Vec<f64> {
        let from = (self.omega_to / POINTS as f64).max(OMEGA.min);
        sweep::linspace(from, self.omega_to, POINTS)
    }
}

/// The computed curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    pub key: CurveKey,
    /// The points, or why the sweep failed.
    pub points: Result<Vec<SweepPoint>, String>,
}

/// Computes the curve for `key` (on the calling thread, on all cores).
pub fn compute(key: CurveKey) -> Curve {
    let points = sweep::sweep(
        &key.params,
        SweepVariable::Omega,
        &key.omegas(),
        WINDOW,
        MODELS,
    )
    .map_err(|e| e.to_string());
    Curve { key, points }
}

/// Both models: eq 23 and the exact model.
const MODELS: Models = Models::Both;

/// A curve computed a few points at a time, on the calling thread.
#[derive(Debug, Clone)]
pub struct Progress {
    /// What is being computed.
    pub key: CurveKey,
    omegas: Vec<f64>,
    points: Vec<SweepPoint>,
}

impl Progress {
    /// Nothing computed yet.
    pub fn new(key: CurveKey) -> Self {
        Progress {
            omegas: key.omegas(),
            key,
            points: Vec::with_capacity(POINTS),
        }
    }

    /// Computes up to `points` more points; the curve once it is complete (or failed).
    pub fn advance(&mut self, points: usize) -> Option<Curve> {
        for &omega in self.omegas.iter().skip(self.points.len()).take(points) {
            let params = SweepVariable::Omega.set(&self.key.params, omega);
            match sweep::sweep_point(&params, WINDOW, MODELS) {
                Ok(p) => self.points.push(p),
                Err(e) => {
                    return Some(Curve {
                        key: self.key,
                        points: Err(e.to_string()),
                    })
                }
            }
        }
        (self.points.len() == self.omegas.len()).then(|| Curve {
            key: self.key,
            points: Ok(self.points.clone()),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn key_ignores_omega_inside_the_range() {
        let p = Params::paper();
        let q = Params { omega: 0.5, ..p };
        assert_eq!(CurveKey::new(&p), CurveKey::new(&q));
        let fast = Params { omega: 5.0, ..p };
        assert!(CurveKey::new(&fast).omegas().last().unwrap() >= &5.0);
    }

    #[test]
    fn a_curve_computed_a_few_points_at_a_time_is_the_same_curve() {
        let key = CurveKey::new(&Params::paper());
        let mut progress = Progress::new(key);
        let mut frames = 0;
        let curve = loop {
            frames += 1;
            if let Some(c) = progress.advance(5) {
                break c;
            }
        };
        assert_eq!(frames, POINTS.div_ceil(5));
        assert_eq!(curve, compute(key));
        // Past the end it stays complete.
        assert_eq!(progress.advance(5), Some(curve));
    }

    #[test]
    fn curve_matches_eq23_at_small_omega() {
        let c = compute(CurveKey::new(&Params::paper()));
        let pts = c.points.unwrap();
        assert_eq!(pts.len(), POINTS);
        let p = &pts[3];
        let eq23 = p.x_max_eq23.unwrap();
        let nl = p.exact.unwrap().x_max;
        assert!((nl - eq23).abs() < 0.02 * eq23, "{nl} vs {eq23}");
    }
}
