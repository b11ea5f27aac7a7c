//! The hook block and the wind (issue 20): the double pendulum's limits and
//! modes, the start in equilibrium under a steady wind, the energy ledger
//! with the wind's work, and the flags, columns and sentences of the
//! command line.

#![allow(clippy::unwrap_used)] // a test crate: an unwrap that fails is a failing test

use slewsway::physics::hook;
use slewsway::physics::params::Wind;
use slewsway::physics::{antisway, ExactModel, Motions, Params, SlewMotion};

/// A boom that does not move: an operator's track without commands.
fn still(p: &Params) -> ExactModel {
    ExactModel::operated(p, Motions::operated(p, &[]).unwrap()).unwrap()
}

/// A steady wind of `speed` m/s from 30° on a 2 m² box.
fn steady(speed: f64) -> Wind {
    Wind {
        speed,
        from_deg: 30.0,
        area: 2.0,
        cd: 1.5,
        ..Wind::default()
    }
}

/// A very heavy hook on a short rigging is the single pendulum of the hook:
/// its path is the single pendulum's payload path of the same cable, to
/// the payload's share of the weight.
#[test]
fn a_heavy_hook_on_short_rigging_is_the_single_pendulum_of_the_hook() {
    let single = Params {
        motion: SlewMotion::STOP_AT_180,
        ..Params::paper()
    };
    let heavy = Params {
        hook_mass: 1e4,
        rigging_length: 0.01,
        ..single
    };
    let mut a = antisway::model(&single).unwrap();
    let mut b = antisway::model(&heavy).unwrap();
    let mut worst = 0.0_f64;
    for k in 1..=60 {
        let t = f64::from(k);
        a.advance_to(t).unwrap();
        b.advance_to(t).unwrap();
        let (sa, sb) = (a.sample(), b.sample());
        let gap = (sb.hook_in_world.unwrap() - sa.payload_in_world).length();
        worst = worst.max(gap);
    }
    // The sway is about 3 cm; the payload's 1e-4 of the weight moves the
    // hook by about that share of it.
    eprintln!("heavy hook: {worst:e} m from the single pendulum");
    assert!(
        worst < 1e-5,
        "the hook is {worst} m from the single pendulum"
    );
    assert!(worst > 0.0);
}

/// The strongest peak of |Σ x(t) w(t) e^{−iωt}| in [lo, hi] (rad/s), by
/// golden section: a Hann-windowed Fourier transform at any frequency.
fn peak(samples: &[(f64, f64)], lo: f64, hi: f64) -> f64 {
    let (t0, t1) = (samples[0].0, samples[samples.len() - 1].0);
    let power = |w: f64| {
        let (mut re, mut im) = (0.0, 0.0);
        for &(t, x) in samples {
            let s = (t - t0) / (t1 - t0);
            let hann = 0.5 - 0.5 * (std::f64::consts::TAU * s).cos();
            re += x * hann * (w * t).cos();
            im -= x * hann * (w * t).sin();
        }
        re * re + im * im
    };
    // A coarse scan first, then golden section around its best.
    let n = 400;
    let step = (hi - lo) / f64::from(n);
    let best = (0..=n)
        .map(|i| lo + step * f64::from(i))
        .max_by(|a, b| power(*a).total_cmp(&power(*b)))
        .unwrap();
    let (mut a, mut b) = (best - step, best + step);
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..60 {
        let (c, d) = (b - g * (b - a), a + g * (b - a));
        if power(c) > power(d) {
            b = d;
        } else {
            a = c;
        }
    }
    0.5 * (a + b)
}

