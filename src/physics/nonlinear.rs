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
//! The 4-stage Gauss–Legendre collocation method (order 8, A-stable, symmetric,
//! symplectic). Symplectic Runge–Kutta methods conserve *every* quadratic
//! invariant of the ODE exactly (Cooper 1987), and this ODE has three:
//! |u|² (the cable length), Ω·u, and, for a uniform slew, the Jacobi integral
//! E_J = ½ l²|Ω|² + g l u_z − ½ ω² |(B + l u)_horizontal|², which is quadratic
//! in (u, Ω) and conserved by the ODE on all of ℝ⁶, not just on the sphere
//! (the Coriolis term does no work: it is perpendicular to u̇). So the cable
//! length and E_J are kept to round-off at any step size, with no projection
//! or clamping; the step only sets the phase accuracy. At order 8 and
//! [`STEPS_PER_PERIOD`] = 10 steps per period of the fastest natural motion,
//! the paper's crane is about 1e-8 m (of a 3 cm sway) from the converged
//! solution after 1000 s. The 3-stage method (order 6) needs 24 steps a period
//! for 4e-8 m, which costs more although its steps are cheaper.
//!
//! The implicit stage equations are solved to round-off by a block
//! Gauss–Seidel iteration that starts from the last two steps' stage
//! derivatives, extrapolated (`NonlinearModel::step`, `Predictor`). The stage
//! arithmetic runs on structure-of-arrays values (`Nodes`): plain loops over
//! the four nodes.
//!
//! Steps never straddle a jump of φ̈_e (the corners of a start–stop motion),
//! and [`NonlinearModel::advance_to`] lands exactly on the requested time, so
//! output grids are exact multiples of their dt whatever the step.

use super::frames;
use super::machine::{self, Kinematics, Motions};
use super::motion::SlewProfile;
use super::params::{ParamError, Params};
use super::{Sample, Work};
use glam::DVec3;
use std::fmt;

/// Steps per period of the fastest natural motion when choosing the default step.
const STEPS_PER_PERIOD: f64 = 10.0;
/// Most Gauss–Seidel sweeps of one step before it is split in two.
const MAX_ITERATIONS: usize = 40;
/// Most halvings of a step that does not converge.
const MAX_SPLITS: u32 = 16;
/// Most halvings of a general step ([`machine`]) that does not converge.
const MAX_SPLITS_GENERAL: u32 = 6;

/// Stages of the Gauss–Legendre method.
const S: usize = 4;
// Its Butcher tableau. The nodes c are the roots of the shifted Legendre
// polynomial P4(2c − 1), c = (1 ± √(3/7 ∓ (2/7)√(6/5)))/2; a_ij = ∫₀^{c_i} L_j
// and b_j = ∫₀¹ L_j, with L_j the Lagrange basis over c. Computed in 40-digit
// arithmetic and rounded to the nearest f64; `tests::tableau_has_order_8`
// checks them.
const C: [f64; S] = [
    0.06943184420297371,
    0.33000947820757187,
    0.6699905217924281,
    0.9305681557970263,
];
const A: [[f64; S]; S] = [
    [
        0.08696371128436346,
        -0.026604180084998794,
        0.012627462689404725,
        -0.0035551496857956833,
    ],
    [
        0.18811811749986806,
        0.16303628871563652,
        -0.027880428602470895,
        0.006735500594538156,
    ],
    [
        0.16719192197418878,
        0.35395300603374397,
        0.16303628871563652,
        -0.014190694931141144,
    ],
    [
        0.1774825722545226,
        0.31344511474186837,
        0.35267675751627187,
        0.08696371128436346,
    ],
];
const B: [f64; S] = [
    0.17392742256872692,
    0.32607257743127305,
    0.32607257743127305,
    0.17392742256872692,
];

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
    /// Stage derivatives of the last steps, for the first guess of the next one.
    predictor: Predictor,
    /// The same for a driven boom's stages (the general step).
    boom_predictor: Predictor,
    /// Sweeps the last step took: the next one runs all but the last two of
    /// them without testing for convergence.
    sweeps_hint: usize,
    /// The slew, the hoist and the trolley.
    motions: Motions,
    /// Run the general step of [`machine`] (a moving pivot or cable, drag)
    /// instead of the paper's.
    general: bool,
    /// Work done on the system since t = 0, J (∫ P dt, by the steps' own
    /// quadrature, power by power): on the payload for a prescribed slew, on
    /// boom and payload by the drive, friction, air, hoist and trolley for a
    /// driven one.
    work: Work,
    /// The system's energy at t = 0, J.
    energy0: f64,
    /// The boom driven through its inertia, if it is.
    driven: Option<machine::Driven>,
    /// Driven: the slew angle φ (rad), its rate φ̇ (rad/s), and the speed
    /// loop's integral of the rate error (rad).
    boom: [f64; 3],
    /// Driven: the angular impulse of the external torques since t = 0,
    /// N·m·s (∫ (M_d − M_f − m c (ρ × v)_z) dt), and the total angular
    /// momentum about the axis at t = 0, kg·m²/s.
    impulse: f64,
    momentum0: f64,
}

