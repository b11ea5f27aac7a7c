//! A run driven from outside one control period at a time
//! ([`slewsway::sim::operated`]): its commands replayed as an operator's
//! track give the same run bit for bit, the hoist and the trolley brake
//! before their bounds whatever the controller asks, and a controller's
//! bad deflection is refused with a sentence.

#![allow(clippy::unwrap_used)] // a test crate: an unwrap that fails is a failing test

use slewsway::physics::control::Deflections;
use slewsway::physics::motions::operator_limits;
use slewsway::physics::Motions;
use slewsway::report::simulate_values;
use slewsway::scenario::{table, Request, Scenario};
use slewsway::sim::operated::{Measurement, OperatedRun};
use slewsway::sim::{run_motions_with, TimeGrid};

/// The task-tower crane (hoist, trolley), with `extra` rows on top.
fn params(extra: &[(&str, f64)]) -> slewsway::physics::Params {
    let mut over = Scenario::default();
    for (k, v) in extra {
        over.set(table::row(k).unwrap(), *v);
    }
    Request {
        preset: Some("task-tower".to_string()),
        file: None,
        over,
    }
    .outside_controlled()
    .unwrap()
}

/// A controller of the caller's own: it slews, drives the trolley in and
/// out, hoists, and damps the sway it reads.
fn policy(m: &Measurement) -> Result<Deflections, String> {
    let sway = m.reading.map_or([0.0, 0.0], |r| r.offset);
    Ok(Deflections {
        slew: (0.3 * m.t).sin() - 0.5 * sway[0],
        trolley: (0.2 * m.t).cos() - 0.5 * sway[1],
        hoist: if m.t < 10.0 { 0.7 } else { -0.4 },
    })
}

fn rows(run: impl FnOnce(&mut dyn FnMut(&slewsway::physics::Sample))) -> Vec<[Option<f64>; 35]> {
    let mut out = Vec::new();
    run(&mut |s| out.push(simulate_values(s, 1.0)));
    out
}

fn same_bits(a: &[[Option<f64>; 35]], b: &[[Option<f64>; 35]]) {
    assert_eq!(a.len(), b.len());
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        for (c, (u, v)) in x.iter().zip(y).enumerate() {
            assert_eq!(
                u.map(f64::to_bits),
                v.map(f64::to_bits),
                "row {i}, column {c}: {u:?} against {v:?}"
            );
        }
    }
}

#[test]
fn a_run_driven_from_outside_is_its_track_replayed_bit_for_bit() {
    for (extra, dt) in [
        (vec![], 0.01),
        (vec![("control_period", 0.03)], 0.02),
        (
            vec![
                ("sensor_noise", 0.01),
                ("sensor_latency", 0.1),
                ("wind_speed", 8.0),
                ("wind_area", 15.0),
                ("wind_cd", 1.2),
            ],
            0.05,
        ),
    ] {
        let p = params(&extra);
        let grid = TimeGrid::new(40.0, dt).unwrap();
        let mut run = OperatedRun::new(&p).unwrap();
        let live = rows(|row| run.run::<String>(&grid, policy, row).unwrap());
        let commands = run.commands().to_vec();
        assert!(commands.len() > 1000 / 3, "{}", commands.len());
        let motions = Motions::operated(&p, &commands).unwrap();
        let replay = rows(|row| run_motions_with(&p, motions, &grid, row).unwrap());
        same_bits(&live, &replay);
    }
}

#[test]
fn the_hoist_and_the_trolley_brake_before_their_bounds() {
    let p = params(&[]);
    let (hoist, trolley) = operator_limits(&p);
    let grid = TimeGrid::new(200.0, 0.05).unwrap();
    let mut run = OperatedRun::new(&p).unwrap();
    let (mut l_max, mut r_min) = (f64::NEG_INFINITY, f64::INFINITY);
    run.run::<String>(
        &grid,
        |_| {
            Ok(Deflections {
                slew: 0.0,
                trolley: -1.0,
                hoist: 1.0,
            })
        },
        |s| {
            l_max = l_max.max(s.length);
            r_min = r_min.min(s.radius);
        },
    )
    .unwrap();
    assert!(
        l_max <= hoist.max && l_max > hoist.max - 0.5,
        "{l_max} {hoist:?}"
    );
    assert!(
        r_min >= trolley.min && r_min < trolley.min + 0.5,
        "{r_min} {trolley:?}"
    );
}

