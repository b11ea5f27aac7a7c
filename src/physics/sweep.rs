//! The amplitude–frequency characteristic (the paper's abstract): the largest
//! relative sway over a time window, for a sweep of the slewing rate ω or of
//! the cable length l, from the linear model (eq 23 and the analytic solution
//! over the same window) and from the exact model.

use super::dynamics::exact_equilibrium;
use super::exact::IntegrationError;
use super::linear::LinearModel;
use super::params::{ParamError, Params};
use super::sample::Sample;
use super::step_size::sway_period;
use super::Models;
use rayon::prelude::*;

/// Samples of each window per period of the fastest motion
/// ([`sway_period`]). The cubic Hermite peak search ([`PeakTracker`]) then
/// finds x_max to about 1e-5 of itself; at the exact model's own 10 steps a
/// period it would be low by up to 4e-4.
const SAMPLES_PER_PERIOD: f64 = 24.0;

/// Which parameter a sweep varies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SweepVariable {
    /// The slewing rate ω, rad/s.
    Omega,
    /// The cable length l, m.
    Length,
}

impl SweepVariable {
    /// `base` with this variable set to `value`.
    pub fn set(self, base: &Params, value: f64) -> Params {
        let mut p = *base;
        match self {
            SweepVariable::Omega => p.omega = value,
            SweepVariable::Length => p.length = value,
        }
        p
    }
}

/// One point of the characteristic.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepPoint {
    /// Slewing rate ω, rad/s.
    pub omega: f64,
    /// Cable length l, m.
    pub length: f64,
    /// k = √(g/l), rad/s.
    pub k: f64,
    /// Eq 23: x_max = ω(R + y_dyn)/k, m; `None` where the linear model does not apply.
    pub x_max_eq23: Option<f64>,
    /// Largest |x1| of the analytic linear solution over the window, m.
    pub x_max_linear: Option<f64>,
    /// The exact model's figures; `None` when it was not asked for.
    pub exact: Option<ExactPeaks>,
}

/// What the exact model reaches over the window.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExactPeaks {
    /// Largest |x1|, m.
    pub x_max: f64,
    /// Largest |y1 − y_dyn,exact| (about the exact relative equilibrium), m.
    pub y_max: f64,
    /// Smallest N/mg.
    pub tension_min: f64,
    /// Largest N/mg.
    pub tension_max: f64,
}

/// Why a sweep point could not be computed.
#[derive(Debug, Clone, PartialEq)]
pub enum SweepError {
    /// A swept parameter is out of range.
    Param(ParamError),
    /// The exact model did not converge.
    Integration(IntegrationError),
}

