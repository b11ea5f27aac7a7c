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
//! 24 steps per natural period is about 1e-6 rad after 1000 s (4e-8 m of a 3 cm sway). The implicit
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
const STEPS_PER_PERIOD: f64 = 24.0;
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
    /// See [`extrapolation_weights`].
    extrapolate: [[f64; 3]; 3],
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
            extrapolate: extrapolation_weights(),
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
            // Equal steps of at most max_step (a hair over, from round-off in the
            // caller's i·dt, is still one step).
            let n = ((segment_end - t0) / self.max_step * (1.0 - 1e-9))
                .ceil()
                .max(1.0);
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
    ///
    /// The stage equations Z_i = h Σ_j a_ij f(y0 + Z_j) are solved by a block
    /// Gauss–Seidel iteration: the cable stages are updated first and their new
    /// values used at once for the spin stages. The coupling is nearly two-block
    /// (u̇ depends mainly on Ω, Ω̇ mainly on u), so each sweep shrinks the error
    /// about as much as two plain fixed-point sweeps would.
    fn step(&mut self, t: f64, h: f64) -> bool {
        let p = &self.params;
        let inv_l = 1.0 / p.length;
        let (g_over_l, r_over_l) = (p.gravity * inv_l, p.radius * inv_l);
        // Per stage: φ̇², 2φ̇, φ̈.
        let slew = [0, 1, 2].map(|i| {
            let s = self.profile.state(t + C[i] * h);
            (s.rate * s.rate, 2.0 * s.rate, s.accel)
        });
        let ha = A.map(|row| row.map(|a| a * h));
        let (u0, w0) = (self.cable, self.spin);

        // Spin derivative u × a / l, with the applied acceleration a of
        // frames::applied_acceleration divided by l (positions per unit length).
        let spin_rate = |i: usize, u: DVec3, w: DVec3| -> DVec3 {
            let (rate2, two_rate, accel) = slew[i];
            let v = w.cross(u); // velocity / l
            let radial = r_over_l + u.y;
            let a = DVec3::new(
                rate2 * u.x + accel * radial + two_rate * v.y,
                rate2 * radial - accel * u.x - two_rate * v.x,
                -g_over_l,
            );
            u.cross(a)
        };

        // First guess: the previous step's stage derivatives extrapolated along
        // their collocation polynomial (same step size), else f(y0) at every stage.
        let (mut fu, mut fw) = match self.last_stages {
            Some((h_prev, s)) if (h_prev - h).abs() <= 1e-12 * h => {
                let e = &self.extrapolate;
                let pick = |k: usize| {
                    [0, 1, 2].map(|i| e[i][0] * s[k] + e[i][1] * s[k + 2] + e[i][2] * s[k + 4])
                };
                (pick(0), pick(1))
            }
            _ => ([w0.cross(u0); 3], [spin_rate(1, u0, w0); 3]),
        };
        let combine =
            |f: &[DVec3; 3], i: usize| ha[i][0] * f[0] + ha[i][1] * f[1] + ha[i][2] * f[2];
        let mut zw = [0, 1, 2].map(|i| combine(&fw, i));
        let mut zu = [0, 1, 2].map(|i| combine(&fu, i));

        let tol = 4.0 * f64::EPSILON * (1.0 + h * w0.abs().max_element());
        let mut prev_change = f64::INFINITY;
        let mut converged = false;
        for _ in 0..MAX_ITERATIONS {
            let mut change: f64 = 0.0;
            // Cable stages from the current spin stages.
            // (An index loop here: `[0, 1, 2].map(..)` measured 1.5× slower.)
            for (i, f) in fu.iter_mut().enumerate() {
                *f = (w0 + zw[i]).cross(u0 + zu[i]);
            }
            for (i, zu) in zu.iter_mut().enumerate() {
                let z = combine(&fu, i);
                change = change.max((z - *zu).abs().max_element());
                *zu = z;
            }
            // Spin stages from the new cable stages.
            // (An index loop here: `[0, 1, 2].map(..)` measured 1.5× slower.)
            for (i, f) in fw.iter_mut().enumerate() {
                *f = spin_rate(i, u0 + zu[i], w0 + zw[i]);
            }
            for (i, zw) in zw.iter_mut().enumerate() {
                let z = combine(&fw, i);
                change = change.max(h * (z - *zw).abs().max_element());
                *zw = z;
            }
            // Stop when this sweep's change, shrunk by the observed rate of
            // convergence, is below round-off (the next sweep would change
            // nothing), or when round-off stops further progress.
            let rate = change / prev_change; // 0 on the first sweep: no estimate yet
            if change <= tol
                || (rate > 0.0 && rate < 0.5 && change * rate <= 0.1 * tol)
                || (rate >= 1.0 && change < 1e3 * tol)
            {
                converged = true;
                break;
            }
            prev_change = change;
        }
        if !converged {
            return false;
        }
        let u1 = u0 + h * (B[0] * fu[0] + B[1] * fu[1] + B[2] * fu[2]);
        let w1 = w0 + h * (B[0] * fw[0] + B[1] * fw[1] + B[2] * fw[2]);
        if !(u1.is_finite() && w1.is_finite()) {
            return false;
        }
        self.cable = u1;
        self.spin = w1;
        self.steps += 1;
        self.last_stages = Some((h, [fu[0], fw[0], fu[1], fw[1], fu[2], fw[2]]));
        true
    }
}

/// Weights that extrapolate values at the nodes c_j of one step to the nodes
/// 1 + c_i of the next (the Lagrange basis of the collocation polynomial's
/// derivative, degree 2): `w[i][j] = L_j(1 + c_i)`.
fn extrapolation_weights() -> [[f64; 3]; 3] {
    let basis = |j: usize, x: f64| {
        (0..3)
            .filter(|&m| m != j)
            .map(|m| (x - C[m]) / (C[j] - C[m]))
            .product::<f64>()
    };
    [0, 1, 2].map(|i| [0, 1, 2].map(|j| basis(j, 1.0 + C[i])))
}

/// The default largest step, s: [`STEPS_PER_PERIOD`] steps per period of the
/// fastest motion the pendulum can have: √(a_max / l) + 2 φ̇_max + v_max / l,
/// with a_max bounding gravity plus the centrifugal and Euler accelerations at
/// the payload, and v_max = φ̇_max (R + l) bounding its speed relative to the
/// boom (for a uniform slew this follows from the Jacobi integral, E_J(0) = −g l).
pub fn default_step(params: &Params, profile: &SlewProfile) -> f64 {
    let w = profile.peak_rate();
    let reach = params.radius + params.length;
    let a_max = params.gravity + w * w * reach + profile.peak_accel() * reach;
    let v_max = w * reach;
    let fastest = (a_max / params.length).sqrt() + 2.0 * w + v_max / params.length;
    std::f64::consts::TAU / (STEPS_PER_PERIOD * fastest)
}
