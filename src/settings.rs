//! What the app shows and remembers between runs, as plain data: the
//! parameters and every display choice ([`Settings`]), and what a front end
//! asks the app to start with ([`StartUp`]: the command line's flags or a
//! link). No UI here: the sidebar edits these, links ([`crate::share`])
//! read and write them, eframe's storage keeps them.
//!
//! Stored as one JSON string under [`STORAGE_KEY`]. A stored state that does
//! not parse, or whose parameters are out of range, is replaced by the
//! defaults and the user is told why; the app never fails to start over it.

use crate::choices::{CraneModel, Paths, PlotToggles, View, EXAGGERATION};
use crate::physics::task::{Task, TaskOutcome};
use crate::physics::{Models, Params};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// One display setting, declared once: its name (the link key, and the
/// command-line flag where `slewsway render` or `slewsway app` has one),
/// the spellings links used before (still read), and its value.
#[derive(Clone, Copy)]
pub struct DisplayRow {
    pub key: &'static str,
    /// Older link keys, read as this one.
    pub aliases: &'static [&'static str],
    /// The command-line subcommands that have it as `--KEY`.
    pub flag_in: &'static [&'static str],
    pub value: DisplayValue,
}

/// How a display setting reads and writes.
#[derive(Clone, Copy)]
pub enum DisplayValue {
    /// A number in `[min, max]` (its unit for sentences).
    Number {
        min: f64,
        max: f64,
        unit: &'static str,
        get: fn(&Settings) -> f64,
        set: fn(&mut Settings, f64),
    },
    /// On or off.
    Switch {
        get: fn(&Settings) -> bool,
        set: fn(&mut Settings, bool),
    },
    /// One of a choice's names (an enum's `ALL` and `name()`).
    Choice {
        names: fn() -> Vec<&'static str>,
        get: fn(&Settings) -> &'static str,
        /// Sets the choice named (a name of `names`, or an older spelling); false if none.
        set: fn(&mut Settings, &str) -> bool,
    },
    /// A comma-separated list of plots ([`PlotToggles::parse_list`]).
    Plots,
}

/// The display settings (views, models, exaggeration, trails, paths, crane,
/// speed, plots), each once: links read and write them through this table,
/// and `tests/cli.rs` checks that the flags it names exist.
pub const DISPLAY_ROWS: &[DisplayRow] = &[
    DisplayRow {
        key: "model",
        aliases: &[],
        flag_in: &["render", "app"],
        value: DisplayValue::Choice {
            names: || Models::ALL.iter().map(|m| m.name()).collect(),
            get: |s| s.models.name(),
            set: |s, v| Models::from_name(v).map(|m| s.models = m).is_some(),
        },
    },
    DisplayRow {
        key: "view",
        aliases: &[],
        flag_in: &["render", "app"],
        value: DisplayValue::Choice {
            names: || View::ALL.iter().map(|v| v.name()).collect(),
            get: |s| s.view.name(),
            set: |s, v| View::from_name(v).map(|x| s.view = x).is_some(),
        },
    },
    DisplayRow {
        key: "crane",
        aliases: &[],
        flag_in: &["render"],
        value: DisplayValue::Choice {
            names: || CraneModel::ALL.iter().map(|c| c.name()).collect(),
            get: |s| s.crane.name(),
            set: |s, v| CraneModel::from_name(v).map(|c| s.crane = c).is_some(),
        },
    },
    DisplayRow {
        key: "exaggerate",
        aliases: &["sway"],
        flag_in: &["render"],
        value: DisplayValue::Number {
            min: EXAGGERATION.min,
            max: EXAGGERATION.max,
            unit: "",
            get: |s| f64::from(s.exaggeration),
            set: |s, x| s.exaggeration = x as f32,
        },
    },
    DisplayRow {
        key: "trails",
        aliases: &["traces"],
        flag_in: &["render"],
        value: DisplayValue::Switch {
            get: |s| s.trails,
            set: |s, b| s.trails = b,
        },
    },
    DisplayRow {
        key: "trail",
        aliases: &["trace"],
        flag_in: &[],
        value: DisplayValue::Number {
            min: *TRAIL_RANGE.start(),
            max: *TRAIL_RANGE.end(),
            unit: " s",
            get: |s| s.trail_seconds,
            set: |s, x| s.trail_seconds = x,
        },
    },
    DisplayRow {
        key: "paths",
        aliases: &[],
        flag_in: &["render"],
        value: DisplayValue::Choice {
            names: || Paths::ALL.iter().map(|p| p.name()).collect(),
            get: |s| s.paths.name(),
            set: |s, v| Paths::from_name(v).map(|p| s.paths = p).is_some(),
        },
    },
    DisplayRow {
        key: "speed",
        aliases: &[],
        flag_in: &[],
        value: DisplayValue::Number {
            min: *SPEED_RANGE.start(),
            max: *SPEED_RANGE.end(),
            unit: "×",
            get: |s| s.speed,
            set: |s, x| s.speed = x,
        },
    },
    DisplayRow {
        key: "plots",
        aliases: &[],
        flag_in: &["app"],
        value: DisplayValue::Plots,
    },
];