/// The two modes of a small sway, measured from the simulation after a
/// short trolley move has excited both, are the formula's to 0.3 %.
#[test]
fn the_two_modes_of_a_small_sway_are_the_formulas() {
    for (hook_mass, mass, length, rigging) in [
        (1.0, 1.0, 0.825, 0.4),
        (400.0, 4500.0, 30.0, 4.0),
        (2.0, 1.0, 1.0, 1.0),
    ] {
        let p = Params {
            radius: 1.0,
            length,
            mass,
            hook_mass,
            rigging_length: rigging,
            motion: SlewMotion::StartStop {
                stop_angle: 0.01,
                max_accel: 0.5,
            },
            ..Params::paper()
        };
        let (w1, w2) = hook::modes(p.gravity, length, rigging, hook_mass, mass);
        let mut m = antisway::model(&p).unwrap();
        let period = std::f64::consts::TAU / w1;
        let dt = period / 40.0;
        let mut samples = Vec::new();
        let start = 5.0;
        for k in 0..(60.0 * period / dt) as usize {
            let t = start + k as f64 * dt;
            m.advance_to(t).unwrap();
            let s = m.sample();
            // The trailing offset of the payload from the tip's vertical.
            samples.push((t, s.payload_in_boom.x));
        }
        let split = (w1 * w2).sqrt();
        let m1 = peak(&samples, 0.5 * w1, split);
        let m2 = peak(&samples, split, 1.5 * w2);
        for (measured, formula) in [(m1, w1), (m2, w2)] {
            let gap = (measured / formula - 1.0).abs();
            eprintln!("mode: measured {measured} rad/s, formula {formula} rad/s, gap {gap:e}");
            assert!(
                gap < 3e-3,
                "m_h {hook_mass}, m {mass}, l {length}, l_r {rigging}: measured {measured} rad/s, formula {formula} rad/s"
            );
        }
    }
}

/// Under a constant wind the payload (and the hook) started in their
/// equilibrium stay there: 1e-9 m over 600 s.
#[test]
fn a_payload_started_in_the_winds_equilibrium_stays_there() {
    for (hook_mass, rigging) in [(0.0, 0.0), (300.0, 3.0)] {
        let p = Params {
            radius: 20.0,
            length: 15.0,
            mass: 2000.0,
            hook_mass,
            rigging_length: rigging,
            wind: steady(12.0),
            ..Params::paper()
        };
        let mut m = still(&p);
        let s0 = m.sample();
        // The lean is real: F/(m g) of a 12 m/s wind on 2 m² at c_w 1.5.
        let lean = (s0.payload_in_world.truncate() - glam::DVec2::new(20.0, 0.0)).length();
        assert!(lean > 0.05, "lean {lean} m");
        let mut worst = 0.0_f64;
        for k in 1..=600 {
            m.advance_to(f64::from(k)).unwrap();
            let s = m.sample();
            worst = worst.max((s.payload_in_world - s0.payload_in_world).length());
            if let (Some(h), Some(h0)) = (s.hook_in_world, s0.hook_in_world) {
                worst = worst.max((h - h0).length());
            }
        }
        eprintln!("equilibrium, m_h {hook_mass}: lean {lean} m, moved {worst:e} m");
        assert!(worst < 1e-9, "m_h {hook_mass}: moved {worst} m");
    }
}

/// The energy ledger balances with the wind's work over 600 s of a gusty,
/// turbulent, hoisting, driven run with a hook block: ≤ 1e-9 m g l.
#[test]
fn the_ledger_balances_with_the_winds_work() {
    let text = slewsway::scenario::preset("tower-crane-wind").unwrap();
    let mut p = text.params("preset").unwrap();
    p.hoist = Some(slewsway::physics::Move {
        target: 20.0,
        start: 30.0,
        speed: 0.5,
        accel: 0.3,
    });
    p.wind.gust_start = 200.0;
    let mut m = antisway::model(&p).unwrap();
    let mut worst = 0.0_f64;
    let mut wind_work = 0.0_f64;
    for k in 1..=600 {
        m.advance_to(f64::from(k)).unwrap();
        let s = m.sample();
        let mgl = (p.mass + p.hook_mass) * p.gravity * (p.length + p.rigging_length);
        worst = worst.max(s.energy_residual.unwrap().abs() / mgl);
        wind_work = wind_work.max(s.work.unwrap().wind.abs());
    }
    eprintln!("ledger: residual {worst:e} m g l, wind's work up to {wind_work} J");
    assert!(wind_work > 1e4, "the wind did {wind_work} J");
    assert!(worst <= 1e-9, "residual {worst} m g l");
}

fn slewsway(args: &[&str]) -> std::process::Output {
    assert_cmd::Command::cargo_bin("slewsway")
        .unwrap()
        .args(args)
        .output()
        .unwrap()
}

/// The columns of a `simulate` CSV by name, empty cells as `None`.
fn columns(csv: &str) -> Vec<(String, Vec<Option<f64>>)> {
    let mut lines = csv.lines();
    let names: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let mut cols: Vec<(String, Vec<Option<f64>>)> =
        names.into_iter().map(|n| (n, Vec::new())).collect();
    for line in lines {
        for (i, cell) in line.split(',').enumerate() {
            cols[i].1.push(cell.parse().ok());
        }
    }
    cols
}

