//! Input shaping on the exact model: the shaped stop lands on the same
//! angle, linear shapers leave what the linear theory's V(ω) says in the
//! small-slew limit, and the exact shaper cancels the residual sway where
//! ZV leaves more than 10 % of it.

#![allow(clippy::unwrap_used)] // a test crate: an unwrap that fails is a failing test

use slewsway::physics::antisway;
use slewsway::physics::antisway::{Residual, RESIDUAL_WINDOW};
use slewsway::physics::shaper::design;
use slewsway::physics::*;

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

fn shaped(p: &Params, kind: ShaperKind) -> Params {
    Params {
        shaper: Shaping::new(kind),
        ..*p
    }
}

/// The motions `p` plans (its shaper's impulses resolved).
fn planned(p: &Params) -> Motions {
    antisway::planned(p).unwrap()
}

fn residual(p: &Params) -> Residual {
    antisway::residual(p, &planned(p), RESIDUAL_WINDOW)
        .unwrap()
        .unwrap()
}

#[test]
fn a_shaped_stop_lands_on_the_same_angle() {
    let p = crane(0.492, 0.825, 0.2, 0.1, 180.0);
    for kind in ShaperKind::ALL {
        let s = planned(&shaped(&p, kind));
        let t = s.rest_time().unwrap();
        let profile = &s.slew;
        assert_eq!(profile.state(t).value, std::f64::consts::PI, "{kind:?}");
        assert_eq!(profile.state(t + 5.0).rate, 0.0);
        let unshaped_rest = planned(&p).rest_time().unwrap();
        let penalty = t - unshaped_rest;
        let period = std::f64::consts::TAU * (p.length / p.gravity).sqrt();
        assert!(penalty <= 1.5 * period + 1e-9, "{kind:?}: {penalty}");
    }
}

/// A small, slow slew of a short boom is a linear pendulum driven by the
/// tip's acceleration: a shaper multiplies the residual amplitude by V(ω).
#[test]
fn small_slews_follow_the_linear_theory() {
    let p = crane(0.05, 1.0, 0.005, 0.01, 10.0);
    let plain = residual(&p).sway;
    for kind in [ShaperKind::Zv, ShaperKind::Zvd, ShaperKind::Ei] {
        for ratio in [0.8, 0.9, 1.1, 1.25] {
            // The shaper designed at l_d, the crane at l = l_d / ratio².
            let design_length = p.length;
            let actual = Params {
                length: design_length / (ratio * ratio),
                ..p
            };
            let s = Params {
                shaper: Shaping {
                    design_length: Some(design_length),
                    ..Shaping::new(kind)
                },
                ..actual
            };
            let got = residual(&s).sway / residual(&actual).sway;
            let omega_n = (p.gravity / design_length).sqrt();
            let v = planned(&s)
                .impulses()
                .residual_vibration(ratio * omega_n, 0.0);
            assert!(
                (got - v).abs() < 0.02 * v.max(0.05),
                "{kind:?} at ratio {ratio}: exact {got}, V = {v}"
            );
        }
    }
    // (`plain` divides every ratio above: were it 0, each would be NaN and fail.)
    assert!(plain.is_finite());
}

#[test]
fn the_exact_shaper_cancels_what_zv_leaves() {
    for p in [
        crane(5.0, 10.0, 0.1, 0.02, 90.0),
        crane(20.0, 30.0, 0.15, 0.05, 120.0),
    ] {
        let plain = residual(&p);
        let zv = residual(&shaped(&p, ShaperKind::Zv));
        let exact_params = shaped(&p, ShaperKind::Exact);
        let exact = residual(&exact_params);
        let exact_impulses = *planned(&exact_params).impulses();
        let period = std::f64::consts::TAU * (p.length / p.gravity).sqrt();
        eprintln!(
            "R = {} m, l = {} m: unshaped {:.4e} m, ZV {:.3} %, exact {:.4} % of unshaped; penalty {:.3} periods; impulses {:?} at {:?}",
            p.radius,
            p.length,
            plain.sway,
            100.0 * zv.sway / plain.sway,
            100.0 * exact.sway / plain.sway,
            (exact.t_rest - plain.t_rest) / period,
            exact_impulses.amps(),
            exact_impulses.times()
        );
        assert!(
            zv.sway > 0.1 * plain.sway,
            "ZV leaves {}",
            zv.sway / plain.sway
        );
        assert!(
            exact.sway < 1e-3 * plain.sway,
            "exact leaves {}",
            exact.sway / plain.sway
        );
        assert!(exact.t_rest - plain.t_rest <= 1.5 * period + 1e-9);
        let _ = design(ShaperKind::Zvd, 1.0, 0.0);
    }
}

