//! The command line, a front end over the core: `app` (the default),
//! `info`, `simulate`, `sweep`, `render`. The parameter flags come from the
//! parameter table ([`scenario::table`]); the reports from [`crate::report`].
//!
//! Every failure a user can cause ends with exit code 2 and one sentence on
//! stderr; nothing here panics on input, and no NaN or infinity is printed.

pub mod app;
pub mod display;
pub mod render;

use crate::jobs;
use crate::physics::antisway;
use crate::physics::antisway::SensitivityAxis;
use crate::physics::sweep::SweepVariable;
use crate::physics::{
    ControllerKind, DriveKind, ModelKind, Models, MotionKind, Motions, Params, ShaperKind,
};
use crate::report::{simulate_row, SIMULATE_HEADER};
use crate::scenario::table::{self, ParamRow};
use crate::scenario::{self, Scenario, ScenarioError};
use crate::sim;
use clap::{Args, Parser, Subcommand};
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
    /// Input shapers' sensitivity: residual sway against the ratio of the
    /// actual to the design frequency, by the exact model, as CSV.
    #[command(allow_negative_numbers = true)]
    Shaping(ShapingArgs),
    /// Runs the scenario under each of a list of shapers and controllers
    /// and prints their measures side by side (settle time, stop error,
    /// peak and rms sway, the drives' effort, a gust's excursion).
    #[command(allow_negative_numbers = true)]
    Compare(CompareArgs),
}

/// Which crane: a preset or a scenario file, then single-parameter overrides.
#[derive(Debug, Args, Clone, Default)]
pub struct ScenarioArgs {
    /// A preset (default: paper).
    #[arg(long, conflicts_with = "scenario", value_name = "NAME", help = preset_help())]
    pub preset: Option<String>,
    /// A scenario TOML file (see assets/*.toml).
    #[arg(long, value_name = "FILE")]
    pub scenario: Option<PathBuf>,
    /// Slewing motion: uniform (the paper's) or start-stop.
    #[arg(long, value_enum, value_name = "KIND")]
    pub motion: Option<MotionKind>,
    /// Drive the boom through its inertia (eq 8) instead of prescribing its
    /// slew: a motor, or a speed controller tracking the start-stop profile of
    /// --stop-angle and --accel. The boom starts at rest; needs --boom-inertia.
    #[arg(long, value_enum, value_name = "KIND", conflicts_with = "motion")]
    pub drive: Option<DriveKind>,
    /// Input shaper on the start-stop slew's rate command (and the hoist's,
    /// the trolley's and a speed drive's reference; exact: ZVD refined on
    /// the exact model), designed at --shaper-length (default: the actual
    /// cable length) and --shaper-zeta.
    #[arg(long, value_name = "KIND", value_parser = parse_shaper)]
    pub shaper: Option<ShaperKind>,
    /// Feedback on top of the planned motion: none, pd (sway damping) or
    /// lqr (designed on the paper's linear model), acting at
    /// --control-period on the slew and the trolley through their rate
    /// limiters, from the sway sensor (--sensor-rate, --sensor-latency,
    /// --sensor-noise, --sensor-resolution; ideal unless given).
    #[arg(long, value_name = "KIND", value_parser = parse_controller)]
    pub controller: Option<ControllerKind>,
    /// The parameter flags, one for each row of the parameter table.
    #[command(flatten)]
    pub params: ParamFlags,
}

/// `--shaper`'s value: a shaper's name or `none`.
fn parse_shaper(s: &str) -> Result<ShaperKind, String> {
    ShaperKind::from_name(s).ok_or_else(|| {
        format!(
            "unknown shaper '{s}': it must be one of {}",
            ShaperKind::ALL.map(ShaperKind::name).join(", ")
        )
    })
}

/// `--axis`'s value.
fn parse_axis(s: &str) -> Result<SensitivityAxis, String> {
    SensitivityAxis::from_name(s).ok_or_else(|| {
        format!(
            "unknown axis '{s}': it must be one of {}",
            SensitivityAxis::ALL.map(SensitivityAxis::name).join(", ")
        )
    })
}

/// `--controller`'s value: a controller's name or `none`.
fn parse_controller(s: &str) -> Result<ControllerKind, String> {
    ControllerKind::from_name(s).ok_or_else(|| {
        format!(
            "unknown controller '{s}': it must be one of {}",
            ControllerKind::ALL.map(ControllerKind::name).join(", ")
        )
    })
}

