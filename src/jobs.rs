//! The commands' work, for every front end: `simulate`, `info`, `shaping`
//! and `sweep` from a [`Request`], each checked first with the sentence a
//! user is shown. The command line writes what they return; the Python
//! package turns it into arrays and dicts. Nothing here prints.

use crate::format;
use crate::physics::antisway::{self, SensitivityAxis};
use crate::physics::control::Controller;
use crate::physics::params::Limits;
use crate::physics::sweep::{self, SweepVariable};
use crate::physics::{ExactModel, ModelKind, Models, Motions, Params, Sample, ShaperKind};
use crate::report::{self, Info};
use crate::scenario::Request;
use crate::sim::{self, SimError, TimeGrid};

/// A checked `simulate`: the parameters, the grid and the model that runs.
#[derive(Debug)]
pub struct SimulateJob {
    params: Params,
    grid: TimeGrid,
    run: SimulateRun,
}

#[derive(Debug)]
enum SimulateRun {
    /// An operator's command track drives the exact model.
    Operated(Box<Motions>),
    /// The model of the scenario's prescribed motion.
    Prescribed(Box<sim::Simulation>),
    /// The exact model closed by a controller of the caller's own.
    Controlled(Box<ExactModel>),
}

/// Checks a `simulate` of `request` by `model` over `duration` s, one
/// sample each `dt` s: the grid, the parameters and that the model applies.
pub fn simulate(
    request: &Request,
    model: ModelKind,
    duration: f64,
    dt: f64,
) -> Result<SimulateJob, String> {
    let (params, motions) = request.run()?;
    let grid = TimeGrid::new(duration, dt).map_err(|e| e.to_string())?;
    let run = match motions {
        Some(_) if model == ModelKind::Linear => {
            return Err(
                "the linear model (the paper's analytic solution) is for a uniform slew; \
                 an operator's command track drives this run: use --model nonlinear"
                    .to_string(),
            )
        }
        Some(m) => SimulateRun::Operated(Box::new(m)),
        None => SimulateRun::Prescribed(Box::new(
            sim::Simulation::new(model, &params).map_err(|e| e.to_string())?,
        )),
    };
    Ok(SimulateJob { params, grid, run })
}

/// Checks a `simulate` of `request` closed by `controller`, a controller
/// of the caller's own, through the controller interface
/// ([`crate::physics::control`]): it corrects the run's planned motion
/// (the prescribed slew, the moves, a shaped reference, an operator's
/// track) at the control period, from the sensor of the request's control
/// rows, as the built-in ones do (`Request::outside_controlled`).
pub fn simulate_corrected(
    request: &Request,
    controller: Box<dyn Controller>,
    duration: f64,
    dt: f64,
) -> Result<SimulateJob, String> {
    let params = request.outside_controlled_keeping_track()?;
    let (_, motions) = request.run()?;
    let grid = TimeGrid::new(duration, dt).map_err(|e| e.to_string())?;
    let model = match motions {
        Some(m) => ExactModel::operated(&params, m),
        None => antisway::model(&params),
    }
    .map_err(|e| e.to_string())?
    .with_controller(controller);
    Ok(SimulateJob {
        params,
        grid,
        run: SimulateRun::Controlled(Box::new(model)),
    })
}

impl SimulateJob {
    /// The parameters of the run.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The output grid.
    pub fn grid(&self) -> &TimeGrid {
        &self.grid
    }

    /// The payload's weight m g, N (the tension's scale in the CSV).
    pub fn weight(&self) -> f64 {
        self.params.mass * self.params.gravity
    }

    /// Runs it, calling `row` for each sample in time order.
    pub fn run(self, row: impl FnMut(&Sample)) -> Result<(), SimError> {
        match self.run {
            SimulateRun::Operated(m) => sim::run_motions_with(&self.params, *m, &self.grid, row),
            SimulateRun::Prescribed(s) => s.run(&self.grid, row),
            SimulateRun::Controlled(m) => sim::run_model_with(*m, &self.grid, row),
        }
    }
}

/// Checks a residual window, s.
pub fn check_window(window: f64) -> Result<(), String> {
    if window.is_finite() && window > 0.0 && window <= 1e4 {
        Ok(())
    } else {
        Err(format!(
            "--residual-window = {} s is out of range: it must be above 0 and at most 10000 s",
            format::short(window)
        ))
    }
}