impl NonlinearModel {
    /// The model for `params`, started as in eq 19: the payload hangs at A_st
    /// at rest in the inertial frame, so its velocity relative to the boom is
    /// (φ̇_e(0) R, 0, 0).
    pub fn new(params: &Params) -> Result<Self, ParamError> {
        params.validate()?;
        let motions = Motions::new(params);
        let profile = motions.slew.clone();
        let driven = machine::Driven::new(params);
        let max_step = default_step(params, &motions);
        // A driven boom starts at rest (PHYSICS.md).
        let rate0 = if driven.is_some() {
            0.0
        } else {
            profile.state(0.0).rate
        };
        let cable = DVec3::new(0.0, 0.0, -1.0);
        // v = l Ω × u = (φ̇(0) R, 0, 0) with u = −ẑ needs Ω = (0, −φ̇(0) R / l, 0)
        // (moves start from rest: l̇ = Ṙ = 0 at t = 0).
        let spin = DVec3::new(0.0, -rate0 * params.radius / params.length, 0.0);
        let mut m = NonlinearModel {
            params: *params,
            breakpoints: motions.breakpoints(),
            profile,
            max_step,
            t: 0.0,
            cable,
            spin,
            steps: 0,
            predictor: Predictor::new(),
            boom_predictor: Predictor::new(),
            sweeps_hint: 0,
            general: !(motions.is_rigid() && params.drag == 0.0 && driven.is_none()),
            motions,
            work: Work::default(),
            energy0: 0.0,
            driven,
            boom: [0.0; 3],
            impulse: 0.0,
            momentum0: 0.0,
        };
        if let Some(d) = &m.driven {
            m.breakpoints.extend(d.reference.breakpoints());
            m.breakpoints.sort_by(f64::total_cmp);
            m.breakpoints.dedup();
        }
        (m.energy0, _, m.momentum0) = m.totals();
        Ok(m)
    }

    /// The kinematics now: the prescribed ones, with the driven boom's slew.
    fn kinematics_now(&self) -> Kinematics {
        let mut k = self.motions.at(self.t);
        if let Some(d) = &self.driven {
            let [angle, rate, integral] = self.boom;
            let torque = d.drive_torque(self.t, rate, integral) - d.friction_torque(rate);
            let p = &self.params;
            k.slew = super::motion::SlewState {
                angle,
                rate,
                accel: 0.0,
            };
            k.slew.accel = d.slew_accel(torque, &k, p.gravity, p.drag, self.cable, self.spin);
        }
        k
    }

    /// The system's energy and its kinetic part (J), and its angular
    /// momentum about the axis (kg·m²/s) now: the payload's, and the driven
    /// boom's ½Jφ̇² and Jφ̇.
    fn totals(&self) -> (f64, f64, f64) {
        let p = &self.params;
        let k = self.kinematics_now();
        let d = machine::dynamics(&k, p.gravity, p.drag, self.cable, self.spin);
        let mut kinetic = 0.5 * p.mass * d.inertial_velocity.length_squared();
        let potential = p.mass * (machine::energy_per_mass(p.gravity, &d) - kinetic / p.mass);
        let mut momentum = p.mass * machine::axial_momentum_per_mass(&d);
        if let Some(dr) = &self.driven {
            let j = dr.drive.inertia;
            kinetic += 0.5 * j * k.slew.rate * k.slew.rate;
            momentum += j * k.slew.rate;
        }
        (kinetic + potential, kinetic, momentum)
    }

    /// Driven: L − L(0) − ∫ (external torques) dt, kg·m²/s, the angular
    /// momentum balance's residual (`None` for a prescribed slew).
    pub fn momentum_residual(&self) -> Option<f64> {
        self.driven
            .as_ref()
            .map(|_| self.totals().2 - self.momentum0 - self.impulse)
    }

    /// The paper's eq 8 form of the total angular momentum next to the full
    /// one, kg·m²/s: J φ̇ + m (x1² + (R + y1)²) φ̇ against J φ̇ + m (ρ × v)_z.
    pub fn eq8_momenta(&self) -> (f64, f64) {
        let p = &self.params;
        let k = self.kinematics_now();
        let d = machine::dynamics(&k, p.gravity, p.drag, self.cable, self.spin);
        let j = self.driven.as_ref().map_or(0.0, |dr| dr.drive.inertia) * k.slew.rate;
        (
            j + p.mass * machine::paper_eq8_momentum(&d, k.slew.rate),
            j + p.mass * machine::axial_momentum_per_mass(&d),
        )
    }

    /// The model for `params` following `motions` instead of those of
    /// `params` (a boom held still: [`Motions::without_slew`]); on the
    /// general step.
    pub fn with_motions(params: &Params, motions: Motions) -> Result<Self, ParamError> {
        let mut m = Self::new(params)?;
        let rate0 = motions.at(0.0).slew.rate;
        m.spin = DVec3::new(0.0, -rate0 * params.radius / params.length, 0.0);
        m.breakpoints = motions.breakpoints();
        m.profile = motions.slew.clone();
        // A step no longer than these motions need (an operator's hoist may
        // shorten the cable below what `params` alone says).
        m.max_step = m.max_step.min(default_step(params, &motions));
        // A speed drive tracks the operator's command, if one gives it.
        m.driven = m.driven.take().map(|d| d.operated_by(&motions));
        m.motions = motions;
        m.general = true;
        (m.energy0, _, m.momentum0) = m.totals();
        Ok(m)
    }

    /// The model of an operated run: the crane of `params` following
    /// `motions` (an operator's track, [`Motions::operated`]), its step set
    /// for the operator's bounds ([`Motions::operator_bound`]) whatever the
    /// track, so that a run driven live ([`NonlinearModel::set_motions`] at
    /// each command) and its replay take the same steps.
    pub fn operated(params: &Params, motions: Motions) -> Result<Self, ParamError> {
        let step = default_step(params, &Motions::operator_bound(params));
        Ok(Self::with_motions(params, motions)?.with_max_step(step))
    }

