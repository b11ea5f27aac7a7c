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
/// command-line flag of the subcommands in [`DisplayRow::flag_in`]), the
/// spellings used before (still read), its label and help, and its value.
/// The clap flags (`cli::DisplayFlags`), links ([`crate::share`]), the
/// sidebar's labels, tooltips and ranges, and `tests/` all read these rows.
#[derive(Clone, Copy)]
pub struct DisplayRow {
    pub key: &'static str,
    /// Older spellings, read as this one (in links and as hidden flags).
    pub aliases: &'static [&'static str],
    /// The command-line subcommands that have it as `--KEY`.
    pub flag_in: &'static [&'static str],
    /// Links carry it (the export's image size and frame rate they do not).
    pub in_links: bool,
    /// The sidebar's label.
    pub label: &'static str,
    /// The flag's value name in `--help`.
    pub value_name: &'static str,
    /// What it is, for `--help` and tooltips.
    pub help: &'static str,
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
        /// Whole numbers only (pixels).
        whole: bool,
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
    /// Three sides `l,w,h` in `limits` (or `auto`: `None`, the crane
    /// model's own).
    Sides {
        limits: crate::physics::params::Limits,
        get: fn(&Settings) -> Option<[f64; 3]>,
        set: fn(&mut Settings, Option<[f64; 3]>),
    },
}

/// The spellings of on and off a switch accepts (the first two are written).
pub const SWITCH_WORDS: [(&str, bool); 8] = [
    ("on", true),
    ("off", false),
    ("1", true),
    ("0", false),
    ("true", true),
    ("false", false),
    ("yes", true),
    ("no", false),
];

impl DisplayRow {
    /// The value of `s` as links write it (and `--help` shows a default).
    pub fn text(&self, s: &Settings) -> String {
        match self.value {
            DisplayValue::Number { get, .. } => crate::format::sig(get(s), 12),
            DisplayValue::Switch { get, .. } => if get(s) { "on" } else { "off" }.to_string(),
            DisplayValue::Choice { get, .. } => get(s).to_string(),
            DisplayValue::Plots => s.plots.list(),
            DisplayValue::Sides { get, .. } => match get(s) {
                None => "auto".to_string(),
                Some(v) => v.map(|x| crate::format::sig(x, 12)).join(","),
            },
        }
    }

    /// What it allows, in a few words (`1 to 1000`, `one of a, b`, …).
    pub fn allowed(&self) -> String {
        use crate::format::sig;
        match self.value {
            DisplayValue::Number { min, max, unit, .. } => {
                format!("{} to {}{unit}", sig(min, 6), sig(max, 6))
            }
            DisplayValue::Switch { .. } => "on or off".to_string(),
            DisplayValue::Choice { names, .. } => format!("one of {}", names().join(", ")),
            DisplayValue::Plots => format!(
                "a comma-separated list of {}; or all, or none",
                crate::choices::Plot::ALL.map(|p| p.name()).join(", ")
            ),
            DisplayValue::Sides { limits: l, .. } => format!(
                "auto, or length,width,height in {}, each from {} to {}",
                l.unit,
                sig(l.min, 6),
                sig(l.max, 6)
            ),
        }
    }

    /// One line for `--help` and tooltips: what it is and what it allows.
    pub fn help_line(&self) -> String {
        format!("{} ({})", self.help, self.allowed())
    }

