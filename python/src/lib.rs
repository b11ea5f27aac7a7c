//! `slewsway._core`: the Python package's native module, a front end over
//! slewsway's core (the parameter table, the jobs of the command line, the
//! run driven from outside, the task environment, the headless renderer).
//! The Python side (`python/slewsway/`) wraps it for Gymnasium and studies.
//!
//! Keywords are the parameter table's keys ([`table::ROWS`]); a bad value
//! raises `ValueError` with the sentence the command line prints, an
//! unknown keyword `TypeError` naming it. The long runs release the GIL.

use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::exceptions::{PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use rayon::prelude::*;
use slewsway::choices::Paths;
use slewsway::jobs;
use slewsway::physics::antisway::SensitivityAxis;
use slewsway::physics::control::{ControlInput, Controller, Deflections};
use slewsway::physics::sweep::SweepVariable;
use slewsway::physics::task::Task;
use slewsway::physics::{
    ControllerKind, DriveKind, ModelKind, Models, MotionKind, Motions, Params, ShaperKind,
};
use slewsway::picture::{self, Canvas, Picture};
use slewsway::report::{simulate_values, SIMULATE_COLUMNS, SIMULATE_HEADER};
use slewsway::scenario::{self, table, Request, Scenario};
use slewsway::settings::{display_row, Settings};
use slewsway::sim::operated::{AxisReading, Measurement, OperatedRun};
use slewsway::sim::task_env::{Randomize, TaskEnv, OBSERVATION};
use slewsway::sim::TimeGrid;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

/// The choices that are names, not numbers, among the keywords.
const KINDS: [&str; 4] = ["motion", "drive", "shaper", "controller"];

fn value_error(message: impl ToString) -> PyErr {
    PyValueError::new_err(message.to_string())
}

/// Whether `value` of the keyword `key` is the second of its two names
/// (`names[0]`: false); another raises `ValueError` naming both.
fn second_of(key: &str, value: &str, names: [&str; 2]) -> PyResult<bool> {
    match names.iter().position(|n| *n == value) {
        Some(i) => Ok(i == 1),
        None => Err(value_error(format!(
            "unknown {key} '{value}': it must be {} or {}",
            names[0], names[1]
        ))),
    }
}

/// A name of one of `all`, for the keyword `key`.
fn choice<T: Copy>(
    key: &str,
    value: &Bound<'_, PyAny>,
    parse: impl Fn(&str) -> Option<T>,
    all: &[&str],
) -> PyResult<T> {
    let name: String = value.extract().map_err(|_| {
        PyTypeError::new_err(format!(
            "{key} must be a name (one of {}), not a number",
            all.join(", ")
        ))
    })?;
    parse(&name).ok_or_else(|| {
        value_error(format!(
            "unknown {key} '{name}': it must be one of {}",
            all.join(", ")
        ))
    })
}

fn value_enum<T: clap::ValueEnum + Copy>(key: &str, value: &Bound<'_, PyAny>) -> PyResult<T> {
    let name: String = value
        .extract()
        .map_err(|_| PyTypeError::new_err(format!("{key} must be a name, not a number")))?;
    named::<T>(key, &name)
}

/// The choice of the enum `T` called `name` (its command-line name).
fn named<T: clap::ValueEnum + Copy>(key: &str, name: &str) -> PyResult<T> {
    T::from_str(name, false).map_err(|_| {
        let names: Vec<String> = T::value_variants()
            .iter()
            .filter_map(|v| v.to_possible_value().map(|p| p.get_name().to_string()))
            .collect();
        value_error(format!(
            "unknown {key} '{name}': it must be one of {}",
            names.join(", ")
        ))
    })
}

/// The request of a preset, a scenario file and the keywords `params`
/// (the table's keys, and the kinds `motion`, `drive`, `shaper` and a
/// built-in `controller` by name); `function` names the caller in errors.
fn request(
    function: &str,
    preset: Option<String>,
    file: Option<PathBuf>,
    params: Option<&Bound<'_, PyDict>>,
) -> PyResult<Request> {
    let mut over = Scenario::default();
    let mut unknown = Vec::new();
    if let Some(params) = params {
        for (k, v) in params.iter() {
            let key: String = k.extract()?;
            match key.as_str() {
                "motion" => over.motion = Some(value_enum::<MotionKind>(&key, &v)?),
                "drive" => over.drive = Some(value_enum::<DriveKind>(&key, &v)?),
                "shaper" => {
                    let names = ShaperKind::ALL.map(ShaperKind::name);
                    over.shaper = Some(choice(&key, &v, ShaperKind::from_name, &names)?);
                }
                "controller" => {
                    let names = ControllerKind::ALL.map(ControllerKind::name);
                    over.controller = Some(choice(&key, &v, ControllerKind::from_name, &names)?);
                }
                _ => {
                    let number = || -> PyResult<f64> {
                        let unit = table::row(&key)
                            .map(|r| r.limits.unit)
                            .or_else(|| table::task_row(&key).map(|r| r.limits.unit))
                            .unwrap_or("");
                        if v.is_instance_of::<pyo3::types::PyBool>() {
                            return Err(PyTypeError::new_err(format!(
                                "{key} must be a number ({unit}), not a bool"
                            )));
                        }
                        v.extract().map_err(|_| {
                            PyTypeError::new_err(format!(
                                "{key} must be a number ({unit}), not {}",
                                v.get_type()
                                    .name()
                                    .map_or("that".to_string(), |n| n.to_string())
                            ))
                        })
                    };
                    if let Some(row) = table::row(&key) {
                        over.set(row, number()?);
                    } else if let Some(row) = table::task_row(&key) {
                        over.set_task(row, number()?);
                    } else {
                        unknown.push(format!("'{key}'"));
                    }
                }
            }
        }
    }
    if !unknown.is_empty() {
        let keys: Vec<&str> = table::ROWS
            .iter()
            .map(|r| r.key)
            .chain(table::TASK_ROWS.iter().map(|r| r.key))
            .collect();
        return Err(PyTypeError::new_err(format!(
            "{function}() got unexpected keyword argument{} {}: the crane's keywords are {}, {}",
            if unknown.len() > 1 { "s" } else { "" },
            unknown.join(", "),
            KINDS.join(", "),
            keys.join(", ")
        )));
    }
    Ok(Request { preset, file, over })
}

/// `model=` as the command line's `--model`.
fn model_kind(model: &str) -> PyResult<ModelKind> {
    match model {
        "nonlinear" | "exact" => Ok(ModelKind::Exact),
        "linear" => Ok(ModelKind::Linear),
        _ => Err(value_error(format!(
            "unknown model '{model}': it must be linear or nonlinear"
        ))),
    }
}

fn models(model: &str) -> PyResult<Models> {
    match model {
        "both" => Ok(Models::Both),
        "nonlinear" | "exact" => Ok(Models::Exact),
        "linear" => Ok(Models::Linear),
        _ => Err(value_error(format!(
            "unknown model '{model}': it must be linear, nonlinear or both"
        ))),
    }
}

/// Columns named by `header`, each a list of numbers (NaN for an empty cell).
fn columns_dict<'py>(
    py: Python<'py>,
    header: &[&str],
    columns: Vec<Vec<f64>>,
) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    for (name, column) in header.iter().zip(columns) {
        out.set_item(*name, PyArray1::from_vec(py, column))?;
    }
    Ok(out)
}

