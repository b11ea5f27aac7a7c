//! Curves the app computes off the UI thread and caches, so that no frame
//! does their physics: the amplitude–frequency curve
//! ([`crate::sim::amplitude`]) and the shaper's sensitivity curve
//! ([`crate::sim::sensitivity`]). Natively each runs on a thread of its
//! own; in the browser, where there is no thread to spare, a few points a
//! frame within a time budget, so the page never stalls.

use crate::physics::antisway::SensitivityAxis;
use crate::physics::Params;
use crate::sim::{amplitude, sensitivity};

/// How long a frame in the browser may spend on a curve, ms (at least one
/// point is computed a frame; one is about 2 ms at the paper's crane).
#[cfg(target_arch = "wasm32")]
const BUDGET_PER_FRAME_MS: f64 = 8.0;

/// A curve that is computed for a key, all at once or a few points at a time.
pub trait Job {
    /// What the app asks for a curve with: a run's parameters, and what
    /// else picks the curve.
    type Input;
    /// What the curve is computed for.
    type Key: Copy + PartialEq + Send + 'static;
    /// The curve.
    type Output: Send + 'static;
    /// A curve part computed.
    type Progress;
    /// The thread's name.
    const NAME: &'static str;
    /// The key for `input`; `None` where its run has no such curve.
    fn key(input: &Self::Input) -> Option<Self::Key>;
    /// The key `output` was computed for.
    fn key_of(output: &Self::Output) -> Self::Key;
    /// The whole curve, on the calling thread.
    fn compute(key: Self::Key) -> Self::Output;
    /// Nothing computed yet.
    fn progress(key: Self::Key) -> Self::Progress;
    /// The key a progress is for.
    fn progress_key(progress: &Self::Progress) -> Self::Key;
    /// Up to `points` more points; the curve once complete.
    fn advance(progress: &mut Self::Progress, points: usize) -> Option<Self::Output>;
}

/// The amplitude–frequency curve.
#[derive(Debug)]
pub struct Amplitude;

impl Job for Amplitude {
    type Input = Params;
    type Key = amplitude::CurveKey;
    type Output = amplitude::Curve;
    type Progress = amplitude::Progress;
    const NAME: &'static str = "amplitude sweep";
    fn key(params: &Params) -> Option<Self::Key> {
        Some(amplitude::CurveKey::new(params))
    }
    fn key_of(output: &Self::Output) -> Self::Key {
        output.key
    }
    fn compute(key: Self::Key) -> Self::Output {
        amplitude::compute(key)
    }
    fn progress(key: Self::Key) -> Self::Progress {
        amplitude::Progress::new(key)
    }
    fn progress_key(progress: &Self::Progress) -> Self::Key {
        progress.key
    }
    fn advance(progress: &mut Self::Progress, points: usize) -> Option<Self::Output> {
        progress.advance(points)
    }
}

/// The shaper's sensitivity curve.
#[derive(Debug)]
pub struct Sensitivity;

impl Job for Sensitivity {
    /// The run's parameters and the axis the curve varies.
    type Input = (Params, SensitivityAxis);
    type Key = sensitivity::SensitivityKey;
    type Output = sensitivity::SensitivityCurve;
    type Progress = sensitivity::Progress;
    const NAME: &'static str = "sensitivity curve";
    fn key((params, axis): &Self::Input) -> Option<Self::Key> {
        sensitivity::SensitivityKey::new(params, *axis)
    }
    fn key_of(output: &Self::Output) -> Self::Key {
        output.key
    }
    fn compute(key: Self::Key) -> Self::Output {
        sensitivity::compute(key)
    }
    fn progress(key: Self::Key) -> Self::Progress {
        sensitivity::Progress::new(key)
    }
    fn progress_key(progress: &Self::Progress) -> Self::Key {
        progress.key
    }
    fn advance(progress: &mut Self::Progress, points: usize) -> Option<Self::Output> {
        progress.advance(points)
    }
}

/// The cache of one kind of curve: the last one, and the one being computed.
pub struct Background<J: Job> {
    curve: Option<J::Output>,
    #[cfg(not(target_arch = "wasm32"))]
    pending: Option<(J::Key, std::sync::mpsc::Receiver<J::Output>)>,
    #[cfg(target_arch = "wasm32")]
    pending: Option<J::Progress>,
}

/// The amplitude curve's cache.
pub type AmplitudeCache = Background<Amplitude>;
/// The sensitivity curve's cache.
pub type SensitivityCache = Background<Sensitivity>;

impl<J: Job> Default for Background<J> {
    fn default() -> Self {
        Background {
            curve: None,
            pending: None,
        }
    }
}

impl<J: Job> std::fmt::Debug for Background<J> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct(J::NAME)
            .field("ready", &self.curve.is_some())
            .field("computing", &self.pending.is_some())
            .finish()
    }
}

impl<J: Job> Background<J> {
    /// The curve for `input` if it is ready (a stale one while a new one
    /// is computed), and whether one is being computed. Starts the
    /// computation when needed; `ctx` is asked to repaint when it is done.
    /// Nothing where the run has no such curve.
    pub fn get(&mut self, input: &J::Input, ctx: &egui::Context) -> (Option<&J::Output>, bool) {
        let Some(key) = J::key(input) else {
            return (None, false);
        };
        self.poll(ctx);
        if !self.holds(key) {
            self.start(key, ctx);
        }
        let computing = !self.holds(key);
        (self.curve.as_ref(), computing)
    }

    /// Whether the curve for `input` is ready (without starting anything).
    pub fn is_ready(&self, input: &J::Input) -> bool {
        J::key(input).is_some_and(|k| self.holds(k))
    }

    fn holds(&self, key: J::Key) -> bool {
        self.curve.as_ref().is_some_and(|c| J::key_of(c) == key)
    }

    /// Waits until the curve for `input` is ready (tests, exports).
    pub fn wait(&mut self, input: &J::Input) -> Option<&J::Output> {
        let key = J::key(input)?;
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
            if J::progress_key(&progress) == key {
                self.curve = J::advance(&mut progress, usize::MAX);
            }
        }
        if !self.holds(key) {
            self.curve = Some(J::compute(key));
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
            if let Some(curve) = J::advance(progress, 1) {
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
    fn start(&mut self, key: J::Key, ctx: &egui::Context) {
        if self.pending.as_ref().is_some_and(|(k, _)| *k == key) {
            return;
        }
        let (tx, rx) = std::sync::mpsc::channel();
        let ctx = ctx.clone();
        let spawned = std::thread::Builder::new()
            .name(J::NAME.to_string())
            .spawn(move || {
                let _ = tx.send(J::compute(key));
                ctx.request_repaint();
            });
        match spawned {
            Ok(_) => self.pending = Some((key, rx)),
            // No thread to be had: compute here.
            Err(_) => self.curve = Some(J::compute(key)),
        }
    }

    #[cfg(target_arch = "wasm32")]
    fn start(&mut self, key: J::Key, ctx: &egui::Context) {
        if !self
            .pending
            .as_ref()
            .is_some_and(|p| J::progress_key(p) == key)
        {
            self.pending = Some(J::progress(key));
            ctx.request_repaint();
        }
    }
}
