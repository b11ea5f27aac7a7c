//! Input shapers as impulses (PHYSICS.md, "Input shaping"): their kinds,
//! their design formulas and the linear theory's residual vibration. Pure
//! functions of a few numbers; the exact shaper, which refines ZVD on the
//! exact model, and everything else that simulates lives in
//! [`super::antisway`].
//!
//! A shaper is a few impulses A_i at t_i with Σ A_i = 1. The rate command
//! ω_c(t) of a trapezoidal move becomes Σ A_i ω_c(t − t_i)
//! ([`Impulses::convolve`]), so the move still ends on its target, later by
//! the last impulse's time. Linear shapers are designed at ω_n =
//! √(g/l_design) and damping ratio ζ; with K = exp(−ζπ/√(1−ζ²)) and T_d =
//! 2π/(ω_n√(1−ζ²)):
//!
//! ```text
//! ZV    A = [1, K]/(1+K)                      t = [0, T_d/2]
//! ZVD   A = [1, 2K, K²]/(1+K)²                t = [0, T_d/2, T_d]
//! ZVDD  A = [1, 3K, 3K², K³]/(1+K)³           t = [0, T_d/2, T_d, 3T_d/2]
//! EI    A = [(1+v)/4, (1−v)K/2, (1+v)K²/4]/s  t = [0, T_d/2, T_d]   (V_tol = 5 %)
//! ```
//!
//! EI with ζ = 0 is PHYSICS.md's [0.2625, 0.475, 0.2625] (v = V_tol). For
//! ζ > 0 the damped EI here is the undamped one carried over by the same K
//! weighting that makes ZV and ZVD exact for a damped mode, with v chosen so
//! that V(ω_n) = V_tol exactly (v = V_tol (1+K)²/4 / (K² − V_tol (1−K)²/4));
//! Singhose's fitted polynomials approximate the optimum of the same
//! constraints, which we could not consult here, so damped EI can differ
//! from them in the third digit.
//!
//! The linear theory's residual vibration of a unit-impulse sequence on a
//! mode of frequency ω and damping ratio ζ (Singhose) is
//!
//! ```text
//! V(ω) = e^{−ζω t_n} √(C² + S²),  C = Σ A_i e^{ζω t_i} cos(ω_d t_i),  S = Σ A_i e^{ζω t_i} sin(ω_d t_i),
//! ```
//!
//! ω_d = ω√(1−ζ²) ([`Impulses::residual_vibration`]).

use super::kinematics::MoveState;

/// Most impulses a shaper has.
pub const MAX_IMPULSES: usize = 16;

/// The residual-vibration tolerance of the EI shaper (5 %).
pub const EI_TOLERANCE: f64 = 0.05;

/// A shaper's impulses: amplitudes A_i at times t_i (s, increasing, t_1 =
/// 0), Σ A_i = 1.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Impulses {
    len: usize,
    times: [f64; MAX_IMPULSES],
    amps: [f64; MAX_IMPULSES],
}

impl Default for Impulses {
    fn default() -> Self {
        Impulses::UNIT
    }
}

impl Impulses {
    /// One unit impulse at 0: no shaping.
    pub const UNIT: Impulses = Impulses {
        len: 1,
        times: [0.0; MAX_IMPULSES],
        amps: [
            1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
        ],
    };

    /// The impulses `amps` at `times` (as many of each, at most
    /// [`MAX_IMPULSES`]; extra ones are dropped).
    pub fn new(times: &[f64], amps: &[f64]) -> Self {
        let len = times.len().min(amps.len()).clamp(1, MAX_IMPULSES);
        let mut out = Impulses {
            len,
            times: [0.0; MAX_IMPULSES],
            amps: [0.0; MAX_IMPULSES],
        };
        out.times[..len].copy_from_slice(&times[..len]);
        out.amps[..len].copy_from_slice(&amps[..len]);
        out
    }

    /// These impulses convolved with `other`'s: A_i B_j at t_i + s_j, in
    /// time order, coincident times merged (at most [`MAX_IMPULSES`]; a
    /// two-mode ZVDD has all 16). Its residual vibration is the product of
    /// the two ([`Impulses::residual_vibration`]).
    pub fn then(&self, other: &Impulses) -> Impulses {
        let mut pairs: Vec<(f64, f64)> = Vec::with_capacity(self.len * other.len);
        for (t, a) in self.iter() {
            for (s, b) in other.iter() {
                pairs.push((t + s, a * b));
            }
        }
        pairs.sort_by(|x, y| x.0.total_cmp(&y.0));
        let mut merged: Vec<(f64, f64)> = Vec::with_capacity(pairs.len());
        for (t, a) in pairs {
            match merged.last_mut() {
                Some(last) if (t - last.0).abs() <= 1e-12 * t.abs().max(1.0) => last.1 += a,
                _ => merged.push((t, a)),
            }
        }
        let (times, amps): (Vec<f64>, Vec<f64>) = merged.into_iter().unzip();
        Impulses::new(&times, &amps)
    }

