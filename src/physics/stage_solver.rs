//! The nonlinear stage solver of the 4-stage Gauss–Legendre method for a
//! general system y' = f(t, y), y ∈ ℝ^N ([`StageSystem`]): the stage
//! equations
//!
//! ```text
//! Z_i = h Σ_j a_ij f(t0 + c_j h, y0 + Z_j),   i = 1..4,      y1 = y0 + Σ_i d_i Z_i  (dᵀ = bᵀ A⁻¹)
//! ```
//!
//! solved to round-off by one of two iterations, chosen per step:
//!
//! * **block Gauss–Seidel sweeps** (fixed point): the kinematic components
//!   (u̇ = Ω × u, cheap and depending on the state alone) first, their new
//!   values used at once for the rest. A sweep costs one evaluation of f
//!   per node and shrinks the error by about h times the fastest rate of the
//!   problem, so it serves while that product is well below one;
//! * **simplified Newton**: (I − h A ⊗ J) ΔZ = −(Z − h (A ⊗ I) F(Z)), with J
//!   the Jacobian of f by finite differences (at the step's start, again at
//!   the mid-stages when the iteration slows), the matrix split by the
//!   diagonalised tableau ([`Diagonalised`]) into two complex N × N systems
//!   ([`super::linalg::ComplexLu`]), their LUs reused over the following
//!   steps while the iteration converges quickly. It converges at any step,
//!   so a fast mode (a light boom under a heavy payload, a stiff drive) no
//!   longer sets the step;
//! * and where that fails, **full Newton**: a Jacobian at each node, the
//!   4N × 4N system solved by LU ([`super::linalg::Lu`]) and each update
//!   halved until the residual falls, for stages that straddle a sharp turn
//!   of f (a speed drive's tanh torque limit under a large gain).
//!
//! A step starts on the fixed point while the last steps converged there in
//! a few sweeps, and on Newton after the sweeps diverged or were slow from
//! the predictor's guess (a plain guess, after the step size changed,
//! starts far off: its many sweeps say nothing of the next step); in
//! Newton mode every [`PROBE_EVERY`]th step tries the sweeps first again.
//! Both start from the [`StagePredictor`]'s guess: the last two steps'
//! stage derivatives extrapolated. Where Newton fails from it (a fast mode
//! stepped over, whose stage derivatives are not smooth) it starts again
//! from Z = 0, and starts there on the next steps while that serves (until
//! the next probe). A failed Newton solve leaves no Jacobian or LU for the
//! next step: one taken at stages far off served no step.
//!
//! The update y1 = y0 + Σ d_i Z_i (instead of h Σ b_i f_i, the same in
//! exact arithmetic) keeps a stiff component exact to round-off: it uses the
//! converged increments, not derivatives that a stiff Jacobian amplifies
//! the last iteration's round-off in.
//!
//! What it guarantees: the stage equations are solved to within a few ulp
//! of the state's components (judged on the increments, rate components
//! times h); every quadratic invariant of f is then kept to round-off, as
//! by the method itself. It gives up (`None`, the caller halves the step)
//! only when no iteration converges; the step halves and the machines of
//! the parameter table run (`tests/stiff.rs`, `tests/properties.rs`). [`Counters`] say what a run cost.

// Stage arithmetic: one index runs over several arrays at once (nodes,
// components, tableau rows), as the formulas are written.
#![allow(clippy::needless_range_loop)]

use super::gauss_legendre::{Diagonalised, A, B, C, S};
use super::linalg::{Complex, ComplexLu, Lu};

/// How many quantities a system integrates alongside its state (powers,
/// an angular impulse), by the same quadrature.
pub const EXTRAS: usize = 8;

/// Values of N components at the S nodes, component-major (`z[c][i]` is
/// component c at node i), so that the stage arithmetic is plain loops.
pub type Stages<const N: usize> = [[f64; S]; N];

/// A system y' = f(t, y) as the stage solver sees it: the rates at each of
/// a step's nodes (whose times and prescribed inputs the system holds).
pub trait StageSystem<const N: usize> {
    /// The leading components whose rates depend on the state alone and
    /// are cheap ([`StageSystem::kinematic_rates`]); a sweep updates them
    /// first.
    const KINEMATIC: usize;

    /// Whether component `c` is a rate (an angular velocity, a slew rate):
    /// its convergence is judged on h times its change, in the units of the
    /// other components.
    fn is_rate(c: usize) -> bool;

    /// A rate component's change is judged against its size, or this if
    /// that is larger (in the rate's units; by default 1/h, a rate whose
    /// change over the step h is one radian of the kinematic components);
    /// smaller for a rate that a large slope turns into a torque whose work
    /// the energy ledger integrates.
    fn rate_floor(&self, _c: usize, h: f64) -> f64 {
        1.0 / h
    }

    /// f at `node` for the state `y` into `rates`.
    fn rates(&self, node: usize, y: &[f64; N], rates: &mut [f64; N]);

    /// The quantities integrated alongside at `node` for the state `y` (W
    /// for powers, N·m for a torque), asked once per node at the converged
    /// stages.
    fn extras(&self, node: usize, y: &[f64; N]) -> [f64; EXTRAS];

    /// The kinematic rates alone (the first [`StageSystem::KINEMATIC`] of
    /// `rates`).
    fn kinematic_rates(&self, y: &[f64; N], rates: &mut [f64; N]);

