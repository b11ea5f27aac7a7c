//! The display choices, each one type declared once: which camera ([`View`]),
//! which payload paths ([`Paths`]), which plots ([`Plot`], [`PlotToggles`]),
//! and the sway exaggeration's range ([`EXAGGERATION`]). The command line
//! (clap's `ValueEnum`), links, stored settings (serde), the sidebar and the
//! scene all read these declarations; none has a copy of its own.
//!
//! The models shown are [`crate::physics::Models`], the slewing motion's
//! kind is [`crate::physics::MotionKind`]: they are physics' own choices.
//!
//! A leaf of the core: it imports only [`crate::physics::params::Limits`].

use crate::physics::params::Limits;
use serde::{Deserialize, Serialize};

/// What the crane in the 3D view looks like (drawing only: the mechanics
/// are the scenario's).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize, clap::ValueEnum,
)]
#[serde(rename_all = "kebab-case")]
pub enum CraneModel {
    /// The lab crane below 5 m (boom radius and cable), the tower crane above.
    #[default]
    Auto,
    /// The paper's experimental crane (Section 7): a slewing beam on a post.
    Lab,
    /// A tower crane: lattice mast and jib, counter-jib with counterweight,
    /// slewing unit, cab, trolley, hook block, a container on the hook.
    Tower,
}

impl CraneModel {
    /// Every model, in the order of the sidebar's switch.
    pub const ALL: [CraneModel; 3] = [CraneModel::Auto, CraneModel::Lab, CraneModel::Tower];

    /// Lower-case name, as on the command line, in scenario files and links.
    pub fn name(self) -> &'static str {
        match self {
            CraneModel::Auto => "auto",
            CraneModel::Lab => "lab",
            CraneModel::Tower => "tower",
        }
    }

    /// The model from its name.
    pub fn from_name(name: &str) -> Option<Self> {
        CraneModel::ALL.into_iter().find(|m| m.name() == name)
    }

    /// What it draws, in a few words (the sidebar's tooltip).
    pub fn description(self) -> &'static str {
        match self {
            CraneModel::Auto => "the lab crane below 5 m, the tower crane above",
            CraneModel::Lab => "the paper's experimental crane: a slewing beam on a post",
            CraneModel::Tower => {
                "a tower crane: lattice mast and jib, counter-jib, cab, trolley, hook block, a container"
            }
        }
    }

    /// The model drawn for a crane of boom radius `radius` and cable
    /// `length` (m): [`CraneModel::Auto`] resolved.
    pub fn resolve(self, radius: f64, length: f64) -> CraneModel {
        match self {
            CraneModel::Auto if radius.max(length) >= 5.0 => CraneModel::Tower,
            CraneModel::Auto => CraneModel::Lab,
            m => m,
        }
    }
}

/// Where the camera is.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize, clap::ValueEnum,
)]
#[serde(rename_all = "kebab-case")]
pub enum View {
    /// Fixed to the ground, orbiting the slewing axis (frame O2 x2 y2 z2).
    #[default]
    Inertial,
    /// Riding on the boom (frame x1 y1 z1): the boom stands still, the world turns (Fig. 3).
    Boom,
    /// Orthographic, straight down on the x2 y2 plane (Figs 3 and 5).
    Top,
    /// Keeps the payload framed: an orbit about it, in the inertial frame.
    Follow,
    /// The operator's view from the cab, looking along the jib and down.
    Cab,
    /// The trolley camera, looking straight down the cable at the payload.
    Hook,
}

impl View {
    /// Every view, in the order of the switch (and the keys 1, 2, 3).
    pub const ALL: [View; 6] = [
        View::Inertial,
        View::Boom,
        View::Top,
        View::Follow,
        View::Cab,
        View::Hook,
    ];

    /// Lower-case name, as on the command line and in links.
    pub fn name(self) -> &'static str {
        match self {
            View::Inertial => "inertial",
            View::Boom => "boom",
            View::Top => "top",
            View::Follow => "follow",
            View::Cab => "cab",
            View::Hook => "hook",
        }
    }

    /// The switch's label.
    pub fn label(self) -> &'static str {
        match self {
            View::Inertial => "Inertial",
            View::Boom => "Boom",
            View::Top => "Top",
            View::Follow => "Follow",
            View::Cab => "Cab",
            View::Hook => "Hook",
        }
    }

    /// One line for a tooltip.
    pub fn description(self) -> &'static str {
        match self {
            View::Inertial => "Camera fixed to the ground (frame O2 x2 y2 z2): the boom slews, the swing line stays put",
            View::Boom => "Camera riding on the boom (frame x1 y1 z1): the boom stands still, the swing line turns at −ω",
            View::Top => "Straight down from above, to scale (orthographic)",
            View::Follow => "Keeps the payload framed: drag to orbit about it, wheel to zoom",
            View::Cab => "The operator's seat in the cab: along the jib and down; drag to look round, wheel to zoom",
            View::Hook => "The trolley camera: straight down the cable at the payload (as on real tower cranes); wheel to zoom",
        }
    }

    /// What the image says it shows.
    pub fn caption(self) -> &'static str {
        match self {
            View::Inertial => "inertial view",
            View::Boom => "boom view (turns with the boom)",
            View::Top => "top view: x2 right, y2 up",
            View::Follow => "follow view",
            View::Cab => "cab view",
            View::Hook => "hook view (from the trolley)",
        }
    }

    /// Position in [`View::ALL`].
    pub fn index(self) -> usize {
        View::ALL.iter().position(|&v| v == self).unwrap_or(0)
    }

    /// The view from its name.
    pub fn from_name(name: &str) -> Option<View> {
        View::ALL.into_iter().find(|v| v.name() == name)
    }
}

