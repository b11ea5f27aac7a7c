//! The command line: `info`, `simulate`, `sweep`.
//!
//! Every failure a user can cause ends with exit code 2 and one sentence on
//! stderr; nothing here panics on input, and no NaN or infinity is printed.

pub mod app;
pub mod render;

use crate::physics::sweep::{self, SweepModels, SweepPoint, SweepVariable};
use crate::physics::{
    exact_equilibrium, LinearConstants, LinearModel, ModelKind, ParamError, Params, Sample,
    SlewMotion, SlewProfile,
};
use crate::scenario::{self, MotionSpec, Scenario, ScenarioError};
use crate::sim::{self, TimeGrid};
use clap::{Args, Parser, Subcommand, ValueEnum};
use std::fmt::Write as _;
use std::io::{self, Write};
use std::path::PathBuf;

/// Exit code for bad input (as clap uses for bad usage).
pub const EXIT_BAD_INPUT: i32 = 2;

/// A payload swinging on its cable while a crane boom slews (Perig, Stadnik & Deriglazov 2014).
#[derive(Debug, Parser)]
#[command(name = "slewsway", version, about, allow_negative_numbers = true)]
pub struct Cli {
    /// What to do; without one, opens the app (as `slewsway app`).
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Open the window: the experiment in 3D, the sidebar, the plots (the default).
    #[command(allow_negative_numbers = true)]
    App(app::AppArgs),
    /// Print the derived constants (k, ν1, ν2, y_dyn, x_max, periods, …).
    #[command(allow_negative_numbers = true)]
    Info(InfoArgs),
    /// Simulate and write the motion as CSV.
    #[command(allow_negative_numbers = true)]
    Simulate(SimulateArgs),
    /// The amplitude–frequency characteristic: largest sway against ω (or l), as CSV.
    #[command(allow_negative_numbers = true)]
    Sweep(SweepArgs),
    /// Render the 3D scene off-screen to a PNG (or a numbered frame sequence).
    #[command(allow_negative_numbers = true)]
    Render(render::RenderArgs),
}

/// Which crane: a preset or a scenario file, then single-parameter overrides.
#[derive(Debug, Args, Clone, Default)]
pub struct ScenarioArgs {
    /// A preset: paper, fig2-a, fig2-b, fig2-c, fig2-d, stop-at-180 (default: paper).
    #[arg(long, conflicts_with = "scenario", value_name = "NAME")]
    pub preset: Option<String>,
    /// A scenario TOML file (see assets/*.toml).
    #[arg(long, value_name = "FILE")]
    pub scenario: Option<PathBuf>,
    /// Boom radius R, m.
    #[arg(long, value_name = "M")]
    pub radius: Option<f64>,
    /// Cable length l, m.
    #[arg(long, value_name = "M")]
    pub length: Option<f64>,
    /// Slewing rate ω, rad/s.
    #[arg(long, conflicts_with = "period", value_name = "RAD/S")]
    pub omega: Option<f64>,
    /// Slewing period T = 2π/ω, s.
    #[arg(long, value_name = "S")]
    pub period: Option<f64>,
    /// Gravity g, m/s².
    #[arg(long, value_name = "M/S²")]
    pub gravity: Option<f64>,
    /// Payload mass m, kg.
    #[arg(long, value_name = "KG")]
    pub mass: Option<f64>,
    /// Slewing motion: uniform (the paper's) or start-stop.
    #[arg(long, value_enum, value_name = "KIND")]
    pub motion: Option<MotionArg>,
    /// Start–stop: the angle at which the boom comes to rest, degrees (implies start-stop).
    #[arg(long, value_name = "DEG")]
    pub stop_angle: Option<f64>,
    /// Start–stop: bounded angular acceleration and braking, rad/s² (implies start-stop).
    #[arg(long, value_name = "RAD/S²")]
    pub accel: Option<f64>,
}

/// Slewing motions on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MotionArg {
    /// φ_e = ωt from t = 0.
    Uniform,
    /// Accelerate, cruise, brake to rest at the stop angle.
    StartStop,
}

/// Models on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ModelArg {
    /// The paper's analytic solution (eqs 18–23).
    Linear,
    /// The exact spherical pendulum (eqs 12–13).
    Nonlinear,
}

impl From<ModelArg> for ModelKind {
    fn from(m: ModelArg) -> Self {
        match m {
            ModelArg::Linear => ModelKind::Linear,
            ModelArg::Nonlinear => ModelKind::Nonlinear,
        }
    }
}