/// A CSV the core wrote, as columns of numbers (NaN where a cell is empty).
fn csv_dict<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyDict>> {
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    let mut columns = vec![Vec::new(); header.len()];
    let mut names: Vec<Option<Vec<String>>> = vec![None; header.len()];
    for line in lines {
        for (i, cell) in line.split(',').enumerate().take(header.len()) {
            match cell.parse::<f64>() {
                Ok(x) => columns[i].push(x),
                Err(_) if cell.is_empty() => columns[i].push(f64::NAN),
                Err(_) => names[i].get_or_insert_with(Vec::new).push(cell.to_string()),
            }
        }
    }
    let out = PyDict::new(py);
    for ((name, column), text) in header.iter().zip(columns).zip(names) {
        match text {
            // A column of names (the shaper's): kept as a list of str.
            Some(t) => out.set_item(*name, PyList::new(py, t)?)?,
            None => out.set_item(*name, PyArray1::from_vec(py, column))?,
        }
    }
    Ok(out)
}

/// A controller's deflections from what a Python callable returned.
fn deflections(returned: &Bound<'_, PyAny>, t: f64) -> PyResult<Deflections> {
    let dict = returned.cast::<PyDict>().map_err(|_| {
        PyTypeError::new_err(format!(
            "the controller returned {} at t = {t} s: it must return a dict such as {{\"slew\": 0.5, \"trolley\": 0.0, \"hoist\": 0.0}}",
            returned.get_type().name().map_or("that".to_string(), |n| n.to_string())
        ))
    })?;
    let mut d = Deflections::default();
    for (k, v) in dict.iter() {
        let key: String = k.extract()?;
        let x: f64 = v.extract().map_err(|_| {
            PyTypeError::new_err(format!(
                "the controller's {key} deflection at t = {t} s must be a number in [-1, 1]"
            ))
        })?;
        match key.as_str() {
            "slew" => d.slew = x,
            "trolley" => d.trolley = x,
            "hoist" => d.hoist = x,
            _ => {
                return Err(value_error(format!(
                    "the controller returned the axis '{key}' at t = {t} s: the axes are slew, trolley and hoist"
                )))
            }
        }
    }
    Ok(d)
}

fn axis_dict<'py>(py: Python<'py>, a: &AxisReading) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("value", a.now.value)?;
    d.set_item("rate", a.now.rate)?;
    d.set_item("accel", a.now.accel)?;
    d.set_item("max_rate", a.max_rate)?;
    d.set_item("max_accel", a.accel)?;
    d.set_item("min", a.bounds.0)?;
    d.set_item("max", a.bounds.1)?;
    Ok(d)
}

/// The measurement a Python controller is given (see `simulate`'s doc).
fn measurement_dict<'py>(py: Python<'py>, m: &Measurement) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("t", m.t)?;
    match m.reading {
        Some(r) => {
            d.set_item("offset", (r.offset[0], r.offset[1]))?;
            d.set_item("offset_time", r.t)?;
        }
        None => {
            d.set_item("offset", py.None())?;
            d.set_item("offset_time", py.None())?;
        }
    }
    match m.exact {
        Some(e) => d.set_item("rate", (e.rate[0], e.rate[1]))?,
        None => d.set_item("rate", py.None())?,
    }
    d.set_item("slew", axis_dict(py, &m.slew)?)?;
    for (name, a) in [("trolley", &m.trolley), ("hoist", &m.hoist)] {
        match a {
            Some(a) => d.set_item(name, axis_dict(py, a)?)?,
            None => d.set_item(name, py.None())?,
        }
    }
    Ok(d)
}

/// A Python callable as a controller of the core's interface
/// ([`Controller`]): it corrects the run's planned motion. Its first
/// exception (or a bad return) is kept and raised after the run; the
/// correction is then 0.
#[derive(Debug)]
struct PyController {
    f: Py<PyAny>,
    error: Arc<Mutex<Option<PyErr>>>,
}