/// Which payload paths the 3D view draws.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize, clap::ValueEnum,
)]
#[serde(rename_all = "kebab-case")]
pub enum Paths {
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

impl Paths {
    /// Every choice, in the order of the menu.
    pub const ALL: [Paths; 4] = [Paths::Auto, Paths::Absolute, Paths::Relative, Paths::Both];

    /// Lower-case name, as on the command line and in links.
    pub fn name(self) -> &'static str {
        match self {
            Paths::Auto => "auto",
            Paths::Absolute => "absolute",
            Paths::Relative => "relative",
            Paths::Both => "both",
        }
    }

    /// The menu's label.
    pub fn label(self) -> &'static str {
        match self {
            Paths::Auto => "suited to the view",
            Paths::Absolute => "absolute (ground)",
            Paths::Relative => "relative (boom)",
            Paths::Both => "both",
        }
    }

    /// The choice from its name.
    pub fn from_name(name: &str) -> Option<Paths> {
        Paths::ALL.into_iter().find(|p| p.name() == name)
    }

    /// (absolute, relative) drawn in `view`.
    pub fn in_view(self, view: View) -> (bool, bool) {
        match self {
            Paths::Auto => (view != View::Boom, view == View::Boom),
            Paths::Absolute => (true, false),
            Paths::Relative => (false, true),
            Paths::Both => (true, true),
        }
    }
}

/// One plot of the plots panel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Plot {
    /// N/mg against t (Fig. 2).
    Tension,
    /// x1 and y1 against t.
    Sway,
    /// The relative path x1–y1 (Fig. 3).
    Relative,
    /// The absolute path x2–y2 (Fig. 5).
    Absolute,
    /// The amplitude–frequency characteristic x_max(ω).
    Amplitude,
    /// φ̇ and the drive torque against t (the boom as a machine, eq 8).
    Slew,
    /// The cable length l and the boom radius R against t (hoist, trolley).
    Lengths,
    /// The energy balance: E − E(0) and the work done, against t.
    Energy,
    /// The wind speed at the payload against t: the mean, the gust and
    /// the turbulence.
    Wind,
    /// Anti-sway: the rate command shaped and unshaped, the residual sway
    /// after the stop, and the shaper's sensitivity curve.
    AntiSway,
}

impl Plot {
    /// Every plot, in the order of the panel and the menus.
    pub const ALL: [Plot; 10] = [
        Plot::Tension,
        Plot::Sway,
        Plot::Relative,
        Plot::Absolute,
        Plot::Amplitude,
        Plot::Slew,
        Plot::Lengths,
        Plot::Energy,
        Plot::Wind,
        Plot::AntiSway,
    ];

    /// Lower-case name, as in `--plots` and `plots=`.
    pub fn name(self) -> &'static str {
        match self {
            Plot::Tension => "tension",
            Plot::Sway => "sway",
            Plot::Relative => "relative",
            Plot::Absolute => "absolute",
            Plot::Amplitude => "amplitude",
            Plot::Slew => "slew",
            Plot::Lengths => "lengths",
            Plot::Energy => "energy",
            Plot::Wind => "wind",
            Plot::AntiSway => "antisway",
        }
    }

    /// The menu's label.
    pub fn label(self) -> &'static str {
        match self {
            Plot::Tension => "N/mg against t (Fig. 2)",
            Plot::Sway => "x1, y1 against t",
            Plot::Relative => "Relative path x1–y1 (Fig. 3)",
            Plot::Absolute => "Absolute path x2–y2 (Fig. 5)",
            Plot::Amplitude => "Amplitude–frequency x_max(ω)",
            Plot::Slew => "Slew rate φ̇ and drive torque",
            Plot::Lengths => "Cable length l and radius R",
            Plot::Energy => "Energy balance",
            Plot::Wind => "Wind speed V(t)",
            Plot::AntiSway => "Anti-sway: command, residual, sensitivity",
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
    /// φ̇ and the drive torque.
    pub slew: bool,
    /// l and R.
    pub lengths: bool,
    /// The energy balance.
    pub energy: bool,
    /// The wind speed at the payload.
    pub wind: bool,
    /// Anti-sway (input shaping).
    pub anti_sway: bool,
}

