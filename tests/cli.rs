//! The command line: outputs and bad-input behaviour.
#![allow(clippy::unwrap_used)] // a test crate: an unwrap that fails is a failing test

use assert_cmd::Command;
use std::io::Write;

fn slewsway() -> Command {
    Command::cargo_bin("slewsway").unwrap()
}

fn stdout_of(args: &[&str]) -> String {
    let out = slewsway().args(args).output().unwrap();
    assert!(
        out.status.success(),
        "{args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// Runs with bad input: exit code 2, one line on stderr that contains `needle`, nothing on stdout.
fn refused(args: &[&str], needle: &str) {
    let out = slewsway().args(args).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: stderr {err}");
    assert!(
        err.contains(needle),
        "{args:?}: stderr {err:?} lacks {needle:?}"
    );
    assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
    assert!(out.stdout.is_empty(), "{args:?} printed to stdout");
}

#[test]
fn info_json_has_the_constants() {
    let text = stdout_of(&["info", "--json"]);
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let get = |k: &str| {
        v[k].as_f64()
            .unwrap_or_else(|| panic!("key {k} missing in {text}"))
    };
    for k in [
        "k",
        "omega",
        "nu1",
        "nu2",
        "y_dyn",
        "alpha_dyn",
        "v_b",
        "a1",
        "a2",
        "x_max",
        "t_k",
        "t_nu1",
        "t_nu2",
        "t_beat",
    ] {
        assert!(get(k).is_finite());
    }
    assert!((get("k") - 3.448320).abs() < 5e-7);
    assert!((get("nu1") - 3.657759).abs() < 5e-7);
    assert!((get("x_max") - 0.0299931).abs() < 5e-8);
    assert!((get("t_beat") - 15.0).abs() < 1e-12);
    assert_eq!(text.trim().lines().count(), 1, "one JSON object");
}

#[test]
fn info_flags_override_presets_and_ranges_are_reported() {
    let v: serde_json::Value =
        serde_json::from_str(&stdout_of(&["info", "--preset", "fig2-a", "--json"])).unwrap();
    assert_eq!(v["length"].as_f64(), Some(0.206));
    let v: serde_json::Value = serde_json::from_str(&stdout_of(&[
        "info", "--preset", "fig2-a", "--length", "2", "--period", "60", "--json",
    ]))
    .unwrap();
    assert_eq!(v["length"].as_f64(), Some(2.0));
    assert!((v["omega"].as_f64().unwrap() - std::f64::consts::TAU / 60.0).abs() < 1e-15);
    // ω ≥ k: the linear constants are null and the reason is given.
    let v: serde_json::Value =
        serde_json::from_str(&stdout_of(&["info", "--omega", "5", "--json"])).unwrap();
    assert!(v["nu2"].is_null());
    assert_eq!(v["linear_available"].as_bool(), Some(false));
    assert!(v["linear_unavailable_because"]
        .as_str()
        .unwrap()
        .contains("ω below"));
    let table = stdout_of(&["info"]);
    assert!(
        table.contains("3.4483197") && table.contains("x_max"),
        "{table}"
    );
}

#[test]
fn simulate_writes_exact_time_grid_at_full_precision() {
    let text = stdout_of(&["simulate", "--duration", "2", "--dt", "0.01"]);
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    assert!(header.starts_with("t,phi,x1,y1,z1,x2,y2,z2,tension_ratio,vx1,vy1,vz1"));
    let cols = header.split(',').count();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| {
            let cells: Vec<&str> = l.split(',').collect();
            assert_eq!(cells.len(), cols);
            // (The hook block's columns are empty without one.)
            let r: Vec<f64> = cells
                .iter()
                .filter(|x| !x.is_empty())
                .map(|x| x.parse().unwrap())
                .collect();
            r
        })
        .collect();
    assert_eq!(rows.len(), 201);
    for (i, r) in rows.iter().enumerate() {
        // Exact multiples of dt, the double nearest to i/100.
        assert_eq!(r[0], i as f64 / 100.0, "row {i}");
        assert!(r.iter().all(|v| v.is_finite()));
    }
    // Row 0: at A_st, inertial (R, 0, -l), N/mg = 1 + (ωR)²/(gl), relative velocity ωR along x1.
    let r0 = &rows[0];
    assert_eq!(&r0[2..5], &[0.0, 0.0, 0.0]);
    assert_eq!(&r0[5..8], &[0.492, 0.0, -0.825]);
    let w = std::f64::consts::TAU / 30.0;
    assert!((r0[8] - (1.0 + (w * 0.492_f64).powi(2) / (9.81 * 0.825))).abs() < 1e-15);
    assert!((r0[9] - w * 0.492).abs() < 1e-16);
    // Full precision: numbers are printed in shortest round-trip form, not rounded.
    assert!(text
        .lines()
        .nth(50)
        .unwrap()
        .split(',')
        .any(|c| c.len() > 12));
}

#[test]
fn simulate_linear_and_nonlinear_agree_and_files_work() {
    let dir = tempfile::tempdir().unwrap();
    let lin = dir.path().join("lin.csv");
    let nl = dir.path().join("nl.csv");
    for (model, path) in [("linear", &lin), ("nonlinear", &nl)] {
        let out = slewsway()
            .args([
                "simulate",
                "--model",
                model,
                "--duration",
                "30",
                "--dt",
                "0.05",
                "--out",
            ])
            .arg(path)
            .output()
            .unwrap();
        assert!(out.status.success());
        assert!(out.stdout.is_empty());
    }
    let read = |p: &std::path::Path| -> Vec<Vec<f64>> {
        std::fs::read_to_string(p)
            .unwrap()
            .lines()
            .skip(1)
            // The linear model leaves the energy residual empty.
            .map(|l| l.split(',').filter_map(|x| x.parse().ok()).collect())
            .collect()
    };
    let (a, b) = (read(&lin), read(&nl));
    assert_eq!(a.len(), 601);
    let gap = a
        .iter()
        .zip(&b)
        .map(|(x, y)| ((x[2] - y[2]).powi(2) + (x[3] - y[3]).powi(2)).sqrt())
        .fold(0.0, f64::max);
    assert!(gap < 0.01 * 0.0299931, "gap {gap}");
}

#[test]
fn scenario_file_and_start_stop_flags() {
    let mut f = tempfile::NamedTempFile::new().unwrap();
    writeln!(
        f,
        "length = 0.5\nperiod = 20.0\n[motion]\nkind = \"start-stop\"\nstop_angle_deg = 90.0"
    )
    .unwrap();
    let path = f.path().to_str().unwrap();
    let v: serde_json::Value =
        serde_json::from_str(&stdout_of(&["info", "--scenario", path, "--json"])).unwrap();
    assert_eq!(v["length"].as_f64(), Some(0.5));
    assert_eq!(v["motion"].as_str(), Some("start-stop"));
    assert_eq!(
        v["radius"].as_f64(),
        Some(0.492),
        "unset values are the paper's"
    );
    // The boom stops at 90°: the last row's phi is exactly π/2 and its slew rate 0.
    let text = stdout_of(&[
        "simulate",
        "--scenario",
        path,
        "--duration",
        "25",
        "--dt",
        "0.1",
    ]);
    let last: Vec<f64> = text
        .lines()
        .last()
        .unwrap()
        .split(',')
        .filter(|x| !x.is_empty())
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(last[1], std::f64::consts::FRAC_PI_2);
    assert_eq!(last[12], 0.0);
    // Flags alone make a start–stop motion.
    let text = stdout_of(&[
        "simulate",
        "--stop-angle",
        "45",
        "--accel",
        "0.2",
        "--duration",
        "20",
        "--dt",
        "1",
    ]);
    let last: Vec<f64> = text
        .lines()
        .last()
        .unwrap()
        .split(',')
        .filter(|x| !x.is_empty())
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(last[1], std::f64::consts::FRAC_PI_4);
}

#[test]
fn sweep_writes_the_characteristic() {
    let text = stdout_of(&[
        "sweep",
        "--omega-from",
        "0.1",
        "--omega-to",
        "0.4",
        "--points",
        "4",
        "--duration",
        "30",
    ]);
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(
        &header[..6],
        &[
            "omega",
            "period",
            "length",
            "k",
            "x_max_eq23",
            "x_max_linear"
        ]
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 4);
    assert_eq!(rows[0][0], 0.1);
    assert_eq!(rows[3][0], 0.4);
    let nl = header.iter().position(|h| *h == "x_max_nonlinear").unwrap();
    assert!(
        rows.windows(2).all(|w| w[1][nl] > w[0][nl]),
        "sway grows with ω"
    );
    // Past k the linear cells are empty, never NaN.
    let text = stdout_of(&[
        "sweep",
        "--omega-from",
        "3",
        "--omega-to",
        "4",
        "--points",
        "2",
        "--duration",
        "5",
    ]);
    let last = text.lines().last().unwrap();
    assert!(last.contains(",,"), "{last}");
    assert!(!text.to_lowercase().contains("nan") && !text.contains("inf"));
    // Length sweeps too.
    let text = stdout_of(&[
        "sweep",
        "--length-from",
        "0.2",
        "--length-to",
        "1",
        "--points",
        "3",
        "--model",
        "linear",
    ]);
    assert_eq!(text.lines().count(), 4);
}

#[test]
fn bad_input_exits_2_with_one_clear_message() {
    refused(&["info", "--preset", "nope"], "unknown preset 'nope'");
    refused(
        &["info", "--scenario", "/nonexistent/x.toml"],
        "cannot read scenario file",
    );
    refused(
        &["info", "--length", "-1"],
        "cable length l = -1 m is out of range",
    );
    refused(&["info", "--length", "0"], "must be between 0.01 and 100 m");
    refused(
        &["info", "--radius", "nan"],
        "boom radius R = NaN m is not a finite number",
    );
    refused(&["info", "--omega", "inf"], "slewing rate ω = inf");
    refused(
        &["info", "--omega", "0.1", "--period", "30"],
        "cannot be used with",
    );
    refused(
        &["info", "--preset", "paper", "--scenario", "x.toml"],
        "cannot be used with",
    );
    refused(&["info", "--length", "abc"], "invalid value 'abc'");
    refused(
        &["info", "--motion", "uniform", "--stop-angle", "90"],
        "start-stop motion",
    );
    refused(&["info", "--stop-angle", "0"], "stop angle");
    refused(
        &["simulate", "--model", "linear", "--omega", "5"],
        "ω below",
    );
    refused(
        &["simulate", "--model", "linear", "--preset", "stop-at-180"],
        "uniform slew only",
    );
    refused(
        &["simulate", "--dt", "0"],
        "time step dt = 0 s is out of range",
    );
    refused(
        &["simulate", "--duration", "-3"],
        "duration = -3 s is out of range",
    );
    refused(&["sweep", "--points", "3"], "--omega-from A --omega-to B");
    refused(
        &[
            "sweep",
            "--omega-from",
            "0.1",
            "--omega-to",
            "20",
            "--points",
            "3",
        ],
        "slewing rate ω = 20",
    );
    refused(
        &[
            "sweep",
            "--omega-from",
            "0.1",
            "--omega-to",
            "0.2",
            "--points",
            "0",
        ],
        "--points = 0",
    );
    let mut bad = tempfile::NamedTempFile::new().unwrap();
    writeln!(bad, "lenght = 0.5").unwrap();
    refused(
        &["info", "--scenario", bad.path().to_str().unwrap()],
        "lenght",
    );
    let mut both = tempfile::NamedTempFile::new().unwrap();
    writeln!(both, "omega = 0.5\nperiod = 3").unwrap();
    refused(
        &["info", "--scenario", both.path().to_str().unwrap()],
        "both the slewing rate",
    );
    let mut broken = tempfile::NamedTempFile::new().unwrap();
    writeln!(broken, "length = [").unwrap();
    refused(
        &["info", "--scenario", broken.path().to_str().unwrap()],
        "is not valid",
    );
}

/// `shaping` writes the sensitivity curves with the fixed columns: at the
/// design ratio ZV, ZVD and ZVDD have V = 0, and the residual ratio is the
/// shaped over the unshaped residual sway, both by the exact model.
#[test]
fn shaping_writes_sensitivity_curves() {
    let out = stdout_of(&[
        "shaping",
        "--preset",
        "stop-at-180",
        "--shapers",
        "zv,zvd,ei",
        "--ratio-from",
        "0.8",
        "--ratio-to",
        "1.2",
        "--points",
        "5",
    ]);
    let mut lines = out.lines();
    assert_eq!(
        lines.next(),
        Some("ratio,design_length,length,shaper,residual_sway,residual_ratio,linear_v,t_rest,rigging_length,hook_mass")
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 15);
    for r in &rows {
        let num = |i: usize| -> f64 { r[i].parse().unwrap() };
        assert_eq!(num(1), 0.825);
        assert!((num(2) - 0.825 / (num(0) * num(0))).abs() < 1e-12);
        // The linear theory's V at ζ = 0, written independently: ZV
        // |cos(π r/2)|, ZVD cos²(π r/2).
        let c = (std::f64::consts::FRAC_PI_2 * num(0)).cos();
        let v = match r[3] {
            "zv" => Some(c.abs()),
            "zvd" => Some(c * c),
            _ => None,
        };
        if let Some(v) = v {
            assert!((num(6) - v).abs() < 1e-9, "{r:?}: V = {v}");
        }
        assert!(num(4) >= 0.0 && num(5) >= 0.0 && num(6) >= 0.0);
        if num(0) == 1.0 && r[3] != "ei" {
            assert!(num(6) < 1e-12, "{r:?}");
            // The paper's slew is slow: the linear shapers nearly cancel it.
            assert!(num(5) < 0.1, "{r:?}");
        }
    }
    // info --json with a shaper reports the rest, the residuals and the impulses.
    let json: serde_json::Value = serde_json::from_str(&stdout_of(&[
        "info",
        "--json",
        "--preset",
        "stop-at-180",
        "--shaper",
        "zvd",
    ]))
    .unwrap();
    assert_eq!(json["shaper"], "zvd");
    let impulses = json["shaper_impulses"].as_array().unwrap();
    assert_eq!(impulses.len(), 3);
    assert_eq!(impulses[0]["a"], 0.25);
    let plain: serde_json::Value =
        serde_json::from_str(&stdout_of(&["info", "--json", "--preset", "stop-at-180"])).unwrap();
    let period = std::f64::consts::TAU * (0.825_f64 / 9.81).sqrt();
    let penalty = json["t_rest"].as_f64().unwrap() - plain["t_rest"].as_f64().unwrap();
    assert!((penalty - period).abs() < 1e-9, "{penalty}");
    assert_eq!(json["residual_sway_unshaped"], plain["residual_sway"]);
    assert!(
        json["residual_sway"].as_f64().unwrap() < 0.05 * plain["residual_sway"].as_f64().unwrap()
    );
    // A uniform slew has no rest: null.
    let uniform: serde_json::Value = serde_json::from_str(&stdout_of(&["info", "--json"])).unwrap();
    assert!(uniform["t_rest"].is_null() && uniform["residual_sway"].is_null());
}

#[test]
fn bad_shaper_input_is_refused_with_one_sentence() {
    refused(&["info", "--shaper", "zv"], "start–stop slew");
    refused(
        &[
            "info",
            "--preset",
            "stop-at-180",
            "--shaper",
            "zv",
            "--shaper-zeta",
            "1",
        ],
        "shaper damping ratio ζ = 1 is out of range",
    );
    refused(
        &[
            "info",
            "--preset",
            "stop-at-180",
            "--shaper",
            "zvd",
            "--shaper-length",
            "0",
        ],
        "shaper design length l_d = 0 m is out of range",
    );
    refused(
        &["info", "--preset", "stop-at-180", "--shaper-length", "2"],
        "belongs to an input shaper",
    );
    refused(&["info", "--shaper", "zzz"], "unknown shaper 'zzz'");
    refused(
        &["shaping", "--preset", "stop-at-180", "--shapers", "zv,foo"],
        "unknown shaper 'foo'",
    );
    refused(
        &["shaping", "--preset", "tower-crane"],
        "--ratio-from 0.5 asks for a cable of",
    );
    refused(
        &["info", "--preset", "stop-at-180", "--residual-window", "0"],
        "--residual-window = 0 s is out of range",
    );
}

/// Every display setting's row names the flags it has, and those flags
/// exist under its name (one declaration: a link key and a flag agree);
/// its older link spellings are no flag's.
#[test]
fn the_display_table_names_the_flags() {
    use clap::CommandFactory;
    let cli = slewsway::cli::Cli::command();
    for row in slewsway::settings::DISPLAY_ROWS {
        for sub in row.flag_in {
            let sc = cli
                .find_subcommand(sub)
                .unwrap_or_else(|| panic!("no subcommand {sub}"));
            let flags: Vec<&str> = sc.get_arguments().filter_map(|a| a.get_long()).collect();
            assert!(
                flags.contains(&row.key),
                "`slewsway {sub}` has no --{} (its flags: {flags:?})",
                row.key
            );
            for alias in row.aliases {
                assert!(!flags.contains(alias), "--{alias} is an old link key");
            }
        }
    }
}

/// Every display setting made invalid in every subcommand that has its flag
/// is refused: exit code 2 and a sentence naming the flag and what it allows.
#[test]
fn every_display_flag_made_invalid_is_refused() {
    use slewsway::settings::{DisplayValue, DISPLAY_ROWS};
    for row in DISPLAY_ROWS {
        let bad: Vec<String> = match row.value {
            DisplayValue::Number { min, max, .. } => vec![
                slewsway::format::round_trip(min - 1.0),
                slewsway::format::round_trip(2.0 * max + 1.0),
            ],
            _ => vec!["bogus".into()],
        };
        for sub in row.flag_in {
            for v in &bad {
                let flag = format!("--{}", row.key);
                let mut args = vec![*sub, flag.as_str(), v.as_str()];
                if *sub == "render" {
                    args.extend(["--time", "1", "--out", "/nonexistent/x.png"]);
                    if row.key == "fps" {
                        args.extend(["--frames", "2"]);
                    }
                }
                refused(&args, &flag);
                let out = slewsway().args(&args).output().unwrap();
                let err = String::from_utf8_lossy(&out.stderr);
                let allowed = row.allowed();
                let says = match row.value {
                    DisplayValue::Number { .. } => err.contains("it must be between"),
                    DisplayValue::Switch { .. } => err.contains("it must be one of on, off"),
                    DisplayValue::Choice { .. } => err.contains(&allowed),
                    DisplayValue::Plots => err.contains("the plots are tension, sway"),
                    DisplayValue::Sides { .. } => err.contains("length,width,height"),
                };
                assert!(
                    says,
                    "{args:?}: {err} does not say what it allows ({allowed})"
                );
            }
        }
    }
}

/// Every display flag, given a value other than the default, reaches what
/// the subcommand draws: `render` applies it over its defaults, `app` hands
/// it to the settings it starts with; and each row's text reads back.
#[test]
fn every_display_flag_sets_its_setting() {
    use clap::Parser;
    use slewsway::cli::{Cli, Command as Sub};
    use slewsway::settings::{DisplayValue, Settings, DISPLAY_ROWS};
    // A value of each row other than `base`'s.
    let other = |row: &slewsway::settings::DisplayRow, base: &Settings| -> String {
        let now = row.text(base);
        match row.value {
            DisplayValue::Number { min, max, .. } => {
                let v = if now == slewsway::format::sig(max, 12) {
                    min
                } else {
                    max
                };
                slewsway::format::round_trip(v)
            }
            DisplayValue::Switch { get, .. } => if get(base) { "off" } else { "on" }.into(),
            DisplayValue::Choice { names, .. } => {
                names().into_iter().find(|n| *n != now).unwrap().to_string()
            }
            DisplayValue::Plots => "tension,sway".into(),
            DisplayValue::Sides { .. } => "6,2.4,2.6".into(),
        }
    };
    for sub in ["render", "app"] {
        let base = match sub {
            "render" => slewsway::picture::defaults(),
            _ => Settings::default(),
        };
        let rows: Vec<_> = DISPLAY_ROWS
            .iter()
            .filter(|r| r.flag_in.contains(&sub))
            .collect();
        let mut args = vec!["slewsway".to_string(), sub.to_string()];
        let mut want = Vec::new();
        for row in &rows {
            let v = other(row, &base);
            args.extend([format!("--{}", row.key), v.clone()]);
            want.push((row.key, v));
        }
        if sub == "render" {
            args.extend(["--time", "1", "--frames", "2", "--out", "x"].map(String::from));
        }
        let cli = Cli::try_parse_from(&args).unwrap();
        let got = match cli.command {
            Some(Sub::Render(a)) => {
                let mut s = base.clone();
                a.display.apply(&mut s).unwrap();
                s
            }
            Some(Sub::App(a)) => a.start_up().unwrap().settings_from(base.clone()),
            _ => unreachable!(),
        };
        for (row, (key, v)) in rows.iter().zip(&want) {
            let mut expected = base.clone();
            row.read(v, &mut expected).unwrap();
            assert_eq!(row.text(&got), row.text(&expected), "{sub} --{key} {v}");
            assert_ne!(
                row.text(&got),
                row.text(&base),
                "{sub} --{key} {v} changed nothing"
            );
        }
    }
}

/// Every display setting that links carry, set to a value other than the
/// default, comes back the same through a scenario file's `[display]`
/// table and through a link.
#[test]
fn every_display_setting_round_trips_through_files_and_links() {
    use slewsway::settings::{DisplayValue, Settings, DISPLAY_ROWS};
    let d = Settings::default();
    let mut set = d.clone();
    for row in DISPLAY_ROWS.iter().filter(|r| r.in_links) {
        let v = match row.value {
            DisplayValue::Number { max, .. } => slewsway::format::round_trip(max),
            DisplayValue::Switch { get, .. } => if get(&d) { "off" } else { "on" }.into(),
            DisplayValue::Choice { names, get, .. } => names()
                .into_iter()
                .rfind(|n| *n != get(&d))
                .unwrap()
                .to_string(),
            DisplayValue::Plots => "tension,energy".into(),
            DisplayValue::Sides { .. } => "12.5,2.5,2.75".into(),
        };
        row.read(&v, &mut set).unwrap();
        assert_ne!(row.text(&set), row.text(&d), "{}", row.key);
    }
    // A file (the crane model is its top-level `crane`).
    let mut scenario = slewsway::scenario::Scenario::default();
    scenario.display = set.display_changes();
    scenario.crane = Some(set.crane);
    scenario.payload_size = set.payload_size;
    let back = slewsway::scenario::Scenario::parse(&scenario.to_toml(), "f.toml").unwrap();
    let mut from_file = d.clone();
    from_file.show_scenario(&back).unwrap();
    // A link.
    let (link, errors) =
        slewsway::share::params_from_query(&slewsway::share::query_from_state(&set));
    assert!(errors.is_empty(), "{errors:?}");
    let from_link = link.start.settings.unwrap();
    for row in DISPLAY_ROWS.iter().filter(|r| r.in_links) {
        assert_eq!(
            row.text(&from_file),
            row.text(&set),
            "{} through a file",
            row.key
        );
        assert_eq!(
            row.text(&from_link),
            row.text(&set),
            "{} through a link",
            row.key
        );
    }
}

/// A scenario's `[display]` table is what `render` and `app` start from
/// (the flags over it), and a bad key or value in it is refused with a
/// sentence naming the file and the key.
#[test]
fn a_scenarios_display_table_is_checked_and_shown() {
    use clap::Parser;
    use slewsway::cli::{Cli, Command as Sub};
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("shown.toml");
    std::fs::write(
        &file,
        "length = 0.6\n[display]\nview = \"top\"\nexaggerate = 8\ntrails = false\nplots = \"tension\"\n",
    )
    .unwrap();
    let f = file.to_str().unwrap();
    // The app starts with the file's display settings, the flags over them.
    let cli =
        Cli::try_parse_from(["slewsway", "app", "--scenario", f, "--exaggerate", "3"]).unwrap();
    let Some(Sub::App(a)) = cli.command else {
        unreachable!()
    };
    let s = a
        .start_up()
        .unwrap()
        .settings_from(slewsway::settings::Settings::default());
    assert_eq!(s.view, slewsway::choices::View::Top);
    assert_eq!(
        (s.exaggeration, s.trails, s.plots.tension, s.plots.sway),
        (3.0, false, true, false)
    );
    // The file round-trips its table.
    let scenario = slewsway::scenario::Scenario::load(&file).unwrap();
    let back = slewsway::scenario::Scenario::parse(&scenario.to_toml(), "again").unwrap();
    assert_eq!(back.display, scenario.display);
    assert_eq!(scenario.display.len(), 4);
    for (text, needle) in [
        (
            "[display]\nview = \"side\"\n",
            "[display] view = side: it must be one of inertial",
        ),
        ("[display]\nwidth = 100\n", "unknown key '[display] width'"),
        (
            "[display]\nexaggerate = 0\n",
            "[display] exaggerate = 0.0: it must be between 1 and 1000",
        ),
        (
            "[display]\nview = [1]\n",
            "[display] view must be a name, a number or true/false",
        ),
    ] {
        let bad = dir.path().join("bad.toml");
        std::fs::write(&bad, text).unwrap();
        let b = bad.to_str().unwrap();
        refused(&["app", "--scenario", b], needle);
        refused(
            &[
                "render",
                "--scenario",
                b,
                "--time",
                "1",
                "--out",
                "/nonexistent/x.png",
            ],
            needle,
        );
    }
}

/// Links written with the display table's names read back, and links in
/// the older spellings (`sway=`, `traces=`, `trace=`) still read.
#[test]
fn display_settings_read_under_their_old_link_names() {
    let (link, errors) = slewsway::share::params_from_query("sway=12&traces=off&trace=90");
    assert!(errors.is_empty(), "{errors:?}");
    let s = link.start.settings.unwrap();
    assert_eq!(
        (s.exaggeration, s.trails, s.trail_seconds),
        (12.0, false, 90.0)
    );
    let q = slewsway::share::query_from_state(&s);
    assert!(
        q.contains("exaggerate=12") && q.contains("trails=off") && q.contains("trail=90"),
        "{q}"
    );
    let (back, errors) = slewsway::share::params_from_query(&q);
    assert!(errors.is_empty(), "{errors:?}");
    assert_eq!(back.start.settings.unwrap(), s);
}

#[test]
fn bad_feedback_input_is_refused_with_one_sentence() {
    let fb = ["info", "--preset", "feedback-stop"];
    let with = |extra: &[&'static str]| -> Vec<&'static str> {
        fb.iter().copied().chain(extra.iter().copied()).collect()
    };
    for (flag, bad, words) in [
        (
            "--control-period",
            "0",
            "control period T_c = 0 s is out of range",
        ),
        (
            "--control-period",
            "11",
            "control period T_c = 11 s is out of range",
        ),
        (
            "--sensor-rate",
            "-1",
            "sensor rate f_s = -1 Hz is out of range",
        ),
        (
            "--sensor-latency",
            "11",
            "sensor latency τ = 11 s is out of range",
        ),
        (
            "--sensor-noise",
            "-0.1",
            "sensor noise σ = -0.1 m is out of range",
        ),
        ("--sensor-resolution", "nan", "sensor resolution q"),
        (
            "--sensor-seed",
            "1.5",
            "the sensor seed N = 1.5 must be a whole number",
        ),
        (
            "--gain-sway-p",
            "-1",
            "sway gain g_p = -1 1/s is out of range",
        ),
        (
            "--gain-sway-d",
            "101",
            "sway-rate gain g_d = 101 is out of range",
        ),
    ] {
        refused(&with(&["--controller", "pd", flag, bad]), words);
    }
    refused(
        &with(&["--controller", "kalman"]),
        "unknown controller 'kalman'",
    );
    refused(
        &with(&["--settle-band", "0"]),
        "--settle-band = 0 m is out of range",
    );
    refused(
        &with(&["--controller", "lqr", "--gain-sway-p", "1"]),
        "are the PD controller's gains",
    );
    // What a controller needs to act on, named.
    refused(
        &["info", "--preset", "stop-at-180", "--controller", "lqr"],
        "this crane has no trolley limits: give a [trolley] table (or --trolley-speed M/S and --trolley-accel M/S²)",
    );
    refused(
        &[
            "info",
            "--preset",
            "motor-start",
            "--controller",
            "pd",
            "--trolley-speed",
            "0.5",
            "--trolley-accel",
            "0.3",
        ],
        "which a motor drive (--drive motor) has no input for",
    );
    // A controller's detail without a controller.
    refused(
        &["info", "--preset", "paper", "--sensor-noise", "0.01"],
        "the sensor noise belongs to a feedback controller; give the controller too",
    );
    refused(
        &[
            "compare",
            "--preset",
            "feedback-stop",
            "--controllers",
            "pd,mpc",
        ],
        "--controllers: unknown name 'mpc'",
    );
}

#[test]
fn compare_tables_the_measures_of_each_run() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("compare.csv");
    stdout_of(&[
        "compare",
        "--preset",
        "feedback-stop",
        "--shapers",
        "none,zv",
        "--controllers",
        "none,lqr",
        "--out",
        out.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap(), slewsway::report::COMPARE_HEADER);
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let names: Vec<(&str, &str)> = rows.iter().map(|r| (r[0], r[1])).collect();
    assert_eq!(
        names,
        [
            ("none", "none"),
            ("none", "lqr"),
            ("zv", "none"),
            ("zv", "lqr")
        ]
    );
    // Open loop never settles in the window; the LQR does, and stops on target.
    assert_eq!(rows[0][3], "");
    let settle: f64 = rows[1][3].parse().unwrap();
    assert!(settle > 0.0 && settle < 11.0, "{settle}");
    let stop: f64 = rows[1][4].parse().unwrap();
    assert!(stop.abs() < 0.1f64.to_radians());
    // The table for a terminal has the same runs.
    let table = stdout_of(&[
        "compare",
        "--preset",
        "feedback-stop",
        "--shapers",
        "none",
        "--controllers",
        "none,pd",
    ]);
    assert_eq!(
        table.lines().filter(|l| l.contains("none")).count(),
        2,
        "{table}"
    );
    // info --json reports the measures.
    let json: serde_json::Value =
        serde_json::from_str(&stdout_of(&["info", "--preset", "feedback-stop", "--json"])).unwrap();
    assert_eq!(json["controller"], "lqr");
    assert!(json["settle_time"].as_f64().unwrap() < 11.0);
    for key in [
        "stop_error",
        "peak_sway",
        "rms_sway",
        "peak_slew_accel",
        "peak_trolley_accel",
        "peak_hoist_accel",
    ] {
        assert!(json[key].is_number(), "{key}");
    }
    assert!(json["gust_excursion"].is_null());
}

#[test]
fn shaping_along_the_rigging_and_the_hook_mass() {
    let out = stdout_of(&[
        "shaping",
        "--preset",
        "heavy-hook",
        "--axis",
        "rigging-length",
        "--shapers",
        "zvd",
        "--ratio-from",
        "0.5",
        "--ratio-to",
        "1.5",
        "--points",
        "3",
    ]);
    let rows: Vec<Vec<&str>> = out
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    let l_r: Vec<&str> = rows.iter().map(|r| r[8]).collect();
    assert_eq!(l_r, ["0.2", "0.4", "0.6000000000000001"]);
    assert!(
        rows.iter().all(|r| r[9] == "1.0" && r[2] == "0.825"),
        "{rows:?}"
    );
    refused(
        &[
            "shaping",
            "--preset",
            "shaped-stop",
            "--axis",
            "hook-mass",
            "--points",
            "3",
        ],
        "the hook-mass axis varies the hook block's mass",
    );
    refused(&["shaping", "--axis", "boom"], "unknown axis 'boom'");
}
