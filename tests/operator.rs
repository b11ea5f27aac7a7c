//! Operator command tracks: the motion they give is exact (the energy
//! balance holds on it), its signs are PHYSICS.md's, a scenario file with a
//! track replays bit for bit, and bad tracks are refused naming the entry.

#![allow(clippy::unwrap_used)] // a test crate: an unwrap that fails is a failing test

use assert_cmd::Command as Cli;
use slewsway::physics::operator::Command;
use slewsway::physics::Motions;
use slewsway::physics::*;
use slewsway::scenario::Scenario;

const RUN: &str = r#"
name = "driven by hand"
radius = 0.492
length = 0.825
period = 30.0
[hoist]
speed = 0.1
accel = 0.2
[trolley]
speed = 0.05
accel = 0.1
[operator]
commands = [ { t = 0.0, slew = 1.0 }, { t = 8.0, slew = 0.0, hoist = -0.5 }, { t = 12.0, hoist = 0.0, trolley = 1.0 }, { t = 14.5, trolley = 0.0, slew = -0.25 }, { t = 20.0, slew = 0.0 } ]
"#;

fn run() -> (Params, Vec<Command>) {
    let s = Scenario::parse(RUN, "test").unwrap();
    (s.params("test").unwrap(), s.operator.clone().unwrap())
}

#[test]
fn the_track_moves_the_crane_with_the_right_signs_and_balances_energy() {
    let (p, commands) = run();
    let motions = Motions::operated(&p, &commands).unwrap();
    // Slew up at the paper's 0.1 rad/s² to ω, held; hoist in; trolley out.
    let k = motions.at(5.0);
    assert_eq!(k.slew.rate, p.omega);
    assert!(motions.at(11.0).length.rate < 0.0, "hoist < 0 hauls in");
    assert!(motions.at(13.0).radius.rate > 0.0, "trolley > 0 moves out");
    assert!(motions.at(16.0).slew.rate < 0.0, "slew < 0 turns back");
    let end = motions.at(40.0);
    assert_eq!(
        (end.slew.rate, end.length.rate, end.radius.rate),
        (0.0, 0.0, 0.0)
    );
    // The exact model on it keeps the energy balance at round-off.
    let mut m = ExactModel::operated(&p, motions).unwrap();
    let scale = p.mass * p.gravity * p.length;
    for k in 1..=40 {
        m.advance_to(f64::from(k)).unwrap();
        let s = m.sample();
        assert!(s.energy_residual.unwrap().abs() < 1e-9 * scale, "t = {k}");
        assert!((m.cable().length() - 1.0).abs() < 1e-14);
    }
}

#[test]
fn a_track_replays_bit_for_bit_and_round_trips_through_toml() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("run.toml");
    // Written back from the parsed scenario: the same track, exactly.
    let s = Scenario::parse(RUN, "test").unwrap();
    std::fs::write(&file, s.to_toml()).unwrap();
    let back = Scenario::load(&file).unwrap();
    assert_eq!(back.operator, s.operator);
    let csv = || {
        let out = Cli::cargo_bin("slewsway")
            .unwrap()
            .args(["simulate", "--duration", "25", "--dt", "0.01", "--scenario"])
            .arg(&file)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8(out.stdout).unwrap()
    };
    let (a, b) = (csv(), csv());
    assert_eq!(a, b);
    assert_eq!(a.lines().count(), 2502);
    // The CLI's numbers are the model's.
    let (p, commands) = run();
    let mut m = ExactModel::operated(&p, Motions::operated(&p, &commands).unwrap()).unwrap();
    // On the same grid (each row's time is where a step ends).
    for i in 1..=1234 {
        m.advance_to(f64::from(i) / 100.0).unwrap();
    }
    let row: Vec<f64> = a
        .lines()
        .nth(1235)
        .unwrap()
        .split(',')
        .take(3)
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(row[1], m.sample().slew_angle);
    assert_eq!(row[2], m.sample().payload_in_boom.x);
}