impl Controller for PyController {
    fn command(&mut self, input: &ControlInput<'_>) -> Deflections {
        Python::attach(|py| {
            let mut kept = match self.error.lock() {
                Ok(k) => k,
                Err(poisoned) => poisoned.into_inner(),
            };
            if kept.is_some() {
                return Deflections::default();
            }
            let called = control_input_dict(py, input)
                .and_then(|arg| self.f.bind(py).call1((input.t, arg)))
                .and_then(|out| deflections(&out, input.t));
            match called {
                Ok(d) if d.slew.is_finite() && d.trolley.is_finite() && d.hoist.is_finite() => {
                    Deflections {
                        slew: d.slew.clamp(-1.0, 1.0),
                        trolley: d.trolley.clamp(-1.0, 1.0),
                        hoist: d.hoist.clamp(-1.0, 1.0),
                    }
                }
                Ok(_) => {
                    *kept = Some(value_error(format!(
                        "the controller's deflection at t = {} s is not a number: each must be in [-1, 1]",
                        input.t
                    )));
                    Deflections::default()
                }
                Err(e) => {
                    *kept = Some(e);
                    Deflections::default()
                }
            }
        })
    }

    fn clone_box(&self) -> Box<dyn Controller> {
        Box::new(PyController {
            f: Python::attach(|py| self.f.clone_ref(py)),
            error: Arc::clone(&self.error),
        })
    }
}

fn state_dict<'py>(
    py: Python<'py>,
    m: &slewsway::physics::MoveState,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("value", m.value)?;
    d.set_item("rate", m.rate)?;
    d.set_item("accel", m.accel)?;
    Ok(d)
}

/// What a correcting controller is given (see `simulate`'s doc).
fn control_input_dict<'py>(
    py: Python<'py>,
    input: &ControlInput<'_>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("t", input.t)?;
    d.set_item("period", input.period)?;
    let last = input.readings.last();
    match (input.exact, last) {
        (Some((m, _)), _) => {
            d.set_item("offset", (m.offset[0], m.offset[1]))?;
            d.set_item("offset_time", input.t)?;
            d.set_item("rate", (m.rate[0], m.rate[1]))?;
        }
        (None, Some(r)) => {
            d.set_item("offset", (r.offset[0], r.offset[1]))?;
            d.set_item("offset_time", r.t)?;
            d.set_item("rate", py.None())?;
        }
        (None, None) => {
            d.set_item("offset", py.None())?;
            d.set_item("offset_time", py.None())?;
            d.set_item("rate", py.None())?;
        }
    }
    let readings: Vec<(f64, f64, f64)> = input
        .readings
        .iter()
        .map(|r| (r.t, r.offset[0], r.offset[1]))
        .collect();
    d.set_item("readings", readings)?;
    d.set_item(
        "equilibrium",
        (input.equilibrium.0[0], input.equilibrium.0[1]),
    )?;
    d.set_item("length", input.length)?;
    for (name, a) in [
        ("slew", Some(&input.slew)),
        ("trolley", Some(&input.trolley)),
        ("hoist", input.hoist.as_ref()),
    ] {
        match a {
            Some(a) => {
                let ad = state_dict(py, &a.now)?;
                ad.set_item("planned", state_dict(py, &a.planned)?)?;
                ad.set_item("correction", state_dict(py, &a.correction)?)?;
                ad.set_item("max_rate", a.max_rate)?;
                ad.set_item("max_accel", a.accel)?;
                d.set_item(name, ad)?;
            }
            None => d.set_item(name, py.None())?,
        }
    }
    Ok(d)
}

/// An error of a run driven by a Python controller: the controller's own
/// exception, or the core's sentence.
enum RunError {
    Python(PyErr),
    Core(String),
}

impl From<String> for RunError {
    fn from(s: String) -> Self {
        RunError::Core(s)
    }
}

impl From<RunError> for PyErr {
    fn from(e: RunError) -> Self {
        match e {
            RunError::Python(e) => e,
            RunError::Core(s) => value_error(s),
        }
    }
}

