//! From the simulation to the renderer's plain scene: the only module that
//! knows both the physics ([`Params`], [`Sample`]) and the renderer's
//! description types. Data flows one way: parameters → simulation → this
//! module → [`render::Scene`] → pixels.
//!
//! Frames are the paper's (PHYSICS.md): the inertial frame O2 x2 y2 z2 is the
//! world (m, z up, O2 on the slewing axis at the height of the boom tip B);
//! the boom frame x1 y1 z1 turns with the boom (y1 outward along it, x1 the
//! trailing side, origin A_st a distance l below B). Every boom-to-world map
//! goes through [`world_from_boom`] (eq 22).
//!
//! A [`PayloadTrack`] records one model's motion as two append-only trails:
//! the absolute path (inertial frame, from `Sample::payload_in_world`) and the
//! relative path (boom frame, from `Sample::payload_in_boom`, drawn with the
//! boom's *current* rotation, so the curve turns with the boom). Several
//! tracks can share a scene (the linear and the nonlinear model overlaid).
//!
//! **Sway exaggeration** X (drawing only): the payload's horizontal offset
//! from the point straight below the tip (A_st) is drawn X times larger, for
//! the payload, its cable and both paths; the frame then says "SWAY ×X".

use crate::physics::frames::{boom_tip_in_world, world_from_boom};
use crate::physics::{ModelKind, Params, Sample, SlewProfile};
use crate::render::{
    self, Camera, Color, Corner, Cylinder, Ground, Label, LabelPlace, LineStyle, Orbit, Polyline,
    Projection, Shadow, Sphere, Trail, TrailKey, TrailPoint,
};
use glam::{DVec3, Mat4, Vec3};
use std::sync::atomic::{AtomicU64, Ordering};

/// Which camera.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum View {
    /// An orbit camera fixed to the earth, around the slewing axis.
    Inertial,
    /// A camera that turns with the boom: the swing as in the paper's Fig. 3.
    Boom,
    /// Orthographic, straight down on the x2 y2 plane (Figs 3 and 5).
    Top,
}

impl View {
    /// Lower-case name, as on the command line.
    pub fn name(self) -> &'static str {
        match self {
            View::Inertial => "inertial",
            View::Boom => "boom",
            View::Top => "top",
        }
    }
}

/// A camera placed in one of the views; the app keeps one and lets the user move it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CameraRig {
    /// An orbit in the inertial frame (angles and target in x2 y2 z2, m).
    Inertial(Orbit),
    /// An orbit in the boom frame (angles and target in x1 y1 z1, m): it turns with the boom.
    Boom(Orbit),
    /// Orthographic from above, x2 to the right and y2 up.
    Top {
        /// The point of the x2 y2 plane at the image centre, m.
        center: [f32; 2],
        /// Half the image height, m.
        half_height: f32,
    },
}

impl CameraRig {
    pub fn view(&self) -> View {
        match self {
            CameraRig::Inertial(_) => View::Inertial,
            CameraRig::Boom(_) => View::Boom,
            CameraRig::Top { .. } => View::Top,
        }
    }
}

/// Vertical field of view of the perspective views, rad.
pub const FOV_Y: f32 = 0.7;

/// Colours of one model's payload and paths.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackStyle {
    pub payload: Color,
    pub absolute: Color,
    pub relative: Color,
}

impl TrackStyle {
    /// The default colours for a model: warm for the exact model, violet/green for the linear one.
    pub fn for_model(kind: ModelKind) -> Self {
        match kind {
            ModelKind::Nonlinear => TrackStyle {
                payload: Color::srgb(0xe4, 0x57, 0x2e),
                absolute: Color::srgb(0xe4, 0x57, 0x2e),
                relative: Color::srgb(0x12, 0x8f, 0xc8),
            },
            ModelKind::Linear => TrackStyle {
                payload: Color::srgb(0x8e, 0x44, 0xc9),
                absolute: Color::srgb(0x8e, 0x44, 0xc9),
                relative: Color::srgb(0x2e, 0x9e, 0x4f),
            },
        }
    }
}

/// An axis-aligned box (m), empty until a point is added.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    pub min: DVec3,
    pub max: DVec3,
}

