//! The exact model: a spherical pendulum on an inextensible cable whose pivot,
//! the boom tip B, follows a prescribed slewing motion φ_e(t) (eqs 12–13).
//!
//! # Formulation
//!
//! The state is the unit vector `cable` = u from B to the payload and the
//! cable's angular velocity `spin` = Ω, both in boom axes (the frame of eq 12).
//! With the payload at r = B + l u and its velocity relative to the boom
//! v = l Ω × u, the equations of motion are
//!
//! ```text
//! u̇ = Ω × u,        Ω̇ = u × a(t, r, v) / l,
//! ```
//!
//! where a is gravity plus the inertia forces of eq 12 (centrifugal, Euler,
//! Coriolis; [`frames::applied_acceleration`]). The cable force is along u and
//! drops out of the second equation, so no Lagrange multiplier is needed and
//! the constraint |r − B| = l is the invariant |u| = 1. There is no coordinate
//! singularity (spherical angles are singular at the hanging position, where
//! the payload spends its life; the paper's x1, y1 are singular at a horizontal
//! cable).
//!
//! # Integrator
//!
//! The 3-stage Gauss–Legendre collocation method (order 6, A-stable, symmetric,
//! symplectic). Symplectic Runge–Kutta methods conserve *every* quadratic
//! invariant of the ODE exactly (Cooper 1987), and this ODE has three:
//! |u|² (the cable length), Ω·u, and, for a uniform slew, the Jacobi integral
//! E_J = ½ l²|Ω|² + g l u_z − ½ ω² |(B + l u)_horizontal|², which is quadratic
//! in (u, Ω) and conserved by the ODE on all of ℝ⁶, not just on the sphere
//! (the Coriolis term does no work: it is perpendicular to u̇). So the cable
//! length and E_J are kept to round-off at any step size, with no projection
//! or clamping; the step only sets the phase accuracy, which at order 6 and
//! ~32 steps per natural period is about 1e-6 rad after 1000 s. The implicit
//! stage equations are solved by fixed-point iteration to round-off.
//!
//! Steps never straddle a jump of φ̈_e (the corners of a start–stop motion),
//! and [`NonlinearModel::advance_to`] lands exactly on the requested time, so
//! output grids are exact multiples of their dt whatever the step.

use super::frames;
use super::motion::SlewProfile;
use super::params::{ParamError, Params};
use super::Sample;
use glam::DVec3;
use std::fmt;

/// Steps per period of the fastest natural motion when choosing the default step.
const STEPS_PER_PERIOD: f64 = 32.0;
/// Most fixed-point iterations of one step before it is split in two.
const MAX_ITERATIONS: usize = 40;
/// Most halvings of a step that does not converge.
const MAX_SPLITS: u32 = 16;

// Gauss–Legendre, 3 stages (Butcher tableau).
const SQRT15: f64 = 3.872_983_346_207_417;
const C: [f64; 3] = [0.5 - SQRT15 / 10.0, 0.5, 0.5 + SQRT15 / 10.0];
const A: [[f64; 3]; 3] = [
    [
        5.0 / 36.0,
        2.0 / 9.0 - SQRT15 / 15.0,
        5.0 / 36.0 - SQRT15 / 30.0,
    ],
    [
        5.0 / 36.0 + SQRT15 / 24.0,
        2.0 / 9.0,
        5.0 / 36.0 - SQRT15 / 24.0,
    ],
    [
        5.0 / 36.0 + SQRT15 / 30.0,
        2.0 / 9.0 + SQRT15 / 15.0,
        5.0 / 36.0,
    ],
];
const B: [f64; 3] = [5.0 / 18.0, 4.0 / 9.0, 5.0 / 18.0];

/// The integrator could not advance (only at parameters far outside real cranes).
#[derive(Debug, Clone, PartialEq)]
pub struct IntegrationError {
    /// Time at which it stopped, s.
    pub t: f64,
}

impl fmt::Display for IntegrationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "the nonlinear integrator could not converge at t = {:.6} s; try a smaller slewing rate or acceleration",
            self.t
        )
    }
}

impl std::error::Error for IntegrationError {}

#[derive(Clone, Copy, Default)]
struct Deriv {
    cable: DVec3,
    spin: DVec3,
}

