//! The task mode: a target zone the payload must reach and hold still in.
//! Checked through the command line on the presets, with a command track
//! that carries the payload there, and by the signs of the zone's frame.

#![allow(clippy::unwrap_used)] // a test crate: an unwrap that fails is a failing test

use assert_cmd::Command as Cli;
use slewsway::scenario::{self, Scenario};

fn info_json(args: &[&str]) -> serde_json::Value {
    let out = Cli::cargo_bin("slewsway")
        .unwrap()
        .arg("info")
        .arg("--json")
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

/// The paper's task driven by a track: a quarter turn (slew held 7.5 s at
/// ω = 0.209 rad/s covers π/2), 12.5 cm paid out, the trolley 11 cm out,
/// every command through the ZVD assist.
fn driven(angle_deg: f64) -> String {
    let base = scenario::preset("task-paper").unwrap().to_toml();
    let base = base.replace("\nangle_deg = 90", &format!("\nangle_deg = {angle_deg}"));
    format!(
        "{base}\n[shaper]\nkind = \"zvd\"\n\n[operator]\ncommands = [ {{ t = 0.0, slew = 1.0, hoist = 1.0, trolley = 1.0 }}, {{ t = 2.2, trolley = 0.0 }}, {{ t = 2.5, hoist = 0.0 }}, {{ t = 7.5, slew = 0.0 }} ]\n"
    )
}

#[test]
fn a_track_that_carries_the_payload_there_does_the_task() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.toml");
    std::fs::write(&path, driven(90.0)).unwrap();
    let j = info_json(&["--scenario", path.to_str().unwrap()]);
    assert_eq!(j["task_done"], true, "{j}");
    let time = j["task_time"].as_f64().unwrap();
    // The slew ends at 7.5 s + 2.1 s of braking + the shaper's 1.8 s; then 2 s held.
    assert!((9.0..20.0).contains(&time), "{time}");
    let arrival = j["task_arrival_sway"].as_f64().unwrap();
    assert!(arrival <= 0.01, "{arrival}");
    assert!(j["task_max_sway"].as_f64().unwrap() >= arrival);
    // The same track with the zone on the other side (φ = −90°, clockwise)
    // never gets there: slew > 0 turns counterclockwise.
    std::fs::write(&path, driven(-90.0)).unwrap();
    let j = info_json(&["--scenario", path.to_str().unwrap()]);
    assert_eq!(j["task_done"], false, "{j}");
    assert!(j["task_time"].is_null());
}

#[test]
fn the_presets_prescribed_runs_need_a_shaper() {
    // Unshaped, the paper's crane arrives swinging 2 cm: never still enough.
    let j = info_json(&["--preset", "task-paper"]);
    assert_eq!(j["task_done"], false, "{j}");
    // The exact shaper on the same moves does it.
    let j = info_json(&["--preset", "task-paper", "--shaper", "exact"]);
    assert_eq!(j["task_done"], true, "{j}");
}

#[test]
fn a_task_round_trips_through_toml_and_bad_ones_are_refused() {
    for name in ["task-paper", "task-tower", "task-long-cable"] {
        let s = scenario::preset(name).unwrap();
        assert!(s.task.is_some(), "{name}");
        let back = Scenario::parse(&s.to_toml(), "round trip").unwrap();
        assert_eq!(back.task, s.task, "{name}");
    }
    let e = Scenario::parse("[task]\nsway = -1.0\n", "t.toml").unwrap_err();
    assert!(e.to_string().contains("[task] sway"), "{e}");
    let e = Scenario::parse("[task]\nwidth = 1.0\n", "t.toml").unwrap_err();
    assert!(e.to_string().contains("unknown key '[task] width'"), "{e}");
}
