//! The general step: the equations of [`super::dynamics`] (hoisting,
//! trolley travel, drag, a boom driven through its inertia) as systems for
//! the [`super::stage_solver`]: the state in one flat array, the rates at
//! each node evaluated once per node and sweep, the work ledger's powers and
//! a driven boom's angular impulse integrated by the same quadrature.
//!
//! States (boom axes):
//!
//! ```text
//! prescribed slew  y = (u, Ω)                     N = 6, kinematic: u
//! driven boom      y = (u, φ, Ω, φ̇, ∫(φ̇_ref − φ̇))  N = 9, kinematic: u, φ
//! ```

use super::dynamics::{self, Driven};
use super::gauss_legendre::{C, S};
use super::kinematics::{Kinematics, MoveState};
use super::motions::Motions;
use super::params::Params;
use super::stage_solver::{StageSolver, StageSystem, Stepped, EXTRAS};
use glam::DVec3;

/// The extras' slots: the powers in the order of [`super::Work`], then the
/// external torque about the slewing axis (a driven boom's angular impulse).
const TORQUE: usize = 6;

/// The crane on a prescribed slew at a step's nodes.
struct Prescribed {
    nodes: [Kinematics; S],
    gravity: f64,
    drag: f64,
    mass: f64,
}

#[inline(always)]
fn vec3(y: &[f64], from: usize) -> DVec3 {
    DVec3::new(y[from], y[from + 1], y[from + 2])
}

#[inline(always)]
fn put(out: &mut [f64], from: usize, v: DVec3) {
    out[from] = v.x;
    out[from + 1] = v.y;
    out[from + 2] = v.z;
}

impl StageSystem<6> for Prescribed {
    const KINEMATIC: usize = 3;

    fn is_rate(c: usize) -> bool {
        c >= 3
    }

    #[inline]
    fn rates(&self, node: usize, y: &[f64; 6], r: &mut [f64; 6]) {
        let (u, w) = (vec3(y, 0), vec3(y, 3));
        put(r, 0, w.cross(u));
        put(
            r,
            3,
            dynamics::spin_rate(&self.nodes[node], self.gravity, self.drag, u, w),
        );
    }

    fn extras(&self, node: usize, y: &[f64; 6]) -> [f64; EXTRAS] {
        let (u, w) = (vec3(y, 0), vec3(y, 3));
        let d = dynamics::dynamics(&self.nodes[node], self.gravity, self.drag, u, w);
        let m = self.mass;
        let mut e = [0.0; EXTRAS];
        e[0] = m * d.slew_power;
        e[3] = -m * d.drag_power;
        e[4] = m * d.hoist_power;
        e[5] = m * d.trolley_power;
        e
    }

    #[inline]
    fn kinematic_rates(&self, y: &[f64; 6], r: &mut [f64; 6]) {
        put(r, 0, vec3(y, 3).cross(vec3(y, 0)));
    }
}

/// The crane with its boom driven through its inertia (eq 8) at a step's
/// nodes: the hoist and trolley prescribed, the slew the state's.
struct DrivenBoom<'a> {
    nodes: [Kinematics; S],
    /// The speed drive's reference rate at the nodes, rad/s.
    reference: [f64; S],
    driven: &'a Driven,
    /// The drive's stiffness λ, 1/s ([`super::params::Drive::stiffness`]).
    stiffness: f64,
    gravity: f64,
    drag: f64,
    mass: f64,
}

impl DrivenBoom<'_> {
    /// The equations at `node` for the state `y`: the dynamics, φ̈, and
    /// the drive's and the friction's torques.
    #[inline]
    fn evaluate(&self, node: usize, y: &[f64; 9]) -> (dynamics::Dynamics, f64, f64, f64) {
        let (u, angle, w, rate, integral) = (vec3(y, 0), y[3], vec3(y, 4), y[7], y[8]);
        let dr = self.driven;
        let drive = dr.drive_torque_at(self.reference[node], rate, integral);
        let friction = dr.friction_torque(rate);
        let mut k = self.nodes[node];
        k.slew = MoveState {
            value: angle,
            rate,
            accel: 0.0,
        };
        let (d, accel) = dr.dynamics(drive - friction, &k, self.gravity, self.drag, u, w);
        (d, accel, drive, friction)
    }
}