impl Default for Bounds {
    fn default() -> Self {
        Bounds {
            min: DVec3::splat(f64::INFINITY),
            max: DVec3::splat(f64::NEG_INFINITY),
        }
    }
}

impl Bounds {
    pub fn is_empty(&self) -> bool {
        self.min.x > self.max.x
    }

    pub fn add(&mut self, p: DVec3) {
        self.min = self.min.min(p);
        self.max = self.max.max(p);
    }

    /// The 8 corners (none when empty).
    pub fn corners(&self) -> Vec<DVec3> {
        if self.is_empty() {
            return Vec::new();
        }
        (0..8)
            .map(|i| {
                DVec3::new(
                    if i & 1 == 0 { self.min.x } else { self.max.x },
                    if i & 2 == 0 { self.min.y } else { self.max.y },
                    if i & 4 == 0 { self.min.z } else { self.max.z },
                )
            })
            .collect()
    }

    /// The box of `a + s·b` for a in `self`, b in `other` (a bound, not always tight).
    fn plus_scaled(&self, other: &Bounds, s: f64) -> Bounds {
        if self.is_empty() || other.is_empty() {
            return Bounds::default();
        }
        let (lo, hi) = (other.min * s, other.max * s);
        Bounds {
            min: self.min + lo.min(hi),
            max: self.max + lo.max(hi),
        }
    }
}

/// A new generation number, unique in this process (see [`render::Trail`]).
fn next_generation() -> u64 {
    static NEXT: AtomicU64 = AtomicU64::new(1);
    NEXT.fetch_add(1, Ordering::Relaxed)
}

/// One model's recorded motion, kept as the renderer's trail points so that
/// each new sample costs one conversion and the GPU buffers only append.
#[derive(Debug, Clone)]
pub struct PayloadTrack {
    /// Shown in the legend, e.g. "nonlinear (exact)".
    pub label: String,
    pub style: TrackStyle,
    id: u32,
    generation: u64,
    radius: f64,
    length: f64,
    latest: Option<Sample>,
    /// Absolute path: anchor = the point below the tip at the payload's height (world),
    /// offset = the payload's horizontal sway from it (world axes).
    absolute: Vec<TrailPoint>,
    /// Relative path, in boom coordinates: anchor (0, 0, z1), offset (x1, y1, 0).
    relative: Vec<TrailPoint>,
    absolute_anchor: Bounds,
    absolute_offset: Bounds,
    relative_anchor: Bounds,
    relative_offset: Bounds,
}

impl PayloadTrack {
    /// An empty track for the crane of `params`; `id` tells tracks of one
    /// scene apart (it keys their GPU buffers).
    pub fn new(id: u32, label: impl Into<String>, style: TrackStyle, params: &Params) -> Self {
        PayloadTrack {
            label: label.into(),
            style,
            id,
            generation: next_generation(),
            radius: params.radius,
            length: params.length,
            latest: None,
            absolute: Vec::new(),
            relative: Vec::new(),
            absolute_anchor: Bounds::default(),
            absolute_offset: Bounds::default(),
            relative_anchor: Bounds::default(),
            relative_offset: Bounds::default(),
        }
    }

    /// A track with the default label and colours of `kind`.
    pub fn for_model(id: u32, kind: ModelKind, params: &Params) -> Self {
        let label = match kind {
            ModelKind::Nonlinear => "nonlinear (exact)",
            ModelKind::Linear => "linear (paper)",
        };
        Self::new(id, label, TrackStyle::for_model(kind), params)
    }

    /// Appends a sample (samples must come in time order). A sample with any
    /// non-finite number is dropped and `false` returned: nothing NaN is drawn.
    pub fn push(&mut self, s: &Sample) -> bool {
        if !s.is_finite() {
            return false;
        }
        let b = s.payload_in_boom;
        let rel_anchor = DVec3::new(0.0, 0.0, b.z);
        let rel_offset = DVec3::new(b.x, b.y, 0.0);
        let abs_anchor = world_from_boom(s.slew_angle, self.radius, self.length, rel_anchor);
        let abs_offset = s.payload_in_world - abs_anchor;
        if !(abs_anchor.is_finite() && abs_offset.is_finite()) {
            return false;
        }
        let point = |a: DVec3, o: DVec3| TrailPoint {
            anchor: a.as_vec3().to_array(),
            offset: o.as_vec3().to_array(),
        };
        self.absolute.push(point(abs_anchor, abs_offset));
        self.relative.push(point(rel_anchor, rel_offset));
        self.absolute_anchor.add(abs_anchor);
        self.absolute_offset.add(abs_offset);
        self.relative_anchor.add(rel_anchor);
        self.relative_offset.add(rel_offset);
        self.latest = Some(*s);
        true
    }

