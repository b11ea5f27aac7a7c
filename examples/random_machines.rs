//! No slow crane: runs random valid machines of the parameter table (every
//! drive, hoist, trolley, drag and shaper; masses 0.5 kg to 20 t; booms
//! 1e-3 to 1e8 kg·m²) through `slewsway simulate` for 600 s each, and the
//! issue's slow cases, and prints how many failed, how many took over a
//! second, the median and the slowest.
//!
//! ```text
//! cargo build --release && cargo run --release --example random_machines -- [COUNT] [SEED]
//! ```
//! (`bash scripts/random-machines.sh` does both; COUNT 2000 unless given.)

#[path = "../tests/common/machines.rs"]
mod machines;

use std::process::Command;
use std::time::Instant;

/// The slow and refused cases found on 2026-12-18 (issue 19).
const CASES: &[&[&str]] = &[
    &[
        "--preset",
        "paper",
        "--length",
        "10.2775",
        "--omega",
        "0.63573",
        "--mass",
        "25083.6",
        "--stop-angle",
        "2.8621",
        "--trolley-to",
        "6.56",
        "--trolley-speed",
        "1.28369",
        "--drive",
        "speed",
        "--boom-inertia",
        "13.3008",
        "--stall-torque",
        "195.5",
        "--friction",
        "22.7145",
        "--torque-limit",
        "0.0237423",
    ],
    &[
        "--preset",
        "motor-start",
        "--mass",
        "17786.9",
        "--stop-angle",
        "1.92578",
        "--trolley-to",
        "2.56351",
    ],
    &[
        "--preset",
        "tower-crane-shaped",
        "--hoist-to",
        "0.522552",
        "--trolley-to",
        "28.4009",
    ],
    // A light boom with a strong motor, a stiff speed loop (once refused).
    &[
        "--preset",
        "motor-start",
        "--boom-inertia",
        "0.001",
        "--stall-torque",
        "1e5",
    ],
    &[
        "--preset",
        "tower-crane",
        "--drive",
        "speed",
        "--boom-inertia",
        "1e3",
        "--gain-p",
        "1e8",
        "--torque-limit",
        "1e7",
    ],
];

fn main() {
    let mut args = std::env::args().skip(1);
    let count: u64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(2000);
    let seed: u64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(19);
    let exe = std::env::current_exe().expect("an executable");
    let bin = exe
        .parent()
        .and_then(|p| p.parent())
        .map(|p| p.join("slewsway"))
        .expect("target/release/slewsway");
    let mut runs: Vec<(f64, String)> = Vec::new();
    let mut failures = Vec::new();
    let run = |a: Vec<String>, runs: &mut Vec<(f64, String)>, failures: &mut Vec<String>| {
        let t0 = Instant::now();
        let out = Command::new(&bin)
            .arg("simulate")
            .args(&a)
            .args(["--duration", "600", "--out", "/dev/null"])
            .output()
            .expect("slewsway runs");
        let secs = t0.elapsed().as_secs_f64();
        let line = a.join(" ");
        if !out.status.success() {
            failures.push(format!(
                "{line}: {}",
                String::from_utf8_lossy(&out.stderr).trim()
            ));
        }
        runs.push((secs, line));
    };
    for case in CASES {
        run(
            case.iter().map(|s| s.to_string()).collect(),
            &mut runs,
            &mut failures,
        );
    }
    let (mut drawn, mut invalid) = (0u64, 0u64);
    while (runs.len() as u64) < count + CASES.len() as u64 {
        let m = machines::machine(seed, drawn);
        drawn += 1;
        // Valid machines only: a shaper on a motion without a command to
        // shape, a drive detail without a drive, … are refused by design.
        if m.scenario().params("the draw").is_err() {
            invalid += 1;
            continue;
        }
        run(m.args(), &mut runs, &mut failures);
    }
    runs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let over = runs.iter().filter(|r| r.0 > 1.0).count();
    println!(
        "{} runs of 600 s ({} drawn machines refused as invalid and skipped): {} failed, {} over 1 s",
        runs.len(),
        invalid,
        failures.len(),
        over
    );
    println!("median {:.3} s", runs[runs.len() / 2].0);
    for (secs, line) in runs.iter().rev().take(5) {
        println!("slow: {secs:.3} s: {line}");
    }
    for f in &failures {
        println!("failed: {f}");
    }
    if !failures.is_empty() || over > 0 {
        std::process::exit(1);
    }
}
