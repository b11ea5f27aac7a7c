//! The plain description of one frame: what to draw, in world coordinates
//! (metres, z up), with no GPU objects and no physics in it. A caller builds a
//! fresh [`Scene`] every frame and hands it to [`Renderer::render`].
//!
//! Everything but the trails is re-uploaded each frame (it is small). Trails
//! are borrowed and live in GPU buffers that grow by appending: see [`Trail`].
//!
//! [`Renderer::render`]: super::Renderer::render

use super::camera::Camera;
use glam::{Mat4, Vec3};

/// A colour in linear RGB with straight alpha, each 0–1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Color {
    pub r: f32,
    pub g: f32,
    pub b: f32,
    pub a: f32,
}

impl Color {
    /// An opaque colour from 8-bit sRGB components (as a designer writes `#e4572e`).
    pub fn srgb(r: u8, g: u8, b: u8) -> Self {
        Color {
            r: linear_from_srgb(r),
            g: linear_from_srgb(g),
            b: linear_from_srgb(b),
            a: 1.0,
        }
    }

    /// The same colour with alpha `a` (0–1).
    pub fn with_alpha(self, a: f32) -> Self {
        Color { a, ..self }
    }

    /// Linear interpolation toward `other` (t = 0: self, t = 1: other).
    pub fn mix(self, other: Color, t: f32) -> Self {
        let m = |a: f32, b: f32| a + (b - a) * t;
        Color {
            r: m(self.r, other.r),
            g: m(self.g, other.g),
            b: m(self.b, other.b),
            a: m(self.a, other.a),
        }
    }

    /// `[r, g, b, a]`, linear.
    pub fn to_array(self) -> [f32; 4] {
        [self.r, self.g, self.b, self.a]
    }

    /// The 8-bit sRGB encoding of the colour channels, as the renderer writes them.
    pub fn to_srgb8(self) -> [u8; 3] {
        [self.r, self.g, self.b].map(|c| (srgb_from_linear(c) * 255.0).round() as u8)
    }
}

/// sRGB transfer function, decoding: an 8-bit sRGB value to linear 0–1.
pub fn linear_from_srgb(c: u8) -> f32 {
    let c = f32::from(c) / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// sRGB transfer function, encoding: linear 0–1 to sRGB 0–1 (the same as the shaders').
pub fn srgb_from_linear(c: f32) -> f32 {
    let c = c.clamp(0.0, 1.0);
    if c <= 0.003_130_8 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// Hemisphere ambient light plus one directional light.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lighting {
    /// Direction from the scene toward the light (world, need not be unit).
    pub toward_light: Vec3,
    /// Strength of the directional light (multiplies the albedo).
    pub intensity: f32,
    /// Ambient light from above.
    pub sky: Color,
    /// Ambient light from below (the ground's bounce).
    pub ground_bounce: Color,
}

impl Default for Lighting {
    fn default() -> Self {
        Lighting {
            toward_light: Vec3::new(0.45, -0.35, 0.82),
            intensity: 0.75,
            sky: Color::srgb(0xb4, 0xbc, 0xc6),
            ground_bounce: Color::srgb(0x6e, 0x6a, 0x66),
        }
    }
}

/// A horizontal disc of ground with a grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Ground {
    /// Centre of the disc, world (m); its z is the ground's height.
    pub center: Vec3,
    /// Radius of the disc, m (it fades into the background toward the edge).
    pub half_extent: f32,
    /// Grid spacing, m (every 5th line is drawn stronger); `None`: no grid.
    pub grid_spacing: Option<f32>,
    /// Ground colour.
    pub color: Color,
    /// Grid line colour.
    pub line_color: Color,
    /// Soft round shadows on the ground (at most [`Ground::MAX_SHADOWS`] are drawn).
    pub shadows: Vec<Shadow>,
}

impl Ground {
    /// The most shadows the ground shader takes.
    pub const MAX_SHADOWS: usize = 4;
}

/// A soft round shadow on the ground.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shadow {
    /// Centre, world x and y (m).
    pub center: [f32; 2],
    /// Radius, m.
    pub radius: f32,
    /// Darkness at the centre, 0–1.
    pub darkness: f32,
}

/// A lit sphere.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sphere {
    /// Centre, world (m).
    pub center: Vec3,
    /// Radius, m.
    pub radius: f32,
    pub color: Color,
}

/// A lit, capped cylinder between two points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cylinder {
    /// Centre of one end, world (m).
    pub start: Vec3,
    /// Centre of the other end, world (m).
    pub end: Vec3,
    /// Radius, m.
    pub radius: f32,
    pub color: Color,
}

/// A lit box: a centre and three perpendicular half-extent vectors (its
/// local x, y and z, m; their lengths are the half sizes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cuboid {
    /// Centre, world (m).
    pub center: Vec3,
    /// Half-extents along the box's own axes, world (m); perpendicular.
    pub half_axes: [Vec3; 3],
    pub color: Color,
}