fn column<'a>(cols: &'a [(String, Vec<Option<f64>>)], name: &str) -> &'a [Option<f64>] {
    &cols.iter().find(|(n, _)| n == name).unwrap().1
}

/// The hook block's and the wind's columns: filled with them, empty (the
/// hook's) or zero (the wind's) without; `tension_ratio` is N_hoist/((m +
/// m_h) g), 1 hanging still.
#[test]
fn the_csv_has_the_hook_and_wind_columns() {
    let run = |extra: &[&str]| {
        let mut args = vec![
            "simulate",
            "--preset",
            "paper",
            "--duration",
            "4",
            "--dt",
            "1",
        ];
        args.extend_from_slice(extra);
        let out = slewsway(&args);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        columns(&String::from_utf8(out.stdout).unwrap())
    };
    let plain = run(&[]);
    for name in ["hook_x2", "hook_y2", "hook_z2", "rigging_tension_ratio"] {
        assert!(column(&plain, name).iter().all(Option::is_none), "{name}");
    }
    assert!(column(&plain, "wind_speed").iter().all(|v| *v == Some(0.0)));
    assert!(column(&plain, "work_wind").iter().all(|v| *v == Some(0.0)));
    let hooked = run(&[
        "--hook-mass",
        "0.5",
        "--rigging-length",
        "0.3",
        "--wind-speed",
        "3",
        "--wind-area",
        "0.01",
    ]);
    let z = column(&hooked, "hook_z2");
    assert!(
        z.iter()
            .all(|v| v.is_some_and(|z| (z + 0.825).abs() < 1e-2)),
        "{z:?}"
    );
    let payload_z = column(&hooked, "z2");
    assert!(payload_z
        .iter()
        .all(|v| v.is_some_and(|z| (z + 1.125).abs() < 1e-2)));
    // A light wind leans both tensions just over their weights.
    for name in ["tension_ratio", "rigging_tension_ratio"] {
        let t = column(&hooked, name);
        assert!(
            t.iter().all(|v| v.is_some_and(|r| (r - 1.0).abs() < 1e-2)),
            "{name} {t:?}"
        );
    }
    assert!(column(&hooked, "wind_speed")
        .iter()
        .all(|v| *v == Some(3.0)));
    assert!(column(&hooked, "work_wind")
        .iter()
        .skip(1)
        .all(|v| v.is_some_and(|w| w != 0.0)));
}

/// Settings that do not go together are refused with one sentence naming
/// what to give; the linear model is refused with a hook block or wind.
#[test]
fn bad_combinations_get_one_sentence() {
    let cases: [(&[&str], &str); 7] = [
        (&["--hook-mass", "100"], "--rigging-length"),
        (&["--rigging-length", "2"], "--hook-mass"),
        (
            &["--gust-speed", "10", "--wind-area", "1"],
            "--gust-duration",
        ),
        (&["--turbulence", "0.1", "--wind-area", "1"], "--wind-speed"),
        (&["--wind-speed", "10"], "--wind-area"),
        (
            &[
                "--shaper",
                "zvd",
                "--stop-angle",
                "90",
                "--shaper-modes",
                "2",
            ],
            "hook block",
        ),
        (
            &[
                "--wind-seed",
                "1.5",
                "--wind-speed",
                "3",
                "--wind-area",
                "1",
                "--turbulence",
                "0.1",
            ],
            "whole number",
        ),
    ];
    for (args, names) in cases {
        let mut all = vec!["simulate", "--duration", "1"];
        all.extend_from_slice(args);
        let out = slewsway(&all);
        assert!(!out.status.success(), "{args:?} ran");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(names), "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
    }
    for args in [
        ["--hook-mass", "1", "--rigging-length", "0.5"],
        ["--wind-area", "1", "--wind-cd", "1.2"],
    ] {
        let mut all = vec!["simulate", "--duration", "1", "--model", "linear"];
        all.extend_from_slice(&args);
        let out = slewsway(&all);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            !out.status.success() && err.contains("single pendulum in still air"),
            "{args:?}: {err}"
        );
    }
}