/// The display setting named `key` or by one of its older spellings.
pub fn display_row(key: &str) -> Option<&'static DisplayRow> {
    DISPLAY_ROWS
        .iter()
        .find(|r| r.key == key || r.aliases.contains(&key))
}

/// Key of the settings in eframe's storage.
pub const STORAGE_KEY: &str = "slewsway.settings";

/// How the slewing rate is typed in (and written in a link).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum RateInput {
    /// The period T = 2π/ω, s (as the paper gives it).
    #[default]
    Period,
    /// ω, rad/s.
    Omega,
}

impl RateInput {
    /// Both, in the order of the sidebar's switch.
    pub const ALL: [RateInput; 2] = [RateInput::Period, RateInput::Omega];

    /// The key of its row in the parameter table ([`crate::scenario::table`]).
    pub fn key(self) -> &'static str {
        match self {
            RateInput::Period => "period",
            RateInput::Omega => "omega",
        }
    }

    /// The choice whose row has `key`, if one has.
    pub fn for_key(key: &str) -> Option<RateInput> {
        RateInput::ALL.into_iter().find(|r| r.key() == key)
    }
}

/// Everything persisted.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Settings {
    /// The crane and its motion.
    pub params: Params,
    /// The preset the parameters came from, if untouched since.
    pub preset: Option<String>,
    pub models: Models,
    pub view: View,
    pub rate_input: RateInput,
    /// Factor on the sway in the 3D view (1 = to scale).
    pub exaggeration: f32,
    /// Draw the payload's trails (its paths).
    #[serde(alias = "traces")]
    pub trails: bool,
    /// Which paths.
    pub paths: Paths,
    /// How much of the trail to draw, s.
    #[serde(alias = "trace_seconds")]
    pub trail_seconds: f64,
    /// Playback speed, simulated seconds per wall second.
    pub speed: f64,
    pub plots: PlotToggles,
    /// File names in the export section.
    pub csv_path: String,
    pub png_path: String,
    pub png_size: [u32; 2],
    pub scenario_path: String,
    /// The animation export: its file (.gif; .mp4 or .webm through ffmpeg),
    /// how many seconds up to now, frames per second.
    pub anim_path: String,
    pub anim_seconds: f64,
    pub anim_fps: f64,
    /// The animation's frame size, px.
    pub anim_size: [u32; 2],
    /// The crane model drawn.
    pub crane: crate::choices::CraneModel,
    /// The load's size on a tower crane, m (a scenario's `payload_size`;
    /// `None`: the crane model's own), drawn the same in the app as by
    /// `slewsway render`.
    #[serde(default)]
    pub payload_size: Option<[f64; 3]>,
    /// Draw the paper's Fig. 1 quantities on the 3D view.
    pub annotate: bool,
    /// The task mode's target zone (`None`: no task).
    pub task: Option<Task>,
    /// The best result of each task, by its scenario's name (the shortest time).
    pub task_best: BTreeMap<String, TaskOutcome>,
}