    /// How many impulses.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Never empty (a shaper has at least one impulse).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The times t_i, s.
    pub fn times(&self) -> &[f64] {
        &self.times[..self.len]
    }

    /// The amplitudes A_i.
    pub fn amps(&self) -> &[f64] {
        &self.amps[..self.len]
    }

    /// (t_i, A_i) in order.
    pub fn iter(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.times()
            .iter()
            .copied()
            .zip(self.amps().iter().copied())
    }

    /// True for the single unit impulse at 0.
    pub fn is_unit(&self) -> bool {
        self.len == 1 && self.times[0] == 0.0 && self.amps[0] == 1.0
    }

    /// The last impulse's time, s: how much later the shaped move ends.
    pub fn duration(&self) -> f64 {
        self.times[self.len - 1]
    }

    /// Σ |A_i| (1 when every amplitude is positive).
    pub fn abs_sum(&self) -> f64 {
        self.amps().iter().map(|a| a.abs()).sum()
    }

    /// `base` convolved with these impulses at time `t`: Σ A_i base(t − t_i)
    /// in value, rate and acceleration (`base` itself for the unit impulse).
    #[inline]
    pub fn convolve(&self, t: f64, base: impl Fn(f64) -> MoveState) -> MoveState {
        if self.is_unit() {
            return base(t);
        }
        let mut out = MoveState::default();
        for (ti, a) in self.iter() {
            let s = base(t - ti);
            out.value += a * s.value;
            out.rate += a * s.rate;
            out.accel += a * s.accel;
        }
        out
    }

    /// The linear theory's residual vibration V(ω, ζ) of these impulses on a
    /// mode of natural frequency `omega` (rad/s) and damping ratio `zeta`:
    /// the residual amplitude relative to a single unit impulse (module doc).
    pub fn residual_vibration(&self, omega: f64, zeta: f64) -> f64 {
        let wd = omega * (1.0 - zeta * zeta).sqrt();
        let (mut c, mut s) = (0.0, 0.0);
        for (t, a) in self.iter() {
            let e = (zeta * omega * t).exp();
            c += a * e * (wd * t).cos();
            s += a * e * (wd * t).sin();
        }
        (-zeta * omega * self.duration()).exp() * c.hypot(s)
    }
}

/// The input shaper of a run, as a user chooses it: none, or one of the
/// shapers. The one declaration of the choice and its names (flags, files,
/// links, CSV, the sidebar).
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Hash,
    Default,
    serde::Serialize,
    serde::Deserialize,
    clap::ValueEnum,
)]
#[serde(rename_all = "kebab-case")]
pub enum ShaperKind {
    /// No shaping: the rate command as planned (one unit impulse).
    #[default]
    None,
    /// Zero vibration: two impulses, half a period.
    Zv,
    /// Zero vibration and derivative: three impulses, one period.
    Zvd,
    /// Zero vibration and two derivatives: four impulses, 1.5 periods.
    Zvdd,
    /// Extra insensitive (5 % tolerance): three impulses, one period.
    Ei,
    /// ZVD refined on the exact model ([`super::antisway`]).
    Exact,
}

impl ShaperKind {
    /// Every choice, `none` first, in the order of the sidebar and the help.
    pub const ALL: [ShaperKind; 6] = [
        ShaperKind::None,
        ShaperKind::Zv,
        ShaperKind::Zvd,
        ShaperKind::Zvdd,
        ShaperKind::Ei,
        ShaperKind::Exact,
    ];

    /// The shapers themselves (every choice but `none`).
    pub const SHAPERS: [ShaperKind; 5] = [
        ShaperKind::Zv,
        ShaperKind::Zvd,
        ShaperKind::Zvdd,
        ShaperKind::Ei,
        ShaperKind::Exact,
    ];

    /// The name in flags, files, links and CSV.
    pub fn name(self) -> &'static str {
        match self {
            ShaperKind::None => "none",
            ShaperKind::Zv => "zv",
            ShaperKind::Zvd => "zvd",
            ShaperKind::Zvdd => "zvdd",
            ShaperKind::Ei => "ei",
            ShaperKind::Exact => "exact",
        }
    }

    /// The choice called `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }

    /// The sidebar's label.
    pub fn label(self) -> &'static str {
        match self {
            ShaperKind::None => "none",
            ShaperKind::Zv => "ZV",
            ShaperKind::Zvd => "ZVD",
            ShaperKind::Zvdd => "ZVDD",
            ShaperKind::Ei => "EI",
            ShaperKind::Exact => "exact",
        }
    }

    /// The names of `kinds`, as a sentence lists them ("zv, zvd or ei").
    pub fn listed(kinds: &[ShaperKind]) -> String {
        let names: Vec<&str> = kinds.iter().map(|k| k.name()).collect();
        match names.split_last() {
            Some((last, rest)) if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
            _ => names.join(""),
        }
    }
}

