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
//! [`super::step_size::STEPS_PER_PERIOD`] = 10 steps per period of the fastest natural motion,
//! the paper's crane is about 1e-8 m (of a 3 cm sway) from the converged
//! solution after 1000 s. The 3-stage method (order 6) needs 24 steps a period
//! for 4e-8 m, which costs more although its steps are cheaper.
//!
//! The implicit stage equations are solved to round-off by a block
//! Gauss–Seidel iteration that starts from the last two steps' stage
//! derivatives, extrapolated ([`super::paper_step`],
//! [`super::gauss_legendre::Predictor`]). The stage arithmetic runs on
//! structure-of-arrays values ([`super::gauss_legendre::Nodes`]): plain
//! loops over the four nodes. The general equations of
//! [`super::dynamics`] have their own step ([`super::general_step`]); the
//! default step is [`super::step_size`]'s.
//!
//! The layers: [`super::gauss_legendre`] (the method) ← the two steps ←
//! this model (state, step sequencing, corners, sampling).
//!
//! Steps never straddle a jump of φ̈_e (the corners of a start–stop motion),
//! and [`ExactModel::advance_to`] lands exactly on the requested time, so
//! output grids are exact multiples of their dt whatever the step.

use super::air::AirField;
use super::control::{self, AxisState, ControlInput, ControlLoop, Controller, Measured};
use super::dynamics::{self, Driven};
use super::frames;
use super::gauss_legendre::Predictor;
use super::general_step::{self, GeneralSolver, GeneralState};
use super::hook::{self, Rigging};
use super::kinematics::{Kinematics, MoveState};
use super::lqr::HookModel;
use super::motions::{Motions, OperatorError, SlewProfile};
use super::operator::{Axis, Command};
use super::paper_step;
use super::params::{Control, ControllerKind, ParamError, Params};
use super::sample::{Sample, Work};
use super::step_size::{default_step, transient_rate, RAMP_START, SWAY_RADIANS_PER_STEP};
use glam::DVec3;
use std::fmt;
use std::sync::Arc;

/// Most halvings of a step that does not converge.
const MAX_SPLITS: u32 = 40;

/// The largest miss of a general step's energy balance that is taken
/// ([`ExactModel::balance_miss`]), relative to the energy's scale: a
/// hundred times the misses of converged steps on smooth motion, five
/// decades above the round-off of the energies, and small enough that the
/// ledger of 600 s keeps to 1e-9 of m g l.
const BALANCE_MISS: f64 = 1e-11;

/// What [`ExactModel::checkpoint`] keeps: (u, Ω, rigging u2 and Ω2, boom,
/// work, impulse, steps).
type Checkpoint = (DVec3, DVec3, [DVec3; 2], [f64; 3], Work, f64, u64);
/// A general step whose predictor missed by more than this many times its
/// recent misses is checked by step doubling ([`ExactModel::resolve`]): on
/// smooth motion the misses scale as (h ω)⁸ and vary by a few times from
/// step to step; where a drive's torque turns within a step they jump by
/// thousands.
const SURPRISING: f64 = 30.0;
/// Step doubling accepts where a step and its two halves agree to this.
const RESOLVED: f64 = 1e-10;
/// Most levels of step doubling (a step down to 1/32 of itself).
const MAX_REFINE: u32 = 10;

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
pub struct ExactModel {
    params: Params,
    breakpoints: Vec<f64>,
    max_step: f64,
    t: f64,
    cable: DVec3,
    spin: DVec3,
    /// With a hook block: the rigging's unit vector u2 (hook → payload) and
    /// its angular velocity Ω2, boom axes (`cable`, `spin` are then the
    /// hoist cable's, tip → hook).
    rigging: DVec3,
    rigging_spin: DVec3,
    /// The hook block and the rigging, if there is one.
    rig: Option<Rigging>,
    /// The wind on the payload.
    air: AirField,
    steps: u64,
    /// Stage derivatives of the last steps, for the first guess of the
    /// next one (the paper's step).
    predictor: Predictor,
    /// The general step's stage solver (its predictor, Jacobian, LU and
    /// counters).
    solver: GeneralSolver,
    /// The predictor's recent misses on this run's smooth motion (an
    /// average; infinite before the first), against which a surprising step
    /// is judged.
    typical_surprise: f64,
    /// A stiff drive's decay rate (1/s) when the step steps over it
    /// ([`transient_rate`]): the steps after t = 0 and each corner ramp up
    /// from its time constant.
    transient: Option<f64>,
    /// The next ramp step, s (infinite when not ramping), and the corner
    /// the ramp started from.
    ramp: f64,
    ramp_from: Option<f64>,
    /// The most the sway may turn in one step, rad: [`SWAY_RADIANS_PER_STEP`]
    /// (times the ratio of the step the caller set to the default, so that
    /// a finer run is finer here too).
    /// The default step bounds the sway's rate a priori; a sway pumped
    /// beyond that bound (a swinging load hoisted in: its speed relative to
    /// the tip grows as the cable shortens) shortens the steps to this
    /// ([`ExactModel::sway_step`]).
    sway_limit: f64,
    /// The corner the stage predictors were last forgotten at (s): a step
    /// from a corner starts without the history of the motion before it.
    reset_at: Option<f64>,
    /// Sweeps the last step took: the next one runs all but the last two of
    /// them without testing for convergence.
    sweeps_hint: usize,
    /// The slew, the hoist and the trolley.
    motions: Motions,
    /// Run the general step of [`super::dynamics`] (a moving pivot or cable, drag)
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
    driven: Option<Driven>,
    /// Driven: the slew angle φ (rad), its rate φ̇ (rad/s), and the speed
    /// loop's integral of the rate error (rad).
    boom: [f64; 3],
    /// Driven: the angular impulse of the external torques since t = 0,
    /// N·m·s (∫ (M_d − M_f − m c (ρ × v)_z) dt), and the total angular
    /// momentum about the axis at t = 0, kg·m²/s.
    impulse: f64,
    momentum0: f64,
    /// Feedback: the controller, its sensor and its record (`None`: open loop).
    control: Option<Box<ControlLoop>>,
    /// Feedback following a shaped plan ([`ControlLoop::follows_reference`]):
    /// the same crane on the plan without feedback, gust or turbulence, at
    /// the last control instant, until the plan ends.
    prediction: Option<Box<ExactModel>>,
    /// The load at the end of the last general step checked
    /// ([`ExactModel::balance_miss`]): the next step's start where that
    /// step was taken, which its check, a sample or a controller there
    /// would form again ([`ExactModel::load_now`]). Forgotten where the
    /// motions change.
    checked: Option<LoadAt>,
}