    /// Replaces the motions from now on (an operator's new command, taken at
    /// the model's current time): the state, the step and the record stay.
    /// The new motions must agree with the old ones up to now.
    pub fn set_motions(&mut self, motions: Motions) {
        self.breakpoints = motions.breakpoints();
        self.driven = self.driven.take().map(|d| d.operated_by(&motions));
        self.profile = motions.slew.clone();
        self.motions = motions;
    }

    /// The model for `params` on the general step of [`machine`] even where
    /// the paper's step applies (to check one against the other).
    pub fn general(params: &Params) -> Result<Self, ParamError> {
        let mut m = Self::new(params)?;
        m.general = true;
        Ok(m)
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

    /// The slew, hoist and trolley motions of this run.
    pub fn motions(&self) -> &Motions {
        &self.motions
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
                self.predictor.reset();
                self.boom_predictor.reset();
            }
        }
        Ok(())
    }

    /// The state at the current time.
    pub fn sample(&self) -> Sample {
        let p = &self.params;
        let k = self.kinematics_now();
        let slew = k.slew;
        let d = machine::dynamics(&k, p.gravity, p.drag, self.cable, self.spin);
        let (l, r) = (k.length.value, k.radius.value);
        let payload_in_boom = frames::boom_from_cable(l, self.cable);
        let (velocity, tension) = if self.general {
            (d.velocity, d.tension)
        } else {
            // The paper's formulas, as they always were (eq 13, exact).
            let from_axis = frames::axis_from_boom(r, l, payload_in_boom);
            let velocity = l * self.spin.cross(self.cable);
            let applied =
                frames::applied_acceleration(p.gravity, slew.rate, slew.accel, from_axis, velocity);
            let tension = frames::tension_per_mass(self.cable, applied, velocity, l);
            (velocity, tension)
        };
        let (energy, kinetic, _) = self.totals();
        let drive_torque = match &self.driven {
            Some(dr) => dr.drive_torque(self.t, slew.rate, self.boom[2]),
            None => -d.cable_moment * p.mass,
        };
        Sample {
            t: self.t,
            slew_angle: slew.angle,
            slew_rate: slew.rate,
            payload_in_boom,
            velocity_in_boom: velocity,
            payload_in_world: frames::world_from_boom(slew.angle, r, l, payload_in_boom),
            tension_ratio: tension / p.gravity,
            jacobi: frames::jacobi_integral(p.gravity, slew.rate, d.from_axis, velocity),
            length: l,
            radius: r,
            slew_accel: slew.accel,
            drive_torque,
            energy,
            kinetic,
            work: Some(self.work),
            energy_residual: Some(energy - self.energy0 - self.work.net()),
        }
    }

    /// The kinematics of the run at time `t` (s): the prescribed motions
    /// (for a driven boom, its slew is the state's, at the current time only).
    pub fn kinematics(&self, t: f64) -> Kinematics {
        if self.driven.is_some() && t == self.t {
            self.kinematics_now()
        } else {
            self.motions.at(t)
        }
    }

    fn step_split(&mut self, t: f64, h: f64, depth: u32) -> Result<(), IntegrationError> {
        let done = if self.general {
            self.general_step(t, h)
        } else {
            self.step(t, h)
        };
        if done {
            return Ok(());
        }
        // The general step's iteration fails for other reasons than the step's
        // size more often (a drive that fights the cable): it gives up sooner.
        let most = if self.general {
            MAX_SPLITS_GENERAL
        } else {
            MAX_SPLITS
        };
        if depth >= most {
            return Err(IntegrationError { t });
        }
        self.predictor.reset();
        self.boom_predictor.reset();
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
    /// about as much as two plain fixed-point sweeps would: by about 100× at
    /// the default step.
    ///
    /// (Long: one step with its stage loops in place; split, the stage arrays
    /// would travel between functions in the hottest loop of the program.)
    fn step(&mut self, t: f64, h: f64) -> bool {
        let p = &self.params;
        let inv_l = 1.0 / p.length;
        let mut slew = SlewNodes {
            g_over_l: p.gravity * inv_l,
            r_over_l: p.radius * inv_l,
            ..SlewNodes::default()
        };
        let mut euler = false;
        for (i, c) in C.iter().enumerate() {
            let s = self.profile.state(t + c * h);
            slew.rate2[i] = s.rate * s.rate;
            slew.two_rate[i] = 2.0 * s.rate;
            slew.accel[i] = s.accel;
            euler |= s.accel != 0.0;
        }
        let (u0, w0) = (self.cable, self.spin);

        // First guess: the last two steps' stage derivatives extrapolated (see
        // `Predictor`), else f(t_i, y0) at every node.
        let mut untested = 0;
        let (mut zu, mut zw) = match self.predictor.guess(h) {
            Some(guess) => {
                untested = self.sweeps_hint.saturating_sub(2);
                guess
            }
            None => {
                let (u, w) = (Nodes::splat(u0), Nodes::splat(w0));
                let (mut fu, mut fw) = (Nodes::default(), Nodes::default());
                w.cross_into(&u, &mut fu);
                slew.spin_rate::<true>(&u, &w, &mut fw);
                (fu.combine(h), fw.combine(h))
            }
        };
        let (mut u, mut w) = (zu.offset(u0), zw.offset(w0));
        let (mut fu, mut fw) = (Nodes::default(), Nodes::default());

        let tol = 4.0 * f64::EPSILON * (1.0 + h * w0.abs().max_element());
        let mut prev_change = f64::INFINITY;
        let mut converged = false;
        for sweep in 0..MAX_ITERATIONS {
            // Cable stages from the current spin stages.
            w.cross_into(&u, &mut fu);
            let z = fu.combine(h);
            let change = if sweep < untested {
                0.0
            } else {
                z.max_abs_diff(&zu)
            };
            zu = z;
            u = zu.offset(u0);
            // Spin stages from the new cable stages.
            if euler {
                slew.spin_rate::<true>(&u, &w, &mut fw);
            } else {
                slew.spin_rate::<false>(&u, &w, &mut fw);
            }
            let z = fw.combine(h);
            if sweep >= untested {
                // Stop when this sweep's change of the cable stages, shrunk by
                // the observed rate of convergence, is below round-off (the next
                // sweep would change nothing), or when round-off stops further
                // progress. The spin stages follow the cable stages (a sweep
                // changes h·Z_w by a few per cent of what it changes Z_u), so
                // they are checked only then. The bar is strict: stopping with
                // a few ulp left measurably biases E_J, step after step.
                let rate = change / prev_change; // 0 on the first test: no estimate yet
                if (change <= tol
                    || (rate > 0.0 && rate < 0.5 && change * rate <= 0.1 * tol)
                    || (rate >= 1.0 && change < 1e3 * tol))
                    && h * z.max_abs_diff(&zw) <= change.max(tol)
                {
                    converged = true;
                    self.sweeps_hint = sweep + 1;
                    break;
                }
                prev_change = change;
            }
            zw = z;
            w = zw.offset(w0);
        }
        if !converged {
            return false;
        }
        let u1 = u0 + h * fu.weighted_sum(&B);
        let w1 = w0 + h * fw.weighted_sum(&B);
        if !(u1.is_finite() && w1.is_finite()) {
            return false;
        }
        self.cable = u1;
        self.spin = w1;
        self.steps += 1;
        self.predictor.push(h, &fu, &fw);
        self.work.slew += h * p.mass * slew.power(&u, &w, p.radius, p.length);
        true
    }

    /// One Gauss–Legendre step of the general equations of [`machine`] (a
    /// moving pivot, a changing cable, drag, a driven boom), by the same
    /// block Gauss–Seidel iteration as [`NonlinearModel::step`] (the cable
    /// stages, then the rest), from f(t_i, y0) at the nodes; the work (and
    /// for a driven boom the angular impulse) is integrated by the same
    /// quadrature. False if the stage equations did not converge.
    ///
    /// (Long: one step with its stage loops in place, as `step`.)
    fn general_step(&mut self, t: f64, h: f64) -> bool {
        let p = self.params;
        let driven = self.driven.clone();
        let prescribed: [Kinematics; S] = std::array::from_fn(|i| self.motions.at(t + C[i] * h));
        let (u0, w0, b0) = (self.cable, self.spin, self.boom);
        // Everything but u̇ at node i for the stage values (u, Ω, boom):
        // (Ω̇, boom rates, powers in the order of `Work`, external torque).
        let rest = |i: usize, u: DVec3, w: DVec3, boom: [f64; 3]| {
            let mut k = prescribed[i];
            let (mut drive, mut friction) = (0.0, 0.0);
            let ti = t + C[i] * h;
            if let Some(dr) = &driven {
                drive = dr.drive_torque(ti, boom[1], boom[2]);
                friction = dr.friction_torque(boom[1]);
                k.slew = super::motion::SlewState {
                    angle: boom[0],
                    rate: boom[1],
                    accel: 0.0,
                };
            }
            let d = match &driven {
                Some(dr) => {
                    let (d, accel) = dr.dynamics(drive - friction, &k, p.gravity, p.drag, u, w);
                    k.slew.accel = accel;
                    d
                }
                None => machine::dynamics(&k, p.gravity, p.drag, u, w),
            };
            let m = p.mass;
            let mut power = [
                m * d.slew_power,
                0.0,
                0.0,
                -m * d.drag_power,
                m * d.hoist_power,
                m * d.trolley_power,
            ];
            let (boom_rate, external) = match &driven {
                None => ([0.0; 3], 0.0),
                Some(dr) => {
                    // The cable's work on the payload and on the boom cancel:
                    // the drive and the friction act on the system instead.
                    let rate = k.slew.rate;
                    power[0] = 0.0;
                    power[1] = drive * rate;
                    power[2] = friction * rate;
                    let reference = dr.reference.state(ti).rate;
                    let drag_torque = -m * p.drag * machine::axial_momentum_per_mass(&d);
                    (
                        [rate, k.slew.accel, reference - rate],
                        drive - friction + drag_torque,
                    )
                }
            };
            (d.spin_rate, boom_rate, power, external)
        };
        let mut fu = [w0.cross(u0); S];
        let mut fw = [DVec3::ZERO; S];
        let mut fb = [[0.0; 3]; S];
        let mut fp = [[0.0; 6]; S];
        let mut fh = [0.0; S];
        // First guess: the last two steps' stage derivatives extrapolated, as
        // in `step` (the boom's by a predictor of its own), else f(t_i, y0).
        let guess = self.predictor.guess(h).zip(self.boom_predictor.guess(h));
        if guess.is_none() {
            for i in 0..S {
                (fw[i], fb[i], fp[i], fh[i]) = rest(i, u0, w0, b0);
            }
        }
        let combine = |f: &[DVec3; S]| -> [DVec3; S] {
            std::array::from_fn(|i| h * (0..S).map(|j| A[i][j] * f[j]).sum::<DVec3>())
        };
        let combine_boom = |f: &[[f64; 3]; S]| -> [[f64; 3]; S] {
            std::array::from_fn(|i| {
                std::array::from_fn(|c| h * (0..S).map(|j| A[i][j] * f[j][c]).sum::<f64>())
            })
        };
        let max_diff = |a: &[DVec3; S], b: &[DVec3; S]| {
            (0..S).fold(0.0_f64, |m, i| m.max((a[i] - b[i]).abs().max_element()))
        };
        let (mut zu, mut zw, mut zb) = match guess {
            Some(((gu, gw), (gb, _))) => (gu.to_vecs(), gw.to_vecs(), gb.to_boom()),
            None => (combine(&fu), combine(&fw), combine_boom(&fb)),
        };
        let tol = 4.0 * f64::EPSILON * (1.0 + h * w0.abs().max_element());
        let mut prev_change = f64::INFINITY;
        let mut prev_boom = f64::INFINITY;
        let mut converged = false;
        for sweep in 0..2 * MAX_ITERATIONS {
            let w: [DVec3; S] = std::array::from_fn(|i| w0 + zw[i]);
            let u: [DVec3; S] = std::array::from_fn(|i| u0 + zu[i]);
            fu = std::array::from_fn(|i| w[i].cross(u[i]));
            let z = combine(&fu);
            let change = max_diff(&z, &zu);
            zu = z;
            for i in 0..S {
                let boom = std::array::from_fn(|c| b0[c] + zb[i][c]);
                (fw[i], fb[i], fp[i], fh[i]) = rest(i, u0 + zu[i], w[i], boom);
            }
            let z = combine(&fw);
            let zbn = combine_boom(&fb);
            let boom_change = (0..S)
                .flat_map(|i| (0..3).map(move |c| (i, c)))
                .fold(0.0_f64, |m, (i, c)| m.max((zbn[i][c] - zb[i][c]).abs()));
            let spin_change = h * max_diff(&z, &zw);
            zw = z;
            zb = zbn;
            let rate_of = change / prev_change;
            // The boom's stages converge to round-off, or stop improving there
            // (a drive whose torques nearly cancel leaves a floor of their size).
            let boom_done = boom_change <= 1e3 * tol * (1.0 + boom_scale(&b0, &zb))
                || (sweep > 2 && boom_change >= 0.5 * prev_boom);
            if (change <= tol
                || (rate_of > 0.0 && rate_of < 0.5 && change * rate_of <= 0.1 * tol)
                || (rate_of >= 1.0 && change < 1e3 * tol))
                && spin_change <= change.max(tol)
                && boom_done
            {
                converged = true;
                break;
            }
            prev_change = change;
            prev_boom = boom_change;
        }
        if !converged {
            return false;
        }
        let sum = |f: &[DVec3; S]| (0..S).map(|i| B[i] * f[i]).sum::<DVec3>();
        let quad = |f: &[f64; S]| h * (0..S).map(|i| B[i] * f[i]).sum::<f64>();
        let u1 = u0 + h * sum(&fu);
        let w1 = w0 + h * sum(&fw);
        let b1: [f64; 3] =
            std::array::from_fn(|c| b0[c] + h * (0..S).map(|i| B[i] * fb[i][c]).sum::<f64>());
        let work: [f64; 6] =
            std::array::from_fn(|c| h * (0..S).map(|i| B[i] * fp[i][c]).sum::<f64>());
        let impulse = quad(&fh);
        if !(u1.is_finite()
            && w1.is_finite()
            && work.iter().all(|v| v.is_finite())
            && b1.iter().all(|v| v.is_finite()))
        {
            return false;
        }
        self.cable = u1;
        self.spin = w1;
        self.boom = b1;
        let mut ledger = self.work.as_array();
        for (sum, w) in ledger.iter_mut().zip(work) {
            *sum += w;
        }
        self.work = Work::from_array(ledger);
        self.predictor
            .push(h, &Nodes::from_vecs(&fu), &Nodes::from_vecs(&fw));
        let fb = Nodes::from_boom(&fb);
        self.boom_predictor.push(h, &fb, &fb);
        self.impulse += impulse;
        self.steps += 1;
        true
    }
}

