//! The physics against the paper (Section 5 constants, Figs 2, 3, 5) and
//! against itself (analytic vs numerical, linear vs exact, conservation laws).
//! Reference numbers: ../shared/PHYSICS.md.

use glam::DVec3;
use slewsway::physics::antisway;
use slewsway::physics::SlewProfile;
use slewsway::physics::*;
use slewsway::sim::{run, TimeGrid};

fn paper() -> Params {
    Params::paper()
}

fn close(name: &str, got: f64, want: f64, tol: f64) {
    assert!(
        (got - want).abs() <= tol,
        "{name}: got {got}, want {want} ± {tol}"
    );
}

#[test]
fn section5_constants_match_physics_md() {
    let c = LinearModel::new(&paper()).unwrap().constants().to_owned();
    // PHYSICS.md "exact" column, to the digits printed there.
    close("k", c.k, 3.448320, 5e-7);
    close("omega", c.omega, 0.2094395, 5e-8);
    close("V_B", c.v_b, 0.1030442, 5e-8);
    close("y_dyn", c.y_dyn, 0.00182168, 5e-9);
    close("alpha_dyn", c.alpha_dyn, 0.00220810, 5e-9);
    close("nu1", c.nu1, 3.657759, 5e-7);
    close("nu2", c.nu2, 3.238880, 5e-7);
    close("x_max", c.x_max, 0.0299931, 5e-8);
    // The paper's own rounding (Section 5).
    close("k (paper)", c.k, 3.448, 5e-4);
    close("omega (paper)", c.omega, 0.209, 5e-4);
    close("V_B (paper)", c.v_b, 0.103, 5e-4);
    close("nu1 (paper)", c.nu1, 3.658, 5e-4);
    close("nu2 (paper)", c.nu2, 3.239, 5e-4);
    // Eq 23 is A1 + A2; the beat and the periods.
    close("A1 + A2", c.a1 + c.a2, c.x_max, 1e-15);
    close("t_k", c.t_k, 2.0 * std::f64::consts::PI / 3.448320, 1e-6);
    close("t_beat", c.t_beat, 15.0, 1e-12);
}

#[test]
fn tension_at_start_is_one_plus_vb2_over_gl() {
    for p in [
        paper(),
        Params {
            radius: 3.0,
            length: 2.0,
            omega: 0.5,
            ..paper()
        },
    ] {
        let want = 1.0 + (p.omega * p.radius).powi(2) / (p.gravity * p.length);
        let lin = LinearModel::new(&p).unwrap().sample(0.0).tension_ratio;
        let nl = antisway::model(&p).unwrap().sample().tension_ratio;
        close("linear N/mg(0)", lin, want, 1e-14);
        close("nonlinear N/mg(0)", nl, want, 1e-14);
    }
    close(
        "paper N/mg(0)",
        antisway::model(&paper()).unwrap().sample().tension_ratio,
        1.0013120,
        5e-8,
    );
}

/// Eq 15 integrated numerically (classical RK4, tiny step) from the initial
/// conditions of eq 19, against the analytic solution of eq 21.
#[test]
fn analytic_solution_solves_eq15() {
    let p = paper();
    let (w, g, l, r) = (p.omega, p.gravity, p.length, p.radius);
    let model = LinearModel::new(&p).unwrap();
    // state (x1, y1, vx1, vy1)
    let f = |s: [f64; 4]| {
        [
            s[2],
            s[3],
            w * w * s[0] + 2.0 * w * s[3] - g * s[0] / l,
            w * w * (r + s[1]) - 2.0 * w * s[2] - g * s[1] / l,
        ]
    };
    let add = |a: [f64; 4], b: [f64; 4], k: f64| [0, 1, 2, 3].map(|i| a[i] + k * b[i]);
    let mut s = [0.0, 0.0, w * r, 0.0];
    let h = 1e-4;
    let mut worst: f64 = 0.0;
    for i in 1..=300_000u32 {
        let k1 = f(s);
        let k2 = f(add(s, k1, h / 2.0));
        let k3 = f(add(s, k2, h / 2.0));
        let k4 = f(add(s, k3, h));
        s = [0, 1, 2, 3].map(|j| s[j] + h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]));
        if i % 1000 == 0 {
            let a = model.sample(i as f64 * h);
            let e = (a.payload_in_boom.x - s[0])
                .abs()
                .max((a.payload_in_boom.y - s[1]).abs())
                .max((a.velocity_in_boom.x - s[2]).abs() / 4.0)
                .max((a.velocity_in_boom.y - s[3]).abs() / 4.0);
            worst = worst.max(e);
        }
    }
    assert!(worst < 1e-11, "analytic vs eq 15 over 30 s: {worst:e} m");
}