/// The load of the state `state` ([`ExactModel::state_bits`]) at `t` (s).
#[derive(Debug, Clone, Copy)]
struct LoadAt {
    t: f64,
    state: [u64; 15],
    load: Load,
}

impl ExactModel {
    /// The model for `params` following `motions` (the planned ones:
    /// [`super::antisway::planned`]; an operator's: [`Motions::operated`]),
    /// started as in eq 19: the payload hangs at A_st at rest in the
    /// inertial frame, so its velocity relative to the boom is (φ̇(0) R, 0,
    /// 0); a driven boom starts at rest (PHYSICS.md).
    pub fn new(params: &Params, motions: Motions) -> Result<Self, ParamError> {
        params.validate()?;
        let controller = control::built_in(params);
        let motions = match controller {
            Some(_) => motions.with_correction(Some(Arc::new(ControlLoop::correction(params)))),
            None => motions,
        };
        let driven = Driven::new(params, &motions);
        let max_step = default_step(params, &motions);
        let rate0 = if driven.is_some() {
            0.0
        } else {
            motions.slew.state(0.0).rate
        };
        let air = AirField::new(params);
        let rig = Rigging::of(params);
        let (cable, spin, rigging, rigging_spin) = start(params, rig, &air, rate0);
        let breakpoints = breakpoints(&motions, &air);
        let mut m = ExactModel {
            params: *params,
            breakpoints,
            max_step,
            t: 0.0,
            cable,
            spin,
            rigging,
            rigging_spin,
            rig,
            steps: 0,
            predictor: Predictor::new(),
            solver: GeneralSolver::new(driven.is_some(), rig.is_some()),
            transient: transient_rate(params, &motions, max_step),
            typical_surprise: f64::INFINITY,
            ramp: f64::INFINITY,
            ramp_from: None,
            sway_limit: SWAY_RADIANS_PER_STEP,
            reset_at: None,
            sweeps_hint: 0,
            general: !(motions.is_rigid()
                && params.drag == 0.0
                && driven.is_none()
                && rig.is_none()
                && !air.loads()),
            air,
            motions,
            work: Work::default(),
            energy0: 0.0,
            driven,
            boom: [0.0; 3],
            impulse: 0.0,
            momentum0: 0.0,
            control: None,
            prediction: None,
            checked: None,
        };
        (m.energy0, _, m.momentum0) = m.totals();
        if let Some(c) = controller {
            m = m.with_controller(c);
        }
        Ok(m)
    }

    /// The same model (at t = 0) closed by `controller` through the sensor
    /// of its parameters, at their control period (PHYSICS.md, "sensors and
    /// feedback"; [`super::control`]): a built-in one, a recorded track
    /// ([`control::Track`]) or one of the caller's own.
    pub fn with_controller(mut self, controller: Box<dyn Controller>) -> Self {
        self.checked = None;
        if self.motions.correction().is_none() {
            let correction = Arc::new(ControlLoop::correction(&self.params));
            self.motions = self.motions.clone().with_correction(Some(correction));
            self.general = true;
        }
        self.control = Some(Box::new(ControlLoop::new(
            &self.params,
            &self.motions,
            controller,
        )));
        self.prediction = self.predicted().map(Box::new);
        self
    }

    /// The run a controller following a shaped plan leaves the sway of to
    /// the shaper: the same crane on the plan without feedback, gust or
    /// turbulence (`None` where it does not follow one).
    fn predicted(&self) -> Option<ExactModel> {
        if !ControlLoop::follows(&self.params, &self.motions) {
            return None;
        }
        let p = Params {
            control: Control {
                kind: ControllerKind::None,
                ..self.params.control
            },
            wind: self.params.wind.mean(),
            ..self.params
        };
        ExactModel::new(&p, self.motions.clone().with_correction(None)).ok()
    }

    /// The control loop, if the run has one (its sensor and the commands
    /// it gave).
    pub fn control(&self) -> Option<&ControlLoop> {
        self.control.as_deref()
    }

    /// The model of an operated run: the crane of `params` following
    /// `motions` (an operator's track, [`Motions::operated`]) on the general
    /// step, its step set for the operator's bounds
    /// ([`Motions::operator_bound`]) whatever the track, so that a run driven
    /// live ([`ExactModel::set_motions`] at each command) and its replay
    /// take the same steps.
    pub fn operated(params: &Params, motions: Motions) -> Result<Self, ParamError> {
        let step = default_step(params, &Motions::operator_bound(params));
        let mut m = Self::new(params, motions)?
            .on_general_step()
            .with_max_step(step);
        // The bound's default step: the sway's limit at its default too,
        // whatever the track so far.
        m.sway_limit = SWAY_RADIANS_PER_STEP;
        Ok(m)
    }