/// Checks a settle band, m.
pub fn check_band(band: f64) -> Result<(), String> {
    if band.is_finite() && band > 0.0 && band <= 100.0 {
        Ok(())
    } else {
        Err(format!(
            "--settle-band = {} m is out of range: it must be above 0 and at most 100 m",
            format::short(band)
        ))
    }
}

/// `info`: the derived constants and the run's measures (and, for a
/// scenario with a task, how its run does it), as one JSON object
/// (`json`) or as the table, with `window` the residual window, s, and
/// `band` the settle band, m.
pub fn info(request: &Request, window: f64, band: f64, json: bool) -> Result<String, String> {
    let (params, source) = request.params().map_err(|e| e.to_string())?;
    check_window(window)?;
    check_band(band)?;
    let (_, motions) = request.run()?;
    let info = Info::measured_run(&params, motions, window, band);
    if let Err(e) = &info.planned {
        return Err(format!("{source}: {e}"));
    }
    // A scenario with a task: how its run (a command track, or the
    // prescribed motion) does it.
    let (scenario, _) = request.scenario().map_err(|e| e.to_string())?;
    let task = match &scenario.task {
        Some(task) => {
            let (_, motions) = request.run()?;
            let status =
                sim::task_status(&params, motions, task).map_err(|e| format!("{source}: {e}"))?;
            Some(status)
        }
        None => None,
    };
    Ok(if json {
        let mut json = info.json();
        if let (Some(status), Some(o)) = (&task, json.as_object_mut()) {
            for (k, v) in report::task_json(status) {
                o.insert(k.to_string(), v);
            }
        }
        format!("{json}\n")
    } else {
        let mut t = info.table(&source);
        if let Some(status) = &task {
            t.push_str(&report::task_text(status));
        }
        t
    })
}

/// What `shaping` asks for besides the crane.
#[derive(Debug, Clone, PartialEq)]
pub struct ShapingStudy {
    /// The shapers, comma-separated.
    pub shapers: String,
    /// The ratios of the actual to the design frequency, √(l_d / l): first, last.
    pub ratio_from: f64,
    pub ratio_to: f64,
    /// How many ratios (1 to 10000).
    pub points: usize,
    /// Window of the residual sway after the crane comes to rest, s.
    pub residual_window: f64,
    /// What the curve varies: the cable (the ratio is the frequency's,
    /// √(l_d / l)), the rigging or the hook mass (the ratio is the value's
    /// over the crane's).
    pub axis: SensitivityAxis,
}

impl Default for ShapingStudy {
    fn default() -> Self {
        ShapingStudy {
            shapers: "zv,zvd,zvdd,ei,exact".to_string(),
            ratio_from: 0.5,
            ratio_to: 1.5,
            points: 101,
            residual_window: antisway::RESIDUAL_WINDOW,
            axis: SensitivityAxis::Length,
        }
    }
}

/// What `shaping` gives: the CSV, and one line per shaper on its robust band.
#[derive(Debug, Clone, PartialEq)]
pub struct ShapingResult {
    pub csv: String,
    pub bands: Vec<String>,
}