    /// Reads `text` into `s`. The error says why it cannot be read ("it
    /// must be …"); the caller names the key.
    pub fn read(&self, text: &str, s: &mut Settings) -> Result<(), String> {
        let word = text.trim().to_ascii_lowercase();
        match self.value {
            DisplayValue::Number {
                min,
                max,
                unit,
                whole,
                set,
                ..
            } => {
                let x = word
                    .parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| "not a number".to_string())?;
                self.check(x).map_err(|_| {
                    let f = |v| crate::format::sig(v, 12);
                    let kind = if whole { "a whole number " } else { "" };
                    format!("it must be {kind}between {} and {}{unit}", f(min), f(max))
                })?;
                set(s, x);
            }
            DisplayValue::Switch { set, .. } => {
                let (_, on) = SWITCH_WORDS
                    .iter()
                    .find(|(w, _)| *w == word)
                    .ok_or_else(|| {
                        let words: Vec<&str> = SWITCH_WORDS.iter().map(|(w, _)| *w).collect();
                        format!("it must be one of {}", words.join(", "))
                    })?;
                set(s, *on);
            }
            DisplayValue::Choice { names, set, .. } => {
                if !set(s, &word) {
                    return Err(format!("it must be one of {}", names().join(", ")));
                }
            }
            DisplayValue::Plots => s.plots = PlotToggles::parse_list(text)?,
            DisplayValue::Sides { limits, set, .. } => {
                if word == "auto" {
                    set(s, None);
                    return Ok(());
                }
                let sides: Vec<Option<f64>> = word
                    .split(',')
                    .map(|x| {
                        x.trim()
                            .parse::<f64>()
                            .ok()
                            .filter(|x| limits.check(*x).is_ok())
                    })
                    .collect();
                match sides[..] {
                    [Some(l), Some(w), Some(h)] => set(s, Some([l, w, h])),
                    _ => return Err(format!("it must be {}", self.allowed())),
                }
            }
        }
        Ok(())
    }

    /// A number checked against the row's range (and whole where the row
    /// counts pixels); the sentence names the flag (`--KEY = v is out of
    /// range: …`).
    pub fn check(&self, x: f64) -> Result<f64, String> {
        let DisplayValue::Number {
            min,
            max,
            unit,
            whole,
            ..
        } = self.value
        else {
            return Err(format!("--{} is not a number", self.key));
        };
        let flag = format!("--{}", self.key);
        if !(x.is_finite() && (min..=max).contains(&x)) {
            return Err(crate::format::out_of_range(&flag, x, unit.trim(), min, max));
        }
        if whole && x.fract() != 0.0 {
            return Err(format!(
                "{flag} = {} must be a whole number",
                crate::format::short(x)
            ));
        }
        Ok(x)
    }

    /// Sets `text` on `s` as a front end's flag or keyword gives it: a
    /// number out of the row's range refused with the flag's sentence
    /// ([`DisplayRow::check`]), any other wrong value with `invalid value
    /// 'text' for --KEY: …` ([`DisplayRow::read`]'s reason).
    pub fn set_from(&self, text: &str, s: &mut Settings) -> Result<(), String> {
        if let (Some(_), Ok(x)) = (self.range(), text.trim().parse::<f64>()) {
            self.check(x)?;
        }
        self.read(text, s)
            .map_err(|why| format!("invalid value '{text}' for --{}: {why}", self.key))
    }

    /// The row's range, where it is a number.
    pub fn range(&self) -> Option<std::ops::RangeInclusive<f64>> {
        match self.value {
            DisplayValue::Number { min, max, .. } => Some(min..=max),
            _ => None,
        }
    }
}

/// The display settings (views, models, exaggeration, trails, paths, crane,
/// speed, plots, the image's size and frame rate), each once.
pub const DISPLAY_ROWS: &[DisplayRow] = &[
    MODEL_ROW,
    VIEW_ROW,
    CRANE_ROW,
    ANNOTATE_ROW,
    EXAGGERATE_ROW,
    TRAILS_ROW,
    TRAIL_ROW,
    PATHS_ROW,
    SPEED_ROW,
    PLOTS_ROW,
    PAYLOAD_SIZE_ROW,
    WIDTH_ROW,
    HEIGHT_ROW,
    FPS_ROW,
];

/// The display setting `model`.
pub const MODEL_ROW: DisplayRow = DisplayRow {
    key: "model",
    aliases: &["models"],
    flag_in: &["render", "app"],
    in_links: true,
    label: "Models",
    value_name: "MODEL",
    help: "Which model moves the payload; both overlays the two (the linear one as a ring)",
    value: DisplayValue::Choice {
        names: || Models::ALL.iter().map(|m| m.name()).collect(),
        get: |s| s.models.name(),
        set: |s, v| Models::from_name(v).map(|m| s.models = m).is_some(),
    },
};

/// The display setting `view`.
pub const VIEW_ROW: DisplayRow = DisplayRow {
    key: "view",
    aliases: &[],
    flag_in: &["render", "app"],
    in_links: true,
    label: "View",
    value_name: "VIEW",
    help: "The camera",
    value: DisplayValue::Choice {
        names: || View::ALL.iter().map(|v| v.name()).collect(),
        get: |s| s.view.name(),
        set: |s, v| View::from_name(v).map(|x| s.view = x).is_some(),
    },
};

/// The display setting `crane`.
pub const CRANE_ROW: DisplayRow = DisplayRow {
    key: "crane",
    aliases: &[],
    flag_in: &["render", "app"],
    in_links: true,
    label: "Crane",
    value_name: "MODEL",
    help: "The crane model drawn (the scenario's unless given; auto: the lab crane below 5 m, \
           the tower crane above)",
    value: DisplayValue::Choice {
        names: || CraneModel::ALL.iter().map(|c| c.name()).collect(),
        get: |s| s.crane.name(),
        set: |s, v| CraneModel::from_name(v).map(|c| s.crane = c).is_some(),
    },
};

