//! From the simulation to the renderer's plain scene: the only module that
//! knows both the physics ([`Params`], [`Sample`]) and the renderer's
//! description types. Data flows one way: parameters → simulation → this
//! module → [`render::Scene`] → pixels.
//!
//! * [`trail`]: the recorded motion as trails ([`PayloadTrail`], [`Trails`]).
//! * [`rig`]: the views' camera rigs and their default framing.
//! * [`style`]: the models' trail styles and the crane's colours.
//! * here: the crane's drawn sizes and [`build_scene`].
//!
//! Frames are the paper's (PHYSICS.md): the inertial frame O2 x2 y2 z2 is the
//! world (m, z up, O2 on the slewing axis at the height of the boom tip B);
//! the boom frame x1 y1 z1 turns with the boom (y1 outward along it, x1 the
//! trailing side, origin A_st a distance l below B). Every boom-to-world map
//! goes through [`world_from_boom`] (eq 22).
//!
//! **Sway exaggeration** X (drawing only): the payload's horizontal offset
//! from the point straight below the tip (A_st) is drawn X times larger, for
//! the payload, its cable and both paths; the frame then says "SWAY ×X".

mod annotate;
pub mod crane;
pub mod rig;
pub mod style;
pub mod trail;

pub use rig::{default_rig, CameraRig, FOV_Y};
pub use style::TrailStyle;
pub use trail::{PayloadTrail, Trails};

use crate::format;
use crate::physics::frames::{boom_tip_in_world, world_from_boom};
use crate::physics::{Params, Sample, SlewProfile};
use crate::render::{
    self, Camera, Color, Corner, Cylinder, Ground, Label, LabelPlace, LineStyle, Polyline, Shadow,
    Sphere, Trail, TrailKey,
};
use glam::{DVec3, Mat4, Vec3};
use style::{length_text, palette, Palette};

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
    /// The task mode's target zone, if a task is on.
    pub zone: Option<Zone>,
    /// The crane model drawn.
    pub crane: crate::choices::CraneModel,
    /// The load's size on a tower crane (length, width, height, m; `None`:
    /// a 20 ft container, scaled down on a smaller crane).
    pub payload_size: Option<[f64; 3]>,
    /// Draw the paper's Fig. 1 on the scene: R, l, φ_e, α, the frames, A_st, A_dyn.
    pub annotate: bool,
}

/// The task mode's target zone as drawn: a wire cylinder, its colour saying
/// whether the payload is inside and whether the task is done.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Zone {
    pub task: crate::physics::task::Task,
    /// The payload is inside now.
    pub inside: bool,
    /// The task is done.
    pub done: bool,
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
pub(super) fn drawn_payload(s: &Sample, x: f64) -> DVec3 {
    let b = s.payload_in_boom;
    world_from_boom(
        s.slew_angle,
        s.radius,
        s.length,
        DVec3::new(x * b.x, x * b.y, b.z),
    )
}

/// Where the hook block is drawn (m, inertial), its sway exaggerated by `x`
/// like the payload's ([`drawn_payload`]); `None` without a hook block.
pub(super) fn drawn_hook(s: &Sample, x: f64) -> Option<DVec3> {
    let h = s.hook_in_world?;
    // Back into the boom frame (origin A_st), then out with the sway scaled.
    let (sn, c) = s.slew_angle.sin_cos();
    let b = DVec3::new(
        sn * h.x - c * h.y,
        c * h.x + sn * h.y - s.radius,
        h.z + s.length,
    );
    Some(world_from_boom(
        s.slew_angle,
        s.radius,
        s.length,
        DVec3::new(x * b.x, x * b.y, b.z),
    ))
}

pub(super) fn valid_exaggeration(x: f64) -> f64 {
    if x.is_finite() && x > 0.0 {
        x
    } else {
        1.0
    }
}