/// `shaping`: each shaper's residual sway by the exact model against the
/// frequency ratio.
///
/// Long: the checks in order (the window, the shapers, the points, the
/// ratios and the cable lengths they ask for), then the curves and bands.
pub fn shaping(request: &Request, study: &ShapingStudy) -> Result<ShapingResult, String> {
    let (params, _) = request.params().map_err(|e| e.to_string())?;
    check_window(study.residual_window)?;
    let mut kinds = Vec::new();
    for name in study
        .shapers
        .split(',')
        .map(str::trim)
        .filter(|n| !n.is_empty())
    {
        match ShaperKind::from_name(name).filter(|k| *k != ShaperKind::None) {
            Some(k) => kinds.push(k),
            None => {
                return Err(format!(
                    "--shapers: unknown shaper '{name}': each must be one of {}",
                    ShaperKind::SHAPERS.map(ShaperKind::name).join(", ")
                ))
            }
        }
    }
    if kinds.is_empty() {
        return Err("--shapers is empty: name at least one shaper".to_string());
    }
    if !(1..=10_000).contains(&study.points) {
        return Err(format::out_of_range(
            "--points",
            study.points as f64,
            "",
            1.0,
            1e4,
        ));
    }
    let ratios = [
        ("--ratio-from", study.ratio_from),
        ("--ratio-to", study.ratio_to),
    ];
    for (flag, v) in ratios {
        if !(v.is_finite() && (0.1..=10.0).contains(&v)) {
            return Err(format::out_of_range(flag, v, "", 0.1, 10.0));
        }
    }
    let design_length = params.shaper.length(params.length);
    let along_cable = study.axis == SensitivityAxis::Length;
    for (flag, r) in ratios.into_iter().filter(|_| along_cable) {
        let l = design_length / (r * r);
        let limits = crate::physics::params::LENGTH;
        if limits.check(l).is_err() {
            return Err(format!(
                "{flag} {} asks for a cable of l_d / ratio² = {} m, outside the {} to {} m allowed: \
                 give a ratio between {} and {} for l_d = {} m",
                format::short(r),
                format::sig(l, 4),
                format::short(limits.min),
                format::short(limits.max),
                format::sig((design_length / limits.max).sqrt(), 4),
                format::sig((design_length / limits.min).sqrt(), 4),
                format::short(design_length)
            ));
        }
    }
    let ratios = sweep::linspace(study.ratio_from, study.ratio_to, study.points);
    let mut curves = Vec::new();
    for kind in kinds {
        curves.push(
            antisway::sensitivity_along(&params, kind, study.axis, &ratios, study.residual_window)
                .map_err(|e| e.to_string())?,
        );
    }
    let mut bands = Vec::new();
    for curve in &curves {
        if let Some(first) = curve.first() {
            let band = antisway::robust_band(curve, 0.05).map_or(
                "over 5 % at the design point".to_string(),
                |(r_lo, r_hi)| {
                    let (name, lo, hi) = match study.axis {
                        // l / l_d = 1 / ratio²: the high frequency end is
                        // the short cable.
                        SensitivityAxis::Length => {
                            ("l / l_d", 1.0 / (r_hi * r_hi), 1.0 / (r_lo * r_lo))
                        }
                        SensitivityAxis::RiggingLength => ("l_r / l_r,d", r_lo, r_hi),
                        SensitivityAxis::HookMass => ("m_h / m_h,d", r_lo, r_hi),
                    };
                    format!(
                        "under 5 % for {name} in [{}, {}]",
                        format::sig(lo, 4),
                        format::sig(hi, 4)
                    )
                },
            );
            bands.push(format!("{}: residual sway {band}", first.shaper.name()));
        }
    }
    Ok(ShapingResult {
        csv: report::shaping_csv(&curves),
        bands,
    })
}

/// What `sweep` sweeps: the slewing rate ω (rad/s) or the cable length l
/// (m), from one value to another.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepRange {
    pub variable: SweepVariable,
    pub from: f64,
    pub to: f64,
}

/// The sentence for a sweep without exactly one range.
pub const SWEEP_RANGE_NEEDED: &str = "give the sweep range as --omega-from A --omega-to B (rad/s) or --length-from A --length-to B (m)";

/// `sweep`: the amplitude–frequency characteristic over `points` values of
/// `range`, the largest sway taken over `duration` s, as CSV.
pub fn sweep(
    request: &Request,
    range: SweepRange,
    points: usize,
    duration: f64,
    models: Models,
) -> Result<String, String> {
    let (params, _) = request.params().map_err(|e| e.to_string())?;
    let limits: Limits = match range.variable {
        SweepVariable::Omega => crate::physics::params::OMEGA,
        SweepVariable::Length => crate::physics::params::LENGTH,
    };
    for v in [range.from, range.to] {
        limits.check(v).map_err(|e| e.to_string())?;
    }
    if !(1..=100_000).contains(&points) {
        return Err(format::out_of_range(
            "--points",
            points as f64,
            "",
            1.0,
            1e5,
        ));
    }
    if !(duration.is_finite() && duration > 0.0 && duration <= 1e5) {
        return Err(format!(
            "--duration = {} s is out of range: it must be above 0 and at most 100000 s",
            format::short(duration)
        ));
    }
    let values = sweep::linspace(range.from, range.to, points);
    let points = sweep::sweep(&params, range.variable, &values, duration, models)
        .map_err(|e| e.to_string())?;
    Ok(report::sweep_csv(&points, models))
}
