//! What slewsway reports in text: the derived constants of a crane
//! ([`Info`], one list of [`InfoRow`]s that `info`'s table, `info --json`
//! and the sidebar's readouts all print), and the CSV rows of `simulate`
//! and `sweep` (the app's CSV export writes the same rows). Numbers go
//! through [`crate::format`].

use crate::format::{self, push_round_trip};
use crate::physics::antisway::{self, Residual};
use crate::physics::params;
use crate::physics::sweep::SweepPoint;
use crate::physics::{
    exact_equilibrium, DriveKind, ExactModel, LinearConstants, LinearModel, Models, Motions,
    ParamError, Params, Sample, SlewMotion,
};
use crate::scenario::table::{self, CONTROLLER_KEY, DRIVE_KEY, MOTION_KEY, SHAPER_KEY};
pub use crate::sim::measures::{Measures, SETTLE_BAND};
use std::fmt::Write as _;

/// Which part of the report a row belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InfoGroup {
    /// The paper's linear model (eqs 18–23), with the frequencies it rests on.
    Linear,
    /// The exact model (eqs 12–13).
    Exact,
}

/// One derived constant.
#[derive(Debug, Clone, PartialEq)]
pub struct InfoRow {
    /// The key in `info --json`.
    pub key: &'static str,
    /// As the table and the sidebar show it, e.g. "ν1 = k + ω".
    pub label: &'static str,
    /// The value in `unit`; `None` where it does not apply (the linear
    /// model's constants at ω ≥ k; the stop time of a uniform slew).
    pub value: Option<f64>,
    /// SI unit ("" for none).
    pub unit: &'static str,
    /// What it is, or the equation it comes from.
    pub note: &'static str,
    pub group: InfoGroup,
}

/// Everything `info` reports for one set of parameters.
#[derive(Debug, Clone)]
pub struct Info {
    pub params: Params,
    /// The linear model's constants, or why it does not apply.
    pub linear: Result<LinearConstants, ParamError>,
    /// Exact α_dyn and y_dyn (conical-pendulum equilibrium), rad and m.
    pub exact_equilibrium: (f64, f64),
    /// N/mg at t = 0, exact.
    pub tension_ratio_t0: f64,
    /// When a start–stop motion brings the boom to rest, s.
    pub stop_time: Option<f64>,
    /// A driven boom's steady slew, measured on the exact model.
    pub uniformity: Option<Uniformity>,
    /// What a motion that comes to rest leaves swinging, measured on the
    /// exact model, shaped and unshaped.
    pub rest: Option<RestReport>,
    /// The motions the run plans (its shaper's impulses resolved), or why
    /// they cannot be planned (the exact shaper's design failed).
    pub planned: Result<Motions, ParamError>,
    /// The largest sway the gust causes, m: measured on the exact model
    /// with the boom still and no turbulence, the payload's largest
    /// horizontal excursion from where it hung under the mean wind.
    pub gust_sway: Option<f64>,
    /// How the run settles, stops and sways, and what its drives did
    /// (`None` when the exact model fails).
    pub measures: Option<Measures>,
}

/// The wind's static load (PHYSICS.md): the mean wind's force on the
/// payload at rest (N) and the payload's horizontal deflection from the
/// tip's vertical in the equilibrium it leans to, m.
pub fn wind_load(p: &Params) -> Option<(f64, f64)> {
    if !p.wind.loads() || p.wind.speed == 0.0 {
        return None;
    }
    let force = p.wind.coefficient(p.mass) * p.mass * p.wind.speed * p.wind.speed;
    let lean = |weight: f64, length: f64| length * force / force.hypot(weight);
    let g = p.gravity;
    let deflection = if p.has_hook() {
        lean((p.mass + p.hook_mass) * g, p.length) + lean(p.mass * g, p.rigging_length)
    } else {
        lean(p.mass * g, p.length)
    };
    Some((force, deflection))
}