/// The size of a driven boom's state and its stage increments (rad, rad/s),
/// against which their convergence is judged.
fn boom_scale(b0: &[f64; 3], zb: &[[f64; 3]; S]) -> f64 {
    let mut m: f64 = 0.0;
    for c in 0..3 {
        let stages = zb.iter().fold(0.0_f64, |a, z| a.max(z[c].abs()));
        m = m.max(b0[c].abs() + stages);
    }
    m
}

/// Values of one vector at the [`S`] nodes of a step, by component (`x[i]` is
/// the x component at node i), so that the stage arithmetic is plain loops
/// over the nodes.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Nodes {
    x: [f64; S],
    y: [f64; S],
    z: [f64; S],
}

impl Nodes {
    fn from_vecs(v: &[DVec3; S]) -> Self {
        Nodes {
            x: std::array::from_fn(|i| v[i].x),
            y: std::array::from_fn(|i| v[i].y),
            z: std::array::from_fn(|i| v[i].z),
        }
    }

    fn to_vecs(self) -> [DVec3; S] {
        std::array::from_fn(|i| DVec3::new(self.x[i], self.y[i], self.z[i]))
    }

    /// A driven boom's (φ, φ̇, integral) at the nodes.
    fn from_boom(b: &[[f64; 3]; S]) -> Self {
        Nodes {
            x: std::array::from_fn(|i| b[i][0]),
            y: std::array::from_fn(|i| b[i][1]),
            z: std::array::from_fn(|i| b[i][2]),
        }
    }