/// The shaper of a run: its kind and its design point. What impulses it
/// gives a run is resolved once, into the run's motions
/// ([`super::antisway::impulses`]).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Shaping {
    pub kind: ShaperKind,
    /// The cable length the shaper is designed for, m (`None`: the actual one).
    #[serde(default)]
    pub design_length: Option<f64>,
    /// The damping ratio ζ it is designed for (0 ≤ ζ < 1).
    #[serde(default)]
    pub zeta: f64,
    /// How many sway modes it cancels: 1 (the first), or 2 (with a hook
    /// block, the same shaper at both of the double pendulum's modes,
    /// convolved).
    #[serde(default = "one_mode")]
    pub modes: u8,
}

fn one_mode() -> u8 {
    1
}

/// The small-sway angular frequencies (ω1, ω2) of the double pendulum — a
/// hook of mass `hook_mass` on a cable `length` below a fixed pivot, a
/// payload of `mass` on a rigging `rigging` below it — rad/s (PHYSICS.md):
/// with r = m/m_h and a = 1/l + 1/l_r, ω²₁,₂ = (g/2)[(1 + r) a ∓ √((1 + r)²
/// a² − 4(1 + r)/(l l_r))]; for equal masses and lengths (g/l)(2 ∓ √2).
pub fn pendulum_modes(
    gravity: f64,
    length: f64,
    rigging: f64,
    hook_mass: f64,
    mass: f64,
) -> (f64, f64) {
    let r = mass / hook_mass;
    let a = 1.0 / length + 1.0 / rigging;
    let b = (1.0 + r) * a;
    let root = (b * b - 4.0 * (1.0 + r) / (length * rigging))
        .max(0.0)
        .sqrt();
    // ω1² by the product of the roots, without the cancellation of b − root.
    let w2_sq = 0.5 * gravity * (b + root);
    let w1_sq = gravity * gravity * (1.0 + r) / (length * rigging) / w2_sq;
    (w1_sq.sqrt(), w2_sq.sqrt())
}

impl Default for Shaping {
    fn default() -> Self {
        Shaping::NONE
    }
}

impl Shaping {
    /// No shaper.
    pub const NONE: Shaping = Shaping {
        kind: ShaperKind::None,
        design_length: None,
        zeta: 0.0,
        modes: 1,
    };

    /// A shaper of `kind` at the actual cable length, undamped.
    pub fn new(kind: ShaperKind) -> Self {
        Shaping {
            kind,
            ..Shaping::NONE
        }
    }

    /// True unless the kind is `none`.
    pub fn is_on(&self) -> bool {
        self.kind != ShaperKind::None
    }

    /// The design cable length for a crane whose cable is `length`, m.
    pub fn length(&self, length: f64) -> f64 {
        self.design_length.unwrap_or(length)
    }

    /// ω_n = √(g/l_design) for gravity `gravity` and a cable `length`, rad/s.
    pub fn omega_n(&self, gravity: f64, length: f64) -> f64 {
        (gravity / self.length(length)).sqrt()
    }

    /// The impulses of a linear shaper (none included) for gravity
    /// `gravity` and a cable `length`; the exact shaper's starting point
    /// (ZVD) for `exact`.
    pub fn design(&self, gravity: f64, length: f64) -> Impulses {
        design(self.kind, self.omega_n(gravity, length), self.zeta)
    }
}

/// Reads a shaper as stored before the choice had `none` (`null` for no
/// shaper), and as it is stored now.
pub fn deserialize_shaping<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Shaping, D::Error> {
    use serde::Deserialize;
    Ok(Option::<Shaping>::deserialize(d)?.unwrap_or_default())
}