    /// The kinematic rates at every node for the stages y0 + Z (node i:
    /// `y0[c] + z[c][i]`), into the first [`StageSystem::KINEMATIC`]
    /// components of `f`. By default node by node through
    /// [`StageSystem::kinematic_rates`]; a system may evaluate the nodes
    /// side by side.
    #[inline]
    fn kinematic_node_rates(&self, y0: &[f64; N], z: &Stages<N>, f: &mut Stages<N>) {
        let mut r = [0.0; N];
        for i in 0..S {
            let y: [f64; N] = std::array::from_fn(|c| y0[c] + z[c][i]);
            self.kinematic_rates(&y, &mut r);
            for c in 0..Self::KINEMATIC {
                f[c][i] = r[c];
            }
        }
    }

    /// The rates after the kinematic ones (components
    /// [`StageSystem::KINEMATIC`]`..N`) at every node, for the stages
    /// y0 + Z (node i: `y0[c] + z[c][i]`), into `f`. By default node by
    /// node through [`StageSystem::rates`]; a system may evaluate the
    /// nodes side by side.
    #[inline]
    fn dynamic_rates(&self, y0: &[f64; N], z: &Stages<N>, f: &mut Stages<N>) {
        node_by_node(self, y0, z, f);
    }

    /// [`StageSystem::extras`] at every node for the stages y0 + Z. By
    /// default node by node; a system may evaluate the nodes side by side.
    #[inline]
    fn node_extras(&self, y0: &[f64; N], z: &Stages<N>) -> [[f64; EXTRAS]; S] {
        std::array::from_fn(|i| {
            let y: [f64; N] = std::array::from_fn(|c| y0[c] + z[c][i]);
            self.extras(i, &y)
        })
    }

    /// f at the step's start for the state `y` into `rates`, where the
    /// system has it (a step from a corner, [`StageSolver::corner`]); false
    /// where it has not.
    fn start_rates(&self, _y: &[f64; N], _rates: &mut [f64; N]) -> bool {
        false
    }
}

/// [`StageSystem::dynamic_rates`] node by node.
#[inline]
pub fn node_by_node<const N: usize, Sys: StageSystem<N> + ?Sized>(
    sys: &Sys,
    y0: &[f64; N],
    z: &Stages<N>,
    f: &mut Stages<N>,
) {
    let mut r = [0.0; N];
    for i in 0..S {
        let y: [f64; N] = std::array::from_fn(|c| y0[c] + z[c][i]);
        sys.rates(i, &y, &mut r);
        for c in Sys::KINEMATIC..N {
            f[c][i] = r[c];
        }
    }
}

/// f at every node for the stages y0 + Z into `f`, the nodes side by
/// side ([`StageSystem::kinematic_node_rates`], then
/// [`StageSystem::dynamic_rates`]: the same bits as
/// [`StageSystem::rates`] node by node).
#[inline(always)]
fn all_rates<const N: usize, Sys: StageSystem<N>>(
    sys: &Sys,
    y0: &[f64; N],
    z: &Stages<N>,
    f: &mut Stages<N>,
) {
    sys.kinematic_node_rates(y0, z, f);
    sys.dynamic_rates(y0, z, f);
}

/// What a run's stage solves cost.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Counters {
    /// Steps taken.
    pub steps: u64,
    /// Steps solved by Newton (the rest by the sweeps).
    pub newton_steps: u64,
    /// Evaluations of f at one node.
    pub evaluations: u64,
    /// Gauss–Seidel sweeps.
    pub sweeps: u64,
    /// Newton iterations.
    pub newton_iterations: u64,
    /// Jacobians by finite differences.
    pub jacobians: u64,
    /// LU factorisations of the Newton matrix.
    pub factorisations: u64,
    /// Steps that did not converge (the caller then halves them).
    pub failures: u64,
}

/// One step's result.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stepped<const N: usize> {
    /// y1.
    pub state: [f64; N],
    /// h Σ b_i e_i of the extras at the converged stages.
    pub extras: [f64; EXTRAS],
    /// How far the predictor's guess was from the converged increments
    /// (weighted as the convergence is), relative to the increments' size,
    /// when the sweeps solved a step the predictor guessed: near 0 where
    /// the motion is smooth over the last steps, of order 1 where something
    /// turned within the step (a drive leaving its torque limit).
    pub surprise: Option<f64>,
}

/// Most sweeps of one step before it goes to Newton.
const MAX_SWEEPS: usize = 40;
/// Most Newton iterations of one step (all its Jacobians together).
const MAX_NEWTON: usize = 30;
/// A converged fixed-point step from the predictor's guess that took more
/// sweeps than this (about what a simplified Newton step costs) sends the
/// next step to Newton. (From a plain guess, after a change of the step
/// size, the sweeps start far off and take more; the next step, predicted,
/// starts near.)
const SLOW_SWEEPS: usize = 16;
/// In Newton mode every this many steps try the sweeps first again: the
/// problem may have become non-stiff (a hoist paid out, a drive let go).
const PROBE_EVERY: u64 = 32;
/// Newton iterations contracting slower than this recompute the Jacobian.
const SLOW_NEWTON: f64 = 0.25;
/// Most Jacobians recomputed within one step.
const MAX_UPDATES: usize = 3;
/// The weighted update below which the full Newton fallback accepts an
/// iteration that no longer contracts (its round-off floor).
const STALLED_FULL: f64 = 1e-10;

/// dᵀ = bᵀ A⁻¹: y1 = y0 + Σ d_i Z_i.
fn update_weights() -> [f64; S] {
    static WEIGHTS: std::sync::OnceLock<[f64; S]> = std::sync::OnceLock::new();
    *WEIGHTS.get_or_init(solve_update_weights)
}