    fn to_boom(self) -> [[f64; 3]; S] {
        std::array::from_fn(|i| [self.x[i], self.y[i], self.z[i]])
    }

    fn splat(v: DVec3) -> Self {
        Nodes {
            x: [v.x; S],
            y: [v.y; S],
            z: [v.z; S],
        }
    }

    /// y0 + self at every node.
    #[inline(always)]
    fn offset(&self, y0: DVec3) -> Self {
        let mut out = *self;
        for i in 0..S {
            out.x[i] += y0.x;
            out.y[i] += y0.y;
            out.z[i] += y0.z;
        }
        out
    }

    /// The stage increments Z_i = h Σ_j a_ij f_j from the stage derivatives `self`.
    #[inline(always)]
    fn combine(&self, h: f64) -> Self {
        let mut out = Nodes::default();
        for (i, row) in A.iter().enumerate() {
            let [a0, a1, a2, a3] = row.map(|a| h * a);
            out.x[i] = a0 * self.x[0] + a1 * self.x[1] + a2 * self.x[2] + a3 * self.x[3];
            out.y[i] = a0 * self.y[0] + a1 * self.y[1] + a2 * self.y[2] + a3 * self.y[3];
            out.z[i] = a0 * self.z[0] + a1 * self.z[1] + a2 * self.z[2] + a3 * self.z[3];
        }
        out
    }