    /// Forgets the recorded motion (a reset: the GPU buffers are rebuilt).
    pub fn clear(&mut self) {
        self.generation = next_generation();
        self.latest = None;
        self.absolute.clear();
        self.relative.clear();
        self.absolute_anchor = Bounds::default();
        self.absolute_offset = Bounds::default();
        self.relative_anchor = Bounds::default();
        self.relative_offset = Bounds::default();
    }

    /// The last sample pushed.
    pub fn latest(&self) -> Option<&Sample> {
        self.latest.as_ref()
    }

    /// Number of samples recorded.
    pub fn len(&self) -> usize {
        self.absolute.len()
    }

    pub fn is_empty(&self) -> bool {
        self.absolute.is_empty()
    }

    /// World box of the absolute path as drawn with exaggeration `x`.
    fn absolute_bounds(&self, x: f64) -> Bounds {
        self.absolute_anchor.plus_scaled(&self.absolute_offset, x)
    }

    /// Boom-frame box of the relative path as drawn with exaggeration `x`.
    fn relative_bounds(&self, x: f64) -> Bounds {
        self.relative_anchor.plus_scaled(&self.relative_offset, x)
    }
}

/// What to draw and how.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneOptions {
    pub rig: CameraRig,
    /// Image size, px (for the aspect ratio and the sizes kept visible).
    pub size: [u32; 2],
    /// Draw the absolute paths.
    pub absolute_paths: bool,
    /// Draw the relative paths.
    pub relative_paths: bool,
    /// Sway exaggeration X ≥ 1 (drawing only).
    pub exaggeration: f64,
    /// Time, angle, view, legend and scale labels on the image.
    pub labels: bool,
}

/// The crane's drawn sizes for boom radius R and cable length l (m): one place
/// for every physical size in the picture. Sizes that would be too small to see
/// are raised to a few pixels by [`build_scene`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CraneDimensions {
    /// R, m.
    pub radius: f64,
    /// l, m.
    pub length: f64,
    /// Height z2 of the ground, m (below the hanging payload at z2 = −l).
    pub ground_z: f64,
    pub mast_radius: f64,
    pub boom_radius: f64,
    pub payload_radius: f64,
    /// Length of the drawn inertial axes, m.
    pub axis_length: f64,
    /// Grid spacing, m (a 1–2–5 step).
    pub grid_spacing: f64,
}

impl CraneDimensions {
    pub fn new(params: &Params) -> Self {
        let (r, l) = (params.radius, params.length);
        let span = r.max(l);
        let mast_radius = (0.018 * span).min(0.12 * r);
        CraneDimensions {
            radius: r,
            length: l,
            ground_z: -(1.3 * l + 0.15 * r),
            mast_radius,
            // Thin next to a short cable too, where the boom view comes close.
            boom_radius: (0.65 * mast_radius).min(0.03 * l),
            payload_radius: 0.03 * l,
            axis_length: 0.3 * span,
            grid_spacing: nice_step(0.12 * span),
        }
    }
}

/// The 1, 2 or 5 × 10ⁿ nearest `x` from below (x > 0).
pub fn nice_step(x: f64) -> f64 {
    let p = 10f64.powf(x.log10().floor());
    let m = x / p;
    let k = if m >= 5.0 {
        5.0
    } else if m >= 2.0 {
        2.0
    } else {
        1.0
    };
    k * p
}