/// Simulates a crane and returns the CSV's columns as numpy arrays.
///
/// `preset` or `scenario` (a TOML file) chooses the crane; keywords are the
/// parameter table's keys (`radius`, `length`, `hoist_to`, `wind_speed`, …)
/// and the kinds `motion`, `drive` and `shaper`. `controller` is a built-in
/// one by name (`"pd"`, `"lqr"`), or a callable `f(t, measurement)` that
/// returns `{"slew": d, "trolley": d, "hoist": d}` (deflections in
/// [-1, 1], missing axes 0), called every `control_period` s as the crane's
/// operator; its run equals the same commands replayed as an `[operator]`
/// track, bit for bit. `measurement` is a dict: `t`; `offset` (x1, y1), the
/// sensor's reading of the hook's (else the payload's) offset from below
/// the tip in boom axes, m, and `offset_time`; `rate`, its exact rate with
/// the ideal sensor (else None); and `slew`, `trolley`, `hoist` (None
/// without a drive), each with `value`, `rate`, `accel`, `max_rate`,
/// `max_accel`, `min` and `max`.
///
/// `controller_mode="correction"` calls it through the core's controller
/// interface instead, as the built-in PD and LQR are: its deflections
/// correct the run's planned motion (a start–stop slew, the moves, a shaped
/// reference), within what the plan leaves of each axis's rate and
/// acceleration; any sensor of the control rows (a sampled one too). Its
/// `measurement` has `t`, `period`, `offset`, `offset_time`, `rate` (ideal
/// sensor), `readings` (the delivered samples, (t, x1, y1)),
/// `equilibrium`, `length`, and per axis `value`, `rate`, `accel`,
/// `planned` and `correction` (each value, rate, accel), `max_rate`,
/// `max_accel`. Its first exception is raised after the run.
#[pyfunction]
#[pyo3(signature = (preset=None, scenario=None, *, model="nonlinear", duration=30.0, dt=0.01, controller=None, control_period=None, controller_mode="operator", **params))]
#[allow(clippy::too_many_arguments)]
fn simulate<'py>(
    py: Python<'py>,
    preset: Option<String>,
    scenario: Option<PathBuf>,
    model: &str,
    duration: f64,
    dt: f64,
    controller: Option<Bound<'py, PyAny>>,
    control_period: Option<f64>,
    controller_mode: &str,
    params: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let correcting = second_of(
        "controller_mode",
        controller_mode,
        ["operator", "correction"],
    )?;
    let mut request = request("simulate", preset, scenario, params)?;
    let header: Vec<&str> = SIMULATE_HEADER.split(',').collect();
    let mut columns = vec![Vec::new(); SIMULATE_COLUMNS];
    let mut push = |weight: f64, s: &slewsway::physics::Sample| {
        for (c, v) in columns.iter_mut().zip(simulate_values(s, weight)) {
            c.push(v.unwrap_or(f64::NAN));
        }
    };
    if let Some(period) = control_period {
        request.over.set(row("control_period"), period);
    }
    let model = model_kind(model)?;
    let callable = match &controller {
        Some(c) if c.is_callable() => Some(c.clone()),
        Some(c) => {
            let names = ControllerKind::ALL.map(ControllerKind::name);
            request.over.controller =
                Some(choice("controller", c, ControllerKind::from_name, &names)?);
            None
        }
        None => None,
    };
    match callable {
        None => {
            let job = jobs::simulate(&request, model, duration, dt).map_err(value_error)?;
            let weight = job.weight();
            py.detach(|| job.run(|s| push(weight, s)))
                .map_err(value_error)?;
        }
        Some(_) if model == ModelKind::Linear => {
            return Err(value_error(
                "the linear model (the paper's analytic solution) is for a uniform slew; a controller drives this run: use model=\"nonlinear\"",
            ));
        }
        Some(f) if correcting => {
            let error = Arc::new(Mutex::new(None));
            let controller = PyController {
                f: f.unbind(),
                error: Arc::clone(&error),
            };
            let job = jobs::simulate_corrected(&request, Box::new(controller), duration, dt)
                .map_err(value_error)?;
            let weight = job.weight();
            job.run(|s| push(weight, s)).map_err(value_error)?;
            let raised = match error.lock() {
                Ok(mut k) => k.take(),
                Err(poisoned) => poisoned.into_inner().take(),
            };
            if let Some(e) = raised {
                return Err(e);
            }
        }
        Some(f) => {
            let params = request.outside_controlled().map_err(value_error)?;
            let grid = TimeGrid::new(duration, dt).map_err(value_error)?;
            let mut run = OperatedRun::new(&params).map_err(value_error)?;
            let weight = params.mass * params.gravity;
            run.run::<RunError>(
                &grid,
                |m| {
                    let arg = measurement_dict(py, m).map_err(RunError::Python)?;
                    let out = f.call1((m.t, arg)).map_err(RunError::Python)?;
                    deflections(&out, m.t).map_err(RunError::Python)
                },
                |s| push(weight, s),
            )?;
        }
    }
    columns_dict(py, &header, columns)
}

fn row(key: &str) -> &'static table::ParamRow {
    table::row(key).unwrap_or_else(|| unreachable!("the table has the row {key}"))
}

/// The `info --json` object as a dict.
#[pyfunction]
#[pyo3(signature = (preset=None, scenario=None, *, residual_window=slewsway::physics::antisway::RESIDUAL_WINDOW, settle_band=slewsway::report::SETTLE_BAND, **params))]
fn info<'py>(
    py: Python<'py>,
    preset: Option<String>,
    scenario: Option<PathBuf>,
    residual_window: f64,
    settle_band: f64,
    params: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyAny>> {
    let request = request("info", preset, scenario, params)?;
    let text = py
        .detach(|| jobs::info(&request, residual_window, settle_band, true))
        .map_err(value_error)?;
    py.import("json")?.call_method1("loads", (text,))
}

/// `slewsway shaping`'s CSV as arrays (the `shaper` column as names);
/// `axis` is `length`, `rigging-length` or `hook-mass` (as `--axis`).
#[pyfunction]
#[pyo3(signature = (preset=None, scenario=None, *, shapers="zv,zvd,zvdd,ei,exact", axis="length", ratio_from=0.5, ratio_to=1.5, points=101, residual_window=slewsway::physics::antisway::RESIDUAL_WINDOW, **params))]
#[allow(clippy::too_many_arguments)]
fn shaping<'py>(
    py: Python<'py>,
    preset: Option<String>,
    scenario: Option<PathBuf>,
    shapers: &str,
    axis: &str,
    ratio_from: f64,
    ratio_to: f64,
    points: usize,
    residual_window: f64,
    params: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let request = request("shaping", preset, scenario, params)?;
    let study = jobs::ShapingStudy {
        shapers: shapers.to_string(),
        ratio_from,
        ratio_to,
        points,
        residual_window,
        axis: SensitivityAxis::from_name(axis).ok_or_else(|| {
            value_error(format!(
                "unknown axis '{axis}': it must be one of {}",
                SensitivityAxis::ALL.map(SensitivityAxis::name).join(", ")
            ))
        })?,
    };
    let result = py
        .detach(|| jobs::shaping(&request, &study))
        .map_err(value_error)?;
    csv_dict(py, &result.csv)
}