/// The largest sway a gust causes (see [`Info::gust_sway`]), m; `None`
/// without a gust, or when the exact model fails.
pub fn gust_sway(p: &Params) -> Option<f64> {
    use crate::physics::{ExactModel, Motions};
    let w = p.wind;
    if !(w.has_gust() && w.loads()) {
        return None;
    }
    let still = Params {
        drive: None,
        shaper: crate::physics::Shaping::NONE,
        wind: crate::physics::params::Wind {
            turbulence: 0.0,
            ..w
        },
        ..*p
    };
    let motions = Motions::operated(&still, &[]).ok()?;
    let mut m = ExactModel::operated(&still, motions).ok()?;
    let w1 = if p.has_hook() {
        crate::physics::hook::modes(p.gravity, p.length, p.rigging_length, p.hook_mass, p.mass).0
    } else {
        (p.gravity / p.length).sqrt()
    };
    // The gust and three periods of the first mode after it.
    let end = w.gust_start + w.gust_duration + 3.0 * std::f64::consts::TAU / w1;
    let dt = (0.02 * std::f64::consts::TAU / w1).min(0.1);
    m.advance_to(w.gust_start).ok()?;
    let hung = m.sample().payload_in_world.truncate();
    let mut sway = 0.0_f64;
    let n = ((end - w.gust_start) / dt).ceil() as u64;
    for i in 1..=n {
        m.advance_to(w.gust_start + i as f64 * dt).ok()?;
        sway = sway.max((m.sample().payload_in_world.truncate() - hung).length());
    }
    Some(sway)
}

/// The residual sway of a motion that comes to rest (PHYSICS.md), with and
/// without its shaper, by the exact model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RestReport {
    /// The window after t_rest, s.
    pub window: f64,
    /// The run as given (shaped, when it has a shaper).
    pub shaped: Residual,
    /// The same run without its shaper.
    pub unshaped: Residual,
}

impl RestReport {
    /// Measures `params` following `motions` (its planned ones) over
    /// `window` s (`None` for a motion that never stops, or when the exact
    /// model fails).
    pub fn measure(params: &Params, motions: &Motions, window: f64) -> Option<Self> {
        let shaped = antisway::residual(params, motions, window).ok()??;
        let unshaped = if params.shaper.is_on() {
            antisway::residual(params, &Motions::unshaped(params), window).ok()??
        } else {
            shaped
        };
        Some(RestReport {
            window,
            shaped,
            unshaped,
        })
    }

    /// The shaper's time penalty, t_rest shaped − unshaped, s.
    pub fn penalty(&self) -> f64 {
        self.shaped.t_rest - self.unshaped.t_rest
    }

    /// Residual sway shaped over unshaped (1 without a shaper; 0 when
    /// nothing swings either way).
    pub fn ratio(&self) -> f64 {
        if self.unshaped.sway > 0.0 {
            self.shaped.sway / self.unshaped.sway
        } else {
            0.0
        }
    }
}

/// How uniform a driven boom's steady slew is (the paper's claim that the
/// slew stays uniform, measured): over a window of the steady slew, the mean
/// rate, the largest deviation of φ̇ from it, and how far the paper's eq 8
/// (the payload carried round rigidly) is from the full angular momentum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Uniformity {
    /// The window, s.
    pub from: f64,
    pub to: f64,
    /// Mean φ̇ over it, rad/s.
    pub mean_rate: f64,
    /// Largest |φ̇ − mean|, rad/s.
    pub deviation: f64,
    /// Largest |L_eq8 − L| over |L|, the paper's eq 8 against the full one.
    pub eq8_gap: f64,
}

impl Uniformity {
    /// Measures the steady slew of `params`' driven boom following
    /// `motions` (its planned ones; `None` for a prescribed slew, or when
    /// the run has no steady part).
    pub fn measure(params: &Params, motions: &Motions) -> Option<Self> {
        let drive = params.drive?;
        let j_eff = drive.inertia + params.mass * params.radius * params.radius;
        let (from, to) = match drive.kind {
            DriveKind::Motor => {
                // Five time constants of the motor's speed response, then 60 s.
                let slope = drive.stall_torque / drive.no_load_rate + drive.friction;
                let from = 5.0 * j_eff / slope;
                (from, from + 60.0)
            }
            DriveKind::Speed => {
                let brake = motions.reference.breakpoints();
                let (accel_end, brake_start) = (*brake.first()?, *brake.get(1)?);
                let settle = 5.0 / params::SPEED_LOOP.0;
                (accel_end + settle, brake_start)
            }
        };
        if !(to > from + 1.0 && to <= 1e4) {
            return None;
        }
        let mut model = ExactModel::new(params, motions.clone()).ok()?;
        let n = 2000;
        let (mut rates, mut gap) = (Vec::with_capacity(n + 1), 0.0_f64);
        for i in 0..=n {
            let t = from + (to - from) * i as f64 / n as f64;
            model.advance_to(t).ok()?;
            rates.push(model.sample().slew_rate);
            let (eq8, full) = model.eq8_momenta();
            if full.abs() > 0.0 {
                gap = gap.max((eq8 - full).abs() / full.abs());
            }
        }
        let mean_rate = rates.iter().sum::<f64>() / rates.len() as f64;
        let deviation = rates
            .iter()
            .fold(0.0_f64, |m, r| m.max((r - mean_rate).abs()));
        Some(Uniformity {
            from,
            to,
            mean_rate,
            deviation,
            eq8_gap: gap,
        })
    }
}

