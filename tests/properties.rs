//! Property tests over the full valid and invalid ranges, 10,000 cases each
//! at the library level (parameters, scenario files, links) and 500 through
//! the command line: valid input never panics and never gives NaN, and
//! invalid input is refused with a sentence that names the parameter.
//!
//! Every number of the parameter table is drawn, in and out of its row's
//! range, so a new row is covered without touching this file.

use proptest::prelude::*;
use slewsway::format;
use slewsway::physics::antisway;
use slewsway::physics::params::{self, Limits, Wind};
use slewsway::physics::*;
use slewsway::report::Info;
use slewsway::scenario::table::{ParamRow, Section, ROWS};
use slewsway::scenario::Scenario;
use slewsway::share;

/// The stiffness rule's sentence (a drive that damps its boom faster than
/// `params::MAX_DRIVE_RATE`, eleven decades above a crane's).
const STIFF: &str = "the boom drive damps the boom at";

/// The least number of cases of each library-level property.
const CASES: u32 = 10_000;
/// The least number of cases of the command-line property (a process each).
const CLI_CASES: u32 = 500;

/// `floor` cases, or more where `PROPTEST_CASES` asks for more (CI or a
/// long local run raises it; nothing lowers it under the floor). The cases
/// are drawn from a fixed seed, so that a run is the same run everywhere
/// (CI included); `PROPTEST_RNG_SEED=N` draws others (a long local run
/// should: `valid_parameters_run_without_nan` then finds machines the
/// integrator could not step, issue 19, such as
/// `the_stiffest_motor_drive_under_wind_steps`).
fn config(floor: u32) -> ProptestConfig {
    let defaults = ProptestConfig::default();
    ProptestConfig {
        cases: cases_at_least(floor),
        failure_persistence: None,
        max_global_rejects: 1_000_000,
        rng_seed: if std::env::var_os("PROPTEST_RNG_SEED").is_some() {
            defaults.rng_seed
        } else {
            proptest::test_runner::RngSeed::Fixed(SEED)
        },
        ..defaults
    }
}

/// The cases' seed where `PROPTEST_RNG_SEED` gives none.
const SEED: u64 = 20_261_221;

/// A machine the parameter table accepts that the integrator could not
/// step (found by `valid_parameters_run_without_nan` on a random seed): a
/// 1 µkg·m² motor-driven boom under a 1000 t load on a 1 cm cable in a
/// 60 m/s wind. It steps since a step that misses the energy balance by
/// more than round-off's reach is halved (`ExactModel::balance_miss`).
#[test]
fn the_stiffest_motor_drive_under_wind_steps() {
    let mut p = Params {
        radius: 100.0,
        length: 0.01,
        omega: 1e-4,
        gravity: 0.1,
        mass: 1e6,
        motion: SlewMotion::Uniform,
        drive: Some(slewsway::physics::Drive {
            kind: slewsway::physics::DriveKind::Motor,
            inertia: 1e-6,
            stall_torque: 1e-9,
            no_load_rate: 1e-4,
            friction: 0.0,
            coulomb: 0.0,
            torque_limit: 1e-9,
            gain_p: None,
            gain_i: None,
        }),
        ..Params::default()
    };
    p.wind.speed = 60.0;
    p.wind.from_deg = 112.0;
    p.wind.area = 0.001;
    p.wind.cd = 0.1;
    assert!(p.validate().is_ok());
    let mut m = antisway::model(&p).unwrap();
    let t = 3.0 * m.max_step();
    m.advance_to(t).unwrap();
    assert!(m.sample().is_finite());
}

/// `PROPTEST_CASES` where it is a number above `floor`, else `floor`.
fn cases_at_least(floor: u32) -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.trim().parse::<u32>().ok())
        .map_or(floor, |n| n.max(floor))
}

#[test]
fn the_case_count_reads_proptest_cases_with_a_floor() {
    // The environment of this process decides the expected value.
    let asked = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.trim().parse::<u32>().ok());
    assert_eq!(cases_at_least(500), asked.map_or(500, |n| n.max(500)));
    assert!(cases_at_least(10_000) >= 10_000);
}