/// `slewsway sweep`'s CSV as arrays: give `omega_from` and `omega_to`
/// (rad/s) or `length_from` and `length_to` (m).
#[pyfunction]
#[pyo3(signature = (preset=None, scenario=None, *, omega_from=None, omega_to=None, length_from=None, length_to=None, points=64, duration=60.0, model="both", **params))]
#[allow(clippy::too_many_arguments)]
fn sweep<'py>(
    py: Python<'py>,
    preset: Option<String>,
    scenario: Option<PathBuf>,
    omega_from: Option<f64>,
    omega_to: Option<f64>,
    length_from: Option<f64>,
    length_to: Option<f64>,
    points: usize,
    duration: f64,
    model: &str,
    params: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let request = request("sweep", preset, scenario, params)?;
    let (variable, from, to) = match (omega_from, omega_to, length_from, length_to) {
        (Some(f), Some(t), None, None) => (SweepVariable::Omega, f, t),
        (None, None, Some(f), Some(t)) => (SweepVariable::Length, f, t),
        _ => return Err(value_error(jobs::SWEEP_RANGE_NEEDED)),
    };
    let range = jobs::SweepRange { variable, from, to };
    let models = models(model)?;
    let text = py
        .detach(|| jobs::sweep(&request, range, points, duration, models))
        .map_err(value_error)?;
    csv_dict(py, &text)
}

/// The adapter and renderer of the last picture's size, kept between calls.
static CANVAS: Mutex<Option<([u32; 2], bool, Canvas)>> = Mutex::new(None);

/// Draws `picture` at `time` on the kept canvas, as RGB rows.
fn draw(picture: &Picture, time: f64, deterministic: bool) -> Result<Vec<u8>, String> {
    let mut kept = CANVAS
        .lock()
        .map_err(|_| "the renderer failed earlier".to_string())?;
    let fits =
        matches!(&*kept, Some((size, det, _)) if *size == picture.size && *det == deterministic);
    if !fits {
        *kept = None;
        let canvas = Canvas::new(picture.size, deterministic).map_err(|e| e.to_string())?;
        *kept = Some((picture.size, deterministic, canvas));
    }
    let Some((_, _, canvas)) = kept.as_mut() else {
        return Err("no canvas".to_string());
    };
    let image = picture.still(canvas, time)?;
    Ok(image
        .rgba
        .chunks_exact(4)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect())
}

/// Sets each display setting of `given` (a key of the display table and
/// its value as text) on `shown`; a wrong value raises `ValueError` with
/// the sentence the command line gives ([`DisplayRow::set_from`]).
fn show(shown: &mut Settings, given: &[(&str, String)]) -> PyResult<()> {
    for (key, text) in given {
        let row =
            display_row(key).ok_or_else(|| value_error(format!("no display setting {key}")))?;
        row.set_from(text, shown).map_err(value_error)?;
    }
    Ok(())
}

fn image_array<'py>(py: Python<'py>, rgb: Vec<u8>, size: [u32; 2]) -> PyResult<Bound<'py, PyAny>> {
    let array = PyArray1::from_vec(py, rgb);
    Ok(array
        .reshape([size[1] as usize, size[0] as usize, 3])?
        .into_any())
}

/// One frame of the headless renderer as an (H, W, 3) uint8 array: the
/// PNG `slewsway render` writes for the same view and time. A display
/// keyword left out (`view`, `model`, `trails`, `paths`, `exaggerate`,
/// `crane`, `annotate`) takes the scenario's `[display]` setting, else
/// `render`'s default.
#[pyfunction]
#[pyo3(signature = (preset=None, scenario=None, *, time, view=None, width=640, height=360, model=None, trails=None, paths=None, exaggerate=None, crane=None, annotate=None, deterministic=false, **params))]
#[allow(clippy::too_many_arguments)]
fn render<'py>(
    py: Python<'py>,
    preset: Option<String>,
    scenario: Option<PathBuf>,
    time: f64,
    view: Option<String>,
    width: u32,
    height: u32,
    model: Option<String>,
    trails: Option<bool>,
    paths: Option<String>,
    exaggerate: Option<f64>,
    crane: Option<Bound<'py, PyAny>>,
    annotate: Option<bool>,
    deterministic: bool,
    params: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyAny>> {
    let request = request("render", preset, scenario, params)?;
    let (params, motions) = request.run().map_err(value_error)?;
    let (scenario, source) = request.scenario().map_err(value_error)?;
    let mut shown = picture::defaults();
    shown
        .show_scenario(&scenario)
        .map_err(|e| value_error(format!("{source}: {e}")))?;
    // The keywords given, over the scenario's display settings.
    let on = |b: bool| if b { "on" } else { "off" }.to_string();
    let mut given = vec![("width", width.to_string()), ("height", height.to_string())];
    let named = [("view", view), ("model", model), ("paths", paths)];
    given.extend(named.into_iter().filter_map(|(k, v)| v.map(|v| (k, v))));
    given.extend(trails.map(|b| ("trails", on(b))));
    given.extend(annotate.map(|b| ("annotate", on(b))));
    given.extend(exaggerate.map(|x| ("exaggerate", slewsway::format::round_trip(x))));
    if let Some(c) = crane {
        let name: String = c
            .extract()
            .map_err(|_| PyTypeError::new_err("crane must be a name, not a number"))?;
        given.push(("crane", name));
    }
    show(&mut shown, &given)?;
    let picture = Picture::new(params, motions, &shown);
    picture.check(time).map_err(value_error)?;
    let rgb = py
        .detach(|| draw(&picture, time, deterministic))
        .map_err(PyRuntimeError::new_err)?;
    image_array(py, rgb, picture.size)
}