/// [`update_weights`]' solve.
fn solve_update_weights() -> [f64; S] {
    let mut lu = Lu::new(S);
    for r in 0..S {
        for c in 0..S {
            lu.matrix_mut()[r * S + c] = A[c][r];
        }
    }
    let mut d = B.to_vec();
    // Aᵀ is well conditioned (the tableau's): it factors.
    let solved = lu.factor() && lu.solve(&mut d);
    debug_assert!(solved);
    std::array::from_fn(|i| d[i])
}

/// The first guess of a step's increments from the last two steps' stage
/// derivatives (of the same size h), on the degree-7 polynomial through
/// their eight nodes, turned into increments Z_i = h Σ_k a_ik f(1 + c_k):
/// the general form of [`super::gauss_legendre::Predictor`]. With one step
/// of history (the second step after a corner), the cubic through its
/// four nodes.
#[derive(Debug, Clone)]
pub struct StagePredictor<const N: usize> {
    /// Stage derivatives by component: the older step's nodes, then the last step's.
    history: [[f64; 2 * S]; N],
    len: usize,
    h: f64,
    weights: [[f64; 2 * S]; S],
    weights_one: [[f64; S]; S],
    /// Whether the next step starts at a corner of the motions: guessed
    /// from the last step's cubic and the jump of the rates at its start,
    /// after which the history before the corner is forgotten.
    corner: bool,
}

impl<const N: usize> Default for StagePredictor<N> {
    fn default() -> Self {
        StagePredictor {
            history: [[0.0; 2 * S]; N],
            len: 0,
            h: 0.0,
            weights: [[0.0; 2 * S]; S],
            weights_one: [[0.0; S]; S],
            corner: false,
        }
    }
}

/// What a step's first guess came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Guess {
    /// The stage derivatives at y0 (no history of this step size).
    Plain,
    /// The last step's alone.
    OneStep,
    /// The last two steps'.
    TwoSteps,
    /// The last step's cubic, continued across a corner: the caller adds
    /// the rates' jump there.
    Corner,
}

impl<const N: usize> StagePredictor<N> {
    /// Forgets the history (a changed step, a failed one).
    pub fn reset(&mut self) {
        self.len = 0;
        self.corner = false;
    }

    /// The next step starts at a corner of the motions.
    pub fn corner(&mut self) {
        self.corner = true;
    }

    /// The last step's cubic at its end, per component: the rates the
    /// motion before a corner would have had at the next step's start.
    fn continued(&self) -> [f64; N] {
        let e = super::gauss_legendre::one_step_end_weights();
        std::array::from_fn(|c| {
            e.iter()
                .zip(&self.history[c][S..])
                .map(|(a, b)| a * b)
                .sum()
        })
    }

    fn same_step(&self, h: f64) -> bool {
        (h - self.h).abs() <= 1e-6 * h
    }

    /// Records the stage derivatives `f` of a step of size `h`.
    fn push(&mut self, h: f64, f: &Stages<N>) {
        if std::mem::take(&mut self.corner) {
            // What came before the corner extrapolates nothing after it.
            self.len = 0;
        }
        if !self.same_step(h) {
            self.len = 0;
            self.h = h;
            self.weights = super::gauss_legendre::extrapolation_weights(h);
            self.weights_one = super::gauss_legendre::one_step_extrapolation_weights(h);
        }
        for (hist, new) in self.history.iter_mut().zip(f) {
            hist.copy_within(S..2 * S, 0);
            hist[S..2 * S].copy_from_slice(new);
        }
        self.len = (self.len + 1).min(2);
    }

    /// The increments for a step of size `h`, if a step of that size came
    /// before ([`Guess::Plain`] otherwise, `z` untouched).
    fn guess(&self, h: f64, z: &mut Stages<N>) -> Guess {
        if self.len == 0 || !self.same_step(h) {
            return Guess::Plain;
        }
        if self.len == 1 || self.corner {
            for (zc, hist) in z.iter_mut().zip(&self.history) {
                for (zi, w) in zc.iter_mut().zip(&self.weights_one) {
                    *zi = w.iter().zip(&hist[S..]).map(|(a, b)| a * b).sum();
                }
            }
            return if self.corner {
                Guess::Corner
            } else {
                Guess::OneStep
            };
        }
        for (zc, hist) in z.iter_mut().zip(&self.history) {
            for (zi, w) in zc.iter_mut().zip(&self.weights) {
                *zi = w.iter().zip(hist).map(|(a, b)| a * b).sum();
            }
        }
        Guess::TwoSteps
    }
}

/// Which iteration the next step starts with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Mode {
    FixedPoint,
    Newton,
}

/// The stage solver of one run: its predictor, its mode, the Jacobian and
/// the LU it reuses, and the counters. Allocates once, when made.
#[derive(Debug, Clone)]
pub struct StageSolver<const N: usize> {
    predictor: StagePredictor<N>,
    mode: Mode,
    /// ∂f/∂y at the start of the step it was computed for, row-major.
    jacobian: Vec<f64>,
    jacobian_fresh: bool,
    have_jacobian: bool,
    /// The LUs of γ_k/h − J (the Newton matrix I − h A ⊗ J split by the
    /// diagonalised tableau) for `lu_h`.
    lu: [ComplexLu<N>; 2],
    lu_h: f64,
    tableau: Diagonalised,
    d: [f64; S],
    /// Sweeps the last fixed-point step took.
    sweeps_hint: usize,
    /// Newton steps since the sweeps were last tried.
    since_probe: u64,
    /// Whether Newton starts from Z = 0 rather than the predictor's guess
    /// (the guess failed and Z = 0 served on the last step that tried both).
    zero_start: bool,
    /// The full Newton fallback's 4N × 4N matrix, its four per-node
    /// Jacobians (row-major, node after node) and its right-hand side, made
    /// on its first use.
    full: Option<(Lu, Vec<f64>, Vec<f64>)>,
    counters: Counters,
}