/// A value inside `l`, log-uniform (the ranges span decades; from a tenth of
/// the top when the range starts at 0), ends included.
fn inside(l: Limits) -> impl Strategy<Value = f64> {
    let low = if l.min > 0.0 { l.min } else { 1e-6 * l.max };
    prop_oneof![
        1 => Just(l.min),
        1 => Just(l.max),
        18 => (0.0..=1.0f64).prop_map(move |u| {
            (low.ln() + u * (l.max.ln() - low.ln()))
                .exp()
                .clamp(l.min, l.max)
        }),
    ]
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
        Just(1e300),
    ]
    // Where 0 is allowed (a start time, no drag), below the range is negative.
    .prop_map(move |v| {
        if v >= l.min && v <= l.max {
            -1.0 - v
        } else {
            v
        }
    })
}

fn motion() -> impl Strategy<Value = SlewMotion> {
    prop_oneof![
        Just(SlewMotion::Uniform),
        (inside(params::STOP_ANGLE), inside(params::MAX_ACCEL)).prop_map(|(a, e)| {
            SlewMotion::StartStop {
                stop_angle: a,
                max_accel: e,
            }
        }),
    ]
}

/// A hoist or trolley move within `l`, or none.
fn a_move(l: params::MoveLimits) -> impl Strategy<Value = Option<Move>> {
    prop::option::of(
        (
            inside(l.target),
            inside(l.start),
            inside(l.speed),
            inside(l.accel),
        )
            .prop_map(|(target, start, speed, accel)| Move {
                target,
                start,
                speed,
                accel,
            }),
    )
}

/// A hook block (its mass, kg, and the rigging's length, m), or none (0, 0).
fn a_hook() -> impl Strategy<Value = (f64, f64)> {
    prop_oneof![
        3 => Just((0.0, 0.0)),
        1 => (
            inside(Limits { min: 1e-3, ..params::HOOK_MASS }),
            inside(Limits { min: params::RIGGING_MIN, ..params::RIGGING_LENGTH }),
        ),
    ]
}

/// A wind that goes together (a gust with its duration, turbulence with a
/// mean wind, an area wherever the air moves), or still air.
/// A controller (and its sensor) or none; it applies where the crane has
/// trolley limits and no drive (validation refuses the rest, in a sentence).
fn a_control() -> impl Strategy<Value = Control> {
    let on = (
        prop_oneof![Just(ControllerKind::Pd), Just(ControllerKind::Lqr)],
        inside(Limits {
            min: 0.01,
            max: 1.0,
            ..params::CONTROL_PERIOD
        }),
        prop_oneof![Just(0.0), 5.0..100.0f64],
        prop_oneof![
            Just(0.0),
            inside(Limits {
                max: 0.5,
                ..params::SENSOR_LATENCY
            })
        ],
        prop_oneof![
            Just(0.0),
            inside(Limits {
                max: 0.05,
                ..params::SENSOR_NOISE
            })
        ],
        0u32..1000,
    )
        .prop_map(|(kind, period, rate, latency, noise, seed)| Control {
            kind,
            period,
            sensor: SensorSpec {
                rate,
                latency,
                noise,
                resolution: 0.0,
                seed: f64::from(seed),
            },
            ..Control::default()
        });
    prop_oneof![3 => Just(Control::default()), 1 => on]
}

fn a_wind() -> impl Strategy<Value = Wind> {
    let some = (
        (
            inside(params::WIND_SPEED),
            0.0..=360.0f64,
            inside(Limits {
                min: 1e-3,
                ..params::WIND_AREA
            }),
            inside(Limits {
                min: 0.1,
                ..params::WIND_CD
            }),
        ),
        prop::option::of((
            inside(Limits {
                min: 0.1,
                ..params::GUST_SPEED
            }),
            inside(params::GUST_START),
            inside(Limits {
                min: 0.1,
                ..params::GUST_DURATION
            }),
        )),
        prop_oneof![3 => Just(0.0), 1 => inside(Limits { min: 0.01, ..params::TURBULENCE })],
        0u32..100_000,
    )
        .prop_map(|((speed, from_deg, area, cd), gust, turbulence, seed)| {
            let (gust_speed, gust_start, gust_duration) = gust.unwrap_or((0.0, 0.0, 0.0));
            Wind {
                speed,
                from_deg,
                area,
                cd,
                gust_speed,
                gust_start,
                gust_duration,
                turbulence: if speed > 0.0 { turbulence } else { 0.0 },
                seed: f64::from(seed),
            }
        });
    prop_oneof![3 => Just(Wind::default()), 1 => some]
}