impl Info {
    /// Computes the report for `params`.
    pub fn new(params: &Params) -> Self {
        let linear = match params.motion {
            // The constants describe the cruise at ω even when the motion is start–stop.
            SlewMotion::Uniform => LinearModel::new(params).map(|m| *m.constants()),
            SlewMotion::StartStop { .. } => LinearConstants::new(params),
        };
        let planned = antisway::planned(params);
        let tension_ratio_t0 = planned
            .clone()
            .and_then(|m| ExactModel::new(params, m))
            .map(|m| m.sample().tension_ratio)
            .unwrap_or(1.0);
        Info {
            params: *params,
            linear,
            exact_equilibrium: exact_equilibrium(params),
            tension_ratio_t0,
            stop_time: planned.as_ref().ok().and_then(|m| m.slew.stop_time()),
            uniformity: None,
            rest: None,
            planned,
            gust_sway: None,
            measures: None,
        }
    }

    /// The report with what takes a run of the exact model too: a driven
    /// boom's steady slew ([`Uniformity`]).
    pub fn measured(params: &Params) -> Self {
        Self::measured_with_window(params, antisway::RESIDUAL_WINDOW)
    }

    /// [`Info::measured`] with the residual sway taken over `window` s.
    pub fn measured_with_window(params: &Params, window: f64) -> Self {
        Self::measured_run(params, None, window, SETTLE_BAND)
    }

    /// [`Info::measured_with_window`] with the measures of the run
    /// `motions` gives (an operator's track; `None`: the planned motion)
    /// over `band` (m).
    pub fn measured_run(params: &Params, motions: Option<Motions>, window: f64, band: f64) -> Self {
        let info = Info::new(params);
        let planned = info.planned.as_ref().ok();
        Info {
            uniformity: planned.and_then(|m| Uniformity::measure(params, m)),
            rest: planned.and_then(|m| RestReport::measure(params, m, window)),
            gust_sway: gust_sway(params),
            measures: Measures::measure(params, motions, window, band),
            ..info
        }
    }

