//! Every crane fast and accurate (issue 19): machines drawn from the
//! parameter table (every drive, hoist, trolley, drag and shaper; masses 0.5
//! kg to 20 t; booms 1e-3 to 1e8 kg·m²), and the cases that were slow or
//! refused, simulate 600 s without a refusal or a failure; at the default
//! step each output is as accurate as `physics::step_size` says, against a
//! run at a quarter of the step; the energy ledger balances.
//!
//! (`examples/random_machines.rs` runs 2000 of them through the command
//! line and times them: `bash scripts/random-machines.sh`.)

#![allow(clippy::unwrap_used)] // a test crate: an unwrap that fails is a failing test

#[path = "common/machines.rs"]
mod machines;

use slewsway::physics::{antisway, ExactModel, Params, ShaperKind};

/// The crane of `preset` with the command line's `flags` (name, value).
fn case(preset: &'static str, flags: &[(&str, &str)]) -> Params {
    let m = machines::Machine {
        preset,
        flags: flags
            .iter()
            .map(|(f, v)| (f.to_string(), v.to_string()))
            .collect(),
    };
    m.scenario().params("the case").unwrap()
}

/// Runs `p` for `duration` s at its default step and at a quarter of it,
/// compared every second: the largest payload offset (over the cable
/// length), slew angle and tension differences, the largest energy
/// residual over m g l, and the largest |u| − 1.
fn against_a_quarter_step(p: &Params, duration: f64) -> [f64; 5] {
    let base = antisway::model(p).unwrap();
    let h = base.max_step();
    let mut a = base.clone();
    let mut b = base.with_max_step(h / 4.0);
    let mut e = [0.0_f64; 5];
    for k in 1..=(duration as u64) {
        let t = k as f64;
        a.advance_to(t).unwrap();
        b.advance_to(t).unwrap();
        let (sa, sb) = (a.sample(), b.sample());
        assert!(sa.is_finite(), "t = {t}");
        let l = sa.length.min(p.length);
        e[0] = e[0].max((sa.payload_in_boom - sb.payload_in_boom).length() / l);
        e[1] = e[1].max((sa.slew_angle - sb.slew_angle).abs());
        e[2] = e[2].max((sa.tension_ratio - sb.tension_ratio).abs());
        let mgl = p.mass * p.gravity * sa.length;
        e[3] = e[3].max(sa.energy_residual.unwrap().abs() / mgl);
        e[4] = e[4].max((a.cable().length() - 1.0).abs());
    }
    e
}

/// The runs the issue found slow or refused simulate, and fast enough that
/// their step is the sway's, not their stiffness': the light boom under
/// 25 t, the light motor boom under 17.8 t, the hoisted tower crane, a
/// light boom with a strong motor, a stiff speed loop, a light boom its
/// load pulls to and fro against its speed loop's torque limit.
#[test]
fn the_slow_and_refused_cases_simulate() {
    let cases: [&[(&str, &str)]; 6] = [
        &[
            ("length", "10.2775"),
            ("omega", "0.63573"),
            ("mass", "25083.6"),
            ("stop-angle", "2.8621"),
            ("trolley-to", "6.56"),
            ("trolley-speed", "1.28369"),
            ("drive", "speed"),
            ("boom-inertia", "13.3008"),
            ("stall-torque", "195.5"),
            ("friction", "22.7145"),
            ("torque-limit", "0.0237423"),
        ],
        &[
            ("mass", "17786.9"),
            ("stop-angle", "1.92578"),
            ("trolley-to", "2.56351"),
        ],
        &[("hoist-to", "0.522552"), ("trolley-to", "28.4009")],
        &[("boom-inertia", "0.001"), ("stall-torque", "1e5")],
        &[
            ("drive", "speed"),
            ("boom-inertia", "1e3"),
            ("gain-p", "1e8"),
            ("torque-limit", "1e7"),
        ],
        // A 0.08 kg·m² boom under 5 t at 55 m, its speed loop at its torque
        // limit in both directions, the payload's pull on it changing sign
        // (scripts/random-machines.sh, 2026-12-24): spurious roots of its
        // stage equations, taken while they missed the energy balance by
        // less than 1e-3, left the ledger 1.3e3 J (8e-3 m g l) off.
        &[
            ("radius", "54.88974766533318"),
            ("length", "3.45079814668606"),
            ("omega", "0.1544017321619848"),
            ("mass", "4979.511182188783"),
            ("drag", "0.0036604450564278216"),
            ("stop-angle", "24.2205642087236"),
            ("accel", "0.048212676043673255"),
            ("drive", "speed"),
            ("boom-inertia", "0.08165837001291842"),
            ("torque-limit", "5192.115670927742"),
            ("friction", "0.14121149645605247"),
        ],
    ];
    let presets = [
        "paper",
        "motor-start",
        "tower-crane-shaped",
        "motor-start",
        "tower-crane",
        "motor-start",
    ];
    for (preset, flags) in presets.into_iter().zip(cases) {
        let p = case(preset, flags);
        let mut model = antisway::model(&p).unwrap();
        // The step is the sway's (at most the default's rule), never the
        // drive's stiffness.
        let sway = slewsway::physics::step_size::sway_period(&p, model.motions()) / 10.0;
        assert!(
            model.max_step() >= 0.25 * sway,
            "{preset} {flags:?}: step {}",
            model.max_step()
        );
        model.advance_to(600.0).unwrap();
        let s = model.sample();
        assert!(s.is_finite());
        let mgl = p.mass * p.gravity * p.length;
        assert!(
            s.energy_residual.unwrap().abs() <= 1e-9 * mgl,
            "{preset} {flags:?}: residual {:e} of m g l {mgl:e}",
            s.energy_residual.unwrap()
        );
    }
}

