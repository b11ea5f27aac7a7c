//! The crane as a machine (PHYSICS.md, "Beyond the paper"): the exact model
//! with hoisting, trolley travel and air drag, checked against the paper's
//! model, the energy balance, the cable constraint, an independent form of
//! the tension, and a pure hoist.

use glam::DVec3;
use slewsway::physics::antisway;
use slewsway::physics::Motions;
use slewsway::physics::*;

fn paper() -> Params {
    Params::paper()
}

/// Hoisting in, the trolley out, drag, and a start–stop slew.
fn busy() -> Params {
    Params {
        motion: SlewMotion::StartStop {
            stop_angle: 2.0,
            max_accel: 0.1,
        },
        hoist: Some(Move {
            target: 0.5,
            start: 3.0,
            speed: 0.1,
            accel: 0.2,
        }),
        trolley: Some(Move {
            target: 0.7,
            start: 6.0,
            speed: 0.05,
            accel: 0.1,
        }),
        drag: 0.05,
        ..paper()
    }
}

/// With nothing moving but the slew, the general equations give the paper's
/// model's motion to round-off.
#[test]
fn the_general_step_is_the_papers_model() {
    for params in [
        paper(),
        Params {
            motion: SlewMotion::STOP_AT_180,
            ..paper()
        },
    ] {
        let mut fast = antisway::model(&params).unwrap();
        let mut general = antisway::model(&params)
            .map(ExactModel::on_general_step)
            .unwrap();
        for k in 1..=300 {
            let t = f64::from(k) * 0.1;
            fast.advance_to(t).unwrap();
            general.advance_to(t).unwrap();
            let (a, b) = (fast.sample(), general.sample());
            let d = (a.payload_in_boom - b.payload_in_boom).length();
            assert!(d < 1e-12, "t = {t}: {d} m apart");
            assert!((a.tension_ratio - b.tension_ratio).abs() < 1e-12, "t = {t}");
            assert!((a.energy - b.energy).abs() < 1e-12, "t = {t}");
        }
        // Both keep the energy balance: the fast path integrates the power too.
        let r = fast.sample().energy_residual.unwrap();
        assert!(r.abs() < 1e-12, "{r}");
    }
}

/// E − E(0) − W stays at round-off over 600 s with hoisting, trolley travel
/// and drag, and at a coarse step it shrinks at the method's order when the
/// step is halved.
#[test]
fn energy_balance_holds() {
    let p = busy();
    let scale = p.mass * p.gravity * p.length;
    let mut m = antisway::model(&p).unwrap();
    let mut worst: f64 = 0.0;
    for k in 1..=600 {
        m.advance_to(f64::from(k)).unwrap();
        worst = worst.max(m.sample().energy_residual.unwrap().abs());
    }
    assert!(worst < 1e-9 * scale, "residual {worst} J");
    // Not a trivially zero residual: the energy did change by far more.
    let s = m.sample();
    assert!((s.energy - antisway::model(&p).unwrap().sample().energy).abs() > 1e-3 * scale);
    let residual_at = |step: f64| {
        let mut m = antisway::model(&p).unwrap().with_max_step(step);
        m.advance_to(20.0).unwrap();
        m.sample().energy_residual.unwrap().abs()
    };
    let h = 4.0 * antisway::model(&p).unwrap().max_step();
    let (coarse, fine) = (residual_at(h), residual_at(0.5 * h));
    eprintln!("energy balance: worst {worst:e} J over 600 s (scale {scale}); at 4h {coarse:e}, at 2h {fine:e}, ratio {}", coarse / fine);
    assert!(coarse > 1e-13 && coarse / fine > 40.0, "{coarse} → {fine}");
}

