//! The recorded motion as the renderer's trails: one [`PayloadTrail`] per
//! model, and [`Trails`], which keeps them in step with a clock over a
//! recorded [`History`].
//!
//! A [`PayloadTrail`] records one model's motion as two append-only trails:
//! the absolute path (inertial frame, from `Sample::payload_in_world`) and the
//! relative path (boom frame, from `Sample::payload_in_boom`, drawn with the
//! boom's *current* rotation, so the curve turns with the boom).

use super::style::TrailStyle;
use crate::physics::frames::world_from_boom;
use crate::physics::{ModelKind, Models, Sample};
use crate::render::{TrailPoint, TrailPoints};
use crate::sim::history::{index_at, History, Snapshot};
use crate::sim::pinned::PinnedRun;
use glam::DVec3;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

/// An axis-aligned box (m), empty until a point is added.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    pub min: DVec3,
    pub max: DVec3,
}

impl Default for Bounds {
    fn default() -> Self {
        Bounds {
            min: DVec3::splat(f64::INFINITY),
            max: DVec3::splat(f64::NEG_INFINITY),
        }
    }
}

impl Bounds {
    pub fn is_empty(&self) -> bool {
        self.min.x > self.max.x
    }

    pub fn add(&mut self, p: DVec3) {
        self.min = self.min.min(p);
        self.max = self.max.max(p);
    }

    /// The 8 corners (none when empty).
    pub fn corners(&self) -> Vec<DVec3> {
        if self.is_empty() {
            return Vec::new();
        }
        (0..8)
            .map(|i| {
                DVec3::new(
                    if i & 1 == 0 { self.min.x } else { self.max.x },
                    if i & 2 == 0 { self.min.y } else { self.max.y },
                    if i & 4 == 0 { self.min.z } else { self.max.z },
                )
            })
            .collect()
    }

    /// The box of `a + s·b` for a in `self`, b in `other` (a bound, not always tight).
    pub(super) fn plus_scaled(&self, other: &Bounds, s: f64) -> Bounds {
        if self.is_empty() || other.is_empty() {
            return Bounds::default();
        }
        let (lo, hi) = (other.min * s, other.max * s);
        Bounds {
            min: self.min + lo.min(hi),
            max: self.max + lo.max(hi),
        }
    }
}

/// A new generation number, unique in this process (see [`crate::render::Trail`]).
fn next_generation() -> u64 {
    static NEXT: AtomicU64 = AtomicU64::new(1);
    NEXT.fetch_add(1, Ordering::Relaxed)
}

/// One model's recorded motion, kept as the renderer's trail points so that
/// each new sample costs one conversion and the GPU buffers only append.
#[derive(Debug, Clone)]
pub struct PayloadTrail {
    /// Which model moves this payload.
    pub kind: ModelKind,
    /// The run without its input shaper (the exact model): the ghost drawn
    /// beside the shaped payload.
    pub unshaped: bool,
    /// A pinned run ([`crate::sim::pinned`]): its index in the pinned list
    /// and its colour slot; drawn as a named ghost.
    pub pinned: Option<(usize, usize)>,
    /// Shown in the legend, e.g. "exact (eqs 12–13)".
    pub label: String,
    pub style: TrailStyle,
    pub(super) id: u32,
    pub(super) generation: u64,
    latest: Option<Sample>,
    /// Absolute path: anchor = the point below the tip at the payload's height (world),
    /// offset = the payload's horizontal sway from it (world axes).
    pub(super) absolute: TrailPoints,
    /// Relative path, in boom coordinates: anchor (0, 0, z1), offset (x1, y1, 0).
    pub(super) relative: TrailPoints,
    absolute_anchor: Bounds,
    absolute_offset: Bounds,
    relative_anchor: Bounds,
    relative_offset: Bounds,
}

impl PayloadTrail {
    /// An empty trail of `kind`, with its label
    /// and the style it has when `models` are shown. The model tells trails
    /// of one scene apart (it keys their GPU buffers).
    pub fn new(kind: ModelKind, models: Models) -> Self {
        PayloadTrail {
            kind,
            unshaped: false,
            pinned: None,
            label: match kind {
                ModelKind::Exact => "exact (eqs 12–13)",
                ModelKind::Linear => "linear (eqs 18–23)",
            }
            .to_string(),
            style: TrailStyle::for_model(kind, models),
            id: match kind {
                ModelKind::Exact => 0,
                ModelKind::Linear => 1,
            },
            generation: next_generation(),
            latest: None,
            absolute: TrailPoints::default(),
            relative: TrailPoints::default(),
            absolute_anchor: Bounds::default(),
            absolute_offset: Bounds::default(),
            relative_anchor: Bounds::default(),
            relative_offset: Bounds::default(),
        }
    }