/// The presets' names.
#[pyfunction]
fn presets() -> Vec<&'static str> {
    scenario::preset_names()
}

/// The parameter table: key → {label, unit, min, max, flag, help}.
#[pyfunction]
fn parameters<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    for r in table::ROWS {
        let d = PyDict::new(py);
        d.set_item("label", r.label)?;
        d.set_item("unit", r.limits.unit)?;
        d.set_item("min", r.limits.min)?;
        d.set_item("max", r.limits.max)?;
        d.set_item("flag", format!("--{}", r.flag))?;
        d.set_item("help", r.help)?;
        out.set_item(r.key, d)?;
    }
    Ok(out)
}

/// The randomisation options of a reset (`mass`, `length`, `wind_speed`,
/// `sensor_noise`), from a dict.
fn randomize(options: Option<&Bound<'_, PyDict>>) -> PyResult<Randomize> {
    let mut r = Randomize::default();
    if let Some(options) = options {
        for (k, v) in options.iter() {
            let key: String = k.extract()?;
            let x: f64 = v
                .extract()
                .map_err(|_| PyTypeError::new_err(format!("randomize {key} must be a number")))?;
            match key.as_str() {
                "mass" => r.mass = x,
                "length" => r.length = x,
                "wind_speed" => r.wind_speed = x,
                "sensor_noise" => r.sensor_noise = x,
                _ => {
                    return Err(PyTypeError::new_err(format!(
                        "unknown randomize option '{key}': the options are mass, length, wind_speed and sensor_noise"
                    )))
                }
            }
        }
    }
    r.check().map_err(value_error)?;
    Ok(r)
}

/// The crane and task of a preset or scenario (its `[task]`, else the
/// crane's default task) for a controller of one's own.
fn task_crane(request: &Request) -> PyResult<(Params, Task)> {
    let params = request.outside_controlled().map_err(value_error)?;
    let (s, _) = request.scenario().map_err(value_error)?;
    let task = s
        .task
        .unwrap_or_else(|| Task::for_crane(params.radius, params.length));
    Ok((params, task))
}

/// An action of three deflections from a float32 or float64 array or a sequence.
fn action3(action: &Bound<'_, PyAny>) -> PyResult<[f64; 3]> {
    let wrong = |n: usize| {
        value_error(format!(
            "the action has {n} entries: it must have 3 (slew, trolley, hoist)"
        ))
    };
    if let Ok(a) = action.extract::<PyReadonlyArray1<'_, f32>>() {
        let a = a.as_array();
        return match a.len() {
            3 => Ok([f64::from(a[0]), f64::from(a[1]), f64::from(a[2])]),
            n => Err(wrong(n)),
        };
    }
    if let Ok(a) = action.extract::<PyReadonlyArray1<'_, f64>>() {
        let a = a.as_array();
        return match a.len() {
            3 => Ok([a[0], a[1], a[2]]),
            n => Err(wrong(n)),
        };
    }
    let v: Vec<f64> = action.extract().map_err(|_| {
        PyTypeError::new_err("the action must be three numbers (slew, trolley, hoist)")
    })?;
    match v.len() {
        3 => Ok([v[0], v[1], v[2]]),
        n => Err(wrong(n)),
    }
}

/// An `[operator]` track's entry: t (s) and the slew's, the trolley's and
/// the hoist's deflections (`None`: unchanged).
type TrackEntry = (f64, Option<f64>, Option<f64>, Option<f64>);

/// What a step gives: Gymnasium's five.
type EnvStep<'py> = (
    Bound<'py, PyArray1<f64>>,
    f64,
    bool,
    bool,
    Bound<'py, PyDict>,
);

/// The task environment's core, one episode at a time (the Gymnasium
/// environment `slewsway.env.SlewingCraneEnv` wraps it).
#[pyclass(module = "slewsway._core")]
struct Env {
    env: TaskEnv,
    /// How its frames are drawn: the scenario's crane model, load size and
    /// `[display]` settings over [`picture::defaults`], both paths the
    /// view suits.
    shown: Settings,
}

#[pymethods]
impl Env {
    #[new]
    #[pyo3(signature = (preset=None, scenario=None, *, time_limit=120.0, seed=0, randomize=None, **params))]
    fn new(
        preset: Option<String>,
        scenario: Option<PathBuf>,
        time_limit: f64,
        seed: u64,
        randomize: Option<&Bound<'_, PyDict>>,
        params: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let request = request("SlewingCraneEnv", preset, scenario, params)?;
        let (params, task) = task_crane(&request)?;
        let r = self::randomize(randomize)?;
        let env = TaskEnv::new(&params, task, r, time_limit, seed).map_err(value_error)?;
        let (scenario, source) = request.scenario().map_err(value_error)?;
        let mut shown = picture::defaults();
        shown.paths = Paths::Auto;
        shown
            .show_scenario(&scenario)
            .map_err(|e| value_error(format!("{source}: {e}")))?;
        // The episode is driven by its actions: the exact model only.
        shown.models = Models::Exact;
        Ok(Env { env, shown })
    }