impl StageSystem<9> for DrivenBoom<'_> {
    const KINEMATIC: usize = 4;

    fn is_rate(c: usize) -> bool {
        (4..8).contains(&c)
    }

    /// The boom's rate to 1/(h (1 + h λ)), λ the drive's stiffness: a
    /// motor or a speed loop turns its error into torque by a slope that
    /// can be large against J, and the ledger integrates that torque's work.
    fn rate_floor(&self, c: usize, h: f64) -> f64 {
        if c == 7 {
            1.0 / (h * (1.0 + h * self.stiffness))
        } else {
            1.0 / h
        }
    }

    #[inline]
    fn rates(&self, node: usize, y: &[f64; 9], r: &mut [f64; 9]) {
        let (u, angle, w, rate, integral) = (vec3(y, 0), y[3], vec3(y, 4), y[7], y[8]);
        let dr = self.driven;
        let torque =
            dr.drive_torque_at(self.reference[node], rate, integral) - dr.friction_torque(rate);
        let mut k = self.nodes[node];
        k.slew = MoveState {
            value: angle,
            rate,
            accel: 0.0,
        };
        let (spin_rate, accel) = dr.rates(torque, &k, self.gravity, self.drag, u, w);
        put(r, 0, w.cross(u));
        r[3] = rate;
        put(r, 4, spin_rate);
        r[7] = accel;
        r[8] = self.reference[node] - rate;
    }

    fn extras(&self, node: usize, y: &[f64; 9]) -> [f64; EXTRAS] {
        let rate = y[7];
        let (d, _, drive, friction) = self.evaluate(node, y);
        // The cable's work on the payload and on the boom cancel: the drive
        // and the friction act on the system instead.
        let m = self.mass;
        let mut e = [0.0; EXTRAS];
        e[1] = drive * rate;
        e[2] = friction * rate;
        e[3] = -m * d.drag_power;
        e[4] = m * d.hoist_power;
        e[5] = m * d.trolley_power;
        e[TORQUE] = drive - friction - m * self.drag * dynamics::axial_momentum_per_mass(&d);
        e
    }

    #[inline]
    fn kinematic_rates(&self, y: &[f64; 9], r: &mut [f64; 9]) {
        put(r, 0, vec3(y, 4).cross(vec3(y, 0)));
        r[3] = y[7];
    }
}

/// The stage solver of a run on the general step, for its kind of state.
// One per model, made once and never moved on a step: boxing the larger
// variant would only add an indirection to every step.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
pub enum GeneralSolver {
    Prescribed(StageSolver<6>),
    Driven(StageSolver<9>),
}

impl GeneralSolver {
    /// The solver for a run with (`driven`) or without a driven boom.
    pub fn new(driven: bool) -> Self {
        if driven {
            GeneralSolver::Driven(StageSolver::default())
        } else {
            GeneralSolver::Prescribed(StageSolver::default())
        }
    }

    /// Forgets the stage history (a corner of the motions).
    pub fn reset_predictor(&mut self) {
        match self {
            GeneralSolver::Prescribed(s) => s.reset_predictor(),
            GeneralSolver::Driven(s) => s.reset_predictor(),
        }
    }

    /// What the steps cost so far.
    pub fn counters(&self) -> super::stage_solver::Counters {
        match self {
            GeneralSolver::Prescribed(s) => s.counters(),
            GeneralSolver::Driven(s) => s.counters(),
        }
    }
}

/// What one general step gives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeneralStepped {
    /// u and Ω at the step's end (boom axes).
    pub cable: DVec3,
    pub spin: DVec3,
    /// A driven boom's (φ, φ̇, ∫ rate error) at the step's end.
    pub boom: [f64; 3],
    /// The work of each power over the step, J, in the order of [`super::Work`].
    pub work: [f64; 6],
    /// The angular impulse of the external torques over the step, N·m·s.
    pub impulse: f64,
    /// The stage solver's [`Stepped::surprise`].
    pub surprise: Option<f64>,
}

/// One Gauss–Legendre step of size `h` from time `t` of the general
/// equations for the state (u, Ω, boom) of the crane of `p` following
/// `motions` (its boom `driven` through its inertia, or prescribed);
/// `None` if the stage equations did not converge.
#[allow(clippy::too_many_arguments)] // the step's whole state
pub fn step(
    p: &Params,
    motions: &Motions,
    driven: Option<&Driven>,
    t: f64,
    h: f64,
    (u0, w0, b0): (DVec3, DVec3, [f64; 3]),
    solver: &mut GeneralSolver,
) -> Option<GeneralStepped> {
    let nodes: [Kinematics; S] = std::array::from_fn(|i| motions.at(t + C[i] * h));
    let work = |s: &Stepped<6>| -> [f64; 6] { std::array::from_fn(|i| s.extras[i]) };
    match (solver, driven) {
        (GeneralSolver::Driven(solver), Some(driven)) => {
            let sys = DrivenBoom {
                nodes,
                reference: std::array::from_fn(|i| driven.reference.state(t + C[i] * h).rate),
                driven,
                stiffness: driven.drive.stiffness(p.mass, p.radius),
                gravity: p.gravity,
                drag: p.drag,
                mass: p.mass,
            };
            let y0 = [u0.x, u0.y, u0.z, b0[0], w0.x, w0.y, w0.z, b0[1], b0[2]];
            let s = solver.step(&sys, h, &y0)?;
            let y = &s.state;
            Some(GeneralStepped {
                cable: vec3(y, 0),
                spin: vec3(y, 4),
                boom: [y[3], y[7], y[8]],
                work: std::array::from_fn(|i| s.extras[i]),
                impulse: s.extras[TORQUE],
                surprise: s.surprise,
            })
        }
        (GeneralSolver::Prescribed(solver), None) => {
            let sys = Prescribed {
                nodes,
                gravity: p.gravity,
                drag: p.drag,
                mass: p.mass,
            };
            let y0 = [u0.x, u0.y, u0.z, w0.x, w0.y, w0.z];
            let s = solver.step(&sys, h, &y0)?;
            Some(GeneralStepped {
                cable: vec3(&s.state, 0),
                spin: vec3(&s.state, 3),
                boom: b0,
                work: work(&s),
                impulse: 0.0,
                surprise: s.surprise,
            })
        }
        // A solver made for the other kind of run: never, by construction.
        _ => None,
    }
}
