//! `slewsway app` (and `slewsway` with no subcommand): opens the window.
//!
//! Exit codes: 0 closed; 2 bad input; 4 no display to open a window on
//! (neither `DISPLAY` nor `WAYLAND_DISPLAY` is set: the other subcommands
//! still work); 1 the window could not be opened for another reason.

use super::display::{DisplayFlags, FlagsOf};
use super::{CliError, ScenarioArgs};
use crate::app::AppOptions;
use crate::settings::{Settings, StartUp};
use clap::Args;

/// Exit code when there is no display to open the window on.
pub const EXIT_NO_DISPLAY: i32 = 4;

/// `app`'s display flags: without them the app keeps what it showed last.
#[derive(Debug, Clone, Default)]
pub struct App;

impl FlagsOf for App {
    const SUBCOMMAND: &'static str = "app";
    fn defaults() -> Option<Settings> {
        None
    }
}

/// `slewsway app`.
#[derive(Debug, Args, Clone, Default)]
pub struct AppArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// The display flags (--view, --model, --crane, --exaggerate, --trails,
    /// --trail, --paths, --speed, --plots, --annotate), from the display
    /// table; those not given keep the stored settings.
    #[command(flatten)]
    pub display: DisplayFlags<App>,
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
    /// With --fps: drive the crane live meanwhile, a new deflection on one
    /// axis every few frames (the cost of live input, scripts/app-fps.sh).
    #[arg(long, hide = true, requires = "fps")]
    pub fps_input: bool,
    /// With --fps: play the --fps-input operator's track as prescribed
    /// motions (its baseline).
    #[arg(long, hide = true, requires = "fps", conflicts_with = "fps_input")]
    pub fps_replay: bool,
}

impl AppArgs {
    /// What the app starts with; without parameter flags the stored parameters are kept.
    pub fn start_up(&self) -> Result<StartUp, CliError> {
        let s = &self.scenario;
        let params = if s.names_parameters() {
            let (p, _) = s.params()?;
            let preset = match (&s.preset, s.scenario.is_some()) {
                (Some(name), false) if !s.overrides() => Some(name.clone()),
                _ => None,
            };
            Some((p, preset))
        } else {
            None
        };
        // The scenario's own display settings, then the flags over them.
        let (task, crane, payload_size, mut display) = if s.names_parameters() {
            let (scenario, source) = s.scenario()?;
            let display = crate::settings::scenario_display(&scenario)
                .map_err(|e| CliError::input(format!("{source}: {e}")))?;
            (
                scenario.task,
                scenario.crane,
                scenario.payload_size,
                display,
            )
        } else {
            (None, None, None, Vec::new())
        };
        display.extend(self.display.checked()?);
        Ok(StartUp {
            settings: None,
            params,
            task,
            crane,
            payload_size,
            display,
            paused: self.paused && self.fps.is_none(),
        })
    }

    /// The app's start-up options.
    pub fn options(&self) -> Result<AppOptions, CliError> {
        Ok(AppOptions {
            start: self.start_up()?,
            fresh: self.fresh || self.fps.is_some(),
            fps_seconds: self.fps,
            fps_input: self.fps_input,
            fps_replay: self.fps_replay,
            ..AppOptions::default()
        })
    }
}

/// The sentence for a machine without a display, if this is one.
fn missing_display() -> Option<String> {
    let unix_desktop = cfg!(all(
        unix,
        not(target_os = "macos"),
        not(target_os = "ios"),
        not(target_os = "android"),
        not(target_arch = "wasm32")
    ));
    let has = |name| std::env::var_os(name).is_some_and(|v| !v.is_empty());
    (unix_desktop && !has("DISPLAY") && !has("WAYLAND_DISPLAY")).then(|| {
        "no display: neither DISPLAY nor WAYLAND_DISPLAY is set, so the window cannot open \
         (`slewsway info`, `simulate`, `sweep` and `render` work without one)"
            .to_string()
    })
}

/// Runs the app subcommand.
pub fn run(args: &AppArgs) -> Result<(), CliError> {
    let options = args.options()?;
    if let Some(message) = missing_display() {
        return Err(CliError {
            code: EXIT_NO_DISPLAY,
            message,
        });
    }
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