    /// A new episode (the generator reseeded when `seed` is given); the
    /// observation.
    #[pyo3(signature = (seed=None))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seed: Option<u64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.env.reset(seed).map_err(value_error)?;
        Ok(self.observation(py))
    }

    /// What the next resets draw (`mass`, `length`, `wind_speed`, `sensor_noise`).
    fn set_randomize(&mut self, randomize: Option<&Bound<'_, PyDict>>) -> PyResult<()> {
        let r = self::randomize(randomize)?;
        self.env.set_randomize(r).map_err(value_error)
    }

    /// One control period under `action` (slew, trolley, hoist: a float32
    /// or float64 array, or a sequence): Gymnasium's (observation, reward,
    /// terminated, truncated, info).
    fn step<'py>(&mut self, py: Python<'py>, action: &Bound<'py, PyAny>) -> PyResult<EnvStep<'py>> {
        let a = action3(action)?;
        let s = self.env.step(a);
        Ok((
            self.observation(py),
            s.reward,
            s.terminated,
            s.truncated,
            self.info(py)?,
        ))
    }

    fn observation<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let mut obs = vec![0.0; OBSERVATION.len()];
        self.env.observe(&mut obs);
        PyArray1::from_vec(py, obs)
    }

    /// Where the episode stands, for `step`'s info: `t` (s), `distance`
    /// from the zone's centre and `sway` (m), `inside` the zone, `held`
    /// (s inside and still), `done_time` (s, once done); `failure` when
    /// the exact model failed.
    fn info<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        step_info(py, &self.env)
    }

    /// The episode's crane as drawn, for `reset`'s info: `info` and the
    /// `mass` (kg), `length0` (m), `wind_speed` (m/s), `sensor_noise` (m).
    fn episode_info<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        episode_info(py, &self.env)
    }

    /// The commands given so far, as the `[operator]` track's entries.
    fn commands(&self) -> Vec<TrackEntry> {
        self.env
            .run()
            .commands()
            .iter()
            .map(|c| (c.t, c.slew, c.trolley, c.hoist))
            .collect()
    }

    /// The control period, s.
    #[getter]
    fn period(&self) -> f64 {
        self.env.run().period()
    }

    /// The observation's entries' names.
    #[staticmethod]
    fn observation_names() -> Vec<&'static str> {
        OBSERVATION.to_vec()
    }

    /// The episode so far drawn by the headless renderer, (H, W, 3) uint8.
    #[pyo3(signature = (width=640, height=360, view=None))]
    fn render<'py>(
        &self,
        py: Python<'py>,
        width: u32,
        height: u32,
        view: Option<String>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let params = *self.env.params();
        let t = self.env.sample().t;
        let motions = Motions::operated(&params, self.env.run().commands())
            .map_err(|e| value_error(e.to_string()))?;
        let mut shown = self.shown.clone();
        let mut given = vec![("width", width.to_string()), ("height", height.to_string())];
        given.extend(view.map(|v| ("view", v)));
        show(&mut shown, &given)?;
        let picture = Picture::new(params, Some(motions), &shown);
        picture.check(t).map_err(value_error)?;
        let rgb = py
            .detach(|| draw(&picture, t, false))
            .map_err(PyRuntimeError::new_err)?;
        image_array(py, rgb, picture.size)
    }
}

/// A step's info dict of `e` (see [`Env::info`]).
fn step_info<'py>(py: Python<'py>, e: &TaskEnv) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let s = e.sample();
    let status = e.status();
    d.set_item("t", s.t)?;
    d.set_item(
        "distance",
        (e.task().centre() - s.payload_in_world).length(),
    )?;
    d.set_item("sway", slewsway::physics::task::sway(s))?;
    d.set_item("inside", status.inside)?;
    d.set_item("held", status.held)?;
    d.set_item("done_time", status.outcome.map(|o| o.time))?;
    if let Some(why) = e.failure() {
        d.set_item("failure", why)?;
    }
    Ok(d)
}

/// `reset`'s info dict of `e` (see [`Env::episode_info`]).
fn episode_info<'py>(py: Python<'py>, e: &TaskEnv) -> PyResult<Bound<'py, PyDict>> {
    let d = step_info(py, e)?;
    let p = e.params();
    d.set_item("mass", p.mass)?;
    d.set_item("length0", p.length)?;
    d.set_item("wind_speed", p.wind.speed)?;
    d.set_item("sensor_noise", p.control.sensor.noise)?;
    Ok(d)
}

/// N task environments stepped together inside Rust (threads across the
/// cores, one call per step), with Gymnasium's next-step autoreset: the
/// step after an episode ends resets that environment (its action is
/// ignored, its reward 0, neither flag set).
///
/// With `autoreset="same-step"` (Stable-Baselines3's convention) an
/// environment whose episode ends is reset in the same step: the
/// observation returned is the new episode's first, the last one of the
/// ended episode is in the fifth array returned (NaN rows elsewhere).
#[pyclass(module = "slewsway._core")]
struct VecEnv {
    envs: Vec<TaskEnv>,
    ended: Vec<bool>,
    same_step: bool,
}

type VecStep<'py> = (
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<bool>>,
    Bound<'py, PyArray1<bool>>,
    Option<Bound<'py, PyArray2<f64>>>,
);