    /// Σ_i weights_i v_i.
    #[inline(always)]
    fn weighted_sum(&self, weights: &[f64; S]) -> DVec3 {
        let [b0, b1, b2, b3] = *weights;
        DVec3::new(
            b0 * self.x[0] + b1 * self.x[1] + b2 * self.x[2] + b3 * self.x[3],
            b0 * self.y[0] + b1 * self.y[1] + b2 * self.y[2] + b3 * self.y[3],
            b0 * self.z[0] + b1 * self.z[1] + b2 * self.z[2] + b3 * self.z[3],
        )
    }

    /// self × rhs at every node.
    #[inline(always)]
    fn cross_into(&self, rhs: &Nodes, out: &mut Nodes) {
        for i in 0..S {
            out.x[i] = self.y[i] * rhs.z[i] - self.z[i] * rhs.y[i];
            out.y[i] = self.z[i] * rhs.x[i] - self.x[i] * rhs.z[i];
            out.z[i] = self.x[i] * rhs.y[i] - self.y[i] * rhs.x[i];
        }
    }

    /// The largest |self − other| over nodes and components.
    #[inline(always)]
    fn max_abs_diff(&self, other: &Nodes) -> f64 {
        // Not `f64::max`, which spends instructions on NaN: a NaN here shows up
        // in the step's result, which is checked.
        let mut m: f64 = 0.0;
        for i in 0..S {
            for d in [
                self.x[i] - other.x[i],
                self.y[i] - other.y[i],
                self.z[i] - other.z[i],
            ] {
                let d = d.abs();
                m = if d > m { d } else { m };
            }
        }
        m
    }
}

/// The slew at the nodes of a step, and the crane per unit cable length.
#[derive(Debug, Clone, Copy, Default)]
struct SlewNodes {
    /// φ̇², rad²/s².
    rate2: [f64; S],
    /// 2 φ̇, rad/s.
    two_rate: [f64; S],
    /// φ̈, rad/s².
    accel: [f64; S],
    /// g / l, 1/s².
    g_over_l: f64,
    /// R / l.
    r_over_l: f64,
}

impl SlewNodes {
    /// Σ b_i P_i/m at the stage values: the power the cable puts into the
    /// payload per unit mass, −M_cable φ̇ / m = R N u_x φ̇ / m (a rigid crane
    /// without drag; [`machine::dynamics`] in general), N/m = u·a + l|Ω × u|².
    fn power(&self, u: &Nodes, w: &Nodes, radius: f64, length: f64) -> f64 {
        let g = self.g_over_l * length;
        let mut sum = 0.0;
        for (i, b) in B.iter().enumerate() {
            let c = DVec3::new(u.x[i], u.y[i], u.z[i]);
            let udot = DVec3::new(w.x[i], w.y[i], w.z[i]).cross(c);
            let rate = 0.5 * self.two_rate[i];
            let from_axis = DVec3::new(0.0, radius, 0.0) + length * c;
            let velocity = length * udot;
            let a = frames::applied_acceleration(g, rate, self.accel[i], from_axis, velocity);
            let tension = frames::tension_per_mass(c, a, velocity, length);
            sum += b * radius * tension * c.x * rate;
        }
        sum
    }

    /// Ω̇ = u × a / l at every node, with a the applied acceleration of
    /// [`frames::applied_acceleration`] and v / l = Ω × u. Written out with two
    /// identities that hold for every u and Ω (not only on the sphere):
    /// u × (u_x, u_y, 0) = −u_z (u × ẑ), and, since u · (Ω × u) = 0, the
    /// Coriolis term u × (−2φ̇ ẑ × v) / l = 2φ̇ u_z (Ω × u). So
    ///
    /// ```text
    /// Ω̇ = (g/l + φ̇² u_z)(−u_y, u_x, 0) + φ̇² R/l (−u_z, 0, u_x) + 2φ̇ u_z (Ω × u)
    ///      + φ̈ (u_x u_z, u_z (R/l + u_y), −u_x² − u_y (R/l + u_y)),
    /// ```
    ///
    /// about half the arithmetic of forming a and crossing it with u.
    /// `EULER` keeps the φ̈ term (false where φ̈ = 0 at every node).
    #[inline(always)]
    fn spin_rate<const EULER: bool>(&self, u: &Nodes, w: &Nodes, out: &mut Nodes) {
        for i in 0..S {
            let (ux, uy, uz) = (u.x[i], u.y[i], u.z[i]);
            let vx = w.y[i] * uz - w.z[i] * uy;
            let vy = w.z[i] * ux - w.x[i] * uz;
            let vz = w.x[i] * uy - w.y[i] * ux;
            let s = self.g_over_l + self.rate2[i] * uz;
            let c = self.rate2[i] * self.r_over_l;
            let q = self.two_rate[i] * uz;
            let mut fx = q * vx - s * uy - c * uz;
            let mut fy = q * vy + s * ux;
            let mut fz = q * vz + c * ux;
            if EULER {
                let e = self.accel[i];
                let radial = self.r_over_l + uy;
                fx += e * (ux * uz);
                fy += e * (uz * radial);
                fz -= e * (ux * ux + uy * radial);
            }
            out.x[i] = fx;
            out.y[i] = fy;
            out.z[i] = fz;
        }
    }
}

