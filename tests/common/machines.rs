//! Random valid machines from the parameter table, for the stiffness and
//! accuracy tests (`tests/stiff.rs`) and the no-slow-crane script
//! (`examples/random_machines.rs`): every drive, hoist, trolley, drag and
//! shaper, masses 0.5 kg to 20 t, booms 1e-3 to 1e8 kg·m², each number
//! drawn inside its row's range.

#![allow(dead_code)] // each including crate uses part of it

use slewsway::scenario::table::{self, ParamRow};
use slewsway::scenario::Scenario;

/// SplitMix64: a small, seeded, reproducible generator.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed ^ 0x9e37_79b9_7f4a_7c15)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Log-uniform in [lo, hi] (lo > 0).
    pub fn log_between(&mut self, lo: f64, hi: f64) -> f64 {
        (lo.ln() + self.unit() * (hi.ln() - lo.ln()))
            .exp()
            .clamp(lo, hi)
    }

    pub fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }

    pub fn pick<T: Copy>(&mut self, items: &[T]) -> T {
        items[(self.next_u64() % items.len() as u64) as usize]
    }
}

/// A value for `row` inside its range (log-uniform; from a millionth of the
/// top where the range starts at 0), within `[lo, hi]` when given.
fn value(rng: &mut Rng, row: &ParamRow, within: Option<(f64, f64)>) -> f64 {
    let l = row.limits;
    let (lo, hi) = within.unwrap_or((if l.min > 0.0 { l.min } else { 1e-6 * l.max }, l.max));
    rng.log_between(lo.max(l.min).max(1e-300), hi.min(l.max))
}

/// One random machine as command-line flags (flag, value) over a preset,
/// and the scenario they give.
pub struct Machine {
    pub preset: &'static str,
    pub flags: Vec<(String, String)>,
}

impl Machine {
    /// The flags as `slewsway simulate` takes them.
    pub fn args(&self) -> Vec<String> {
        let mut v = vec!["--preset".to_string(), self.preset.to_string()];
        for (f, x) in &self.flags {
            v.push(format!("--{f}"));
            v.push(x.clone());
        }
        v
    }

    /// The scenario the flags describe, over the preset.
    pub fn scenario(&self) -> Scenario {
        let mut over = Scenario::default();
        for (f, x) in &self.flags {
            match f.as_str() {
                "drive" => over.drive = slewsway::physics::DriveKind::from_name(x),
                "shaper" => over.shaper = slewsway::physics::ShaperKind::from_name(x),
                "motion" => over.motion = slewsway::physics::MotionKind::from_name(x),
                _ => {
                    let row = table::ROWS
                        .iter()
                        .find(|r| r.flag == f)
                        .expect("a table flag");
                    over.set(row, x.parse().expect("a number"));
                }
            }
        }
        slewsway::scenario::preset(self.preset)
            .expect("a preset")
            .overridden_by(&over)
    }
}

/// The `i`-th machine of the sequence of `seed`: a preset, then each
/// section of the table switched on by chance and its rows drawn.
pub fn machine(seed: u64, i: u64) -> Machine {
    let mut rng = Rng::new(seed.wrapping_mul(1_000_003).wrapping_add(i));
    let preset = rng.pick(&[
        "paper",
        "stop-at-180",
        "hoist-while-slewing",
        "motor-start",
        "tower-crane",
        "shaped-stop",
        "tower-crane-shaped",
    ]);
    let mut flags: Vec<(String, String)> = Vec::new();
    let set = |flags: &mut Vec<(String, String)>, key: &str, v: f64| {
        let row = table::row(key).expect("a row");
        flags.retain(|(f, _)| f != row.flag);
        flags.push((row.flag.to_string(), format!("{v:e}")));
    };
    let r = |rng: &mut Rng, key: &str, within: Option<(f64, f64)>| {
        value(rng, table::row(key).expect("a row"), within)
    };
    // The crane: radius, cable, rate, mass (0.5 kg to 20 t).
    if rng.chance(0.5) {
        let v = r(&mut rng, "radius", Some((0.1, 60.0)));
        set(&mut flags, "radius", v);
    }
    if rng.chance(0.5) {
        let v = r(&mut rng, "length", Some((0.2, 80.0)));
        set(&mut flags, "length", v);
    }
    if rng.chance(0.5) {
        let v = r(&mut rng, "omega", Some((0.01, 1.0)));
        set(&mut flags, "omega", v);
    }
    let v = r(&mut rng, "mass", Some((0.5, 2e4)));
    set(&mut flags, "mass", v);
    if rng.chance(0.3) {
        let v = r(&mut rng, "drag", Some((1e-3, 2.0)));
        set(&mut flags, "drag", v);
    }
    // A start–stop slew most of the time.
    if rng.chance(0.7) {
        let v = r(&mut rng, "stop_angle_deg", Some((5.0, 720.0)));
        set(&mut flags, "stop_angle_deg", v);
        let v = r(&mut rng, "accel", Some((0.005, 1.0)));
        set(&mut flags, "accel", v);
    }
    if rng.chance(0.4) {
        let v = r(&mut rng, "hoist_to", Some((0.2, 60.0)));
        set(&mut flags, "hoist_to", v);
        let v = r(&mut rng, "hoist_speed", Some((0.01, 2.0)));
        set(&mut flags, "hoist_speed", v);
    }
    if rng.chance(0.4) {
        let v = r(&mut rng, "trolley_to", Some((0.1, 60.0)));
        set(&mut flags, "trolley_to", v);
        let v = r(&mut rng, "trolley_speed", Some((0.01, 2.0)));
        set(&mut flags, "trolley_speed", v);
    }
    // A drive on a third of them: booms 1e-3 to 1e8 kg·m², any torque.
    let driven = rng.chance(0.35);
    if driven {
        let kind = rng.pick(&["motor", "speed"]);
        flags.push(("drive".to_string(), kind.to_string()));
        let v = r(&mut rng, "boom_inertia", Some((1e-3, 1e8)));
        set(&mut flags, "boom_inertia", v);
        for key in ["stall_torque", "torque_limit"] {
            if rng.chance(0.6) {
                let v = r(&mut rng, key, Some((1e-3, 1e7)));
                set(&mut flags, key, v);
            }
        }
        if rng.chance(0.5) {
            let v = r(&mut rng, "friction", Some((1e-3, 1e6)));
            set(&mut flags, "friction", v);
        }
        if rng.chance(0.2) {
            let v = r(&mut rng, "coulomb_friction", Some((1e-3, 1e5)));
            set(&mut flags, "coulomb_friction", v);
        }
        if kind == "speed" && rng.chance(0.3) {
            let v = r(&mut rng, "gain_p", Some((1e-2, 1e8)));
            set(&mut flags, "gain_p", v);
        }
    }
    // A shaper where there is a command to shape (not the exact one on a
    // motor drive, which has none).
    let shapes = !driven || flags.iter().any(|(f, x)| f == "drive" && x == "speed");
    if shapes && rng.chance(0.35) {
        let kind = rng.pick(&["zv", "zvd", "zvdd", "ei", "exact", "none"]);
        flags.push(("shaper".to_string(), kind.to_string()));
    }
    Machine { preset, flags }
}