#[test]
fn bad_deflections_and_a_sampled_sensor_are_refused_with_a_sentence() {
    let p = params(&[]);
    let grid = TimeGrid::new(1.0, 0.01).unwrap();
    let mut run = OperatedRun::new(&p).unwrap();
    let e = run
        .run::<String>(
            &grid,
            |m| {
                Ok(Deflections {
                    slew: if m.t > 0.5 { f64::NAN } else { 0.0 },
                    ..Deflections::default()
                })
            },
            |_| {},
        )
        .unwrap_err();
    assert!(
        e.contains("slew deflection") && e.contains("[-1, 1]"),
        "{e}"
    );
    let e = OperatedRun::new(&params(&[("sensor_rate", 50.0)])).unwrap_err();
    assert!(e.contains("sensor_rate"), "{e}");
    let mut driven = Request::default();
    driven.over.operator = Some(vec![slewsway::physics::operator::Command {
        t: 0.0,
        slew: Some(1.0),
        ..Default::default()
    }]);
    let e = driven.outside_controlled().unwrap_err();
    assert!(e.contains("[operator]"), "{e}");
    // An empty track (a boom left where it is) gives way.
    let gust = Request {
        preset: Some("gust-rejection".to_string()),
        ..Request::default()
    };
    assert!(gust.outside_controlled().is_ok());
}

#[test]
fn the_task_environment_sees_the_zone_ahead_and_repeats_its_seeded_draws() {
    use slewsway::sim::task_env::{Randomize, TaskEnv, OBSERVATION};
    let request = Request {
        preset: Some("task-tower".to_string()),
        ..Request::default()
    };
    let p = request.outside_controlled().unwrap();
    let task = request.scenario().unwrap().0.task.unwrap();
    let r = Randomize {
        mass: 0.3,
        length: 0.1,
        wind_speed: 5.0,
        sensor_noise: 0.02,
    };
    let mut env = TaskEnv::new(&p, task, r, 60.0, 9).unwrap();
    let mut obs = [0.0; OBSERVATION.len()];
    // The zone a third of a turn round (counterclockwise: ahead is −x1),
    // nearer the axis and lower: centre − payload in boom axes.
    env.reset(Some(1)).unwrap();
    env.observe(&mut obs);
    let l = env.params().length;
    let (s, c) = 120f64.to_radians().sin_cos();
    let want = [-25.0 * s, 25.0 * c - 40.0, -40.0 + l];
    for (got, want) in obs[12..15].iter().zip(want) {
        assert!((got - want).abs() < 0.2, "{obs:?} against {want}");
    }
    // Holding still costs T_c · d/d0 (= T_c at the start) and a little sway.
    let still = env.step([0.0; 3]);
    assert!(still.reward < 0.0 && still.reward > -0.06, "{still:?}");
    // The same seed draws the same crane and the same run.
    let mut play = |env: &mut TaskEnv, seed| {
        env.reset(Some(seed)).unwrap();
        let mut out = Vec::new();
        for k in 0..200 {
            let u = f64::from(k % 7) / 3.5 - 1.0;
            let st = env.step([u, -u, 0.3]);
            env.observe(&mut obs);
            out.push((st.reward.to_bits(), obs.map(f64::to_bits)));
        }
        (env.params().mass, out)
    };
    let a = play(&mut env, 5);
    let b = play(&mut env, 5);
    let c = play(&mut env, 6);
    assert_eq!(a, b);
    assert_ne!(a.0, c.0);
    assert!((3500.0..=6500.0).contains(&a.0), "{}", a.0);
}
