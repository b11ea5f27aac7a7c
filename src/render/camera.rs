//! Cameras: where the eye is and how the world is projected. Each transform
//! is one function: [`Camera::view_from_world`], [`Camera::clip_from_view`],
//! [`Camera::clip_from_world`]. World coordinates are metres with z up; clip
//! space is wgpu's (x, y in −1…1, depth 0…1).

use glam::{Mat4, Vec3, Vec4Swizzles};

/// How the view volume is shaped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Projection {
    /// Perspective with a vertical field of view.
    Perspective {
        /// Vertical field of view, rad.
        fov_y: f32,
        /// Near and far plane distances from the eye, m.
        near: f32,
        far: f32,
    },
    /// Orthographic (parallel) projection.
    Orthographic {
        /// Half the height of the view, m.
        half_height: f32,
        /// Near and far plane distances from the eye, m.
        near: f32,
        far: f32,
    },
}

/// A camera in the world: an eye looking at a target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Eye position, world (m).
    pub eye: Vec3,
    /// The point looked at, world (m).
    pub target: Vec3,
    /// Which way is up on screen (world; must not be parallel to the line of sight).
    pub up: Vec3,
    pub projection: Projection,
}

impl Camera {
    /// Unit vector along the line of sight.
    pub fn forward(&self) -> Vec3 {
        (self.target - self.eye).normalize_or(Vec3::NEG_Z)
    }

    /// View space: right-handed, eye at the origin, looking down −z.
    pub fn view_from_world(&self) -> Mat4 {
        Mat4::look_at_rh(self.eye, self.target, self.up)
    }

    /// Projection for an image `aspect` = width / height wide.
    pub fn clip_from_view(&self, aspect: f32) -> Mat4 {
        match self.projection {
            Projection::Perspective { fov_y, near, far } => {
                Mat4::perspective_rh(fov_y, aspect, near, far)
            }
            Projection::Orthographic {
                half_height,
                near,
                far,
            } => {
                let hw = half_height * aspect;
                Mat4::orthographic_rh(-hw, hw, -half_height, half_height, near, far)
            }
        }
    }

    /// World to clip space for an image `aspect` = width / height wide.
    pub fn clip_from_world(&self, aspect: f32) -> Mat4 {
        self.clip_from_view(aspect) * self.view_from_world()
    }

    /// Where a world point lands in an image of `size` pixels (origin top-left),
    /// or `None` when it is behind the eye.
    pub fn pixel_from_world(&self, size: [u32; 2], p: Vec3) -> Option<[f32; 2]> {
        let (w, h) = (size[0].max(1) as f32, size[1].max(1) as f32);
        let clip = self.clip_from_world(w / h) * p.extend(1.0);
        if clip.w <= 0.0 || clip.z < 0.0 {
            return None;
        }
        let ndc = clip.xy() / clip.w;
        Some([(ndc.x + 1.0) * 0.5 * w, (1.0 - ndc.y) * 0.5 * h])
    }

    /// Size in the world (m) of one pixel of an image `height_px` tall, at
    /// the depth of world point `p`.
    pub fn metres_per_pixel(&self, height_px: u32, p: Vec3) -> f32 {
        let h = height_px.max(1) as f32;
        match self.projection {
            Projection::Perspective { fov_y, .. } => {
                let depth = (p - self.eye).dot(self.forward()).max(1e-6);
                2.0 * depth * (0.5 * fov_y).tan() / h
            }
            Projection::Orthographic { half_height, .. } => 2.0 * half_height / h,
        }
    }
}

/// An orbit camera: a target, and the eye on a sphere around it. Angles are
/// in whatever frame the caller places it in (the world, or the boom's):
/// `yaw` from +x toward +y (rad), `pitch` up from the horizontal plane (rad),
/// `distance` from the target (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orbit {
    pub target: Vec3,
    pub yaw: f32,
    pub pitch: f32,
    pub distance: f32,
}

impl Orbit {
    /// Steepest pitch allowed, rad (looking straight down has no "up").
    pub const MAX_PITCH: f32 = 1.55;

    /// Unit vector from the target toward the eye.
    pub fn direction_to_eye(&self) -> Vec3 {
        let pitch = self.pitch.clamp(-Self::MAX_PITCH, Self::MAX_PITCH);
        let (sp, cp) = pitch.sin_cos();
        let (sy, cy) = self.yaw.sin_cos();
        Vec3::new(cp * cy, cp * sy, sp)
    }

    /// The eye position in the orbit's frame.
    pub fn eye(&self) -> Vec3 {
        self.target + self.distance * self.direction_to_eye()
    }
}

/// The camera's right and up unit vectors for a line of sight from the eye
/// toward `-direction_to_eye`, with +z up.
fn screen_axes(direction_to_eye: Vec3) -> (Vec3, Vec3, Vec3) {
    let forward = -direction_to_eye.normalize_or(Vec3::Z);
    let right = forward.cross(Vec3::Z).normalize_or(Vec3::X);
    let up = right.cross(forward);
    (forward, right, up)
}

/// Tangents of the half fields of view (horizontal, vertical) less a fraction
/// `margin` of the image at each edge.
fn half_view_tangents(fov_y: f32, aspect: f32, margin: f32) -> (f32, f32) {
    let keep = (1.0 - 2.0 * margin).clamp(0.1, 1.0);
    let ty = (0.5 * fov_y).tan() * keep;
    (ty * aspect, ty)
}