/// The first guess for a step's stage increments: the stage derivatives of the
/// last two steps (when they had the same size) on the degree-7 polynomial
/// through their eight nodes, evaluated at the new step's nodes and turned into
/// increments, Z_i = h Σ_k a_ik f(1 + c_k). At the default step this starts the
/// iteration about 50× nearer its answer than f(t_i, y0) does, which saves one
/// or two sweeps. (Going a third step back made the 3-stage method's guess
/// worse: the stage values carry an error pattern of their own, step after
/// step, which a higher degree amplifies.)
#[derive(Debug, Clone)]
struct Predictor {
    /// Stage derivatives by block (cable, spin) and component: the older
    /// step's nodes, then the last step's.
    history: [[[f64; 2 * S]; 3]; 2],
    /// How many steps of size `h` `history` holds (0, 1 or 2).
    len: usize,
    /// Step size, s.
    h: f64,
    /// `weights[i][j]` = h Σ_k a_ik L_j(1 + c_k): the increment at node i from
    /// history node j (L_j the Lagrange basis over the nodes c − 1 and c, in
    /// units of h from the start of the last step).
    weights: [[f64; 2 * S]; S],
}

impl Predictor {
    fn new() -> Self {
        Predictor {
            history: [[[0.0; 2 * S]; 3]; 2],
            len: 0,
            h: 0.0,
            weights: [[0.0; 2 * S]; S],
        }
    }

    /// Forgets the history (at a corner of the slewing motion, or a split step).
    fn reset(&mut self) {
        self.len = 0;
    }

    /// Whether `h` is this history's step size (the steps of one interval
    /// differ by round-off only).
    fn same_step(&self, h: f64) -> bool {
        (h - self.h).abs() <= 1e-6 * h
    }

    /// Records the stage derivatives of a step of size `h`.
    fn push(&mut self, h: f64, fu: &Nodes, fw: &Nodes) {
        if !self.same_step(h) {
            self.len = 0;
            self.h = h;
            self.weights = extrapolation_weights(h);
        }
        for (block, f) in self.history.iter_mut().zip([fu, fw]) {
            for (hist, new) in block.iter_mut().zip([&f.x, &f.y, &f.z]) {
                hist.copy_within(S..2 * S, 0);
                hist[S..2 * S].copy_from_slice(new);
            }
        }
        self.len = (self.len + 1).min(2);
    }

    /// (Z_u, Z_w) for a step of size `h`, if two steps of that size came before.
    #[inline(always)]
    fn guess(&self, h: f64) -> Option<(Nodes, Nodes)> {
        if self.len < 2 || !self.same_step(h) {
            return None;
        }
        let mut out = [Nodes::default(); 2];
        for (o, block) in out.iter_mut().zip(&self.history) {
            for (i, w) in self.weights.iter().enumerate() {
                let dot = |v: &[f64; 2 * S]| -> f64 { w.iter().zip(v).map(|(a, b)| a * b).sum() };
                o.x[i] = dot(&block[0]);
                o.y[i] = dot(&block[1]);
                o.z[i] = dot(&block[2]);
            }
        }
        Some((out[0], out[1]))
    }
}

/// See [`Predictor::weights`].
fn extrapolation_weights(h: f64) -> [[f64; 2 * S]; S] {
    let nodes: [f64; 2 * S] = std::array::from_fn(|j| if j < S { C[j] - 1.0 } else { C[j - S] });
    let basis = |j: usize, x: f64| -> f64 {
        (0..2 * S)
            .filter(|&m| m != j)
            .map(|m| (x - nodes[m]) / (nodes[j] - nodes[m]))
            .product()
    };
    std::array::from_fn(|i| {
        std::array::from_fn(|j| h * (0..S).map(|k| A[i][k] * basis(j, 1.0 + C[k])).sum::<f64>())
    })
}

/// The default largest step, s: [`STEPS_PER_PERIOD`] steps per
/// [`fastest_period`].
pub fn default_step(params: &Params, motions: &Motions) -> f64 {
    fastest_period(params, motions) / STEPS_PER_PERIOD
}

