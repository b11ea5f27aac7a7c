//! Input shaping: a 256-point sensitivity curve of one shaper, the exact
//! shaper's design, and one simulation of the same slew as their unit (the
//! issue's cases: a 5 m boom with a 10 m cable, and a 20 m boom with 30 m),
//! and the paper's crane slewing 180° without and with a hook block as
//! heavy as its load (issue 20: the double pendulum's cost against the
//! single one's, and the exact two-mode shaper's design).
//! `bash scripts/bench-ratios.sh` prints the ratios.

use criterion::{criterion_group, criterion_main, Criterion};
use slewsway::physics::antisway;
use slewsway::physics::{ExactModel, Motions, Params, ShaperKind, Shaping, SlewMotion};
use std::hint::black_box;

fn crane(radius: f64, length: f64, omega: f64, accel: f64, degrees: f64) -> Params {
    Params {
        radius,
        length,
        omega,
        motion: SlewMotion::StartStop {
            stop_angle: degrees.to_radians(),
            max_accel: accel,
        },
        ..Params::paper()
    }
}

fn bench(c: &mut Criterion) {
    let cases = [
        ("boom5_cable10", crane(5.0, 10.0, 0.1, 0.02, 90.0)),
        ("boom20_cable30", crane(20.0, 30.0, 0.15, 0.05, 120.0)),
        ("paper180", crane(0.492, 0.825, 0.2094, 0.1, 180.0)),
        (
            "paper180_heavy_hook",
            Params {
                hook_mass: 1.0,
                rigging_length: 0.4,
                ..crane(0.492, 0.825, 0.2094, 0.1, 180.0)
            },
        ),
    ];
    // The driven tower crane with a hook block and the container's drag,
    // in still air (its exact two-mode design, issue 20).
    let windy = slewsway::scenario::preset("tower-crane-wind")
        .expect("a preset")
        .params("tower-crane-wind")
        .expect("valid");
    let tower_hook = Params {
        wind: windy.wind.still(),
        ..windy
    };
    let cases = cases
        .into_iter()
        .chain([("tower_crane_hook_still_air", tower_hook)]);
    let mut g = c.benchmark_group("shaping");
    g.sample_size(10);
    for (name, p) in cases {
        // One simulation of the slew to its rest and through the window.
        let motions = Motions::unshaped(&p);
        let t_end = motions.rest_time().expect("a stop") + antisway::RESIDUAL_WINDOW;
        g.bench_function(format!("{name}/one_simulation"), |b| {
            b.iter(|| {
                let mut m = ExactModel::new(black_box(&p), motions.clone()).expect("valid");
                m.advance_to(t_end).expect("converges");
                black_box(m.sample())
            })
        });
        let exact = Params {
            shaper: Shaping::new(ShaperKind::Exact),
            ..p
        };
        let designed = antisway::exact_shaper(&exact).expect("designs");
        eprintln!(
            "{name}: exact shaper in {} iterations, |state at rest| {:.2e} m",
            designed.iterations, designed.state_norm
        );
        g.bench_function(format!("{name}/exact_design"), |b| {
            b.iter(|| black_box(antisway::exact_shaper(black_box(&exact)).expect("designs")))
        });
        let ratios = slewsway::physics::sweep::linspace(0.6, 1.5, 256);
        g.bench_function(format!("{name}/zvd_curve_256"), |b| {
            b.iter(|| {
                antisway::sensitivity(&p, ShaperKind::Zvd, black_box(&ratios), 20.0)
                    .expect("a curve")
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
