//! How the scene looks: the models' trail styles (from the one
//! [`crate::palette`]) and the crane's colours.

use crate::palette;
use crate::physics::{ModelKind, Models};
use crate::render::Color;

/// How one model's payload and paths are drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrailStyle {
    pub payload: Color,
    pub absolute: Color,
    pub relative: Color,
    /// Draw the payload as a horizontal ring around its position instead of
    /// a ball, and its paths wider: the linear model when both are shown, so
    /// that the exact payload stays visible inside it and any gap between
    /// the two shows as the ring moving off the ball.
    pub ring: bool,
    /// Factor on the paths' width.
    pub path_width: f32,
}

impl TrailStyle {
    /// The style of `kind` when `models` are shown.
    pub fn for_model(kind: ModelKind, models: Models) -> Self {
        let [r, g, b] = palette::model(kind);
        let c = Color::srgb(r, g, b);
        let ([sr, sg, sb], amount) = palette::RELATIVE_SHADE;
        let ring = kind == ModelKind::Linear && models == Models::Both;
        TrailStyle {
            payload: c,
            absolute: c,
            relative: c.mix(Color::srgb(sr, sg, sb), amount),
            ring,
            path_width: if ring { 2.2 } else { 1.0 },
        }
    }
}

impl TrailStyle {
    /// The unshaped run's ghost: a pale grey payload and paths, under the
    /// models' colours.
    pub fn ghost() -> Self {
        Self::plain(palette::GHOST)
    }

    /// A pinned run's named ghost, in the colour of its `slot`.
    pub fn pinned(slot: usize) -> Self {
        Self::plain(palette::pinned(slot))
    }

    /// Payload and paths all in one colour, a ball, paths of the usual width.
    fn plain([r, g, b]: palette::Rgb) -> Self {
        let c = Color::srgb(r, g, b);
        TrailStyle {
            payload: c,
            absolute: c,
            relative: c,
            ring: false,
            path_width: 1.0,
        }
    }
}

/// The crane's and the image's colours.
pub(super) struct Palette {
    pub(super) background: Color,
    pub(super) ground: Color,
    pub(super) grid: Color,
    pub(super) mast: Color,
    pub(super) boom: Color,
    pub(super) pivot: Color,
    pub(super) cable: Color,
    pub(super) tip_circle: Color,
    pub(super) text: Color,
    pub(super) panel: Color,
    pub(super) warning: Color,
    /// The windsock and the wind arrow.
    pub(super) wind: Color,
    pub(super) axes: [Color; 3],
}

pub(super) fn palette() -> Palette {
    Palette {
        background: Color::srgb(0xe6, 0xeb, 0xf0),
        ground: Color::srgb(0xd2, 0xd8, 0xde),
        grid: Color::srgb(0x98, 0xa3, 0xae),
        mast: Color::srgb(0x6b, 0x75, 0x82),
        boom: Color::srgb(0xf2, 0xb1, 0x1b),
        pivot: Color::srgb(0x3a, 0x42, 0x4c),
        cable: Color::srgb(0x25, 0x29, 0x30),
        tip_circle: Color::srgb(0x6c, 0x80, 0x96),
        text: Color::srgb(0x1b, 0x21, 0x28),
        panel: Color::srgb(0xff, 0xff, 0xff).with_alpha(0.78),
        warning: Color::srgb(0xff, 0xc8, 0x3d),
        wind: Color::srgb(0xe8, 0x6a, 0x1c),
        axes: [
            Color::srgb(0xd0, 0x2b, 0x2b),
            Color::srgb(0x2b, 0x9a, 0x3e),
            Color::srgb(0x24, 0x5f, 0xd0),
        ],
    }
}

/// "0.1 m", "20 m", "5 mm": a grid spacing.
pub(super) fn length_text(m: f64) -> String {
    use crate::format::sig;
    if m < 0.01 {
        format!("{} mm", sig(m * 1000.0, 4))
    } else if m < 1.0 {
        format!("{} cm", sig(m * 100.0, 4))
    } else {
        format!("{} m", sig(m, 4))
    }
}
