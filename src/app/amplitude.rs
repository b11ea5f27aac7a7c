//! The amplitude–frequency characteristic (x_max against ω) for the current
//! crane, computed off the UI thread and cached: it depends on R, l, g and
//! the motion, not on ω (the current ω is only marked on it), so changing ω
//! does not recompute it. In the browser, where there is no thread to spare,
//! it is computed a few milliseconds a frame (`Progress`), so the page never
//! stalls.

use crate::physics::params::OMEGA;
use crate::physics::sweep::{self, SweepModels, SweepPoint, SweepVariable};
use crate::physics::Params;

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
const MODELS: SweepModels = SweepModels {
    linear: true,
    nonlinear: true,
};

/// A curve computed a few points at a time, on the calling thread.
#[derive(Debug, Clone)]
pub struct Progress {
    key: CurveKey,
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

/// How long a frame in the browser may spend on the curve, ms (at least one
/// point is computed a frame; one is about 2 ms at the paper's crane).
#[cfg(target_arch = "wasm32")]
const BUDGET_PER_FRAME_MS: f64 = 8.0;

/// The cache: the last curve, and the one being computed.
#[derive(Debug, Default)]
pub struct AmplitudeCache {
    curve: Option<Curve>,
    #[cfg(not(target_arch = "wasm32"))]
    pending: Option<(CurveKey, std::sync::mpsc::Receiver<Curve>)>,
    #[cfg(target_arch = "wasm32")]
    pending: Option<Progress>,
}

impl AmplitudeCache {
    /// The curve for `params` if it is ready (a stale one while a new one is computed).
    /// Starts the computation when needed; `ctx` is asked to repaint when it is done.
    pub fn get(&mut self, params: &Params, ctx: &egui::Context) -> (Option<&Curve>, bool) {
        let key = CurveKey::new(params);
        self.poll(ctx);
        let fresh = self.curve.as_ref().is_some_and(|c| c.key == key);
        if !fresh {
            self.start(key, ctx);
        }
        let computing = !self.curve.as_ref().is_some_and(|c| c.key == key);
        (self.curve.as_ref(), computing)
    }

    /// Whether the curve for `params` is ready (without starting anything).
    pub fn is_ready(&self, params: &Params) -> bool {
        let key = CurveKey::new(params);
        self.curve.as_ref().is_some_and(|c| c.key == key)
    }

    /// Waits until the curve for `params` is ready (tests, exports).
    pub fn wait(&mut self, params: &Params) -> Option<&Curve> {
        let key = CurveKey::new(params);
        #[cfg(not(target_arch = "wasm32"))]
        if let Some((k, rx)) = self.pending.take() {
            if let Ok(c) = rx.recv() {
                if k == key {
                    self.curve = Some(c);
                }
            }
        }
        #[cfg(target_arch = "wasm32")]
        if let Some(mut progress) = self.pending.take() {
            if progress.key == key {
                self.curve = progress.advance(POINTS);
            }
        }
        if !self.curve.as_ref().is_some_and(|c| c.key == key) {
            self.curve = Some(compute(key));
        }
        self.curve.as_ref()
    }

    #[cfg(not(target_arch = "wasm32"))]
    fn poll(&mut self, _ctx: &egui::Context) {
        if let Some((_, rx)) = &self.pending {
            match rx.try_recv() {
                Ok(c) => {
                    self.curve = Some(c);
                    self.pending = None;
                }
                Err(std::sync::mpsc::TryRecvError::Empty) => {}
                Err(std::sync::mpsc::TryRecvError::Disconnected) => self.pending = None,
            }
        }
    }

    #[cfg(target_arch = "wasm32")]
    fn poll(&mut self, ctx: &egui::Context) {
        let Some(progress) = &mut self.pending else {
            return;
        };
        let start = crate::web::now_ms();
        loop {
            if let Some(curve) = progress.advance(1) {
                self.curve = Some(curve);
                self.pending = None;
                return;
            }
            if crate::web::now_ms() - start >= BUDGET_PER_FRAME_MS {
                ctx.request_repaint();
                return;
            }
        }
    }

    #[cfg(not(target_arch = "wasm32"))]
    fn start(&mut self, key: CurveKey, ctx: &egui::Context) {
        if self.pending.as_ref().is_some_and(|(k, _)| *k == key) {
            return;
        }
        let (tx, rx) = std::sync::mpsc::channel();
        let ctx = ctx.clone();
        let spawned = std::thread::Builder::new()
            .name("amplitude sweep".to_string())
            .spawn(move || {
                let _ = tx.send(compute(key));
                ctx.request_repaint();
            });
        match spawned {
            Ok(_) => self.pending = Some((key, rx)),
            // No thread to be had: compute here.
            Err(_) => self.curve = Some(compute(key)),
        }
    }

    #[cfg(target_arch = "wasm32")]
    fn start(&mut self, key: CurveKey, ctx: &egui::Context) {
        if !self.pending.as_ref().is_some_and(|p| p.key == key) {
            self.pending = Some(Progress::new(key));
            ctx.request_repaint();
        }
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
        let nl = p.nonlinear.unwrap().x_max;
        assert!((nl - eq23).abs() < 0.02 * eq23, "{nl} vs {eq23}");
    }
}