    /// The derived constants, in the order of the table. (Long: it is the
    /// table itself, one entry a constant.)
    pub fn rows(&self) -> Vec<InfoRow> {
        let ms = self.measures.as_ref();
        let p = &self.params;
        let k = (p.gravity / p.length).sqrt();
        let lin = self.linear.as_ref().ok();
        let c = |f: fn(&LinearConstants) -> f64| lin.map(f);
        let row = |key, label, value, unit, note, group| InfoRow {
            key,
            label,
            value,
            unit,
            note,
            group,
        };
        use InfoGroup::{Exact, Linear};
        let modes = if p.has_hook() {
            let (w1, w2) = crate::physics::hook::modes(
                p.gravity,
                p.length,
                p.rigging_length,
                p.hook_mass,
                p.mass,
            );
            (w1, Some(w2))
        } else {
            (k, None)
        };
        let wind = wind_load(p);
        vec![
            row(
                "k",
                "k = √(g/l)",
                Some(k),
                "rad/s",
                "natural frequency, fixed pivot (eq 18)",
                Linear,
            ),
            row(
                "v_b",
                "V_B = ωR",
                Some(p.omega * p.radius),
                "m/s",
                "boom tip speed (eq 19)",
                Linear,
            ),
            row("nu1", "ν1 = k + ω", c(|c| c.nu1), "rad/s", "eq 18", Linear),
            row("nu2", "ν2 = k − ω", c(|c| c.nu2), "rad/s", "eq 18", Linear),
            row(
                "y_dyn",
                "y_dyn",
                c(|c| c.y_dyn),
                "m",
                "dynamic deflection A_st A_dyn = ω²Rl/(g − ω²l)",
                Linear,
            ),
            row(
                "alpha_dyn",
                "α_dyn",
                c(|c| c.alpha_dyn),
                "rad",
                "cable angle at A_dyn",
                Linear,
            ),
            row("a1", "A1", c(|c| c.a1), "m", "eq 21", Linear),
            row("a2", "A2", c(|c| c.a2), "m", "eq 21", Linear),
            row(
                "x_max",
                "x_max = y_max",
                c(|c| c.x_max),
                "m",
                "largest sway, eq 23",
                Linear,
            ),
            row(
                "t_k",
                "2π/k",
                Some(std::f64::consts::TAU / k),
                "s",
                "period of the pendulum, fixed pivot",
                Linear,
            ),
            row(
                "t_nu1",
                "2π/ν1",
                c(|c| c.t_nu1),
                "s",
                "period of the first mode",
                Linear,
            ),
            row(
                "t_nu2",
                "2π/ν2",
                c(|c| c.t_nu2),
                "s",
                "period of the second mode",
                Linear,
            ),
            row(
                "t_beat",
                "π/ω",
                Some(std::f64::consts::PI / p.omega),
                "s",
                "beat of the two modes",
                Linear,
            ),
            row(
                "omega1",
                "ω1",
                modes.1.map(|_| modes.0),
                "rad/s",
                "the double pendulum's first sway mode, fixed pivot",
                Exact,
            ),
            row(
                "omega2",
                "ω2",
                modes.1,
                "rad/s",
                "second sway mode: the hook block against the payload",
                Exact,
            ),
            row(
                "period1",
                "2π/ω1",
                modes.1.map(|_| std::f64::consts::TAU / modes.0),
                "s",
                "period of the first mode",
                Exact,
            ),
            row(
                "period2",
                "2π/ω2",
                modes.1.map(|w| std::f64::consts::TAU / w),
                "s",
                "period of the second mode",
                Exact,
            ),
            row(
                "wind_force",
                "mean wind's force",
                wind.map(|w| w.0),
                "N",
                "½ ρ c_w A V0² on the payload at rest (ρ = 1.25 kg/m³)",
                Exact,
            ),
            row(
                "wind_deflection",
                "static deflection",
                wind.map(|w| w.1),
                "m",
                "the payload's lean from the tip's vertical under the mean wind",
                Exact,
            ),
            row(
                "gust_sway",
                "sway from the gust",
                self.gust_sway,
                "m",
                "largest excursion from where the payload hung, boom still",
                Exact,
            ),
            row(
                "settle_time",
                "settle time",
                ms.and_then(|m| m.settle_time),
                "s",
                "after the reference ends, until the payload stays within the settle band",
                Exact,
            ),
            row(
                "stop_error",
                "stop error",
                ms.and_then(|m| m.stop_error),
                "rad",
                "final boom angle minus its target",
                Exact,
            ),
            row(
                "peak_sway",
                "peak sway",
                ms.map(|m| m.peak_sway),
                "m",
                "the payload's largest distance from the tip's vertical",
                Exact,
            ),
            row(
                "rms_sway",
                "rms sway",
                ms.map(|m| m.rms_sway),
                "m",
                "its root mean square over the run",
                Exact,
            ),
            row(
                "peak_slew_accel",
                "largest |φ̈|",
                ms.map(|m| m.peak_slew_accel),
                "rad/s²",
                "the slew drive's effort",
                Exact,
            ),
            row(
                "peak_trolley_accel",
                "largest |R̈|",
                ms.map(|m| m.peak_trolley_accel),
                "m/s²",
                "the trolley drive's effort",
                Exact,
            ),
            row(
                "peak_hoist_accel",
                "largest |l̈|",
                ms.map(|m| m.peak_hoist_accel),
                "m/s²",
                "the hoist drive's effort",
                Exact,
            ),
            row(
                "gust_excursion",
                "gust excursion",
                ms.and_then(|m| m.gust_excursion),
                "m",
                "the payload's largest excursion from where it hung when the gust began",
                Exact,
            ),
            row(
                "tension_ratio_t0",
                "N/mg at t = 0",
                Some(self.tension_ratio_t0),
                "",
                "N_hoist/((m + m_h) g); 1 + (ωR)²/(gl) for a uniform slew",
                Exact,
            ),
            row(
                "alpha_dyn_exact",
                "α_dyn (exact)",
                Some(self.exact_equilibrium.0),
                "rad",
                "tan α = ω²(R + l sin α)/g",
                Exact,
            ),
            row(
                "y_dyn_exact",
                "y_dyn (exact)",
                Some(self.exact_equilibrium.1),
                "m",
                "l sin α",
                Exact,
            ),
            row(
                "stop_time",
                "boom at rest from",
                self.stop_time.filter(|_| p.drive.is_none()),
                "s",
                "start–stop motion",
                Exact,
            ),
            row(
                "slew_rate_mean",
                "mean φ̇, steady slew",
                self.uniformity.map(|u| u.mean_rate),
                "rad/s",
                "driven boom (eq 8), over the steady slew",
                Exact,
            ),
            row(
                "slew_rate_deviation",
                "largest |φ̇ − mean|",
                self.uniformity.map(|u| u.deviation),
                "rad/s",
                "the paper's claim of a uniform slew, measured",
                Exact,
            ),
            row(
                "eq8_gap",
                "eq 8 vs full L",
                self.uniformity.map(|u| u.eq8_gap),
                "",
                "largest |L_eq8 − L|/|L|: the payload's relative motion left out",
                Exact,
            ),
            row(
                "t_rest",
                "t_rest",
                self.rest.map(|r| r.shaped.t_rest),
                "s",
                "when the crane comes to rest",
                Exact,
            ),
            row(
                "residual_sway",
                "residual sway",
                self.rest.map(|r| r.shaped.sway),
                "m",
                "largest horizontal offset from the tip's vertical after t_rest",
                Exact,
            ),
            row(
                "residual_sway_unshaped",
                "residual, unshaped",
                self.rest
                    .filter(|_| p.shaper.is_on())
                    .map(|r| r.unshaped.sway),
                "m",
                "the same stop without the shaper",
                Exact,
            ),
            row(
                "residual_ratio",
                "shaped / unshaped",
                self.rest.filter(|_| p.shaper.is_on()).map(|r| r.ratio()),
                "",
                "residual sway left by the shaper",
                Exact,
            ),
            row(
                "shaper_time_penalty",
                "shaper time penalty",
                self.rest.filter(|_| p.shaper.is_on()).map(|r| r.penalty()),
                "s",
                "t_rest shaped − unshaped",
                Exact,
            ),
        ]
    }

