//! Frames of reference (PHYSICS.md, "Frames") and the quantities both models
//! share: the inertial map of eq 22, the tension, the Jacobi integral.
//!
//! * Inertial frame O2 x2 y2 z2: z2 up, O2 on the slewing axis at the height of
//!   the boom tip B.
//! * Boom frame x1 y1 z1 (turns with the boom): y1 radial outward along the boom,
//!   x1 the trailing side, z1 up; origin A_st a distance l straight below B.

use glam::DVec3;

/// Maps a point from the boom frame (origin A_st) to the inertial frame
/// (origin O2, z2 from the pivot height): eq 22, with z2 = z1 − l.
///
/// `slew_angle` is φ_e (rad), `radius` is R (m).
pub fn world_from_boom(slew_angle: f64, radius: f64, length: f64, p_boom: DVec3) -> DVec3 {
    let (s, c) = slew_angle.sin_cos();
    let radial = radius + p_boom.y;
    DVec3::new(
        s * p_boom.x + c * radial,
        -c * p_boom.x + s * radial,
        p_boom.z - length,
    )
}

/// Rotates a vector (a velocity, a direction) from boom axes to inertial axes.
pub fn world_from_boom_vector(slew_angle: f64, v_boom: DVec3) -> DVec3 {
    let (s, c) = slew_angle.sin_cos();
    DVec3::new(
        s * v_boom.x + c * v_boom.y,
        -c * v_boom.x + s * v_boom.y,
        v_boom.z,
    )
}

/// Rotates a vector from inertial axes to boom axes (the inverse of
/// [`world_from_boom_vector`]).
pub fn boom_from_world_vector(slew_angle: f64, v_world: DVec3) -> DVec3 {
    let (s, c) = slew_angle.sin_cos();
    DVec3::new(
        s * v_world.x - c * v_world.y,
        c * v_world.x + s * v_world.y,
        v_world.z,
    )
}

/// Position of a payload, in the boom frame (origin A_st), from the unit
/// vector `cable` (boom axes) pointing from the boom tip B to the payload.
pub fn boom_from_cable(length: f64, cable: DVec3) -> DVec3 {
    DVec3::new(length * cable.x, length * cable.y, length * (1.0 + cable.z))
}

/// The boom tip B in the inertial frame at slew angle φ_e (rad): R (cos φ_e, sin φ_e, 0).
pub fn boom_tip_in_world(slew_angle: f64, radius: f64) -> DVec3 {
    let (s, c) = slew_angle.sin_cos();
    DVec3::new(radius * c, radius * s, 0.0)
}

/// Acceleration of the payload in the boom frame from everything but the cable:
/// gravity and the inertia forces of eq 12 (centrifugal φ̇²ρ, Euler −φ̈ ẑ×r,
/// Coriolis −2φ̇ ẑ×v), m/s².
///
/// `from_axis` is the payload's position from the slewing axis point O2 in boom
/// axes, m; `velocity` its velocity relative to the boom, m/s.
#[inline(always)]
pub fn applied_acceleration(
    gravity: f64,
    rate: f64,
    accel: f64,
    from_axis: DVec3,
    velocity: DVec3,
) -> DVec3 {
    // ẑ × (x, y, z) = (−y, x, 0)
    DVec3::new(
        rate * rate * from_axis.x + accel * from_axis.y + 2.0 * rate * velocity.y,
        rate * rate * from_axis.y - accel * from_axis.x - 2.0 * rate * velocity.x,
        -gravity,
    )
}

/// Cable tension per unit mass, N/m (m/s²), exact.
///
/// In the boom frame the pivot B is at rest, the payload is at B + l·u with u
/// the unit vector from B to the payload, and m·(l ü) = m·a_applied − N u.
/// Projecting on u with u·ü = −|u̇|² gives N/m = u·a_applied + |v|²/l, v the
/// velocity relative to the boom. This is u·(g − p̈) + |w|²/l of PHYSICS.md
/// (w relative to the pivot in the inertial frame) and eq 13 written in x1, y1.
#[inline]
pub fn tension_per_mass(cable: DVec3, applied: DVec3, velocity: DVec3, length: f64) -> f64 {
    cable.dot(applied) + velocity.length_squared() / length
}

/// Jacobi integral for a uniform slew at rate ω (rad/s), m²/s²:
/// E_J = ½|v_rel|² + g z2 − ½ω²ρ², ρ the distance of the payload from the
/// slewing axis. Conserved by the exact motion; equals −g l at t = 0.
#[inline]
pub fn jacobi_integral(gravity: f64, rate: f64, from_axis: DVec3, velocity: DVec3) -> f64 {
    let rho2 = from_axis.x * from_axis.x + from_axis.y * from_axis.y;
    0.5 * velocity.length_squared() + gravity * from_axis.z - 0.5 * rate * rate * rho2
}

/// The payload's position from the slewing axis point O2, in boom axes, given
/// its position in the boom frame (origin A_st).
#[inline]
pub fn axis_from_boom(radius: f64, length: f64, p_boom: DVec3) -> DVec3 {
    DVec3::new(p_boom.x, radius + p_boom.y, p_boom.z - length)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn boom_from_world_undoes_world_from_boom() {
        let v = DVec3::new(0.3, -1.2, 0.7);
        for phi in [0.0, 0.4, 2.5, -1.1] {
            let back = boom_from_world_vector(phi, world_from_boom_vector(phi, v));
            assert!((back - v).length() < 1e-15, "{phi}: {back}");
        }
        // At φ = 0 the boom points along x2: radial y1 is x2, trailing x1 is −y2.
        let radial = world_from_boom_vector(0.0, DVec3::Y);
        assert!((radial - DVec3::X).length() < 1e-15);
        assert!((boom_from_world_vector(0.0, -DVec3::Y) - DVec3::X).length() < 1e-15);
    }

    #[test]
    fn eq22_maps_a_st_to_below_the_tip() {
        for &phi in &[0.0, 0.3, 2.0, -1.0] {
            let w = world_from_boom(phi, 0.5, 0.8, DVec3::ZERO);
            let tip = boom_tip_in_world(phi, 0.5);
            assert!((w - (tip - DVec3::new(0.0, 0.0, 0.8))).length() < 1e-15);
        }
        // x1 is the trailing side: at φ = 0 the tip moves toward +y2, x1 points to −y2.
        let w = world_from_boom_vector(0.0, DVec3::X);
        assert!((w - DVec3::new(0.0, -1.0, 0.0)).length() < 1e-15);
    }
}