    /// Replaces the motions from now on (an operator's new command, taken at
    /// the model's current time): the state, the step and the record stay.
    /// The new motions must agree with the old ones up to now.
    pub fn set_motions(&mut self, motions: Motions) {
        // A controller's correction goes on over the new plan.
        let motions = match self.motions.correction() {
            Some(c) => motions.with_correction(Some(Arc::new(c.clone()))),
            None => motions,
        };
        if let Some(c) = &mut self.control {
            c.replanned(&motions);
        }
        let now = self.t;
        let followed = self.prediction.as_mut().is_some_and(|p| {
            let ok = p.advance_to(now).is_ok();
            p.set_motions(motions.clone().with_correction(None));
            ok
        });
        if !followed {
            self.prediction = None;
        }
        self.breakpoints = breakpoints(&motions, &self.air);
        self.driven = self.driven.take().map(|d| d.following(&motions));
        self.motions = motions;
        self.checked = None;
    }

    /// An operator's next command `c` at the model's current time, on an
    /// operated run ([`ExactModel::operated`]) whose track so far has
    /// `index` commands: [`ExactModel::set_motions`] with the track one
    /// command longer, the motions and the corners ahead updated in place
    /// (the same steps as the replay of the whole track, at a cost that
    /// does not grow with it). The model's motions then forget the track
    /// before now (it only goes forward): its memory does not grow either.
    pub fn command(&mut self, c: &Command, index: usize) -> Result<(), OperatorError> {
        self.motions.push_command(&self.params, c, index)?;
        self.checked = None;
        if let Some(control) = &mut self.control {
            control.replanned(&self.motions);
        }
        let now = self.t;
        // The model only goes forward: the corners passed are dropped (but
        // the last, where the step stands), those ahead are the new motions'.
        let passed = self.breakpoints.partition_point(|&b| b <= now);
        self.breakpoints.truncate(passed);
        if passed > 64 {
            self.breakpoints.drain(..passed - 1);
        }
        // The command is a corner now (as in the whole track's corners).
        if self.breakpoints.last() != Some(&now) {
            self.breakpoints.push(now);
        }
        self.motions.forget_before(now);
        let start = self.breakpoints.len();
        self.motions
            .extend_breakpoints_after(now, &mut self.breakpoints);
        if self.air.loads() {
            let air = self.air.breakpoints();
            self.breakpoints
                .extend(air.into_iter().filter(|&b| b > now));
        }
        self.breakpoints[start..].sort_by(f64::total_cmp);
        self.breakpoints.dedup();
        self.driven = self.driven.take().map(|d| d.following(&self.motions));
        Ok(())
    }

    /// The same model on the general step of [`super::dynamics`] even where
    /// the paper's step applies (to check one against the other).
    pub fn on_general_step(mut self) -> Self {
        self.general = true;
        self
    }

    /// The kinematics now: the prescribed ones, with the driven boom's slew.
    fn kinematics_now(&self) -> Kinematics {
        self.load_now().k
    }

    /// The load now: where the payload (and the hook) are and how they
    /// move, the tensions, and the energy and momentum per unit payload mass.
    fn load_now(&self) -> Load {
        match &self.checked {
            Some(c) if c.t == self.t && c.state == self.state_bits() => c.load,
            _ => self.load_formed(),
        }
    }

    /// The load now, formed and kept for [`ExactModel::load_now`].
    fn keep_load(&mut self) -> Load {
        let load = self.load_formed();
        self.checked = Some(LoadAt {
            t: self.t,
            state: self.state_bits(),
            load,
        });
        load
    }

    /// [`ExactModel::load_now`] formed from the state and the motions.
    fn load_formed(&self) -> Load {
        let p = &self.params;
        let (g, drag) = (p.gravity, p.drag);
        let mut k = self.motions.at(self.t);
        let air = self.air.at(self.t);
        let driven = self.driven.as_ref().map(|d| {
            let [angle, rate, integral] = self.boom;
            let torque = d.drive_torque(self.t, rate, integral) - d.friction_torque(rate);
            k.slew = MoveState {
                value: angle,
                rate,
                accel: 0.0,
            };
            (d, torque)
        });
        match self.rig {
            None => {
                if let Some((d, torque)) = driven {
                    k.slew.accel = d.slew_accel(torque, &k, g, drag, &air, self.cable, self.spin);
                }
                let d = dynamics::dynamics(&k, g, drag, &air, self.cable, self.spin);
                let kinetic = 0.5 * d.inertial_velocity.length_squared();
                Load {
                    k,
                    from_axis: d.from_axis,
                    velocity: d.velocity,
                    tension: d.tension,
                    rigging_tension: None,
                    cable_moment: d.cable_moment,
                    energy: dynamics::energy_per_mass(g, &d),
                    kinetic,
                    momentum: dynamics::axial_momentum_per_mass(&d),
                    eq8: dynamics::paper_eq8_momentum(&d, k.slew.rate),
                }
            }
            Some(rig) => {
                let boom = driven.map(|(d, torque)| hook::BoomLoad {
                    torque: torque / p.mass,
                    inertia: d.drive.inertia / p.mass,
                });
                let state = hook::HookState {
                    cable: self.cable,
                    spin: self.spin,
                    rigging: self.rigging,
                    rigging_spin: self.rigging_spin,
                };
                let d = hook::hook_dynamics(&k, g, drag, &air, &rig, &state, boom);
                k.slew.accel = d.slew_accel;
                let (energy, kinetic) = d.energy_per_mass(g, rig.hook_ratio);
                let rho = d.from_axis;
                Load {
                    k,
                    from_axis: d.from_axis,
                    velocity: d.velocity,
                    tension: d.hoist_tension,
                    rigging_tension: Some(d.rigging_tension),
                    cable_moment: d.cable_moment,
                    energy,
                    kinetic,
                    momentum: d.axial_momentum_per_mass(rig.hook_ratio),
                    eq8: (rho.x * rho.x + rho.y * rho.y) * k.slew.rate,
                }
            }
        }
    }

