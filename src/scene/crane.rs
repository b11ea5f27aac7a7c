//! The crane models, procedural geometry sized from the scenario: the
//! paper's lab crane (a slewing beam on a post) and a tower crane (lattice
//! mast and jib with their diagonals, counter-jib and counterweight, slewing
//! unit, cab, trolley, hook block, the cable reeved in two falls, and a
//! container of real size on the hook). Every lattice member is one instance
//! of the renderer's unit cylinder: the whole crane is a few draws.
//!
//! World coordinates are the inertial frame's (PHYSICS.md): z2 up, 0 at the
//! boom tip's height, where the cable leaves the trolley.

use super::Frame;
use crate::render::{self, Color, Cuboid, Cylinder, LineStyle, Polyline, Sphere};
use glam::Vec3;

/// A 20 ft ISO container, m: length, width, height.
pub const CONTAINER: [f64; 3] = [6.06, 2.44, 2.59];

/// The tower crane's sizes for a hook radius and a cable (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TowerSizes {
    /// The mast's square side and the lattice's section length, m.
    pub side: f32,
    /// The jib's length from the slewing axis, m.
    pub jib: f32,
    /// The counter-jib's length, m.
    pub counter_jib: f32,
}

impl TowerSizes {
    /// For the largest hook radius `radius` and the cable `length`, m.
    pub fn new(radius: f64, length: f64) -> Self {
        let span = radius.max(length) as f32;
        let side = (0.045 * span).max(0.05);
        TowerSizes {
            side,
            jib: 1.12 * radius as f32 + side,
            counter_jib: 0.32 * radius as f32 + 2.0 * side,
        }
    }
}

fn member(scene: &mut render::Scene, a: Vec3, b: Vec3, radius: f32, color: Color) {
    scene.cylinders.push(Cylinder {
        start: a,
        end: b,
        radius,
        color,
    });
}

/// A straight lattice along `axis` from `start`, `length` long: its chords
/// through `corners` (offsets from the axis line, in order round the
/// section), a ring of members every `step` and a diagonal on each face
/// between rings (zigzag), all of radius `r_chord` / `r_brace`.
#[allow(clippy::too_many_arguments)]
fn lattice(
    scene: &mut render::Scene,
    start: Vec3,
    axis: Vec3,
    length: f32,
    corners: &[Vec3],
    step: f32,
    (r_chord, r_brace): (f32, f32),
    color: Color,
) {
    let n = ((length / step).round() as usize).max(1);
    let at = |k: usize, c: Vec3| start + axis * (length * k as f32 / n as f32) + c;
    for &c in corners {
        member(scene, at(0, c), at(n, c), r_chord, color);
    }
    let m = corners.len();
    for k in 0..=n {
        for i in 0..m {
            let (a, b) = (corners[i], corners[(i + 1) % m]);
            member(scene, at(k, a), at(k, b), r_brace, color);
            if k < n {
                // Alternate the diagonals' direction section by section.
                let (p, q) = if k % 2 == 0 { (a, b) } else { (b, a) };
                member(scene, at(k, p), at(k + 1, q), r_brace, color);
            }
        }
    }
}

/// The lab crane: the post from the ground, a base plate, the beam from
/// a little behind the post out to the tip; returns the beam's radius.
pub(super) fn lab(scene: &mut render::Scene, f: &Frame) -> f32 {
    let (r, ground_z) = (f.radius_now, f.d.ground_z as f32);
    let tip = crate::physics::frames::boom_tip_in_world(f.slew, r).as_vec3();
    let mast_r = f.at_least(f.d.mast_radius, Vec3::new(0.0, 0.0, 0.5 * ground_z), 3.0);
    let boom_r = f.at_least(f.d.boom_radius, tip, 2.0).min(mast_r);
    member(
        scene,
        Vec3::new(0.0, 0.0, ground_z),
        Vec3::new(0.0, 0.0, boom_r * 1.5),
        mast_r,
        f.pal.mast,
    );
    // The base plate the post stands on.
    let plate = 5.0 * mast_r;
    scene.cuboids.push(Cuboid {
        center: Vec3::new(0.0, 0.0, ground_z + 0.4 * mast_r),
        half_axes: [Vec3::X * plate, Vec3::Y * plate, Vec3::Z * (0.4 * mast_r)],
        color: f.pal.pivot,
    });
    let out = tip.normalize_or(Vec3::X);
    member(scene, -out * 2.0 * mast_r, tip, boom_r, f.pal.boom);
    scene.spheres.push(Sphere {
        center: tip,
        radius: boom_r * 1.25,
        color: f.pal.pivot,
    });
    boom_r
}