fn valid_params() -> impl Strategy<Value = Params> {
    // Every valid machine, however stiff its drive: the model runs them all.
    any_params().prop_filter("valid", |p| p.validate().is_ok())
}

fn any_params() -> impl Strategy<Value = Params> {
    (
        (
            inside(params::RADIUS),
            inside(params::LENGTH),
            inside(params::OMEGA),
            inside(params::GRAVITY),
            inside(params::MASS),
            motion(),
        ),
        (
            a_move(params::HOIST),
            a_move(params::TROLLEY),
            prop_oneof![Just(0.0), inside(params::DRAG)],
            a_drive(),
            a_shaper(),
        ),
        (a_hook(), a_wind(), a_control()),
    )
        .prop_map(
            |(
                (radius, length, omega, gravity, mass, motion),
                (hoist, trolley, drag, drive, shaper),
                ((hook_mass, rigging_length), wind, control),
            )| {
                let p = Params {
                    radius,
                    length,
                    omega,
                    gravity,
                    mass,
                    motion,
                    hoist,
                    trolley,
                    drag,
                    drive,
                    shaper,
                    hook_mass,
                    rigging_length,
                    wind,
                    control: Control::default(),
                };
                // A shaper only where there is a command to shape; a
                // controller where it has a trolley and a prescribed slew.
                let controllable = p.trolley.is_some() && p.drive.is_none();
                Params {
                    shaper: if p.can_shape() { shaper } else { Shaping::NONE },
                    control: if controllable {
                        control
                    } else {
                        Control::default()
                    },
                    ..p
                }
            },
        )
}

/// A linear input shaper (the exact one iterates on the model: too slow for
/// thousands of cases; tests/shaping.rs checks it), or none.
fn a_shaper() -> impl Strategy<Value = Shaping> {
    prop::option::of(
        (
            prop_oneof![
                Just(ShaperKind::Zv),
                Just(ShaperKind::Zvd),
                Just(ShaperKind::Zvdd),
                Just(ShaperKind::Ei)
            ],
            prop::option::of(0.05..50.0_f64),
            prop_oneof![Just(0.0), 0.0..0.9_f64],
        )
            .prop_map(|(kind, design_length, zeta)| Shaping {
                design_length,
                zeta,
                ..Shaping::new(kind)
            }),
    )
    .prop_map(Option::unwrap_or_default)
}

/// A drive within its limits, or none.
fn a_drive() -> impl Strategy<Value = Option<Drive>> {
    prop::option::of(
        (
            prop_oneof![Just(DriveKind::Motor), Just(DriveKind::Speed)],
            inside(params::BOOM_INERTIA),
            inside(params::STALL_TORQUE),
            inside(params::NO_LOAD_RATE),
            inside(params::VISCOUS_FRICTION),
            inside(params::TORQUE_LIMIT),
        )
            .prop_map(|(kind, inertia, torque, rate, friction, limit)| Drive {
                stall_torque: torque,
                no_load_rate: rate,
                friction,
                torque_limit: limit,
                ..Drive::new(kind, inertia, rate)
            }),
    )
}

/// A value given for one row: in its range or out of it.
#[derive(Debug, Clone, Copy)]
struct Given {
    row: &'static ParamRow,
    value: f64,
    valid: bool,
}

/// Any subset of the table's rows with values in and out of range; of rows
/// that set the same parameter (ω, T) at most one. (The shaper's rows are
/// left to tests/shaping.rs and tests/cli.rs: the exact shaper's design is
/// too slow for thousands of cases.)
fn given_rows() -> impl Strategy<Value = Vec<Given>> {
    let per_row: Vec<_> = ROWS
        .iter()
        // The shaper's, the hook block's, the wind's and the feedback's rows
        // go together by rules of their own (tests/hook_wind.rs,
        // tests/feedback.rs, tests/cli.rs).
        .filter(|row| {
            !matches!(
                row.section,
                Section::Shaper | Section::Hook | Section::Wind | Section::Control
            )
        })
        .map(|row| {
            prop_oneof![
                2 => Just(None),
                2 => inside(row.limits).prop_map(move |value| Some(Given { row, value, valid: true })),
                1 => outside(row.limits).prop_map(move |value| Some(Given { row, value, valid: false })),
            ]
        })
        .collect();
    per_row.prop_map(|all| {
        let mut out: Vec<Given> = Vec::new();
        for g in all.into_iter().flatten() {
            if !out.iter().any(|o| g.row.excludes.contains(&o.row.key)) {
                out.push(g);
            }
        }
        out
    })
}

