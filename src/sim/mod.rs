//! Running a model over time: an exact output grid, and one interface over
//! the linear and the nonlinear model. Simulated time never depends on how
//! often anyone looks: the grid has a fixed dt and a display samples it.
//!
//! * [`history`]: both models recorded on a grid, as the app, its plots and
//!   `slewsway render` read them.
//! * [`amplitude`]: the amplitude–frequency curve the app plots.
//! * [`measures`]: how a run settles, sways and what its drives do.
//! * [`pinned`]: earlier runs pinned beside the current one for comparison.

pub mod amplitude;
pub mod history;
pub mod measures;
pub mod operated;
pub mod pinned;
pub mod sensitivity;
pub mod task_env;

use crate::format;
use crate::physics::{
    antisway, ExactModel, IntegrationError, LinearModel, ModelKind, Motions, ParamError, Params,
    Sample,
};
use std::fmt;

/// Smallest output step, s.
pub const MIN_DT: f64 = 1e-5;
/// Largest output step, s.
pub const MAX_DT: f64 = 10.0;
/// Longest run, s.
pub const MAX_DURATION: f64 = 1e6;
/// Most rows one run may produce.
pub const MAX_ROWS: u64 = 20_000_000;

/// Times t_i = i·dt, i = 0..=n, computed so that each is the double nearest to
/// the exact multiple (for dt = 1/q with integer q, t_i = i/q: 0.03, not
/// 0.030000000000000002), and never accumulated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeGrid {
    dt: f64,
    per_second: Option<f64>,
    rows: u64,
}

impl TimeGrid {
    /// The grid from 0 to `duration` (inclusive when it is a multiple of `dt`).
    pub fn new(duration: f64, dt: f64) -> Result<Self, GridError> {
        if !(dt.is_finite() && (MIN_DT..=MAX_DT).contains(&dt)) {
            return Err(GridError::Dt(dt));
        }
        if !(duration.is_finite() && (0.0..=MAX_DURATION).contains(&duration)) {
            return Err(GridError::Duration(duration));
        }
        let q = (1.0 / dt).round();
        let per_second = (q >= 1.0 && (q * dt - 1.0).abs() < 1e-12).then_some(q);
        // Rows up to duration, tolerant of duration/dt landing a hair below an integer.
        let steps = (duration / dt * (1.0 + 1e-12)).floor() as u64;
        let rows = steps + 1;
        if rows > MAX_ROWS {
            return Err(GridError::TooManyRows(rows));
        }
        Ok(TimeGrid {
            dt,
            per_second,
            rows,
        })
    }

    /// Number of rows.
    pub fn len(&self) -> u64 {
        self.rows
    }

    /// Never empty (t = 0 is always a row); here for clippy's sake.
    pub fn is_empty(&self) -> bool {
        self.rows == 0
    }

    /// The step, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Time of row `i`, s.
    pub fn time(&self, i: u64) -> f64 {
        match self.per_second {
            Some(q) => i as f64 / q,
            None => i as f64 * self.dt,
        }
    }

    /// All the times.
    pub fn times(&self) -> impl Iterator<Item = f64> + '_ {
        (0..self.rows).map(|i| self.time(i))
    }
}

/// A time grid that cannot be used.
#[derive(Debug, Clone, PartialEq)]
pub enum GridError {
    /// dt out of range.
    Dt(f64),
    /// Duration out of range.
    Duration(f64),
    /// Too many rows.
    TooManyRows(u64),
}

impl fmt::Display for GridError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GridError::Dt(v) => {
                f.write_str(&format::out_of_range("time step dt", *v, "s", MIN_DT, MAX_DT))
            }
            GridError::Duration(v) => f.write_str(&format::out_of_range(
                "duration",
                *v,
                "s",
                0.0,
                MAX_DURATION,
            )),
            GridError::TooManyRows(n) => write!(
                f,
                "duration / dt gives {n} rows, more than the {MAX_ROWS} allowed; use a larger dt or a shorter duration"
            ),
        }
    }
}

impl std::error::Error for GridError {}