/// `slewsway info`.
#[derive(Debug, Args)]
pub struct InfoArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// One JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// `slewsway simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Which model computes the motion.
    #[arg(long, value_enum, default_value = "nonlinear")]
    pub model: ModelArg,
    /// Simulated time, s.
    #[arg(long, default_value_t = 30.0, value_name = "S")]
    pub duration: f64,
    /// Output step, s: one row per dt, at exact multiples of dt.
    #[arg(long, default_value_t = 0.01, value_name = "S")]
    pub dt: f64,
    /// Write the CSV here instead of to standard output.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

/// Models a sweep computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SweepModelArg {
    /// Eq 23 and the analytic solution only.
    Linear,
    /// The exact model only.
    Nonlinear,
    /// Both, side by side.
    Both,
}

/// `slewsway sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// First slewing rate of an ω sweep, rad/s.
    #[arg(long, requires = "omega_to", conflicts_with_all = ["length_from", "length_to"], value_name = "RAD/S")]
    pub omega_from: Option<f64>,
    /// Last slewing rate of an ω sweep, rad/s.
    #[arg(long, requires = "omega_from", value_name = "RAD/S")]
    pub omega_to: Option<f64>,
    /// First cable length of an l sweep, m.
    #[arg(long, requires = "length_to", value_name = "M")]
    pub length_from: Option<f64>,
    /// Last cable length of an l sweep, m.
    #[arg(long, requires = "length_from", value_name = "M")]
    pub length_to: Option<f64>,
    /// Number of sweep points (1 to 100000).
    #[arg(long, default_value_t = 64)]
    pub points: usize,
    /// Window over which the largest sway is taken, s.
    #[arg(long, default_value_t = 60.0, value_name = "S")]
    pub duration: f64,
    /// Which models to compute.
    #[arg(long, value_enum, default_value = "both")]
    pub model: SweepModelArg,
    /// Write the CSV here instead of to standard output.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

/// An error for the user: a message and an exit code.
#[derive(Debug)]
pub struct CliError {
    /// Exit code.
    pub code: i32,
    /// One sentence.
    pub message: String,
}

impl CliError {
    /// Bad input: exit code 2.
    pub fn input(message: impl ToString) -> Self {
        CliError {
            code: EXIT_BAD_INPUT,
            message: message.to_string(),
        }
    }
}

impl From<ScenarioError> for CliError {
    fn from(e: ScenarioError) -> Self {
        CliError::input(e)
    }
}
impl From<sim::SimError> for CliError {
    fn from(e: sim::SimError) -> Self {
        CliError::input(e)
    }
}

impl ScenarioArgs {
    /// The scenario these flags describe (base, then overrides), and its name for messages.
    pub fn scenario(&self) -> Result<(Scenario, String), CliError> {
        let (base, source) = match (&self.preset, &self.scenario) {
            (_, Some(path)) => (Scenario::load(path)?, path.display().to_string()),
            (Some(name), None) => (scenario::preset(name)?, format!("preset '{name}'")),
            (None, None) => (scenario::preset("paper")?, "preset 'paper'".to_string()),
        };
        let base_motion = base.motion;
        let mut over = Scenario {
            radius: self.radius,
            length: self.length,
            omega: self.omega,
            period: self.period,
            gravity: self.gravity,
            mass: self.mass,
            ..Scenario::default()
        };
        let start_stop_flags = self.stop_angle.is_some() || self.accel.is_some();
        over.motion = match (self.motion, start_stop_flags) {
            (Some(MotionArg::Uniform), true) => {
                return Err(CliError::input(
                    "--stop-angle and --accel describe a start-stop motion; they cannot be used with --motion uniform",
                ))
            }
            (Some(MotionArg::Uniform), false) => Some(MotionSpec::Uniform),
            (Some(MotionArg::StartStop), _) | (None, true) => Some(MotionSpec::start_stop_over(
                base_motion,
                self.stop_angle,
                self.accel,
            )),
            (None, false) => None,
        };
        let source = if over == Scenario::default() {
            source
        } else {
            format!("{source} with the given flags")
        };
        Ok((base.overridden_by(&over), source))
    }

    /// The validated parameters.
    pub fn params(&self) -> Result<(Params, String), CliError> {
        let (s, source) = self.scenario()?;
        let p = s.params(&source)?;
        Ok((p, source))
    }
}

/// Runs the command line; returns the exit code.
pub fn run(cli: Cli) -> i32 {
    let result = match cli.command {
        // Without a display, the window cannot open: print the constants and the usage instead.
        None => app::run(&app::AppArgs::default()).or_else(|e| welcome().and(Err(e))),
        Some(Command::App(a)) => app::run(&a),
        Some(Command::Info(a)) => info(&a),
        Some(Command::Simulate(a)) => simulate(&a),
        Some(Command::Sweep(a)) => sweep_cmd(&a),
        Some(Command::Render(a)) => render::render(&a),
    };
    match result {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("error: {}", e.message);
            e.code
        }
    }
}