/// The display setting `annotate`.
pub const ANNOTATE_ROW: DisplayRow = DisplayRow {
    key: "annotate",
    aliases: &[],
    flag_in: &["render", "app"],
    in_links: true,
    label: "Fig. 1 on the view",
    value_name: "ON",
    help: "Draw the paper's Fig. 1 on the scene: R, l, φe, the cable angle α, the frames \
           x1 y1 z1 and x2 y2 z2, A_st and A_dyn",
    value: DisplayValue::Switch {
        get: |s| s.annotate,
        set: |s, b| s.annotate = b,
    },
};

/// The display setting `exaggerate`.
pub const EXAGGERATE_ROW: DisplayRow = DisplayRow {
    key: "exaggerate",
    aliases: &["sway"],
    flag_in: &["render", "app"],
    in_links: true,
    label: "Sway ×",
    value_name: "X",
    help: "Draw the sway (the payload's horizontal offset from below the boom tip) this many \
           times larger; drawing only (plots and readouts stay true), and said on the image",
    value: DisplayValue::Number {
        min: EXAGGERATION.min,
        max: EXAGGERATION.max,
        unit: "",
        whole: false,
        get: |s| f64::from(s.exaggeration),
        set: |s, x| s.exaggeration = x as f32,
    },
};

/// The display setting `trails`.
pub const TRAILS_ROW: DisplayRow = DisplayRow {
    key: "trails",
    aliases: &["traces"],
    flag_in: &["render", "app"],
    in_links: true,
    label: "Trails",
    value_name: "ON",
    help: "Draw the payload's paths up to the time shown (--trails alone: on)",
    value: DisplayValue::Switch {
        get: |s| s.trails,
        set: |s, b| s.trails = b,
    },
};

/// The display setting `trail`.
pub const TRAIL_ROW: DisplayRow = DisplayRow {
    key: "trail",
    aliases: &["trace"],
    flag_in: &["app"],
    in_links: true,
    label: "Trail length",
    value_name: "S",
    help: "How much of the payload's path to draw, s",
    value: DisplayValue::Number {
        min: *TRAIL_RANGE.start(),
        max: *TRAIL_RANGE.end(),
        unit: " s",
        whole: false,
        get: |s| s.trail_seconds,
        set: |s, x| s.trail_seconds = x,
    },
};

/// The display setting `paths`.
pub const PATHS_ROW: DisplayRow = DisplayRow {
    key: "paths",
    aliases: &[],
    flag_in: &["render", "app"],
    in_links: true,
    label: "Paths",
    value_name: "PATHS",
    help: "Which paths: absolute (over the ground, Fig. 5), relative (seen from the boom, \
           Fig. 3), both, or auto (the one that suits the view)",
    value: DisplayValue::Choice {
        names: || Paths::ALL.iter().map(|p| p.name()).collect(),
        get: |s| s.paths.name(),
        set: |s, v| Paths::from_name(v).map(|p| s.paths = p).is_some(),
    },
};

/// The display setting `speed`.
pub const SPEED_ROW: DisplayRow = DisplayRow {
    key: "speed",
    aliases: &[],
    flag_in: &["app"],
    in_links: true,
    label: "Speed",
    value_name: "X",
    help: "Playback speed, simulated seconds per second",
    value: DisplayValue::Number {
        min: *SPEED_RANGE.start(),
        max: *SPEED_RANGE.end(),
        unit: "×",
        whole: false,
        get: |s| s.speed,
        set: |s, x| s.speed = x,
    },
};

/// The display setting `plots`.
pub const PLOTS_ROW: DisplayRow = DisplayRow {
    key: "plots",
    aliases: &[],
    flag_in: &["app"],
    in_links: true,
    label: "Plots",
    value_name: "LIST",
    help: "Plots to open",
    value: DisplayValue::Plots,
};

/// The display setting `payload-size`.
pub const PAYLOAD_SIZE_ROW: DisplayRow = DisplayRow {
    key: "payload-size",
    aliases: &["payload_size"],
    flag_in: &["render", "app"],
    in_links: true,
    label: "Load size",
    value_name: "L,W,H",
    help: "The load's size on a tower crane (the scenario's payload_size unless given; auto: \
           the crane model's own container)",
    value: DisplayValue::Sides {
        limits: crate::choices::PAYLOAD_SIDE,
        get: |s| s.payload_size,
        set: |s, v| s.payload_size = v,
    },
};