/// The exact spherical pendulum with a moving pivot, stepped in fixed steps.
#[derive(Debug, Clone)]
pub struct NonlinearModel {
    params: Params,
    profile: SlewProfile,
    breakpoints: Vec<f64>,
    max_step: f64,
    t: f64,
    cable: DVec3,
    spin: DVec3,
    steps: u64,
    /// Stage derivatives of the last step, the first guess for the next one.
    last_stages: Option<(f64, [DVec3; 6])>,
}

impl NonlinearModel {
    /// The model for `params`, started as in eq 19: the payload hangs at A_st
    /// at rest in the inertial frame, so its velocity relative to the boom is
    /// (φ̇_e(0) R, 0, 0).
    pub fn new(params: &Params) -> Result<Self, ParamError> {
        params.validate()?;
        let profile = SlewProfile::new(params);
        let max_step = default_step(params, &profile);
        let rate0 = profile.state(0.0).rate;
        let cable = DVec3::new(0.0, 0.0, -1.0);
        // v = l Ω × u = (φ̇(0) R, 0, 0) with u = −ẑ needs Ω = (0, −φ̇(0) R / l, 0).
        let spin = DVec3::new(0.0, -rate0 * params.radius / params.length, 0.0);
        Ok(NonlinearModel {
            params: *params,
            breakpoints: profile.breakpoints(),
            profile,
            max_step,
            t: 0.0,
            cable,
            spin,
            steps: 0,
            last_stages: None,
        })
    }

    /// Replaces the largest step (s); the default comes from the fastest natural motion.
    pub fn with_max_step(mut self, max_step: f64) -> Self {
        if max_step.is_finite() && max_step > 0.0 {
            self.max_step = max_step;
        }
        self
    }

    /// The largest step the integrator takes, s.
    pub fn max_step(&self) -> f64 {
        self.max_step
    }

    /// Current simulated time, s.
    pub fn time(&self) -> f64 {
        self.t
    }

    /// Number of integrator steps taken so far.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// The parameters of this run.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The slewing profile this run follows.
    pub fn profile(&self) -> &SlewProfile {
        &self.profile
    }

    /// Unit vector from the boom tip to the payload, boom axes.
    pub fn cable(&self) -> DVec3 {
        self.cable
    }

    /// Advances to exactly `t_end` (s). Earlier times are ignored: the model
    /// only moves forward (restart it to go back).
    pub fn advance_to(&mut self, t_end: f64) -> Result<(), IntegrationError> {
        if !t_end.is_finite() {
            return Err(IntegrationError { t: self.t });
        }
        while self.t < t_end {
            let t0 = self.t;
            let segment_end = self
                .breakpoints
                .iter()
                .copied()
                .find(|&b| b > t0 * (1.0 + 1e-15) + 1e-300)
                .map_or(t_end, |b| b.min(t_end));
            let n = ((segment_end - t0) / self.max_step).ceil().max(1.0);
            let h = (segment_end - t0) / n;
            let n = n as u64;
            for i in 1..=n {
                let from = if i == 1 { t0 } else { t0 + (i - 1) as f64 * h };
                let to = if i == n {
                    segment_end
                } else {
                    t0 + i as f64 * h
                };
                self.step_split(from, to - from, 0)?;
                self.t = to;
            }
            if segment_end < t_end {
                // A corner of the slewing motion: stage derivatives do not carry over.
                self.last_stages = None;
            }
        }
        Ok(())
    }

    /// The state at the current time.
    pub fn sample(&self) -> Sample {
        let p = &self.params;
        let slew = self.profile.state(self.t);
        let l = p.length;
        let payload_in_boom = frames::boom_from_cable(l, self.cable);
        let from_axis = frames::axis_from_boom(p.radius, l, payload_in_boom);
        let velocity = l * self.spin.cross(self.cable);
        let applied =
            frames::applied_acceleration(p.gravity, slew.rate, slew.accel, from_axis, velocity);
        Sample {
            t: self.t,
            slew_angle: slew.angle,
            slew_rate: slew.rate,
            payload_in_boom,
            velocity_in_boom: velocity,
            payload_in_world: frames::world_from_boom(slew.angle, p.radius, l, payload_in_boom),
            tension_ratio: frames::tension_per_mass(self.cable, applied, velocity, l) / p.gravity,
            jacobi: frames::jacobi_integral(p.gravity, slew.rate, from_axis, velocity),
        }
    }