fn drive_kind() -> impl Strategy<Value = Option<DriveKind>> {
    prop_oneof![
        3 => Just(None),
        1 => Just(Some(DriveKind::Motor)),
        1 => Just(Some(DriveKind::Speed))
    ]
}

fn motion_kind() -> impl Strategy<Value = Option<MotionKind>> {
    prop_oneof![
        Just(None),
        Just(Some(MotionKind::Uniform)),
        Just(Some(MotionKind::StartStop))
    ]
}

/// A number as TOML writes it (nan and inf included).
fn toml_number(v: f64) -> String {
    if v.is_nan() {
        "nan".to_string()
    } else if v.is_infinite() {
        if v > 0.0 { "inf" } else { "-inf" }.to_string()
    } else {
        let s = format::round_trip(v);
        if s.contains(['.', 'e']) {
            s
        } else {
            format!("{s}.0")
        }
    }
}

/// What the scenario's rules say of `given` with the motion `kind` and the
/// `drive`, in the order it applies them: `Ok`, or the words the refusal
/// must contain.
fn expected(
    given: &[Given],
    kind: Option<MotionKind>,
    drive: Option<DriveKind>,
) -> Result<(), String> {
    if kind == Some(MotionKind::Uniform) {
        if let Some(d) = given.iter().find(|g| g.row.start_stop) {
            return Err(d.row.limits.name.to_string());
        }
    }
    if let Some(bad) = given.iter().find(|g| !g.valid) {
        return Err(bad.row.limits.name.to_string());
    }
    if drive.is_none() {
        if let Some(d) = given.iter().find(|g| g.row.drive_detail) {
            return Err(d.row.limits.name.to_string());
        }
    } else if !given.iter().any(|g| g.row.key == "boom_inertia") {
        return Err("moment of inertia".to_string());
    }
    Ok(())
}

