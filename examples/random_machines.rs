//! No slow crane: runs random valid machines of the parameter table (every
//! drive, hoist, trolley, drag and shaper; masses 0.5 kg to 20 t; booms
//! 1e-3 to 1e8 kg·m²) through `slewsway simulate` for 600 s each, and the
//! issue's slow cases, and prints how many failed, how many took over a
//! second, the median and the slowest.
//!
//! ```text
//! cargo build --release && cargo run --release --example random_machines -- [COUNT] [SEED] [THREADS]
//! ```
//! (`bash scripts/random-machines.sh` does both; COUNT 2000 unless given.)
//! THREADS runs go at once (one per core unless given); each is timed on
//! its own wall clock, so on a loaded machine the times are upper bounds.
//! A run still going after [`LIMIT_S`] is stopped and counted as failed.

#[path = "../tests/common/machines.rs"]
mod machines;

use std::io::Read;
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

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

/// A run is stopped, and counted as failed, after this long (s).
const LIMIT_S: f64 = 60.0;

/// One `simulate` run of 600 s: its wall time (s) and its failure, if any.
fn run(bin: &std::path::Path, args: &[String]) -> (f64, Option<String>) {
    let t0 = Instant::now();
    let mut child = Command::new(bin)
        .arg("simulate")
        .args(args)
        .args(["--duration", "600", "--out", "/dev/null"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("slewsway runs");
    loop {
        if let Some(status) = child.try_wait().expect("the run's status") {
            let secs = t0.elapsed().as_secs_f64();
            let mut err = String::new();
            if let Some(mut e) = child.stderr.take() {
                let _ = e.read_to_string(&mut err);
            }
            return (secs, (!status.success()).then(|| err.trim().to_string()));
        }
        if t0.elapsed().as_secs_f64() > LIMIT_S {
            let _ = child.kill();
            let _ = child.wait();
            return (LIMIT_S, Some(format!("stopped after {LIMIT_S} s")));
        }
        std::thread::sleep(Duration::from_millis(2));
    }
}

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
    let mut todo: Vec<Vec<String>> = CASES
        .iter()
        .map(|case| case.iter().map(|s| s.to_string()).collect())
        .collect();
    let (mut drawn, mut invalid) = (0u64, 0u64);
    while (todo.len() as u64) < count + CASES.len() as u64 {
        let m = machines::machine(seed, drawn);
        drawn += 1;
        // Valid machines only: a shaper on a motion without a command to
        // shape, a drive detail without a drive, … are refused by design.
        if m.scenario().params("the draw").is_err() {
            invalid += 1;
            continue;
        }
        todo.push(m.args());
    }
    // One run per core at a time; each is timed on its own.
    let next = AtomicUsize::new(0);
    let done: Mutex<Vec<(f64, String, Option<String>)>> = Mutex::new(Vec::new());
    let threads: usize = args
        .next()
        .and_then(|a| a.parse().ok())
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    std::thread::scope(|s| {
        for _ in 0..threads {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(a) = todo.get(i) else { break };
                let (secs, failure) = run(&bin, a);
                done.lock()
                    .expect("results")
                    .push((secs, a.join(" "), failure));
            });
        }
    });
    let mut runs = done.into_inner().expect("results");
    runs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let failures: Vec<_> = runs.iter().filter(|r| r.2.is_some()).collect();
    let over = runs.iter().filter(|r| r.0 > 1.0).count();
    println!(
        "{} runs of 600 s on {threads} threads ({} drawn machines refused as invalid and skipped): {} failed, {} over 1 s",
        runs.len(),
        invalid,
        failures.len(),
        over
    );
    println!("median {:.3} s", runs[runs.len() / 2].0);
    // Every run over a second (at least the five slowest).
    for (secs, line, _) in runs.iter().rev().take(over.max(5)) {
        println!("slow: {secs:.3} s: {line}");
    }
    for (_, line, f) in &failures {
        println!("failed: {line}: {}", f.as_deref().unwrap_or(""));
    }
    if !failures.is_empty() || over > 0 {
        std::process::exit(1);
    }
}
