//! The desktop app: an [`eframe::App`] wiring the recorded simulation
//! ([`crate::sim::history`]), the renderer (through the GPU bridge,
//! [`crate::ui::gpu_bridge`]) and the egui panels ([`crate::ui`]).
//!
//! The app's state ([`AppState`]) holds plain data; the renderer and the
//! view's texture live in egui-wgpu's callback resources, an animation
//! being saved (its GPU read-back) in [`SlewswayApp`]. Each
//! frame the clock advances by the frame's duration times the speed, the
//! exact model is stepped forward to cover it (incrementally, in fixed
//! steps), and everything shown samples the recorded history at the clock's
//! time. The app repaints continuously only while playing.

pub mod background;
pub mod export;
pub mod fps;
pub mod gamepad;
mod panels;
mod window;

use crate::choices::{PlotToggles, View};
use crate::physics::operator::Axis;
use crate::physics::task::{Task, TaskRun};
use crate::physics::{ParamError, Params};
use crate::report::Info;
use crate::settings::{self, Settings, StartUp, ANIM_FPS, ANIM_SECONDS, SPEED_RANGE};
use crate::sim::history::History;
use crate::sim::pinned::{self, Pinned};
use crate::ui::gpu_bridge;
use crate::ui::plots;
use crate::ui::sidebar::{self, Export, Fields, PinAction, SidebarInput};
use crate::ui::timebar::{self, Clock, TimeInput};
use crate::ui::viewport::{self, ViewportInput, ViewportState};
use background::{AmplitudeCache, SensitivityCache};
pub use window::{adapter_name, SlewswayApp};
#[cfg(not(target_arch = "wasm32"))]
pub use window::{native_options, run_native};

/// The window title.
pub const TITLE: &str = "slewsway — payload sway under a slewing crane boom";

/// Most samples recorded per frame (bounds the work of one frame; at 10× and
/// 0.01 s steps a frame of 1/30 s needs 34).
const RECORD_BUDGET: usize = 4000;
/// Longest frame counted, s (after a stall the clock does not jump).
const MAX_FRAME_DT: f64 = 0.25;

/// How the app starts (from the command line, a link, or a test).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct AppOptions {
    /// What the front end asks for (the command line's flags, a link).
    pub start: StartUp,
    /// Ignore the stored settings (and do not store any).
    pub fresh: bool,
    /// No multisampling in the 3D view (deterministic screenshots).
    pub deterministic: bool,
    /// Paint the panels' background, for renderers that do not clear the
    /// window to [`eframe::App::clear_color`] (egui_kittest's).
    pub opaque_panels: bool,
    /// Benchmark: play with every plot open, without vsync, print the frame
    /// rate over this many seconds and close.
    pub fps_seconds: Option<f64>,
    /// Benchmark: meanwhile drive the crane live ([`fps::scripted_input`]).
    pub fps_input: bool,
    /// Benchmark: play the same operator's track, replayed as prescribed
    /// motions (the baseline of `fps_input`).
    pub fps_replay: bool,
}

/// Everything the app knows, as plain data (no GPU objects).
pub struct AppState {
    pub settings: Settings,
    pub fields: Fields,
    pub history: History,
    /// Earlier runs pinned beside the current one, on the same clock.
    pub pinned: Pinned,
    /// The derived constants of the current parameters.
    pub info: Info,
    /// The clock: the time shown, s.
    pub time: f64,
    pub playing: bool,
    pub viewport: ViewportState,
    /// The amplitude–frequency curve, computed in the background.
    pub amplitude: AmplitudeCache,
    /// The shaper's sensitivity curve, computed in the background, and
    /// what it varies (the cable, or a hook block's rigging or mass).
    pub sensitivity: SensitivityCache,
    pub sensitivity_axis: crate::physics::antisway::SensitivityAxis,
    /// The last message for the user, and whether it is an error.
    pub message: Option<(String, bool)>,
    pub help_open: bool,
    /// The timeline is being dragged (the clock holds still).
    pub scrubbing: bool,
    /// Counts restarts of the run (new parameters or reset).
    pub run_generation: u64,
    /// Driven live by the operator: the deflections now (slew, hoist,
    /// trolley); `None`: the prescribed motion.
    pub operating: Option<[f64; 3]>,
    /// The deflections the sidebar's buttons held on the last frame.
    held: [f64; 3],
    /// The gamepads (the browser's, or gilrs's with the `gamepad` feature),
    /// and whether one was there on the last frame.
    gamepads: gamepad::Gamepads,
    pad_connected: bool,
    persist: bool,
    /// The task watched over this run (when the settings have one).
    pub task: Option<TaskRun>,
    /// The name the task's best result is kept under: the preset or
    /// scenario it came with, "custom" for one made or edited in the sidebar.
    pub task_key: String,
}