    /// The JSON object of `info --json`: the parameters (the keys of the
    /// parameter table that apply, and the motion's kind), then every row.
    pub fn json(&self) -> serde_json::Value {
        let p = &self.params;
        let mut o = serde_json::Map::new();
        for row in table::ROWS {
            if let Some(v) = row.shown(p) {
                o.insert(row.key.to_string(), v.into());
            }
        }
        o.insert(MOTION_KEY.to_string(), p.motion.kind().name().into());
        o.insert(DRIVE_KEY.to_string(), p.drive.map(|d| d.kind.name()).into());
        o.insert(SHAPER_KEY.to_string(), p.shaper.kind.name().into());
        o.insert(CONTROLLER_KEY.to_string(), p.control.kind.name().into());
        if let (true, Ok(motions)) = (p.shaper.is_on(), &self.planned) {
            let impulses: Vec<serde_json::Value> = motions
                .impulses()
                .iter()
                .map(|(t, a)| serde_json::json!({ "t": t, "a": a }))
                .collect();
            o.insert("shaper_impulses".to_string(), impulses.into());
            o.insert(
                "shaper_design_length".to_string(),
                p.shaper.length(p.length).into(),
            );
        }
        if let Some(r) = &self.rest {
            o.insert("residual_window".to_string(), r.window.into());
        }
        if let Some(m) = &self.measures {
            o.insert("settle_band".to_string(), m.band.into());
        }
        for row in self.rows() {
            o.insert(row.key.to_string(), row.value.into());
        }
        o.insert("linear_available".to_string(), self.linear.is_ok().into());
        if let Err(e) = &self.linear {
            o.insert(
                "linear_unavailable_because".to_string(),
                e.to_string().into(),
            );
        }
        serde_json::Value::Object(o)
    }

    /// The human-readable table of `info`.
    pub fn table(&self, source: &str) -> String {
        let p = &self.params;
        let mut s = String::new();
        let motion = match p.motion {
            SlewMotion::Uniform => "uniform slew from t = 0".to_string(),
            SlewMotion::StartStop {
                stop_angle,
                max_accel,
            } => format!(
                "start–stop to {:.1}° at {} rad/s²",
                stop_angle.to_degrees(),
                format::short(max_accel)
            ),
        };
        let _ = writeln!(s, "slewsway — {source}");
        let _ = writeln!(
            s,
            "  R = {} m, l = {} m, ω = {:.7} rad/s (T = {:.4} s), g = {} m/s², m = {} kg; {motion}",
            format::short(p.radius),
            format::short(p.length),
            p.omega,
            p.period(),
            format::short(p.gravity),
            format::short(p.mass)
        );
        let rows = self.rows();
        for group in [InfoGroup::Linear, InfoGroup::Exact] {
            let _ = writeln!(s);
            let _ = match (group, p.motion) {
                (InfoGroup::Linear, SlewMotion::Uniform) => writeln!(s, "Linear model (eqs 18–23)"),
                (InfoGroup::Linear, SlewMotion::StartStop { .. }) => writeln!(
                    s,
                    "Linear model (eqs 18–23), for the cruise at ω (its analytic solution is for a uniform slew only)"
                ),
                (InfoGroup::Exact, _) => writeln!(s, "Exact model (eqs 12–13)"),
            };
            if let (InfoGroup::Linear, Err(e)) = (group, &self.linear) {
                let _ = writeln!(s, "  not available: {e}");
            }
            for r in rows.iter().filter(|r| r.group == group) {
                if let Some(v) = r.value {
                    let _ = writeln!(s, "  {:<22} {v:>14.7} {:<7} {}", r.label, r.unit, r.note);
                }
            }
        }
        s
    }
}