/// The payload stays on a sphere of the current cable length about the
/// current tip: |u| = 1 to 1e-14.
#[test]
fn the_cable_keeps_its_length() {
    let p = busy();
    let mut m = antisway::model(&p).unwrap();
    for k in 1..=400 {
        m.advance_to(f64::from(k) * 0.1).unwrap();
        let s = m.sample();
        let tip = DVec3::new(
            s.radius * s.slew_angle.cos(),
            s.radius * s.slew_angle.sin(),
            0.0,
        );
        let d = (s.payload_in_world - tip).length();
        assert!(
            (d - s.length).abs() < 1e-14 * s.length.max(1.0) * 10.0,
            "{d} vs {}",
            s.length
        );
        assert!((m.cable().length() - 1.0).abs() < 1e-14);
    }
    // The moves arrive.
    let s = m.sample();
    assert_eq!(s.length, 0.5);
    assert_eq!(s.radius, 0.7);
}

/// The tension equals PHYSICS.md's constraint formula, written out here in
/// the inertial frame independently of the model's boom-frame form:
/// N/m = [d·(g + f − B̈) + |ḋ|² − l l̈ − l̇²]/l.
#[test]
fn tension_is_the_constraint_formula() {
    let p = busy();
    let mut m = antisway::model(&p).unwrap();
    for k in 1..=200 {
        let t = f64::from(k) * 0.05;
        m.advance_to(t).unwrap();
        let s = m.sample();
        let k = m.kinematics(t);
        let (phi, w, e) = (k.slew.value, k.slew.rate, k.slew.accel);
        let (r, rd, rdd) = (k.radius.value, k.radius.rate, k.radius.accel);
        let (l, ld, ldd) = (k.length.value, k.length.rate, k.length.accel);
        let (er, et) = (
            DVec3::new(phi.cos(), phi.sin(), 0.0),
            DVec3::new(-phi.sin(), phi.cos(), 0.0),
        );
        let tip = r * er;
        let tip_v = rd * er + r * w * et;
        let tip_a = (rdd - r * w * w) * er + (r * e + 2.0 * rd * w) * et;
        // The payload's inertial velocity: the boom frame's rates, rotated.
        let v_in = (s.payload_in_world - s.payload_in_world)
            + slewsway::physics::frames::world_from_boom_vector(phi, s.velocity_in_boom)
            + w * DVec3::Z.cross(s.payload_in_world);
        let d = s.payload_in_world - tip;
        let d_dot = v_in - tip_v;
        let g = DVec3::new(0.0, 0.0, -p.gravity);
        let f = -p.drag * v_in;
        let n = (d.dot(g + f - tip_a) + d_dot.length_squared() - l * ldd - ld * ld) / l;
        assert!(
            (n - s.tension_ratio * p.gravity).abs() < 1e-10 * p.gravity,
            "t = {t}: {n} vs {}",
            s.tension_ratio * p.gravity
        );
    }
}

/// A payload hanging still under a boom that does not slew stays on the
/// vertical while it is hoisted in and paid out again.
#[test]
fn a_pure_hoist_stays_vertical() {
    let p = Params {
        hoist: Some(Move {
            target: 0.3,
            start: 1.0,
            speed: 0.2,
            accel: 0.5,
        }),
        ..paper()
    };
    let mut m = ExactModel::new(&p, Motions::without_slew(&p)).unwrap();
    for k in 1..=100 {
        m.advance_to(f64::from(k) * 0.1).unwrap();
        let s = m.sample();
        let horizontal = (s.payload_in_boom.x.powi(2) + s.payload_in_boom.y.powi(2)).sqrt();
        assert!(horizontal < 1e-15, "{horizontal}");
        // Lifting at l̈ > 0 pulls harder: N/m = g − l̈ (l̈ < 0 while hoisting in).
        let k = m.kinematics(s.t);
        assert!((s.tension_ratio * p.gravity - (p.gravity - k.length.accel)).abs() < 1e-12);
    }
    assert_eq!(m.sample().length, 0.3);
}

/// Drag only takes energy: with it the payload ends a stopped slew with less.
#[test]
fn drag_damps_the_residual_swing() {
    let stop = |drag: f64| {
        let p = Params {
            motion: SlewMotion::STOP_AT_180,
            drag,
            ..paper()
        };
        let mut m = antisway::model(&p).unwrap();
        m.advance_to(60.0).unwrap();
        let s = m.sample();
        (s.payload_in_boom.x.powi(2) + s.payload_in_boom.y.powi(2)).sqrt()
    };
    let (still_air, windy) = (stop(0.0), stop(0.2));
    assert!(windy < 0.5 * still_air, "{still_air} → {windy}");
}