/// A two-mode shaper is the same shaper at both modes, convolved: its
/// residual vibration is the product of the two single-mode ones at every
/// frequency, and it cancels both modes.
#[test]
fn a_two_mode_shaper_is_the_product_of_two() {
    use slewsway::physics::shaper::{design, ShaperKind};
    let p = Params {
        hook_mass: 1.0,
        rigging_length: 0.4,
        motion: SlewMotion::STOP_AT_180,
        shaper: slewsway::physics::Shaping {
            modes: 2,
            ..slewsway::physics::Shaping::new(ShaperKind::Zvd)
        },
        ..Params::paper()
    };
    let (w1, w2) = hook::modes(p.gravity, p.length, p.rigging_length, p.hook_mass, p.mass);
    let both = p.shaper_design();
    assert_eq!(both.len(), 9);
    let (a, b) = (
        design(ShaperKind::Zvd, w1, 0.0),
        design(ShaperKind::Zvd, w2, 0.0),
    );
    for i in 0..200 {
        let w = 0.1 * w1 + 0.02 * w2 * f64::from(i);
        let product = a.residual_vibration(w, 0.0) * b.residual_vibration(w, 0.0);
        assert!(
            (both.residual_vibration(w, 0.0) - product).abs() < 1e-12,
            "at {w}"
        );
    }
    assert!(both.residual_vibration(w1, 0.0) < 1e-12 && both.residual_vibration(w2, 0.0) < 1e-12);
    assert!((both.amps().iter().sum::<f64>() - 1.0).abs() < 1e-14);
}

/// The small-slew limit: a slew small enough to stay linear, on the
/// double pendulum, leaves with the two-mode shaper (designed at a 20 %
/// long design length, so nothing cancels exactly) the residual the
/// product of the two single-mode V(ω) predicts, to 2 %.
#[test]
fn a_small_slew_leaves_what_the_two_mode_shaper_predicts() {
    use slewsway::physics::shaper::{design, ShaperKind};
    let base = Params {
        radius: 2.0,
        length: 1.0,
        mass: 1.0,
        hook_mass: 1.0,
        rigging_length: 1.0,
        omega: 0.002,
        motion: SlewMotion::StartStop {
            stop_angle: 0.002,
            max_accel: 0.5,
        },
        ..Params::paper()
    };
    let shaped = Params {
        shaper: slewsway::physics::Shaping {
            modes: 2,
            design_length: Some(1.2),
            ..slewsway::physics::Shaping::new(ShaperKind::Zv)
        },
        ..base
    };
    // Each mode's residual amplitude, measured as the peak of its
    // component of the sway over a window after the stop.
    let (w1, w2) = hook::modes(base.gravity, 1.0, 1.0, 1.0, 1.0);
    let (d1, d2) = hook::modes(base.gravity, 1.2, 1.0, 1.0, 1.0);
    let predicted = |w: f64| {
        design(ShaperKind::Zv, d1, 0.0).residual_vibration(w, 0.0)
            * design(ShaperKind::Zv, d2, 0.0).residual_vibration(w, 0.0)
    };
    let amplitude = |p: &Params, w: f64| {
        let mut m = antisway::model(p).unwrap();
        let (t0, n) = (20.0, 20_000);
        let dt = 0.01;
        let (mut re, mut im) = (0.0, 0.0);
        for k in 0..n {
            let t = t0 + dt * f64::from(k);
            m.advance_to(t).unwrap();
            // Hann-windowed, so that the other mode does not leak in.
            let hann = 0.5 - 0.5 * (std::f64::consts::TAU * f64::from(k) / f64::from(n)).cos();
            let x = hann * m.sample().payload_in_boom.x;
            re += x * (w * t).cos();
            im += x * (w * t).sin();
        }
        (re * re + im * im).sqrt()
    };
    for w in [w1, w2] {
        let ratio = amplitude(&shaped, w) / amplitude(&base, w);
        let want = predicted(w);
        eprintln!("mode {w} rad/s: residual ratio {ratio}, V1·V2 {want}");
        assert!(
            (ratio / want - 1.0).abs() < 0.02,
            "mode {w}: {ratio} vs {want}"
        );
    }
}