/// The affine map of eq 22 as a matrix (f32), built by calling
/// [`world_from_boom`] on the origin and the unit vectors (eq 22 is affine).
pub fn world_from_boom_matrix(slew_angle: f64, radius: f64, length: f64) -> Mat4 {
    let o = world_from_boom(slew_angle, radius, length, DVec3::ZERO);
    let col = |e: DVec3| (world_from_boom(slew_angle, radius, length, e) - o).as_vec3();
    Mat4::from_cols(
        col(DVec3::X).extend(0.0),
        col(DVec3::Y).extend(0.0),
        col(DVec3::Z).extend(0.0),
        o.as_vec3().extend(1.0),
    )
}

/// The payload as drawn: its boom-frame offset from A_st scaled by `x`
/// horizontally, mapped to the world with eq 22.
fn drawn_payload(s: &Sample, radius: f64, length: f64, x: f64) -> DVec3 {
    let b = s.payload_in_boom;
    world_from_boom(
        s.slew_angle,
        radius,
        length,
        DVec3::new(x * b.x, x * b.y, b.z),
    )
}

fn valid_exaggeration(x: f64) -> f64 {
    if x.is_finite() && x > 0.0 {
        x
    } else {
        1.0
    }
}

/// Everything a default camera must keep in the picture, in the world (and,
/// for the boom view, in the boom frame).
fn content_points(params: &Params, tracks: &[PayloadTrack], x: f64) -> (Vec<DVec3>, Vec<DVec3>) {
    let d = CraneDimensions::new(params);
    let (r, l) = (d.radius, d.length);
    let mut world = Vec::new();
    // The tip B, A_st below it, and the outer part of the boom.
    let mut boom = vec![
        DVec3::new(0.0, 0.0, l),
        DVec3::ZERO,
        DVec3::new(0.0, -r.min(0.3 * l), l),
    ];
    for t in tracks {
        world.extend(t.absolute_bounds(x).corners());
        boom.extend(t.relative_bounds(x).corners());
        if let Some(s) = t.latest() {
            world.push(drawn_payload(s, r, l, x));
            let b = s.payload_in_boom;
            boom.push(DVec3::new(x * b.x, x * b.y, b.z));
        }
    }
    (world, boom)
}

/// The default camera of `view` for this crane and what has been recorded:
/// the whole crane and every path in the picture (inertial), the payload,
/// its cable and relative path (boom), or O2, the boom and the absolute path (top).
pub fn default_rig(
    view: View,
    params: &Params,
    t: f64,
    tracks: &[PayloadTrack],
    size: [u32; 2],
    exaggeration: f64,
) -> CameraRig {
    let x = valid_exaggeration(exaggeration);
    let d = CraneDimensions::new(params);
    let aspect = size[0].max(1) as f32 / size[1].max(1) as f32;
    let slew = SlewProfile::new(params).state(t).angle;
    let (world, boom) = content_points(params, tracks, x);
    let f = |v: &[DVec3]| v.iter().map(|p| p.as_vec3()).collect::<Vec<Vec3>>();
    match view {
        View::Inertial => {
            // The tip's circle, the payload hanging below it at any angle, the mast's foot.
            let (r, l) = (d.radius as f32, d.length as f32);
            let mut pts = f(&world);
            pts.push(Vec3::new(0.0, 0.0, d.ground_z as f32));
            // The end of the drawn z2 axis above the mast, with its label.
            pts.push(Vec3::new(0.0, 0.0, 1.2 * d.axis_length as f32));
            for i in 0..32 {
                let a = std::f32::consts::TAU * i as f32 / 32.0;
                let (s, c) = a.sin_cos();
                pts.push(Vec3::new(r * c, r * s, 0.0));
                pts.push(Vec3::new(r * c, r * s, -1.05 * l));
            }
            let target = Vec3::new(0.0, 0.0, 0.5 * d.ground_z as f32);
            let mut orbit = Orbit {
                target,
                yaw: -1.05,
                pitch: 0.45,
                distance: 1.0,
            };
            orbit.distance = render::camera::fit_distance(
                &pts,
                target,
                orbit.direction_to_eye(),
                FOV_Y,
                aspect,
                0.08,
            );
            CameraRig::Inertial(orbit)
        }
        View::Boom => {
            let pts = f(&boom);
            // From outside the tip's circle, a little behind the boom and above: the cable
            // hangs in the middle, the boom comes in from the side, and the relative path
            // (the paper's Fig. 3) lies around the payload.
            let mut orbit = Orbit {
                target: Vec3::ZERO,
                yaw: 0.45,
                pitch: 0.75,
                distance: 1.0,
            };
            (orbit.target, orbit.distance) =
                render::camera::fit_centered(&pts, orbit.direction_to_eye(), FOV_Y, aspect, 0.12);
            CameraRig::Boom(orbit)
        }
        View::Top => {
            let mut b = Bounds::default();
            b.add(DVec3::ZERO);
            b.add(boom_tip_in_world(slew, d.radius));
            for p in &world {
                b.add(*p);
            }
            for t in tracks {
                // The relative path at the boom's current rotation.
                let m = world_from_boom_matrix(slew, d.radius, d.length).as_dmat4();
                for c in t.relative_bounds(x).corners() {
                    b.add(m.transform_point3(c));
                }
            }
            let center = 0.5 * (b.min + b.max);
            // Room for the payload's ball around the path.
            let half = 0.5 * (b.max - b.min) + DVec3::splat(1.5 * d.payload_radius);
            // Keep 12 % of the image free at the top and bottom (for the labels), and never
            // zoom in past a tenth of the crane.
            let half_height = (half.y as f32 / 0.76).max(half.x as f32 / aspect / 0.9);
            let floor = 0.1 * d.radius.max(d.length) as f32;
            CameraRig::Top {
                center: [center.x as f32, center.y as f32],
                half_height: half_height.max(floor),
            }
        }
    }
}