/// Linear vs exact at the paper's parameters: under 1 % of x_max over 30 s,
/// the gap growing roughly linearly in time (amplitude-dependent frequency).
#[test]
fn linear_and_nonlinear_agree_within_one_percent_and_the_gap_grows() {
    let p = paper();
    let grid = TimeGrid::new(30.0, 0.01).unwrap();
    let lin = run(ModelKind::Linear, &p, &grid).unwrap();
    let nl = run(ModelKind::Exact, &p, &grid).unwrap();
    let x_max = LinearModel::new(&p).unwrap().constants().x_max;
    let gap_in = |a: f64, b: f64| {
        lin.iter()
            .zip(&nl)
            .filter(|(s, _)| s.t >= a && s.t <= b)
            .map(|(s, n)| (s.payload_in_boom - n.payload_in_boom).truncate().length())
            .fold(0.0, f64::max)
    };
    let (g1, g2, g3) = (gap_in(0.0, 10.0), gap_in(10.0, 20.0), gap_in(20.0, 30.0));
    assert!(g3 < 0.01 * x_max, "gap {g3:e} m ≥ 1 % of x_max {x_max:e} m");
    // Linear growth: the windows' maxima stand about 1 : 2 : 3.
    assert!(
        g2 / g1 > 1.6 && g2 / g1 < 2.4,
        "gap ratio 2nd/1st window {}",
        g2 / g1
    );
    assert!(
        g3 / g1 > 2.4 && g3 / g1 < 3.6,
        "gap ratio 3rd/1st window {}",
        g3 / g1
    );
    // And it grows fast with ω/k: three times the slewing rate, a much larger gap.
    let fast = Params {
        omega: 3.0 * p.omega,
        ..p
    };
    let lin_f = run(ModelKind::Linear, &fast, &grid).unwrap();
    let nl_f = run(ModelKind::Exact, &fast, &grid).unwrap();
    let gf = lin_f
        .iter()
        .zip(&nl_f)
        .map(|(s, n)| (s.payload_in_boom - n.payload_in_boom).truncate().length())
        .fold(0.0, f64::max);
    let xf = LinearModel::new(&fast).unwrap().constants().x_max;
    assert!(
        gf / xf > 5.0 * g3 / x_max,
        "relative gap at 3ω: {}",
        gf / xf
    );
}

/// The exact model keeps the Jacobi integral and the cable length to round-off.
#[test]
fn jacobi_integral_and_cable_length_are_conserved() {
    for p in [
        paper(),
        // A fast slew on a long boom: large swings, strong Coriolis forces, ω > k.
        Params {
            radius: 5.0,
            length: 1.0,
            omega: 4.0,
            ..paper()
        },
    ] {
        let mut m = antisway::model(&p).unwrap();
        let s0 = m.sample();
        close("E_J(0) = -g l", s0.jacobi, -p.gravity * p.length, 1e-12);
        // The size of the terms of E_J: gravity and the swing's kinetic energy.
        let scale = p.gravity * p.length + (p.omega * (p.radius + p.length)).powi(2);
        let (mut de, mut dl): (f64, f64) = (0.0, 0.0);
        let mut swing: f64 = 0.0;
        let h = m.max_step();
        let n = (300.0 / h).ceil() as u64;
        for i in 1..=n {
            m.advance_to(i as f64 * h).unwrap();
            let s = m.sample();
            de = de.max((s.jacobi - s0.jacobi).abs());
            let tip = DVec3::new(0.0, 0.0, p.length); // B in the boom frame (origin A_st)
            dl = dl.max(((s.payload_in_boom - tip).length() - p.length).abs());
            swing = swing.max(s.payload_in_boom.truncate().length());
        }
        assert!(swing > 0.01 * p.length, "the payload must really swing");
        assert!(de < 1e-12 * scale, "Jacobi drift {de:e} m²/s² over 300 s");
        assert!(
            dl < 1e-12 * p.length,
            "cable length error {dl:e} m over 300 s"
        );
    }
}