/// What every part of one scene shares: the crane's sizes and colours, the
/// camera and the image's scale.
struct Frame {
    d: CraneDimensions,
    /// The crane model drawn (resolved).
    model: crate::choices::CraneModel,
    /// The load's size (tower), m.
    payload_size: [f32; 3],
    /// The boom radius now (the trolley's), m.
    radius_now: f64,
    pal: Palette,
    /// Slew angle φ_e, rad.
    slew: f64,
    /// Sway exaggeration.
    x: f64,
    size: [u32; 2],
    /// Line widths and minimum sizes follow the image size (2 px cable at 720 p).
    ui: f32,
    camera: Camera,
}

impl Frame {
    /// `metres`, or what makes `pixels` (at 720 p) at `p` if that is more.
    fn at_least(&self, metres: f64, p: Vec3, pixels: f32) -> f32 {
        (metres as f32).max(pixels * self.ui * self.camera.metres_per_pixel(self.size[1], p))
    }

    /// A line width at 720 p, scaled, and never under 2 px (thinner lines
    /// break up without MSAA).
    fn px(&self, width: f32) -> f32 {
        (width * self.ui).max(2.0)
    }
}

/// The scene at time `t` (s): the crane of `params` with its boom at φ_e(t),
/// each trail's latest payload, and the recorded paths. Non-finite numbers
/// never reach the scene (trails drop such samples).
pub fn build_scene(
    params: &Params,
    t: f64,
    trails: &[PayloadTrail],
    options: &SceneOptions,
) -> render::Scene {
    let d = CraneDimensions::new(params);
    // The boom where the payloads' samples put it (a driven boom's slew is
    // the model's state), else where the prescribed motion does.
    let latest = trails.iter().rev().find_map(PayloadTrail::latest);
    let slew = latest.map_or_else(
        || SlewProfile::designed(params).state(t).value,
        |s| s.slew_angle,
    );
    let size = [options.size[0].max(1), options.size[1].max(1)];
    let (r, l) = (d.radius, d.length);
    let ground_half = 2.0 * (r + 0.5 * l) as f32;
    let scene_radius = ground_half * 1.5 + r.max(l) as f32;
    let radius_now = latest.map_or(d.radius, |s| s.radius);
    let model = options.crane.resolve(d.radius, d.length);
    let span = d.radius.max(d.length);
    let payload_size = options
        .payload_size
        .unwrap_or_else(|| crane::CONTAINER.map(|c| c * (span / 20.0).min(1.0)));
    let f = Frame {
        model,
        payload_size: payload_size.map(|v| v as f32),
        camera: rig::camera_for(
            &options.rig,
            &d,
            (slew, radius_now),
            latest.map_or(Vec3::new(0.0, 0.0, -d.length as f32), |s| {
                drawn_payload(s, valid_exaggeration(options.exaggeration)).as_vec3()
            }),
            scene_radius,
        ),
        radius_now,
        d,
        pal: palette(),
        slew,
        x: valid_exaggeration(options.exaggeration),
        size,
        ui: (size[1] as f32 / 720.0).clamp(0.75, 3.0),
    };
    let mut scene = render::Scene::empty(f.camera, f.pal.background);
    let boom_r = match f.model {
        crate::choices::CraneModel::Tower => crane::tower(&mut scene, &f),
        _ => crane::lab(&mut scene, &f),
    };
    tip_circle(&mut scene, &f);
    if params.wind.blows() && params.wind.loads() {
        let speed = latest.map_or(params.wind.speed, |s| s.wind_speed);
        wind_sign(&mut scene, &f, params.wind.heading(), speed);
    }
    axes(&mut scene, &f, boom_r, options.labels);
    if let Some(zone) = &options.zone {
        zone_lines(&mut scene, &f, zone);
    }
    let shadows = payloads(&mut scene, &f, trails, options);
    if options.annotate {
        // On the exact model's payload (the last trail drawn).
        if let Some(s) = trails.iter().rev().find_map(PayloadTrail::latest) {
            annotate::fig1(&mut scene, &f, s, params.gravity);
        }
    }
    scene.ground = Some(ground(&f, &options.rig, ground_half, shadows));
    if options.labels {
        labels(&mut scene, &f, t, trails, options);
    }
    scene
}