/// CSV columns of `simulate` (and of the app's CSV export).
pub const SIMULATE_HEADER: &str =
    "t,phi,x1,y1,z1,x2,y2,z2,tension_ratio,vx1,vy1,vz1,slew_rate,jacobi,tension,\
     length,radius,slew_accel,drive_torque,energy,energy_residual,\
     kinetic,potential,work_slew,work_drive,loss_friction,loss_drag,work_hoist,work_trolley,\
     work_wind,hook_x2,hook_y2,hook_z2,rigging_tension_ratio,wind_speed";

/// Appends one CSV row of `simulate` (the columns of [`SIMULATE_HEADER`], and
/// a newline) for sample `s`; `weight` = m g, N. Every number in shortest
/// round-trip form. The columns after `tension`: l and R now (m), φ̈
/// (rad/s²), the torque the slew needs against the cable (N·m), the payload's
/// energy (J) and the energy balance's residual (J; empty for the linear
/// model); then the energy's kinetic and potential parts (J) and the ledger
/// of [`crate::physics::Work`] (J since t = 0, the wind's work last; empty
/// for the linear model); then the hook block's inertial position (m) and
/// the rigging's tension over the payload's weight (empty without a hook
/// block), and the wind speed at the payload (m/s).
pub fn simulate_row(line: &mut String, s: &Sample, weight: f64) {
    for (i, v) in simulate_values(s, weight).iter().enumerate() {
        if i > 0 {
            line.push(',');
        }
        if let Some(x) = v {
            push_round_trip(line, *x);
        }
    }
    line.push('\n');
}

/// How many columns [`SIMULATE_HEADER`] names.
pub const SIMULATE_COLUMNS: usize = 35;

/// The cells of one row of `simulate` for sample `s` ([`simulate_row`]'s
/// numbers, in [`SIMULATE_HEADER`]'s order; `None` for an empty cell).
pub fn simulate_values(s: &Sample, weight: f64) -> [Option<f64>; SIMULATE_COLUMNS] {
    let b = s.payload_in_boom;
    let w = s.payload_in_world;
    let v = s.velocity_in_boom;
    let work = s.work.map(|w| w.as_array());
    let hook = s.hook_in_world.map(|h| h.to_array());
    let mut out = [None; SIMULATE_COLUMNS];
    let always = [
        s.t,
        s.slew_angle,
        b.x,
        b.y,
        b.z,
        w.x,
        w.y,
        w.z,
        s.tension_ratio,
        v.x,
        v.y,
        v.z,
        s.slew_rate,
        s.jacobi,
        s.tension_ratio * weight,
        s.length,
        s.radius,
        s.slew_accel,
        s.drive_torque,
        s.energy,
    ];
    for (cell, x) in out.iter_mut().zip(always) {
        *cell = Some(x);
    }
    // Empty where the model keeps no record of the work (the analytic one).
    out[20] = s.energy_residual;
    out[21] = Some(s.kinetic);
    out[22] = Some(s.energy - s.kinetic);
    for i in 0..7 {
        out[23 + i] = work.map(|w| w[i]);
    }
    for i in 0..3 {
        out[30 + i] = hook.map(|h| h[i]);
    }
    out[33] = s.rigging_tension_ratio;
    out[34] = Some(s.wind_speed);
    out
}

/// The CSV of `samples` (header and rows).
pub fn simulate_csv(samples: &[Sample], weight: f64) -> String {
    let mut out = String::with_capacity(160 * samples.len() + 100);
    out.push_str(SIMULATE_HEADER);
    out.push('\n');
    for s in samples {
        simulate_row(&mut out, s, weight);
    }
    out
}