fn motor(inertia: f64, stall: f64, no_load: f64) -> Drive {
    Drive {
        stall_torque: stall,
        no_load_rate: no_load,
        ..Drive::new(DriveKind::Motor, inertia, no_load)
    }
}

/// A motor on a boom no torque of the payload can move (J = 1e12) follows
/// its own characteristic: J φ̈ = M_stall (1 − φ̇/ω_0), φ̇ = ω_0 (1 − e^(−t/τ)),
/// τ = J ω_0 / M_stall; the boom starts at rest.
#[test]
fn a_motor_on_an_immovable_boom_follows_its_characteristic() {
    let w0 = std::f64::consts::TAU / 30.0;
    let (j, tau) = (1e12, 0.5);
    let p = Params {
        drive: Some(motor(j, j * w0 / tau, w0)),
        ..paper()
    };
    let mut m = antisway::model(&p).unwrap();
    assert_eq!(m.sample().slew_rate, 0.0);
    for k in 1..=40 {
        let t = f64::from(k) * 0.25;
        m.advance_to(t).unwrap();
        let s = m.sample();
        let want = w0 * (1.0 - (-t / tau).exp());
        assert!(
            (s.slew_rate - want).abs() < 1e-9 * w0,
            "t = {t}: {} vs {want}",
            s.slew_rate
        );
        let angle = w0 * (t - tau * (1.0 - (-t / tau).exp()));
        assert!((s.slew_angle - angle).abs() < 1e-9, "t = {t}");
    }
}

/// A driven boom with hoisting, trolley travel, friction and drag keeps the
/// energy balance (drive work, friction and drag losses, hoist and trolley
/// powers) and the angular momentum balance over 600 s.
#[test]
fn driven_boom_balances_energy_and_angular_momentum() {
    let p = Params {
        drive: Some(Drive {
            friction: 2.0,
            coulomb: 0.5,
            ..motor(50.0, 20.0, 0.3)
        }),
        ..busy()
    };
    let mut m = antisway::model(&p).unwrap();
    let scale = p.mass * p.gravity * p.length;
    let (mut worst_e, mut worst_l): (f64, f64) = (0.0, 0.0);
    for k in 1..=600 {
        m.advance_to(f64::from(k)).unwrap();
        worst_e = worst_e.max(m.sample().energy_residual.unwrap().abs());
        worst_l = worst_l.max(m.momentum_residual().unwrap().abs());
    }
    let s = m.sample();
    eprintln!(
        "driven boom: energy residual {worst_e:e} J, momentum residual {worst_l:e} kg·m²/s over 600 s; rate {} rad/s",
        s.slew_rate
    );
    assert!(worst_e < 1e-9 * scale, "{worst_e}");
    assert!(worst_l < 1e-9 * 50.0 * 0.3, "{worst_l}");
    // The motor ran: steady rate where drive and friction balance (b φ̇ + M_c = M(φ̇)).
    let steady = (20.0 - 0.5) / (20.0 / 0.3 + 2.0);
    assert!(
        (s.slew_rate - steady).abs() < 1e-3 * steady,
        "{} vs {steady}",
        s.slew_rate
    );
}

/// The speed-controlled drive tracks the start–stop profile and, with a high
/// torque limit, brings the boom to rest within 1e-3 rad of its target.
#[test]
fn the_speed_drive_stops_at_its_target() {
    let p = Params {
        motion: SlewMotion::STOP_AT_180,
        drive: Some(Drive {
            torque_limit: 1e4,
            ..Drive::new(DriveKind::Speed, 10.0, std::f64::consts::TAU / 30.0)
        }),
        ..paper()
    };
    let mut m = antisway::model(&p).unwrap();
    m.advance_to(60.0).unwrap();
    let s = m.sample();
    assert!(
        (s.slew_angle - std::f64::consts::PI).abs() < 1e-3,
        "{}",
        s.slew_angle
    );
    assert!(s.slew_rate.abs() < 1e-3, "{}", s.slew_rate);
    assert!(s.energy_residual.unwrap().abs() < 1e-9 * p.mass * p.gravity * p.length);
}

