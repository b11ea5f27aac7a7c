//! The exact model over 1000 s of simulated time at the paper's parameters,
//! at its default step and at half of it (more accurate than scipy's DOP853 at
//! rtol 1e-10, whose end point is about 4e-10 m off).
//!
//! Compare with scipy's solve_ivp DOP853 on the same problem in one run:
//! `bash scripts/compare-scipy.sh` (runs this benchmark and
//! `benches/scipy_reference.py`, prints the ratios).

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use slewsway::physics::{NonlinearModel, Params};
use std::hint::black_box;

const SIMULATED: f64 = 1000.0;

fn model(step_factor: f64) -> NonlinearModel {
    let m = NonlinearModel::new(&Params::paper()).expect("the paper preset is valid");
    let h = m.max_step() * step_factor;
    m.with_max_step(h)
}

/// Steps, largest |E_J − E_J(0)| over the steps (m²/s²), largest cable length
/// error (m), final payload position in the boom frame.
fn checked_run(step_factor: f64) -> (u64, f64, f64, glam::DVec3) {
    let mut m = model(step_factor);
    let l = m.params().length;
    let e0 = m.sample().jacobi;
    let (mut drift, mut length_error): (f64, f64) = (0.0, 0.0);
    let h = m.max_step();
    let n = (SIMULATED / h).ceil() as u64;
    for i in 1..=n {
        m.advance_to((i as f64 * h).min(SIMULATED))
            .expect("converges");
        drift = drift.max((m.sample().jacobi - e0).abs());
        length_error = length_error.max((m.cable().length() - 1.0).abs() * l);
    }
    (m.steps(), drift, length_error, m.sample().payload_in_boom)
}

fn nonlinear(c: &mut Criterion) {
    let reference = {
        let mut m = model(1.0 / 16.0);
        m.advance_to(SIMULATED).expect("converges");
        m.sample().payload_in_boom
    };
    // For scripts/compare-scipy.sh: the reference end point, to judge scipy's accuracy.
    let dir = std::path::Path::new("target/criterion/nonlinear");
    if std::fs::create_dir_all(dir).is_ok() {
        let json = format!(
            "[{:?}, {:?}, {:?}]\n",
            reference.x, reference.y, reference.z
        );
        let _ = std::fs::write(dir.join("reference_end.json"), json);
    }
    let mut g = c.benchmark_group("nonlinear");
    g.sample_size(30);
    for (name, factor) in [("paper_1000s", 1.0), ("paper_1000s_half_step", 0.5)] {
        let (steps, drift, length_error, end) = checked_run(factor);
        eprintln!(
            "{name}: {steps} steps of {:.6} s; max |E_J - E_J(0)| = {drift:.3e} m²/s²; \
             max cable length error = {length_error:.3e} m; position error at 1000 s vs step/16 = {:.3e} m",
            model(factor).max_step(),
            (end - reference).length()
        );
        g.throughput(Throughput::Elements(steps));
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut m = model(factor);
                m.advance_to(black_box(SIMULATED)).expect("converges");
                black_box(m.sample())
            })
        });
    }
    g.finish();
}

/// The amplitude–frequency characteristic: 256 sweep points of 60 s each,
/// exact and linear, on all cores (the README's "well under a second" is this
/// benchmark's figure, not a timed test).
fn sweep_256(c: &mut Criterion) {
    use slewsway::physics::sweep::{linspace, sweep, SweepVariable};
    let omegas = linspace(0.02, 3.0, 256);
    let models = slewsway::physics::Models::Both;
    let mut g = c.benchmark_group("sweep");
    g.sample_size(10);
    g.bench_function("omega_256_points_60s", |b| {
        b.iter(|| {
            sweep(
                &Params::paper(),
                SweepVariable::Omega,
                &omegas,
                60.0,
                models,
            )
            .expect("valid sweep")
        })
    });
    g.finish();
}

criterion_group!(benches, nonlinear, sweep_256);
criterion_main!(benches);