/// Trail length range, s.
pub const TRAIL_RANGE: std::ops::RangeInclusive<f64> = 1.0..=MAX_TRAIL_SECONDS;
/// The longest trail, s.
pub const MAX_TRAIL_SECONDS: f64 = 600.0;
/// Playback speed range.
pub const SPEED_RANGE: std::ops::RangeInclusive<f64> = 0.1..=10.0;
/// PNG export side range, px.
pub const PNG_SIDE_RANGE: std::ops::RangeInclusive<u32> = 16..=8192;
/// The animation export's length (s) and frame rate (1/s).
pub const ANIM_SECONDS: std::ops::RangeInclusive<f64> = 0.5..=120.0;
pub const ANIM_FPS: std::ops::RangeInclusive<f64> = 1.0..=60.0;

impl Default for Settings {
    fn default() -> Self {
        Settings {
            params: Params::paper(),
            preset: Some("paper".to_string()),
            models: Models::Both,
            view: View::Inertial,
            rate_input: RateInput::Period,
            exaggeration: 5.0,
            trails: true,
            paths: Paths::Auto,
            trail_seconds: 30.0,
            speed: 1.0,
            plots: PlotToggles::default(),
            csv_path: "slewsway-run.csv".to_string(),
            png_path: "slewsway-view.png".to_string(),
            png_size: [1920, 1080],
            scenario_path: "scenario.toml".to_string(),
            anim_path: "slewsway.gif".to_string(),
            anim_seconds: 10.0,
            anim_fps: 15.0,
            anim_size: [640, 360],
            crane: crate::choices::CraneModel::Auto,
            payload_size: None,
            annotate: false,
            task: None,
            task_best: BTreeMap::new(),
        }
    }
}

impl Settings {
    /// Brings every field into its range (a hand-edited or old store).
    /// Returns the reason when something had to be reset.
    pub fn sanitize(&mut self) -> Option<String> {
        let mut why = None;
        if let Err(e) = self.params.validate() {
            why = Some(format!("the stored parameters were refused ({e})"));
            self.params = Params::paper();
            self.preset = Some("paper".to_string());
        }
        let clamp_f64 = |v: f64, r: &std::ops::RangeInclusive<f64>| {
            if v.is_finite() {
                v.clamp(*r.start(), *r.end())
            } else {
                1.0_f64.clamp(*r.start(), *r.end())
            }
        };
        self.exaggeration = if self.exaggeration.is_finite() {
            self.exaggeration
                .clamp(EXAGGERATION.min as f32, EXAGGERATION.max as f32)
        } else {
            EXAGGERATION.min as f32
        };
        self.trail_seconds = clamp_f64(self.trail_seconds, &TRAIL_RANGE);
        self.speed = clamp_f64(self.speed, &SPEED_RANGE);
        if let Some(Err(e)) = self.task.map(|t| t.validate()) {
            why = Some(format!("the stored task was refused ({e})"));
            self.task = None;
        }
        for side in self.png_size.iter_mut().chain(&mut self.anim_size) {
            *side = (*side).clamp(*PNG_SIDE_RANGE.start(), *PNG_SIDE_RANGE.end());
        }
        why
    }

    /// Reads the stored settings: the defaults when there are none, and the
    /// defaults with a message when they cannot be used.
    pub fn from_stored(text: Option<&str>) -> (Settings, Option<String>) {
        let Some(text) = text else {
            return (Settings::default(), None);
        };
        match serde_json::from_str::<Settings>(text) {
            Ok(mut s) => {
                let why = s.sanitize();
                let msg = why.map(|w| format!("Stored settings partly reset: {w}."));
                (s, msg)
            }
            Err(e) => (
                Settings::default(),
                Some(format!(
                    "The stored settings could not be read ({e}); starting from the defaults."
                )),
            ),
        }
    }

    /// The JSON text stored.
    pub fn to_stored(&self) -> String {
        serde_json::to_string(self).unwrap_or_default()
    }
}

