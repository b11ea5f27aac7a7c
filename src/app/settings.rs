//! What the app remembers between runs (eframe storage), as plain data.
//!
//! Stored as one JSON string under [`STORAGE_KEY`]. A stored state that does
//! not parse, or whose parameters are out of range, is replaced by the
//! defaults and the user is told why; the app never fails to start over it.

use crate::physics::Params;
use serde::{Deserialize, Serialize};

/// Key of the settings in eframe's storage.
pub const STORAGE_KEY: &str = "slewsway.settings";

/// Which models are shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum ModelChoice {
    /// The paper's analytic solution only.
    Linear,
    /// The exact model only.
    Nonlinear,
    /// Both overlaid: two payloads, two traces.
    #[default]
    Both,
}

impl ModelChoice {
    /// Shows the linear model.
    pub fn linear(self) -> bool {
        self != ModelChoice::Nonlinear
    }
    /// Shows the exact model.
    pub fn nonlinear(self) -> bool {
        self != ModelChoice::Linear
    }
}

/// Where the camera is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum ViewKind {
    /// Fixed to the ground, orbiting the crane.
    #[default]
    Inertial,
    /// Riding on the boom: the boom stands still, the world turns.
    Boom,
    /// Straight down from above, orthographic.
    Top,
}

impl ViewKind {
    /// All views, in the order of the switch.
    pub const ALL: [ViewKind; 3] = [ViewKind::Inertial, ViewKind::Boom, ViewKind::Top];

    /// The switch's label.
    pub fn label(self) -> &'static str {
        match self {
            ViewKind::Inertial => "Inertial",
            ViewKind::Boom => "Boom",
            ViewKind::Top => "Top",
        }
    }

    /// One line for the tooltip.
    pub fn description(self) -> &'static str {
        match self {
            ViewKind::Inertial => "Camera fixed to the ground (frame O2 x2 y2 z2): the boom slews, the swing line stays put",
            ViewKind::Boom => "Camera riding on the boom (frame x1 y1 z1): the boom stands still, the swing line turns at −ω",
            ViewKind::Top => "Straight down from above, to scale (orthographic)",
        }
    }
}

/// Which payload paths the 3D view draws.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum PathChoice {
    /// The one that suits the view: relative in the boom view, absolute otherwise.
    #[default]
    Auto,
    /// The path over the ground (inertial frame, Fig. 5).
    Absolute,
    /// The path seen from the boom (boom frame, Fig. 3), turning with it.
    Relative,
    /// Both.
    Both,
}

impl PathChoice {
    /// All choices, in the order of the menu.
    pub const ALL: [PathChoice; 4] = [
        PathChoice::Auto,
        PathChoice::Absolute,
        PathChoice::Relative,
        PathChoice::Both,
    ];

    /// The menu's label.
    pub fn label(self) -> &'static str {
        match self {
            PathChoice::Auto => "suited to the view",
            PathChoice::Absolute => "absolute (ground)",
            PathChoice::Relative => "relative (boom)",
            PathChoice::Both => "both",
        }
    }

    /// (absolute, relative) drawn in `view`.
    pub fn in_view(self, view: ViewKind) -> (bool, bool) {
        match self {
            PathChoice::Auto => (view != ViewKind::Boom, view == ViewKind::Boom),
            PathChoice::Absolute => (true, false),
            PathChoice::Relative => (false, true),
            PathChoice::Both => (true, true),
        }
    }
}

/// Which plots are open.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default)]
pub struct PlotToggles {
    /// N/mg against t (Fig. 2).
    pub tension: bool,
    /// x1 and y1 against t.
    pub sway: bool,
    /// The relative path x1–y1 (Fig. 3).
    pub relative_path: bool,
    /// The absolute path x2–y2 (Fig. 5).
    pub absolute_path: bool,
    /// The amplitude–frequency characteristic x_max(ω).
    pub amplitude: bool,
}

