//! The paper's linearized model: the analytic solution of eqs 15–23 for a
//! uniform slew, its constants, and the first-approximation tension (eq 13
//! evaluated along the linear motion).

use super::frames;
use super::params::{ParamError, Params, SlewMotion};
use super::sample::Sample;
use glam::DVec3;
use std::f64::consts::{PI, TAU};

/// The constants of the linear solution (eqs 18–23), SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearConstants {
    /// Natural frequency of the pendulum with a fixed pivot, k = √(g/l), rad/s (eq 18).
    pub k: f64,
    /// Slewing rate ω, rad/s.
    pub omega: f64,
    /// ν1 = k + ω, rad/s (eq 18).
    pub nu1: f64,
    /// ν2 = k − ω, rad/s (eq 18).
    pub nu2: f64,
    /// Dynamic deflection y_dyn = A_st A_dyn = ω²Rl/(g − ω²l), m (Section 5).
    pub y_dyn: f64,
    /// Cable angle at the dynamic equilibrium, α_dyn = y_dyn / l (small angle), rad.
    pub alpha_dyn: f64,
    /// Speed of the boom tip V_B = ωR, m/s (eq 19).
    pub v_b: f64,
    /// A1 = (V_B − y_dyn (k − ω)) / (2k), m (eq 21).
    pub a1: f64,
    /// A2 = (V_B + y_dyn (k + ω)) / (2k), m (eq 21).
    pub a2: f64,
    /// x_max = y_max = A1 + A2 = ω(R + y_dyn)/k, m (eq 23).
    pub x_max: f64,
    /// Period of the fixed-pivot pendulum 2π/k, s.
    pub t_k: f64,
    /// 2π/ν1, s.
    pub t_nu1: f64,
    /// 2π/ν2, s.
    pub t_nu2: f64,
    /// Beat period π/ω of the two modes (ν1 − ν2 = 2ω), s.
    pub t_beat: f64,
}

impl LinearConstants {
    /// Constants for `params`. Requires ω < k (eq 18) and a small predicted sway.
    pub fn new(params: &Params) -> Result<Self, ParamError> {
        params.validate()?;
        let (r, l, w, g) = (params.radius, params.length, params.omega, params.gravity);
        let k = (g / l).sqrt();
        if w >= k {
            return Err(ParamError::LinearNeedsSlowSlew { omega: w, k });
        }
        let nu1 = k + w;
        let nu2 = k - w;
        let y_dyn = w * w * r * l / (g - w * w * l);
        let v_b = w * r;
        let a1 = (v_b - y_dyn * nu2) / (2.0 * k);
        let a2 = (v_b + y_dyn * nu1) / (2.0 * k);
        // Furthest the payload gets from A_st: the sway about A_dyn plus y_dyn.
        let reach = a1.abs() + a2.abs() + y_dyn;
        if reach.is_nan() || reach >= 0.5 * l {
            return Err(ParamError::LinearSwayNotSmall {
                sway: reach,
                length: l,
            });
        }
        Ok(LinearConstants {
            k,
            omega: w,
            nu1,
            nu2,
            y_dyn,
            alpha_dyn: y_dyn / l,
            v_b,
            a1,
            a2,
            x_max: w * (r + y_dyn) / k,
            t_k: TAU / k,
            t_nu1: TAU / nu1,
            t_nu2: TAU / nu2,
            t_beat: PI / w,
        })
    }
}

/// Relative motion of the linear model in the shifted coordinates of eq 21
/// (origin A_dyn): x, y and their first and second time derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShiftedMotion {
    /// (x, y), m.
    pub position: [f64; 2],
    /// (ẋ, ẏ), m/s.
    pub velocity: [f64; 2],
    /// (ẍ, ÿ), m/s².
    pub acceleration: [f64; 2],
}

/// The analytic solution for a uniform slew (eqs 18–23).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearModel {
    params: Params,
    constants: LinearConstants,
}

