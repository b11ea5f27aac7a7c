//! Feedback (PHYSICS.md, "sensors and feedback"): the controller interface
//! replays bit for bit, a controller that does nothing leaves the run as
//! planned, no controller drives an axis past its limits, the sensor
//! applies its latency, noise and resolution as specified, and the
//! built-in controllers reach the targets of the issue on the
//! `feedback-stop` and `gust-rejection` presets.

#![allow(clippy::unwrap_used)] // a test crate: an unwrap that fails is a failing test

use slewsway::physics::control::Track;
use slewsway::physics::params::SensorSpec;
use slewsway::physics::sensor::Sensor;
use slewsway::physics::{
    antisway, ControllerKind, ExactModel, Motions, Params, Sample, ShaperKind,
};
use slewsway::report::Measures;
use slewsway::scenario;

fn preset(name: &str) -> Params {
    scenario::preset(name)
        .unwrap()
        .params(name)
        .expect("a valid preset")
}

fn with(p: Params, kind: ControllerKind) -> Params {
    let mut p = p;
    p.control.kind = kind;
    p
}

/// The samples of `model` at k/q, k = 0..n (the grid of `simulate --dt
/// 1/q`, which a 1/q control period's instants are on).
fn samples(model: &mut ExactModel, q: f64, n: u32) -> Vec<Sample> {
    (0..=n)
        .map(|k| {
            model.advance_to(f64::from(k) / q).unwrap();
            model.sample()
        })
        .collect()
}

/// `a` and `b` are the same samples, bit for bit (the first that differs
/// otherwise, in the message).
fn same(a: &[Sample], b: &[Sample]) {
    assert_eq!(a.len(), b.len());
    if let Some(i) = (0..a.len()).find(|&i| a[i] != b[i]) {
        panic!("sample {i} differs:\n{:?}\n{:?}", a[i], b[i]);
    }
}

/// The sway sensor of a camera at the tip: 20 Hz, 0.1 s late, 5 mm noise.
fn camera() -> SensorSpec {
    SensorSpec {
        rate: 20.0,
        latency: 0.1,
        noise: 0.005,
        resolution: 0.0,
        seed: 3.0,
    }
}

#[test]
fn a_controlled_run_equals_its_recorded_commands_replayed() {
    // Unshaped, and on top of ZVD (where the controller follows the plan's
    // own sway, a second model run alongside).
    for shaper in [ShaperKind::None, ShaperKind::Zvd] {
        let mut p = preset("feedback-stop");
        p.control.sensor = camera();
        p.shaper = slewsway::physics::Shaping::new(shaper);
        let mut controlled = antisway::model(&p).unwrap();
        let a = samples(&mut controlled, 10.0, 400);
        let record = controlled.control().unwrap().record().to_vec();
        assert_eq!(record.len(), 801, "one command per control instant to 40 s");
        assert!(record.iter().any(|c| c.slew.unwrap() != 0.0));
        // The same crane without its controller, played the recorded track.
        let open = with(p, ControllerKind::None);
        let mut replay = ExactModel::new(&open, antisway::planned(&open).unwrap())
            .unwrap()
            .with_controller(Box::new(Track::new(record)));
        let b = samples(&mut replay, 10.0, 400);
        same(&a, &b);
    }
}

#[test]
fn pd_with_zero_gains_is_the_open_loop_run() {
    // A trolley move, so that both runs take the general step.
    let mut p = preset("feedback-stop");
    p.trolley.as_mut().unwrap().target = 27.0;
    p.control.kind = ControllerKind::Pd;
    p.control.gain_p = Some(0.0);
    p.control.gain_d = Some(0.0);
    let mut pd = antisway::model(&p).unwrap();
    let mut none = antisway::model(&with(p, ControllerKind::None)).unwrap();
    same(&samples(&mut pd, 20.0, 800), &samples(&mut none, 20.0, 800));
}

#[test]
fn no_controller_drives_an_axis_past_its_limits() {
    for kind in [ControllerKind::Pd, ControllerKind::Lqr] {
        for name in ["feedback-stop", "gust-rejection"] {
            let mut p = with(preset(name), kind);
            p.control.sensor = camera();
            let motions = scenario::preset(name)
                .unwrap()
                .operator
                .map(|commands| Motions::operated(&p, &commands).unwrap());
            let mut m = match motions {
                Some(motions) => ExactModel::operated(&p, motions).unwrap(),
                None => antisway::model(&p).unwrap(),
            };
            let trolley = p.trolley.unwrap();
            let (omega, eps) = (p.omega, 0.02);
            let tol = 1.0 + 1e-9;
            for i in 0..=6000 {
                let t = f64::from(i) * 0.01;
                m.advance_to(t).unwrap();
                let k = m.kinematics(t);
                assert!(k.slew.rate.abs() <= omega * tol, "{name} {kind:?} φ̇ at {t}");
                assert!(k.slew.accel.abs() <= eps * tol, "{name} {kind:?} φ̈ at {t}");
                assert!(
                    k.radius.rate.abs() <= trolley.speed * tol,
                    "{name} Ṙ at {t}"
                );
                assert!(
                    k.radius.accel.abs() <= trolley.accel * tol,
                    "{name} R̈ at {t}"
                );
            }
            // The energy ledger still closes: the drives' work is what moved it.
            let s = m.sample();
            let scale = p.mass * p.gravity * p.length;
            assert!(
                s.energy_residual.unwrap().abs() < 1e-6 * scale,
                "{name} {kind:?}: energy residual {}",
                s.energy_residual.unwrap()
            );
        }
    }
}

