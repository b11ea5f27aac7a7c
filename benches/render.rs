//! Headless frames at 1280×720 (render + readback), on whatever adapter wgpu
//! picks (lavapipe on a machine without a GPU):
//!
//! * `full_scene` (the paper's preset at t = 30 s, both paths, labels) against
//!   `clear_only` (the same target, nothing drawn) — target: at most 3×;
//! * trails of 1,000 against 100,000 points — target: at most 1.2×, because
//!   trails stay on the GPU and only new points are uploaded;
//! * `tower_crane` (the tower-crane preset drawn as a tower crane: lattice,
//!   cab, counterweight, hook block, container) against `tower_preset_as_lab`
//!   (the same run, the lab crane's post and beam) — target: at most 2.5×;
//! * `trail_100k_appending`: 100,000 points plus one new point per frame (the
//!   app's steady state: one small upload each frame).
//!
//! Each is measured with MSAA (4× where the adapter has it, as the app and
//! `slewsway render` draw) and without (the deterministic mode of the tests).
//!
//! The measure is the CPU time of the whole process, all threads (lavapipe
//! renders on worker threads), read from `/proc/self/task/*/schedstat`: on a
//! shared machine wall-clock time mostly measures the neighbours. Where that
//! file does not exist (not Linux) it falls back to wall-clock time.
//! `RENDER_BENCH_WALL=1` forces wall-clock time.

use criterion::measurement::{Measurement, ValueFormatter};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use slewsway::choices::{CraneModel, View};
use slewsway::physics::{ModelKind, Models, Params, Sample};
use slewsway::render::{GpuContext, HeadlessTarget, Renderer, Scene, TARGET_FORMAT};
use slewsway::scene::{self, PayloadTrail, SceneOptions};
use slewsway::sim::{self, TimeGrid};
use std::hint::black_box;

const SIZE: [u32; 2] = [1280, 720];

/// CPU time of every thread of this process, ns (None where unreadable).
fn process_cpu_ns() -> Option<f64> {
    let mut total = 0.0;
    for task in std::fs::read_dir("/proc/self/task").ok()? {
        let stat = std::fs::read_to_string(task.ok()?.path().join("schedstat")).ok()?;
        total += stat.split_whitespace().next()?.parse::<f64>().ok()?;
    }
    Some(total)
}

/// Process CPU time (or wall-clock time, see the module comment), ns.
struct CpuTime {
    wall: bool,
}

impl CpuTime {
    fn new() -> Self {
        let forced = std::env::var_os("RENDER_BENCH_WALL").is_some_and(|v| v == "1");
        CpuTime {
            wall: forced || process_cpu_ns().is_none(),
        }
    }

    fn now(&self, since: std::time::Instant) -> f64 {
        match (self.wall, process_cpu_ns()) {
            (false, Some(ns)) => ns,
            _ => since.elapsed().as_nanos() as f64,
        }
    }
}

impl Measurement for CpuTime {
    type Intermediate = (std::time::Instant, f64);
    type Value = f64;

    fn start(&self) -> Self::Intermediate {
        let t = std::time::Instant::now();
        (t, self.now(t))
    }
    fn end(&self, (t, start): Self::Intermediate) -> f64 {
        self.now(t) - start
    }
    fn add(&self, a: &f64, b: &f64) -> f64 {
        a + b
    }
    fn zero(&self) -> f64 {
        0.0
    }
    fn to_f64(&self, v: &f64) -> f64 {
        *v
    }
    fn formatter(&self) -> &dyn ValueFormatter {
        self
    }
}

impl ValueFormatter for CpuTime {
    fn scale_values(&self, typical_ns: f64, values: &mut [f64]) -> &'static str {
        let (factor, unit) = match (typical_ns, self.wall) {
            (t, true) if t >= 1e6 => (1e-6, "ms"),
            (t, false) if t >= 1e6 => (1e-6, "ms CPU"),
            (_, true) => (1e-3, "µs"),
            (_, false) => (1e-3, "µs CPU"),
        };
        for v in values {
            *v *= factor;
        }
        unit
    }
    fn scale_throughputs(
        &self,
        _typical: f64,
        _t: &Throughput,
        _values: &mut [f64],
    ) -> &'static str {
        ""
    }
    fn scale_for_machines(&self, _values: &mut [f64]) -> &'static str {
        "ns"
    }
}

fn samples(duration: f64) -> Vec<Sample> {
    let params = Params::paper();
    let grid = TimeGrid::new(duration, 0.01).expect("valid grid");
    sim::run(ModelKind::Exact, &params, &grid).expect("paper preset runs")
}

