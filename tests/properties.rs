//! Property tests: random valid parameters never panic and never give NaN;
//! random invalid ones are refused with a sentence that names the parameter.

use proptest::prelude::*;
use slewsway::physics::params::{self, Limits};
use slewsway::physics::*;
use slewsway::sim::{run, TimeGrid};

/// A value inside `l`, log-uniform (the ranges span decades).
fn inside(l: Limits) -> impl Strategy<Value = f64> {
    (0.0..=1.0f64).prop_map(move |u| {
        (l.min.ln() + u * (l.max.ln() - l.min.ln()))
            .exp()
            .clamp(l.min, l.max)
    })
}

/// A value outside `l`: below, above, zero, negative, or not finite.
fn outside(l: Limits) -> impl Strategy<Value = f64> {
    prop_oneof![
        (1e-6..0.999f64).prop_map(move |f| l.min * f),
        (1.001..1e6f64).prop_map(move |f| l.max * f),
        Just(0.0),
        (-1e6..-1e-9f64),
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
    ]
}

fn motion() -> impl Strategy<Value = SlewMotion> {
    prop_oneof![
        Just(SlewMotion::Uniform),
        (inside(params::TARGET_ANGLE), inside(params::MAX_ACCEL)).prop_map(|(a, e)| {
            SlewMotion::StartStop {
                target_angle: a,
                max_accel: e,
            }
        }),
    ]
}

fn valid_params() -> impl Strategy<Value = Params> {
    (
        inside(params::RADIUS),
        inside(params::LENGTH),
        inside(params::OMEGA),
        inside(params::GRAVITY),
        inside(params::MASS),
        motion(),
    )
        .prop_map(|(radius, length, omega, gravity, mass, motion)| Params {
            radius,
            length,
            omega,
            gravity,
            mass,
            motion,
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, .. ProptestConfig::default() })]

    #[test]
    fn valid_parameters_simulate_without_nan(p in valid_params()) {
        prop_assert!(p.validate().is_ok());
        // A few hundred steps of the exact model, whatever its step is.
        let m = NonlinearModel::new(&p).unwrap();
        let duration = (300.0 * m.max_step()).min(5.0);
        let grid = TimeGrid::new(duration, duration / 20.0).unwrap();
        let samples = run(ModelKind::Nonlinear, &p, &grid).unwrap();
        prop_assert_eq!(samples.len(), 21);
        for s in &samples {
            prop_assert!(s.is_finite(), "{:?}", s);
            let cable = s.payload_in_boom - glam::DVec3::new(0.0, 0.0, p.length);
            prop_assert!((cable.length() - p.length).abs() < 1e-9 * p.length);
            prop_assert!(s.tension_ratio.is_finite());
        }
        // The linear model either applies and is finite, or says why not.
        match LinearModel::new(&p) {
            Ok(m) => {
                for t in grid.times() {
                    prop_assert!(m.sample(t).is_finite());
                }
            }
            Err(e) => prop_assert!(e.to_string().contains("linear model"), "{}", e),
        }
        // Info on the parameters never prints a non-finite number.
        let json = slewsway::report::Info::new(&p).json().to_string();
        prop_assert!(!json.contains("NaN") && !json.contains("inf"), "{}", json);
    }

    #[test]
    fn invalid_parameters_are_refused_clearly(
        p in valid_params(),
        which in 0usize..7,
        bad_r in outside(params::RADIUS),
        bad_l in outside(params::LENGTH),
        bad_w in outside(params::OMEGA),
        bad_g in outside(params::GRAVITY),
        bad_m in outside(params::MASS),
        bad_a in outside(params::TARGET_ANGLE),
        bad_e in outside(params::MAX_ACCEL),
    ) {
        let mut q = p;
        let limits = match which {
            0 => { q.radius = bad_r; params::RADIUS }
            1 => { q.length = bad_l; params::LENGTH }
            2 => { q.omega = bad_w; params::OMEGA }
            3 => { q.gravity = bad_g; params::GRAVITY }
            4 => { q.mass = bad_m; params::MASS }
            5 => { q.motion = SlewMotion::StartStop { target_angle: bad_a, max_accel: 0.1 }; params::TARGET_ANGLE }
            _ => { q.motion = SlewMotion::StartStop { target_angle: 1.0, max_accel: bad_e }; params::MAX_ACCEL }
        };
        let msg = q.validate().unwrap_err().to_string();
        prop_assert!(msg.starts_with(&format!("{} {} = ", limits.name, limits.symbol)), "{}", msg);
        prop_assert!(msg.contains("it must be between"), "{}", msg);
        prop_assert!(NonlinearModel::new(&q).is_err());
        prop_assert!(LinearModel::new(&q).is_err());
    }
}