/// How a line looks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineStyle {
    /// Colour (of the newest end, when the line fades).
    pub color: Color,
    /// Width on screen, px.
    pub width_px: f32,
    /// Brightness kept at the oldest end, 0–1: the line fades toward the
    /// background from its last point back to its first. 1: no fade.
    pub fade_to: f32,
}

impl LineStyle {
    /// A solid line of `width_px` pixels.
    pub fn solid(color: Color, width_px: f32) -> Self {
        LineStyle {
            color,
            width_px,
            fade_to: 1.0,
        }
    }
}

/// A small polyline, re-uploaded every frame (axes, the tip circle, the cable).
#[derive(Debug, Clone, PartialEq)]
pub struct Polyline {
    /// The points, world (m), joined in order.
    pub points: Vec<Vec3>,
    pub style: LineStyle,
}

/// One point of a [`Trail`], in the trail's local frame (m):
/// drawn at `anchor + displacement_scale · offset`.
///
/// Splitting a point in two is what lets the sway exaggeration change without
/// touching the buffer: the anchor is where the point would be with no sway,
/// the offset is the sway. Both must be finite.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default, bytemuck::Pod, bytemuck::Zeroable)]
pub struct TrailPoint {
    pub anchor: [f32; 3],
    pub offset: [f32; 3],
}

/// A trail's points, shared between the recorder and the scenes that draw them.
pub type TrailPoints = std::sync::Arc<Vec<TrailPoint>>;

/// Which GPU buffer a trail lives in, across frames.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct TrailKey(pub u64);

/// A long, growing line whose points stay on the GPU between frames.
///
/// The contract that makes appending possible: as long as `key` and
/// `generation` stay the same, `points` only grows at its end, and the points
/// already given never change. Start a new generation to change or shorten
/// it (a reset). The renderer then uploads only the points it has not seen;
/// it also re-checks the last point it uploaded and rebuilds the buffer if that
/// one changed, so a broken promise costs time, not a wrong picture.
#[derive(Debug, Clone, PartialEq)]
pub struct Trail {
    pub key: TrailKey,
    pub generation: u64,
    /// All the points so far, oldest first, in the trail's local frame
    /// (shared with whoever records them: a scene owns its data, so that it
    /// can be handed to a paint callback, without copying the points).
    pub points: TrailPoints,
    /// Maps the trail's local frame to the world (e.g. the boom's current
    /// rotation for a path recorded in the boom frame).
    pub world_from_local: Mat4,
    /// Factor on every point's offset (the sway exaggeration).
    pub displacement_scale: f32,
    pub style: LineStyle,
}

/// Where a label goes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LabelPlace {
    /// Stacked in a corner of the image, in the order given.
    Corner(Corner),
    /// Next to a world point (m); hidden when the point is behind the camera.
    World(Vec3),
}

/// A corner of the image.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Corner {
    TopLeft,
    TopRight,
    BottomLeft,
    BottomRight,
}

/// A line of text drawn on top of the image with the built-in bitmap font
/// (printable ASCII plus `×`, `°`, `φ`, `ω`, `—`, `–`).
#[derive(Debug, Clone, PartialEq)]
pub struct Label {
    pub text: String,
    pub place: LabelPlace,
    pub color: Color,
    /// A panel behind the text.
    pub background: Option<Color>,
    /// A short coloured bar before the text (a legend entry).
    pub swatch: Option<Color>,
}

/// Everything one frame shows.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    pub camera: Camera,
    pub background: Color,
    pub lighting: Lighting,
    pub ground: Option<Ground>,
    pub spheres: Vec<Sphere>,
    pub cylinders: Vec<Cylinder>,
    pub cuboids: Vec<Cuboid>,
    /// Cylinders that only cast a shadow (what the scene draws as lines:
    /// the cables), not drawn themselves.
    pub shadow_casters: Vec<Cylinder>,
    pub polylines: Vec<Polyline>,
    pub trails: Vec<Trail>,
    pub labels: Vec<Label>,
    /// Text size: pixels per font pixel (the font is 5 × 7); `None`: from the image height.
    pub text_scale: Option<u32>,
}

impl Scene {
    /// Nothing but the background (what the clear-only benchmark draws).
    pub fn empty(camera: Camera, background: Color) -> Self {
        Scene {
            camera,
            background,
            lighting: Lighting::default(),
            ground: None,
            spheres: Vec::new(),
            cylinders: Vec::new(),
            cuboids: Vec::new(),
            shadow_casters: Vec::new(),
            polylines: Vec::new(),
            trails: Vec::new(),
            labels: Vec::new(),
            text_scale: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_round_trips_every_byte() {
        for c in 0..=255u8 {
            let back = (srgb_from_linear(linear_from_srgb(c)) * 255.0).round() as u8;
            assert_eq!(back, c);
        }
    }
}
