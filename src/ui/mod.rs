//! The egui side of the app: the sidebar, the time bar, the plots, the 3D
//! viewport widget and its GPU bridge. Functions that take a `&mut egui::Ui`
//! end in `_ui`; they read plain data of the core and return what the user
//! asked for, and the app (`crate::app`) acts on it. Nothing here imports
//! `app` or a front end.

pub mod field;
pub mod gpu_bridge;
pub mod plots;
pub mod sidebar;
pub mod timebar;
pub mod viewport;

use crate::palette::{self, Rgb};
use crate::physics::ModelKind;
use egui::Color32;

/// A palette colour for egui.
pub const fn color(rgb: Rgb) -> Color32 {
    Color32::from_rgb(rgb[0], rgb[1], rgb[2])
}

/// The linear model's colour (the palette's), in the plots and the legends.
pub const LINEAR_COLOR: Color32 = color(palette::LINEAR);
/// The exact model's colour.
pub const EXACT_COLOR: Color32 = color(palette::EXACT);

/// The colour of `kind`.
pub fn model_color(kind: ModelKind) -> Color32 {
    color(palette::model(kind))
}

/// The colour of the pinned run in `slot` (its ghost's, its lines').
pub fn pinned_color(slot: usize) -> Color32 {
    color(palette::pinned(slot))
}