/// At the default step each output is as accurate as `physics::step_size`
/// says, against a run at a quarter of the step, over 600 s of drawn
/// machines: prescribed slews to 1e-6, driven booms to 1e-2 (a speed drive
/// saturating at its torque limit), the cable length to round-off.
#[test]
fn the_default_step_is_as_accurate_as_documented() {
    let (mut prescribed, mut driven) = (0, 0);
    let mut i = 0;
    while prescribed + driven < 40 {
        let m = machines::machine(2026, i);
        i += 1;
        let Ok(p) = m.scenario().params("the draw") else {
            continue;
        };
        let [pos, slew, tension, energy, unit] = against_a_quarter_step(&p, 600.0);
        let bound = if p.drive.is_some() {
            driven += 1;
            1e-2
        } else {
            prescribed += 1;
            assert!(slew == 0.0, "{:?}: a prescribed slew is exact", m.args());
            1e-6
        };
        let args = m.args();
        assert!(pos <= bound, "{args:?}: position {pos:e} of l");
        assert!(slew <= bound, "{args:?}: slew {slew:e} rad");
        assert!(tension <= bound, "{args:?}: tension {tension:e}");
        assert!(energy <= 1e-9, "{args:?}: energy residual {energy:e} m g l");
        assert!(unit <= 1e-12, "{args:?}: |u| − 1 = {unit:e}");
    }
    // Both kinds were drawn.
    assert!(
        prescribed >= 5 && driven >= 5,
        "{prescribed} prescribed, {driven} driven"
    );
}

/// Drawn machines simulate 600 s, their energy ledgers balanced. (A stage
/// solve that does not converge is halved and solved again: that is the
/// model's business, never the user's.)
#[test]
fn drawn_machines_simulate_without_a_failure() {
    let (mut run, mut i) = (0, 0);
    while run < 150 {
        let m = machines::machine(2026, i);
        i += 1;
        let Ok(p) = m.scenario().params("the draw") else {
            continue;
        };
        run += 1;
        let mut model: ExactModel = antisway::model(&p).unwrap();
        model.advance_to(600.0).unwrap();
        let s = model.sample();
        assert!(s.is_finite(), "{:?}", m.args());
        // Round-off relative to the ledger's largest entry: m g l, or a
        // work term where a strong drive or friction moves far more energy
        // through the boom than the pendulum holds.
        let mgl = p.mass * p.gravity * p.length.min(s.length);
        let work = s.work.unwrap();
        let scale = work.as_array().iter().fold(mgl, |m, w| m.max(w.abs()));
        assert!(
            s.energy_residual.unwrap().abs() <= 1e-9 * scale,
            "{:?}: residual {:e} of the ledger's largest entry {scale:e}",
            m.args(),
            s.energy_residual.unwrap()
        );
    }
}