/// The tower crane at slew angle φ with the trolley at the current radius;
/// returns the trolley's half height (where the cable leaves it, m).
///
/// Long: the tower crane's parts one after another (mast, slewing unit, jib,
/// counter-jib and counterweight, cab, trolley, hook block), each a short
/// commented block over the same frame.
pub(super) fn tower(scene: &mut render::Scene, f: &Frame) -> f32 {
    let s = TowerSizes::new(f.d.radius.max(f.radius_now), f.d.length);
    let a = s.side;
    let ground_z = f.d.ground_z as f32;
    let steel = f.pal.boom;
    let (r_chord, r_brace) = (
        f.at_least(0.035 * a as f64, Vec3::ZERO, 0.8),
        0.5 * f.at_least(0.035 * a as f64, Vec3::ZERO, 0.8),
    );
    let (sin, cos) = (f.slew as f32).sin_cos();
    let e_r = Vec3::new(cos, sin, 0.0);
    let e_t = Vec3::new(-sin, cos, 0.0);
    // The mast: square lattice from the ground up to the slewing unit.
    let top = -1.4 * a;
    let h = 0.5 * a;
    let square = [
        Vec3::new(-h, -h, 0.0),
        Vec3::new(h, -h, 0.0),
        Vec3::new(h, h, 0.0),
        Vec3::new(-h, h, 0.0),
    ];
    lattice(
        scene,
        Vec3::new(0.0, 0.0, ground_z),
        Vec3::Z,
        top - ground_z,
        &square,
        a,
        (r_chord, r_brace),
        steel,
    );
    // The foundation block and the slewing unit (ring and turntable).
    scene.cuboids.push(Cuboid {
        center: Vec3::new(0.0, 0.0, ground_z + 0.25 * a),
        half_axes: [
            Vec3::X * (1.6 * a),
            Vec3::Y * (1.6 * a),
            Vec3::Z * (0.25 * a),
        ],
        color: f.pal.mast,
    });
    member(
        scene,
        Vec3::new(0.0, 0.0, top),
        Vec3::new(0.0, 0.0, top + 0.35 * a),
        0.75 * a,
        f.pal.pivot,
    );
    let deck = top + 0.35 * a;
    // The jib: a triangular lattice, its bottom chords the trolley's rails
    // just above the cable's exit (z2 = 0), its top chord above the middle.
    let rail_z = 0.2 * a;
    let jib_from = -0.5 * a;
    let tri = [
        e_t * (-0.45 * a) + Vec3::Z * rail_z,
        e_t * (0.45 * a) + Vec3::Z * rail_z,
        Vec3::Z * (rail_z + 0.9 * a),
    ];
    lattice(
        scene,
        e_r * jib_from,
        e_r,
        s.jib - jib_from,
        &tri,
        a,
        (r_chord, r_brace),
        steel,
    );
    // The jib's root joins the turntable: four posts.
    for c in [-0.45, 0.45] {
        member(
            scene,
            e_t * (c * a) + Vec3::Z * deck,
            e_t * (c * a) + Vec3::Z * rail_z + e_r * jib_from,
            r_chord,
            steel,
        );
    }
    // The counter-jib: two beams and a walkway behind the mast, the
    // counterweight blocks at its end.
    let back = -e_r;
    for c in [-0.45, 0.45] {
        member(
            scene,
            e_t * (c * a) + Vec3::Z * rail_z + back * (0.5 * a),
            e_t * (c * a) + Vec3::Z * rail_z + back * s.counter_jib,
            1.4 * r_chord,
            steel,
        );
    }
    scene.cuboids.push(Cuboid {
        center: back * (0.5 * (s.counter_jib + 0.5 * a)) + Vec3::Z * rail_z,
        half_axes: [
            e_r * (0.5 * (s.counter_jib - 0.5 * a)),
            e_t * (0.42 * a),
            Vec3::Z * (0.04 * a),
        ],
        color: f.pal.mast,
    });
    scene.cuboids.push(Cuboid {
        center: back * (s.counter_jib - 0.6 * a) + Vec3::Z * (rail_z - 0.5 * a),
        half_axes: [e_r * (0.55 * a), e_t * (0.8 * a), Vec3::Z * (0.95 * a)],
        color: Color::srgb(0x9a, 0x9d, 0xa0),
    });
    // The operator's cab, beside the mast top, looking along the jib.
    scene.cuboids.push(Cuboid {
        center: cab_position(f.slew, a),
        half_axes: [e_r * (0.55 * a), e_t * (0.45 * a), Vec3::Z * (0.55 * a)],
        color: Color::srgb(0xee, 0xee, 0xe8),
    });
    scene.cuboids.push(Cuboid {
        center: cab_position(f.slew, a) + e_r * (0.56 * a) + Vec3::Z * (0.1 * a),
        half_axes: [e_r * (0.01 * a), e_t * (0.38 * a), Vec3::Z * (0.3 * a)],
        color: Color::srgb(0x35, 0x4a, 0x5e),
    });
    // The trolley on the rails at the hook radius.
    let trolley_half = 0.12 * a;
    scene.cuboids.push(Cuboid {
        center: e_r * f.radius_now as f32 + Vec3::Z * (rail_z - trolley_half),
        half_axes: [e_r * (0.4 * a), e_t * (0.5 * a), Vec3::Z * trolley_half],
        color: f.pal.pivot,
    });
    trolley_half
}