fn track(samples: &[Sample]) -> PayloadTrail {
    let mut t = PayloadTrail::new(ModelKind::Exact, Models::Exact);
    for s in samples {
        t.push(s);
    }
    t
}

fn options(tracks: &[PayloadTrail], t: f64) -> SceneOptions {
    let params = Params::paper();
    SceneOptions {
        rig: scene::default_rig(View::Inertial, &params, t, tracks, SIZE, 1.0),
        size: SIZE,
        absolute_paths: true,
        relative_paths: true,
        exaggeration: 1.0,
        labels: true,
        zone: None,
        crane: CraneModel::Auto,
        payload_size: None,
        annotate: false,
    }
}

fn frame(ctx: &GpuContext, renderer: &mut Renderer, target: &HeadlessTarget, scene: &Scene) {
    let image = renderer
        .render_to_image(&ctx.device, &ctx.queue, target, scene)
        .expect("frame reads back");
    black_box(image);
}

fn render(c: &mut Criterion<CpuTime>) {
    let ctx = match GpuContext::headless() {
        Ok(ctx) => ctx,
        Err(e) => panic!("the render benchmark needs a graphics adapter: {e}"),
    };
    eprintln!("adapter: {}", ctx.adapter_description());
    let params = Params::paper();
    let target = HeadlessTarget::new(&ctx.device, SIZE);
    let short = samples(10.0);
    let long = samples(1000.0);
    let thirty = samples(30.0);
    let full = [track(&thirty)];
    let t1k = [track(&short[..1000])];
    let t100k = [track(&long[..100_000])];
    let tower = slewsway::scenario::preset("tower-crane")
        .and_then(|s| s.params("tower-crane"))
        .expect("the tower-crane preset");
    let tower_track = {
        let grid = TimeGrid::new(30.0, 0.01).expect("valid grid");
        [track(
            &sim::run(ModelKind::Exact, &tower, &grid).expect("tower crane runs"),
        )]
    };

    for samples_per_pixel in [ctx.msaa_sample_count(TARGET_FORMAT), 1] {
        let mut renderer = Renderer::new(&ctx.device, TARGET_FORMAT, samples_per_pixel);
        let mut g = c.benchmark_group(format!("render_1280x720_msaa{samples_per_pixel}"));
        g.sample_size(20);

        let full_scene = scene::build_scene(&params, 30.0, &full, &options(&full, 30.0));
        let clear = Scene::empty(full_scene.camera, full_scene.background);
        g.bench_function("clear_only", |b| {
            b.iter(|| frame(&ctx, &mut renderer, &target, &clear))
        });
        g.bench_function("full_scene", |b| {
            b.iter(|| frame(&ctx, &mut renderer, &target, &full_scene))
        });

        // The tower crane (its lattice, cab, counterweight, hook block and
        // container) against the same run drawn as the lab crane.
        for (name, model) in [
            ("tower_preset_as_lab", CraneModel::Lab),
            ("tower_crane", CraneModel::Tower),
        ] {
            let opts = SceneOptions {
                rig: scene::default_rig(View::Inertial, &tower, 30.0, &tower_track, SIZE, 1.0),
                crane: model,
                ..options(&tower_track, 30.0)
            };
            let s = scene::build_scene(&tower, 30.0, &tower_track, &opts);
            g.bench_function(name, |b| b.iter(|| frame(&ctx, &mut renderer, &target, &s)));
        }

        for (name, tracks, t) in [("trail_1k", &t1k, 10.0), ("trail_100k", &t100k, 1000.0)] {
            let s = scene::build_scene(&params, t, tracks, &options(tracks, t));
            g.bench_function(name, |b| b.iter(|| frame(&ctx, &mut renderer, &target, &s)));
        }

        // Growing by one point per frame from 100k: the tail upload is the only extra.
        let mut growing = track(&long[..100_000]);
        let rig = options(std::slice::from_ref(&growing), 1000.0);
        let mut next = 100_000;
        g.bench_function("trail_100k_appending", |b| {
            b.iter(|| {
                if next < long.len() {
                    growing.push(&long[next]);
                    next += 1;
                }
                let tracks = std::slice::from_ref(&growing);
                let s = scene::build_scene(&params, long[next - 1].t, tracks, &rig);
                frame(&ctx, &mut renderer, &target, &s);
            })
        });
        g.finish();
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().with_measurement(CpuTime::new());
    targets = render
}
criterion_main!(benches);
