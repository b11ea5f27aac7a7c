//! The scene's cameras: a [`CameraRig`] per view (what the app keeps and the
//! user moves), the default framing of each view, and the camera a rig
//! makes at a given slew angle.

use super::trail::{Bounds, PayloadTrail};
use super::{drawn_payload, valid_exaggeration, world_from_boom_matrix, CraneDimensions};
use crate::choices::View;
use crate::physics::frames::{boom_tip_in_world, world_from_boom};
use crate::physics::{Params, SlewProfile};
use crate::render::{self, Camera, Orbit, Projection};
use glam::{DVec3, Vec3};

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
    /// An orbit about the payload (its target an offset from the payload,
    /// angles in the inertial frame): the payload stays framed.
    Follow(Orbit),
    /// From the cab (it turns with the jib): the line of sight's angle from
    /// the jib (`yaw`, rad, counterclockwise) and below the horizontal
    /// (`pitch`, rad), and the field of view (rad).
    Cab { yaw: f32, pitch: f32, fov: f32 },
    /// From the trolley, straight down; the field of view (rad).
    Hook { fov: f32 },
}

impl CameraRig {
    pub fn view(&self) -> View {
        match self {
            CameraRig::Inertial(_) => View::Inertial,
            CameraRig::Boom(_) => View::Boom,
            CameraRig::Top { .. } => View::Top,
            CameraRig::Follow(_) => View::Follow,
            CameraRig::Cab { .. } => View::Cab,
            CameraRig::Hook { .. } => View::Hook,
        }
    }
}

/// Vertical field of view of the perspective views, rad.
pub const FOV_Y: f32 = 0.7;