#[test]
fn the_sensor_applies_its_latency_noise_and_resolution() {
    let spec = SensorSpec {
        rate: 20.0,
        latency: 0.1,
        noise: 0.005,
        resolution: 0.001,
        seed: 11.0,
    };
    let mut sensor = Sensor::new(spec, 1e9);
    let truth = |t: f64| [0.3 * (0.57 * t).sin(), -0.1 * t];
    let mut errors = Vec::new();
    for j in 0..20_000u32 {
        let t = sensor.next_sample().unwrap();
        assert_eq!(t, f64::from(j) / 20.0, "sampled at j/f_s");
        sensor.take(t, truth(t), [0.0, 25.0]);
    }
    let delivered = sensor.delivered(3.0).to_vec();
    // Taken up to 2.9 s (58 samples from t = 0): the latency holds back the rest.
    assert_eq!(delivered.len(), 59);
    assert_eq!(delivered.last().unwrap().t, 2.9);
    for r in sensor.delivered(1e9) {
        for axis in 0..2 {
            let steps = r.offset[axis] / spec.resolution;
            assert!(
                (steps - steps.round()).abs() < 1e-6,
                "a multiple of the resolution"
            );
            errors.push(r.offset[axis] - truth(r.t)[axis]);
        }
    }
    let n = errors.len() as f64;
    let mean = errors.iter().sum::<f64>() / n;
    let sd = (errors.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / n).sqrt();
    // σ² plus the rounding's q²/12.
    let expected = (spec.noise.powi(2) + spec.resolution.powi(2) / 12.0).sqrt();
    assert!(mean.abs() < 4.0 * expected / n.sqrt(), "zero-mean: {mean}");
    assert!(
        (sd / expected - 1.0).abs() < 0.02,
        "σ: {sd} against {expected}"
    );
    // The same seed, the same readings; another seed, others.
    let again = |seed: f64| {
        let mut s = Sensor::new(SensorSpec { seed, ..spec }, 1e9);
        s.take(0.0, [0.0; 2], [0.0; 2]);
        let first = s.delivered(1.0).first().unwrap().offset;
        first
    };
    assert_eq!(again(11.0), again(11.0));
    assert_ne!(again(11.0), again(12.0));
}

#[test]
fn the_controlled_run_reads_the_sensor_late() {
    let mut p = preset("feedback-stop");
    p.control.sensor = camera();
    let mut m = antisway::model(&p).unwrap();
    m.advance_to(10.0).unwrap();
    let sensor = m.control().unwrap().sensor();
    let latest = sensor.delivered(10.0).last().unwrap();
    assert_eq!(
        latest.t, 9.9,
        "the reading delivered at 10 s was taken 0.1 s earlier"
    );
}

/// The measures of a preset's run under `kind`, with `sensor`.
fn measures(name: &str, kind: ControllerKind, sensor: SensorSpec) -> Measures {
    let mut p = with(preset(name), kind);
    p.control.sensor = sensor;
    let motions = scenario::preset(name)
        .unwrap()
        .operator
        .map(|commands| Motions::operated(&p, &commands).unwrap());
    Measures::measure(&p, motions, 20.0, 0.05).unwrap()
}

#[test]
fn lqr_settles_the_tower_cranes_stop_within_a_sway_period() {
    let p = preset("feedback-stop");
    let period = std::f64::consts::TAU * (p.length / p.gravity).sqrt();
    let open = measures("feedback-stop", ControllerKind::None, SensorSpec::default());
    assert_eq!(open.settle_time, None, "open loop does not settle in 20 s");
    let lqr = measures("feedback-stop", ControllerKind::Lqr, SensorSpec::default());
    let settle = lqr.settle_time.unwrap();
    assert!(
        settle < period,
        "settles in {settle} s, one period is {period} s"
    );
    assert!(lqr.stop_error.unwrap().abs() < 0.1f64.to_radians());
    let camera = measures("feedback-stop", ControllerKind::Lqr, camera());
    let settle = camera.settle_time.unwrap();
    assert!(settle < 1.5 * period, "with a camera: {settle} s");
    assert!(camera.stop_error.unwrap().abs() < 0.1f64.to_radians());
}