/// The sweep as CSV; cells where a model does not apply are left empty.
pub fn sweep_csv(points: &[SweepPoint], models: Models) -> String {
    let mut s = String::from("omega,period,length,k");
    if models.linear() {
        s.push_str(",x_max_eq23,x_max_linear");
    }
    if models.exact() {
        s.push_str(",x_max_nonlinear,y_max_nonlinear,tension_ratio_min,tension_ratio_max");
    }
    s.push('\n');
    let opt = |s: &mut String, v: Option<f64>| {
        s.push(',');
        if let Some(v) = v.filter(|v| v.is_finite()) {
            push_round_trip(s, v);
        }
    };
    for p in points {
        push_round_trip(&mut s, p.omega);
        for v in [std::f64::consts::TAU / p.omega, p.length, p.k] {
            opt(&mut s, Some(v));
        }
        if models.linear() {
            opt(&mut s, p.x_max_eq23);
            opt(&mut s, p.x_max_linear);
        }
        if let Some(n) = p.exact {
            for v in [n.x_max, n.y_max, n.tension_min, n.tension_max] {
                opt(&mut s, Some(v));
            }
        }
        s.push('\n');
    }
    s
}

/// CSV columns of `shaping`.
pub const SHAPING_HEADER: &str =
    "ratio,design_length,length,shaper,residual_sway,residual_ratio,linear_v,t_rest,rigging_length,hook_mass";

/// The CSV of sensitivity curves (header and rows, curve after curve).
pub fn shaping_csv(curves: &[Vec<antisway::SensitivityPoint>]) -> String {
    let mut out = String::from(SHAPING_HEADER);
    out.push('\n');
    for p in curves.iter().flatten() {
        for (i, v) in [p.ratio, p.design_length, p.length].iter().enumerate() {
            if i > 0 {
                out.push(',');
            }
            push_round_trip(&mut out, *v);
        }
        out.push(',');
        out.push_str(p.shaper.name());
        for v in [
            p.residual_sway,
            p.residual_ratio,
            p.linear_v,
            p.t_rest,
            p.rigging_length,
            p.hook_mass,
        ] {
            out.push(',');
            push_round_trip(&mut out, v);
        }
        out.push('\n');
    }
    out
}

/// A task's standing as readouts (label, value), for `slewsway info` and the
/// app's task panel: the elapsed time (or the time it was done in), the
/// largest sway on the way, the residual sway at arrival.
pub fn task_rows(status: &crate::physics::task::TaskStatus) -> Vec<(&'static str, String)> {
    let mm = |m: f64| format!("{} mm", format::sig(1e3 * m, 3));
    match status.outcome {
        Some(o) => vec![
            ("task", format!("done in {:.2} s", o.time)),
            ("largest sway on the way", mm(o.max_sway)),
            ("residual sway at arrival", mm(o.arrival_sway)),
        ],
        None => vec![
            (
                "task",
                if status.inside {
                    format!(
                        "in the zone, held still {:.2} s, at {:.2} s",
                        status.held, status.elapsed
                    )
                } else {
                    format!("not done at {:.2} s", status.elapsed)
                },
            ),
            ("largest sway so far", mm(status.max_sway)),
        ],
    }
}

/// The task's lines of `slewsway info`'s table.
pub fn task_text(status: &crate::physics::task::TaskStatus) -> String {
    let mut s = String::from("\nTask (the scenario's [task] zone)\n");
    for (label, value) in task_rows(status) {
        let _ = writeln!(s, "  {label:<26} {value}");
    }
    s
}

/// The task's keys of `slewsway info --json`: `task_done`, `task_time` (s,
/// when done), `task_max_sway` and `task_arrival_sway` (m; null until done).
pub fn task_json(
    status: &crate::physics::task::TaskStatus,
) -> Vec<(&'static str, serde_json::Value)> {
    let o = status.outcome;
    vec![
        ("task_done", o.is_some().into()),
        ("task_time", o.map(|o| o.time).into()),
        (
            "task_max_sway",
            o.map_or(status.max_sway, |o| o.max_sway).into(),
        ),
        ("task_arrival_sway", o.map(|o| o.arrival_sway).into()),
    ]
}

/// The columns of `slewsway compare --out`.
pub const COMPARE_HEADER: &str = "shaper,controller,reference_end,settle_time,stop_error,peak_sway,rms_sway,peak_slew_accel,peak_trolley_accel,peak_hoist_accel,gust_excursion";

/// One run's measures as the compare table's numbers (empty: none).
fn compare_values(m: &Measures) -> [Option<f64>; 9] {
    [
        m.reference_end,
        m.settle_time,
        m.stop_error,
        Some(m.peak_sway),
        Some(m.rms_sway),
        Some(m.peak_slew_accel),
        Some(m.peak_trolley_accel),
        Some(m.peak_hoist_accel),
        m.gust_excursion,
    ]
}

/// The headings of a run's measures in tables (`slewsway compare`'s and
/// the app's pinned runs), in the order of [`measure_cells`].
pub const MEASURE_HEADS: [&str; 9] = [
    "ends (s)",
    "settle (s)",
    "stop err (°)",
    "peak sway (m)",
    "rms sway (m)",
    "slew accel (rad/s²)",
    "trolley accel (m/s²)",
    "hoist accel (m/s²)",
    "gust exc. (m)",
];