/// Fig. 2(d): N/mg over the run stays in [0.99935, 1.00133] for l = 0.825 m;
/// Fig. 2(a)–(c) as computed (the printed values are not reproducible).
#[test]
fn tension_ranges_of_fig2() {
    let cases = [
        (0.825, 0.99935, 1.00133),
        (0.618, 0.99913, 1.00177),
        (0.412, 0.99869, 1.00265),
        (0.206, 0.99738, 1.00527),
    ];
    let grid = TimeGrid::new(30.0, 0.001).unwrap();
    for (l, lo, hi) in cases {
        let p = Params {
            length: l,
            ..paper()
        };
        for kind in [ModelKind::Linear, ModelKind::Exact] {
            let s = run(kind, &p, &grid).unwrap();
            let mn = s
                .iter()
                .map(|s| s.tension_ratio)
                .fold(f64::INFINITY, f64::min);
            let mx = s.iter().map(|s| s.tension_ratio).fold(0.0, f64::max);
            // PHYSICS.md gives the exact ranges to 5 decimals; the first
            // approximation (eq 13 along the linear motion) departs from them
            // by up to 2.3e-5 at the shortest cable, the exact model by < 1e-5.
            let tol = match (kind, l == 0.825) {
                (ModelKind::Exact, _) | (_, true) => 1e-5,
                (ModelKind::Linear, false) => 3e-5,
            };
            close(&format!("min N/mg l={l} {kind:?}"), mn, lo, tol);
            close(&format!("max N/mg l={l} {kind:?}"), mx, hi, tol);
        }
    }
}

/// Fig. 5 / Section 7: over 0–15 s (slew 0 → 180°) the radial swing y1 has 8 local maxima.
#[test]
fn eight_radial_maxima_in_fifteen_seconds() {
    let grid = TimeGrid::new(15.0, 0.001).unwrap();
    for kind in [ModelKind::Linear, ModelKind::Exact] {
        let s = run(kind, &paper(), &grid).unwrap();
        let maxima = s
            .windows(3)
            .filter(|w| {
                w[1].payload_in_boom.y > w[0].payload_in_boom.y
                    && w[1].payload_in_boom.y >= w[2].payload_in_boom.y
            })
            .count();
        assert_eq!(maxima, 8, "{kind:?}");
        assert!((s.last().unwrap().slew_angle - std::f64::consts::PI).abs() < 1e-12);
    }
}

/// In the boom frame the swing line turns clockwise at −ω while it stays fixed
/// along y2 in inertial space (Section 7).
#[test]
fn swing_plane_stays_fixed_in_inertial_space() {
    let p = paper();
    let grid = TimeGrid::new(7.5, 0.001).unwrap();
    let s = run(ModelKind::Exact, &p, &grid).unwrap();
    // Sway = payload minus the point straight below the tip, in inertial axes.
    let sway = |smp: &Sample| {
        let tip = frames::boom_tip_in_world(smp.slew_angle, p.radius);
        smp.payload_in_world.truncate() - tip.truncate()
    };
    // At first the tip runs away along +y2 from a payload at rest: sway along y2.
    let first = sway(&s[10]);
    assert!(
        first.y.abs() > 5.0 * first.x.abs(),
        "initial sway: {first:?}"
    );
    // After 90° of slew the boom points along y2, and the largest sway of the
    // last two seconds is still along y2: radial now, tangential at the start.
    let late = s
        .iter()
        .rev()
        .take(2000)
        .map(sway)
        .max_by(|a, b| a.length().total_cmp(&b.length()))
        .unwrap();
    assert!(
        late.y.abs() > 2.0 * late.x.abs(),
        "sway after 90° of slew: {late:?}"
    );
}