/// A windsock on a short pole at the boom tip and an arrow above it, along
/// the wind `heading` (the unit direction the air moves, x2 y2) at `speed`
/// (m/s, the wind at the payload now): the sock lifts from hanging to
/// straight out at 7.7 m/s (15 knots, as a windsock does); the arrow grows
/// with the speed up to 20 m/s.
fn wind_sign(scene: &mut render::Scene, f: &Frame, heading: (f64, f64), speed: f64) {
    let span = f.d.radius.max(f.d.length) as f32;
    let (c, s) = (f.slew.cos() as f32, f.slew.sin() as f32);
    let tip = Vec3::new(f.radius_now as f32 * c, f.radius_now as f32 * s, 0.0);
    let along = Vec3::new(heading.0 as f32, heading.1 as f32, 0.0) * speed.signum() as f32;
    let strength = (speed.abs() as f32 / 7.7).min(1.0);
    let top = tip + Vec3::new(0.0, 0.0, 0.1 * span);
    scene.cylinders.push(Cylinder {
        start: tip,
        end: top,
        radius: 0.003 * span,
        color: f.pal.mast,
    });
    let lift = strength * std::f32::consts::FRAC_PI_2;
    let sock = along * lift.sin() - Vec3::Z * lift.cos();
    scene.cylinders.push(Cylinder {
        start: top,
        end: top + 0.1 * span * sock,
        radius: 0.012 * span,
        color: f.pal.wind,
    });
    let length = 0.3 * span * (speed.abs() as f32 / 20.0).clamp(0.25, 1.0);
    let from = top + Vec3::new(0.0, 0.0, 0.06 * span) - 0.5 * length * along;
    let head = from + length * along;
    let side = Vec3::new(-along.y, along.x, 0.0);
    let barb = 0.25 * length;
    let style = LineStyle::solid(f.pal.wind, f.px(2.5));
    scene.polylines.push(Polyline {
        points: vec![from, head],
        style,
    });
    scene.polylines.push(Polyline {
        points: vec![
            head - barb * (along + 0.6 * side),
            head,
            head - barb * (along - 0.6 * side),
        ],
        style,
    });
}

/// The tip's circle: radius R at z2 = 0.
fn tip_circle(scene: &mut render::Scene, f: &Frame) {
    let r = f.radius_now;
    let n = 256;
    scene.polylines.push(Polyline {
        points: (0..=n)
            .map(|i| {
                let a = std::f32::consts::TAU * i as f32 / n as f32;
                Vec3::new(r as f32 * a.cos(), r as f32 * a.sin(), 0.0)
            })
            .collect(),
        style: LineStyle::solid(f.pal.tip_circle, f.px(1.5)),
    });
}

/// The inertial axes at the foot of the mast: x2 red, y2 green, z2 blue (up
/// the mast from the boom), with their names when `labels`.
fn axes(scene: &mut render::Scene, f: &Frame, boom_r: f32, labels: bool) {
    let span = f.d.radius.max(f.d.length) as f32;
    let foot = Vec3::new(0.0, 0.0, f.d.ground_z as f32 + 0.002 * span);
    let len = f.d.axis_length as f32;
    for (i, dir) in [Vec3::X, Vec3::Y, Vec3::Z].into_iter().enumerate() {
        let start = if i == 2 {
            Vec3::new(0.0, 0.0, boom_r * 1.5)
        } else {
            foot
        };
        let end = start + dir * len;
        scene.polylines.push(Polyline {
            points: vec![start, end],
            style: LineStyle::solid(f.pal.axes[i], f.px(2.5)),
        });
        if labels {
            scene.labels.push(Label {
                text: ["x2", "y2", "z2"][i].into(),
                place: LabelPlace::World(end),
                color: f.pal.axes[i],
                background: None,
                swatch: None,
            });
        }
    }
}