impl AppState {
    /// The state for `settings`, with a first message (e.g. about the stored state).
    pub fn new(mut settings: Settings, message: Option<String>, persist: bool) -> Self {
        let mut message = message.map(|m| (m, true));
        if let Some(why) = settings.sanitize() {
            message = Some((format!("Settings reset: {why}."), true));
        }
        let history = History::new(&settings.params).unwrap_or_else(|e| {
            message = Some((format!("Back to the paper's parameters: {e}."), true));
            settings.params = Params::paper();
            settings.preset = Some("paper".to_string());
            History::new(&settings.params).expect("the paper's parameters are valid")
        });
        AppState {
            info: Info::measured(&settings.params),
            history,
            pinned: Pinned::default(),
            fields: Fields::default(),
            time: 0.0,
            playing: true,
            viewport: ViewportState::default(),
            amplitude: AmplitudeCache::default(),
            sensitivity: SensitivityCache::default(),
            sensitivity_axis: Default::default(),
            message,
            help_open: false,
            scrubbing: false,
            run_generation: 0,
            operating: None,
            held: [0.0; 3],
            gamepads: gamepad::Gamepads::default(),
            pad_connected: false,
            task: settings.task.map(TaskRun::new),
            task_key: settings
                .preset
                .clone()
                .unwrap_or_else(|| "custom".to_string()),
            settings,
            persist,
        }
    }

    /// The task's zone as the view draws it.
    pub fn zone(&self) -> Option<crate::scene::Zone> {
        self.task.as_ref().map(|run| {
            let status = run.status();
            crate::scene::Zone {
                task: run.task,
                inside: status.inside,
                done: status.outcome.is_some(),
            }
        })
    }

    /// Sets the task (or none), kept under `key`, and watches the run from
    /// its start again; a task is driven.
    pub fn set_task(&mut self, task: Option<Task>, key: &str) {
        self.settings.task = task;
        self.task = task.map(TaskRun::new);
        self.task_key = key.to_string();
        if task.is_some() && self.operating.is_none() {
            self.set_operating(true);
        }
    }

    /// Brings the task up to the recording's head; when it is done for the
    /// first time, says so and keeps the result if it is the best.
    fn watch_task(&mut self) {
        let Some(run) = &mut self.task else { return };
        let was_done = run.outcome().is_some();
        run.extend(self.history.exact_samples());
        let Some(o) = run.outcome().filter(|_| !was_done) else {
            return;
        };
        let key = self.task_key.clone();
        let best = self.settings.task_best.get(&key).copied();
        let text = match best {
            Some(b) if b.time <= o.time => format!(
                "Task done in {:.2} s (best {:.2} s); residual sway {:.1} mm.",
                o.time,
                b.time,
                1e3 * o.arrival_sway
            ),
            _ => {
                self.settings.task_best.insert(key, o);
                format!(
                    "Task done in {:.2} s, a best; residual sway {:.1} mm.",
                    o.time,
                    1e3 * o.arrival_sway
                )
            }
        };
        self.message = Some((text, false));
    }

    /// Drives the crane live (the run restarts at rest, no command yet) or
    /// goes back to the prescribed motion.
    pub fn set_operating(&mut self, on: bool) {
        self.operating = on.then_some([0.0; 3]);
        self.reset();
    }

    /// Gives the operated run the deflections `wanted` (slew, hoist,
    /// trolley) where they changed, at the head of the recording.
    pub fn operate(&mut self, wanted: [f64; 3]) {
        let Some(now) = self.operating else { return };
        for (i, axis) in Axis::ALL.into_iter().enumerate() {
            if wanted[i] != now[i] {
                match self.history.command(axis, wanted[i]) {
                    Ok(()) => {}
                    Err(e) => self.message = Some((e, true)),
                }
            }
        }
        // What the run holds now (a bound may have refused a deflection).
        let held = self.history.commands().unwrap_or(&[]);
        self.operating = Some(Axis::ALL.map(|a| crate::physics::operator::deflection(held, a)));
        if wanted != [0.0; 3] && !self.playing {
            self.playing = true;
        }
    }