impl<const N: usize> Default for StageSolver<N> {
    fn default() -> Self {
        StageSolver {
            predictor: StagePredictor::default(),
            mode: Mode::FixedPoint,
            jacobian: vec![0.0; N * N],
            jacobian_fresh: false,
            have_jacobian: false,
            lu: [ComplexLu::default(); 2],
            lu_h: f64::NAN,
            tableau: Diagonalised::shared(),
            d: update_weights(),
            sweeps_hint: 0,
            since_probe: 0,
            zero_start: false,
            full: None,
            counters: Counters::default(),
        }
    }
}

/// Z_i = h Σ_j a_ij f_j, component by component.
#[inline(always)]
fn combine<const N: usize>(h: f64, f: &Stages<N>, z: &mut Stages<N>, from: usize, to: usize) {
    for c in from..to {
        let fc = &f[c];
        for (i, row) in A.iter().enumerate() {
            z[c][i] = h * (row[0] * fc[0] + row[1] * fc[1] + row[2] * fc[2] + row[3] * fc[3]);
        }
    }
}

impl<const N: usize> StageSolver<N> {
    /// What the run's steps cost so far.
    pub fn counters(&self) -> Counters {
        self.counters
    }

    /// Forgets the stage history.
    pub fn reset_predictor(&mut self) {
        self.predictor.reset();
    }

    /// The next step starts at a corner of the motions (an acceleration
    /// changes there): it is guessed from the last step's cubic continued
    /// plus the jump of the rates at its start
    /// ([`StageSystem::start_rates`]; Z_i += h c_i Δf, one evaluation
    /// instead of a plain guess's four), and the history before the corner
    /// is then forgotten.
    pub fn corner(&mut self) {
        self.predictor.corner();
    }

    /// Whether the next step starts at a corner ([`StageSolver::corner`]).
    pub fn at_corner(&self) -> bool {
        self.predictor.corner
    }

    /// The size of component `c`'s values over the step, for judging a
    /// change of it: at least 1 (a unit vector, an angle in rad), rates
    /// times h at least their [`StageSystem::rate_floor`].
    /// (The weight a change of component `c` is judged with: h for rates,
    /// over that size.)
    #[inline]
    fn weights<Sys: StageSystem<N>>(sys: &Sys, h: f64, y0: &[f64; N], z: &Stages<N>) -> [f64; N] {
        std::array::from_fn(|c| {
            let mut m = y0[c].abs();
            for v in z[c] {
                let x = (y0[c] + v).abs();
                m = if x > m { x } else { m };
            }
            if Sys::is_rate(c) {
                1.0 / m.max(sys.rate_floor(c, h))
            } else {
                1.0 / m.max(1.0)
            }
        })
    }

    /// The largest weighted change between `a` and `b` over components `from..to`.
    #[inline]
    fn change(weights: &[f64; N], a: &Stages<N>, b: &Stages<N>, from: usize, to: usize) -> f64 {
        // Not `f64::max`, which spends instructions on NaN: a NaN here shows
        // up in the step's result, which is checked.
        // A running maximum a node (independent lanes, taken side by side).
        let mut m = [0.0f64; S];
        for c in from..to {
            let w = weights[c];
            for i in 0..S {
                let d = (a[c][i] - b[c][i]).abs() * w;
                m[i] = if d > m[i] { d } else { m[i] };
            }
        }
        let (m01, m23) = (
            if m[1] > m[0] { m[1] } else { m[0] },
            if m[3] > m[2] { m[3] } else { m[2] },
        );
        if m23 > m01 {
            m23
        } else {
            m01
        }
    }