/// A light boom (357 kg·m² under 9.3 t at 40 m) held by a stiff speed loop
/// at its torque limit, with heavy friction and a 40-minute trolley travel
/// (found by `scripts/random-machines.sh`): at a large step its stage
/// equations have spurious roots, one of which flung the boom from 0.02 to
/// 7 rad/s in a step, and the exact shaper's design then failed ("could not
/// converge"). The model now refuses a step that breaks the energy balance:
/// the design converges, and the shaped run keeps its ledger.
#[test]
fn a_light_boom_at_its_torque_limit_gets_its_exact_shaper() {
    let flags = [
        ("length", "41.13370999462646"),
        ("mass", "9330.306872305962"),
        ("stop-angle", "13.313268648257514"),
        ("accel", "0.1457410073592208"),
        ("trolley-to", "2.336549576181292"),
        ("trolley-speed", "0.016000417706933397"),
        ("drive", "speed"),
        ("boom-inertia", "356.597276326489"),
        ("friction", "155810.5126797286"),
    ];
    let p = case("tower-crane-shaped", &flags);
    let design = antisway::exact_shaper(&p).unwrap();
    let mut model = antisway::model(&p).unwrap();
    let rest = model.motions().rest_time().unwrap();
    model.advance_to(rest + 60.0).unwrap();
    let s = model.sample();
    let work = s.work.unwrap();
    let scale = work
        .as_array()
        .iter()
        .fold(p.mass * p.gravity * p.length, |m, w| m.max(w.abs()));
    assert!(
        s.energy_residual.unwrap().abs() <= 1e-9 * scale,
        "residual {:e} of {scale:e}",
        s.energy_residual.unwrap()
    );
    // At rest below the tip: the design's state is a millionth of a metre.
    assert!(design.state_norm < 1e-6, "{design:?}");
    let offset = s.payload_in_boom.x.hypot(s.payload_in_boom.y);
    assert!(offset < 1e-5, "sway {offset} m after rest");
}

/// A swinging load hoisted in: a 4 kg load left swinging by a tower
/// crane's hard start (its speed drive at its torque limit), hoisted from
/// 30 m to 0.2 m. Its angular momentum about the tip is kept as the cable
/// shortens, so it ends up circling the tip at hundreds of rad/s, past the
/// default step's a priori bound on the sway's rate (the slew's speed over
/// the shortest cable): there the steps follow the sway
/// (`step_size::SWAY_RADIANS_PER_STEP`). At the default step the energy
/// ledger stays at round-off and the load's position agrees with a run at
/// a quarter of the step to 1e-6 of the cable (before, the default step
/// missed by 4e-7 of the ledger and 7.5e-3 of the cable).
#[test]
fn a_swinging_load_hoisted_in_is_resolved() {
    let flags = [
        ("radius", "50"),
        ("omega", "0.35"),
        ("mass", "4"),
        ("stop-angle", "70"),
        ("accel", "0.27"),
        ("hoist-to", "0.2"),
        ("hoist-speed", "0.5"),
    ];
    let p = case("tower-crane", &flags);
    let base = antisway::model(&p).unwrap();
    let h = base.max_step();
    let (mut a, mut b) = (base.clone(), base.with_max_step(h / 4.0));
    a.advance_to(100.0).unwrap();
    b.advance_to(100.0).unwrap();
    let (sa, sb) = (a.sample(), b.sample());
    // The load circles the tip far faster than the default step resolves:
    // the steps followed it.
    let turn = sa.velocity_in_boom.length() / sa.length;
    let limit = slewsway::physics::step_size::SWAY_RADIANS_PER_STEP;
    assert!(
        turn * h > 3.0 * limit,
        "the sway turns {turn} rad/s at a step of {h} s"
    );
    assert!(
        a.steps() as f64 > 2.0 * 100.0 / h,
        "{} steps at {h} s",
        a.steps()
    );
    let scale = sa
        .work
        .unwrap()
        .as_array()
        .iter()
        .fold(p.mass * p.gravity * sa.length, |m, w| m.max(w.abs()));
    for s in [&sa, &sb] {
        let residual = s.energy_residual.unwrap();
        assert!(
            residual.abs() <= 1e-9 * scale,
            "residual {residual:e} of {scale:e}"
        );
    }
    let miss = (sa.payload_in_boom - sb.payload_in_boom).length() / sa.length;
    assert!(
        miss <= 1e-6,
        "position {miss:e} of l against a quarter step"
    );
}