/// The linear shaper `kind` designed at `omega_n` (rad/s) and `zeta`
/// (module doc); `exact` gives its starting point, ZVD, and `none`
/// the unit impulse.
pub fn design(kind: ShaperKind, omega_n: f64, zeta: f64) -> Impulses {
    let root = (1.0 - zeta * zeta).sqrt();
    let k = (-zeta * std::f64::consts::PI / root).exp();
    let td = std::f64::consts::TAU / (omega_n * root);
    let half = 0.5 * td;
    let normalised = |a: &[f64], t: &[f64]| {
        let sum: f64 = a.iter().sum();
        let a: Vec<f64> = a.iter().map(|x| x / sum).collect();
        Impulses::new(t, &a)
    };
    match kind {
        ShaperKind::None => Impulses::UNIT,
        ShaperKind::Zv => normalised(&[1.0, k], &[0.0, half]),
        ShaperKind::Zvd | ShaperKind::Exact => normalised(&[1.0, 2.0 * k, k * k], &[0.0, half, td]),
        ShaperKind::Zvdd => normalised(
            &[1.0, 3.0 * k, 3.0 * k * k, k * k * k],
            &[0.0, half, td, 3.0 * half],
        ),
        ShaperKind::Ei => {
            let vt = EI_TOLERANCE;
            let v = vt * (1.0 + k).powi(2) / 4.0 / (k * k - vt * (1.0 - k).powi(2) / 4.0);
            normalised(
                &[
                    (1.0 + v) / 4.0,
                    (1.0 - v) / 2.0 * k,
                    (1.0 + v) / 4.0 * k * k,
                ],
                &[0.0, half, td],
            )
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn amplitudes_sum_to_one_and_times_increase() {
        for kind in ShaperKind::ALL {
            for zeta in [0.0, 0.1, 0.3] {
                let s = design(kind, 3.0, zeta);
                let sum: f64 = s.amps().iter().sum();
                assert!((sum - 1.0).abs() < 1e-15, "{kind:?} ζ = {zeta}: {sum}");
                assert!(s.times().windows(2).all(|w| w[1] > w[0]));
                assert_eq!(s.times()[0], 0.0);
            }
        }
        assert!(design(ShaperKind::None, 3.0, 0.2).is_unit());
    }

    #[test]
    fn zero_vibration_at_the_design_frequency() {
        for zeta in [0.0, 0.05, 0.2] {
            for kind in [ShaperKind::Zv, ShaperKind::Zvd, ShaperKind::Zvdd] {
                let v = design(kind, 2.0, zeta).residual_vibration(2.0, zeta);
                assert!(v < 1e-14, "{kind:?} ζ = {zeta}: V = {v}");
            }
            // EI: exactly the tolerance at ω_n, and a local minimum there.
            let ei = design(ShaperKind::Ei, 2.0, zeta);
            let v = ei.residual_vibration(2.0, zeta);
            assert!((v - EI_TOLERANCE).abs() < 1e-12, "ζ = {zeta}: {v}");
        }
        // Robustness grows with the derivatives: 10 % off the design
        // frequency ZV leaves more than ZVD, ZVD more than ZVDD.
        let off = |k| design(k, 2.0, 0.0).residual_vibration(2.2, 0.0);
        assert!(off(ShaperKind::Zv) > off(ShaperKind::Zvd));
        assert!(off(ShaperKind::Zvd) > off(ShaperKind::Zvdd));
        // Undamped ZV: V(ω) = |cos(π ω / 2 ω_n)|.
        let v = design(ShaperKind::Zv, 2.0, 0.0).residual_vibration(2.2, 0.0);
        assert!((v - (std::f64::consts::PI * 1.1 / 2.0).cos().abs()).abs() < 1e-14);
        // No shaper leaves all of it.
        assert_eq!(
            design(ShaperKind::None, 2.0, 0.0).residual_vibration(2.2, 0.0),
            1.0
        );
    }

    #[test]
    fn ei_matches_physics_md_and_has_its_hump() {
        let ei = design(ShaperKind::Ei, 1.0, 0.0);
        for (a, b) in ei.amps().iter().zip([0.2625, 0.475, 0.2625]) {
            assert!((a - b).abs() < 1e-15);
        }
        // V dips to 0 on both sides of ω_n and comes back to 5 % at ω_n: the
        // hump between the two zeros.
        let v: Vec<f64> = (0..=2000)
            .map(|i| ei.residual_vibration(0.5 + i as f64 * 0.0005, 0.0))
            .collect();
        let centre = v[1000];
        assert!((centre - 0.05).abs() < 1e-12);
        let left = v[..1000].iter().cloned().fold(f64::INFINITY, f64::min);
        let right = v[1001..].iter().cloned().fold(f64::INFINITY, f64::min);
        assert!(left < 1e-3 && right < 1e-3, "{left} {right}");
    }

    #[test]
    fn choices_read_back_and_old_stores_read() {
        for k in ShaperKind::ALL {
            assert_eq!(ShaperKind::from_name(k.name()), Some(k));
        }
        assert_eq!(
            ShaperKind::listed(&[ShaperKind::Zv, ShaperKind::Ei]),
            "zv or ei"
        );
        #[derive(serde::Deserialize)]
        struct Stored {
            #[serde(deserialize_with = "deserialize_shaping")]
            shaper: Shaping,
        }
        let old: Stored = serde_json::from_str(r#"{"shaper": null}"#).unwrap();
        assert_eq!(old.shaper, Shaping::NONE);
        let old: Stored =
            serde_json::from_str(r#"{"shaper": {"kind": "zvd", "zeta": 0.1, "impulses": {}}}"#)
                .unwrap();
        assert_eq!(old.shaper.kind, ShaperKind::Zvd);
    }
}