    /// One step of size `h` from `y0` of `sys` (whose node times are those
    /// of this step); `None` when neither iteration converged.
    pub fn step<Sys: StageSystem<N>>(
        &mut self,
        sys: &Sys,
        h: f64,
        y0: &[f64; N],
    ) -> Option<Stepped<N>> {
        let mut z: Stages<N> = [[0.0; S]; N];
        let mut f: Stages<N> = [[0.0; S]; N];
        let mut guessed = self.predictor.guess(h, &mut z);
        if guessed == Guess::Corner {
            let mut now = [0.0; N];
            if sys.start_rates(y0, &mut now) {
                self.counters.evaluations += 1;
                let before = self.predictor.continued();
                for (c, zc) in z.iter_mut().enumerate() {
                    let jump = now[c] - before[c];
                    for (zi, ci) in zc.iter_mut().zip(C) {
                        *zi += h * ci * jump;
                    }
                }
            } else {
                guessed = Guess::Plain;
            }
        }
        let predicted = guessed != Guess::Plain;
        if !predicted {
            self.plain_guess(sys, h, y0, &mut z);
        }
        let guess = z;
        // In Newton mode, now and then the sweeps first again.
        let probe = self.mode == Mode::Newton && self.since_probe >= PROBE_EVERY;
        if probe || self.mode == Mode::FixedPoint {
            self.since_probe = 0;
            // The predictor's guess tried first again too.
            self.zero_start = false;
        } else {
            self.since_probe += 1;
        }
        let mut done = (self.mode == Mode::FixedPoint || probe)
            && self.sweeps(sys, (h, predicted), y0, &mut z, &mut f);
        if !done {
            self.mode = Mode::Newton;
            self.counters.newton_steps += 1;
            // The predictor extrapolates smooth stage derivatives; those of
            // a fast mode stepped over are not: where its guess fails, once
            // more from the stages at y0 (Z = 0, where a stiff mode's stages
            // are near), and the next steps start there while that serves.
            let zero = [[0.0; S]; N];
            let from_zero = predicted && self.zero_start;
            z = if from_zero { zero } else { guess };
            done = self.newton(sys, h, y0, &mut z, &mut f);
            if !done && predicted {
                z = if from_zero { guess } else { zero };
                done = self.newton(sys, h, y0, &mut z, &mut f);
                self.zero_start = done != from_zero;
            }
            // The stages straddle a sharp turn of the rates (a drive's
            // torque limit under a large gain): one Jacobian cannot serve
            // all four nodes.
            if !done {
                z = [[0.0; S]; N];
                done = self.full_newton(sys, h, y0, &mut z, &mut f);
            }
        }
        if !done {
            self.counters.failures += 1;
            self.predictor.reset();
            return None;
        }
        let state: [f64; N] = std::array::from_fn(|c| {
            y0[c]
                + self.d[0] * z[c][0]
                + self.d[1] * z[c][1]
                + self.d[2] * z[c][2]
                + self.d[3] * z[c][3]
        });
        let extras = sys.node_extras(y0, &z);
        let integrated: [f64; EXTRAS] =
            std::array::from_fn(|e| h * (0..S).map(|i| B[i] * extras[i][e]).sum::<f64>());
        // Judged on the full predictor only (the cubic of one step misses
        // more on any motion).
        let surprise =
            (guessed == Guess::TwoSteps && self.mode == Mode::FixedPoint && self.sweeps_hint > 0)
                .then(|| {
                    let weights = Self::weights(sys, h, y0, &z);
                    let miss = Self::change(&weights, &guess, &z, 0, N);
                    let size = Self::change(&weights, &z, &[[0.0; S]; N], 0, N);
                    miss / size.max(f64::MIN_POSITIVE)
                });
        if !(state.iter().all(|v| v.is_finite()) && integrated.iter().all(|v| v.is_finite())) {
            self.counters.failures += 1;
            self.predictor.reset();
            return None;
        }
        self.predictor.push(h, &f);
        self.counters.steps += 1;
        Some(Stepped {
            state,
            extras: integrated,
            surprise,
        })
    }

    /// The increments h A f(t_i, y0): the first guess without a predictor.
    fn plain_guess<Sys: StageSystem<N>>(
        &mut self,
        sys: &Sys,
        h: f64,
        y0: &[f64; N],
        z: &mut Stages<N>,
    ) {
        let mut f: Stages<N> = [[0.0; S]; N];
        let mut r = [0.0; N];
        for i in 0..S {
            sys.rates(i, y0, &mut r);
            for c in 0..N {
                f[c][i] = r[c];
            }
        }
        self.counters.evaluations += S as u64;
        combine(h, &f, z, 0, N);
    }

    /// Block Gauss–Seidel sweeps from `z` for a step of size `h`, `predicted`
    /// where `z` is the predictor's guess; true when converged (`f` then at
    /// the converged stages). A converged step from the predictor's guess
    /// that took more than [`SLOW_SWEEPS`] sends the next step to Newton.
    ///
    /// Long: the block Gauss–Seidel sweep (kinematic components first, then the
    /// rest) and its convergence tests in one hot loop.
    fn sweeps<Sys: StageSystem<N>>(
        &mut self,
        sys: &Sys,
        (h, predicted): (f64, bool),
        y0: &[f64; N],
        z: &mut Stages<N>,
        f: &mut Stages<N>,
    ) -> bool {
        let k = Sys::KINEMATIC;
        let tol = 4.0 * f64::EPSILON;
        let mut prev = f64::INFINITY;
        let mut next = *z;
        let weights = Self::weights(sys, h, y0, z);
        // The last step's sweeps but two run untested.
        let untested = self.sweeps_hint.saturating_sub(2);
        for sweep in 0..MAX_SWEEPS {
            self.counters.sweeps += 1;
            // The kinematic components from the current stages.
            sys.kinematic_node_rates(y0, z, f);
            combine(h, f, &mut next, 0, k);
            let tested = sweep >= untested;
            let change_k = if tested {
                Self::change(&weights, &next, z, 0, k)
            } else {
                0.0
            };
            z[..k].copy_from_slice(&next[..k]);
            // The rest from the new kinematic stages.
            sys.dynamic_rates(y0, z, f);
            self.counters.evaluations += S as u64;
            combine(h, f, &mut next, k, N);
            let change_d = if tested {
                Self::change(&weights, &next, z, k, N)
            } else {
                0.0
            };
            z[k..].copy_from_slice(&next[k..]);
            if !tested {
                continue;
            }
            let change = change_k.max(change_d);
            let rate = change / prev;
            // Converged: below round-off, or shrinking fast enough that the
            // next sweep would change nothing, or stalled at round-off.
            if change <= tol
                || (rate > 0.0 && rate < 0.5 && change * rate <= 0.1 * tol)
                || (rate >= 1.0 && change < 1e3 * tol)
            {
                self.sweeps_hint = sweep + 1;
                // Sweeps that cost more than a Newton iteration would:
                // Newton takes the next steps.
                self.mode = if predicted && sweep + 1 > SLOW_SWEEPS {
                    Mode::Newton
                } else {
                    Mode::FixedPoint
                };
                return true;
            }
            // Diverging or too slow to be worth it: Newton takes this step.
            if (sweep >= untested + 2 && rate > 0.5) || !change.is_finite() {
                self.sweeps_hint = 0;
                return false;
            }
            prev = change;
        }
        self.sweeps_hint = 0;
        false
    }