impl LinearModel {
    /// The linear model for `params`; fails, saying why, where it has no meaning.
    pub fn new(params: &Params) -> Result<Self, ParamError> {
        if params.motion != SlewMotion::Uniform {
            params.validate()?;
            return Err(ParamError::LinearNeedsUniform);
        }
        if params.has_hook() || params.wind.loads() {
            params.validate()?;
            return Err(ParamError::LinearNeedsSinglePendulum);
        }
        if !params.is_rigid() {
            params.validate()?;
            return Err(ParamError::LinearNeedsRigid);
        }
        Ok(LinearModel {
            params: *params,
            constants: LinearConstants::new(params)?,
        })
    }

    /// The constants of the solution.
    pub fn constants(&self) -> &LinearConstants {
        &self.constants
    }

    /// The parameters this model was built for.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// x(t), y(t) of eq 21 and their derivatives, t in s.
    pub fn shifted(&self, t: f64) -> ShiftedMotion {
        let c = &self.constants;
        let (s1, c1) = (c.nu1 * t).sin_cos();
        let (s2, c2) = (c.nu2 * t).sin_cos();
        let (n1, n2) = (c.nu1, c.nu2);
        ShiftedMotion {
            position: [c.a1 * s1 + c.a2 * s2, c.a1 * c1 - c.a2 * c2],
            velocity: [
                c.a1 * n1 * c1 + c.a2 * n2 * c2,
                -c.a1 * n1 * s1 + c.a2 * n2 * s2,
            ],
            acceleration: [
                -c.a1 * n1 * n1 * s1 - c.a2 * n2 * n2 * s2,
                -c.a1 * n1 * n1 * c1 + c.a2 * n2 * n2 * c2,
            ],
        }
    }

    /// The full state at time t (s): boom-frame and inertial positions, the
    /// relative velocity, the first-approximation tension (eq 13) and E_J.
    ///
    /// The linear model gives x1 and y1; z1 follows from the cable length
    /// (the constraint of eq 12), z1 = l − √(l² − x1² − y1²).
    pub fn sample(&self, t: f64) -> Sample {
        let p = &self.params;
        let l = p.length;
        let m = self.shifted(t);
        let x1 = m.position[0];
        let y1 = m.position[1] + self.constants.y_dyn;
        let (vx, vy) = (m.velocity[0], m.velocity[1]);
        let (ax, ay) = (m.acceleration[0], m.acceleration[1]);
        // h = l − z1, the height of B above the payload.
        let h2 = l * l - x1 * x1 - y1 * y1;
        let h = h2.sqrt();
        let xv = x1 * vx + y1 * vy;
        let z1 = l - h;
        let vz = xv / h;
        // Eq 13 (brackets restored): N = m g l / h + m l [(x ẍ + ẋ² + y ÿ + ẏ²) h² + (x ẋ + y ẏ)²] / h⁴.
        let tension_ratio = l / h
            + l * ((x1 * ax + vx * vx + y1 * ay + vy * vy) * h2 + xv * xv) / (p.gravity * h2 * h2);
        let angle = p.omega * t;
        let payload_in_boom = DVec3::new(x1, y1, z1);
        let velocity_in_boom = DVec3::new(vx, vy, vz);
        let from_axis = frames::axis_from_boom(p.radius, l, payload_in_boom);
        let inertial = velocity_in_boom + p.omega * DVec3::new(-from_axis.y, from_axis.x, 0.0);
        // The cable's direction u = (payload − tip)/l gives the torque R N u_x.
        let cable_x = x1 / l;
        Sample {
            t,
            slew_angle: angle,
            slew_rate: p.omega,
            payload_in_boom,
            velocity_in_boom,
            payload_in_world: frames::world_from_boom(angle, p.radius, l, payload_in_boom),
            tension_ratio,
            jacobi: frames::jacobi_integral(p.gravity, p.omega, from_axis, velocity_in_boom),
            length: l,
            radius: p.radius,
            slew_accel: 0.0,
            drive_torque: p.radius * tension_ratio * p.mass * p.gravity * cable_x,
            energy: p.mass * (0.5 * inertial.length_squared() + p.gravity * from_axis.z),
            kinetic: 0.5 * p.mass * inertial.length_squared(),
            work: None,
            energy_residual: None,
            hook_in_world: None,
            rigging_tension_ratio: None,
            wind_speed: 0.0,
        }
    }
}
