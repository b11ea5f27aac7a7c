//! The task environment's step (issue 22): one control period of
//! `task-tower` under a new random action, in one environment and in 1,024
//! stepped in turn on one thread (the vector environment's work per core,
//! where each model's state no longer stays in cache). An iteration is one
//! step of every environment; an episode that ends is reset.

use criterion::{criterion_group, criterion_main, Criterion};
use slewsway::physics::task::Task;
use slewsway::scenario::{self, Request};
use slewsway::sim::task_env::{Randomize, TaskEnv};
use std::hint::black_box;

fn envs(n: usize) -> Vec<TaskEnv> {
    let request = Request {
        preset: Some("task-tower".to_string()),
        ..Request::default()
    };
    let p = request.outside_controlled().expect("valid");
    let s = scenario::preset("task-tower").expect("a preset");
    let task = s
        .task
        .unwrap_or_else(|| Task::for_crane(p.radius, p.length));
    (0..n as u64)
        .map(|seed| {
            let mut e = TaskEnv::new(&p, task, Randomize::default(), 120.0, seed).expect("valid");
            e.reset(None).expect("resets");
            e
        })
        .collect()
}

/// A deterministic stream of deflections in [−1, 1] (xorshift).
struct Actions(u64);

impl Actions {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}

fn step_all(envs: &mut [TaskEnv], actions: &mut Actions) -> f64 {
    let mut total = 0.0;
    for e in envs.iter_mut() {
        let step = e.step([actions.next(), actions.next(), actions.next()]);
        total += step.reward;
        if step.terminated || step.truncated {
            e.reset(None).expect("resets");
        }
    }
    black_box(total)
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("task_env");
    for n in [1, 1024] {
        let mut all = envs(n);
        let mut actions = Actions(0x2545_f491_4f6c_dd1d);
        g.bench_function(format!("step_{n}_envs"), |b| {
            b.iter(|| step_all(&mut all, &mut actions))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