#[test]
fn feedback_halves_a_gusts_excursion() {
    let open = measures(
        "gust-rejection",
        ControllerKind::None,
        SensorSpec::default(),
    );
    let open = open.gust_excursion.unwrap();
    for kind in [ControllerKind::Pd, ControllerKind::Lqr] {
        let fed = measures("gust-rejection", kind, SensorSpec::default());
        let fed = fed.gust_excursion.unwrap();
        assert!(
            fed < 0.5 * open,
            "{kind:?}: {fed} m against {open} m open loop"
        );
    }
}

/// Shaper + feedback is never worse than either alone: on the tower
/// crane's stop, with the ideal sensor and with a camera, every shaper
/// under PD and under LQR settles no later than the shaper alone and than
/// the controller alone (`None`, never settling, is the latest). With a
/// gust in the middle of the move, which no shaper plans for, it settles
/// where the shaper alone does not (ZV + LQR there settles 4 % later than
/// LQR alone, whose move ends 5.5 s sooner).
#[test]
fn shaper_and_feedback_are_never_worse_than_either_alone() {
    let settle = |p: &Params| {
        Measures::measure(p, None, 20.0, 0.05)
            .unwrap()
            .settle_time
            .unwrap_or(f64::INFINITY)
    };
    let gusty = {
        let mut p = preset("feedback-stop");
        p.wind.area = 15.0;
        p.wind.gust_speed = 10.0;
        p.wind.gust_start = 12.0;
        p.wind.gust_duration = 8.0;
        p
    };
    let mut noisy = preset("feedback-stop");
    noisy.control.sensor = camera();
    for (case, base, against_feedback) in [
        ("the stop", preset("feedback-stop"), true),
        ("with a camera", noisy, true),
        ("a gust in the move", gusty, false),
    ] {
        for shaper in [
            ShaperKind::Zv,
            ShaperKind::Zvd,
            ShaperKind::Ei,
            ShaperKind::Exact,
        ] {
            let mut shaped = with(base, ControllerKind::None);
            shaped.shaper = slewsway::physics::Shaping::new(shaper);
            let alone = settle(&shaped);
            for kind in [ControllerKind::Pd, ControllerKind::Lqr] {
                let fed = settle(&with(base, kind));
                let both = settle(&with(shaped, kind));
                assert!(
                    both.is_finite() && both <= alone && (both <= fed || !against_feedback),
                    "{case}, {shaper:?} + {kind:?}: settles in {both} s, \
                     the shaper alone {alone} s, {kind:?} alone {fed} s"
                );
            }
        }
    }
}

/// On an undisturbed run the feedback leaves a shaper that cancels its sway
/// alone: the exact shaper's stop under LQR is its open-loop stop (the
/// correction a rounding of the prediction, the payload within a
/// micrometre); under a gust the same controller acts.
#[test]
fn feedback_leaves_an_undisturbed_exact_shaper_alone() {
    let mut p = with(preset("feedback-stop"), ControllerKind::None);
    p.shaper = slewsway::physics::Shaping::new(slewsway::physics::ShaperKind::Exact);
    let plan = antisway::planned(&p).unwrap();
    let end = plan.rest_time().unwrap() + 10.0;
    let n = (end * 20.0).ceil() as u32;
    let open = samples(&mut ExactModel::new(&p, plan.clone()).unwrap(), 20.0, n);
    let largest = |model: &ExactModel| {
        model
            .control()
            .unwrap()
            .record()
            .iter()
            .map(|c| {
                c.slew
                    .unwrap_or(0.0)
                    .abs()
                    .max(c.trolley.unwrap_or(0.0).abs())
            })
            .fold(0.0, f64::max)
    };
    let mut fed = ExactModel::new(&with(p, ControllerKind::Lqr), plan.clone()).unwrap();
    let closed = samples(&mut fed, 20.0, n);
    assert!(largest(&fed) < 1e-6, "largest deflection {}", largest(&fed));
    let apart = open
        .iter()
        .zip(&closed)
        .map(|(a, b)| (a.payload_in_world - b.payload_in_world).length())
        .fold(0.0, f64::max);
    assert!(apart < 1e-6, "{apart} m apart");
    // A gust the plan does not know of: the feedback moves the axes.
    let mut gusty = with(p, ControllerKind::Lqr);
    gusty.wind.area = 15.0;
    gusty.wind.gust_speed = 10.0;
    gusty.wind.gust_start = 12.0;
    gusty.wind.gust_duration = 8.0;
    let mut fed = ExactModel::new(&gusty, antisway::planned(&gusty).unwrap()).unwrap();
    samples(&mut fed, 20.0, n);
    assert!(largest(&fed) > 0.05, "largest deflection {}", largest(&fed));
}