/// What a front end asks the app to start with: the command line's flags
/// (`slewsway app --view boom …`) or a link (`?preset=paper&view=boom`).
/// What it leaves out (`None`) is kept from the stored settings.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StartUp {
    /// Every setting at once (a link describes the whole state; what it
    /// leaves out takes the default). The export file names and image size
    /// are kept from the stored settings.
    pub settings: Option<Settings>,
    /// These parameters, and the preset they are (`None`: custom).
    pub params: Option<(Params, Option<String>)>,
    /// With the parameters: their scenario's task (`None`: no task).
    pub task: Option<Task>,
    /// The scenario's crane model, if it names one.
    pub crane: Option<crate::choices::CraneModel>,
    /// With the parameters: their scenario's load size (`None`: the crane
    /// model's own).
    pub payload_size: Option<[f64; 3]>,
    pub view: Option<View>,
    pub models: Option<Models>,
    pub plots: Option<PlotToggles>,
    /// Start paused at t = 0.
    pub paused: bool,
}

impl StartUp {
    /// The settings to start with, from the `stored` ones.
    pub fn settings_from(&self, mut stored: Settings) -> Settings {
        if let Some(s) = &self.settings {
            stored = Settings {
                csv_path: std::mem::take(&mut stored.csv_path),
                png_path: std::mem::take(&mut stored.png_path),
                png_size: stored.png_size,
                anim_size: stored.anim_size,
                scenario_path: std::mem::take(&mut stored.scenario_path),
                anim_path: std::mem::take(&mut stored.anim_path),
                task_best: std::mem::take(&mut stored.task_best),
                ..s.clone()
            };
        }
        if let Some((p, preset)) = &self.params {
            stored.params = *p;
            stored.preset = preset.clone();
            stored.task = self.task;
            stored.payload_size = self.payload_size;
        }
        if let Some(m) = self.crane {
            stored.crane = m;
        }
        if let Some(v) = self.view {
            stored.view = v;
        }
        if let Some(m) = self.models {
            stored.models = m;
        }
        if let Some(p) = self.plots {
            stored.plots = p;
        }
        stored
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip() {
        let mut s = Settings {
            view: View::Top,
            speed: 2.5,
            ..Settings::default()
        };
        s.plots.amplitude = true;
        let (back, msg) = Settings::from_stored(Some(&s.to_stored()));
        assert_eq!(back, s);
        assert!(msg.is_none());
    }

    /// A scenario's load size reaches the app's settings with its
    /// parameters (the viewport then draws what `render` draws), and
    /// parameters without one clear a stored one.
    #[test]
    fn a_scenarios_payload_size_starts_with_its_parameters() {
        let stored = Settings {
            payload_size: Some([1.0, 1.0, 1.0]),
            ..Settings::default()
        };
        let with = StartUp {
            params: Some((Params::paper(), None)),
            payload_size: Some([6.0, 2.4, 2.6]),
            ..StartUp::default()
        };
        assert_eq!(
            with.settings_from(stored.clone()).payload_size,
            Some([6.0, 2.4, 2.6])
        );
        let without = StartUp {
            params: Some((Params::paper(), None)),
            ..StartUp::default()
        };
        assert_eq!(without.settings_from(stored.clone()).payload_size, None);
        // No parameters: the stored size stays.
        assert_eq!(
            StartUp::default().settings_from(stored).payload_size,
            Some([1.0, 1.0, 1.0])
        );
    }

    #[test]
    fn corrupt_store_falls_back_with_a_message() {
        let (s, msg) = Settings::from_stored(Some("{ not json"));
        assert_eq!(s, Settings::default());
        assert!(msg.unwrap().contains("could not be read"));
        let (s, msg) = Settings::from_stored(Some(
            r#"{"params":{"radius":-3,"length":1,"omega":0.2,"gravity":9.81,"mass":1,"motion":{"kind":"uniform"}},"speed":1e9}"#,
        ));
        assert_eq!(s.params, Params::paper());
        assert_eq!(s.speed, 10.0);
        assert!(msg.unwrap().contains("boom radius"));
        assert_eq!(Settings::from_stored(None).0, Settings::default());
    }
}