/// Every valid given value reads back from `p` (to round-off).
fn reads_back(p: &Params, given: &[Given]) -> Result<(), TestCaseError> {
    for g in given.iter().filter(|g| g.valid) {
        let back = (g.row.get)(p);
        prop_assert!(
            back.is_some_and(|b| (b - g.value).abs() <= 1e-12 * g.value.abs()),
            "{} = {} read back as {:?}",
            g.row.key,
            g.value,
            back
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(config(CASES))]

    /// Every valid set of parameters builds the exact model, steps it a few
    /// times without NaN on the cable's sphere, and reports finite numbers;
    /// the linear model applies or says why not.
    #[test]
    fn valid_parameters_run_without_nan(p in valid_params()) {
        prop_assert!(p.validate().is_ok());
        let mut m = antisway::model(&p).unwrap();
        // Every machine the table allows steps, however stiff its drive.
        let t = 3.0 * m.max_step();
        m.advance_to(t).map_err(|e| TestCaseError::fail(format!("{e} for {p:?}")))?;
        let s = m.sample();
        prop_assert!(s.is_finite(), "{:?}", s);
        // Both lengths kept: the cable's (to the hook, if there is one) and
        // the rigging's.
        let tip = slewsway::physics::frames::boom_tip_in_world(s.slew_angle, s.radius);
        let hook = s.hook_in_world.unwrap_or(s.payload_in_world);
        prop_assert!(((hook - tip).length() - s.length).abs() < 1e-9 * s.length);
        if let Some(h) = s.hook_in_world {
            let l_r = p.rigging_length;
            prop_assert!(((s.payload_in_world - h).length() - l_r).abs() < 1e-9 * l_r.max(s.length));
        }
        match LinearModel::new(&p) {
            Ok(m) => prop_assert!(m.sample(1.0).is_finite()),
            Err(e) => prop_assert!(e.to_string().contains("linear model"), "{}", e),
        }
        let json = Info::new(&p).json().to_string();
        prop_assert!(!json.contains("NaN") && !json.contains("inf"), "{}", json);
        // A scenario file of these parameters reads back the same crane,
        // every field to the bit but the stop angle, which the file keeps
        // in degrees (to a few ulp).
        let text = Scenario::from_params(&p).to_toml();
        let mut back = Scenario::parse(&text, "x").unwrap().params("x").unwrap();
        if let (
            SlewMotion::StartStop { stop_angle: a, .. },
            SlewMotion::StartStop { stop_angle: b, .. },
        ) = (p.motion, &mut back.motion)
        {
            prop_assert!((a - *b).abs() <= 4.0 * f64::EPSILON * a.abs(), "{} vs {}", a, b);
            *b = a;
        }
        prop_assert_eq!(back, p, "through\n{}", text);
        // A link of them too: every row of the table to the link's 12
        // digits, and the motion's, the drive's and the shaper's kinds.
        let settings = slewsway::settings::Settings {
            params: p,
            preset: None,
            ..Default::default()
        };
        let query = share::query_from_state(&settings);
        let (link, errors) = share::params_from_query(&query);
        prop_assert!(errors.is_empty(), "{:?} from {}", errors, query);
        let q = link.start.settings.unwrap().params;
        for row in ROWS {
            match ((row.get)(&p), (row.get)(&q)) {
                // (A derived value, a speed loop's default gain, from several
                // numbers each rounded to 12 digits.)
                (Some(a), Some(b)) => prop_assert!(
                    (a - b).abs() <= if row.derived.is_some() { 1e-10 } else { 1e-11 } * a.abs(),
                    "{}: {} vs {} through {}", row.key, a, b, query
                ),
                (a, b) => prop_assert_eq!(a, b, "{} through {}", row.key, query),
            }
        }
        prop_assert_eq!(q.motion.kind(), p.motion.kind());
        prop_assert_eq!(q.drive.map(|d| d.kind), p.drive.map(|d| d.kind));
        prop_assert_eq!(q.shaper.kind, p.shaper.kind);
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
        bad_a in outside(params::STOP_ANGLE),
        bad_e in outside(params::MAX_ACCEL),
    ) {
        let mut q = p;
        let limits = match which {
            0 => { q.radius = bad_r; params::RADIUS }
            1 => { q.length = bad_l; params::LENGTH }
            2 => { q.omega = bad_w; params::OMEGA }
            3 => { q.gravity = bad_g; params::GRAVITY }
            4 => { q.mass = bad_m; params::MASS }
            5 => { q.motion = SlewMotion::StartStop { stop_angle: bad_a, max_accel: 0.1 }; params::STOP_ANGLE }
            _ => { q.motion = SlewMotion::StartStop { stop_angle: 1.0, max_accel: bad_e }; params::MAX_ACCEL }
        };
        let msg = q.validate().unwrap_err().to_string();
        prop_assert!(msg.starts_with(&format!("{} {} = ", limits.name, limits.symbol)), "{}", msg);
        prop_assert!(msg.contains("it must be between"), "{}", msg);
        // Numbers in messages stay short (1e300, not three hundred digits).
        prop_assert!(msg.len() < 200, "{}", msg);
        prop_assert!(antisway::model(&q).is_err());
        prop_assert!(LinearModel::new(&q).is_err());
    }

    /// A scenario file with any values for any keys gives the parameters it
    /// names, or one sentence naming the first parameter it cannot use.
    #[test]
    fn scenario_files(given in given_rows(), kind in motion_kind(), drive in drive_kind()) {
        let mut text = String::new();
        for sec in Section::ALL {
            if let Some(t) = sec.toml_table() {
                text.push_str(&format!("[{t}]\n"));
                if let (Section::Motion, Some(k)) = (sec, kind) {
                    text.push_str(&format!("kind = \"{}\"\n", k.name()));
                }
                if let (Section::Drive, Some(d)) = (sec, drive) {
                    text.push_str(&format!("kind = \"{}\"\n", d.name()));
                }
            }
            for g in given.iter().filter(|g| g.row.section == sec) {
                text.push_str(&format!("{} = {}\n", g.row.toml, toml_number(g.value)));
            }
        }
        let result = Scenario::parse(&text, "f.toml").unwrap().params("f.toml");
        match (expected(&given, kind, drive), result) {
            (Ok(()), Ok(p)) => reads_back(&p, &given)?,
            // A drive whose numbers are each in range may together damp the
            // boom faster than any model steps: refused in one sentence.
            (Ok(()), Err(e)) if drive.is_some() && e.to_string().contains(STIFF) => {}
            (Err(name), Err(e)) => {
                let e = e.to_string();
                prop_assert!(e.starts_with("f.toml: ") && e.contains(&name), "{} lacks {}", e, name);
                prop_assert!(!e.contains('\n') && e.len() < 300, "{}", e);
            }
            (want, got) => prop_assert!(false, "{:?} but {:?} for\n{}", want, got, text),
        }
    }

    /// A link with any values gives every valid one, and one sentence for
    /// each one it ignores.
    #[test]
    fn links(given in given_rows(), kind in motion_kind(), drive in drive_kind()) {
        let mut pairs: Vec<String> = given
            .iter()
            .map(|g| format!("{}={}", g.row.url, format::round_trip(g.value)))
            .collect();
        if let Some(k) = kind {
            pairs.push(format!("motion={}", k.name()));
        }
        if let Some(d) = drive {
            pairs.push(format!("drive={}", d.name()));
        }
        let (link, errors) = share::params_from_query(&pairs.join("&"));
        let invalid = given.iter().filter(|g| !g.valid).count();
        let conflict = kind == Some(MotionKind::Uniform)
            && given.iter().any(|g| g.valid && g.row.start_stop);
        // What is left after the ignored values: refused whole by the drive's rules?
        let kept: Vec<Given> = given
            .iter()
            .copied()
            .filter(|g| g.valid && !(conflict && g.row.start_stop))
            .collect();
        let stiff = errors.iter().any(|e| e.contains(STIFF));
        let refused = expected(&kept, kind.filter(|_| !conflict), drive).is_err() || stiff;
        prop_assert_eq!(
            errors.len(),
            invalid + usize::from(conflict) + usize::from(refused),
            "{:?}",
            errors
        );
        for g in given.iter().filter(|g| !g.valid) {
            prop_assert!(errors.iter().any(|e| e.starts_with(&format!("{}=", g.row.url))), "{:?}", errors);
        }
        if !pairs.is_empty() && !refused {
            let s = link.start.settings.unwrap();
            reads_back(&s.params, &kept)?;
        }
    }

    #[test]
    fn any_text_as_a_link_never_panics(q in ".{0,200}") {
        let _ = share::params_from_query(&q);
    }

    #[test]
    fn any_text_as_a_scenario_never_panics(text in "[a-z_=\\[\\]. 0-9\"\n-]{0,120}") {
        if let Ok(s) = Scenario::parse(&text, "f") {
            let _ = s.params("f");
        }
    }
}

proptest! {
    #![proptest_config(config(CLI_CASES))]

    /// `slewsway info --json` with any flags of the table: the JSON of the
    /// parameters given (exit 0), or exit 2 and one line naming the parameter.
    #[test]
    fn the_command_line(given in given_rows(), kind in motion_kind(), drive in drive_kind()) {
        let mut args: Vec<String> = vec!["info".into(), "--json".into()];
        for g in &given {
            // `--flag=value`: a value such as -inf would read as a flag on its own.
            args.push(format!("--{}={}", g.row.flag, format::round_trip(g.value)));
        }
        if let Some(k) = kind {
            args.push("--motion".into());
            args.push(k.name().into());
        }
        if let Some(d) = drive {
            args.push("--drive".into());
            args.push(d.name().into());
        }
        let out = assert_cmd::Command::cargo_bin("slewsway").unwrap().args(&args).output().unwrap();
        let (stdout, stderr) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
        // --drive replaces the slewing motion: with --motion it is refused.
        let want = match (kind, drive) {
            (Some(_), Some(_)) => Err("cannot be used with".to_string()),
            _ => expected(&given, kind, drive),
        };
        match want {
            Ok(()) if drive.is_some() && stderr.contains(STIFF) => {
                prop_assert_eq!(out.status.code(), Some(2));
            }
            Ok(()) => {
                prop_assert_eq!(out.status.code(), Some(0), "{:?}: {}", args, stderr);
                let json: serde_json::Value = serde_json::from_str(&stdout).unwrap();
                for g in &given {
                    // A row at the value it is left out at (drag 0) is not written.
                    let v = json[g.row.key].as_f64().or(g.row.omitted_at).unwrap();
                    prop_assert!((v - g.value).abs() <= 1e-12 * g.value.abs(), "{}: {} vs {}", g.row.key, v, g.value);
                }
            }
            Err(name) => {
                prop_assert_eq!(out.status.code(), Some(2), "{:?}: {}", args, stdout);
                if drive.is_none() || kind.is_none() {
                    prop_assert_eq!(stderr.lines().count(), 1, "{}", stderr);
                }
                prop_assert!(stderr.contains(&name), "{:?}: {} lacks {}", args, stderr, name);
            }
        }
    }
}

/// Values outside a row's range: below it (or negative where it starts at
/// 0), above it, and not a number.
fn bad_values(l: Limits) -> [f64; 3] {
    let below = if l.min > 0.0 { 0.5 * l.min } else { -1.0 };
    [below, 2.0 * l.max.max(1.0), f64::NAN]
}

/// Every row of the parameter table made invalid, in every front end (the
/// library, a scenario file, a link, the command line), is refused with a
/// sentence naming it; over a preset with a speed drive, a start–stop slew
/// and a shaper, so that every section applies.
#[test]
fn every_row_made_invalid_is_refused_in_every_front_end() {
    let preset = "tower-crane-shaped";
    let base = slewsway::scenario::preset(preset).unwrap();
    for row in ROWS {
        let name = row.limits.name;
        for bad in bad_values(row.limits) {
            // The library.
            let mut over = Scenario::default();
            over.set(row, bad);
            library_refuses(&base, &over, name, row.key);
            // A scenario file.
            let mut text = format!("preset = \"{preset}\"\n");
            if let Some(t) = row.section.toml_table() {
                text.push_str(&format!("[{t}]\n"));
            }
            text.push_str(&format!("{} = {}\n", row.toml, toml_number(bad)));
            match Scenario::parse(&text, "f.toml") {
                Ok(s) => {
                    let e = s.params("f.toml").unwrap_err().to_string();
                    assert!(
                        e.starts_with("f.toml: ") && e.contains(name),
                        "{}: {e}",
                        row.key
                    );
                }
                Err(e) => assert!(e.to_string().contains(row.toml), "{}: {e}", row.key),
            }
            // A link: the value ignored, one sentence naming its key.
            link_refuses(preset, row.url, bad);
        }
        // The command line (one value a row: a process each).
        cli_refuses(preset, row.flag, name, bad_values(row.limits)[1]);
    }
}

/// `over` laid on `base` is refused with a sentence naming `name`.
fn library_refuses(base: &Scenario, over: &Scenario, name: &str, key: &str) {
    match base.clone().overridden_by(over).params("f") {
        Ok(_) => panic!("{key}: accepted"),
        Err(e) => assert!(e.to_string().contains(name), "{key}: {e}"),
    }
}

/// A link over `preset` with `key=bad` ignores it with one sentence naming the key.
fn link_refuses(preset: &str, key: &str, bad: f64) {
    let value = format::round_trip(bad);
    let (_, errors) = share::params_from_query(&format!("preset={preset}&{key}={value}"));
    assert!(
        errors.len() == 1 && errors[0].starts_with(&format!("{key}=")),
        "{key}: {errors:?}"
    );
}

/// `slewsway info --preset PRESET --FLAG=bad` exits 2 with one line naming `name`.
#[allow(clippy::unwrap_used)] // a test's helper: an unwrap that fails is a failing test
fn cli_refuses(preset: &str, flag: &str, name: &str, bad: f64) {
    let out = assert_cmd::Command::cargo_bin("slewsway")
        .unwrap()
        .args(["info", "--preset", preset])
        .arg(format!("--{flag}={}", format::round_trip(bad)))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "--{flag}: {stderr}");
    assert!(
        stderr.contains(name) && stderr.lines().count() == 1,
        "--{flag}: {stderr}"
    );
}