/// Any reason a run cannot be made.
#[derive(Debug, Clone, PartialEq)]
pub enum SimError {
    /// Bad or unsuitable parameters.
    Param(ParamError),
    /// Bad time grid.
    Grid(GridError),
    /// The integrator failed.
    Integration(IntegrationError),
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SimError::Param(e) => e.fmt(f),
            SimError::Grid(e) => e.fmt(f),
            SimError::Integration(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for SimError {}

impl From<ParamError> for SimError {
    fn from(e: ParamError) -> Self {
        SimError::Param(e)
    }
}
impl From<GridError> for SimError {
    fn from(e: GridError) -> Self {
        SimError::Grid(e)
    }
}
impl From<IntegrationError> for SimError {
    fn from(e: IntegrationError) -> Self {
        SimError::Integration(e)
    }
}

/// Either model behind one interface.
#[derive(Debug, Clone)]
pub enum Simulation {
    /// The analytic solution: any time, in any order.
    Linear(Box<LinearModel>),
    /// The exact model: stepped forward; going back restarts it.
    Nonlinear(Box<ExactModel>),
}

impl Simulation {
    /// The model `kind` for `params`; fails saying why it does not apply.
    pub fn new(kind: ModelKind, params: &Params) -> Result<Self, ParamError> {
        Ok(match kind {
            ModelKind::Linear => Simulation::Linear(Box::new(LinearModel::new(params)?)),
            ModelKind::Exact => Simulation::Nonlinear(Box::new(antisway::model(params)?)),
        })
    }

    /// Which model this is.
    pub fn kind(&self) -> ModelKind {
        match self {
            Simulation::Linear(_) => ModelKind::Linear,
            Simulation::Nonlinear(_) => ModelKind::Exact,
        }
    }

    /// The state at time `t` (s, ≥ 0).
    pub fn sample_at(&mut self, t: f64) -> Result<Sample, IntegrationError> {
        match self {
            Simulation::Linear(m) => Ok(m.sample(t)),
            Simulation::Nonlinear(m) => {
                if t < m.time() {
                    let (params, motions) = (*m.params(), m.motions().clone());
                    **m = ExactModel::new(&params, motions)
                        .map_err(|_| IntegrationError { t })?
                        .with_steps_of(m);
                }
                m.advance_to(t)?;
                Ok(m.sample())
            }
        }
    }
}

/// Runs `kind` on `params` over `grid`, calling `row` for each sample in order.
pub fn run_with(
    kind: ModelKind,
    params: &Params,
    grid: &TimeGrid,
    row: impl FnMut(&Sample),
) -> Result<(), SimError> {
    Simulation::new(kind, params)?.run(grid, row)
}

impl Simulation {
    /// Runs the model over `grid`, calling `row` for each sample in order.
    pub fn run(mut self, grid: &TimeGrid, mut row: impl FnMut(&Sample)) -> Result<(), SimError> {
        for t in grid.times() {
            let s = self.sample_at(t)?;
            if !s.is_finite() {
                return Err(SimError::Integration(IntegrationError { t }));
            }
            row(&s);
        }
        Ok(())
    }
}

/// Runs the exact model of the crane of `params` following `motions` (an
/// operator's command track) over `grid`, calling `row` for each sample.
pub fn run_motions_with(
    params: &Params,
    motions: Motions,
    grid: &TimeGrid,
    row: impl FnMut(&Sample),
) -> Result<(), SimError> {
    run_model_with(ExactModel::operated(params, motions)?, grid, row)
}

/// Runs the exact model `m` (from t = 0: its motions, its controller) over
/// `grid`, calling `row` for each sample.
pub fn run_model_with(
    mut m: ExactModel,
    grid: &TimeGrid,
    mut row: impl FnMut(&Sample),
) -> Result<(), SimError> {
    for t in grid.times() {
        m.advance_to(t)?;
        let s = m.sample();
        if !s.is_finite() {
            return Err(SimError::Integration(IntegrationError { t }));
        }
        row(&s);
    }
    Ok(())
}

/// How long a task is watched for (`slewsway info` on a scenario with a
/// `[task]`), s.
pub const TASK_HORIZON: f64 = 600.0;

/// Where the task `task` stands after [`TASK_HORIZON`] s (or when done) of
/// the exact model of `params`, following `motions` (a command track) or
/// the prescribed motion when `None`: sampled on the 0.01 s grid, as the
/// app watches it.
pub fn task_status(
    params: &Params,
    motions: Option<Motions>,
    task: &crate::physics::task::Task,
) -> Result<crate::physics::task::TaskStatus, SimError> {
    let mut run = crate::physics::task::TaskRun::new(*task);
    let grid = TimeGrid::new(TASK_HORIZON, 0.01)?;
    let push = |s: &Sample| run.push(s);
    match motions {
        Some(m) => run_motions_with(params, m, &grid, push)?,
        None => run_with(ModelKind::Exact, params, &grid, push)?,
    }
    Ok(run.status())
}

/// Runs `kind` on `params` over `grid` and keeps every sample.
pub fn run(kind: ModelKind, params: &Params, grid: &TimeGrid) -> Result<Vec<Sample>, SimError> {
    let mut out = Vec::with_capacity(grid.len().min(1 << 24) as usize);
    run_with(kind, params, grid, |s| out.push(*s))?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_times_are_exact_multiples() {
        let g = TimeGrid::new(30.0, 0.01).unwrap();
        assert_eq!(g.len(), 3001);
        assert_eq!(g.time(3), 0.03);
        assert_eq!(g.time(3000), 30.0);
        let g = TimeGrid::new(1.0, 0.3).unwrap();
        assert_eq!(g.len(), 4);
        assert_eq!(g.time(3), 3.0 * 0.3);
    }

    #[test]
    fn grid_rejects_bad_dt() {
        assert!(TimeGrid::new(1.0, 0.0).is_err());
        assert!(TimeGrid::new(1.0, f64::NAN).is_err());
        assert!(TimeGrid::new(-1.0, 0.01).is_err());
    }
}
