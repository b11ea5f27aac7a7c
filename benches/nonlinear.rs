//! The exact model over 1000 s of simulated time at the paper's parameters.
//!
//! Compare with scipy's solve_ivp DOP853 on the same problem:
//! `python3 benches/scipy_reference.py` (or `scripts/compare-scipy.sh` for both
//! in one run, with the ratio).

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use slewsway::physics::{NonlinearModel, Params};
use std::hint::black_box;

const SIMULATED: f64 = 1000.0;

/// Runs the model to 1000 s; returns (steps, largest |E_J − E_J(0)| over the steps).
fn run(with_drift: bool) -> (u64, f64) {
    let mut m = NonlinearModel::new(&Params::paper()).expect("paper preset is valid");
    let e0 = m.sample().jacobi;
    let mut drift: f64 = 0.0;
    if with_drift {
        let h = m.max_step();
        let n = (SIMULATED / h).ceil() as u64;
        for i in 1..=n {
            m.advance_to((i as f64 * h).min(SIMULATED))
                .expect("converges");
            drift = drift.max((m.sample().jacobi - e0).abs());
        }
    } else {
        m.advance_to(SIMULATED).expect("converges");
    }
    (m.steps(), drift)
}

fn nonlinear(c: &mut Criterion) {
    let (steps, drift) = run(true);
    let m = NonlinearModel::new(&Params::paper()).expect("valid");
    eprintln!(
        "nonlinear model, paper preset, {SIMULATED} s: {steps} steps of {:.6} s, max |E_J - E_J(0)| = {drift:.3e} m²/s²",
        m.max_step()
    );
    let mut g = c.benchmark_group("nonlinear");
    g.throughput(Throughput::Elements(steps));
    g.sample_size(30);
    g.bench_function("paper_1000s", |b| b.iter(|| black_box(run(false))));
    g.finish();
}

criterion_group!(benches, nonlinear);
criterion_main!(benches);
