//! The input shaper's sensitivity curve as the app shows it: the residual
//! sway of the shaped stop over the unshaped one against the ratio of the
//! crane's cable, rigging or hook block to the shaper's design point
//! ([`crate::physics::antisway::SensitivityPlan`]). Computed all at once
//! ([`compute`], on all cores) or a few points at a time ([`Progress`], for
//! a frame budget in the browser).

use crate::physics::antisway::{
    SensitivityAxis, SensitivityPlan, SensitivityPoint, RESIDUAL_WINDOW,
};
use crate::physics::sweep::linspace;
use crate::physics::Params;

/// Points of the curve.
pub const POINTS: usize = 41;

/// What a curve is computed for: the run's parameters, its shaper on, and
/// what the curve varies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensitivityKey {
    pub params: Params,
    pub axis: SensitivityAxis,
}

impl SensitivityKey {
    /// The key for `params` along `axis` (the cable's where the crane has
    /// no such axis: no hook block); `None` without a shaper.
    pub fn new(params: &Params, axis: SensitivityAxis) -> Option<Self> {
        params.shaper.is_on().then_some(SensitivityKey {
            params: *params,
            axis: axis.on(params),
        })
    }

    /// The ratios: 0.5 to 1.5, narrowed where the crane would leave the
    /// parameter table ([`SensitivityAxis::allowed`]).
    pub fn ratios(&self) -> Vec<f64> {
        let (lo, hi) = self.axis.allowed(&self.params, 0.5, 1.5);
        linspace(lo, hi, POINTS)
    }

    fn plan(&self) -> Result<SensitivityPlan, String> {
        let p = &self.params;
        SensitivityPlan::along(p, p.shaper.kind, self.axis, &self.ratios(), RESIDUAL_WINDOW)
            .map_err(|e| e.to_string())
    }
}

/// A computed curve.
#[derive(Debug, Clone, PartialEq)]
pub struct SensitivityCurve {
    pub key: SensitivityKey,
    /// The points, or why there are none.
    pub points: Result<Vec<SensitivityPoint>, String>,
}

/// Computes the curve for `key` (on the calling thread, on all cores).
pub fn compute(key: SensitivityKey) -> SensitivityCurve {
    let p = &key.params;
    let points = crate::physics::antisway::sensitivity_along(
        p,
        p.shaper.kind,
        key.axis,
        &key.ratios(),
        RESIDUAL_WINDOW,
    )
    .map_err(|e| e.to_string());
    SensitivityCurve { key, points }
}

/// A curve computed a few points at a time, on the calling thread (the
/// shaper designed on the first call).
#[derive(Debug, Clone)]
pub struct Progress {
    /// What is being computed.
    pub key: SensitivityKey,
    plan: Option<SensitivityPlan>,
    points: Vec<SensitivityPoint>,
}

impl Progress {
    /// Nothing computed yet.
    pub fn new(key: SensitivityKey) -> Self {
        Progress {
            key,
            plan: None,
            points: Vec::with_capacity(POINTS),
        }
    }

    /// Computes up to `points` more points (the first call designs the
    /// shaper instead); the curve once it is complete (or failed).
    pub fn advance(&mut self, points: usize) -> Option<SensitivityCurve> {
        let key = self.key;
        let failed = |e: String| SensitivityCurve {
            key,
            points: Err(e),
        };
        let Some(plan) = &self.plan else {
            match key.plan() {
                Ok(plan) => self.plan = Some(plan),
                Err(e) => return Some(failed(e)),
            }
            return None;
        };
        let from = self.points.len();
        for i in from..from.saturating_add(points).min(plan.len()) {
            match plan.point(i) {
                Ok(p) => self.points.push(p),
                Err(e) => return Some(failed(e.to_string())),
            }
        }
        (self.points.len() == plan.len()).then(|| SensitivityCurve {
            key,
            points: Ok(self.points.clone()),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_curve_without_a_shaper() {
        assert!(SensitivityKey::new(&Params::paper(), SensitivityAxis::Length).is_none());
    }

    #[test]
    fn a_curve_computed_a_few_points_at_a_time_is_the_same_curve() {
        use crate::physics::{ShaperKind, Shaping, SlewMotion};
        let p = Params {
            motion: SlewMotion::StartStop {
                stop_angle: 1.0,
                max_accel: 0.1,
            },
            shaper: Shaping::new(ShaperKind::Zvd),
            ..Params::paper()
        };
        let key = SensitivityKey::new(&p, SensitivityAxis::Length).unwrap();
        let mut progress = Progress::new(key);
        let mut frames = 0;
        let curve = loop {
            frames += 1;
            if let Some(c) = progress.advance(10) {
                break c;
            }
        };
        // One frame designs, then ten points a frame.
        assert_eq!(frames, 1 + POINTS.div_ceil(10));
        assert_eq!(curve, compute(key));
        let points = curve.points.unwrap();
        assert_eq!(points.len(), POINTS);
        // At the design point the shaper removes nearly all of the sway.
        let at_design = points
            .iter()
            .min_by(|a, b| (a.ratio - 1.0).abs().total_cmp(&(b.ratio - 1.0).abs()))
            .unwrap();
        assert!(at_design.residual_ratio < 0.05, "{at_design:?}");
    }
}