/// Each trail's paths, cable and payload (a ball, or a ring for
/// [`TrailStyle::ring`]); returns the payloads' shadows on the ground.
///
/// Long: each trail's paths, cable, payload and shadow caster in one pass over
/// the trails, each part commented.
fn payloads(
    scene: &mut render::Scene,
    f: &Frame,
    trails: &[PayloadTrail],
    options: &SceneOptions,
) -> Vec<Shadow> {
    let (r, l) = (f.d.radius, f.d.length);
    let world_from_boom_now = world_from_boom_matrix(f.slew, r, l);
    let mut shadows = Vec::new();
    for trail in trails {
        let key = u64::from(trail.id) * 2;
        let paths = [
            (
                options.absolute_paths,
                0,
                &trail.absolute,
                Mat4::IDENTITY,
                trail.style.absolute,
            ),
            (
                options.relative_paths,
                1,
                &trail.relative,
                world_from_boom_now,
                trail.style.relative,
            ),
        ];
        for (shown, k, points, world_from_local, color) in paths {
            if shown && trail.len() >= 2 {
                scene.trails.push(Trail {
                    key: TrailKey(key + k),
                    generation: trail.generation,
                    points: points.clone(),
                    world_from_local,
                    displacement_scale: f.x as f32,
                    style: LineStyle {
                        color,
                        width_px: f.px(2.5) * trail.style.path_width,
                        fade_to: 0.35,
                    },
                });
            }
        }
        let Some(s) = trail.latest() else { continue };
        let p = drawn_payload(s, f.x).as_vec3();
        if !p.is_finite() {
            continue;
        }
        let radius = f.at_least(f.d.payload_radius, p, 5.0);
        let mut cable_from = boom_tip_in_world(s.slew_angle, s.radius).as_vec3();
        if let Some(hook) = drawn_hook(s, f.x)
            .map(|h| h.as_vec3())
            .filter(|h| h.is_finite())
        {
            // The hoist cable to the hook block, the block, and from it the
            // rigging to the load (drawn below as the load's own cable).
            let block = 0.6 * f.at_least(f.d.payload_radius, hook, 4.0);
            scene.shadow_casters.push(Cylinder {
                start: cable_from,
                end: hook,
                radius: (0.004 * f.d.radius.max(f.d.length)) as f32,
                color: f.pal.cable,
            });
            scene.polylines.push(Polyline {
                points: vec![cable_from, hook],
                style: LineStyle::solid(f.pal.cable, f.px(2.0)),
            });
            scene.spheres.push(Sphere {
                center: hook,
                radius: block,
                color: f.pal.cable,
            });
            cable_from = hook;
        }
        if f.model == crate::choices::CraneModel::Tower && !trail.style.ring && !trail.is_ghost() {
            // The load of its real size, never under 8 px across.
            let big = f.payload_size.iter().fold(0.0_f32, |m, &v| m.max(v));
            let k = (f.at_least(f64::from(big), p, 8.0) / big.max(1e-6)).max(1.0);
            let size = f.payload_size.map(|v| v * k);
            crane::hook_and_load(scene, f, cable_from, p, size, trail.style.payload);
            continue;
        }
        // The cable's shadow (it is drawn as a line).
        scene.shadow_casters.push(Cylinder {
            start: cable_from,
            end: p,
            radius: (0.004 * f.d.radius.max(f.d.length)) as f32,
            color: f.pal.cable,
        });
        // The cable from the tip to the ball's surface.
        let along = p - cable_from;
        let cable_to = cable_from + along * (1.0 - radius / along.length().max(radius));
        scene.polylines.push(Polyline {
            points: vec![cable_from, cable_to],
            style: LineStyle::solid(f.pal.cable, f.px(2.0)),
        });
        if trail.style.ring {
            scene
                .polylines
                .push(ring(p, 1.45 * radius, trail.style.payload, 3.0 * f.ui));
        } else {
            scene.spheres.push(Sphere {
                center: p,
                radius,
                color: trail.style.payload,
            });
            if trail.pinned.is_some() {
                // A pinned run's ghost carries its name.
                scene.labels.push(Label {
                    text: trail.label.clone(),
                    place: LabelPlace::World(p + Vec3::Z * (1.6 * radius)),
                    color: trail.style.payload,
                    background: Some(f.pal.panel),
                    swatch: None,
                });
            }
            if f.d.payload_radius < 0.95 * f64::from(radius) {
                // Drawn larger than it is, so as not to vanish: outlined, to say so.
                scene
                    .polylines
                    .push(ring(p, 1.35 * radius, f.pal.cable, 1.5 * f.ui));
            }
            // A faint blob straight below, a cue to the payload's height
            // (the sun's shadow falls aside).
            shadows.push(Shadow {
                center: [p.x, p.y],
                radius: 2.0 * radius,
                darkness: 0.2,
            });
        }
    }
    shadows
}