    /// The ghost: the exact model of the run without its shaper.
    pub fn ghost() -> Self {
        PayloadTrail {
            unshaped: true,
            label: "unshaped (ghost)".to_string(),
            style: TrailStyle::ghost(),
            id: 2,
            ..PayloadTrail::new(ModelKind::Exact, Models::Exact)
        }
    }

    /// The pinned run at `index` in the pinned list, named `name`, in the
    /// colour of `slot`.
    pub fn pinned(index: usize, slot: usize, name: &str) -> Self {
        PayloadTrail {
            pinned: Some((index, slot)),
            label: name.to_string(),
            style: TrailStyle::pinned(slot),
            id: 3 + slot as u32,
            ..PayloadTrail::new(ModelKind::Exact, Models::Exact)
        }
    }

    /// A ghost beside the current run (its unshaped twin or a pinned run):
    /// drawn as a plain ball, under the current run's payload.
    pub fn is_ghost(&self) -> bool {
        self.unshaped || self.pinned.is_some()
    }

    /// Appends a sample (samples must come in time order). A sample with any
    /// non-finite number is dropped and `false` returned: nothing NaN is drawn.
    pub fn push(&mut self, s: &Sample) -> bool {
        if !s.is_finite() {
            return false;
        }
        let b = s.payload_in_boom;
        let rel_anchor = DVec3::new(0.0, 0.0, b.z);
        let rel_offset = DVec3::new(b.x, b.y, 0.0);
        let abs_anchor = world_from_boom(s.slew_angle, s.radius, s.length, rel_anchor);
        let abs_offset = s.payload_in_world - abs_anchor;
        if !(abs_anchor.is_finite() && abs_offset.is_finite()) {
            return false;
        }
        let point = |a: DVec3, o: DVec3| TrailPoint {
            anchor: a.as_vec3().to_array(),
            offset: o.as_vec3().to_array(),
        };
        // Copies the points only while a scene handed elsewhere still holds them.
        Arc::make_mut(&mut self.absolute).push(point(abs_anchor, abs_offset));
        Arc::make_mut(&mut self.relative).push(point(rel_anchor, rel_offset));
        self.absolute_anchor.add(abs_anchor);
        self.absolute_offset.add(abs_offset);
        self.relative_anchor.add(rel_anchor);
        self.relative_offset.add(rel_offset);
        self.latest = Some(*s);
        true
    }

    /// Forgets the recorded motion (a reset: the GPU buffers are rebuilt).
    pub fn clear(&mut self) {
        self.generation = next_generation();
        self.latest = None;
        self.absolute = TrailPoints::default();
        self.relative = TrailPoints::default();
        self.absolute_anchor = Bounds::default();
        self.absolute_offset = Bounds::default();
        self.relative_anchor = Bounds::default();
        self.relative_offset = Bounds::default();
    }

    /// The last sample pushed.
    pub fn latest(&self) -> Option<&Sample> {
        self.latest.as_ref()
    }

    /// Number of samples recorded.
    pub fn len(&self) -> usize {
        self.absolute.len()
    }

    pub fn is_empty(&self) -> bool {
        self.absolute.is_empty()
    }

    /// World box of the absolute path as drawn with exaggeration `x`.
    pub(super) fn absolute_bounds(&self, x: f64) -> Bounds {
        self.absolute_anchor.plus_scaled(&self.absolute_offset, x)
    }

    /// Boom-frame box of the relative path as drawn with exaggeration `x`.
    pub(super) fn relative_bounds(&self, x: f64) -> Bounds {
        self.relative_anchor.plus_scaled(&self.relative_offset, x)
    }
}

/// The payload trails of a recorded run, kept in step with a clock: the
/// history's samples in the trace window, then the payload at the clock's
/// exact time (interpolated), so that the paths only grow while playing.
/// The app's view and `slewsway render` both draw through it.
#[derive(Debug, Clone)]
pub struct Trails {
    /// The linear model's trail (if it applies), then the exact one's: drawn
    /// in this order, the exact path lies on top where the two coincide.
    trails: Vec<PayloadTrail>,
    run_generation: u64,
    /// The pinned list's generation these trails were made for.
    pinned_generation: u64,
    /// Time of the first sample in the trails, s.
    start: f64,
    /// Time of the last sample pushed (grid or interpolated).
    last_t: f64,
}

impl Trails {
    /// Empty trails for the run `history`; `run_generation` names the run.
    pub fn new(history: &History, run_generation: u64) -> Self {
        Self::with_pinned(history, &[], (run_generation, 0))
    }

