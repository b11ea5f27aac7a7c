//! Runs pinned for comparison: the app keeps up to [`MAX_PINNED`] earlier
//! runs, each with its own recording, and steps them on the same clock as
//! the current run, so that the 3D view draws them as named ghosts, every
//! plot draws them as extra lines, and the sidebar lists their measures
//! side by side (the app's counterpart of `slewsway compare`).
//!
//! A pinned run is the current [`History`] as it was when pinned (its
//! parameters, its motions, an operator's track so far), kept on the exact
//! model only, and recorded onward from there: the same samples it would
//! have had, bit for bit, had it stayed the current run.

use super::history::History;
use super::measures::Measures;
use crate::physics::{ControllerKind, Motions, Params};
use std::sync::atomic::{AtomicU64, Ordering};

/// Most runs pinned at once.
pub const MAX_PINNED: usize = 4;
/// Longest name a pinned run may have, characters.
pub const MAX_NAME: usize = 40;

/// One pinned run.
#[derive(Debug, Clone)]
pub struct PinnedRun {
    /// Shown in the legends, beside its ghost and at the top of its column
    /// in the measures table.
    pub name: String,
    /// Which of the pinned colours it has (0..[`MAX_PINNED`]); kept when
    /// another run is unpinned, so that a ghost never changes colour.
    pub slot: usize,
    history: History,
    /// Its measures (settling, sway, effort; PHYSICS.md "sensors and
    /// feedback"), `None` where the run cannot be measured.
    pub measures: Option<Measures>,
}

impl PinnedRun {
    /// The pinned run's recording (the exact model only).
    pub fn history(&self) -> &History {
        &self.history
    }

    /// Its parameters.
    pub fn params(&self) -> &Params {
        self.history.params()
    }
}

/// The pinned runs, oldest first.
#[derive(Debug, Clone, Default)]
pub struct Pinned {
    runs: Vec<PinnedRun>,
    /// Changes whenever a run is pinned, unpinned or renamed (the view
    /// rebuilds its ghosts' paths), unique in this process.
    generation: u64,
}

/// A new generation number, unique in this process.
fn next_generation() -> u64 {
    static NEXT: AtomicU64 = AtomicU64::new(1);
    NEXT.fetch_add(1, Ordering::Relaxed)
}

/// A short name for a run of `params`: its controller and its shaper
/// ("LQR + ZVD", "open loop"), the two choices a comparison usually varies.
pub fn describe(params: &Params) -> String {
    let controller = params.control.kind;
    let shaper = params.shaper.is_on().then(|| params.shaper.kind.name());
    let loop_name = if controller != ControllerKind::None {
        controller.name().to_uppercase()
    } else {
        "open loop".to_string()
    };
    match shaper {
        Some(s) => format!("{loop_name} + {}", s.to_uppercase()),
        None => loop_name,
    }
}

impl Pinned {
    /// The pinned runs, oldest first.
    pub fn runs(&self) -> &[PinnedRun] {
        &self.runs
    }

    pub fn is_empty(&self) -> bool {
        self.runs.is_empty()
    }

    pub fn is_full(&self) -> bool {
        self.runs.len() >= MAX_PINNED
    }

    /// Changes whenever the list does (0: nothing ever pinned).
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// Pins `history` (the current run) under `name` with its `measures`;
    /// refuses a fifth run with a sentence.
    pub fn pin(
        &mut self,
        history: &History,
        name: &str,
        measures: Option<Measures>,
    ) -> Result<(), String> {
        if self.is_full() {
            return Err(format!(
                "at most {MAX_PINNED} runs can be pinned: unpin one first"
            ));
        }
        let slot = (0..MAX_PINNED)
            .find(|s| self.runs.iter().all(|r| r.slot != *s))
            .unwrap_or(0);
        let name = unique_name(&self.runs, clean_name(name));
        self.runs.push(PinnedRun {
            name,
            slot,
            history: history.exact_only(),
            measures,
        });
        self.generation = next_generation();
        Ok(())
    }

    /// Unpins the run at `index` (nothing if there is none).
    pub fn unpin(&mut self, index: usize) {
        if index < self.runs.len() {
            self.runs.remove(index);
            self.generation = next_generation();
        }
    }

    /// Unpins every run.
    pub fn clear(&mut self) {
        if !self.runs.is_empty() {
            self.runs.clear();
            self.generation = next_generation();
        }
    }