/// The residual sway `p` leaves with `impulses`, m.
fn residual_with(p: &Params, impulses: slewsway::physics::shaper::Impulses) -> f64 {
    let motions = slewsway::physics::Motions::new(p, impulses);
    antisway::residual(p, &motions, antisway::RESIDUAL_WINDOW)
        .unwrap()
        .unwrap()
        .sway
}

/// A short cable hoisted in during a slew, with a long trolley travel
/// (found by `scripts/random-machines.sh`): the design point is out of the
/// impulses' reach, and on the way the design brings two impulses together.
/// A forward difference across the later one put the times out of order, a
/// command the exact model cannot follow ("could not converge"); the
/// differences now stay among feasible shapers. The design stands and
/// leaves less than the unshaped stop and less than ZVD (which leaves more
/// than the unshaped here).
#[test]
fn a_design_that_merges_two_impulses_still_stands() {
    let flags = [
        ("length", "7.929877564395659e-1"),
        ("omega", "5.0879521864487284e-2"),
        ("mass", "2.1094642132019793e1"),
        ("stop-angle", "2.224297571783762e1"),
        ("accel", "9.860920927306688e-1"),
        ("hoist-to", "5.652715525443663e0"),
        ("hoist-speed", "6.568591621116209e-1"),
        ("trolley-to", "1.773940712142917e1"),
        ("trolley-speed", "3.485183895312738e-1"),
    ];
    let p = case("tower-crane-shaped", &flags);
    let design = antisway::exact_shaper(&p).unwrap();
    let times = design.impulses.times();
    assert!(times.windows(2).all(|w| w[0] < w[1]), "{times:?}");
    let unshaped = residual_with(&p, slewsway::physics::shaper::Impulses::UNIT);
    let omega_n = p.shaper.omega_n(p.gravity, p.length);
    let zvd = slewsway::physics::shaper::design(ShaperKind::Zvd, omega_n, p.shaper.zeta);
    let exact = residual_with(&p, design.impulses);
    let zvd = residual_with(&p, zvd);
    assert!(
        exact < 0.7 * unshaped && exact < 0.5 * zvd,
        "exact {exact:e}, ZVD {zvd:e}, unshaped {unshaped:e} m"
    );
}

/// A stop that leaves only round-off unshaped (a slow hoist and trolley
/// travel ending with the load at rest below the tip): nothing to cancel,
/// and no iteration spent on it (each chased round-off for the whole
/// iteration budget, 14 s on this machine).
#[test]
fn a_stop_already_at_rest_is_not_refined() {
    let flags = [
        ("omega", "3.1629636018481244e-1"),
        ("mass", "4.170743031752239e3"),
        ("drag", "3.288068210663433e-1"),
        ("stop-angle", "1.405550096962832e2"),
        ("accel", "6.525614397583416e-3"),
        ("hoist-to", "5.084430141041699e-1"),
        ("hoist-speed", "4.3976857399507206e-2"),
        ("trolley-to", "2.403635262360112e1"),
        ("trolley-speed", "6.702223967334815e-2"),
    ];
    let p = case("tower-crane-shaped", &flags);
    let design = antisway::exact_shaper(&p).unwrap();
    assert_eq!(design.iterations, 0, "{design:?}");
    assert!(design.state_norm < 1e-12, "{design:?}");
}

/// A 1.2 t payload on motor-start's light boom (found slow by
/// `scripts/random-machines.sh`: 1.7 s for 600 s): its fast mode is stepped
/// over by Newton, whose start from the predictor's guess fails on nearly
/// every step while Z = 0 serves. A failed factorisation was kept for its
/// step size and the Jacobian of a failed iteration (taken at stages far
/// off) kept for the next steps, so each step went through two failing
/// simplified Newton solves to full Newton: eight Jacobians a step. Newton
/// now starts where it last served, and a failed solve leaves no Jacobian
/// behind: the Jacobian is reused over many steps.
#[test]
fn a_heavy_payload_on_a_light_boom_reuses_its_jacobian() {
    let flags = [
        ("radius", "3.228095263435283e1"),
        ("mass", "1.2042375302813227e3"),
        ("drag", "6.177794394099865e-3"),
    ];
    let p = case("motor-start", &flags);
    let mut m = antisway::model(&p).unwrap();
    m.advance_to(600.0).unwrap();
    let c = m.counters();
    assert!(c.newton_steps > c.steps / 2, "{c:?}");
    assert!(c.jacobians * 4 < c.steps, "{c:?}");
    assert_eq!(c.failures, 0, "{c:?}");
}