    /// Empty trails for the run `history` and the `pinned` runs beside it;
    /// `generations` names the run and the pinned list.
    pub fn with_pinned(history: &History, pinned: &[PinnedRun], generations: (u64, u64)) -> Self {
        // The pinned runs first, then the ghost: drawn under the current run.
        let mut trails: Vec<PayloadTrail> = pinned
            .iter()
            .enumerate()
            .map(|(i, r)| PayloadTrail::pinned(i, r.slot, &r.name))
            .collect();
        // The ghost first: drawn under the shaped payload.
        if history.params().shaper.is_on() {
            trails.push(PayloadTrail::ghost());
        }
        trails.extend(
            ModelKind::ALL
                .into_iter()
                .filter(|&k| k == ModelKind::Exact || history.linear_model().is_ok())
                .map(|k| PayloadTrail::new(k, Models::Both)),
        );
        Trails {
            trails,
            run_generation: generations.0,
            pinned_generation: generations.1,
            start: 0.0,
            last_t: f64::NEG_INFINITY,
        }
    }

    /// The run these trails follow.
    pub fn run_generation(&self) -> u64 {
        self.run_generation
    }

    /// The pinned list these trails were made for.
    pub fn pinned_generation(&self) -> u64 {
        self.pinned_generation
    }

    fn clear_from(&mut self, start: f64) {
        for t in &mut self.trails {
            t.clear();
        }
        self.start = start;
        self.last_t = f64::NEG_INFINITY;
    }

    /// Pushes the current run's samples at one time, and each pinned run's
    /// `pinned(index)` where it has one later than its trail's last.
    fn push(
        &mut self,
        nl: &Sample,
        lin: Option<&Sample>,
        ghost: Option<&Sample>,
        pinned: impl Fn(usize) -> Option<Sample>,
    ) {
        for t in &mut self.trails {
            if let Some((i, _)) = t.pinned {
                if let Some(p) = pinned(i).filter(|p| t.latest().is_none_or(|l| p.t > l.t)) {
                    t.push(&p);
                }
                continue;
            }
            match t.kind {
                ModelKind::Exact if t.unshaped => {
                    if let Some(g) = ghost {
                        t.push(g);
                    }
                }
                ModelKind::Exact => {
                    t.push(nl);
                }
                ModelKind::Linear => {
                    if let Some(l) = lin {
                        t.push(l);
                    }
                }
            }
        }
        self.last_t = nl.t;
    }

    /// Brings the trails to time `now.t`, keeping about `window` seconds of
    /// path; the `pinned` runs (those the trails were made with) follow the
    /// same clock, on the same grid.
    pub fn sync(&mut self, history: &History, pinned: &[PinnedRun], now: &Snapshot, window: f64) {
        let nl = history.exact_samples();
        let lin = history.linear_samples();
        let ghost = history.ghost_samples();
        // The window's start: the grid sample at or before now − window,
        // within what the history holds at full rate.
        let first = nl.partition_point(|s| s.t < history.recorded_from());
        let i_now = index_at(nl, now.t);
        let keep = (window / history.dt()).ceil() as usize;
        let wanted = nl[i_now.saturating_sub(keep).max(first).min(i_now)].t;
        // Going back in time, or the window's start a quarter behind (or ahead of) where it
        // should be: start again from the window's start. Otherwise only append.
        let slack = (keep / 4 + 1) as f64 * history.dt();
        if now.t < self.last_t || wanted > self.start + slack || wanted + slack < self.start {
            self.clear_from(wanted);
        }
        let from = nl.partition_point(|s| s.t < self.start || s.t <= self.last_t);
        // A pinned run's grid sample at the time `t` (none where it has not
        // recorded that far, or thinned it).
        let on_grid = |t: f64| {
            move |j: usize| {
                let samples = pinned.get(j)?.history().exact_samples();
                let s = samples.get(index_at(samples, t))?;
                ((s.t - t).abs() < 1e-9).then_some(*s)
            }
        };
        for (i, s) in nl.iter().enumerate().take(i_now + 1).skip(from) {
            self.push(s, lin.get(i), ghost.get(i), on_grid(s.t));
        }
        if now.t > self.last_t {
            let between = |j: usize| {
                let h = pinned.get(j)?.history();
                (now.t <= h.recorded_until()).then(|| h.snapshot(now.t).exact)
            };
            self.push(&now.exact, now.linear.as_ref(), now.ghost.as_ref(), between);
        }
    }

    /// Every trail, whichever models are shown.
    pub fn all(&self) -> &[PayloadTrail] {
        &self.trails
    }

    /// The trails of `models`, styled for them.
    pub fn shown(&mut self, models: Models) -> Vec<PayloadTrail> {
        self.trails
            .iter_mut()
            .filter(|t| models.includes(t.kind))
            .map(|t| {
                t.style = if let Some((_, slot)) = t.pinned {
                    TrailStyle::pinned(slot)
                } else if t.unshaped {
                    TrailStyle::ghost()
                } else {
                    TrailStyle::for_model(t.kind, models)
                };
                t.clone()
            })
            .collect()
    }
}