    fn step_split(&mut self, t: f64, h: f64, depth: u32) -> Result<(), IntegrationError> {
        if self.step(t, h) {
            return Ok(());
        }
        if depth >= MAX_SPLITS {
            return Err(IntegrationError { t });
        }
        self.last_stages = None;
        self.step_split(t, 0.5 * h, depth + 1)?;
        self.step_split(t + 0.5 * h, 0.5 * h, depth + 1)
    }

    /// One Gauss–Legendre step of size `h` from time `t`; false if the stage
    /// equations did not converge (the state is then left unchanged).
    fn step(&mut self, t: f64, h: f64) -> bool {
        let p = &self.params;
        let (l, g, r) = (p.length, p.gravity, p.radius);
        let slew = [0, 1, 2].map(|i| self.profile.state(t + C[i] * h));
        let (u0, w0) = (self.cable, self.spin);
        let rhs = |i: usize, u: DVec3, w: DVec3| -> Deriv {
            let velocity = l * w.cross(u);
            let from_axis = DVec3::new(l * u.x, r + l * u.y, l * u.z);
            let a =
                frames::applied_acceleration(g, slew[i].rate, slew[i].accel, from_axis, velocity);
            Deriv {
                cable: w.cross(u),
                spin: u.cross(a) / l,
            }
        };

        // First guess: the previous step's stage derivatives (same step size), else f(y0).
        let mut f = match self.last_stages {
            Some((h_prev, s)) if (h_prev - h).abs() <= 1e-12 * h => [
                Deriv {
                    cable: s[0],
                    spin: s[1],
                },
                Deriv {
                    cable: s[2],
                    spin: s[3],
                },
                Deriv {
                    cable: s[4],
                    spin: s[5],
                },
            ],
            _ => {
                let d = rhs(1, u0, w0);
                [d; 3]
            }
        };
        let scale = 1.0 + h * w0.abs().max_element();
        let tol = 4.0 * f64::EPSILON * scale;
        let mut prev_change = f64::INFINITY;
        let mut converged = false;
        for _ in 0..MAX_ITERATIONS {
            let mut change: f64 = 0.0;
            let mut next = [Deriv::default(); 3];
            for i in 0..3 {
                let dz_u = h * (A[i][0] * f[0].cable + A[i][1] * f[1].cable + A[i][2] * f[2].cable);
                let dz_w = h * (A[i][0] * f[0].spin + A[i][1] * f[1].spin + A[i][2] * f[2].spin);
                next[i] = rhs(i, u0 + dz_u, w0 + dz_w);
                change = change
                    .max(h * (next[i].cable - f[i].cable).abs().max_element())
                    .max(h * (next[i].spin - f[i].spin).abs().max_element());
            }
            f = next;
            if change <= tol || (change >= prev_change && change < 1e3 * tol) {
                converged = true;
                break;
            }
            prev_change = change;
        }
        if !converged {
            return false;
        }
        let u1 = u0 + h * (B[0] * f[0].cable + B[1] * f[1].cable + B[2] * f[2].cable);
        let w1 = w0 + h * (B[0] * f[0].spin + B[1] * f[1].spin + B[2] * f[2].spin);
        if !(u1.is_finite() && w1.is_finite()) {
            return false;
        }
        self.cable = u1;
        self.spin = w1;
        self.steps += 1;
        self.last_stages = Some((
            h,
            [
                f[0].cable, f[0].spin, f[1].cable, f[1].spin, f[2].cable, f[2].spin,
            ],
        ));
        true
    }
}

/// The default largest step, s: [`STEPS_PER_PERIOD`] steps per period of the
/// fastest motion the pendulum can have, √(a_max / l) + 2 φ̇_max, with a_max
/// bounding gravity plus the centrifugal and Euler accelerations at the payload.
pub fn default_step(params: &Params, profile: &SlewProfile) -> f64 {
    let w = profile.peak_rate();
    let reach = params.radius + params.length;
    let a_max = params.gravity + w * w * reach + profile.peak_accel() * reach;
    let fastest = (a_max / params.length).sqrt() + 2.0 * w;
    std::f64::consts::TAU / (STEPS_PER_PERIOD * fastest)
}
