//! The amplitude–frequency curve of the current crane ([`crate::sim::amplitude`]),
//! computed off the UI thread and cached, so that changing ω does not
//! recompute it. In the browser, where there is no thread to spare, it is
//! computed a few milliseconds a frame, so the page never stalls.

use crate::physics::Params;
use crate::sim::amplitude::{compute, Curve, CurveKey};
#[cfg(target_arch = "wasm32")]
use crate::sim::amplitude::{Progress, POINTS};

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
        let start = web_time::Instant::now();
        loop {
            if let Some(curve) = progress.advance(1) {
                self.curve = Some(curve);
                self.pending = None;
                return;
            }
            if start.elapsed().as_secs_f64() * 1e3 >= BUDGET_PER_FRAME_MS {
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
