//! The step rule's accuracy survey (`physics::step_size`'s figures): COUNT
//! machines drawn from the parameter table (SEED) run DURATION s at their
//! default step and at a quarter of it; prints each machine whose payload
//! position, slew, tension, energy residual or |u| differs by more than the
//! tight bounds, and the worst of each for prescribed and driven booms.
//!
//! ```text
//! cargo run --release --example accuracy -- COUNT SEED DURATION
//! ```
//! (`ONLY=i` runs the i-th draw alone, `CAP=h` caps the step, `EXTRA="flag
//! value …"` overrides flags.)

#![allow(clippy::unwrap_used)]
#[path = "../tests/common/machines.rs"]
mod machines;
use slewsway::physics::antisway;
fn main() {
    let args: Vec<u64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().unwrap())
        .collect();
    let (count, seed, dur) = (args[0], args[1], args[2] as f64);
    let only: Option<u64> = std::env::var("ONLY").ok().and_then(|v| v.parse().ok());
    let extra: Vec<String> = std::env::var("EXTRA")
        .map(|v| v.split_whitespace().map(String::from).collect())
        .unwrap_or_default();
    let mut worst = [[0.0f64; 5]; 2];
    let mut done = 0;
    let mut i = 0;
    while done < count {
        let mut m = machines::machine(seed, i);
        i += 1;
        if only.is_some_and(|o| o != i) {
            continue;
        }
        for pair in extra.chunks(2) {
            m.flags.retain(|(f, _)| f != &pair[0]);
            m.flags.push((pair[0].clone(), pair[1].clone()));
        }
        let Ok(p) = m.scenario().params("x") else {
            continue;
        };
        let Ok(base) = antisway::model(&p) else {
            continue;
        };
        done += 1;
        let cap: f64 = std::env::var("CAP")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(f64::INFINITY);
        let h = base.max_step().min(cap);
        let base = base.with_max_step(h);
        let mut a = base.clone();
        let mut b = base.clone().with_max_step(h / 4.0);
        let l = p.length;
        let mut e = [0.0f64; 5];
        let t0 = std::time::Instant::now();
        let mut ok = true;
        for k in 1..=(dur as u64) {
            let t = k as f64;
            if a.advance_to(t).is_err() || b.advance_to(t).is_err() {
                ok = false;
                break;
            }
            let (sa, sb) = (a.sample(), b.sample());
            e[0] = e[0].max((sa.payload_in_boom - sb.payload_in_boom).length() / sa.length.min(l));
            e[1] = e[1].max((sa.slew_angle - sb.slew_angle).abs());
            e[2] = e[2].max((sa.tension_ratio - sb.tension_ratio).abs());
            let mgl = p.mass * p.gravity * sa.length;
            e[3] = e[3].max(sa.energy_residual.unwrap_or(0.0).abs() / mgl);
            e[4] = e[4].max((a.cable().length() - 1.0).abs());
        }
        let secs = t0.elapsed().as_secs_f64();
        let flag = if e[0] > 1e-6 || e[1] > 1e-6 || e[2] > 1e-5 || e[3] > 1e-9 || !ok {
            "  <<<"
        } else {
            ""
        };
        if !flag.is_empty() || secs > 2.0 {
            eprintln!("{i}: h {h:.4} pos {:.1e} slew {:.1e} tension {:.1e} energy {:.1e} |u| {:.1e} {secs:.2}s ok {ok}{flag}: {}", e[0], e[1], e[2], e[3], e[4], m.args().join(" "));
        }
        let k = p.drive.is_some() as usize;
        for j in 0..5 {
            worst[k][j] = worst[k][j].max(e[j]);
        }
    }
    for (k, w) in worst.iter().enumerate() {
        println!(
            "worst over {count} (driven {k}): pos {:.2e} slew {:.2e} tension {:.2e} energy {:.2e} |u| {:.2e}",
            w[0], w[1], w[2], w[3], w[4]
        );
    }
}