/// The distance from `target` along `direction_to_eye` at which every point
/// of `points` is inside a perspective view of vertical field of view `fov_y`
/// (rad) and width/height `aspect`, with a fraction `margin` of the image kept
/// free at each edge. Up is +z in the points' frame.
pub fn fit_distance(
    points: &[Vec3],
    target: Vec3,
    direction_to_eye: Vec3,
    fov_y: f32,
    aspect: f32,
    margin: f32,
) -> f32 {
    let (forward, right, up) = screen_axes(direction_to_eye);
    let (tx, ty) = half_view_tangents(fov_y, aspect, margin);
    let mut d: f32 = 0.0;
    for p in points {
        let r = *p - target;
        // In front of the eye at distance d, the point is at depth d + r·forward.
        let depth = r.dot(forward);
        d = d
            .max(r.dot(right).abs() / tx - depth)
            .max(r.dot(up).abs() / ty - depth);
    }
    d
}

/// Like [`fit_distance`], but the target is free to move across the line of
/// sight too: returns the target and distance of the closest view that holds
/// every point, centred on them. For each screen axis the constraints
/// |s_i − c| ≤ t (d + f_i) (s_i the point's offset along the axis, f_i its
/// depth from the target plane) give the smallest d at c = t (A − B)/2 with
/// A = max(s_i/t − f_i), B = max(−s_i/t − f_i).
pub fn fit_centered(
    points: &[Vec3],
    direction_to_eye: Vec3,
    fov_y: f32,
    aspect: f32,
    margin: f32,
) -> (Vec3, f32) {
    let Some(first) = points.first() else {
        return (Vec3::ZERO, 1.0);
    };
    let (forward, right, up) = screen_axes(direction_to_eye);
    let (tx, ty) = half_view_tangents(fov_y, aspect, margin);
    let origin = *first;
    let axis = |dir: Vec3, t: f32| {
        let (mut a, mut b) = (f32::NEG_INFINITY, f32::NEG_INFINITY);
        for p in points {
            let r = *p - origin;
            let (s, f) = (r.dot(dir), r.dot(forward));
            a = a.max(s / t - f);
            b = b.max(-s / t - f);
        }
        (t * 0.5 * (a - b), 0.5 * (a + b))
    };
    let (cx, dx) = axis(right, tx);
    let (cy, dy) = axis(up, ty);
    (origin + cx * right + cy * up, dx.max(dy))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fitted_points_land_inside_the_image() {
        let pts = [
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(-1.0, 0.5, -2.0),
            Vec3::new(0.2, -1.0, 0.3),
        ];
        let orbit = Orbit {
            target: Vec3::ZERO,
            yaw: -0.8,
            pitch: 0.4,
            distance: 0.0,
        };
        let fov = 0.8;
        let aspect = 16.0 / 9.0;
        let d = fit_distance(
            &pts,
            orbit.target,
            orbit.direction_to_eye(),
            fov,
            aspect,
            0.05,
        );
        let cam = Camera {
            eye: Orbit {
                distance: d,
                ..orbit
            }
            .eye(),
            target: orbit.target,
            up: Vec3::Z,
            projection: Projection::Perspective {
                fov_y: fov,
                near: 0.01,
                far: 100.0,
            },
        };
        let mut touches = false;
        for p in pts {
            let px = cam.pixel_from_world([1600, 900], p).unwrap();
            assert!(px[0] >= 79.0 && px[0] <= 1521.0, "{px:?}");
            assert!(px[1] >= 44.0 && px[1] <= 856.0, "{px:?}");
            touches |= px[0] < 81.0 || px[0] > 1519.0 || px[1] < 46.0 || px[1] > 854.0;
        }
        assert!(touches, "the fit should be tight on at least one side");

        // The centred fit is tight on two opposite sides.
        let (target, d) = fit_centered(&pts, orbit.direction_to_eye(), fov, aspect, 0.05);
        let cam = Camera {
            eye: target + d * orbit.direction_to_eye(),
            target,
            ..cam
        };
        let px: Vec<[f32; 2]> = pts
            .iter()
            .map(|p| cam.pixel_from_world([1600, 900], *p).unwrap())
            .collect();
        let (lo_x, hi_x) = px
            .iter()
            .fold((f32::MAX, f32::MIN), |(a, b), p| (a.min(p[0]), b.max(p[0])));
        let (lo_y, hi_y) = px
            .iter()
            .fold((f32::MAX, f32::MIN), |(a, b), p| (a.min(p[1]), b.max(p[1])));
        assert!(
            lo_x >= 79.0 && hi_x <= 1521.0 && lo_y >= 44.0 && hi_y <= 856.0,
            "{px:?}"
        );
        let tight_x = (lo_x - 80.0).abs() < 1.0 && (hi_x - 1520.0).abs() < 1.0;
        let tight_y = (lo_y - 45.0).abs() < 1.0 && (hi_y - 855.0).abs() < 1.0;
        assert!(tight_x || tight_y, "{px:?}");
    }

    #[test]
    fn metres_per_pixel_matches_projection() {
        let cam = Camera {
            eye: Vec3::new(0.0, -10.0, 0.0),
            target: Vec3::ZERO,
            up: Vec3::Z,
            projection: Projection::Perspective {
                fov_y: 1.0,
                near: 0.1,
                far: 100.0,
            },
        };
        let m = cam.metres_per_pixel(1000, Vec3::ZERO);
        let a = cam.pixel_from_world([1000, 1000], Vec3::ZERO).unwrap();
        let b = cam
            .pixel_from_world([1000, 1000], Vec3::new(0.0, 0.0, m))
            .unwrap();
        assert!((a[1] - b[1] - 1.0).abs() < 1e-3, "{a:?} {b:?}");
    }
}