/// `--preset`'s help, with the presets' names.
fn preset_help() -> String {
    format!(
        "A preset: {} (default: paper)",
        scenario::preset_names().join(", ")
    )
}

/// The flags of [`scenario::table::ROWS`] (`--radius M`, `--stop-angle DEG`,
/// …) and of the task's [`scenario::table::TASK_ROWS`] (`--task-radius M`,
/// …): clap reads them from the tables, so that a new row is a new flag.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ParamFlags {
    /// The flags given: row and value, in the row's unit.
    pub given: Vec<(&'static ParamRow, f64)>,
    /// The task's flags given.
    pub task: Vec<(&'static table::TaskRow, f64)>,
}

/// The flag of a row of either table.
fn row_flag<T>(row: &table::Row<T>) -> clap::Arg {
    clap::Arg::new(row.key)
        .long(row.flag)
        .value_name(row.value_name)
        .value_parser(clap::value_parser!(f64))
        .allow_negative_numbers(true)
        .conflicts_with_all(row.excludes)
        .help(row.help_line())
}

impl clap::Args for ParamFlags {
    fn augment_args(cmd: clap::Command) -> clap::Command {
        let cmd = table::ROWS
            .iter()
            .fold(cmd, |cmd, row| cmd.arg(row_flag(row)));
        table::TASK_ROWS
            .iter()
            .fold(cmd, |cmd, row| cmd.arg(row_flag(row)))
    }

    fn augment_args_for_update(cmd: clap::Command) -> clap::Command {
        Self::augment_args(cmd)
    }
}

impl clap::FromArgMatches for ParamFlags {
    fn from_arg_matches(matches: &clap::ArgMatches) -> Result<Self, clap::Error> {
        let mut flags = ParamFlags::default();
        flags.update_from_arg_matches(matches)?;
        Ok(flags)
    }

    fn update_from_arg_matches(&mut self, matches: &clap::ArgMatches) -> Result<(), clap::Error> {
        for row in table::ROWS {
            if let Some(&v) = matches.get_one::<f64>(row.key) {
                self.given.retain(|(r, _)| r.key != row.key);
                self.given.push((row, v));
            }
        }
        for row in table::TASK_ROWS {
            if let Some(&v) = matches.get_one::<f64>(row.key) {
                self.task.retain(|(r, _)| r.key != row.key);
                self.task.push((row, v));
            }
        }
        Ok(())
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
    /// Window of the residual sway after the crane comes to rest, s.
    #[arg(long, default_value_t = antisway::RESIDUAL_WINDOW, value_name = "S")]
    pub residual_window: f64,
    /// The band around the payload's static equilibrium below the tip that
    /// settle_time is judged by, m.
    #[arg(long, default_value_t = crate::report::SETTLE_BAND, value_name = "M")]
    pub settle_band: f64,
}

/// `slewsway compare`.
#[derive(Debug, Args)]
pub struct CompareArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// The shapers to run (comma-separated, `none` for unshaped).
    #[arg(long, value_name = "LIST", default_value = "none,zvd")]
    pub shapers: String,
    /// The controllers to run (comma-separated).
    #[arg(long, value_name = "LIST", default_value = "none,pd,lqr")]
    pub controllers: String,
    /// Window after the reference motion ends (and after a gust), s.
    #[arg(long, default_value_t = antisway::RESIDUAL_WINDOW, value_name = "S")]
    pub residual_window: f64,
    /// The band settle_time is judged by, m.
    #[arg(long, default_value_t = crate::report::SETTLE_BAND, value_name = "M")]
    pub settle_band: f64,
    /// Write the table as CSV here instead of printing it.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

/// `slewsway shaping`.
#[derive(Debug, Args)]
pub struct ShapingArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// The shapers to compare (comma-separated; default: all of them).
    #[arg(long, value_name = "LIST", default_value = "zv,zvd,zvdd,ei,exact")]
    pub shapers: String,
    /// What the curve varies: the cable length (the ratio is the actual
    /// over the design frequency, √(l_d / l)), or with a hook block the
    /// rigging length or the hook mass (the ratio is the value's over the
    /// crane's, at which the shaper is designed).
    #[arg(long, default_value = "length", value_name = "AXIS", value_parser = parse_axis)]
    pub axis: SensitivityAxis,
    /// First ratio of the actual to the design frequency, √(l_d / l) (or
    /// of the rigging length or hook mass to the crane's).
    #[arg(long, default_value_t = 0.5, value_name = "A")]
    pub ratio_from: f64,
    /// Last ratio.
    #[arg(long, default_value_t = 1.5, value_name = "B")]
    pub ratio_to: f64,
    /// Number of ratios (1 to 10000).
    #[arg(long, default_value_t = 101)]
    pub points: usize,
    /// Window of the residual sway after the crane comes to rest, s.
    #[arg(long, default_value_t = antisway::RESIDUAL_WINDOW, value_name = "S")]
    pub residual_window: f64,
    /// Write the CSV here instead of to standard output.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

/// `slewsway simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Which model computes the motion.
    #[arg(long, value_enum, default_value = "nonlinear")]
    pub model: ModelKind,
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
    pub model: Models,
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
impl From<String> for CliError {
    fn from(message: String) -> Self {
        CliError::input(message)
    }
}
impl From<sim::SimError> for CliError {
    fn from(e: sim::SimError) -> Self {
        CliError::input(e)
    }
}

impl ScenarioArgs {
    /// True when a preset, a scenario file, a motion or a parameter flag was given.
    pub fn names_parameters(&self) -> bool {
        self.preset.is_some() || self.scenario.is_some() || self.overrides()
    }

    /// True when a single-parameter flag (or `--motion`) was given.
    pub fn overrides(&self) -> bool {
        self.motion.is_some()
            || self.drive.is_some()
            || self.shaper.is_some()
            || self.controller.is_some()
            || !self.params.given.is_empty()
            || !self.params.task.is_empty()
    }

    /// The request these flags make: the base, then the overrides.
    pub fn request(&self) -> scenario::Request {
        let mut over = Scenario::default();
        over.motion = self.motion;
        over.drive = self.drive;
        over.shaper = self.shaper;
        over.controller = self.controller;
        for &(row, v) in &self.params.given {
            over.set(row, v);
        }
        for &(row, v) in &self.params.task {
            over.set_task(row, v);
        }
        scenario::Request {
            preset: self.preset.clone(),
            file: self.scenario.clone(),
            over,
        }
    }

    /// The scenario these flags describe (base, then overrides), and its name for messages.
    pub fn scenario(&self) -> Result<(Scenario, String), CliError> {
        Ok(self.request().scenario()?)
    }

    /// The validated parameters, and the preset they are when no flag changed it.
    pub fn params(&self) -> Result<(Params, String), CliError> {
        Ok(self.request().params()?)
    }

    /// The validated parameters and, when the scenario has an operator's
    /// command track, the motions it gives them.
    pub fn run(&self) -> Result<(Params, Option<Motions>), CliError> {
        self.request().run().map_err(CliError::input)
    }
}

/// Runs the command line; returns the exit code.
pub fn run(cli: Cli) -> i32 {
    let result = match cli.command {
        None => app::run(&app::AppArgs::default()),
        Some(Command::App(a)) => app::run(&a),
        Some(Command::Info(a)) => info(&a),
        Some(Command::Simulate(a)) => simulate(&a),
        Some(Command::Sweep(a)) => sweep_cmd(&a),
        Some(Command::Render(a)) => render::render(&a),
        Some(Command::Shaping(a)) => shaping_cmd(&a),
        Some(Command::Compare(a)) => compare_cmd(&a),
    };
    match result {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("error: {}", e.message);
            e.code
        }
    }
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

fn simulate(a: &SimulateArgs) -> Result<(), CliError> {
    // Checked (the model applies) before the output file is created.
    let job = jobs::simulate(&a.scenario.request(), a.model, a.duration, a.dt)
        .map_err(CliError::input)?;
    let mut out = open_out(&a.out)?;
    let mut io_result = writeln!(out, "{SIMULATE_HEADER}");
    let mut line = String::with_capacity(320);
    let weight = job.weight();
    job.run(|s| {
        if io_result.is_err() {
            return;
        }
        line.clear();
        simulate_row(&mut line, s, weight);
        io_result = out.write_all(line.as_bytes());
    })?;
    finish(io_result.and_then(|()| out.flush()), &a.out)
}

fn sweep_cmd(a: &SweepArgs) -> Result<(), CliError> {
    let (variable, from, to) = match (a.omega_from, a.omega_to, a.length_from, a.length_to) {
        (Some(f), Some(t), None, None) => (SweepVariable::Omega, f, t),
        (None, None, Some(f), Some(t)) => (SweepVariable::Length, f, t),
        _ => return Err(CliError::input(jobs::SWEEP_RANGE_NEEDED)),
    };
    let range = jobs::SweepRange { variable, from, to };
    let text = jobs::sweep(&a.scenario.request(), range, a.points, a.duration, a.model)
        .map_err(CliError::input)?;
    write_text(&text, &a.out)
}

/// Writes `text` to `path` (standard output when `None`).
fn write_text(text: &str, path: &Option<PathBuf>) -> Result<(), CliError> {
    let mut out = open_out(path)?;
    finish(
        out.write_all(text.as_bytes()).and_then(|()| out.flush()),
        path,
    )
}

fn info(a: &InfoArgs) -> Result<(), CliError> {
    let text = jobs::info(
        &a.scenario.request(),
        a.residual_window,
        a.settle_band,
        a.json,
    )
    .map_err(CliError::input)?;
    write_text(&text, &None)
}

/// `slewsway shaping`: the curves as CSV, each shaper's robust band on stderr.
fn shaping_cmd(a: &ShapingArgs) -> Result<(), CliError> {
    let study = jobs::ShapingStudy {
        shapers: a.shapers.clone(),
        ratio_from: a.ratio_from,
        ratio_to: a.ratio_to,
        points: a.points,
        residual_window: a.residual_window,
        axis: a.axis,
    };
    let result = jobs::shaping(&a.scenario.request(), &study).map_err(CliError::input)?;
    for band in &result.bands {
        eprintln!("{band}");
    }
    write_text(&result.csv, &a.out)
}

/// A comma-separated list of choices, each one of `all` by `name`.
fn choices<T: Copy>(
    flag: &str,
    list: &str,
    all: &[T],
    name: fn(T) -> &'static str,
) -> Result<Vec<T>, CliError> {
    let mut out = Vec::new();
    for item in list.split(',').map(str::trim).filter(|n| !n.is_empty()) {
        match all.iter().copied().find(|k| name(*k) == item) {
            Some(k) => out.push(k),
            None => {
                let names: Vec<&str> = all.iter().map(|k| name(*k)).collect();
                return Err(CliError::input(format!(
                    "{flag}: unknown name '{item}': each must be one of {}",
                    names.join(", ")
                )));
            }
        }
    }
    if out.is_empty() {
        return Err(CliError::input(format!(
            "{flag} is empty: name at least one"
        )));
    }
    Ok(out)
}

/// `slewsway compare`: the scenario under each shaper × controller.
fn compare_cmd(a: &CompareArgs) -> Result<(), CliError> {
    jobs::check_window(a.residual_window).map_err(CliError::input)?;
    jobs::check_band(a.settle_band).map_err(CliError::input)?;
    let shapers = choices("--shapers", &a.shapers, &ShaperKind::ALL, ShaperKind::name)?;
    let controllers = choices(
        "--controllers",
        &a.controllers,
        &ControllerKind::ALL,
        ControllerKind::name,
    )?;
    let mut runs = Vec::new();
    for &shaper in &shapers {
        for &controller in &controllers {
            let mut flags = a.scenario.clone();
            flags.shaper = Some(shaper);
            flags.controller = Some(controller);
            // A controller's details go with it: without one they are dropped.
            if controller == ControllerKind::None {
                flags
                    .params
                    .given
                    .retain(|(r, _)| r.section != table::Section::Control);
            }
            let (params, source) = flags.params()?;
            let (_, motions) = flags.run()?;
            let m = crate::report::Measures::measure(
                &params,
                motions,
                a.residual_window,
                a.settle_band,
            )
            .ok_or_else(|| {
                CliError::input(format!("{source}: the exact model failed on this run"))
            })?;
            runs.push((shaper, controller, m));
        }
    }
    let text = if a.out.is_some() {
        crate::report::compare_csv(&runs)
    } else {
        crate::report::compare_table(&runs)
    };
    let mut out = open_out(&a.out)?;
    finish(
        out.write_all(text.as_bytes()).and_then(|()| out.flush()),
        &a.out,
    )
}
