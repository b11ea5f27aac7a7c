//! `slewsway app` (and `slewsway` with no subcommand): opens the window.

use super::{CliError, ScenarioArgs};
use crate::app::settings::{ModelChoice, PlotToggles, ViewKind};
use crate::app::AppOptions;
use clap::{Args, ValueEnum};

/// `slewsway app`.
#[derive(Debug, Args, Clone, Default)]
pub struct AppArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// The view to start in.
    #[arg(long, value_enum, value_name = "VIEW")]
    pub view: Option<ViewArg>,
    /// Which models to show.
    #[arg(long, value_enum, value_name = "MODEL")]
    pub models: Option<ModelsArg>,
    /// Plots to open: a comma-separated list of tension, sway, relative, absolute,
    /// amplitude; or all, or none.
    #[arg(long, value_name = "LIST", value_parser = parse_plots)]
    pub plots: Option<PlotToggles>,
    /// Start paused at t = 0.
    #[arg(long)]
    pub paused: bool,
    /// Ignore the settings stored by earlier runs, and store none.
    #[arg(long)]
    pub fresh: bool,
    /// Benchmark (scripts/app-fps.sh): play with every plot open, without vsync,
    /// print the frame rate over this many seconds and close. Implies --fresh.
    #[arg(long, hide = true, value_name = "S")]
    pub fps: Option<f64>,
}

/// Views on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ViewArg {
    /// Fixed to the ground.
    Inertial,
    /// Riding on the boom.
    Boom,
    /// From above.
    Top,
}

/// Model choice on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ModelsArg {
    Linear,
    Nonlinear,
    Both,
}

impl AppArgs {
    /// True when a preset, a scenario file or a parameter flag was given.
    fn names_parameters(&self) -> bool {
        self.scenario.preset.is_some() || self.scenario.scenario.is_some() || self.overrides()
    }

    /// The app's start-up options; without parameter flags the stored ones are used.
    pub fn options(&self) -> Result<AppOptions, CliError> {
        let params = if self.names_parameters() {
            let (p, _) = self.scenario.params()?;
            let preset = match (&self.scenario.preset, self.scenario.scenario.is_some()) {
                (Some(name), false) if !self.overrides() => Some(name.clone()),
                _ => None,
            };
            Some((p, preset))
        } else {
            None
        };
        Ok(AppOptions {
            params,
            view: self.view.map(|v| match v {
                ViewArg::Inertial => ViewKind::Inertial,
                ViewArg::Boom => ViewKind::Boom,
                ViewArg::Top => ViewKind::Top,
            }),
            models: self.models.map(|m| match m {
                ModelsArg::Linear => ModelChoice::Linear,
                ModelsArg::Nonlinear => ModelChoice::Nonlinear,
                ModelsArg::Both => ModelChoice::Both,
            }),
            plots: self.plots,
            paused: self.paused && self.fps.is_none(),
            fresh: self.fresh || self.fps.is_some(),
            deterministic: false,
            opaque_panels: false,
            fps_seconds: self.fps,
        })
    }

    /// True when a single-parameter flag was given.
    fn overrides(&self) -> bool {
        let s = &self.scenario;
        s.radius.is_some()
            || s.length.is_some()
            || s.omega.is_some()
            || s.period.is_some()
            || s.gravity.is_some()
            || s.mass.is_some()
            || s.motion.is_some()
            || s.stop_angle.is_some()
            || s.accel.is_some()
    }
}

/// `--plots tension,relative`: which plots to open.
fn parse_plots(text: &str) -> Result<PlotToggles, String> {
    let mut p = PlotToggles {
        tension: false,
        sway: false,
        relative_path: false,
        absolute_path: false,
        amplitude: false,
    };
    for name in text.split(',').map(str::trim).filter(|n| !n.is_empty()) {
        match name {
            "all" => p = PlotToggles::ALL,
            "none" => {}
            "tension" => p.tension = true,
            "sway" => p.sway = true,
            "relative" => p.relative_path = true,
            "absolute" => p.absolute_path = true,
            "amplitude" => p.amplitude = true,
            other => {
                return Err(format!(
                    "unknown plot '{other}'; the plots are tension, sway, relative, absolute, amplitude (or all, none)"
                ))
            }
        }
    }
    Ok(p)
}

/// Runs the app subcommand.
pub fn run(args: &AppArgs) -> Result<(), CliError> {
    let options = args.options()?;
    #[cfg(not(target_arch = "wasm32"))]
    {
        crate::app::run_native(options).map_err(|message| CliError { code: 1, message })
    }
    #[cfg(target_arch = "wasm32")]
    {
        let _ = options;
        Err(CliError::input("the desktop app does not run in a browser"))
    }
}