/// Everything a default camera must keep in the picture, in the world (and,
/// for the boom view, in the boom frame).
fn content_points(params: &Params, trails: &[PayloadTrail], x: f64) -> (Vec<DVec3>, Vec<DVec3>) {
    let d = CraneDimensions::new(params);
    let (r, l) = (d.radius, d.length);
    let mut world = Vec::new();
    // The tip B, A_st below it, and the outer part of the boom.
    let mut boom = vec![
        DVec3::new(0.0, 0.0, l),
        DVec3::ZERO,
        DVec3::new(0.0, -r.min(0.3 * l), l),
    ];
    for t in trails {
        world.extend(t.absolute_bounds(x).corners());
        boom.extend(t.relative_bounds(x).corners());
        if let Some(s) = t.latest() {
            world.push(drawn_payload(s, x));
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
    trails: &[PayloadTrail],
    size: [u32; 2],
    exaggeration: f64,
) -> CameraRig {
    let x = valid_exaggeration(exaggeration);
    let d = CraneDimensions::new(params);
    let aspect = size[0].max(1) as f32 / size[1].max(1) as f32;
    let (world, boom) = content_points(params, trails, x);
    match view {
        View::Inertial => CameraRig::Inertial(inertial_orbit(&d, &world, aspect)),
        View::Boom => CameraRig::Boom(boom_orbit(&boom, aspect)),
        View::Top => {
            let latest = trails.iter().rev().find_map(PayloadTrail::latest);
            let planned = || SlewProfile::designed(params).state(t).value;
            let slew = latest.map_or_else(planned, |s| s.slew_angle);
            top_rig(&d, slew, &world, trails, x, aspect)
        }
        View::Follow => CameraRig::Follow(Orbit {
            target: Vec3::ZERO,
            yaw: -1.05,
            pitch: 0.3,
            // The payload, its swing and some cable in the picture.
            distance: (0.9 * d.length + 4.0 * d.payload_radius) as f32 / aspect.min(1.0),
        }),
        View::Cab => {
            // Down toward the hook at rest: R out, l below.
            let pitch = (d.length / d.radius.max(1e-6)).atan() as f32;
            CameraRig::Cab {
                yaw: 0.0,
                pitch: 0.75 * pitch,
                fov: 1.1,
            }
        }
        View::Hook => CameraRig::Hook {
            // About ±0.3 l at the payload's depth across the smaller side.
            fov: 2.0 * (0.3 / aspect.min(1.0)).atan(),
        },
    }
}

fn as_f32(v: &[DVec3]) -> Vec<Vec3> {
    v.iter().map(|p| p.as_vec3()).collect()
}

/// The orbit that shows the tip's circle, the payload hanging below it at
/// any angle, the mast's foot and the recorded paths (`world`).
fn inertial_orbit(d: &CraneDimensions, world: &[DVec3], aspect: f32) -> Orbit {
    let (r, l) = (d.radius as f32, d.length as f32);
    let mut pts = as_f32(world);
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
    orbit.distance =
        render::camera::fit_distance(&pts, target, orbit.direction_to_eye(), FOV_Y, aspect, 0.08);
    orbit
}

/// From outside the tip's circle, a little behind the boom and above: the
/// cable hangs in the middle, the boom comes in from the side, and the
/// relative path (the paper's Fig. 3; `boom`, in the boom frame) lies around
/// the payload.
fn boom_orbit(boom: &[DVec3], aspect: f32) -> Orbit {
    let mut orbit = Orbit {
        target: Vec3::ZERO,
        yaw: 0.45,
        pitch: 0.75,
        distance: 1.0,
    };
    (orbit.target, orbit.distance) =
        render::camera::fit_centered(&as_f32(boom), orbit.direction_to_eye(), FOV_Y, aspect, 0.12);
    orbit
}

/// From above: O2, the boom at `slew` and the paths, absolute and relative
/// (at the boom's current rotation).
fn top_rig(
    d: &CraneDimensions,
    slew: f64,
    world: &[DVec3],
    trails: &[PayloadTrail],
    x: f64,
    aspect: f32,
) -> CameraRig {
    let mut b = Bounds::default();
    b.add(DVec3::ZERO);
    b.add(boom_tip_in_world(slew, d.radius));
    // The whole circle the tip sweeps (and the payload hanging under it):
    // the boom may slew anywhere after the camera is fitted.
    let reach = d.radius + 0.1 * d.length;
    for i in 0..16 {
        let a = std::f64::consts::TAU * f64::from(i) / 16.0;
        b.add(DVec3::new(reach * a.cos(), reach * a.sin(), 0.0));
    }
    for p in world {
        b.add(*p);
    }
    let m = world_from_boom_matrix(slew, d.radius, d.length).as_dmat4();
    for t in trails {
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

/// A camera (with near and far planes) for a rig at slew angle φ_e, with
/// the trolley at `radius_now` (m) and the payload drawn at `payload`.
pub(super) fn camera_for(
    rig: &CameraRig,
    d: &CraneDimensions,
    (slew_angle, radius_now): (f64, f64),
    payload: Vec3,
    scene_radius: f32,
) -> Camera {
    let (r, l) = (d.radius, d.length);
    let looking = |eye: Vec3, target: Vec3, up: Vec3, fov_y: f32| {
        let dist = (eye - target).length().max(1e-6);
        Camera {
            eye,
            target,
            up,
            projection: Projection::Perspective {
                fov_y,
                near: (0.01 * dist).max(1e-5),
                far: dist + 3.0 * scene_radius,
            },
        }
    };
    let perspective = |eye: Vec3, target: Vec3| looking(eye, target, Vec3::Z, FOV_Y);
    let (sin, cos) = (slew_angle as f32).sin_cos();
    let e_r = Vec3::new(cos, sin, 0.0);
    match *rig {
        CameraRig::Follow(o) => {
            let target = payload + o.target;
            perspective(target + o.distance * o.direction_to_eye(), target)
        }
        CameraRig::Cab { yaw, pitch, fov } => {
            let side = super::crane::TowerSizes::new(r.max(radius_now), l).side;
            let eye = super::crane::cab_position(slew_angle, side) + e_r * (0.6 * side);
            let (sy, cy) = (slew_angle as f32 + yaw).sin_cos();
            let (sp, cp) = pitch.clamp(-1.5, 1.5).sin_cos();
            let dir = Vec3::new(cp * cy, cp * sy, -sp);
            let mut cam = looking(eye, eye + dir * (r.max(l) as f32), Vec3::Z, fov);
            if let Projection::Perspective { near, .. } = &mut cam.projection {
                *near = 0.02 * side;
            }
            cam
        }
        CameraRig::Hook { fov } => {
            // Just under the trolley, looking down; the jib points up the image.
            let eye = e_r * radius_now as f32 - Vec3::Z * (0.05 * l as f32);
            let mut cam = looking(eye, eye - Vec3::Z * l as f32, e_r, fov);
            if let Projection::Perspective { near, .. } = &mut cam.projection {
                *near = 0.005 * l as f32;
            }
            cam
        }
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