    /// Starts a new run with `params` (already validated); refuses invalid ones.
    pub fn set_params(&mut self, params: Params, preset: Option<String>) -> Result<(), ParamError> {
        let history = match self.operating {
            Some(_) => match History::operated(&params, f64::INFINITY) {
                Ok(h) => {
                    self.operating = Some([0.0; 3]);
                    h
                }
                Err(e) => {
                    // Not drivable (a driven boom, a shaper): back to the prescribed motion.
                    self.message = Some((format!("Driving off: {e}."), true));
                    self.operating = None;
                    History::new(&params)?
                }
            },
            None => History::new(&params)?,
        };
        self.settings.params = params;
        self.settings.preset = preset;
        self.task = self.settings.task.map(TaskRun::new);
        self.info = Info::measured(&params);
        self.history = history;
        self.time = 0.0;
        self.run_generation += 1;
        Ok(())
    }

    /// Restarts the run from t = 0 with the same parameters.
    pub fn reset(&mut self) {
        let p = self.settings.params;
        let preset = self.settings.preset.clone();
        if self.set_params(p, preset).is_err() {
            self.message = Some(("the parameters could not be restarted".to_string(), true));
        }
    }

    /// Pins the current run, or unpins or renames a pinned one.
    pub fn pin(&mut self, action: PinAction) {
        match action {
            PinAction::Pin(name) => {
                let name = if name.trim().is_empty() {
                    pinned::describe(self.history.params())
                } else {
                    name
                };
                // An operated run's own track is measured; a planned one's
                // measures are already in the report.
                let measures = if self.history.commands().is_some() {
                    pinned::measure(
                        &self.history,
                        crate::physics::antisway::RESIDUAL_WINDOW,
                        crate::report::SETTLE_BAND,
                    )
                } else {
                    self.info.measures
                };
                self.message = Some(match self.pinned.pin(&self.history, &name, measures) {
                    Ok(()) => (
                        format!("Pinned \"{name}\": change a parameter to compare."),
                        false,
                    ),
                    Err(e) => (format!("Not pinned: {e}."), true),
                });
            }
            PinAction::Unpin(i) => self.pinned.unpin(i),
            PinAction::Rename(i, name) => self.pinned.rename(i, &name),
            PinAction::UnpinAll => self.pinned.clear(),
        }
    }

    /// Why the linear model cannot run the current parameters, if it cannot.
    pub fn linear_unavailable(&self) -> Option<&ParamError> {
        self.history.linear_model().as_ref().err()
    }

    /// Applies the clock controls.
    pub fn apply_time_input(&mut self, input: &TimeInput) {
        if input.reset {
            self.reset();
        }
        if input.toggle_play {
            self.playing = !self.playing;
            if self.playing
                && self.history.is_complete()
                && self.time >= self.history.recorded_until()
            {
                // At the end of a finished recording, play starts over.
                self.time = 0.0;
            }
        }
        if input.step != 0.0 {
            self.playing = false;
            let target = (self.time + input.step).max(self.history.recorded_from());
            self.history.extend_to(target, usize::MAX);
            self.pinned.extend_to(target, usize::MAX);
            self.time = target.min(self.history.recorded_until());
        }
        if let Some(t) = input.seek {
            self.time = t.clamp(self.history.recorded_from(), self.history.recorded_until());
        }
        if let Some(f) = input.speed_factor {
            self.settings.speed =
                (self.settings.speed * f).clamp(*SPEED_RANGE.start(), *SPEED_RANGE.end());
        }
        if input.toggle_help {
            self.help_open = !self.help_open;
        }
        if let Some(v) = input.view.and_then(|i| View::ALL.get(i)) {
            self.settings.view = *v;
        }
    }

    /// Moves the clock on by `wall_dt` seconds of real time and records what that needs.
    pub fn advance(&mut self, wall_dt: f64) {
        if self.playing && !self.scrubbing {
            let dt = if wall_dt.is_finite() {
                wall_dt.clamp(0.0, MAX_FRAME_DT)
            } else {
                0.0
            };
            self.time += dt * self.settings.speed;
        }
        self.history.extend_to(self.time, RECORD_BUDGET);
        self.pinned.extend_to(self.time, RECORD_BUDGET);
        self.watch_task();
        let end = self.history.recorded_until();
        if self.time >= end {
            self.time = end;
            if self.history.is_complete() && self.playing {
                self.playing = false;
                let why = self.history.failure().map_or_else(
                    || "The recording has ended; press R to restart.".to_string(),
                    |f| format!("Stopped: {f}."),
                );
                self.message = Some((why, self.history.failure().is_some()));
            }
        }
    }

