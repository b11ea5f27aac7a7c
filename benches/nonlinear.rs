//! The exact model over 1000 s of simulated time at the paper's parameters,
//! at its default step and at half of it (more accurate than scipy's DOP853 at
//! rtol 1e-10, whose end point is about 4e-10 m off).
//!
//! Also: the driven boom with a hoist against the plain crane (`machine`),
//! the compiled peer at equal accuracy (`peer`), and the hook block's and
//! the wind's cost on the tower crane (`hook_wind`).
//!
//! Compare with scipy's solve_ivp DOP853 on the same problem in one run:
//! `bash scripts/compare-scipy.sh` (runs this benchmark and
//! `benches/scipy_reference.py`, prints the ratios).

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use slewsway::physics::antisway;
use slewsway::physics::{ExactModel, Params};
use std::hint::black_box;

const SIMULATED: f64 = 1000.0;

fn model(step_factor: f64) -> ExactModel {
    let m = antisway::model(&Params::paper()).expect("the paper preset is valid");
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

/// The paper's problem in the formulation of `benches/scipy_reference.py`:
/// state (u, Ω) in boom axes, uniform slew, for `ode_solvers`' Dop853.
struct PaperRhs;

type State = ode_solvers::SVector<f64, 6>;

const R: f64 = 0.492;
const L: f64 = 0.825;
const G: f64 = 9.81;
const OMEGA: f64 = std::f64::consts::TAU / 30.0;

fn jacobi(y: &State) -> f64 {
    let u = glam::DVec3::new(y[0], y[1], y[2]);
    let w = glam::DVec3::new(y[3], y[4], y[5]);
    let v = L * w.cross(u);
    let p = glam::DVec3::new(L * u.x, R + L * u.y, L * u.z);
    0.5 * v.length_squared() + G * p.z - 0.5 * OMEGA * OMEGA * (p.x * p.x + p.y * p.y)
}

impl ode_solvers::System<f64, State> for PaperRhs {
    fn system(&self, _t: f64, y: &State, dy: &mut State) {
        let u = glam::DVec3::new(y[0], y[1], y[2]);
        let w = glam::DVec3::new(y[3], y[4], y[5]);
        let du = w.cross(u);
        // a / l: gravity, centrifugal and Coriolis in the boom frame.
        let w2 = OMEGA * OMEGA;
        let a = glam::DVec3::new(
            w2 * u.x + 2.0 * OMEGA * du.y,
            w2 * (R / L + u.y) - 2.0 * OMEGA * du.x,
            -G / L,
        );
        let dw = u.cross(a);
        *dy = State::from([du.x, du.y, du.z, dw.x, dw.y, dw.z]);
    }
}

/// The same system, keeping the largest |E_J − E_J(0)| over the accepted
/// steps (outside the timed runs).
struct Tracked {
    e0: f64,
    drift: f64,
}

impl ode_solvers::System<f64, State> for &mut Tracked {
    fn system(&self, t: f64, y: &State, dy: &mut State) {
        PaperRhs.system(t, y, dy)
    }

    fn solout(&mut self, _t: f64, y: &State, _dy: &State) -> bool {
        self.drift = self.drift.max((jacobi(y) - self.e0).abs());
        false
    }
}

fn initial_state() -> State {
    State::from([0.0, 0.0, -1.0, 0.0, -OMEGA * R / L, 0.0])
}

/// Dop853 on `system` over 1000 s at `rtol` (atol = rtol / 100), with its
/// defaults but for the step count: (RHS evaluations, final state).
///
/// The output is sparse (every accepted step): ode_solvers 0.6.2's dense
/// output extrapolates its last point wrongly when x_end falls inside a
/// step's interpolation interval, and `solout` is handed the last output
/// point, so only sparse output gives the true states.
fn dop853<F: ode_solvers::System<f64, State>>(system: F, rtol: f64) -> (u32, State) {
    let mut solver = ode_solvers::Dop853::from_param(
        system,
        0.0,
        SIMULATED,
        0.0,
        initial_state(),
        rtol,
        rtol * 1e-2,
        0.9,
        0.0,
        0.333,
        6.0,
        SIMULATED,
        0.0,
        10_000_000,
        1000,
        ode_solvers::OutputType::Sparse,
    );
    let stats = solver
        .integrate()
        .expect("Dop853 integrates the paper's problem");
    (
        stats.num_eval,
        *solver.y_out().last().expect("an end point"),
    )
}

/// Dop853's largest Jacobi drift over 1000 s at `rtol`, m²/s².
fn drift_of(rtol: f64) -> f64 {
    let mut tracked = Tracked {
        e0: jacobi(&initial_state()),
        drift: 0.0,
    };
    dop853(&mut tracked, rtol);
    tracked.drift
}

/// The compiled peer: the same right-hand side integrated by `ode_solvers`'
/// Dop853 at the loosest tolerance whose Jacobi drift is no larger than
/// slewsway's at its default step, next to slewsway on the same problem.
/// Dop853's drift has a round-off floor (about 4e-14 m²/s² here) above
/// slewsway's 1.6e-14, so where no tolerance reaches slewsway's drift the
/// peer runs at the loosest one that reaches its own floor (within 1.5× of
/// the smallest drift of the ladder). It also runs at scipy's rtol 1e-10.
/// `bash scripts/bench-ratios.sh` prints the ratios of this run.
fn compiled_peer(c: &mut Criterion) {
    let (_, slewsway_drift, _, _) = checked_run(1.0);
    let ladder: Vec<(f64, f64)> = [
        1e-9, 3e-10, 1e-10, 3e-11, 1e-11, 3e-12, 1e-12, 3e-13, 1e-13, 3e-14, 1e-14,
    ]
    .iter()
    .map(|&rtol| (rtol, drift_of(rtol)))
    .collect();
    let floor = ladder.iter().map(|r| r.1).fold(f64::INFINITY, f64::min);
    let bar = slewsway_drift.max(1.5 * floor);
    let rtol = ladder.iter().find(|r| r.1 <= bar).map_or(1e-14, |r| r.0);
    for (tol, drift) in &ladder {
        eprintln!("peer: Dop853 at rtol {tol:e}: Jacobi drift {drift:.3e} m²/s²");
    }
    for tol in [rtol, 1e-10] {
        let (evals, end) = dop853(PaperRhs, tol);
        eprintln!(
            "peer: ode_solvers Dop853 at rtol {tol:e}: {evals} RHS evaluations, max |E_J - E_J(0)| = {:.3e} \
             (slewsway at its default step: {slewsway_drift:.3e}); |u| - 1 at the end = {:.1e}",
            drift_of(tol),
            (end.fixed_rows::<3>(0).norm() - 1.0)
        );
    }
    let mut g = c.benchmark_group("peer");
    g.sample_size(20);
    g.bench_function("ode_solvers_dop853_1000s", |b| {
        b.iter(|| black_box(dop853(PaperRhs, black_box(rtol)).1))
    });
    g.bench_function("ode_solvers_dop853_rtol_1e-10_1000s", |b| {
        b.iter(|| black_box(dop853(PaperRhs, black_box(1e-10)).1))
    });
    g.bench_function("slewsway_1000s", |b| {
        b.iter(|| {
            let mut m = model(1.0);
            m.advance_to(black_box(SIMULATED)).expect("converges");
            black_box(m.sample())
        })
    });
    g.finish();
}

/// The crane as a machine: 100 s of the motor-start preset (a boom driven
/// through its inertia, eq 8) hoisting in from 0.825 m to 0.6 m, against
/// 100 s of the plain paper crane: the cost per simulated second of the
/// general step with a driven boom, relative to the paper's step.
fn machine(c: &mut Criterion) {
    let scenario = slewsway::scenario::preset("motor-start").expect("a preset");
    let mut driven = scenario.params("motor-start").expect("valid");
    driven.hoist = Some(slewsway::physics::Move {
        target: 0.6,
        start: 2.0,
        speed: 0.05,
        accel: 0.1,
    });
    let plain = Params::paper();
    let mut g = c.benchmark_group("machine");
    g.sample_size(20);
    // The general step on the plain crane splits the ratio into the cost of
    // a general step and the number of steps.
    let general = antisway::model(&plain)
        .map(ExactModel::on_general_step)
        .expect("valid");
    for (name, m) in [
        ("plain_100s", antisway::model(&plain).expect("valid")),
        ("plain_general_step_100s", general),
        (
            "driven_hoist_100s",
            antisway::model(&driven).expect("valid"),
        ),
    ] {
        bench_run(&mut g, name, m, 100.0);
    }
    g.finish();
}

/// Prints `m`'s default step, its steps to `t_end` (s) and its energy
/// residual there, then benches the run of a copy of it to `t_end`.
fn bench_run(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    name: &str,
    m: ExactModel,
    t_end: f64,
) {
    let mut probe = m.clone();
    probe.advance_to(t_end).expect("converges");
    eprintln!(
        "{name}: default step {:.6} s, {} steps; energy residual at {t_end} s {:.2e} J",
        m.max_step(),
        probe.steps(),
        probe.sample().energy_residual.unwrap_or(0.0)
    );
    g.bench_function(name, |b| {
        b.iter(|| {
            let mut m = m.clone();
            m.advance_to(black_box(t_end)).expect("converges");
            black_box(m.sample())
        })
    });
}

/// The crane of `params` following `motions` as a system for Dop853: the
/// state (u, Ω) on a prescribed slew, (u, Ω, φ, φ̇, ∫ rate error) for a
/// driven boom (the same equations as the general step, from
/// `slewsway::physics::dynamics`).
struct CraneRhs {
    params: Params,
    motions: slewsway::physics::Motions,
    driven: Option<slewsway::physics::dynamics::Driven>,
}

type Driven9 = ode_solvers::SVector<f64, 9>;

impl ode_solvers::System<f64, Driven9> for &CraneRhs {
    fn system(&self, t: f64, y: &Driven9, dy: &mut Driven9) {
        let p = &self.params;
        let u = glam::DVec3::new(y[0], y[1], y[2]);
        let w = glam::DVec3::new(y[3], y[4], y[5]);
        let mut k = self.motions.at(t);
        let du = w.cross(u);
        let (dw, accel, reference) = match &self.driven {
            Some(d) => {
                k.slew = slewsway::physics::MoveState {
                    value: y[6],
                    rate: y[7],
                    accel: 0.0,
                };
                let torque = d.drive_torque(t, y[7], y[8]) - d.friction_torque(y[7]);
                let (dw, accel) = d.rates(
                    torque,
                    &k,
                    p.gravity,
                    p.drag,
                    &slewsway::physics::air::Air::STILL,
                    u,
                    w,
                );
                (dw, accel, d.reference.state(t).rate)
            }
            None => (
                slewsway::physics::dynamics::spin_rate(
                    &k,
                    p.gravity,
                    p.drag,
                    &slewsway::physics::air::Air::STILL,
                    u,
                    w,
                ),
                0.0,
                0.0,
            ),
        };
        *dy = Driven9::from([
            du.x,
            du.y,
            du.z,
            dw.x,
            dw.y,
            dw.z,
            y[7],
            accel,
            reference - y[7],
        ]);
    }
}

impl CraneRhs {
    fn new(params: &Params) -> Self {
        let motions = slewsway::physics::antisway::planned(params).expect("valid");
        CraneRhs {
            params: *params,
            driven: slewsway::physics::dynamics::Driven::new(params, &motions),
            motions,
        }
    }

    /// Dop853 from t = 0 to `end` at `rtol`, restarted at each corner of the
    /// motions: (RHS evaluations, the payload in the boom frame at `end`);
    /// `None` where Dop853 gives up (its stiffness detection, on a loose
    /// tolerance of the driven boom).
    fn dop853(&self, end: f64, rtol: f64) -> Option<(u32, glam::DVec3)> {
        let p = &self.params;
        let mut y = Driven9::from([0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        if self.driven.is_none() {
            y[4] = -self.motions.at(0.0).slew.rate * p.radius / p.length;
        }
        let mut corners: Vec<f64> = self.motions.breakpoints();
        corners.retain(|&b| b > 0.0 && b < end);
        corners.push(end);
        let (mut t, mut evals) = (0.0, 0);
        for next in corners {
            let mut solver = ode_solvers::Dop853::from_param(
                self,
                t,
                next,
                0.0,
                y,
                rtol,
                rtol * 1e-2,
                0.9,
                0.0,
                0.333,
                6.0,
                next - t,
                0.0,
                10_000_000,
                // Its stiffness test off: on the driven boom it stops at
                // every tolerance of the ladder; counted is what the steps cost.
                u32::MAX,
                ode_solvers::OutputType::Sparse,
            );
            let stats = solver.integrate().ok()?;
            evals += stats.num_eval;
            y = *solver.y_out().last().expect("an end point");
            t = next;
        }
        let l = self.motions.at(end).length.value;
        Some((
            evals,
            glam::DVec3::new(l * y[0], l * y[1], l * (1.0 + y[2])),
        ))
    }
}

/// The compiled peer at equal position error: slewsway at its default step
/// and Dop853 at the loosest tolerance (of a ladder) whose final payload
/// position is no further from a reference run (slewsway at 1/8 of the
/// step) than slewsway's, on the paper's crane over 1000 s and on the
/// driven, hoisting motor-start case over 100 s.
fn peer_at_equal_error(c: &mut Criterion) {
    let mut driven = slewsway::scenario::preset("motor-start")
        .expect("a preset")
        .params("motor-start")
        .expect("valid");
    driven.hoist = Some(slewsway::physics::Move {
        target: 0.6,
        start: 2.0,
        speed: 0.05,
        accel: 0.1,
    });
    let mut g = c.benchmark_group("peer_position");
    g.sample_size(10);
    for (name, params, end) in [
        ("paper_1000s", Params::paper(), 1000.0),
        ("driven_hoist_100s", driven, 100.0),
    ] {
        let run = |factor: f64| {
            let m = slewsway::physics::antisway::model(&params).expect("valid");
            let h = m.max_step() * factor;
            let mut m = m.with_max_step(h);
            m.advance_to(end).expect("converges");
            m.sample().payload_in_boom
        };
        let reference = run(1.0 / 8.0);
        let ours = (run(1.0) - reference).length();
        let rhs = CraneRhs::new(&params);
        let ladder: Vec<(f64, f64, u32)> = [
            1e-8, 3e-9, 1e-9, 3e-10, 1e-10, 3e-11, 1e-11, 3e-12, 1e-12, 3e-13, 1e-13,
        ]
        .iter()
        .filter_map(|&rtol| {
            let Some((evals, end_point)) = rhs.dop853(end, rtol) else {
                eprintln!(
                    "peer_position {name}: Dop853 at rtol {rtol:e} gave up (stiffness detected)"
                );
                return None;
            };
            Some((rtol, (end_point - reference).length(), evals))
        })
        .collect();
        for (tol, err, evals) in &ladder {
            eprintln!("peer_position {name}: Dop853 at rtol {tol:e}: position error {err:.3e} m, {evals} RHS evaluations");
        }
        let (rtol, err, _) = *ladder.iter().find(|r| r.1 <= ours).unwrap_or_else(|| {
            ladder
                .iter()
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .expect("a ladder")
        });
        eprintln!(
            "peer_position {name}: slewsway position error {ours:.3e} m at its default step; Dop853 at rtol {rtol:e}: {err:.3e} m"
        );
        g.bench_function(format!("{name}/ode_solvers_dop853"), |b| {
            b.iter(|| black_box(rhs.dop853(end, black_box(rtol)).map(|r| r.1)))
        });
        g.bench_function(format!("{name}/slewsway"), |b| {
            b.iter(|| black_box(run(1.0)))
        });
    }
    g.finish();
}

/// The hook block's and the wind's cost (issue 20): `tower-crane-wind`'s
/// driven 90° slew with its container for 120 s (the gust at 60–70 s),
/// each at its default step, with and without the hook block and in its
/// wind or in still air (the same container's drag: every case takes the
/// general step).
fn hook_wind(c: &mut Criterion) {
    let tower = slewsway::scenario::preset("tower-crane-wind")
        .and_then(|s| s.params("tower-crane-wind"))
        .expect("a preset");
    let single = Params {
        hook_mass: 0.0,
        rigging_length: 0.0,
        ..tower
    };
    let still = |p: Params| Params {
        wind: p.wind.still(),
        ..p
    };
    let mut g = c.benchmark_group("hook_wind");
    g.sample_size(20);
    for (name, p) in [
        ("single_still_120s", still(single)),
        ("single_wind_120s", single),
        ("double_still_120s", still(tower)),
        ("double_wind_120s", tower),
    ] {
        bench_run(&mut g, name, antisway::model(&p).expect("valid"), 120.0);
    }
    g.finish();
}

criterion_group!(
    benches,
    nonlinear,
    sweep_256,
    compiled_peer,
    machine,
    peer_at_equal_error,
    hook_wind
);
criterion_main!(benches);