impl Default for PlotToggles {
    fn default() -> Self {
        PlotToggles {
            tension: true,
            sway: false,
            relative_path: true,
            absolute_path: false,
            amplitude: false,
        }
    }
}

impl PlotToggles {
    /// Every plot open.
    pub const ALL: PlotToggles = PlotToggles {
        tension: true,
        sway: true,
        relative_path: true,
        absolute_path: true,
        amplitude: true,
    };

    /// True when at least one plot is open.
    pub fn any(&self) -> bool {
        self.tension || self.sway || self.relative_path || self.absolute_path || self.amplitude
    }
}

/// How the slewing rate is typed in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum RateInput {
    /// The period T = 2π/ω, s (as the paper gives it).
    #[default]
    Period,
    /// ω, rad/s.
    Omega,
}

/// Everything persisted.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Settings {
    /// The crane and its motion.
    pub params: Params,
    /// The preset the parameters came from, if untouched since.
    pub preset: Option<String>,
    pub models: ModelChoice,
    pub view: ViewKind,
    pub rate_input: RateInput,
    /// Factor on the sway in the 3D view (1 = to scale).
    pub exaggeration: f32,
    /// Draw the payload paths.
    pub traces: bool,
    /// Which paths.
    pub paths: PathChoice,
    /// How much of the path to draw, s.
    pub trace_seconds: f64,
    /// Playback speed, simulated seconds per wall second.
    pub speed: f64,
    pub plots: PlotToggles,
    /// File names in the export section.
    pub csv_path: String,
    pub png_path: String,
    pub png_size: [u32; 2],
    pub scenario_path: String,
}

/// Sway exaggeration range.
pub const EXAGGERATION_RANGE: std::ops::RangeInclusive<f32> = 1.0..=50.0;
/// Trace length range, s.
pub const TRACE_RANGE: std::ops::RangeInclusive<f64> = 1.0..=MAX_TRACE_SECONDS;
/// The longest trace, s.
pub const MAX_TRACE_SECONDS: f64 = 600.0;
/// Playback speed range.
pub const SPEED_RANGE: std::ops::RangeInclusive<f64> = 0.1..=10.0;
/// PNG export side range, px.
pub const PNG_SIDE_RANGE: std::ops::RangeInclusive<u32> = 16..=8192;

impl Default for Settings {
    fn default() -> Self {
        Settings {
            params: Params::paper(),
            preset: Some("paper".to_string()),
            models: ModelChoice::Both,
            view: ViewKind::Inertial,
            rate_input: RateInput::Period,
            exaggeration: 5.0,
            traces: true,
            paths: PathChoice::Auto,
            trace_seconds: 30.0,
            speed: 1.0,
            plots: PlotToggles::default(),
            csv_path: "slewsway-run.csv".to_string(),
            png_path: "slewsway-view.png".to_string(),
            png_size: [1920, 1080],
            scenario_path: "scenario.toml".to_string(),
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
        let clamp_f32 = |v: f32, r: &std::ops::RangeInclusive<f32>| {
            if v.is_finite() {
                v.clamp(*r.start(), *r.end())
            } else {
                *r.start()
            }
        };
        let clamp_f64 = |v: f64, r: &std::ops::RangeInclusive<f64>| {
            if v.is_finite() {
                v.clamp(*r.start(), *r.end())
            } else {
                1.0_f64.clamp(*r.start(), *r.end())
            }
        };
        self.exaggeration = clamp_f32(self.exaggeration, &EXAGGERATION_RANGE);
        self.trace_seconds = clamp_f64(self.trace_seconds, &TRACE_RANGE);
        self.speed = clamp_f64(self.speed, &SPEED_RANGE);
        for side in &mut self.png_size {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip() {
        let mut s = Settings {
            view: ViewKind::Top,
            speed: 2.5,
            ..Settings::default()
        };
        s.plots.amplitude = true;
        let (back, msg) = Settings::from_stored(Some(&s.to_stored()));
        assert_eq!(back, s);
        assert!(msg.is_none());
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