/// The energy ledger, entry by entry: lifting a payload from rest to rest
/// costs the hoist m g Δh and nothing else does any work; the friction and
/// drag losses equal ∫ M_f φ̇ dt and ∫ m c |v|² dt integrated independently
/// (Simpson's rule on a fine sampling), and the drive's work is what is left.
#[test]
fn the_energy_ledger_books_each_power() {
    // Pure hoist: in from 0.825 m to 0.3 m and held there.
    let p = Params {
        hoist: Some(Move {
            target: 0.3,
            start: 1.0,
            speed: 0.2,
            accel: 0.5,
        }),
        ..paper()
    };
    let mut m = ExactModel::new(&p, Motions::without_slew(&p)).unwrap();
    m.advance_to(10.0).unwrap();
    let w = m.sample().work.unwrap();
    let lift = p.mass * p.gravity * (p.length - 0.3);
    assert!(
        (w.hoist - lift).abs() < 1e-12 * lift,
        "{} vs {lift}",
        w.hoist
    );
    assert_eq!([w.slew, w.drive, w.friction, w.drag, w.trolley], [0.0; 5]);

    // Driven, with drag: losses against an independent quadrature.
    let d = Drive {
        friction: 2.0,
        coulomb: 0.5,
        ..motor(50.0, 20.0, 0.3)
    };
    let p = Params {
        drive: Some(d),
        ..busy()
    };
    let mut m = antisway::model(&p).unwrap();
    let n = 20_000;
    let dt = 20.0 / f64::from(n);
    let (mut friction, mut drag) = (Vec::new(), Vec::new());
    for k in 0..=n {
        m.advance_to(f64::from(k) * dt).unwrap();
        let s = m.sample();
        let rate = s.slew_rate;
        let torque = d.friction * rate + d.coulomb * (rate / params::COULOMB_SMOOTHING).tanh();
        friction.push(torque * rate);
        // |v_in|² from the inertial positions' rates is not sampled: use the
        // boom-frame velocity and the tip's motion, v_in = v + φ̇ ẑ × ρ.
        let from_axis = frames::axis_from_boom(s.radius, s.length, s.payload_in_boom);
        let v = s.velocity_in_boom + rate * DVec3::new(-from_axis.y, from_axis.x, 0.0);
        drag.push(p.mass * p.drag * v.length_squared());
    }
    let simpson = |f: &[f64]| {
        let inner: f64 = (1..f.len() - 1)
            .map(|i| if i % 2 == 1 { 4.0 * f[i] } else { 2.0 * f[i] })
            .sum();
        dt / 3.0 * (f[0] + inner + f[f.len() - 1])
    };
    let w = m.sample().work.unwrap();
    let (f_ref, d_ref) = (simpson(&friction), simpson(&drag));
    eprintln!(
        "ledger over 20 s: drive {} J, friction {} J (Simpson {f_ref}), drag {} J (Simpson {d_ref}), hoist {} J, trolley {} J",
        w.drive, w.friction, w.drag, w.hoist, w.trolley
    );
    assert!(w.friction > 0.0 && w.drag > 0.0 && w.drive > 0.0);
    assert!(
        (w.friction - f_ref).abs() < 1e-6 * f_ref,
        "{} vs {f_ref}",
        w.friction
    );
    assert!(
        (w.drag - d_ref).abs() < 1e-6 * d_ref,
        "{} vs {d_ref}",
        w.drag
    );
    assert_eq!(w.slew, 0.0, "a driven boom's cable work is internal");
    // Hoisting in lifts the payload: the hoist puts energy in.
    assert!(w.hoist > 0.0, "{}", w.hoist);
}