/// A camera (with near and far planes) for a rig at slew angle φ_e.
fn camera_for(rig: &CameraRig, d: &CraneDimensions, slew_angle: f64, scene_radius: f32) -> Camera {
    let (r, l) = (d.radius, d.length);
    let perspective = |eye: Vec3, target: Vec3| {
        let dist = (eye - target).length().max(1e-6);
        Camera {
            eye,
            target,
            up: Vec3::Z,
            projection: Projection::Perspective {
                fov_y: FOV_Y,
                near: (0.01 * dist).max(1e-5),
                far: dist + 3.0 * scene_radius,
            },
        }
    };
    match *rig {
        CameraRig::Inertial(o) => perspective(o.eye(), o.target),
        CameraRig::Boom(o) => {
            let w = |p: Vec3| world_from_boom(slew_angle, r, l, p.as_dvec3()).as_vec3();
            perspective(w(o.eye()), w(o.target))
        }
        CameraRig::Top {
            center,
            half_height,
        } => {
            let top = (0.5 * d.radius.max(d.length)) as f32 + half_height;
            let eye = Vec3::new(center[0], center[1], top);
            Camera {
                eye,
                target: Vec3::new(center[0], center[1], d.ground_z as f32),
                up: Vec3::Y,
                projection: Projection::Orthographic {
                    half_height,
                    near: 0.0,
                    far: top - d.ground_z as f32 + 0.1 * scene_radius,
                },
            }
        }
    }
}

/// Scene colours.
struct Palette {
    background: Color,
    ground: Color,
    grid: Color,
    mast: Color,
    boom: Color,
    pivot: Color,
    cable: Color,
    tip_circle: Color,
    text: Color,
    panel: Color,
    warning: Color,
    axes: [Color; 3],
}

fn palette() -> Palette {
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
        axes: [
            Color::srgb(0xd0, 0x2b, 0x2b),
            Color::srgb(0x2b, 0x9a, 0x3e),
            Color::srgb(0x24, 0x5f, 0xd0),
        ],
    }
}