/// The same shaper acts on the hoist's and the trolley's moves and on a
/// speed drive's reference: each still ends exactly on its target, and the
/// driven boom, tracking the shaped reference, stops on its angle.
#[test]
fn hoist_trolley_and_speed_drive_are_shaped_too() {
    let p = Params {
        hoist: Some(Move {
            target: 0.5,
            start: 3.0,
            speed: 0.05,
            accel: 0.1,
        }),
        trolley: Some(Move {
            target: 0.6,
            start: 2.0,
            speed: 0.05,
            accel: 0.1,
        }),
        ..crane(0.492, 0.825, 0.2, 0.1, 180.0)
    };
    let motions = planned(&shaped(&p, ShaperKind::Zvd));
    let plain = planned(&p);
    let t_end = motions.rest_time().unwrap();
    let k = motions.at(t_end);
    assert_eq!(k.length.value, 0.5);
    assert_eq!(k.radius.value, 0.6);
    assert_eq!(k.length.rate, 0.0);
    // Shaped: later, and smoother (its acceleration steps are a quarter of
    // the unshaped ones at the first corner).
    assert!(t_end > plain.rest_time().unwrap());
    let a0 = motions.at(3.0 + 1e-9).length.accel;
    let b0 = plain.at(3.0 + 1e-9).length.accel;
    assert!((a0 - 0.25 * b0).abs() < 1e-12, "{a0} vs {b0}");
    // A speed drive tracking the shaped reference stops on its angle.
    let driven = Params {
        drive: Some(Drive {
            torque_limit: 1e4,
            ..Drive::new(DriveKind::Speed, 10.0, 0.2)
        }),
        hoist: None,
        trolley: None,
        ..p
    };
    let d = shaped(&driven, ShaperKind::Zvd);
    let mut m = antisway::model(&d).unwrap();
    m.advance_to(planned(&d).rest_time().unwrap() + 30.0)
        .unwrap();
    let end = m.sample();
    assert!(
        (end.slew_angle - std::f64::consts::PI).abs() < 1e-3,
        "{}",
        end.slew_angle
    );
    assert!(end.energy_residual.unwrap().abs() < 1e-9 * d.mass * d.gravity * d.length);
}

/// The sensitivity curves along the hook block's rigging and mass: the
/// exact shaper designed on heavy-hook leaves ~nothing at the design point
/// and more on either side; the design point is the same crane on every
/// axis (bit for bit); the curve's cranes are ratio × the design's.
#[test]
fn sensitivity_curves_vary_the_rigging_and_the_hook_mass() {
    use slewsway::physics::antisway::{sensitivity_along, SensitivityAxis};
    let mut over = slewsway::scenario::Scenario::default();
    over.shaper = Some(ShaperKind::Exact);
    let p = slewsway::scenario::preset("heavy-hook")
        .unwrap()
        .overridden_by(&over)
        .params("test")
        .unwrap();
    let ratios = [0.8, 1.0, 1.2];
    let along_cable = sensitivity_along(
        &p,
        ShaperKind::Exact,
        SensitivityAxis::Length,
        &ratios,
        20.0,
    )
    .unwrap();
    for axis in [SensitivityAxis::RiggingLength, SensitivityAxis::HookMass] {
        let curve = sensitivity_along(&p, ShaperKind::Exact, axis, &ratios, 20.0).unwrap();
        assert_eq!(
            curve[1].residual_sway.to_bits(),
            along_cable[1].residual_sway.to_bits(),
            "{axis:?}: the design point is the same crane"
        );
        assert!(curve[1].residual_ratio < 1e-5, "{axis:?}: {curve:?}");
        for off in [&curve[0], &curve[2]] {
            assert!(
                off.residual_ratio > 100.0 * curve[1].residual_ratio,
                "{axis:?}: {off:?}"
            );
        }
        for (pt, r) in curve.iter().zip(ratios) {
            let (l_r, m_h) = match axis {
                SensitivityAxis::RiggingLength => (p.rigging_length * r, p.hook_mass),
                _ => (p.rigging_length, p.hook_mass * r),
            };
            assert_eq!(
                (pt.rigging_length, pt.hook_mass, pt.length),
                (l_r, m_h, p.length)
            );
        }
    }
    // A single pendulum has neither.
    let single = slewsway::scenario::preset("shaped-stop")
        .unwrap()
        .params("test")
        .unwrap();
    let e = sensitivity_along(
        &single,
        ShaperKind::Zvd,
        SensitivityAxis::HookMass,
        &ratios,
        20.0,
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("hook-mass axis") && e.contains("--hook-mass"),
        "{e}"
    );
}