#[test]
fn bad_tracks_exit_2_naming_the_entry() {
    let dir = tempfile::tempdir().unwrap();
    for (body, needle) in [
        (
            "{ t = 0.0, slew = 1.0 }, { t = 0.0, slew = 0.0 }",
            "operator command 1: t = 0 s must be after",
        ),
        (
            "{ t = 0.0, slew = 1.5 }",
            "operator command 0: the slew deflection 1.5 is out of range",
        ),
        (
            "{ t = 0.0, spin = 1.0 }",
            "operator command 0: unknown axis 'spin'",
        ),
        (
            "{ t = 0.0, slew = 0.5 }, { t = 1.0, trolley = 1.0 }",
            "operator command 1: the scenario has no trolley drive",
        ),
        (
            "{ t = 0.0, hoist = -1.0 }, { t = 8.0, hoist = 0.0 }",
            "hoist commands take the cable length l",
        ),
    ] {
        let file = dir.path().join("bad.toml");
        std::fs::write(
            &file,
            format!("[hoist]\nspeed = 0.1\naccel = 0.2\n[operator]\ncommands = [ {body} ]\n"),
        )
        .unwrap();
        let out = Cli::cargo_bin("slewsway")
            .unwrap()
            .args(["simulate", "--duration", "1", "--scenario"])
            .arg(&file)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{body}: {err}");
        assert!(err.contains(needle), "{body}: {err}");
        assert!(out.stdout.is_empty());
    }
}

/// The anti-sway assist: a linear shaper on the operator's commands (a
/// causal convolution of the limited rate) leaves a small part of the
/// residual sway the same commands leave unassisted, and ends where the
/// unassisted slew ends, one period later.
#[test]
fn the_anti_sway_assist_shapes_the_commands() {
    let base = Params {
        motion: SlewMotion::StartStop {
            stop_angle: std::f64::consts::PI,
            max_accel: 0.1,
        },
        ..Params::paper()
    };
    let commands = [
        Command {
            t: 0.0,
            slew: Some(1.0),
            ..Command::default()
        },
        Command {
            t: 10.0,
            slew: Some(0.0),
            ..Command::default()
        },
    ];
    let assisted = Params {
        shaper: Shaping::new(ShaperKind::Zvd),
        ..base
    };
    let residual = |p: &Params| {
        let motions = Motions::operated(p, &commands).unwrap();
        let rest = motions.slew.stop_time().unwrap();
        let mut m = ExactModel::operated(p, motions).unwrap();
        let mut worst: f64 = 0.0;
        for k in 0..=4000 {
            m.advance_to(rest + 0.005 * f64::from(k)).unwrap();
            let b = m.sample().payload_in_boom;
            worst = worst.max(b.x.hypot(b.y));
        }
        (rest, worst, m.sample().slew_angle)
    };
    let (rest0, plain, angle0) = residual(&base);
    let (rest1, shaped, angle1) = residual(&assisted);
    let period = std::f64::consts::TAU * (base.length / base.gravity).sqrt();
    assert!((rest1 - rest0 - period).abs() < 1e-9, "{rest0} {rest1}");
    assert!(
        (angle1 - angle0).abs() < 1e-12,
        "the same angle: {angle0} {angle1}"
    );
    assert!(
        shaped < 0.05 * plain,
        "assisted {shaped} m, unassisted {plain} m"
    );
    // The exact shaper is for one prescribed stop only.
    let exact = Params {
        shaper: Shaping::new(ShaperKind::Exact),
        ..base
    };
    assert!(Motions::operated(&exact, &commands).is_err());
}

/// A run driven live through `History` (commands at its head, the assist
/// on, the bounds held) and the replay of its track are the same numbers;
/// the ghost is the unassisted run of the same commands.
#[test]
fn a_live_history_equals_its_replay() {
    use slewsway::physics::operator::Axis;
    use slewsway::sim::history::History;
    let p = Params {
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
        shaper: Shaping::new(ShaperKind::Zvd),
        ..Params::paper()
    };
    let mut h = History::operated(&p, 60.0).unwrap();
    let plan = [
        (1.0, Axis::Slew, 1.0),
        (4.0, Axis::Hoist, -1.0),
        (6.5, Axis::Slew, 0.0),
    ];
    for (t, axis, d) in plan {
        h.extend_to(t, usize::MAX);
        h.command(axis, d).unwrap();
    }
    // Hauling in for ever: the bound (half of 0.6 m) stops the hoist itself.
    h.extend_to(30.0, usize::MAX);
    let commands = h.commands().unwrap().to_vec();
    assert!(commands.len() == 4, "{commands:?}");
    assert_eq!(commands[3].hoist, Some(0.0), "stopped at the bound");
    let live = h.exact_samples();
    assert!(live.iter().all(|s| s.length >= 0.3 - 1e-12));
    let grid = slewsway::sim::TimeGrid::new(30.0, 0.01).unwrap();
    let mut replay = Vec::new();
    slewsway::sim::run_motions_with(&p, Motions::operated(&p, &commands).unwrap(), &grid, |s| {
        replay.push(*s)
    })
    .unwrap();
    assert_eq!(live.len(), replay.len());
    for (a, b) in live.iter().zip(&replay) {
        assert_eq!(a, b, "t = {}", a.t);
    }
    let ghost = h.ghost_samples();
    assert_eq!(ghost.len(), live.len());
    assert!(ghost
        .iter()
        .zip(live)
        .any(|(g, s)| g.payload_in_boom != s.payload_in_boom));
}