/// Shortest round-trip form of a finite number (the row check guarantees finiteness).
fn num(out: &mut String, v: f64) {
    let mut b = ryu::Buffer::new();
    out.push_str(b.format(v));
}

fn open_out(path: &Option<PathBuf>) -> Result<Box<dyn Write>, CliError> {
    Ok(match path {
        Some(p) => Box::new(io::BufWriter::new(std::fs::File::create(p).map_err(
            |e| CliError::input(format!("cannot write {}: {e}", p.display())),
        )?)),
        None => Box::new(io::BufWriter::new(io::stdout().lock())),
    })
}

/// A write error: a closed pipe (`| head`) ends quietly, anything else is reported.
fn write_failed(e: io::Error, path: &Option<PathBuf>) -> Option<CliError> {
    if e.kind() == io::ErrorKind::BrokenPipe {
        return None;
    }
    let target = path
        .as_ref()
        .map_or("standard output".to_string(), |p| p.display().to_string());
    Some(CliError {
        code: 1,
        message: format!("cannot write {target}: {e}"),
    })
}

fn finish(res: io::Result<()>, path: &Option<PathBuf>) -> Result<(), CliError> {
    match res {
        Ok(()) => Ok(()),
        Err(e) => write_failed(e, path).map_or(Ok(()), Err),
    }
}

/// CSV columns of `simulate`.
pub const SIMULATE_HEADER: &str =
    "t,phi,x1,y1,z1,x2,y2,z2,tension_ratio,vx1,vy1,vz1,slew_rate,jacobi,tension";

fn simulate(a: &SimulateArgs) -> Result<(), CliError> {
    let (params, _) = a.scenario.params()?;
    let grid = TimeGrid::new(a.duration, a.dt).map_err(CliError::input)?;
    // Check that the model applies before creating the output file.
    sim::Simulation::new(a.model.into(), &params).map_err(CliError::input)?;
    let mut out = open_out(&a.out)?;
    let mut io_result = writeln!(out, "{SIMULATE_HEADER}");
    let mut line = String::with_capacity(320);
    let weight = params.mass * params.gravity;
    let run = sim::run_with(a.model.into(), &params, &grid, |s| {
        if io_result.is_err() {
            return;
        }
        line.clear();
        simulate_row(&mut line, s, weight);
        io_result = out.write_all(line.as_bytes());
    });
    run?;
    finish(io_result.and_then(|()| out.flush()), &a.out)
}

/// Appends one CSV row of `simulate` (the columns of [`SIMULATE_HEADER`], and
/// a newline) for sample `s`; `weight` = m g, N. The app's CSV export uses it too.
pub fn simulate_row(line: &mut String, s: &Sample, weight: f64) {
    let b = s.payload_in_boom;
    let w = s.payload_in_world;
    let v = s.velocity_in_boom;
    let values = [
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
    ];
    for (i, &x) in values.iter().enumerate() {
        if i > 0 {
            line.push(',');
        }
        num(line, x);
    }
    line.push('\n');
}

fn sweep_cmd(a: &SweepArgs) -> Result<(), CliError> {
    let (params, _) = a.scenario.params()?;
    let (variable, from, to, limits) = match (a.omega_from, a.omega_to, a.length_from, a.length_to) {
        (Some(f), Some(t), None, None) => (SweepVariable::Omega, f, t, crate::physics::params::OMEGA),
        (None, None, Some(f), Some(t)) => (SweepVariable::Length, f, t, crate::physics::params::LENGTH),
        _ => {
            return Err(CliError::input(
                "give the sweep range as --omega-from A --omega-to B (rad/s) or --length-from A --length-to B (m)",
            ))
        }
    };
    for v in [from, to] {
        limits.check(v).map_err(CliError::input)?;
    }
    if !(1..=100_000).contains(&a.points) {
        return Err(CliError::input(format!(
            "--points = {} is out of range: it must be between 1 and 100000",
            a.points
        )));
    }
    if !(a.duration.is_finite() && a.duration > 0.0 && a.duration <= 1e5) {
        return Err(CliError::input(format!(
            "--duration = {} s is out of range: it must be above 0 and at most 100000 s",
            a.duration
        )));
    }
    let models = SweepModels {
        linear: a.model != SweepModelArg::Nonlinear,
        nonlinear: a.model != SweepModelArg::Linear,
    };
    let values = sweep::linspace(from, to, a.points);
    let points =
        sweep::sweep(&params, variable, &values, a.duration, models).map_err(CliError::input)?;
    let mut out = open_out(&a.out)?;
    let text = sweep_csv(&points, models);
    finish(
        out.write_all(text.as_bytes()).and_then(|()| out.flush()),
        &a.out,
    )
}