/// Where the cab is at slew angle `slew` for a mast of side `side` (m): on
/// the slewing unit, beside the mast, a little toward the jib.
pub fn cab_position(slew: f64, side: f32) -> Vec3 {
    let (sin, cos) = (slew as f32).sin_cos();
    let e_r = Vec3::new(cos, sin, 0.0);
    let e_t = Vec3::new(-sin, cos, 0.0);
    e_t * (1.0 * side) + e_r * (0.2 * side) + Vec3::Z * (-0.85 * side)
}

/// A tower crane's load: the cable in two falls from the trolley at
/// `tip` to the hook block, the block, the slings and the container of
/// `size` (m) whose centre is the payload `p` (the mass point of the
/// model), hanging along the cable.
pub(super) fn hook_and_load(
    scene: &mut render::Scene,
    f: &Frame,
    tip: Vec3,
    p: Vec3,
    size: [f32; 3],
    color: Color,
) {
    let up = (tip - p).normalize_or(Vec3::Z);
    let (sin, cos) = (f.slew as f32).sin_cos();
    let radial = Vec3::new(cos, sin, 0.0);
    // The container's long side along the jib, kept perpendicular to the cable.
    let x = (radial - up * radial.dot(up)).normalize_or(Vec3::X);
    let y = up.cross(x);
    let [l, w, h] = size;
    scene.cuboids.push(Cuboid {
        center: p,
        half_axes: [x * (0.5 * l), y * (0.5 * w), up * (0.5 * h)],
        color,
    });
    // The hook block above it, the slings to its top corners.
    let block = (0.18 * w).max(f.at_least(0.0, p, 3.0));
    let hook = p + up * (0.5 * h + 0.55 * w + block);
    scene.cuboids.push(Cuboid {
        center: hook,
        half_axes: [x * (0.5 * block), y * (0.8 * block), up * block],
        color: f.pal.pivot,
    });
    let sling = LineStyle::solid(f.pal.cable, f.px(1.0));
    for (sx, sy) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
        let corner = p + x * (0.45 * l * sx) + y * (0.45 * w * sy) + up * (0.5 * h);
        scene.polylines.push(Polyline {
            points: vec![corner, hook - up * block],
            style: sling,
        });
    }
    // Two falls: from the trolley's sheaves down to the block's (lines, with
    // their shadow cast by one cylinder).
    scene.shadow_casters.push(Cylinder {
        start: tip,
        end: hook,
        radius: 0.004 * (f.d.radius.max(f.d.length)) as f32,
        color: f.pal.cable,
    });
    let fall = LineStyle::solid(f.pal.cable, f.px(1.5));
    for side in [-1.0, 1.0] {
        let off = y * (0.35 * block * side);
        scene.polylines.push(Polyline {
            points: vec![tip + off, hook + up * block + off],
            style: fall,
        });
    }
}