/// Every number of the task made invalid, in every front end (the
/// library, a scenario file's `[task]`, a link, the command line), is
/// refused with a sentence naming it; over a task preset and over one
/// without a task (where the crane's own zone takes the numbers).
#[test]
fn every_task_row_made_invalid_is_refused_in_every_front_end() {
    use slewsway::scenario::table::TASK_ROWS;
    for preset in ["task-tower", "paper"] {
        let base = slewsway::scenario::preset(preset).unwrap();
        for row in TASK_ROWS {
            let l = row.limits;
            let name = l.name;
            for bad in [
                l.min - 1.0 - l.min.abs(),
                l.max + 1.0 + l.max.abs(),
                f64::NAN,
            ] {
                let mut over = Scenario::default();
                over.set_task(row, bad);
                library_refuses(&base, &over, name, row.key);
                let text = format!("[task]\n{} = {}\n", row.toml, toml_number(bad));
                let e = Scenario::parse(&text, "f.toml").unwrap_err().to_string();
                assert!(
                    e.contains(&format!("[task] {}", row.toml)),
                    "{}: {e}",
                    row.key
                );
                link_refuses(preset, row.url, bad);
            }
            cli_refuses(preset, row.flag, name, l.max + 1.0 + l.max.abs());
        }
    }
}