/// The sweep as CSV; cells where a model does not apply are left empty.
pub fn sweep_csv(points: &[SweepPoint], models: SweepModels) -> String {
    let mut s = String::from("omega,period,length,k");
    if models.linear {
        s.push_str(",x_max_eq23,x_max_linear");
    }
    if models.nonlinear {
        s.push_str(",x_max_nonlinear,y_max_nonlinear,tension_ratio_min,tension_ratio_max");
    }
    s.push('\n');
    let opt = |s: &mut String, v: Option<f64>| {
        s.push(',');
        if let Some(v) = v.filter(|v| v.is_finite()) {
            num(s, v);
        }
    };
    for p in points {
        num(&mut s, p.omega);
        for v in [std::f64::consts::TAU / p.omega, p.length, p.k] {
            s.push(',');
            num(&mut s, v);
        }
        if models.linear {
            opt(&mut s, p.x_max_eq23);
            opt(&mut s, p.x_max_linear);
        }
        if let Some(n) = p.nonlinear {
            for v in [n.x_max, n.y_max, n.tension_min, n.tension_max] {
                opt(&mut s, Some(v));
            }
        }
        s.push('\n');
    }
    s
}

/// Everything `info` reports.
#[derive(Debug, Clone)]
pub struct Info {
    pub params: Params,
    pub linear: Result<LinearConstants, ParamError>,
    /// Exact α_dyn and y_dyn (conical-pendulum equilibrium), rad and m.
    pub exact_equilibrium: (f64, f64),
    /// N/mg at t = 0, exact.
    pub tension_ratio_t0: f64,
    pub stop_time: Option<f64>,
}

impl Info {
    /// Computes the report for `params`.
    pub fn new(params: &Params) -> Self {
        let linear = match params.motion {
            // The constants describe the cruise at ω even when the motion is start–stop.
            SlewMotion::Uniform => LinearModel::new(params).map(|m| *m.constants()),
            SlewMotion::StartStop { .. } => LinearConstants::new(params),
        };
        let sample = crate::physics::NonlinearModel::new(params)
            .map(|m| m.sample().tension_ratio)
            .unwrap_or(1.0);
        Info {
            params: *params,
            linear,
            exact_equilibrium: exact_equilibrium(params),
            tension_ratio_t0: sample,
            stop_time: SlewProfile::new(params).stop_time(),
        }
    }

    /// The JSON object of `info --json`.
    pub fn json(&self) -> serde_json::Value {
        let p = &self.params;
        let mut o = serde_json::json!({
            "radius": p.radius,
            "length": p.length,
            "omega": p.omega,
            "period": p.period(),
            "gravity": p.gravity,
            "mass": p.mass,
            "motion": p.motion.kind(),
            "k": (p.gravity / p.length).sqrt(),
            "t_k": std::f64::consts::TAU / (p.gravity / p.length).sqrt(),
            "t_beat": std::f64::consts::PI / p.omega,
            "v_b": p.omega * p.radius,
            "tension_ratio_t0": self.tension_ratio_t0,
            "alpha_dyn_exact": self.exact_equilibrium.0,
            "y_dyn_exact": self.exact_equilibrium.1,
            "stop_time": self.stop_time,
        });
        let keys = [
            "nu1",
            "nu2",
            "y_dyn",
            "alpha_dyn",
            "a1",
            "a2",
            "x_max",
            "t_nu1",
            "t_nu2",
        ];
        match &self.linear {
            Ok(c) => {
                let vals = [
                    c.nu1,
                    c.nu2,
                    c.y_dyn,
                    c.alpha_dyn,
                    c.a1,
                    c.a2,
                    c.x_max,
                    c.t_nu1,
                    c.t_nu2,
                ];
                for (k, v) in keys.iter().zip(vals) {
                    o[*k] = v.into();
                }
                o["linear_available"] = true.into();
            }
            Err(e) => {
                for k in keys {
                    o[k] = serde_json::Value::Null;
                }
                o["linear_available"] = false.into();
                o["linear_unavailable_because"] = e.to_string().into();
            }
        }
        o
    }