/// One run's measures as a table's cells, headed by [`MEASURE_HEADS`]:
/// four significant digits, the stop error in degrees, "—" for none.
pub fn measure_cells(m: &Measures) -> [String; 9] {
    let values = compare_values(m);
    std::array::from_fn(|i| {
        // The stop error reads in degrees.
        let v = if i == 2 {
            values[i].map(f64::to_degrees)
        } else {
            values[i]
        };
        v.map_or("—".to_string(), |v| format::sig(v, 4))
    })
}

/// `slewsway compare`'s CSV: a row per shaper and controller.
pub fn compare_csv(
    runs: &[(
        crate::physics::ShaperKind,
        crate::physics::ControllerKind,
        Measures,
    )],
) -> String {
    let mut out = format!("{COMPARE_HEADER}\n");
    for (shaper, controller, m) in runs {
        out.push_str(&format!("{},{}", shaper.name(), controller.name()));
        for v in compare_values(m) {
            out.push(',');
            if let Some(v) = v {
                out.push_str(&format::round_trip(v));
            }
        }
        out.push('\n');
    }
    out
}

/// `slewsway compare`'s table for a terminal.
pub fn compare_table(
    runs: &[(
        crate::physics::ShaperKind,
        crate::physics::ControllerKind,
        Measures,
    )],
) -> String {
    let heads: Vec<&str> = ["shaper", "controller"]
        .into_iter()
        .chain(MEASURE_HEADS)
        .collect();
    let mut rows: Vec<Vec<String>> = vec![heads.iter().map(|h| h.to_string()).collect()];
    for (shaper, controller, m) in runs {
        let mut row = vec![shaper.name().to_string(), controller.name().to_string()];
        row.extend(measure_cells(m));
        rows.push(row);
    }
    let widths: Vec<usize> = (0..heads.len())
        .map(|c| rows.iter().map(|r| r[c].chars().count()).max().unwrap_or(0))
        .collect();
    let mut out = String::new();
    for r in &rows {
        let cells: Vec<String> = r
            .iter()
            .zip(&widths)
            .map(|(c, w)| format!("{c:>w$}", w = *w))
            .collect();
        out.push_str(cells.join("  ").trim_end());
        out.push('\n');
    }
    if let Some((_, _, m)) = runs.first() {
        out.push_str(&format!(
            "settle: within {} m of the static equilibrium below the tip, judged over {} s after the reference ends\n",
            format::sig(m.band, 3),
            format::sig(m.window, 4)
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_simulate_cells_are_the_header_s_columns() {
        assert_eq!(SIMULATE_HEADER.split(',').count(), SIMULATE_COLUMNS);
        let s = Sample {
            t: 1.5,
            wind_speed: 3.0,
            ..Sample::default()
        };
        let mut line = String::new();
        simulate_row(&mut line, &s, 2.0);
        let cells: Vec<&str> = line.trim_end().split(',').collect();
        assert_eq!(cells.len(), SIMULATE_COLUMNS);
        let values = simulate_values(&s, 2.0);
        for (cell, v) in cells.iter().zip(values) {
            match v {
                Some(x) => assert_eq!(cell.parse::<f64>().ok(), Some(x)),
                None => assert!(cell.is_empty()),
            }
        }
        assert_eq!(values[0], Some(1.5));
        assert_eq!(values[34], Some(3.0));
        assert_eq!(values[20], None, "no energy residual recorded");
    }

    #[test]
    fn one_list_feeds_the_table_and_the_json() {
        let info = Info::new(&Params::paper());
        let json = info.json();
        let table = info.table("preset 'paper'");
        for row in info.rows() {
            assert_eq!(json[row.key].as_f64(), row.value, "{}", row.key);
            if row.value.is_some() {
                assert!(
                    table.contains(row.label),
                    "{} missing in\n{table}",
                    row.label
                );
            }
        }
        assert_eq!(json["motion"], "uniform");
        assert_eq!(json["radius"], 0.492);
        assert!(json["stop_time"].is_null());
        let k = json["k"].as_f64().unwrap();
        assert!((k - 3.448320).abs() < 1e-6);
    }

    #[test]
    fn linear_unavailable_is_said() {
        let p = Params {
            omega: 5.0,
            ..Params::paper()
        };
        let info = Info::new(&p);
        let json = info.json();
        assert_eq!(json["linear_available"], false);
        assert!(json["nu1"].is_null());
        assert!(info.table("x").contains("not available"));
    }
}