#[pymethods]
impl VecEnv {
    #[new]
    #[pyo3(signature = (num_envs, preset=None, scenario=None, *, time_limit=120.0, seed=0, randomize=None, autoreset="next-step", **params))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        num_envs: usize,
        preset: Option<String>,
        scenario: Option<PathBuf>,
        time_limit: f64,
        seed: u64,
        randomize: Option<&Bound<'_, PyDict>>,
        autoreset: &str,
        params: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let same_step = second_of("autoreset", autoreset, ["next-step", "same-step"])?;
        if !(1..=1_000_000).contains(&num_envs) {
            return Err(value_error(format!(
                "num_envs = {num_envs} is out of range: it must be from 1 to 1000000"
            )));
        }
        let request = request("SlewingCraneVectorEnv", preset, scenario, params)?;
        let (params, task) = task_crane(&request)?;
        let r = self::randomize(randomize)?;
        let first = TaskEnv::new(&params, task, r, time_limit, seed).map_err(value_error)?;
        let envs = (0..num_envs as u64)
            .map(|i| {
                let mut e = first.clone();
                e.reset(Some(seed.wrapping_add(i))).map(|()| e)
            })
            .collect::<Result<Vec<_>, _>>()
            .map_err(value_error)?;
        Ok(VecEnv {
            ended: vec![false; envs.len()],
            envs,
            same_step,
        })
    }

    /// Resets every environment, environment i with seed `seed + i` (each
    /// generator goes on when `seed` is None); the observations (N, 15).
    #[pyo3(signature = (seed=None))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seed: Option<u64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let envs = &mut self.envs;
        py.detach(|| {
            envs.par_iter_mut()
                .enumerate()
                .try_for_each(|(i, e)| e.reset(seed.map(|s| s.wrapping_add(i as u64))))
        })
        .map_err(value_error)?;
        self.ended.iter_mut().for_each(|e| *e = false);
        let n = self.envs.len();
        let mut obs = vec![0.0; n * OBSERVATION.len()];
        for (e, o) in self
            .envs
            .iter()
            .zip(obs.chunks_exact_mut(OBSERVATION.len()))
        {
            e.observe(o);
        }
        PyArray1::from_vec(py, obs).reshape([n, OBSERVATION.len()])
    }

    /// One control period of every environment under `actions` (N, 3):
    /// (observations (N, 15), rewards, terminations, truncations, and with
    /// same-step autoreset the ended episodes' last observations).
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<VecStep<'py>> {
        let a = actions.as_array();
        let n = self.envs.len();
        if a.shape() != [n, 3] {
            return Err(value_error(format!(
                "the actions have the shape {:?}: they must be ({n}, 3) (slew, trolley, hoist per environment)",
                a.shape()
            )));
        }
        let actions: Vec<[f64; 3]> = a.rows().into_iter().map(|r| [r[0], r[1], r[2]]).collect();
        let width = OBSERVATION.len();
        let mut obs = vec![0.0; n * width];
        let mut rewards = vec![0.0; n];
        let mut terminated = vec![false; n];
        let mut truncated = vec![false; n];
        let mut last = vec![f64::NAN; if self.same_step { n * width } else { 0 }];
        let mut last_rows: Vec<Option<&mut [f64]>> = if self.same_step {
            last.chunks_exact_mut(width).map(Some).collect()
        } else {
            (0..n).map(|_| None).collect()
        };
        let envs = &mut self.envs;
        let ended = &mut self.ended;
        py.detach(|| {
            envs.par_iter_mut()
                .zip(ended.par_iter_mut())
                .zip(obs.par_chunks_exact_mut(width))
                .zip(rewards.par_iter_mut())
                .zip(terminated.par_iter_mut())
                .zip(truncated.par_iter_mut())
                .zip(actions.par_iter())
                .zip(last_rows.par_iter_mut())
                .for_each(|(((((((e, ended), o), r), term), trunc), a), last)| {
                    if *ended {
                        // Next-step autoreset: the generator goes on.
                        *ended = e.reset(None).is_err();
                    } else {
                        let s = e.step(*a);
                        *r = s.reward;
                        *term = s.terminated;
                        *trunc = s.truncated;
                        *ended = s.terminated || s.truncated;
                        if let (true, Some(last)) = (*ended, last.as_deref_mut()) {
                            // Same-step autoreset: the last observation
                            // aside, the new episode's first returned.
                            e.observe(last);
                            *ended = e.reset(None).is_err();
                        }
                    }
                    e.observe(o);
                });
        });
        drop(last_rows);
        let last = if self.same_step {
            Some(PyArray1::from_vec(py, last).reshape([n, width])?)
        } else {
            None
        };
        Ok((
            PyArray1::from_vec(py, obs).reshape([n, width])?,
            PyArray1::from_vec(py, rewards),
            PyArray1::from_vec(py, terminated),
            PyArray1::from_vec(py, truncated),
            last,
        ))
    }

    /// What the next resets draw, in every environment.
    fn set_randomize(&mut self, randomize: Option<&Bound<'_, PyDict>>) -> PyResult<()> {
        let r = self::randomize(randomize)?;
        for e in &mut self.envs {
            e.set_randomize(r).map_err(value_error)?;
        }
        Ok(())
    }

    /// Environment `i`'s info dict (as the single environment's).
    fn info<'py>(&self, py: Python<'py>, i: usize) -> PyResult<Bound<'py, PyDict>> {
        let e = self
            .envs
            .get(i)
            .ok_or_else(|| value_error(format!("no environment {i}")))?;
        episode_info(py, e)
    }

    #[getter]
    fn num_envs(&self) -> usize {
        self.envs.len()
    }
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(info, m)?)?;
    m.add_function(wrap_pyfunction!(shaping, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(render, m)?)?;
    m.add_function(wrap_pyfunction!(presets, m)?)?;
    m.add_function(wrap_pyfunction!(parameters, m)?)?;
    m.add_class::<Env>()?;
    m.add_class::<VecEnv>()?;
    m.add(
        "CSV_COLUMNS",
        SIMULATE_HEADER.split(',').collect::<Vec<_>>(),
    )?;
    m.add("OBSERVATION", OBSERVATION.to_vec())?;
    Ok(())
}