    /// The human-readable table of `info`.
    pub fn table(&self, source: &str) -> String {
        let p = &self.params;
        let k = (p.gravity / p.length).sqrt();
        let mut s = String::new();
        let motion = match p.motion {
            SlewMotion::Uniform => "uniform slew from t = 0".to_string(),
            SlewMotion::StartStop {
                target_angle,
                max_accel,
            } => format!(
                "start–stop to {:.1}° at {max_accel} rad/s²",
                target_angle.to_degrees()
            ),
        };
        let _ = writeln!(s, "slewsway — {source}");
        let _ = writeln!(
            s,
            "  R = {} m, l = {} m, ω = {:.7} rad/s (T = {:.4} s), g = {} m/s², m = {} kg; {motion}",
            p.radius,
            p.length,
            p.omega,
            p.period(),
            p.gravity,
            p.mass
        );
        let _ = writeln!(s);
        let row = |s: &mut String, name: &str, v: f64, unit: &str, note: &str| {
            let _ = writeln!(s, "  {name:<22} {v:>14.7} {unit:<7} {note}");
        };
        let _ = match p.motion {
            SlewMotion::Uniform => writeln!(s, "Linear model (eqs 18–23)"),
            SlewMotion::StartStop { .. } => writeln!(
                s,
                "Linear model (eqs 18–23), for the cruise at ω (its analytic solution is for a uniform slew only)"
            ),
        };
        row(
            &mut s,
            "k = √(g/l)",
            k,
            "rad/s",
            "natural frequency, fixed pivot",
        );
        row(
            &mut s,
            "V_B = ωR",
            p.omega * p.radius,
            "m/s",
            "boom tip speed",
        );
        match &self.linear {
            Ok(c) => {
                row(&mut s, "ν1 = k + ω", c.nu1, "rad/s", "eq 18");
                row(&mut s, "ν2 = k − ω", c.nu2, "rad/s", "eq 18");
                row(
                    &mut s,
                    "y_dyn",
                    c.y_dyn,
                    "m",
                    "dynamic deflection A_st A_dyn",
                );
                row(&mut s, "α_dyn", c.alpha_dyn, "rad", "cable angle at A_dyn");
                row(&mut s, "A1", c.a1, "m", "eq 21");
                row(&mut s, "A2", c.a2, "m", "eq 21");
                row(&mut s, "x_max = y_max", c.x_max, "m", "eq 23");
                row(&mut s, "2π/k", c.t_k, "s", "");
                row(&mut s, "2π/ν1", c.t_nu1, "s", "");
                row(&mut s, "2π/ν2", c.t_nu2, "s", "");
                row(&mut s, "π/ω", c.t_beat, "s", "beat of the two modes");
            }
            Err(e) => {
                let _ = writeln!(s, "  not available: {e}");
            }
        }
        let _ = writeln!(s);
        let _ = writeln!(s, "Exact model (eqs 12–13)");
        row(
            &mut s,
            "N/mg at t = 0",
            self.tension_ratio_t0,
            "",
            "1 + (ωR)²/(gl) for a uniform slew",
        );
        row(
            &mut s,
            "α_dyn (exact)",
            self.exact_equilibrium.0,
            "rad",
            "tan α = ω²(R + l sin α)/g",
        );
        row(
            &mut s,
            "y_dyn (exact)",
            self.exact_equilibrium.1,
            "m",
            "l sin α",
        );
        if let Some(t) = self.stop_time {
            row(&mut s, "boom at rest from", t, "s", "start–stop motion");
        }
        s
    }
}

fn info(a: &InfoArgs) -> Result<(), CliError> {
    let (params, source) = a.scenario.params()?;
    let info = Info::new(&params);
    let text = if a.json {
        format!("{}\n", info.json())
    } else {
        info.table(&source)
    };
    let path = None;
    let mut out = open_out(&path)?;
    finish(
        out.write_all(text.as_bytes()).and_then(|()| out.flush()),
        &path,
    )
}

fn welcome() -> Result<(), CliError> {
    let params = Params::paper();
    let mut text = Info::new(&params).table("preset 'paper' (the paper's Section 5 experiment)");
    text.push_str(
        "\nUsage:\n  slewsway info     [--preset NAME | --scenario FILE] [--length M …] [--json]\n  \
         slewsway simulate [--model linear|nonlinear] [--duration S] [--dt S] [--out FILE]\n  \
         slewsway sweep    --omega-from A --omega-to B --points N [--model linear|nonlinear|both]\n\
         Run `slewsway --help` or `slewsway <command> --help` for every flag.\n",
    );
    let path = None;
    let mut out = open_out(&path)?;
    finish(
        out.write_all(text.as_bytes()).and_then(|()| out.flush()),
        &path,
    )
}
