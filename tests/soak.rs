//! Long sessions: an hour of simulated driving, stepped as the app steps it
//! at 10× speed (a frame of 1/60 s, the history extended, a snapshot taken,
//! the traces synced), keeps its memory flat after the first minutes, and
//! the whole run stays reproducible from its command track.

#![allow(clippy::unwrap_used)] // a test crate: an unwrap that fails is a failing test

use slewsway::physics::operator::Axis;
use slewsway::physics::*;
use slewsway::scene::trail::Trails;
use slewsway::sim::history::{History, RECENT_WINDOW};

/// The paper's crane with a hoist and a trolley to drive.
fn crane() -> Params {
    Params {
        motion: SlewMotion::StartStop {
            stop_angle: 1.0,
            max_accel: 0.1,
        },
        hoist: Some(Move {
            target: 0.6,
            start: 0.0,
            speed: 0.1,
            accel: 0.2,
        }),
        trolley: Some(Move {
            target: 0.3,
            start: 0.0,
            speed: 0.05,
            accel: 0.1,
        }),
        ..Params::paper()
    }
}

/// A deterministic operator: every few seconds one axis gets a new
/// deflection (a small linear congruential generator picks which and how much).
struct Operator(u64);

impl Operator {
    fn next(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        self.0 >> 33
    }

    fn command(&mut self) -> (Axis, f64) {
        let axis = Axis::ALL[(self.next() % 3) as usize];
        let d = (self.next() % 9) as f64 / 4.0 - 1.0;
        (axis, d)
    }
}

#[test]
fn an_hour_of_driving_keeps_memory_flat_and_replays_exactly() {
    const HOUR: f64 = 3600.0;
    const SPEED: f64 = 10.0;
    const FRAME: f64 = 1.0 / 60.0;
    let mut h = History::operated(&crane(), f64::INFINITY).unwrap();
    let mut tracks = Trails::new(&h, 1);
    let mut op = Operator(7);
    let mut time = 0.0;
    let mut next_command = 2.0;
    // Bytes of samples held, and trail points, at each simulated minute.
    let mut memory = Vec::new();
    let mut trail_points = Vec::new();
    let mut minute = 60.0;
    while time < HOUR {
        time += FRAME * SPEED;
        h.extend_to(time, usize::MAX);
        if h.recorded_until() >= next_command {
            let (axis, d) = op.command();
            h.command(axis, d).unwrap();
            next_command += 1.0 + (op.next() % 8) as f64;
        }
        let now = h.snapshot(time);
        assert!(now.exact.is_finite(), "t = {time}");
        tracks.sync(&h, &[], &now, 30.0);
        if time >= minute {
            memory.push(h.sample_bytes());
            trail_points.push(tracks.all().iter().map(|t| t.len()).sum::<usize>());
            minute += 60.0;
        }
    }
    assert!(h.failure().is_none(), "{:?}", h.failure());
    assert!(h.commands().unwrap().len() > 500, "the operator drove");
    // Flat once the window has filled (10 min and a chunk): not a byte
    // more from minute 12 to minute 60.
    let settled = memory[11];
    assert!(
        memory[11..].iter().all(|&m| m == settled),
        "the samples grew after 12 min: {memory:?}"
    );
    // Bounded well under what an hour at full rate would take.
    let full_rate = (HOUR * 100.0) as usize * std::mem::size_of::<Sample>();
    assert!(settled < full_rate / 3, "{settled} B held");
    // The traces hold their 30 s window, however long the run.
    assert!(
        trail_points.iter().all(|&n| n <= 2 * 3100),
        "{trail_points:?}"
    );
    // The command track is the one thing kept whole: one entry per change.
    let track = h.commands().unwrap().len();
    assert!(track < 2 * 3600 / 4, "{track} commands");
    // The recent window is at full rate and reaches back RECENT_WINDOW s.
    assert!(h.recorded_from() > HOUR - RECENT_WINDOW - 61.0);
    assert!(h.recorded_from() <= HOUR - RECENT_WINDOW);
    let recent: Vec<_> = h
        .exact_samples()
        .iter()
        .filter(|s| s.t >= h.recorded_from())
        .copied()
        .collect();
    assert!(recent
        .windows(2)
        .all(|w| (w[1].t - w[0].t - 0.01).abs() < 1e-9));
    // The thinned part still covers the whole run, from t = 0.
    assert_eq!(h.exact_samples()[0].t, 0.0);
    // Any moment can be recomputed: a replay of the command track gives the
    // samples held, bit for bit.
    let replay = h.replayed().unwrap();
    assert_eq!(replay.recorded_from(), 0.0);
    let all = replay.exact_samples();
    assert_eq!(all.len(), (h.recorded_until() * 100.0).round() as usize + 1);
    for s in h.exact_samples() {
        let i = (s.t * 100.0).round() as usize;
        assert_eq!(&all[i], s, "t = {}", s.t);
    }
}