    /// The Jacobian of f at (`node`, `y0`) by forward differences.
    fn compute_jacobian<Sys: StageSystem<N>>(&mut self, sys: &Sys, node: usize, y0: &[f64; N]) {
        let mut base = [0.0; N];
        sys.rates(node, y0, &mut base);
        let mut r = [0.0; N];
        for d in 0..N {
            let delta = f64::EPSILON.sqrt() * y0[d].abs().max(1e-3);
            let mut y = *y0;
            y[d] += delta;
            let actual = y[d] - y0[d];
            sys.rates(node, &y, &mut r);
            for c in 0..N {
                self.jacobian[c * N + d] = (r[c] - base[c]) / actual;
            }
        }
        self.counters.evaluations += N as u64 + 1;
        self.counters.jacobians += 1;
        self.jacobian_fresh = true;
        self.have_jacobian = true;
        self.lu_h = f64::NAN;
    }

    /// Factors γ_k/h − J for `h` (k = 0, 2); false when singular. `lu_h`
    /// names only a factorisation that succeeded (a failed one, kept for
    /// its step size, had every later step of that size fail its solve).
    fn factor(&mut self, h: f64) -> bool {
        self.counters.factorisations += 1;
        let mut ok = true;
        for (lu, gamma) in self.lu.iter_mut().zip(self.tableau.gamma) {
            let g = gamma.scale(1.0 / h);
            let m = lu.matrix_mut();
            for c in 0..N {
                for d in 0..N {
                    let diagonal = if c == d { g } else { Complex::ZERO };
                    m[c][d] = diagonal - Complex::new(self.jacobian[c * N + d], 0.0);
                }
            }
            ok &= lu.factor();
        }
        self.lu_h = if ok { h } else { f64::NAN };
        ok
    }

    /// Solves (I − h A ⊗ J) ΔZ = R in place (`r` becomes ΔZ, both
    /// component-major) through the two complex systems.
    fn solve(&self, h: f64, r: &mut Stages<N>) -> bool {
        let t = &self.tableau;
        let mut v = [[Complex::ZERO; N]; 2];
        for k in 0..2 {
            let g = t.gamma[k].scale(1.0 / h);
            for c in 0..N {
                let mut q = Complex::ZERO;
                for i in 0..S {
                    q = q + t.t_inv[k][i].scale(r[c][i]);
                }
                v[k][c] = g * q;
            }
        }
        let [v0, v1] = &mut v;
        if !self.lu[0].solve_with(v0, &self.lu[1], v1) {
            return false;
        }
        for c in 0..N {
            for i in 0..S {
                let x = t.t[0][i] * v[0][c] + t.t[1][i] * v[1][c];
                r[c][i] = 2.0 * x.re;
            }
        }
        true
    }

    /// Simplified Newton from `z`; true when converged. The Jacobian is
    /// reused from earlier steps while the iteration contracts quickly;
    /// when it slows down, it is recomputed at the current stages (the
    /// step's middle), up to [`MAX_UPDATES`] times a step, so that a
    /// strongly nonlinear stiff step (a light boom whose effective inertia
    /// J + m R² u_x² changes within the step) still converges.
    ///
    /// Long: one simplified Newton solve (factorisation, iterations, the
    /// Jacobian refreshed, the convergence tests) in one place, as the method's
    /// papers write it, so that its stopping rules read together.
    fn newton<Sys: StageSystem<N>>(
        &mut self,
        sys: &Sys,
        h: f64,
        y0: &[f64; N],
        z: &mut Stages<N>,
        f: &mut Stages<N>,
    ) -> bool {
        let tol = 4.0 * f64::EPSILON;
        if !self.have_jacobian {
            self.compute_jacobian(sys, 0, y0);
        }
        let start = *z;
        let mut updates = 0;
        let mut prev = f64::INFINITY;
        let mut rhs: Stages<N> = [[0.0; S]; N];
        let mut converged = false;
        for _ in 0..MAX_NEWTON {
            // (Steps of one interval differ by round-off: the same LU.)
            let same_h = (h - self.lu_h).abs() <= 1e-6 * h; // false for a NaN lu_h
            if !same_h && !self.factor(h) {
                if updates >= MAX_UPDATES {
                    break;
                }
                updates += 1;
                *z = start;
                self.compute_jacobian(sys, 0, y0);
                prev = f64::INFINITY;
                continue;
            }
            self.counters.newton_iterations += 1;
            all_rates(sys, y0, z, f);
            self.counters.evaluations += S as u64;
            // R = −G = h (A ⊗ I) F − Z
            combine(h, f, &mut rhs, 0, N);
            for c in 0..N {
                for i in 0..S {
                    rhs[c][i] -= z[c][i];
                }
            }
            if !self.solve(h, &mut rhs) {
                break;
            }
            let weights = Self::weights(sys, h, y0, z);
            let change = Self::change(&weights, &rhs, &[[0.0; S]; N], 0, N);
            if !change.is_finite() {
                break;
            }
            for c in 0..N {
                for i in 0..S {
                    z[c][i] += rhs[c][i];
                }
            }
            let rate = change / prev;
            // Converged: at round-off, or contracting to it, or no longer
            // contracting within a few hundred ulp (the floor a stiff
            // system's round-off leaves).
            if change <= tol
                || (rate > 0.0 && rate < 0.5 && change * rate / (1.0 - rate) <= 0.1 * tol)
                || (rate > SLOW_NEWTON && change < 1e2 * tol)
            {
                converged = true;
                break;
            }
            if rate > SLOW_NEWTON && prev.is_finite() {
                if updates >= MAX_UPDATES {
                    break;
                }
                // A Jacobian for where the stages are now.
                updates += 1;
                let mid: [f64; N] = std::array::from_fn(|c| y0[c] + 0.5 * (z[c][1] + z[c][2]));
                self.compute_jacobian(sys, 1, &mid);
                prev = f64::INFINITY;
                continue;
            }
            prev = change;
        }
        if !converged {
            // Its Jacobian may have been taken at stages far off: the next
            // solve starts from a fresh one (and its LU).
            self.have_jacobian = false;
            return false;
        }
        // f at the converged stages themselves: the last
        // update may still be many ulp of a stiff rate.
        all_rates(sys, y0, z, f);
        self.counters.evaluations += S as u64;
        self.jacobian_fresh = false;
        true
    }
}

