//! The paper's Fig. 1, live: the quantities it names drawn on the scene and
//! tracking the motion. R (the boom, O2 to the tip B), l (B down to A_st),
//! the slew angle φ_e (an arc from x2), the cable angle α from the vertical
//! (an arc at B), the boom frame x1 y1 z1 at A_st, the dynamic equilibrium
//! A_dyn (y_dyn outward of A_st at the current slew rate), with labels.
//! The inertial frame x2 y2 z2 is drawn with the scene's axes.

use super::Frame;
use crate::format::sig;
use crate::physics::frames::{boom_tip_in_world, world_from_boom};
use crate::physics::Sample;
use crate::render::{self, Color, Label, LabelPlace, LineStyle, Polyline, Sphere};
use glam::{DVec3, Vec3};

/// The overlay's ink: a dark violet, apart from the models' blue and orange.
fn ink() -> Color {
    Color::srgb(0x6a, 0x2c, 0x91)
}

fn label(scene: &mut render::Scene, text: String, at: Vec3, color: Color, panel: Color) {
    scene.labels.push(Label {
        text,
        place: LabelPlace::World(at),
        color,
        background: Some(panel),
        swatch: None,
    });
}

fn line(scene: &mut render::Scene, points: Vec<Vec3>, color: Color, width: f32) {
    scene.polylines.push(Polyline {
        points,
        style: LineStyle::solid(color, width),
    });
}

/// An arc of `radius` about `center` in the plane of the unit vectors `a`
/// and `b` (perpendicular), from angle 0 (along `a`) to `angle` (rad).
fn arc(center: Vec3, a: Vec3, b: Vec3, radius: f32, angle: f32) -> Vec<Vec3> {
    let n = ((angle.abs() / 0.05).ceil() as usize).clamp(2, 400);
    (0..=n)
        .map(|k| {
            let t = angle * k as f32 / n as f32;
            center + radius * (a * t.cos() + b * t.sin())
        })
        .collect()
}

/// Draws Fig. 1's quantities for the payload of sample `s` (drawn with the
/// sway exaggerated by `f.x`, as the payload is).
///
/// Long: Fig. 1's quantities one after another in the figure's order (R, φ_e,
/// A_st and l, the boom frame, A_dyn, α), each a short commented block.
pub(super) fn fig1(scene: &mut render::Scene, f: &Frame, s: &Sample, gravity: f64) {
    let ink = ink();
    let panel = f.pal.panel;
    let w = f.px(1.5);
    let (phi, r, l) = (s.slew_angle, s.radius, s.length);
    let tip = boom_tip_in_world(phi, r).as_vec3();
    let (sin, cos) = (phi as f32).sin_cos();
    let e_r = Vec3::new(cos, sin, 0.0);
    let e_x1 = Vec3::new(sin, -cos, 0.0);
    let lift = 0.02 * (r.max(l)) as f32;
    // R: O2 to B, just above the boom.
    line(scene, vec![Vec3::Z * lift, tip + Vec3::Z * lift], ink, w);
    label(
        scene,
        format!("R = {} m", sig(r, 3)),
        0.65 * tip + Vec3::Z * (6.0 * lift),
        ink,
        panel,
    );
    // φ_e: the arc from x2 to the boom, at a third of R (whole turns wrap).
    let turn = (phi as f32).rem_euclid(std::f32::consts::TAU);
    let arc_r = 0.35 * r as f32;
    line(
        scene,
        arc(Vec3::ZERO, Vec3::X, Vec3::Y, arc_r, turn),
        ink,
        w,
    );
    let mid = 0.5 * turn;
    label(
        scene,
        format!("φe = {}°", sig(phi.to_degrees(), 4)),
        1.2 * arc_r * Vec3::new(mid.cos(), mid.sin(), 0.0) - Vec3::Z * (4.0 * lift),
        ink,
        panel,
    );
    // A_st, l straight below B, and l.
    let a_st = tip - Vec3::Z * l as f32;
    line(scene, vec![tip, a_st], ink, 0.8 * w);
    label(
        scene,
        format!("l = {} m", sig(l, 3)),
        tip - Vec3::Z * (0.62 * l as f32) - e_x1 * (5.0 * lift),
        ink,
        panel,
    );
    let dot = f.at_least(0.0, a_st, 3.0);
    scene.spheres.push(Sphere {
        center: a_st,
        radius: dot,
        color: ink,
    });
    label(
        scene,
        "A_st".into(),
        a_st - e_x1 * (5.0 * lift) - Vec3::Z * (4.0 * lift),
        ink,
        panel,
    );
    // The boom frame x1 y1 z1 at A_st.
    let len = 0.25 * l as f32;
    for (i, (dir, name)) in [(e_x1, "x1"), (e_r, "y1"), (Vec3::Z, "z1")]
        .into_iter()
        .enumerate()
    {
        let c = f.pal.axes[i];
        line(scene, vec![a_st, a_st + dir * len], c, w);
        label(scene, name.into(), a_st + dir * (1.1 * len), c, panel);
    }
    // A_dyn: the conical pendulum's equilibrium at the current rate,
    // y_dyn = φ̇² R l / (g − φ̇² l) outward (eq 18's y_dyn), drawn exaggerated.
    let w2 = s.slew_rate * s.slew_rate;
    if w2 * l < gravity {
        let y_dyn = w2 * r * l / (gravity - w2 * l);
        let b = DVec3::new(
            0.0,
            f.x * y_dyn,
            l - (l * l - y_dyn * y_dyn).max(0.0).sqrt(),
        );
        let a_dyn = world_from_boom(phi, r, l, b).as_vec3();
        scene.spheres.push(Sphere {
            center: a_dyn,
            radius: dot,
            color: Color::srgb(0x1b, 0x21, 0x28),
        });
        label(
            scene,
            format!("A_dyn (y_dyn = {} mm)", sig(1e3 * y_dyn, 3)),
            a_dyn + e_r * (5.0 * lift) + Vec3::Z * (5.0 * lift),
            ink,
            panel,
        );
    }
    // α: the cable's angle from the vertical, an arc at B between the
    // downward vertical and the cable as drawn.
    let p = super::drawn_payload(s, f.x).as_vec3();
    let cable = (p - tip).normalize_or(-Vec3::Z);
    let down = -Vec3::Z;
    let alpha_drawn = down.dot(cable).clamp(-1.0, 1.0).acos();
    let true_cable = (s.payload_in_world.as_vec3() - tip).normalize_or(down);
    let alpha = f64::from(down.dot(true_cable).clamp(-1.0, 1.0).acos());
    let side = (cable - down * cable.dot(down)).normalize_or(e_r);
    let arc_l = 0.3 * l as f32;
    line(scene, arc(tip, down, side, arc_l, alpha_drawn), ink, w);
    label(
        scene,
        format!("alpha = {}°", sig(alpha.to_degrees(), 3)),
        tip + arc_l * 1.2 * (down * (0.5 * alpha_drawn).cos() + side * (0.5 * alpha_drawn).sin())
            + side * (3.0 * lift),
        ink,
        panel,
    );
}
