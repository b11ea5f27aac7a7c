//! The scene's cameras: a [`CameraRig`] per view (what the app keeps and the
//! user moves), the default framing of each view, and the camera a rig
//! makes at a given slew angle.

use super::track::{Bounds, PayloadTrack};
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
    tracks: &[PayloadTrack],
    size: [u32; 2],
    exaggeration: f64,
) -> CameraRig {
    let x = valid_exaggeration(exaggeration);
    let d = CraneDimensions::new(params);
    let aspect = size[0].max(1) as f32 / size[1].max(1) as f32;
    let (world, boom) = content_points(params, tracks, x);
    match view {
        View::Inertial => CameraRig::Inertial(inertial_orbit(&d, &world, aspect)),
        View::Boom => CameraRig::Boom(boom_orbit(&boom, aspect)),
        View::Top => {
            let latest = tracks.iter().rev().find_map(PayloadTrack::latest);
            let slew =
                latest.map_or_else(|| SlewProfile::new(params).state(t).angle, |s| s.slew_angle);
            top_rig(&d, slew, &world, tracks, x, aspect)
        }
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
    tracks: &[PayloadTrack],
    x: f64,
    aspect: f32,
) -> CameraRig {
    let mut b = Bounds::default();
    b.add(DVec3::ZERO);
    b.add(boom_tip_in_world(slew, d.radius));
    for p in world {
        b.add(*p);
    }
    let m = world_from_boom_matrix(slew, d.radius, d.length).as_dmat4();
    for t in tracks {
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

/// A camera (with near and far planes) for a rig at slew angle φ_e.
pub(super) fn camera_for(
    rig: &CameraRig,
    d: &CraneDimensions,
    slew_angle: f64,
    scene_radius: f32,
) -> Camera {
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