impl<const N: usize> StageSolver<N> {
    /// The residual of the stage equations, R = h (A ⊗ I) F(Z) − Z, with F
    /// evaluated into `f`, and its weighted size.
    fn stage_residual<Sys: StageSystem<N>>(
        sys: &Sys,
        h: f64,
        y0: &[f64; N],
        z: &Stages<N>,
        f: &mut Stages<N>,
        r: &mut Stages<N>,
    ) -> f64 {
        let mut rates = [0.0; N];
        for i in 0..S {
            let y: [f64; N] = std::array::from_fn(|c| y0[c] + z[c][i]);
            sys.rates(i, &y, &mut rates);
            for c in 0..N {
                f[c][i] = rates[c];
            }
        }
        combine(h, f, r, 0, N);
        for c in 0..N {
            for i in 0..S {
                r[c][i] -= z[c][i];
            }
        }
        let weights = Self::weights(sys, h, y0, z);
        Self::change(&weights, r, &[[0.0; S]; N], 0, N)
    }

    /// Full Newton on the stage equations, the last resort before the
    /// step is halved: a Jacobian at each node (by forward differences),
    /// the 4N × 4N system I − h (a_ij J_j) solved by LU, and each update
    /// halved until the weighted residual falls. Where the simplified
    /// iteration's one Jacobian fails, the nodes sit on different sides of
    /// a sharp turn of the rates: a speed loop's tanh torque limit under a
    /// gain orders of magnitude above J, stiff inside the band and not at
    /// all outside it.
    ///
    /// Long: one full Newton solve (per-node Jacobians, the 4N × 4N system, the
    /// backtracking) in one place, so that its stopping rules read together.
    fn full_newton<Sys: StageSystem<N>>(
        &mut self,
        sys: &Sys,
        h: f64,
        y0: &[f64; N],
        z: &mut Stages<N>,
        f: &mut Stages<N>,
    ) -> bool {
        let tol = 4.0 * f64::EPSILON;
        let n = S * N;
        let (lu, jac, delta) = self
            .full
            .get_or_insert_with(|| (Lu::new(n), vec![0.0; S * N * N], vec![0.0; n]));
        let mut r: Stages<N> = [[0.0; S]; N];
        let mut size = Self::stage_residual(sys, h, y0, z, f, &mut r);
        self.counters.evaluations += S as u64;
        let mut prev_change = f64::INFINITY;
        for _ in 0..MAX_NEWTON {
            self.counters.newton_iterations += 1;
            // Each node's Jacobian at its own stage.
            let mut base = [0.0; N];
            let mut moved = [0.0; N];
            for i in 0..S {
                let y: [f64; N] = std::array::from_fn(|c| y0[c] + z[c][i]);
                sys.rates(i, &y, &mut base);
                for d in 0..N {
                    let delta = f64::EPSILON.sqrt() * y[d].abs().max(1e-3);
                    let mut yp = y;
                    yp[d] += delta;
                    let actual = yp[d] - y[d];
                    sys.rates(i, &yp, &mut moved);
                    for c in 0..N {
                        jac[(i * N + c) * N + d] = (moved[c] - base[c]) / actual;
                    }
                }
            }
            self.counters.evaluations += (S * (N + 1)) as u64;
            self.counters.jacobians += S as u64;
            // Unknowns ordered (node, component): row (i, c), column (j, d).
            let m = lu.matrix_mut();
            for i in 0..S {
                for c in 0..N {
                    let row = (i * N + c) * n;
                    for j in 0..S {
                        for d in 0..N {
                            let identity = if i == j && c == d { 1.0 } else { 0.0 };
                            m[row + j * N + d] = identity - h * A[i][j] * jac[(j * N + c) * N + d];
                        }
                    }
                }
            }
            self.counters.factorisations += 1;
            if !lu.factor() {
                return false;
            }
            for (k, v) in delta.iter_mut().enumerate() {
                *v = r[k % N][k / N];
            }
            if !lu.solve(delta) {
                return false;
            }
            let step: Stages<N> =
                std::array::from_fn(|c| std::array::from_fn(|i| delta[i * N + c]));
            let weights = Self::weights(sys, h, y0, z);
            let change = Self::change(&weights, &step, &[[0.0; S]; N], 0, N);
            if !change.is_finite() {
                return false;
            }
            // Backtracking: the full update where it lowers the residual,
            // else halves of it.
            let mut t = 1.0;
            let mut accepted = false;
            for _ in 0..12 {
                let trial: Stages<N> =
                    std::array::from_fn(|c| std::array::from_fn(|i| z[c][i] + t * step[c][i]));
                let mut rt = [[0.0; S]; N];
                let mut ft = [[0.0; S]; N];
                let st = Self::stage_residual(sys, h, y0, &trial, &mut ft, &mut rt);
                self.counters.evaluations += S as u64;
                if st.is_finite() && (st < size || st <= tol) {
                    (*z, *f, r, size) = (trial, ft, rt, st);
                    accepted = true;
                    break;
                }
                t *= 0.5;
            }
            // Converged: the update at round-off; or no longer shrinking
            // (the floor the round-off of rates a million million times
            // the motion's leaves, where a drive's slope over J is huge)
            // while below STALLED_FULL.
            if change <= tol || size <= tol || (change < STALLED_FULL && change > 0.5 * prev_change)
            {
                return accepted || change <= tol;
            }
            if !accepted {
                return false;
            }
            prev_change = change;
        }
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// y = (x, v): x' = v, v' = −ω² x − 2ζω v (a damped oscillator, stiff
    /// for a large ω or ζω), with the energy's rate as an extra.
    struct Oscillator {
        omega: f64,
        zeta: f64,
    }

    impl StageSystem<2> for Oscillator {
        const KINEMATIC: usize = 1;
        fn is_rate(c: usize) -> bool {
            c == 1
        }
        fn rates(&self, _node: usize, y: &[f64; 2], r: &mut [f64; 2]) {
            r[0] = y[1];
            r[1] = -self.omega * self.omega * y[0] - 2.0 * self.zeta * self.omega * y[1];
        }
        fn extras(&self, _node: usize, y: &[f64; 2]) -> [f64; EXTRAS] {
            let mut e = [0.0; EXTRAS];
            e[0] = -2.0 * self.zeta * self.omega * y[1] * y[1];
            e
        }
        fn kinematic_rates(&self, y: &[f64; 2], r: &mut [f64; 2]) {
            r[0] = y[1];
        }
    }

    fn energy(o: &Oscillator, y: &[f64; 2]) -> f64 {
        0.5 * (y[1] * y[1] + o.omega * o.omega * y[0] * y[0])
    }

    #[test]
    fn update_weights_are_b_times_a_inverse() {
        let d = update_weights();
        for j in 0..S {
            let s: f64 = (0..S).map(|i| d[i] * A[i][j]).sum();
            assert!((s - B[j]).abs() < 1e-15, "column {j}: {s} vs {}", B[j]);
        }
    }

    /// Slow: the sweeps take every step. Stiff (h ω = 1000): Newton does,
    /// and the undamped oscillator's energy, a quadratic invariant, is kept
    /// to round-off at that step; a damped one balances its dissipation.
    #[test]
    fn sweeps_when_slow_newton_when_stiff_invariants_kept() {
        for (omega, zeta, h, newton) in [
            (1.0, 0.0, 0.1, false),
            (1e4, 0.0, 0.1, true),
            (1e4, 0.3, 0.1, true),
        ] {
            let o = Oscillator { omega, zeta };
            let mut solver = StageSolver::<2>::default();
            let mut y = [1.0 / omega, 0.5];
            let e0 = energy(&o, &y);
            let mut lost = 0.0;
            for _ in 0..200 {
                let s = solver.step(&o, h, &y).expect("converges");
                y = s.state;
                lost += s.extras[0];
            }
            let c = solver.counters();
            assert_eq!(c.steps, 200);
            assert_eq!(c.failures, 0);
            if newton {
                assert!(c.newton_steps >= 199, "{c:?}");
                assert!(c.factorisations <= 3, "one LU reused: {c:?}");
            } else {
                assert_eq!(c.newton_steps, 0, "{c:?}");
            }
            let residual = energy(&o, &y) - e0 - lost;
            assert!(
                residual.abs() < 1e-12 * e0,
                "ω {omega} ζ {zeta}: residual {residual:e} of {e0:e}"
            );
            if zeta == 0.0 {
                // |R(iθ)| = 1 for Gauss–Legendre: the amplitude stays.
                assert!((energy(&o, &y) / e0 - 1.0).abs() < 1e-12);
            }
        }
    }

    /// On a non-stiff problem both iterations give the same step to round-off.
    #[test]
    fn newton_and_the_sweeps_agree() {
        let o = Oscillator {
            omega: 2.0,
            zeta: 0.1,
        };
        let y0 = [0.3, -0.2];
        let sweep = StageSolver::<2>::default().step(&o, 0.2, &y0).unwrap();
        let mut n = StageSolver::<2> {
            mode: Mode::Newton,
            ..Default::default()
        };
        let newton = n.step(&o, 0.2, &y0).unwrap();
        for c in 0..2 {
            assert!((sweep.state[c] - newton.state[c]).abs() < 1e-15);
        }
        // Exact solution to the method's order: e^{−ζωt} rotation.
        let exact = {
            let (w, z) = (2.0_f64, 0.1_f64);
            let wd = w * (1.0 - z * z).sqrt();
            let t = 0.2;
            let (x0, v0) = (y0[0], y0[1]);
            let b = (v0 + z * w * x0) / wd;
            (-z * w * t).exp() * (x0 * (wd * t).cos() + b * (wd * t).sin())
        };
        // One step at h ω = 0.4 of an order-8 method.
        assert!(
            (sweep.state[0] - exact).abs() < 1e-10,
            "{} vs {exact}",
            sweep.state[0]
        );
    }
}