/// The task's numbers round-trip, every one to the bit, through a
/// scenario file and a link; given alone over a crane without a task they
/// lie on [`Task::for_crane`]'s zone, over a task preset on its zone.
#[test]
fn the_task_round_trips_through_files_links_and_overrides() {
    use slewsway::physics::task::Task;
    use slewsway::scenario::table::TASK_ROWS;
    use slewsway::settings::Settings;
    let task = Task {
        angle: 1.234_567_890_123,
        radius: 17.25,
        height: -31.5,
        size: 0.75,
        sway: 0.125,
        hold: 3.5,
    };
    // A file.
    let mut s = Scenario::default();
    s.task = Some(task);
    let back = Scenario::parse(&s.to_toml(), "f.toml").unwrap();
    for row in TASK_ROWS {
        let (a, b) = ((row.get)(&task), (row.get)(&back.task.unwrap()));
        assert_eq!(a, b, "{} through a file", row.key);
    }
    // A link.
    let settings = Settings {
        task: Some(task),
        ..Settings::default()
    };
    let (link, errors) = share::params_from_query(&share::query_from_state(&settings));
    assert!(errors.is_empty(), "{errors:?}");
    let got = link.start.settings.unwrap().task.unwrap();
    for row in TASK_ROWS {
        let (a, b) = ((row.get)(&task).unwrap(), (row.get)(&got).unwrap());
        assert!(
            (a - b).abs() <= 1e-11 * a.abs().max(1.0),
            "{} through a link: {a} {b}",
            row.key
        );
    }
    // Alone over a crane without a task, and over a task preset.
    for (preset, zone) in [
        (
            "paper",
            Task::for_crane(Params::paper().radius, Params::paper().length),
        ),
        (
            "task-tower",
            slewsway::scenario::preset("task-tower")
                .unwrap()
                .task
                .unwrap(),
        ),
    ] {
        let mut over = Scenario::default();
        over.set_task(
            slewsway::scenario::table::task_row("task_sway").unwrap(),
            0.0625,
        );
        let t = slewsway::scenario::preset(preset)
            .unwrap()
            .overridden_by(&over)
            .task
            .unwrap();
        assert_eq!(
            t,
            Task {
                sway: 0.0625,
                ..zone
            },
            "{preset}"
        );
    }
}

/// Every display setting given a wrong value in a link is ignored with one
/// sentence naming its key (the table's name or an older one).
#[test]
fn every_display_setting_made_invalid_is_refused_in_a_link() {
    use slewsway::settings::{DisplayValue, DISPLAY_ROWS};
    for row in DISPLAY_ROWS.iter().filter(|r| r.in_links) {
        let bad: Vec<String> = match row.value {
            DisplayValue::Number { min, max, .. } => {
                vec![
                    format::round_trip(min - 1.0),
                    format::round_trip(2.0 * max + 1.0),
                    "x".into(),
                ]
            }
            _ => vec!["bogus".into()],
        };
        for key in std::iter::once(&row.key).chain(row.aliases) {
            for v in &bad {
                let (_, errors) = share::params_from_query(&format!("{key}={v}"));
                assert!(
                    errors.len() == 1 && errors[0].starts_with(&format!("{key}={v} ignored")),
                    "{key}={v}: {errors:?}"
                );
            }
        }
    }
}