impl std::fmt::Display for SweepError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SweepError::Param(e) => e.fmt(f),
            SweepError::Integration(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for SweepError {}

/// Evenly spaced values from `from` to `to` inclusive (`points` ≥ 1).
pub fn linspace(from: f64, to: f64, points: usize) -> Vec<f64> {
    match points {
        0 => Vec::new(),
        1 => vec![from],
        n => (0..n)
            .map(|i| {
                if i == n - 1 {
                    to
                } else {
                    from + (to - from) * (i as f64 / (n - 1) as f64)
                }
            })
            .collect(),
    }
}

/// Computes the characteristic for every value, in parallel on all cores.
/// `duration` is the window, s, starting at t = 0 from the paper's initial state.
pub fn sweep(
    base: &Params,
    variable: SweepVariable,
    values: &[f64],
    duration: f64,
    models: Models,
) -> Result<Vec<SweepPoint>, SweepError> {
    values
        .par_iter()
        .map(|&v| sweep_point(&variable.set(base, v), duration, models))
        .collect()
}

/// One point of the characteristic for `params` over [0, duration] s.
pub fn sweep_point(
    params: &Params,
    duration: f64,
    models: Models,
) -> Result<SweepPoint, SweepError> {
    params.validate().map_err(SweepError::Param)?;
    let mut model = super::antisway::model(params).map_err(SweepError::Param)?;
    let linear = if models.linear() {
        LinearModel::new(params).ok()
    } else {
        None
    };
    let (_, y_eq) = exact_equilibrium(params);
    // Denser than the exact model's own step, for the peak search between samples.
    let h = sway_period(params, model.motions()) / SAMPLES_PER_PERIOD;
    let steps = (duration / h).ceil().max(1.0) as u64;
    let h = duration / steps as f64;

    let mut x_nl = PeakTracker::default();
    let mut y_nl = PeakTracker::default();
    let mut x_lin = PeakTracker::default();
    let mut tension = (f64::INFINITY, f64::NEG_INFINITY);
    for i in 0..=steps {
        let t = if i == steps { duration } else { i as f64 * h };
        if models.exact() {
            model.advance_to(t).map_err(SweepError::Integration)?;
            let s = model.sample();
            x_nl.push(t, s.payload_in_boom.x, s.velocity_in_boom.x);
            y_nl.push(t, s.payload_in_boom.y - y_eq, s.velocity_in_boom.y);
            tension = (
                tension.0.min(s.tension_ratio),
                tension.1.max(s.tension_ratio),
            );
        }
        if let Some(lin) = &linear {
            let s: Sample = lin.sample(t);
            x_lin.push(t, s.payload_in_boom.x, s.velocity_in_boom.x);
        }
    }
    Ok(SweepPoint {
        omega: params.omega,
        length: params.length,
        k: (params.gravity / params.length).sqrt(),
        x_max_eq23: linear.map(|m| m.constants().x_max),
        x_max_linear: linear.map(|_| x_lin.max),
        exact: models.exact().then_some(ExactPeaks {
            x_max: x_nl.max,
            y_max: y_nl.max,
            tension_min: tension.0,
            tension_max: tension.1,
        }),
    })
}

/// Largest |x(t)| of a sampled signal whose samples carry x and ẋ: between
/// samples x is the cubic Hermite interpolant, so a maximum that falls between
/// two samples is found to O(h⁴), not to O(h²) as the largest sample would be.
#[derive(Debug, Clone, Copy, Default)]
pub struct PeakTracker {
    last: Option<(f64, f64, f64)>,
    /// Largest |x| so far.
    pub max: f64,
}

impl PeakTracker {
    /// Adds the sample x(t) = `x` with ẋ(t) = `v`.
    pub fn push(&mut self, t: f64, x: f64, v: f64) {
        self.max = self.max.max(x.abs());
        if let Some((t0, x0, v0)) = self.last {
            let h = t - t0;
            if h > 0.0 && v0 * v <= 0.0 {
                self.max = self.max.max(hermite_extremum(x0, v0 * h, x, v * h).abs());
            }
        }
        self.last = Some((t, x, v));
    }
}

/// The extremum inside [0, 1] of the cubic Hermite interpolant with values
/// `x0`, `x1` and (scaled) slopes `d0`, `d1`; the end value if none is inside.
fn hermite_extremum(x0: f64, d0: f64, x1: f64, d1: f64) -> f64 {
    // p(s) = x0 + d0 s + c2 s² + c3 s³
    let c2 = 3.0 * (x1 - x0) - 2.0 * d0 - d1;
    let c3 = 2.0 * (x0 - x1) + d0 + d1;
    let p = |s: f64| x0 + s * (d0 + s * (c2 + s * c3));
    // p'(s) = d0 + 2 c2 s + 3 c3 s² = 0
    let (qa, qb, qc) = (3.0 * c3, 2.0 * c2, d0);
    let mut best = x0;
    let mut consider = |s: f64| {
        if (0.0..=1.0).contains(&s) {
            let v = p(s);
            if v.abs() > best.abs() {
                best = v;
            }
        }
    };
    if qa.abs() < 1e-14 * (qb.abs() + qc.abs()) {
        if qb != 0.0 {
            consider(-qc / qb);
        }
    } else {
        let disc = qb * qb - 4.0 * qa * qc;
        if disc >= 0.0 {
            let sq = disc.sqrt();
            // Numerically stable roots.
            let q = -0.5 * (qb + qb.signum() * sq);
            if q != 0.0 {
                consider(q / qa);
                consider(qc / q);
            } else {
                consider(0.0);
            }
        }
    }
    consider(1.0);
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hermite_finds_peak_between_samples() {
        // sin on a coarse grid: the peak at π/2 lies between samples.
        let mut pk = PeakTracker::default();
        let h = 0.3;
        for i in 0..12 {
            let t = i as f64 * h;
            pk.push(t, t.sin(), t.cos());
        }
        assert!((pk.max - 1.0).abs() < 2e-4, "{}", pk.max);
    }

    #[test]
    fn linspace_ends_exactly() {
        let v = linspace(0.1, 0.7, 7);
        assert_eq!(v.len(), 7);
        assert_eq!(v[0], 0.1);
        assert_eq!(v[6], 0.7);
    }
}