/// The period of the fastest motion the pendulum can have, s: 2π over
/// √(a_max / l) + 2 φ̇_max + v_max / l, with a_max bounding gravity plus the
/// centrifugal and Euler accelerations at the payload, and v_max = φ̇_max (R + l)
/// bounding its speed relative to the boom (for a uniform slew this follows
/// from the Jacobi integral, E_J(0) = −g l).
///
/// With hoisting and trolley travel the shortest cable and the largest
/// radius count, the moves' accelerations join a_max and their rates v_max
/// (and twice the hoist rate over l, the rate the cable's own speed turns
/// it at), and drag adds its rate c.
pub fn fastest_period(params: &Params, motions: &Motions) -> f64 {
    let profile = &motions.slew;
    let (l, l_max, r, move_rate, move_accel) = motions.extremes();
    // A driven boom: its rate is bounded by the faster of the reference and
    // the motor's no-load rate.
    let w = params.drive.map_or(profile.peak_rate(), |d| {
        profile.peak_rate().max(d.no_load_rate)
    });
    let reach = r + l_max;
    let a_max = params.gravity + w * w * reach + profile.peak_accel() * reach + move_accel;
    let v_max = w * reach + move_rate;
    // A driven boom's own rate: friction, the motor's slope and the speed
    // loop over the inertia they act on (J + m R²).
    let drive_rate = params.drive.map_or(0.0, |d| d.stiffness(params.mass, r));
    let fastest =
        (a_max / l).sqrt() + 2.0 * w + (v_max + 2.0 * move_rate) / l + params.drag + drive_rate;
    std::f64::consts::TAU / fastest
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The simplifying conditions B(8), C(4) and D(4), which give order 8, and
    /// the nodes as roots of the shifted Legendre polynomial.
    #[test]
    fn tableau_has_order_8() {
        let close = |a: f64, b: f64, what: &str| {
            assert!((a - b).abs() < 2e-16, "{what}: {a} vs {b}");
        };
        for k in 1..=8 {
            let sum: f64 = (0..S).map(|j| B[j] * C[j].powi(k - 1)).sum();
            close(sum, 1.0 / k as f64, &format!("B({k})"));
        }
        for i in 0..S {
            for k in 1..=4 {
                let sum: f64 = (0..S).map(|j| A[i][j] * C[j].powi(k - 1)).sum();
                close(sum, C[i].powi(k) / k as f64, &format!("C({k}), row {i}"));
            }
        }
        for j in 0..S {
            for k in 1..=4 {
                let sum: f64 = (0..S).map(|i| B[i] * C[i].powi(k - 1) * A[i][j]).sum();
                let want = B[j] * (1.0 - C[j].powi(k)) / k as f64;
                close(sum, want, &format!("D({k}), column {j}"));
            }
        }
        for c in C {
            let p4 = (((70.0 * c - 140.0) * c + 90.0) * c - 20.0) * c + 1.0;
            assert!(p4.abs() < 1e-14, "P4*({c}) = {p4}");
        }
    }

    /// The written-out Ω̇ of `SlewNodes::spin_rate` against u × a / l formed
    /// from `frames::applied_acceleration`, at vectors off the sphere.
    #[test]
    fn spin_rate_matches_the_applied_acceleration() {
        let (g, radius, length) = (9.81, 0.492, 0.825);
        let cases = [
            (
                DVec3::new(0.1, -0.2, -0.97),
                DVec3::new(0.3, -0.15, 0.05),
                0.21,
                0.0,
            ),
            (
                DVec3::new(-0.6, 0.5, -0.4),
                DVec3::new(-1.2, 0.7, 2.0),
                1.7,
                0.35,
            ),
            (
                DVec3::new(1.3, 0.2, 0.4),
                DVec3::new(0.0, 0.0, -3.0),
                -0.8,
                -2.5,
            ),
        ];
        for (u, w, rate, accel) in cases {
            let slew = SlewNodes {
                rate2: [rate * rate; S],
                two_rate: [2.0 * rate; S],
                accel: [accel; S],
                g_over_l: g / length,
                r_over_l: radius / length,
            };
            let mut out = Nodes::default();
            slew.spin_rate::<true>(&Nodes::splat(u), &Nodes::splat(w), &mut out);
            let from_axis = DVec3::new(length * u.x, radius + length * u.y, length * u.z);
            let velocity = length * w.cross(u);
            let a = frames::applied_acceleration(g, rate, accel, from_axis, velocity);
            let want = u.cross(a) / length;
            for i in 0..S {
                let got = DVec3::new(out.x[i], out.y[i], out.z[i]);
                assert!(
                    (got - want).length() < 1e-13 * (1.0 + want.length()),
                    "u {u}, Ω {w}: {got} vs {want}"
                );
            }
            if accel == 0.0 {
                let mut without = Nodes::default();
                slew.spin_rate::<false>(&Nodes::splat(u), &Nodes::splat(w), &mut without);
                assert_eq!(without, out);
            }
        }
    }

    /// Stage derivatives that are polynomials of degree 7 in time are
    /// extrapolated exactly, and turned into increments h Σ a_ik f(t_k).
    #[test]
    fn predictor_is_exact_for_degree_7() {
        let h = 0.13;
        let poly = |k: usize, t: f64| -> f64 {
            let coeffs = [
                0.3 + k as f64,
                -1.1,
                0.7,
                2.0 - k as f64,
                -0.4,
                0.25,
                -0.9,
                0.6,
            ];
            coeffs.iter().rev().fold(0.0, |acc, c| acc * t + c)
        };
        let derivatives = |start: f64| {
            let at = |k: usize| std::array::from_fn(|i| poly(k, start + C[i] * h));
            (
                Nodes {
                    x: at(0),
                    y: at(1),
                    z: at(2),
                },
                Nodes {
                    x: at(3),
                    y: at(4),
                    z: at(5),
                },
            )
        };
        let mut predictor = Predictor::new();
        assert!(predictor.guess(h).is_none());
        for start in [-h, 0.0] {
            let (fu, fw) = derivatives(start);
            predictor.push(h, &fu, &fw);
        }
        let (zu, zw) = predictor.guess(h).expect("two steps of size h");
        let (fu, fw) = derivatives(h);
        for (got, want) in [(zu, fu.combine(h)), (zw, fw.combine(h))] {
            assert!(got.max_abs_diff(&want) < 1e-12, "{got:?} vs {want:?}");
        }
        assert!(predictor.guess(0.5 * h).is_none(), "another step size");
        predictor.reset();
        assert!(predictor.guess(h).is_none(), "after a reset");
    }
}