/// "10", "2.5": an exaggeration factor as written on the image.
fn factor_text(x: f64) -> String {
    if (x - x.round()).abs() < 1e-9 {
        format!("{:.0}", x)
    } else {
        let s = format!("{x:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

/// "0.1 m", "20 m", "5 mm": a grid spacing.
fn length_text(m: f64) -> String {
    if m < 0.01 {
        format!("{} mm", factor_text(m * 1000.0))
    } else if m < 1.0 {
        format!("{} cm", factor_text(m * 100.0))
    } else {
        format!("{} m", factor_text(m))
    }
}

/// The scene at time `t` (s): the crane of `params` with its boom at φ_e(t),
/// each track's latest payload, and the recorded paths. Non-finite numbers
/// never reach the scene (tracks drop such samples).
pub fn build_scene<'a>(
    params: &Params,
    t: f64,
    tracks: &'a [PayloadTrack],
    options: &SceneOptions,
) -> render::Scene<'a> {
    let d = CraneDimensions::new(params);
    let pal = palette();
    let (r, l) = (d.radius, d.length);
    let x = valid_exaggeration(options.exaggeration);
    let xf = x as f32;
    let slew = SlewProfile::new(params).state(t).angle;
    let size = [options.size[0].max(1), options.size[1].max(1)];
    let span = r.max(l) as f32;
    let ground_z = d.ground_z as f32;
    let ground_half = 2.0 * (r + 0.5 * l) as f32;
    let scene_radius = ground_half * 1.5 + span;
    let camera = camera_for(&options.rig, &d, slew, scene_radius);
    // Line widths and minimum sizes follow the image size (2 px cable at 720 p).
    let ui = (size[1] as f32 / 720.0).clamp(0.75, 3.0);

    let tip = boom_tip_in_world(slew, r).as_vec3();
    let px_at = |p: Vec3| camera.metres_per_pixel(size[1], p);
    let at_least = |metres: f64, p: Vec3, pixels: f32| (metres as f32).max(pixels * ui * px_at(p));
    // A line width at 720 p, scaled, and never under 2 px (thinner lines break up without MSAA).
    let px = |width: f32| (width * ui).max(2.0);

    let mut scene = render::Scene::empty(camera, pal.background);

    // Mast (the slewing axis) from the ground to the boom, and the boom O2 → B.
    let mast_r = at_least(d.mast_radius, Vec3::new(0.0, 0.0, 0.5 * ground_z), 3.0);
    let boom_r = at_least(d.boom_radius, tip, 2.0).min(mast_r);
    scene.cylinders.push(Cylinder {
        start: Vec3::new(0.0, 0.0, ground_z),
        end: Vec3::new(0.0, 0.0, boom_r * 1.5),
        radius: mast_r,
        color: pal.mast,
    });
    let root = Vec3::new(0.0, 0.0, 0.0);
    scene.cylinders.push(Cylinder {
        start: root - (tip - root).normalize_or(Vec3::X) * mast_r,
        end: tip,
        radius: boom_r,
        color: pal.boom,
    });
    scene.spheres.push(Sphere {
        center: tip,
        radius: boom_r * 1.25,
        color: pal.pivot,
    });

    // The boom tip's circle, radius R at z2 = 0.
    let n = 256;
    scene.polylines.push(Polyline {
        points: (0..=n)
            .map(|i| {
                let a = std::f32::consts::TAU * i as f32 / n as f32;
                Vec3::new(r as f32 * a.cos(), r as f32 * a.sin(), 0.0)
            })
            .collect(),
        style: LineStyle::solid(pal.tip_circle, px(1.5)),
    });

    // Inertial axes at the foot of the mast: x2 red, y2 green, z2 blue.
    let foot = Vec3::new(0.0, 0.0, ground_z + 0.002 * span);
    let len = d.axis_length as f32;
    for (i, dir) in [Vec3::X, Vec3::Y, Vec3::Z].into_iter().enumerate() {
        let start = if i == 2 {
            Vec3::new(0.0, 0.0, boom_r * 1.5)
        } else {
            foot
        };
        let end = start + dir * len;
        scene.polylines.push(Polyline {
            points: vec![start, end],
            style: LineStyle::solid(pal.axes[i], px(2.5)),
        });
        if options.labels {
            scene.labels.push(Label {
                text: ["x2", "y2", "z2"][i].into(),
                place: LabelPlace::World(end),
                color: pal.axes[i],
                background: None,
                swatch: None,
            });
        }
    }

    // Payloads, cables, paths.
    let world_from_boom_now = world_from_boom_matrix(slew, r, l);
    let mut shadows = Vec::new();
    for track in tracks {
        let key = u64::from(track.id) * 2;
        if options.absolute_paths && track.len() >= 2 {
            scene.trails.push(Trail {
                key: TrailKey(key),
                generation: track.generation,
                points: &track.absolute,
                world_from_local: Mat4::IDENTITY,
                displacement_scale: xf,
                style: LineStyle {
                    color: track.style.absolute,
                    width_px: px(2.5),
                    fade_to: 0.35,
                },
            });
        }
        if options.relative_paths && track.len() >= 2 {
            scene.trails.push(Trail {
                key: TrailKey(key + 1),
                generation: track.generation,
                points: &track.relative,
                world_from_local: world_from_boom_now,
                displacement_scale: xf,
                style: LineStyle {
                    color: track.style.relative,
                    width_px: px(2.5),
                    fade_to: 0.35,
                },
            });
        }
        let Some(s) = track.latest() else { continue };
        let p = drawn_payload(s, r, l, x).as_vec3();
        if !p.is_finite() {
            continue;
        }
        let radius = at_least(d.payload_radius, p, 5.0);
        // The cable from the tip to the ball's surface.
        let cable_from = boom_tip_in_world(s.slew_angle, r).as_vec3();
        let along = p - cable_from;
        let cable_to = cable_from + along * (1.0 - radius / along.length().max(radius));
        scene.polylines.push(Polyline {
            points: vec![cable_from, cable_to],
            style: LineStyle::solid(pal.cable, px(2.0)),
        });
        scene.spheres.push(Sphere {
            center: p,
            radius,
            color: track.style.payload,
        });
        shadows.push(Shadow {
            center: [p.x, p.y],
            radius: 2.5 * radius,
            darkness: 0.45,
        });
    }

    let ground_center = match options.rig {
        CameraRig::Top { center, .. } => Vec3::new(center[0], center[1], ground_z),
        _ => Vec3::new(0.0, 0.0, ground_z),
    };
    scene.ground = Some(Ground {
        center: ground_center,
        half_extent: match options.rig {
            CameraRig::Top { half_height, .. } => {
                ground_half.max(4.0 * half_height * size[0] as f32 / size[1] as f32)
            }
            _ => ground_half,
        },
        grid_spacing: Some(d.grid_spacing as f32),
        color: pal.ground,
        line_color: pal.grid,
        shadows,
    });

    if options.labels {
        let panel = |text: String, corner| Label {
            text,
            place: LabelPlace::Corner(corner),
            color: pal.text,
            background: Some(pal.panel),
            swatch: None,
        };
        let view = match options.rig.view() {
            View::Inertial => "inertial view",
            View::Boom => "boom view (turns with the boom)",
            View::Top => "top view: x2 right, y2 up",
        };
        scene.labels.push(panel(
            format!("t = {t:.2} s   φ = {:.1}°\n{view}", slew.to_degrees()),
            Corner::TopLeft,
        ));
        if (x - 1.0).abs() > 1e-12 {
            scene.labels.push(Label {
                text: format!("SWAY ×{}", factor_text(x)),
                place: LabelPlace::Corner(Corner::TopRight),
                color: pal.text,
                background: Some(pal.warning),
                swatch: None,
            });
        }
        for track in tracks {
            let entry = |text: String, c: Color| Label {
                text,
                place: LabelPlace::Corner(Corner::BottomLeft),
                color: pal.text,
                background: Some(pal.panel),
                swatch: Some(c),
            };
            if options.absolute_paths {
                scene.labels.push(entry(
                    format!("{}: payload, absolute path", track.label),
                    track.style.absolute,
                ));
            } else {
                scene.labels.push(entry(
                    format!("{}: payload", track.label),
                    track.style.payload,
                ));
            }
            if options.relative_paths {
                scene.labels.push(entry(
                    format!("{}: relative path (boom frame)", track.label),
                    track.style.relative,
                ));
            }
        }
        scene.labels.push(panel(
            format!("grid {}", length_text(d.grid_spacing)),
            Corner::BottomRight,
        ));
    }
    scene
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matrix_form_of_eq22_agrees_with_the_function() {
        for &(phi, r, l) in &[(0.0, 0.5, 0.8), (2.0, 20.0, 0.05), (-1.0, 0.01, 100.0)] {
            let m = world_from_boom_matrix(phi, r, l);
            for p in [
                DVec3::ZERO,
                DVec3::new(0.1, -0.2, 0.03),
                DVec3::new(3.0, 1.0, -2.0),
            ] {
                let a = m.transform_point3(p.as_vec3());
                let b = world_from_boom(phi, r, l, p).as_vec3();
                assert!(
                    (a - b).length() <= 1e-5 * (1.0 + r as f32 + l as f32),
                    "{a} {b}"
                );
            }
        }
    }

    /// Every view of every crane in the valid range shows the tip, the payload
    /// and (inertial, top) the slewing axis inside the image.
    #[test]
    fn any_valid_crane_is_framed() {
        use crate::sim::{self, TimeGrid};
        let size = [480, 270];
        for &r in &[0.01, 0.05, 0.492, 20.0, 100.0] {
            for &l in &[0.01, 0.05, 0.825, 20.0, 100.0] {
                let params = Params {
                    radius: r,
                    length: l,
                    ..Params::paper()
                };
                let t = 3.0;
                let grid = TimeGrid::new(t, 0.05).unwrap();
                let samples = sim::run(ModelKind::Nonlinear, &params, &grid).unwrap();
                let mut track = PayloadTrack::for_model(0, ModelKind::Nonlinear, &params);
                for s in &samples {
                    assert!(track.push(s));
                }
                let tracks = [track];
                for view in [View::Inertial, View::Boom, View::Top] {
                    for x in [1.0, 10.0] {
                        let rig = default_rig(view, &params, t, &tracks, size, x);
                        let options = SceneOptions {
                            rig,
                            size,
                            absolute_paths: true,
                            relative_paths: true,
                            exaggeration: x,
                            labels: true,
                        };
                        let scene = build_scene(&params, t, &tracks, &options);
                        let slew = SlewProfile::new(&params).state(t).angle;
                        let mut must_show = vec![
                            ("tip", boom_tip_in_world(slew, r).as_vec3()),
                            (
                                "payload",
                                drawn_payload(&samples[samples.len() - 1], r, l, x).as_vec3(),
                            ),
                        ];
                        if view != View::Boom {
                            must_show.push(("axis", Vec3::ZERO));
                        }
                        for (what, p) in must_show {
                            let px = scene.camera.pixel_from_world(size, p);
                            let inside = px.is_some_and(|[u, v]| {
                                (0.0..=size[0] as f32).contains(&u)
                                    && (0.0..=size[1] as f32).contains(&v)
                            });
                            assert!(inside, "R = {r}, l = {l}, {view:?}, ×{x}: {what} at {px:?}");
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn non_finite_samples_are_dropped() {
        let params = Params::paper();
        let mut track = PayloadTrack::for_model(0, ModelKind::Nonlinear, &params);
        let mut s = crate::physics::NonlinearModel::new(&params)
            .unwrap()
            .sample();
        assert!(track.push(&s));
        s.payload_in_boom.x = f64::NAN;
        assert!(!track.push(&s));
        s.payload_in_boom.x = 0.0;
        s.payload_in_world.y = f64::INFINITY;
        assert!(!track.push(&s));
        assert_eq!(track.len(), 1);
        assert!(track.latest().is_some_and(|l| l.is_finite()));
    }

    #[test]
    fn exaggeration_is_said_on_the_image() {
        let params = Params::paper();
        let tracks: [PayloadTrack; 0] = [];
        let label = |x: f64| {
            let options = SceneOptions {
                rig: default_rig(View::Top, &params, 0.0, &tracks, [480, 270], x),
                size: [480, 270],
                absolute_paths: true,
                relative_paths: true,
                exaggeration: x,
                labels: true,
            };
            build_scene(&params, 0.0, &tracks, &options)
                .labels
                .iter()
                .any(|l| l.text.starts_with("SWAY ×"))
        };
        assert!(!label(1.0));
        assert!(label(10.0));
        assert!(label(2.5));
    }

    #[test]
    fn nice_steps() {
        assert_eq!(nice_step(0.099), 0.05);
        assert_eq!(nice_step(0.1), 0.1);
        assert_eq!(nice_step(0.3), 0.2);
        assert_eq!(nice_step(7.0), 5.0);
        assert_eq!(length_text(0.1), "10 cm");
        assert_eq!(length_text(0.005), "5 mm");
        assert_eq!(length_text(2.0), "2 m");
        assert_eq!(factor_text(2.5), "2.5");
    }
}