impl Default for PlotToggles {
    fn default() -> Self {
        PlotToggles {
            tension: true,
            relative_path: true,
            ..PlotToggles::NONE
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
        slew: true,
        lengths: true,
        energy: true,
        wind: true,
        anti_sway: true,
    };

    /// No plot open.
    pub const NONE: PlotToggles = PlotToggles {
        tension: false,
        sway: false,
        relative_path: false,
        absolute_path: false,
        amplitude: false,
        slew: false,
        lengths: false,
        energy: false,
        wind: false,
        anti_sway: false,
    };

    /// The switch of `plot`.
    pub fn get_mut(&mut self, plot: Plot) -> &mut bool {
        match plot {
            Plot::Tension => &mut self.tension,
            Plot::Sway => &mut self.sway,
            Plot::Relative => &mut self.relative_path,
            Plot::Absolute => &mut self.absolute_path,
            Plot::Amplitude => &mut self.amplitude,
            Plot::Slew => &mut self.slew,
            Plot::Lengths => &mut self.lengths,
            Plot::Energy => &mut self.energy,
            Plot::Wind => &mut self.wind,
            Plot::AntiSway => &mut self.anti_sway,
        }
    }

    /// Whether `plot` is open.
    pub fn is_open(&self, plot: Plot) -> bool {
        let mut copy = *self;
        *copy.get_mut(plot)
    }

    /// True when at least one plot is open.
    pub fn any(&self) -> bool {
        Plot::ALL.iter().any(|&p| self.is_open(p))
    }

    /// Parses a comma-separated list of plot names, or `all`, or `none`
    /// (the command line's `--plots` and a link's `plots=`); the error names
    /// the unknown plot and the known ones.
    pub fn parse_list(text: &str) -> Result<PlotToggles, String> {
        let mut t = PlotToggles::NONE;
        for name in text.split(',').map(str::trim).filter(|n| !n.is_empty()) {
            let name = name.to_ascii_lowercase();
            match name.as_str() {
                "all" => t = PlotToggles::ALL,
                "none" => {}
                _ => match Plot::ALL.into_iter().find(|p| p.name() == name) {
                    Some(p) => *t.get_mut(p) = true,
                    None => {
                        let names: Vec<&str> = Plot::ALL.iter().map(|p| p.name()).collect();
                        return Err(format!(
                            "unknown plot '{name}'; the plots are {} (or all, none)",
                            names.join(", ")
                        ));
                    }
                },
            }
        }
        Ok(t)
    }

    /// The list [`PlotToggles::parse_list`] reads back (`none` when none is open).
    pub fn list(&self) -> String {
        let names: Vec<&str> = Plot::ALL
            .iter()
            .filter(|&&p| self.is_open(p))
            .map(|p| p.name())
            .collect();
        if names.is_empty() {
            "none".to_string()
        } else {
            names.join(",")
        }
    }
}

/// Each side of the load drawn on a tower crane (a scenario's
/// `payload_size = [length, width, height]`), m.
pub const PAYLOAD_SIDE: Limits = Limits {
    name: "payload size",
    symbol: "",
    unit: "m",
    min: 0.01,
    max: 50.0,
};

/// Sway exaggeration X in the 3D view and in rendered images (drawing only):
/// the payload's horizontal offset from below the tip is drawn X times larger.
pub const EXAGGERATION: Limits = Limits {
    name: "sway exaggeration",
    symbol: "×",
    unit: "",
    min: 1.0,
    max: 1000.0,
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plot_lists_round_trip() {
        for t in [PlotToggles::ALL, PlotToggles::NONE, PlotToggles::default()] {
            assert_eq!(PlotToggles::parse_list(&t.list()), Ok(t));
        }
        assert_eq!(PlotToggles::parse_list("all"), Ok(PlotToggles::ALL));
        assert_eq!(
            PlotToggles::parse_list(" Tension , sway").map(|t| t.sway),
            Ok(true)
        );
        let e = PlotToggles::parse_list("tension,pie").unwrap_err();
        assert!(e.contains("unknown plot 'pie'"), "{e}");
    }

    #[test]
    fn names_read_back() {
        for v in View::ALL {
            assert_eq!(View::from_name(v.name()), Some(v));
            assert_eq!(View::ALL[v.index()], v);
        }
        for p in Paths::ALL {
            assert_eq!(Paths::from_name(p.name()), Some(p));
        }
    }
}
