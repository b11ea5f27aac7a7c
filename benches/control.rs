//! Feedback's cost (issue 21): the `feedback-stop` crane's 90° slew and 20 s
//! after it, open loop and closed by PD and by the LQR at a 20 Hz control
//! period, with the ideal sensor and with a 20 Hz camera (latency and
//! noise). The open-loop run of a rigid crane takes the paper's step, a
//! controlled one the general step (its trolley may move): the open-loop
//! run on the general step is here too, as the like-for-like baseline, and
//! both sampled on simulate's default 0.01 s grid (as the app records);
//! and ZVD open loop against ZVD under the LQR, which runs the plan's own
//! sway alongside.
//! `bash scripts/bench-ratios.sh` prints the ratios.

use criterion::{criterion_group, criterion_main, Criterion};
use slewsway::physics::params::SensorSpec;
use slewsway::physics::{antisway, ControllerKind, ExactModel, Params, ShaperKind, Shaping};
use slewsway::scenario;
use std::hint::black_box;

fn run(p: &Params, general: bool, t_end: f64) -> f64 {
    let mut m = antisway::model(p).expect("valid");
    if general {
        m = m.on_general_step();
    }
    m.advance_to(t_end).expect("converges");
    black_box(m.sample()).payload_in_world.x
}

/// The run sampled as `simulate --dt 0.01` and the app record it: advanced
/// to each k/100 s in turn.
fn run_on_grid(p: &Params, general: bool, t_end: f64) -> f64 {
    let mut m = antisway::model(p).expect("valid");
    if general {
        m = m.on_general_step();
    }
    let mut x = 0.0;
    for k in 1..=(t_end * 100.0).round() as u32 {
        m.advance_to(f64::from(k) / 100.0).expect("converges");
        x += m.sample().payload_in_world.x;
    }
    black_box(x)
}

fn bench(c: &mut Criterion) {
    let base = scenario::preset("feedback-stop")
        .and_then(|s| s.params("feedback-stop"))
        .expect("the preset");
    let with = |kind, sensor| {
        let mut p = base;
        p.control.kind = kind;
        p.control.sensor = sensor;
        p
    };
    let camera = SensorSpec {
        rate: 20.0,
        latency: 0.1,
        noise: 0.005,
        resolution: 0.0,
        seed: 1.0,
    };
    let t_end = 40.0;
    let mut g = c.benchmark_group("control");
    g.sample_size(20);
    let open = with(ControllerKind::None, SensorSpec::default());
    g.bench_function("open_loop", |b| b.iter(|| run(&open, false, t_end)));
    g.bench_function("open_loop_general_step", |b| {
        b.iter(|| run(&open, true, t_end))
    });
    for (name, kind, sensor) in [
        ("pd_20hz", ControllerKind::Pd, SensorSpec::default()),
        ("lqr_20hz", ControllerKind::Lqr, SensorSpec::default()),
        ("lqr_20hz_camera", ControllerKind::Lqr, camera),
    ] {
        let p = with(kind, sensor);
        g.bench_function(name, |b| b.iter(|| run(&p, false, t_end)));
    }
    // On top of ZVD (its plan 11 s longer): the feedback follows the plan's
    // own sway, a second model of the crane run alongside.
    let zvd = |kind| {
        let mut p = with(kind, SensorSpec::default());
        p.shaper = Shaping::new(ShaperKind::Zvd);
        p
    };
    let (zvd_open, zvd_lqr) = (zvd(ControllerKind::None), zvd(ControllerKind::Lqr));
    g.bench_function("zvd_open_loop", |b| {
        b.iter(|| run(&zvd_open, false, t_end + 11.0))
    });
    g.bench_function("zvd_lqr_20hz", |b| {
        b.iter(|| run(&zvd_lqr, false, t_end + 11.0))
    });
    // As a user sees it: the output grid of 0.01 s (simulate's default dt,
    // the app's recording).
    let lqr = with(ControllerKind::Lqr, SensorSpec::default());
    g.bench_function("open_loop_grid_100hz", |b| {
        b.iter(|| run_on_grid(&open, false, t_end))
    });
    g.bench_function("open_loop_general_step_grid_100hz", |b| {
        b.iter(|| run_on_grid(&open, true, t_end))
    });
    g.bench_function("lqr_20hz_grid_100hz", |b| {
        b.iter(|| run_on_grid(&lqr, false, t_end))
    });
    g.finish();
    // What the steps were: the controlled run's against the open loop's.
    let steps = |p: &Params, general: bool| {
        let mut m: ExactModel = antisway::model(p).expect("valid");
        if general {
            m = m.on_general_step();
        }
        m.advance_to(t_end).expect("converges");
        m.steps()
    };
    let grid_steps = |p: &Params, general: bool| {
        let mut m: ExactModel = antisway::model(p).expect("valid");
        if general {
            m = m.on_general_step();
        }
        for k in 1..=(t_end * 100.0).round() as u32 {
            m.advance_to(f64::from(k) / 100.0).expect("converges");
        }
        m.steps()
    };
    eprintln!(
        "steps to {t_end} s: open loop {}, on the general step {}, LQR {}; \
         on the 0.01 s grid: open loop {}, on the general step {}, LQR {}",
        steps(&open, false),
        steps(&open, true),
        steps(&lqr, false),
        grid_steps(&open, false),
        grid_steps(&open, true),
        grid_steps(&lqr, false),
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