    /// The system's energy and its kinetic part (J), and its angular
    /// momentum about the axis (kg·m²/s) now: the payload's (and the
    /// hook's), and the driven boom's ½Jφ̇² and Jφ̇.
    fn totals(&self) -> (f64, f64, f64) {
        self.totals_of(&self.load_now())
    }

    /// [`ExactModel::totals`] of the load now, `load`.
    fn totals_of(&self, load: &Load) -> (f64, f64, f64) {
        let m = self.params.mass;
        let mut kinetic = m * load.kinetic;
        let potential = m * (load.energy - load.kinetic);
        let mut momentum = m * load.momentum;
        if let Some(dr) = &self.driven {
            let (j, rate) = (dr.drive.inertia, load.k.slew.rate);
            kinetic += 0.5 * j * rate * rate;
            momentum += j * rate;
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
    /// one, kg·m²/s: J φ̇ + m (x1² + (R + y1)²) φ̇ against J φ̇ + m (ρ × v)_z
    /// (the payload's; a hook block's mass is in the full one).
    pub fn eq8_momenta(&self) -> (f64, f64) {
        let m = self.params.mass;
        let load = self.load_now();
        let j = self.driven.as_ref().map_or(0.0, |dr| dr.drive.inertia) * load.k.slew.rate;
        (j + m * load.eq8, j + m * load.momentum)
    }

    /// Replaces the largest step (s); the default comes from the fastest natural motion.
    pub fn with_max_step(mut self, max_step: f64) -> Self {
        if max_step.is_finite() && max_step > 0.0 {
            let default = default_step(&self.params, &self.motions);
            self.sway_limit = SWAY_RADIANS_PER_STEP * (max_step / default);
            self.max_step = max_step;
            self.transient = transient_rate(&self.params, &self.motions, max_step);
        }
        self
    }

    /// The same steps as `other` takes (its largest step and its sway's
    /// limit), for a run of the same crane started again.
    pub fn with_steps_of(mut self, other: &ExactModel) -> Self {
        self = self.with_max_step(other.max_step);
        self.sway_limit = other.sway_limit;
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

    /// What the general step's stage solves cost so far (all zero on the
    /// paper's step).
    pub fn counters(&self) -> super::stage_solver::Counters {
        self.solver.counters()
    }

    /// The parameters of this run.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The slewing profile this run follows.
    pub fn profile(&self) -> &SlewProfile {
        &self.motions.slew
    }

    /// The slew, hoist and trolley motions of this run.
    pub fn motions(&self) -> &Motions {
        &self.motions
    }

    /// With a hook block: the hook's offset from the tip (m) and its
    /// velocity relative to the boom (m/s), boom axes.
    pub fn hook_in_boom(&self) -> Option<(DVec3, DVec3)> {
        self.rig?;
        let k = self.motions.at(self.t);
        let (l, ldot) = (k.length.value, k.length.rate);
        let velocity = DVec3::new(0.0, k.radius.rate, 0.0)
            + ldot * self.cable
            + l * self.spin.cross(self.cable);
        Some((l * self.cable, velocity))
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
        // Feedback: to each control instant and sensor sample in turn (each
        // a step boundary), handled there.
        while let Some(next) = self.control.as_ref().map(|c| c.next_event()) {
            if next > t_end {
                break;
            }
            self.advance_open(next)?;
            self.control_event(next);
        }
        self.advance_open(t_end)
    }

    /// The sensor's sample and the controller's turn at `t` (now).
    fn control_event(&mut self, t: f64) {
        let Some(mut control) = self.control.take() else {
            return;
        };
        // Where everything is now and was planned to be: the sensor's, the
        // controller's and the equilibrium's kinematics, formed once.
        let k = self.motions.at(t);
        let (measured, payload) = self.bodies_with(&k);
        let tip = [k.slew.value, k.radius.value];
        control.sample(t, measured.offset, tip);
        if control.is_instant(t) {
            let lean = !control.follows_reference();
            let planned = self.motions.planned_at(t);
            let mut input = self.control_input(
                t,
                (control.period(), lean),
                (&k, &planned),
                measured,
                payload,
            );
            input.reference = self.reference_sway(t);
            let corner = control.act(input, &mut self.motions);
            // The command changed the motions from now on: the load now
            // (the accelerations jumped) is formed again, once, for the
            // sample and the next step's check.
            self.keep_load();
            if let Some(c) = corner {
                let i = self.breakpoints.partition_point(|&b| b < c);
                if self.breakpoints.get(i) != Some(&c) {
                    self.breakpoints.insert(i, c);
                }
            }
        }
        self.control = Some(control);
    }

    /// The lags of the plan's own sway at the control instant `t` (until
    /// the plan ends; zero after, or without a prediction): the
    /// prediction's, about its equilibrium without the plan's lean.
    fn reference_sway(&mut self, t: f64) -> [(f64, f64); 2] {
        if self.motions.rest_time().is_some_and(|end| t >= end) {
            self.prediction = None;
        }
        let Some(p) = self.prediction.as_mut() else {
            return [(0.0, 0.0); 2];
        };
        if p.advance_to(t).is_err() {
            self.prediction = None;
            return [(0.0, 0.0); 2];
        }
        let (measured, _) = p.bodies();
        measured.lags(p.equilibrium(t, false).0 .0)
    }

    /// The measured body (the hook, else the payload) and the payload now:
    /// their horizontal offsets from the tip and rates, boom axes.
    pub fn bodies(&self) -> (Measured, Measured) {
        self.bodies_with(&self.motions.at(self.t))
    }

    /// [`ExactModel::bodies`] with the kinematics now, `k`.
    fn bodies_with(&self, k: &Kinematics) -> (Measured, Measured) {
        let (l, ldot) = (k.length.value, k.length.rate);
        let hook = l * self.cable;
        let hook_rate = ldot * self.cable + l * self.spin.cross(self.cable);
        let body = |p: DVec3, v: DVec3| Measured {
            offset: [p.x, p.y],
            rate: [v.x, v.y],
        };
        match self.rig {
            None => (body(hook, hook_rate), body(hook, hook_rate)),
            Some(rig) => {
                let p = hook + rig.length * self.rigging;
                let v = hook_rate + rig.length * self.rigging_spin.cross(self.rigging);
                (body(hook, hook_rate), body(p, v))
            }
        }
    }

    /// The static equilibrium below the tip at `t` (the hook's, the
    /// payload's; boom axes, m): the wind's deflection now (inertial,
    /// turned into boom axes; the crane's anemometer reads the wind at the
    /// payload), the slew's centrifugal pull and, with `lean`, the plan's
    /// own acceleration; and where the tip holds the payload still against
    /// the wind's change from its mean ([`ControlInput::hold`]).
    fn equilibrium(&self, t: f64, lean: bool) -> (([f64; 2], [f64; 2]), [f64; 2]) {
        let (k, planned) = (self.motions.at(t), self.motions.planned_at(t));
        self.equilibrium_with(t, lean, (&k, &planned))
    }

    /// [`ExactModel::equilibrium`] with the kinematics at `t`, `k`, and the
    /// planned ones.
    fn equilibrium_with(
        &self,
        t: f64,
        lean: bool,
        (k, planned): (&Kinematics, &Kinematics),
    ) -> (([f64; 2], [f64; 2]), [f64; 2]) {
        let p = &self.params;
        let ratio = self.rig.map_or(0.0, |r| r.hook_ratio);
        let l = k.length.value;
        let rigging_length = self.rig.map_or(0.0, |r| r.length);
        let (s, c) = k.slew.value.sin_cos();
        let w2 = k.slew.rate * k.slew.rate;
        // The plan's own accelerations lean the load back by u/g (the whole
        // pendulum, hook block or not, hangs at that angle under a steady
        // acceleration u of the tip): the sway a controller damps is about
        // that moving equilibrium (unless the loop follows a shaped plan's
        // own sway instead).
        let (tangential, radial) = if lean {
            (k.radius.value * planned.slew.accel, planned.radius.accel)
        } else {
            (0.0, 0.0)
        };
        let to_boom = |v: DVec3, reach: f64| {
            let denominator = p.gravity - w2 * reach;
            let centrifugal = if denominator > 0.0 {
                w2 * k.radius.value * reach / denominator
            } else {
                0.0
            };
            let lean = reach / p.gravity;
            [
                s * v.x - c * v.y + tangential * lean,
                c * v.x + s * v.y + centrifugal - radial * lean,
            ]
        };
        let hanging = |[fx, fy]: [f64; 2]| {
            let (cable, rigging) = hook::hanging(p.gravity, ratio, DVec3::new(fx, fy, 0.0));
            let hook_w = l * cable;
            (hook_w, hook_w + rigging_length * rigging)
        };
        let (hook_w, payload_w) = hanging(self.air.force_at(t));
        let reach_p = l + rigging_length;
        let equilibrium = if self.rig.is_some() {
            (to_boom(hook_w, l), to_boom(payload_w, reach_p))
        } else {
            let e = to_boom(hook_w, l);
            (e, e)
        };
        // Where the tip holds the payload still: against the wind's change
        // from its mean, upwind by the payload's change of deflection.
        let (_, mean_w) = hanging(self.air.mean_force());
        let shift = payload_w - mean_w;
        let shift = [s * shift.x - c * shift.y, c * shift.x + s * shift.y];
        let hold = [shift[0], -shift[1]];
        (equilibrium, hold)
    }

    /// What the controller is given at the control instant `t` (now), with
    /// the kinematics then and the planned ones.
    fn control_input(
        &self,
        t: f64,
        (period, lean): (f64, bool),
        (k, planned): (&Kinematics, &Kinematics),
        measured: Measured,
        payload: Measured,
    ) -> ControlInput<'static> {
        let p = &self.params;
        let correction = self.motions.correction();
        let axis = |axis: Axis, now: MoveState, planned: MoveState| {
            let r = correction.map(|c| c.axis(axis));
            AxisState {
                now,
                planned,
                correction: r.map_or(MoveState::default(), |r| r.state(t)),
                max_rate: r.map_or(0.0, |r| r.max_rate()),
                accel: r.map_or(0.0, |r| r.accel()),
            }
        };
        let (equilibrium, hold) = self.equilibrium_with(t, lean, (k, planned));
        let l = k.length.value;
        ControlInput {
            t,
            period,
            slew: axis(Axis::Slew, k.slew, planned.slew),
            trolley: axis(Axis::Trolley, k.radius, planned.radius),
            hoist: p.hoist.map(|_| axis(Axis::Hoist, k.length, planned.length)),
            gravity: p.gravity,
            length: l,
            hook: self.rig.map(|r| HookModel {
                ratio: 1.0 / r.hook_ratio,
                rigging: r.length,
            }),
            readings: &[],
            exact: Some((measured, payload)),
            equilibrium,
            hold,
            reference: [(0.0, 0.0); 2],
        }
    }

    /// Advances to `t_end` without the controller (its instants handled by
    /// [`ExactModel::advance_to`]).
    fn advance_open(&mut self, t_end: f64) -> Result<(), IntegrationError> {
        while self.t < t_end {
            let t0 = self.t;
            let threshold = t0 * (1.0 + 1e-15) + 1e-300;
            let i = self.breakpoints.partition_point(|&b| b <= threshold);
            let segment_end = self
                .breakpoints
                .get(i)
                .copied()
                .map_or(t_end, |b| b.min(t_end));
            let corner = t0 == 0.0
                || self
                    .breakpoints
                    .binary_search_by(|b| b.total_cmp(&t0))
                    .is_ok();
            // A corner of the motions: stage derivatives do not carry over
            // (whether the last call ended there or stepped through it).
            if corner && t0 > 0.0 && self.reset_at != Some(t0) {
                self.reset_at = Some(t0);
                self.predictor.reset();
                self.solver.corner();
            }
            // A stiff drive's transient after t = 0 and each corner: steps
            // from half its time constant, doubling (`step_size`'s ramp).
            if let Some(rate) = self.transient {
                if corner && self.ramp_from != Some(t0) {
                    self.ramp_from = Some(t0);
                    self.ramp = RAMP_START / rate;
                }
            }
            // A sway faster than the default step resolves: steps that
            // turn it by `sway_limit`, judged again after each.
            let sway_step = self.sway_step(self.ramp.min(self.max_step));
            if let Some(h) = sway_step.filter(|&h| h < segment_end - t0) {
                self.step_split(t0, h, 0)?;
                self.t = t0 + h;
                continue;
            }
            if sway_step.is_none() && self.ramp < self.max_step {
                let h = self.ramp.min(segment_end - t0);
                let to = if h == segment_end - t0 {
                    segment_end
                } else {
                    t0 + h
                };
                self.step_split(t0, to - t0, 0)?;
                self.t = to;
                self.ramp *= 2.0;
                continue;
            }
            // Equal steps of at most max_step (a hair over, from round-off in the
            // caller's i·dt, is still one step).
            let n = ((segment_end - t0) / self.max_step * (1.0 - 1e-9))
                .ceil()
                .max(1.0);
            let h = (segment_end - t0) / n;
            let n = n as u64;
            for i in 1..=n {
                let from = if i == 1 { t0 } else { t0 + (i - 1) as f64 * h };
                if i > 1 && self.sway_step(h).is_some() {
                    break;
                }
                let to = if i == n {
                    segment_end
                } else {
                    t0 + i as f64 * h
                };
                self.step_split(from, to - from, 0)?;
                self.t = to;
            }
        }
        Ok(())
    }

    /// A shorter step than `h` (s) where the sway now turns faster than
    /// [`ExactModel::sway_limit`] a step at `h`: its angular rate about
    /// the tip (|Ω|; with a hook block the payload's speed relative to the
    /// tip over l + l_r) into `sway_limit`. `None` where `h` resolves it,
    /// as it does wherever the default step's a priori bound on the sway's
    /// rate holds.
    fn sway_step(&self, h: f64) -> Option<f64> {
        let rate = match self.rig {
            None => self.spin.length(),
            Some(rig) => {
                let l = self.motions.at(self.t).length.value;
                let v = l * self.spin.cross(self.cable)
                    + rig.length * self.rigging_spin.cross(self.rigging);
                v.length() / (l + rig.length)
            }
        };
        (rate * h > self.sway_limit).then(|| self.sway_limit / rate)
    }

    /// The state at the current time.
    pub fn sample(&self) -> Sample {
        let p = &self.params;
        let load = self.load_now();
        let k = load.k;
        let slew = k.slew;
        let (l, r) = (k.length.value, k.radius.value);
        let mut payload_in_boom = frames::boom_from_cable(l, self.cable);
        let mut hook_in_world = None;
        let mut weight_ratio = 1.0;
        if let Some(rig) = self.rig {
            hook_in_world = Some(frames::world_from_boom(slew.value, r, l, payload_in_boom));
            payload_in_boom += rig.length * self.rigging;
            weight_ratio += rig.hook_ratio;
        }
        let (velocity, tension) = if self.general {
            (load.velocity, load.tension)
        } else {
            // The paper's formulas, as they always were (eq 13, exact).
            let from_axis = frames::axis_from_boom(r, l, payload_in_boom);
            let velocity = l * self.spin.cross(self.cable);
            let applied =
                frames::applied_acceleration(p.gravity, slew.rate, slew.accel, from_axis, velocity);
            let tension = frames::tension_per_mass(self.cable, applied, velocity, l);
            (velocity, tension)
        };
        let (energy, kinetic, _) = self.totals_of(&load);
        let drive_torque = match &self.driven {
            Some(dr) => dr.drive_torque(self.t, slew.rate, self.boom[2]),
            None => -load.cable_moment * p.mass,
        };
        Sample {
            t: self.t,
            slew_angle: slew.value,
            slew_rate: slew.rate,
            payload_in_boom,
            velocity_in_boom: velocity,
            payload_in_world: frames::world_from_boom(slew.value, r, l, payload_in_boom),
            tension_ratio: tension / (weight_ratio * p.gravity),
            jacobi: frames::jacobi_integral(p.gravity, slew.rate, load.from_axis, velocity),
            length: l,
            radius: r,
            slew_accel: slew.accel,
            drive_torque,
            energy,
            kinetic,
            work: Some(self.work),
            energy_residual: Some(energy - self.energy0 - self.work.net()),
            hook_in_world,
            rigging_tension_ratio: load.rigging_tension.map(|n| n / p.gravity),
            wind_speed: self.air.speed(self.t),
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

    /// One step of size `h` from `t`, halved (up to [`MAX_SPLITS`] times)
    /// where its stage equations do not converge; a general step that
    /// surprised its predictor is checked against two half steps
    /// ([`ExactModel::resolve`]).
    fn step_split(&mut self, t: f64, h: f64, depth: u32) -> Result<(), IntegrationError> {
        if self.general {
            if let Some(s) = self.general_step(t, h) {
                if s.surprise.is_some_and(|x| self.surprised(x)) {
                    return self.resolve(t, h, s, 0);
                }
                self.commit(&s);
                return Ok(());
            }
        } else if self.try_step(t, h) {
            return Ok(());
        }
        if depth >= MAX_SPLITS {
            return Err(IntegrationError { t });
        }
        self.predictor.reset();
        self.solver.reset_predictor();
        self.step_split(t, 0.5 * h, depth + 1)?;
        self.step_split(t + 0.5 * h, 0.5 * h, depth + 1)
    }

    /// Whether a step's predictor missed by `surprise` ([`Stepped::surprise`])
    /// far more than it does on the run's smooth motion: more than
    /// [`SURPRISING`] times the recent misses (an average over the last
    /// steps, which this updates), and more than 1e-6.
    fn surprised(&mut self, surprise: f64) -> bool {
        let typical = self.typical_surprise;
        if surprise > SURPRISING * typical && surprise > 1e-6 {
            return true;
        }
        self.typical_surprise = if typical.is_finite() {
            0.9 * typical + 0.1 * surprise
        } else {
            surprise
        };
        false
    }

    /// The state a step changes: the cable, Ω, the boom, the ledger, the
    /// impulse and the step count.
    fn checkpoint(&self) -> Checkpoint {
        (
            self.cable,
            self.spin,
            [self.rigging, self.rigging_spin],
            self.boom,
            self.work,
            self.impulse,
            self.steps,
        )
    }

    /// Back to a [`ExactModel::checkpoint`].
    fn restore(&mut self, c: Checkpoint) {
        let rigging;
        (
            self.cable,
            self.spin,
            rigging,
            self.boom,
            self.work,
            self.impulse,
            self.steps,
        ) = c;
        [self.rigging, self.rigging_spin] = rigging;
    }

    /// Step doubling where the motion turns within a step (a drive leaving
    /// its torque limit, the tanh of a large gain): `full`, one step of
    /// size `h` from `t` not yet taken, against two of h/2. Where they
    /// differ by more than [`RESOLVED`] (the state weighted as the stage
    /// solver judges it), each half is checked the same way, down to
    /// h/2^[`MAX_REFINE`]; the halves stand. Elsewhere nothing changes:
    /// smooth motion does not surprise the predictor.
    fn resolve(
        &mut self,
        t: f64,
        h: f64,
        full: general_step::GeneralStepped,
        depth: u32,
    ) -> Result<(), IntegrationError> {
        let start = self.checkpoint();
        self.solver.reset_predictor();
        self.step_split_plain(t, 0.5 * h)?;
        self.step_split_plain(t + 0.5 * h, 0.5 * h)?;
        let differ = |a: DVec3, b: DVec3, w: f64| (a - b).abs().max_element() * w;
        let f = &full.state;
        let gap = differ(self.cable, f.cable, 1.0)
            .max(differ(self.spin, f.spin, h))
            .max(differ(self.rigging, f.rigging, 1.0))
            .max(differ(self.rigging_spin, f.rigging_spin, h))
            .max((self.boom[0] - f.boom[0]).abs())
            .max(h * (self.boom[1] - f.boom[1]).abs());
        if gap <= RESOLVED || depth + 1 >= MAX_REFINE {
            return Ok(());
        }
        self.restore(start);
        self.solver.reset_predictor();
        for (from, size) in [(t, 0.5 * h), (t + 0.5 * h, 0.5 * h)] {
            match self.general_step(from, size) {
                Some(half) => self.resolve(from, size, half, depth + 1)?,
                // A half that does not converge is halved again, with the
                // whole budget of splits.
                None => self.step_split(from, size, 1)?,
            }
        }
        Ok(())
    }

    /// A step of size `h` from `t`, halved where it does not converge, but
    /// never checked ([`ExactModel::resolve`]'s halves).
    fn step_split_plain(&mut self, t: f64, h: f64) -> Result<(), IntegrationError> {
        match self.general_step(t, h) {
            Some(s) => {
                self.commit(&s);
                Ok(())
            }
            None => self.step_split(t, h, 1),
        }
    }

    /// One general step of size `h` from `t`, not yet taken; `None` where
    /// its stage equations did not converge, or converged to a root that
    /// breaks the energy balance ([`ExactModel::balance_miss`]).
    fn general_step(&mut self, t: f64, h: f64) -> Option<general_step::GeneralStepped> {
        let s = self.general_candidate(t, h)?;
        let miss = self.balance_miss(t, h, &s);
        if miss > BALANCE_MISS {
            return None;
        }
        Some(s)
    }

    /// How far the step `s` (of size `h` from `t`, the state now) misses the
    /// energy balance: the system's energy change less the work its
    /// quadrature gives, relative to the energy's scale (the larger of the
    /// weight's work m g l over the cable and the energies at both ends, J).
    /// A converged step keeps the balance to its truncation error: most
    /// steps of 400 random machines of the table miss by 1e-16 to 1e-13
    /// (a whirling payload hoisted to 25 cm missed by 8e-5 before its steps
    /// followed the sway, [`ExactModel::sway_step`]). A spurious root of the
    /// stage equations misses by far more: a light boom under a stiff speed
    /// loop at its torque limit has such roots at a large step (one flung
    /// the boom from 0.02 to 7 rad/s in a step, and the run then failed);
    /// where the load pulls such a boom to and fro across the limit, the
    /// roots missed by 1e-6 to 4e-4 and left the ledger 8e-3 m g l off over
    /// 600 s (`tests/stiff.rs`). A step that misses by more than
    /// [`BALANCE_MISS`] is halved instead; the halves resolve the turn.
    fn balance_miss(&mut self, t: f64, h: f64, s: &general_step::GeneralStepped) -> f64 {
        let (now, saved) = (self.t, self.checkpoint());
        self.t = t;
        let (e0, k0, _) = self.totals();
        self.commit(s);
        self.t = t + h;
        let load = self.keep_load();
        let (e1, k1, _) = self.totals_of(&load);
        let weight = self.params.mass * self.params.gravity * load.k.length.value;
        self.restore(saved);
        self.t = now;
        let work = Work::from_array(s.work).net();
        let scale = weight.max(e0.abs()).max(e1.abs()).max(k0).max(k1);
        ((e1 - e0) - work).abs() / scale
    }

    /// One general step of size `h` from `t`, not yet taken, as the stage
    /// solver gives it.
    fn general_candidate(&mut self, t: f64, h: f64) -> Option<general_step::GeneralStepped> {
        let crane = general_step::Crane {
            params: &self.params,
            motions: &self.motions,
            driven: self.driven.as_ref(),
            rig: self.rig,
            air: &self.air,
        };
        let start = GeneralState {
            cable: self.cable,
            spin: self.spin,
            rigging: self.rigging,
            rigging_spin: self.rigging_spin,
            boom: self.boom,
        };
        general_step::step(&crane, t, h, &start, &mut self.solver)
    }

    /// The state's bits (cable, spin, rigging, its spin, the boom): what
    /// [`LoadAt`] is of.
    fn state_bits(&self) -> [u64; 15] {
        let v = [self.cable, self.spin, self.rigging, self.rigging_spin];
        std::array::from_fn(|i| {
            if i < 12 {
                v[i / 3][i % 3].to_bits()
            } else {
                self.boom[i - 12].to_bits()
            }
        })
    }

    /// Takes the general step `s`.
    fn commit(&mut self, s: &general_step::GeneralStepped) {
        let y = &s.state;
        (self.cable, self.spin, self.boom) = (y.cable, y.spin, y.boom);
        (self.rigging, self.rigging_spin) = (y.rigging, y.rigging_spin);
        let mut ledger = self.work.as_array();
        for (sum, w) in ledger.iter_mut().zip(s.work) {
            *sum += w;
        }
        self.work = Work::from_array(ledger);
        self.impulse += s.impulse;
        self.steps += 1;
    }

    /// One step of the paper's equations of size `h` from `t`; false (the
    /// state unchanged) if its stage equations did not converge.
    fn try_step(&mut self, t: f64, h: f64) -> bool {
        let Some(s) = paper_step::step(
            &self.params,
            &self.motions.slew,
            t,
            h,
            (self.cable, self.spin),
            &mut self.predictor,
            &mut self.sweeps_hint,
        ) else {
            return false;
        };
        (self.cable, self.spin) = (s.cable, s.spin);
        self.work.slew += s.slew_work;
        self.steps += 1;
        true
    }
}

/// The load's state at one instant ([`ExactModel::load_now`]), per unit
/// payload mass where a force, an energy or a momentum is meant.
#[derive(Debug, Clone, Copy)]
struct Load {
    /// The kinematics, with a driven boom's slew.
    k: Kinematics,
    /// The payload from O2 (m) and its velocity relative to the boom (m/s), boom axes.
    from_axis: DVec3,
    velocity: DVec3,
    /// The hoist cable's tension N/m, and the rigging's N2/m, m/s².
    tension: f64,
    rigging_tension: Option<f64>,
    /// M_cable/m, m²/s².
    cable_moment: f64,
    /// Energy and its kinetic part, m²/s².
    energy: f64,
    kinetic: f64,
    /// Angular momentum about the axis, and eq 8's form of the payload's, m²/s.
    momentum: f64,
    eq8: f64,
}

/// The times no step straddles: the motions' corners and the gust's ends.
fn breakpoints(motions: &Motions, air: &AirField) -> Vec<f64> {
    let mut b = motions.breakpoints();
    b.extend(air.breakpoints());
    b.sort_by(f64::total_cmp);
    b.dedup();
    b
}

/// The start (PHYSICS.md): the payload (and the hook) hanging in their
/// static equilibrium under the mean wind, at rest in the inertial frame
/// but for what the cable forces: under a uniform slew at `rate0` (rad/s)
/// the tip already moves, and both masses start with its velocity
/// projected on the leaning hoist cable, v = (Ḃ·e) e. Returns (u, Ω) of the
/// cable and (u2, Ω2) of the rigging (−ẑ and 0 without a hook block).
fn start(
    params: &Params,
    rig: Option<Rigging>,
    air: &AirField,
    rate0: f64,
) -> (DVec3, DVec3, DVec3, DVec3) {
    let down = DVec3::new(0.0, 0.0, -1.0);
    let (l, r) = (params.length, params.radius);
    let [fx, fy] = air.mean_force();
    if rig.is_none() && fx == 0.0 && fy == 0.0 {
        // v = l Ω × u = (φ̇(0) R, 0, 0) with u = −ẑ needs Ω = (0, −φ̇(0) R / l, 0)
        // (moves start from rest: l̇ = Ṙ = 0 at t = 0).
        return (
            down,
            DVec3::new(0.0, -rate0 * r / l, 0.0),
            down,
            DVec3::ZERO,
        );
    }
    // The boom is at φ = 0: x1 = −y2, y1 = x2.
    let force = DVec3::new(-fy, fx, 0.0);
    let ratio = rig.map_or(0.0, |rig| rig.hook_ratio);
    let (cable, rigging) = hook::hanging(params.gravity, ratio, force);
    // Inertial velocity of both masses (Ḃ·e) e, Ḃ = φ̇ ẑ × (0, R, 0).
    let tip = DVec3::new(-rate0 * r, 0.0, 0.0);
    let v = tip.dot(cable) * cable;
    let hook = DVec3::new(0.0, r, 0.0) + l * cable;
    // Relative to the boom: v − φ̇ ẑ × ρ.
    let relative = v - rate0 * DVec3::new(-hook.y, hook.x, 0.0);
    let spin = cable.cross(relative) / l;
    // The rigging keeps its inertial direction: Ω2 = −φ̇ (ẑ − (ẑ·u2) u2).
    let z = DVec3::Z;
    let rigging_spin = match rig {
        Some(_) => -rate0 * (z - z.dot(rigging) * rigging),
        None => DVec3::ZERO,
    };
    (cable, spin, rigging, rigging_spin)
}