/// Start–stop: the boom ends exactly at the target angle, at rest, and the
/// payload keeps swinging about the fixed tip with constant energy.
#[test]
fn start_stop_ends_at_target_at_rest_and_keeps_swinging() {
    let p = Params {
        motion: SlewMotion::STOP_AT_180,
        ..paper()
    };
    let prof = SlewProfile::designed(&p);
    let stop = prof.stop_time().unwrap();
    assert!(stop > 15.0 && stop < 20.0, "stop time {stop}");
    let mut m = antisway::model(&p).unwrap();
    m.advance_to(stop).unwrap();
    let at_stop = m.sample();
    assert_eq!(at_stop.slew_angle, std::f64::consts::PI);
    assert_eq!(at_stop.slew_rate, 0.0);
    let mut swing: f64 = 0.0;
    let mut de: f64 = 0.0;
    for i in 1..=3000 {
        m.advance_to(stop + i as f64 * 0.01).unwrap();
        let s = m.sample();
        assert_eq!(s.slew_angle, std::f64::consts::PI);
        swing = swing.max(s.payload_in_boom.truncate().length());
        // With the pivot at rest E_J is the pendulum's energy per unit mass.
        de = de.max((s.jacobi - at_stop.jacobi).abs());
    }
    assert!(swing > 1e-3, "residual sway after the stop: {swing} m");
    assert!(de < 1e-12, "energy after the stop drifts by {de:e}");
    // Start–stop starts from rest: no relative velocity at t = 0.
    let s0 = antisway::model(&p).unwrap().sample();
    assert_eq!(s0.velocity_in_boom, DVec3::ZERO);
    close("N/mg(0) at rest", s0.tension_ratio, 1.0, 1e-15);
}

#[test]
fn linear_model_refuses_fast_slews_and_says_why() {
    let p = Params {
        omega: 4.0,
        ..paper()
    };
    let e = LinearModel::new(&p).unwrap_err().to_string();
    assert!(
        e.contains("ω below") && e.contains("k = √(g/l) = 3.448320"),
        "{e}"
    );
    // The nonlinear model still runs there, and stays finite.
    let grid = TimeGrid::new(10.0, 0.01).unwrap();
    let s = run(ModelKind::Exact, &p, &grid).unwrap();
    assert!(s.iter().all(Sample::is_finite));
    let e = LinearModel::new(&Params {
        motion: SlewMotion::STOP_AT_180,
        ..paper()
    })
    .unwrap_err()
    .to_string();
    assert!(e.contains("uniform slew only"), "{e}");
}

#[test]
fn exact_equilibrium_matches_linear_for_slow_slews_and_exists_for_fast() {
    let (a, y) = exact_equilibrium(&paper());
    let c = LinearModel::new(&paper()).unwrap().constants().to_owned();
    close("alpha_dyn exact vs linear", a, c.alpha_dyn, 1e-8);
    close("y_dyn exact vs linear", y, c.y_dyn, 1e-8);
    let fast = Params {
        omega: 5.0,
        ..paper()
    };
    let (a, y) = exact_equilibrium(&fast);
    // tan α = ω²(R + l sin α)/g
    close(
        "conical pendulum",
        a.tan(),
        fast.omega.powi(2) * (fast.radius + y) / fast.gravity,
        1e-12,
    );
}

/// The amplitude–frequency characteristic: eq 23 against the exact model; the
/// sway grows with ω. (What 256 points cost is the benchmark
/// `sweep/omega_256_points_60s`.)
#[test]
fn amplitude_frequency_characteristic() {
    use slewsway::physics::sweep::{linspace, sweep, SweepVariable};
    let omegas = linspace(0.05, 1.0, 8);
    let both = slewsway::physics::Models::Both;
    let pts = sweep(&paper(), SweepVariable::Omega, &omegas, 60.0, both).unwrap();
    for w in pts.windows(2) {
        assert!(w[1].exact.unwrap().x_max > w[0].exact.unwrap().x_max);
    }
    // Where the beat π/ω fits in the window the linear maximum comes close to
    // eq 23 and the exact one is within a few per cent of the linear.
    for p in pts.iter().filter(|p| std::f64::consts::PI / p.omega < 30.0) {
        let eq23 = p.x_max_eq23.unwrap();
        let lin = p.x_max_linear.unwrap();
        let nl = p.exact.unwrap().x_max;
        // Eq 23 is the supremum, reached only where both modes peak together.
        assert!(
            lin <= eq23 * (1.0 + 1e-12) && lin > 0.9 * eq23,
            "ω {}: {lin} vs {eq23}",
            p.omega
        );
        assert!(
            (nl - lin).abs() < 0.05 * eq23,
            "ω {}: {nl} vs {lin}",
            p.omega
        );
    }
    // Length sweep: longer cable, larger sway (eq 23 through k).
    let pts = sweep(
        &paper(),
        SweepVariable::Length,
        &[0.2, 0.8, 3.2],
        60.0,
        both,
    )
    .unwrap();
    assert!(pts[0].x_max_eq23.unwrap() < pts[1].x_max_eq23.unwrap());
    assert!(pts[1].exact.unwrap().x_max < pts[2].exact.unwrap().x_max);
}