/// A horizontal circle of `radius` m around `center`, `width_px` wide.
fn ring(center: Vec3, radius: f32, color: Color, width_px: f32) -> Polyline {
    let n = 48;
    Polyline {
        points: (0..=n)
            .map(|k| {
                let a = std::f32::consts::TAU * k as f32 / n as f32;
                center + Vec3::new(radius * a.cos(), radius * a.sin(), 0.0)
            })
            .collect(),
        style: LineStyle::solid(color, width_px),
    }
}

/// The target zone: its top and bottom circles (radius `size` about the
/// centre, `size` above and below it) and eight verticals.
fn zone_lines(scene: &mut render::Scene, f: &Frame, zone: &Zone) {
    let k = usize::from(zone.inside) + usize::from(zone.done);
    let [r, g, b] = crate::palette::ZONE[k.min(2)];
    let color = Color::srgb(r, g, b);
    let c = zone.task.centre().as_vec3();
    let s = zone.task.size as f32;
    let width = f.px(if zone.done { 3.0 } else { 2.0 });
    for dz in [-s, s] {
        scene
            .polylines
            .push(ring(c + Vec3::Z * dz, s, color, width));
    }
    for i in 0..8 {
        let a = std::f32::consts::TAU * i as f32 / 8.0;
        let p = c + s * Vec3::new(a.cos(), a.sin(), 0.0);
        scene.polylines.push(Polyline {
            points: vec![p - Vec3::Z * s, p + Vec3::Z * s],
            style: LineStyle::solid(color, 0.6 * width),
        });
    }
}

/// The ground with its grid, under the crane (or under the top view's
/// centre, wide enough to fill it).
fn ground(f: &Frame, rig: &CameraRig, ground_half: f32, shadows: Vec<Shadow>) -> Ground {
    let ground_z = f.d.ground_z as f32;
    let (center, half_extent) = match *rig {
        CameraRig::Top {
            center,
            half_height,
        } => (
            Vec3::new(center[0], center[1], ground_z),
            ground_half.max(4.0 * half_height * f.size[0] as f32 / f.size[1] as f32),
        ),
        _ => (Vec3::new(0.0, 0.0, ground_z), ground_half),
    };
    Ground {
        center,
        half_extent,
        grid_spacing: Some(f.d.grid_spacing as f32),
        color: f.pal.ground,
        line_color: f.pal.grid,
        shadows,
    }
}