    /// The clock as the time bar shows it.
    pub fn clock(&self) -> Clock {
        Clock {
            time: self.time,
            recorded_until: self.history.recorded_until(),
            recorded_from: self.history.recorded_from(),
            playing: self.playing,
            speed: self.settings.speed,
            slew_angle: self.history.snapshot(self.time).exact.slew_angle,
        }
    }

    /// Saves the next frame of `animation`, if one is being saved (and
    /// forgets it when it is done).
    fn step_animation(
        &mut self,
        animation: &mut Option<export::AnimationJob>,
        render_state: Option<&egui_wgpu::RenderState>,
    ) {
        if animation.is_none() {
            return;
        }
        let zone = self.zone();
        let (Some(job), Some(rs)) = (animation.as_mut(), render_state) else {
            return;
        };
        let history = &self.history;
        let pinned = &self.pinned;
        let settings = &mut self.settings;
        let generation = self.run_generation;
        let status = job.step(rs, |vp, t, size| {
            let now = history.snapshot(t);
            let input = ViewportInput {
                history,
                pinned,
                settings: &mut *settings,
                now: &now,
                run_generation: generation,
                linear_unavailable: None,
                zone,
            };
            viewport::scene_now(vp, &input, size, true)
        });
        self.message = Some(match status {
            export::JobStatus::Working(m) => (m, false),
            export::JobStatus::Finished(r) => {
                *animation = None;
                match r {
                    Ok(m) => (m, false),
                    Err(e) => (format!("Export failed: {e}."), true),
                }
            }
        });
    }

    /// Carries out an export button (an animation starts into `animation`).
    fn export(
        &mut self,
        what: Export,
        animation: &mut Option<export::AnimationJob>,
        render_state: Option<&egui_wgpu::RenderState>,
    ) {
        let result = match what {
            Export::Csv(model) => export::csv_text(&self.history, model, self.time)
                .and_then(|text| export::write_file(&self.settings.csv_path, text.as_bytes())),
            Export::Animation => {
                let fps = self
                    .settings
                    .anim_fps
                    .clamp(*ANIM_FPS.start(), *ANIM_FPS.end());
                let seconds = self
                    .settings
                    .anim_seconds
                    .clamp(*ANIM_SECONDS.start(), *ANIM_SECONDS.end());
                let end = self.time;
                match export::AnimationJob::new(
                    &self.settings.anim_path,
                    self.settings.anim_size,
                    ((end - seconds).max(self.history.recorded_from()), end),
                    fps,
                    self.viewport.clone(),
                ) {
                    Ok(job) if render_state.is_some() => {
                        *animation = Some(job);
                        Ok("Saving the animation…".to_string())
                    }
                    Ok(_) => Err("no GPU: the animation cannot be rendered".to_string()),
                    Err(e) => Err(e),
                }
            }
            Export::SaveScenario => {
                let text = export::scenario_text(&self.settings, self.history.commands());
                export::write_file(&self.settings.scenario_path, text.as_bytes())
            }
            Export::LoadScenario => match export::load_scenario(&self.settings.scenario_path) {
                Ok((s, p)) => {
                    let name = s.name.clone();
                    let path = self.settings.scenario_path.trim().to_string();
                    match self.settings.show_scenario(&s) {
                        Err(e) => Err(format!("{path}: {e}")),
                        Ok(()) => {
                            self.fields = Fields::default();
                            self.set_task(s.task, name.as_deref().unwrap_or("custom"));
                            self.set_params(
                                p,
                                name.filter(|n| {
                                    crate::scenario::preset_names().contains(&n.as_str())
                                }),
                            )
                            .map(|()| format!("Loaded {path}."))
                            .map_err(|e| e.to_string())
                        }
                    }
                }
                Err(e) => Err(e),
            },
            Export::Png => match render_state {
                Some(rs) => {
                    let now = self.history.snapshot(self.time);
                    let zone = self.zone();
                    let input = ViewportInput {
                        history: &self.history,
                        pinned: &self.pinned,
                        settings: &mut self.settings,
                        now: &now,
                        run_generation: self.run_generation,
                        linear_unavailable: None,
                        zone,
                    };
                    export::png(&self.viewport, &input, rs)
                }
                None => Err("no GPU: the PNG cannot be rendered".to_string()),
            },
        };
        self.message = Some(match result {
            Ok(m) => (m, false),
            Err(e) => (format!("Export failed: {e}."), true),
        });
    }
}