/// At the default step the double pendulum and the wind are as accurate
/// as `physics::step_size` says: against a run at a quarter of the step
/// over 600 s, the payload within 1e-6 of the cable and rigging length and
/// the tension within 1e-6 (the turbulence's content above the step's
/// Nyquist frequency is averaged differently at a quarter step: 1e-4).
#[test]
fn the_default_step_resolves_the_hook_and_the_wind() {
    let preset = |name: &str| {
        slewsway::scenario::preset(name)
            .unwrap()
            .params(name)
            .unwrap()
    };
    let calm = Params {
        wind: Wind {
            turbulence: 0.0,
            ..preset("tower-crane-wind").wind
        },
        ..preset("tower-crane-wind")
    };
    for (name, p, bound) in [
        ("heavy-hook", preset("heavy-hook"), 1e-6),
        ("tower-crane-wind without turbulence", calm, 1e-6),
        ("tower-crane-wind", preset("tower-crane-wind"), 1e-4),
    ] {
        let a0 = antisway::model(&p).unwrap();
        let h = a0.max_step();
        let (mut a, mut b) = (a0.clone(), a0.with_max_step(h / 4.0));
        let (mut position, mut tension) = (0.0_f64, 0.0_f64);
        for k in 1..=600 {
            let t = f64::from(k);
            a.advance_to(t).unwrap();
            b.advance_to(t).unwrap();
            let (sa, sb) = (a.sample(), b.sample());
            let reach = p.length + p.rigging_length;
            position = position.max((sa.payload_in_world - sb.payload_in_world).length() / reach);
            tension = tension.max((sa.tension_ratio - sb.tension_ratio).abs());
        }
        eprintln!("{name}: step {h} s, position {position:e} of l + l_r, tension {tension:e}");
        assert!(
            position < bound && tension < bound,
            "{name}: {position:e}, {tension:e}"
        );
    }
}

/// The exact shaper on a double pendulum brings the payload and the hook
/// to rest: under 0.1 % of the unshaped residual sway, with a time penalty
/// no larger than two-mode ZVD's.
#[test]
fn the_exact_shaper_stops_both_masses() {
    use slewsway::physics::shaper::ShaperKind;
    let base = slewsway::scenario::preset("heavy-hook")
        .unwrap()
        .params("heavy-hook")
        .unwrap();
    let with = |kind, modes| Params {
        shaper: slewsway::physics::Shaping {
            modes,
            ..slewsway::physics::Shaping::new(kind)
        },
        ..base
    };
    let rest = |p: &Params| {
        let motions = antisway::planned(p).unwrap();
        antisway::residual(p, &motions, 20.0).unwrap().unwrap()
    };
    let unshaped = rest(&base);
    let exact = rest(&with(ShaperKind::Exact, 1));
    let zvd2 = rest(&with(ShaperKind::Zvd, 2));
    let ratio = exact.sway / unshaped.sway;
    let (penalty, zvd2_penalty) = (
        exact.t_rest - unshaped.t_rest,
        zvd2.t_rest - unshaped.t_rest,
    );
    eprintln!("exact on the double pendulum: residual ratio {ratio:e}, penalty {penalty} s (two-mode ZVD {zvd2_penalty} s, ratio {})", zvd2.sway / unshaped.sway);
    assert!(ratio < 1e-3, "{ratio}");
    assert!(
        penalty <= zvd2_penalty + 1e-9,
        "{penalty} vs {zvd2_penalty}"
    );
}

/// On the driven tower crane with a hook block (tower-crane-wind in still
/// air, where the container's drag still acts) the exact shaper leaves
/// under 0.1 % of the unshaped residual too. Its time penalty is longer
/// than two-mode ZVD's there: on a slewing tower crane the exact
/// single-mode shaper itself is 12 % longer than ZVD, and positive
/// impulses cannot be shorter. Designing in air without the drag, or the
/// six impulses from ZVD ⊗ ZV directly, left 8.9 %.
#[test]
fn the_exact_shaper_stops_the_driven_tower_crane_with_a_hook() {
    use slewsway::physics::shaper::ShaperKind;
    let windy = slewsway::scenario::preset("tower-crane-wind")
        .unwrap()
        .params("tower-crane-wind")
        .unwrap();
    let base = Params {
        wind: windy.wind.still(),
        ..windy
    };
    assert!(base.drive.is_some() && base.has_hook() && base.wind.loads());
    let rest = |p: &Params| {
        let motions = antisway::planned(p).unwrap();
        antisway::residual(p, &motions, 20.0).unwrap().unwrap()
    };
    let unshaped = rest(&base);
    let exact = rest(&Params {
        shaper: slewsway::physics::Shaping::new(ShaperKind::Exact),
        ..base
    });
    let ratio = exact.sway / unshaped.sway;
    eprintln!(
        "exact on the driven tower crane with a hook: residual ratio {ratio:e}, penalty {} s",
        exact.t_rest - unshaped.t_rest
    );
    assert!(ratio < 1e-3, "{ratio}");
}