    /// Renames the run at `index` (trimmed, at most [`MAX_NAME`]
    /// characters; an empty name keeps the old one).
    pub fn rename(&mut self, index: usize, name: &str) {
        let name = clean_name(name);
        if name.is_empty() {
            return;
        }
        if let Some(r) = self.runs.get_mut(index) {
            if r.name != name {
                r.name = name;
                self.generation = next_generation();
            }
        }
    }

    /// Records every pinned run up to `t` (s), at most `budget` samples
    /// each.
    pub fn extend_to(&mut self, t: f64, budget: usize) {
        for r in &mut self.runs {
            r.history.extend_to(t, budget);
        }
    }
}

/// `name` trimmed, its control characters dropped, cut at [`MAX_NAME`].
fn clean_name(name: &str) -> String {
    name.trim()
        .chars()
        .filter(|c| !c.is_control())
        .take(MAX_NAME)
        .collect()
}

/// `name`, or "name (2)", "name (3)"…, whichever no pinned run has yet.
fn unique_name(runs: &[PinnedRun], name: String) -> String {
    let name = if name.is_empty() {
        "run".to_string()
    } else {
        name
    };
    let taken = |n: &str| runs.iter().any(|r| r.name == n);
    if !taken(&name) {
        return name;
    }
    (2..)
        .map(|k| format!("{name} ({k})"))
        .find(|n| !taken(n))
        .unwrap_or(name)
}

/// The measures of the run `history` records: its planned motion, or an
/// operated run's command track so far (`window` s after it, `band` m).
pub fn measure(history: &History, window: f64, band: f64) -> Option<Measures> {
    let track = history
        .commands()
        .map(|c| Motions::operated(history.params(), c))
        .transpose()
        .ok()?;
    Measures::measure(history.params(), track, window, band)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::ShaperKind;

    fn paper() -> History {
        History::new(&Params::paper()).unwrap()
    }

    #[test]
    fn a_pinned_run_records_what_it_would_have_as_the_current_run() {
        let mut current = paper();
        current.extend_to(1.0, usize::MAX);
        let mut pinned = Pinned::default();
        pinned.pin(&current, "paper", None).unwrap();
        current.extend_to(3.0, usize::MAX);
        pinned.extend_to(3.0, usize::MAX);
        let a = current.exact_samples();
        let b = pinned.runs()[0].history().exact_samples();
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(b) {
            assert_eq!(x.payload_in_boom, y.payload_in_boom);
            assert_eq!(x.tension_ratio, y.tension_ratio);
        }
        // The pinned copy keeps the exact model only.
        assert!(pinned.runs()[0].history().linear_samples().is_empty());
    }

    #[test]
    fn at_most_four_runs_with_distinct_names_and_colours() {
        let h = paper();
        let mut pinned = Pinned::default();
        for _ in 0..MAX_PINNED {
            pinned.pin(&h, "open loop", None).unwrap();
        }
        let names: Vec<&str> = pinned.runs().iter().map(|r| r.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "open loop",
                "open loop (2)",
                "open loop (3)",
                "open loop (4)"
            ]
        );
        let e = pinned.pin(&h, "x", None).unwrap_err();
        assert!(e.contains("at most 4 runs"), "{e}");
        // Unpinning frees a colour, which the next run takes; the others keep theirs.
        pinned.unpin(1);
        pinned.pin(&h, "again", None).unwrap();
        let slots: Vec<usize> = pinned.runs().iter().map(|r| r.slot).collect();
        assert_eq!(slots, [0, 2, 3, 1]);
        let g = pinned.generation();
        pinned.rename(0, "  baseline\n ");
        assert_eq!(pinned.runs()[0].name, "baseline");
        assert_ne!(pinned.generation(), g);
        pinned.rename(0, "   ");
        assert_eq!(pinned.runs()[0].name, "baseline");
        pinned.clear();
        assert!(pinned.is_empty());
    }

    #[test]
    fn names_say_the_controller_and_the_shaper() {
        let mut p = Params::paper();
        assert_eq!(describe(&p), "open loop");
        p.shaper.kind = ShaperKind::Zvd;
        p.control.kind = ControllerKind::Lqr;
        assert_eq!(describe(&p), "LQR + ZVD");
    }
}