/// Time, angle and view (top left), the exaggeration (top right), the
/// legend (bottom left) and the grid's spacing (bottom right).
fn labels(
    scene: &mut render::Scene,
    f: &Frame,
    t: f64,
    trails: &[PayloadTrail],
    options: &SceneOptions,
) {
    let pal = &f.pal;
    let panel = |text: String, corner| Label {
        text,
        place: LabelPlace::Corner(corner),
        color: pal.text,
        background: Some(pal.panel),
        swatch: None,
    };
    scene.labels.push(panel(
        format!(
            "t = {t:.2} s   φ = {:.1}°\n{}",
            f.slew.to_degrees(),
            options.rig.view().caption()
        ),
        Corner::TopLeft,
    ));
    if (f.x - 1.0).abs() > 1e-12 {
        scene.labels.push(Label {
            text: format!("SWAY ×{}", format::sig(f.x, 4)),
            place: LabelPlace::Corner(Corner::TopRight),
            color: pal.text,
            background: Some(pal.warning),
            swatch: None,
        });
    }
    let entry = |text: String, c: Color| Label {
        swatch: Some(c),
        ..panel(text, Corner::BottomLeft)
    };
    for trail in trails {
        let payload = if trail.style.ring {
            "payload (ring)"
        } else {
            "payload"
        };
        if options.absolute_paths {
            scene.labels.push(entry(
                format!("{}: {payload}, absolute path", trail.label),
                trail.style.absolute,
            ));
        } else {
            scene.labels.push(entry(
                format!("{}: {payload}", trail.label),
                trail.style.payload,
            ));
        }
        if options.relative_paths {
            scene.labels.push(entry(
                format!("{}: relative path (boom frame)", trail.label),
                trail.style.relative,
            ));
        }
    }
    // Top right, under the exaggeration's warning: the legend's rows along
    // the bottom can be as wide as a narrow image.
    scene.labels.push(panel(
        format!("grid {}", length_text(f.d.grid_spacing)),
        Corner::TopRight,
    ));
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::choices::View;
    use crate::physics::{ModelKind, Models};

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
                let samples = sim::run(ModelKind::Exact, &params, &grid).unwrap();
                let mut trail = PayloadTrail::new(ModelKind::Exact, Models::Exact);
                for s in &samples {
                    assert!(trail.push(s));
                }
                let trails = [trail];
                for view in [View::Inertial, View::Boom, View::Top] {
                    for x in [1.0, 10.0] {
                        let rig = default_rig(view, &params, t, &trails, size, x);
                        let options = SceneOptions {
                            rig,
                            size,
                            absolute_paths: true,
                            relative_paths: true,
                            exaggeration: x,
                            labels: true,
                            zone: None,
                            crane: crate::choices::CraneModel::Auto,
                            payload_size: None,
                            annotate: false,
                        };
                        let scene = build_scene(&params, t, &trails, &options);
                        let slew = SlewProfile::designed(&params).state(t).value;
                        let mut must_show = vec![
                            ("tip", boom_tip_in_world(slew, r).as_vec3()),
                            (
                                "payload",
                                drawn_payload(&samples[samples.len() - 1], x).as_vec3(),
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
        let mut trail = PayloadTrail::new(ModelKind::Exact, Models::Exact);
        let mut s = crate::physics::antisway::model(&params).unwrap().sample();
        assert!(trail.push(&s));
        s.payload_in_boom.x = f64::NAN;
        assert!(!trail.push(&s));
        s.payload_in_boom.x = 0.0;
        s.payload_in_world.y = f64::INFINITY;
        assert!(!trail.push(&s));
        assert_eq!(trail.len(), 1);
        assert!(trail.latest().is_some_and(|l| l.is_finite()));
    }

    #[test]
    fn exaggeration_is_said_on_the_image() {
        let params = Params::paper();
        let trails: [PayloadTrail; 0] = [];
        let label = |x: f64| {
            let options = SceneOptions {
                rig: default_rig(View::Top, &params, 0.0, &trails, [480, 270], x),
                size: [480, 270],
                absolute_paths: true,
                relative_paths: true,
                exaggeration: x,
                labels: true,
                zone: None,
                crane: crate::choices::CraneModel::Auto,
                payload_size: None,
                annotate: false,
            };
            build_scene(&params, 0.0, &trails, &options)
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
    }
}
