//! The models' colours, one palette for the window, its plots and every
//! rendered image, so that the exact model looks the same in a PNG of
//! `slewsway render` and in the app: the exact model blue, the linear one
//! orange. sRGB bytes; the scene and the UI convert them to their own colour
//! types.
//!
//! A leaf of the core: it imports only [`crate::physics::ModelKind`].

use crate::physics::ModelKind;

/// An sRGB colour, 8 bits a channel.
pub type Rgb = [u8; 3];

/// The exact model (eqs 12–13): its payload, its paths, its plot lines.
pub const EXACT: Rgb = [0x3d, 0x8b, 0xe0];
/// The linear model (eqs 18–23).
pub const LINEAR: Rgb = [0xf2, 0x8e, 0x2b];
/// The unshaped run's ghost, beside the shaped payload (a pale grey).
pub const GHOST: Rgb = [0xa4, 0xab, 0xb4];
/// The pinned runs' ghosts and plot lines, by slot (a purple, a green, a
/// crimson and a brown: apart from the models' blue and orange and the
/// ghost's grey).
pub const PINNED: [Rgb; 4] = [
    [0x8e, 0x4f, 0xc2],
    [0x2f, 0x9e, 0x55],
    [0xc8, 0x2f, 0x5a],
    [0x8a, 0x6a, 0x3a],
];
/// The task mode's target zone: outside it, inside it, the task done.
pub const ZONE: [Rgb; 3] = [[0x7d, 0x8c, 0x7f], [0x2e, 0xa0, 0x4a], [0x13, 0x7a, 0x2f]];
/// What a relative path's colour is mixed with (and how much), so that it
/// tells itself apart from the absolute path of the same model.
pub const RELATIVE_SHADE: (Rgb, f32) = ([0x20, 0x20, 0x20], 0.35);

/// The colour of `kind`.
pub fn model(kind: ModelKind) -> Rgb {
    match kind {
        ModelKind::Linear => LINEAR,
        ModelKind::Exact => EXACT,
    }
}

/// The colour of the pinned run in `slot` (slots beyond the palette wrap).
pub fn pinned(slot: usize) -> Rgb {
    PINNED[slot % PINNED.len()]
}