/// An image side (`$side` 0: the width, 1: the height), px.
macro_rules! side_row {
    ($key:literal, $label:literal, $help:literal, $side:literal) => {
        DisplayRow {
            key: $key,
            aliases: &[],
            flag_in: &["render"],
            in_links: false,
            label: $label,
            value_name: "PX",
            help: $help,
            value: DisplayValue::Number {
                min: *PNG_SIDE_RANGE.start() as f64,
                max: *PNG_SIDE_RANGE.end() as f64,
                unit: " px",
                whole: true,
                get: |s| f64::from(s.png_size[$side]),
                set: |s, x| s.png_size[$side] = x.round() as u32,
            },
        }
    };
}

/// The display setting `width`.
pub const WIDTH_ROW: DisplayRow = side_row!("width", "Width", "Image width, px", 0);

/// The display setting `height`.
pub const HEIGHT_ROW: DisplayRow = side_row!("height", "Height", "Image height, px", 1);

/// The display setting `fps`.
pub const FPS_ROW: DisplayRow = DisplayRow {
    key: "fps",
    aliases: &[],
    flag_in: &["render"],
    in_links: false,
    label: "fps",
    value_name: "F",
    help: "Frames per simulated second of a sequence or an animation",
    value: DisplayValue::Number {
        min: MIN_FPS,
        max: MAX_FPS,
        unit: "",
        whole: false,
        get: |s| s.anim_fps,
        set: |s, x| s.anim_fps = x,
    },
};

/// The display settings of a scenario's `[display]` table, checked: each
/// row's key and its text, in the table's order. Files hold what links
/// hold; the error names the key and what it allows.
pub fn scenario_display(
    scenario: &crate::scenario::Scenario,
) -> Result<Vec<(&'static str, String)>, String> {
    let mut out = Vec::new();
    for (key, text) in &scenario.display {
        let Some(row) = display_row(key).filter(|r| r.in_links) else {
            let keys: Vec<&str> = DISPLAY_ROWS
                .iter()
                .filter(|r| r.in_links)
                .map(|r| r.key)
                .collect();
            return Err(format!(
                "unknown key '[display] {key}'; the keys are {}",
                keys.join(", ")
            ));
        };
        row.read(text, &mut Settings::default())
            .map_err(|why| format!("[display] {key} = {text}: {why}"))?;
        out.push((row.key, text.clone()));
    }
    out.sort_by_key(|(k, _)| DISPLAY_ROWS.iter().position(|r| r.key == *k));
    Ok(out)
}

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
/// The frame rates of `slewsway render`'s sequences, frames per simulated
/// second (a frame every 1000 s to a thousand a second, for slow motion).
pub const MIN_FPS: f64 = 1e-3;
pub const MAX_FPS: f64 = 1000.0;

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
    /// Shows what `scenario` shows beside its parameters: its task (or
    /// none), its load's size, its crane model and its `[display]`
    /// settings (the rest stays). Nothing changes if one is refused.
    pub fn show_scenario(&mut self, scenario: &crate::scenario::Scenario) -> Result<(), String> {
        let display = scenario_display(scenario)?;
        self.task = scenario.task;
        self.payload_size = scenario.payload_size;
        if let Some(crane) = scenario.crane {
            self.crane = crane;
        }
        for (key, text) in &display {
            if let Some(row) = display_row(key) {
                row.read(text, self)?;
            }
        }
        Ok(())
    }

    /// The display settings that differ from the defaults, as a scenario's
    /// `[display]` table holds them (those links carry; the crane model and
    /// the load's size are the file's top-level `crane` and `payload_size`).
    pub fn display_changes(&self) -> BTreeMap<String, String> {
        let d = Settings::default();
        DISPLAY_ROWS
            .iter()
            .filter(|r| {
                let top_level = [CRANE_ROW.key, PAYLOAD_SIZE_ROW.key].contains(&r.key);
                r.in_links && !top_level && r.text(self) != r.text(&d)
            })
            .map(|r| (r.key.to_string(), r.text(self)))
            .collect()
    }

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
    /// Display settings given one by one (`--view boom`): each row's key
    /// and its text, already checked (applied last, over the rest).
    pub display: Vec<(&'static str, String)>,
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
        for (key, text) in &self.display {
            if let Some(row) = display_row(key) {
                // Checked by the front end that gave it; a wrong one leaves the stored value.
                let _ = row.read(text, &mut stored);
            }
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