/// A speed-controlled drive (eq 8) follows the operator's lever: its
/// reference is the limited rate command. The boom reaches the commanded
/// rate and stops when the lever is back at 0; energy and angular momentum
/// balance; a live run and its replay agree bit for bit; a motor drive,
/// which has no rate to command, is refused with a sentence.
#[test]
fn a_speed_drive_tracks_the_operators_commands() {
    use slewsway::sim::history::History;
    let text = format!(
        "{}\n[operator]\ncommands = [ {{ t = 0.0, slew = 1.0 }}, {{ t = 40.0, slew = -0.5 }}, {{ t = 70.0, slew = 0.0 }} ]\n",
        slewsway::scenario::preset("tower-crane").unwrap().to_toml()
    );
    let s = Scenario::parse(&text, "test").unwrap();
    let p = s.params("test").unwrap();
    let commands = s.operator.clone().unwrap();
    let motions = Motions::operated(&p, &commands).unwrap();
    let mut m = ExactModel::operated(&p, motions.clone()).unwrap();
    let at = |m: &mut ExactModel, t: f64| {
        m.advance_to(t).unwrap();
        m.sample()
    };
    let scale = p.mass * p.gravity * p.length;
    // Up to ω = 0.06 rad/s by 12 s (0.005 rad/s²); held.
    let s = at(&mut m, 35.0);
    assert!(
        (s.slew_rate - p.omega).abs() < 0.01 * p.omega,
        "{}",
        s.slew_rate
    );
    // The lever at −0.5: the boom turns back at half the rate.
    let s = at(&mut m, 65.0);
    assert!(
        (s.slew_rate + 0.5 * p.omega).abs() < 0.02 * p.omega,
        "{}",
        s.slew_rate
    );
    // Lever at 0: the boom comes to rest.
    let s = at(&mut m, 120.0);
    assert!(s.slew_rate.abs() < 0.01 * p.omega, "{}", s.slew_rate);
    assert!(s.energy_residual.unwrap().abs() < 1e-9 * scale);
    assert!(m.momentum_residual().unwrap().abs() < 1e-9 * p.drive.unwrap().inertia * p.omega);
    // Driven live, command by command, it is its replay.
    let mut h = History::operated(&p, 120.0).unwrap();
    for c in &commands {
        h.extend_to(c.t, usize::MAX);
        h.command(slewsway::physics::operator::Axis::Slew, c.slew.unwrap())
            .unwrap();
    }
    h.extend_to(120.0, usize::MAX);
    let grid = slewsway::sim::TimeGrid::new(120.0, 0.01).unwrap();
    let mut replay = Vec::new();
    slewsway::sim::run_motions_with(&p, motions, &grid, |s| replay.push(*s)).unwrap();
    assert_eq!(h.exact_samples(), &replay[..]);
    // A motor drive cannot follow a rate command.
    let motor = Scenario::parse(
        &format!(
            "{}\n[operator]\ncommands = [ {{ t = 0.0, slew = 1.0 }} ]\n",
            slewsway::scenario::preset("motor-start").unwrap().to_toml()
        ),
        "motor",
    )
    .unwrap();
    let e = Motions::operated(&motor.params("motor").unwrap(), &[Command::default()]).unwrap_err();
    assert!(e.to_string().contains("--drive speed"), "{e}");
}
