//! The egui side of the app: the sidebar, the time bar, the plots and the 3D
//! viewport widget. Functions that take a `&mut egui::Ui` end in `_ui`; they
//! read plain data and return what the user asked for, and the app
//! (`crate::app`) acts on it.

pub mod field;
pub mod plots;
pub mod sidebar;
pub mod timebar;
pub mod viewport;

use egui::Color32;

/// The linear model's colour (orange), in the plots, the legend and the 3D view.
pub const LINEAR_RGB: [u8; 3] = [0xf2, 0x8e, 0x2b];
/// The exact model's colour (blue).
pub const NONLINEAR_RGB: [u8; 3] = [0x3d, 0x8b, 0xe0];

/// [`LINEAR_RGB`] for egui.
pub const LINEAR_COLOR: Color32 = Color32::from_rgb(LINEAR_RGB[0], LINEAR_RGB[1], LINEAR_RGB[2]);
/// [`NONLINEAR_RGB`] for egui.
pub const NONLINEAR_COLOR: Color32 =
    Color32::from_rgb(NONLINEAR_RGB[0], NONLINEAR_RGB[1], NONLINEAR_RGB[2]);
