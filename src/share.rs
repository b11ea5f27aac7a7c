//! Shareable state: the scenario and the display settings as URL query
//! parameters, read by the web app when it starts and written by its
//! "Copy link" button. Pure functions on [`Settings`], no browser: tested
//! natively.
//!
//! ```text
//! ?preset=paper&length=0.4&view=boom&model=both
//! ```
//!
//! | key        | value                                                                  |
//! |------------|------------------------------------------------------------------------|
//! | `preset`   | a preset name: the base that the parameters below override (`paper` when absent) |
//! | `radius`   | boom radius R, m                                                       |
//! | `length`   | cable length l, m                                                      |
//! | `period`   | slewing period T, s (the sidebar then shows T) — or `omega`, rad/s (it shows ω); not both |
//! | `gravity`  | g, m/s²                                                                |
//! | `mass`     | payload mass m, kg                                                     |
//! | `motion`   | `uniform` or `start-stop`                                              |
//! | `stop`     | start–stop: stop angle, degrees (implies `start-stop`)                 |
//! | `accel`    | start–stop: angular acceleration ε, rad/s² (implies `start-stop`)      |
//! | `model`    | `linear`, `nonlinear` (or `exact`), `both`                             |
//! | `view`     | `inertial`, `boom`, `top`                                              |
//! | `sway`     | sway exaggeration in the 3D view, 1–50                                 |
//! | `traces`   | `on` / `off`                                                           |
//! | `trace`    | trace length, s                                                        |
//! | `paths`    | `auto`, `absolute`, `relative`, `both`                                 |
//! | `speed`    | playback speed, 0.1–10                                                 |
//! | `plots`    | comma list of `tension`, `sway`, `relative`, `absolute`, `amplitude`, or `none` |
//! | `paused`   | `1`: start paused (start-up only; not written by "Copy link")          |
//! | `backend`  | `webgpu`, `webgl` or `auto` (the default: WebGPU, else WebGL2); kept in the link |
//!
//! A link that names anything describes the whole state: what it leaves out
//! takes the default (so [`query_from_state`] writes only what differs). A
//! value that does not parse or is out of range is reported, one sentence
//! each, and ignored; so is an unknown key. Nothing here panics on input.

use crate::app::settings::{
    ModelChoice, PathChoice, PlotToggles, RateInput, Settings, ViewKind, EXAGGERATION_RANGE,
    SPEED_RANGE, TRACE_RANGE,
};
use crate::physics::params::{Limits, GRAVITY, LENGTH, MASS, MAX_ACCEL, OMEGA, PERIOD, RADIUS};
use crate::scenario::{self, MotionSpec, Scenario};
use crate::ui::sidebar::STOP_ANGLE_DEG;
use std::fmt::Write as _;

/// Which graphics API the web app asks wgpu for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Backend {
    /// WebGPU where the browser has it, WebGL2 otherwise.
    #[default]
    Auto,
    /// WebGPU only.
    WebGpu,
    /// WebGL2 only.
    WebGl,
}

impl Backend {
    /// The query value.
    pub fn name(self) -> &'static str {
        match self {
            Backend::Auto => "auto",
            Backend::WebGpu => "webgpu",
            Backend::WebGl => "webgl",
        }
    }
}

/// What a link asks for.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LinkState {
    /// The settings the link describes (the defaults for what it leaves
    /// out), or `None` when it names no setting at all (then the stored ones apply).
    pub settings: Option<Settings>,
    /// Start paused.
    pub paused: bool,
    /// The graphics backend asked for.
    pub backend: Backend,
}

/// The keys, in the order [`query_from_state`] writes them.
pub const KEYS: &[&str] = &[
    "preset", "radius", "length", "period", "omega", "gravity", "mass", "motion", "stop", "accel",
    "model", "view", "sway", "traces", "trace", "paths", "speed", "plots", "paused", "backend",
];

/// Names of the plots in `plots=`, in the order of the sidebar.
const PLOT_NAMES: [&str; 5] = ["tension", "sway", "relative", "absolute", "amplitude"];

/// Decodes one `application/x-www-form-urlencoded` component (`+` is a
/// blank, `%XX` a byte); a malformed escape is kept as it is.
fn decode(s: &str) -> String {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'+' => out.push(b' '),
            b'%' if i + 2 < bytes.len() => {
                let hex = std::str::from_utf8(&bytes[i + 1..i + 3])
                    .ok()
                    .and_then(|h| u8::from_str_radix(h, 16).ok());
                match hex {
                    Some(b) => {
                        out.push(b);
                        i += 2;
                    }
                    None => out.push(b'%'),
                }
            }
            b => out.push(b),
        }
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// Encodes a value for a query (only what a value here can hold needs it).
fn encode(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        if c.is_ascii_alphanumeric() || "-._~,".contains(c) {
            out.push(c);
        } else {
            let mut buf = [0u8; 4];
            for b in c.encode_utf8(&mut buf).bytes() {
                let _ = write!(out, "%{b:02X}");
            }
        }
    }
    out
}

/// A number for a link: the shortest text that reads back within 12
/// significant digits (`30`, not `30.000000000000004`).
pub fn format_number(v: f64) -> String {
    if !v.is_finite() {
        return v.to_string();
    }
    let rounded: f64 = format!("{v:.11e}").parse().unwrap_or(v);
    rounded.to_string()
}

/// Collects the errors of one parse.
struct Errors(Vec<String>);

impl Errors {
    fn ignored(&mut self, key: &str, value: &str, why: impl std::fmt::Display) {
        self.0.push(format!("{key}={value} ignored: {why}"));
    }
}

fn parse_number(key: &str, value: &str, errors: &mut Errors) -> Option<f64> {
    match value.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Some(v),
        _ => {
            errors.ignored(key, value, "not a number");
            None
        }
    }
}

fn parse_limited(key: &str, value: &str, limits: &Limits, errors: &mut Errors) -> Option<f64> {
    let v = parse_number(key, value, errors)?;
    match limits.check(v) {
        Ok(v) => Some(v),
        Err(e) => {
            errors.ignored(key, value, e);
            None
        }
    }
}

fn parse_in_range(
    key: &str,
    value: &str,
    range: (f64, f64),
    unit: &str,
    errors: &mut Errors,
) -> Option<f64> {
    let v = parse_number(key, value, errors)?;
    if v >= range.0 && v <= range.1 {
        Some(v)
    } else {
        let (lo, hi) = (format_number(range.0), format_number(range.1));
        errors.ignored(
            key,
            value,
            format!("it must be between {lo} and {hi}{unit}"),
        );
        None
    }
}

fn parse_choice<T: Copy>(
    key: &str,
    value: &str,
    choices: &[(&str, T)],
    errors: &mut Errors,
) -> Option<T> {
    let v = value.trim().to_ascii_lowercase();
    if let Some((_, c)) = choices.iter().find(|(name, _)| *name == v) {
        return Some(*c);
    }
    let names: Vec<&str> = choices.iter().map(|(n, _)| *n).collect();
    errors.ignored(
        key,
        value,
        format!("it must be one of {}", names.join(", ")),
    );
    None
}

fn parse_bool(key: &str, value: &str, errors: &mut Errors) -> Option<bool> {
    const CHOICES: &[(&str, bool)] = &[
        ("on", true),
        ("off", false),
        ("1", true),
        ("0", false),
        ("true", true),
        ("false", false),
        ("yes", true),
        ("no", false),
    ];
    parse_choice(key, value, CHOICES, errors)
}

fn parse_plots(key: &str, value: &str, errors: &mut Errors) -> Option<PlotToggles> {
    let mut t = PlotToggles {
        tension: false,
        sway: false,
        relative_path: false,
        absolute_path: false,
        amplitude: false,
    };
    let v = value.trim().to_ascii_lowercase();
    if v == "none" || v.is_empty() {
        return Some(t);
    }
    for name in v.split(',').map(str::trim).filter(|n| !n.is_empty()) {
        let slot = match name {
            "tension" => &mut t.tension,
            "sway" => &mut t.sway,
            "relative" => &mut t.relative_path,
            "absolute" => &mut t.absolute_path,
            "amplitude" => &mut t.amplitude,
            _ => {
                errors.ignored(
                    key,
                    value,
                    format!(
                        "unknown plot '{name}'; the plots are {}, or none",
                        PLOT_NAMES.join(", ")
                    ),
                );
                return None;
            }
        };
        *slot = true;
    }
    Some(t)
}

/// Splits a query (with or without its leading `?`) into decoded key–value pairs.
fn pairs(query: &str) -> Vec<(String, String)> {
    let q = query.trim();
    let q = q.strip_prefix('?').unwrap_or(q);
    q.split('&')
        .filter(|p| !p.is_empty())
        .map(|p| match p.split_once('=') {
            Some((k, v)) => (decode(k), decode(v)),
            None => (decode(p), String::new()),
        })
        .collect()
}

/// The state a URL query describes, and one sentence for each value that was
/// ignored (unknown key, not a number, out of range, …).
pub fn params_from_query(query: &str) -> (LinkState, Vec<String>) {
    let mut errors = Errors(Vec::new());
    let mut link = LinkState::default();
    let mut s = Settings::default();
    let mut names_settings = false;

    // The scenario: a preset as the base, single parameters over it.
    let mut preset_name: Option<String> = None;
    let mut over = Scenario::default();
    let mut motion: Option<&'static str> = None;
    let mut stop_deg: Option<f64> = None;
    let mut accel: Option<f64> = None;

    for (key, value) in pairs(query) {
        let (k, v) = (key.as_str(), value.as_str());
        if k != "paused" && k != "backend" {
            names_settings = true;
        }
        match k {
            "preset" => {
                let name = v.trim();
                if scenario::preset_names().contains(&name) {
                    preset_name = Some(name.to_string());
                } else {
                    errors.ignored(
                        k,
                        v,
                        format!(
                            "no such preset; the presets are {}",
                            scenario::preset_names().join(", ")
                        ),
                    );
                }
            }
            "radius" => over.radius = parse_limited(k, v, &RADIUS, &mut errors).or(over.radius),
            "length" => over.length = parse_limited(k, v, &LENGTH, &mut errors).or(over.length),
            "omega" => over.omega = parse_limited(k, v, &OMEGA, &mut errors).or(over.omega),
            "period" => over.period = parse_limited(k, v, &PERIOD, &mut errors).or(over.period),
            "gravity" => {
                over.gravity = parse_limited(k, v, &GRAVITY, &mut errors).or(over.gravity);
            }
            "mass" => over.mass = parse_limited(k, v, &MASS, &mut errors).or(over.mass),
            "motion" => {
                let choices = [("uniform", "uniform"), ("start-stop", "start-stop")];
                motion = parse_choice(k, v, &choices, &mut errors).or(motion);
            }
            "stop" => stop_deg = parse_limited(k, v, &STOP_ANGLE_DEG, &mut errors).or(stop_deg),
            "accel" => accel = parse_limited(k, v, &MAX_ACCEL, &mut errors).or(accel),
            "model" => {
                let choices = [
                    ("linear", ModelChoice::Linear),
                    ("nonlinear", ModelChoice::Nonlinear),
                    ("exact", ModelChoice::Nonlinear),
                    ("both", ModelChoice::Both),
                ];
                if let Some(m) = parse_choice(k, v, &choices, &mut errors) {
                    s.models = m;
                }
            }
            "view" => {
                let choices = [
                    ("inertial", ViewKind::Inertial),
                    ("boom", ViewKind::Boom),
                    ("top", ViewKind::Top),
                ];
                if let Some(view) = parse_choice(k, v, &choices, &mut errors) {
                    s.view = view;
                }
            }
            "sway" => {
                let r = (
                    f64::from(*EXAGGERATION_RANGE.start()),
                    f64::from(*EXAGGERATION_RANGE.end()),
                );
                if let Some(x) = parse_in_range(k, v, r, "", &mut errors) {
                    s.exaggeration = x as f32;
                }
            }
            "traces" => {
                if let Some(b) = parse_bool(k, v, &mut errors) {
                    s.traces = b;
                }
            }
            "trace" => {
                let r = (*TRACE_RANGE.start(), *TRACE_RANGE.end());
                if let Some(x) = parse_in_range(k, v, r, " s", &mut errors) {
                    s.trace_seconds = x;
                }
            }
            "paths" => {
                let choices = [
                    ("auto", PathChoice::Auto),
                    ("absolute", PathChoice::Absolute),
                    ("relative", PathChoice::Relative),
                    ("both", PathChoice::Both),
                ];
                if let Some(p) = parse_choice(k, v, &choices, &mut errors) {
                    s.paths = p;
                }
            }
            "speed" => {
                let r = (*SPEED_RANGE.start(), *SPEED_RANGE.end());
                if let Some(x) = parse_in_range(k, v, r, "×", &mut errors) {
                    s.speed = x;
                }
            }
            "plots" => {
                if let Some(p) = parse_plots(k, v, &mut errors) {
                    s.plots = p;
                }
            }
            "paused" => {
                if let Some(b) = parse_bool(k, v, &mut errors) {
                    link.paused = b;
                }
            }
            "backend" => {
                let choices = [
                    ("auto", Backend::Auto),
                    ("webgpu", Backend::WebGpu),
                    ("webgl", Backend::WebGl),
                    ("webgl2", Backend::WebGl),
                ];
                if let Some(b) = parse_choice(k, v, &choices, &mut errors) {
                    link.backend = b;
                }
            }
            _ => errors.0.push(format!(
                "unknown parameter '{k}' ignored; the parameters are {}",
                KEYS.join(", ")
            )),
        }
    }

    if over.omega.is_some() && over.period.is_some() {
        errors
            .0
            .push("omega and period both given: period ignored (T = 2π/ω)".to_string());
        over.period = None;
    }
    if over.omega.is_some() {
        s.rate_input = RateInput::Omega;
    } else if over.period.is_some() {
        s.rate_input = RateInput::Period;
    }

    let base_name = preset_name.clone().unwrap_or_else(|| "paper".to_string());
    let base = scenario::preset(&base_name).unwrap_or_default();
    let start_stop_detail = stop_deg.is_some() || accel.is_some();
    over.motion = match (motion, start_stop_detail) {
        (Some("uniform"), true) => {
            errors.0.push(
                "stop and accel ignored: they describe a start-stop motion, and motion=uniform"
                    .to_string(),
            );
            Some(MotionSpec::Uniform)
        }
        (Some("uniform"), false) => Some(MotionSpec::Uniform),
        (Some(_), _) | (None, true) => {
            Some(MotionSpec::start_stop_over(base.motion, stop_deg, accel))
        }
        (None, false) => None,
    };
    let overridden = over != Scenario::default();
    match base.overridden_by(&over).params("the link") {
        Ok(p) => {
            s.params = p;
            s.preset = if overridden {
                None
            } else {
                Some(base_name.clone())
            };
        }
        Err(e) => errors.0.push(format!("the parameters were refused: {e}")),
    }

    if names_settings {
        link.settings = Some(s);
    }
    (link, errors.0)
}

/// The query (without `?`) that describes `settings`: the preset's name
/// when the parameters are a preset's, else every parameter; then each
/// display setting that differs from the default.
pub fn query_from_state(settings: &Settings) -> String {
    let mut parts: Vec<(&str, String)> = Vec::new();
    let p = &settings.params;
    let preset_matches = settings.preset.as_deref().is_some_and(|name| {
        scenario::preset(name)
            .and_then(|s| s.params(name))
            .is_ok_and(|q| q == *p)
    });
    match settings.preset.as_deref() {
        Some(name) if preset_matches => parts.push(("preset", name.to_string())),
        _ => {
            parts.push(("radius", format_number(p.radius)));
            parts.push(("length", format_number(p.length)));
            match settings.rate_input {
                RateInput::Period => parts.push(("period", format_number(p.period()))),
                RateInput::Omega => parts.push(("omega", format_number(p.omega))),
            }
            parts.push(("gravity", format_number(p.gravity)));
            parts.push(("mass", format_number(p.mass)));
            if let crate::physics::SlewMotion::StartStop {
                target_angle,
                max_accel,
            } = p.motion
            {
                parts.push(("motion", "start-stop".to_string()));
                parts.push(("stop", format_number(target_angle.to_degrees())));
                parts.push(("accel", format_number(max_accel)));
            }
        }
    }
    let d = Settings::default();
    if settings.models != d.models {
        let m = match settings.models {
            ModelChoice::Linear => "linear",
            ModelChoice::Nonlinear => "nonlinear",
            ModelChoice::Both => "both",
        };
        parts.push(("model", m.to_string()));
    }
    if settings.view != d.view {
        let v = match settings.view {
            ViewKind::Inertial => "inertial",
            ViewKind::Boom => "boom",
            ViewKind::Top => "top",
        };
        parts.push(("view", v.to_string()));
    }
    if settings.exaggeration != d.exaggeration {
        parts.push(("sway", format_number(f64::from(settings.exaggeration))));
    }
    if settings.traces != d.traces {
        parts.push((
            "traces",
            if settings.traces { "on" } else { "off" }.to_string(),
        ));
    }
    if settings.trace_seconds != d.trace_seconds {
        parts.push(("trace", format_number(settings.trace_seconds)));
    }
    if settings.paths != d.paths {
        let v = match settings.paths {
            PathChoice::Auto => "auto",
            PathChoice::Absolute => "absolute",
            PathChoice::Relative => "relative",
            PathChoice::Both => "both",
        };
        parts.push(("paths", v.to_string()));
    }
    if settings.speed != d.speed {
        parts.push(("speed", format_number(settings.speed)));
    }
    if settings.plots != d.plots {
        let t = &settings.plots;
        let on = [
            t.tension,
            t.sway,
            t.relative_path,
            t.absolute_path,
            t.amplitude,
        ];
        let names: Vec<&str> = PLOT_NAMES
            .iter()
            .zip(on)
            .filter_map(|(n, on)| on.then_some(*n))
            .collect();
        let v = if names.is_empty() {
            "none".to_string()
        } else {
            names.join(",")
        };
        parts.push(("plots", v));
    }
    let mut out = String::new();
    for (k, v) in parts {
        if !out.is_empty() {
            out.push('&');
        }
        out.push_str(k);
        out.push('=');
        out.push_str(&encode(&v));
    }
    out
}

/// Puts the shared settings of a link (`from`) into `to`, keeping what a
/// link does not carry (the export file names and image size).
pub fn apply(from: &Settings, to: &mut Settings) {
    *to = Settings {
        csv_path: std::mem::take(&mut to.csv_path),
        png_path: std::mem::take(&mut to.png_path),
        png_size: to.png_size,
        scenario_path: std::mem::take(&mut to.scenario_path),
        ..from.clone()
    };
}

/// Adds the backend to a query when it is not the default (so that a link
/// copied from a forced-backend page keeps it).
pub fn with_backend(query: String, backend: Backend) -> String {
    if backend == Backend::Auto {
        return query;
    }
    if query.is_empty() {
        format!("backend={}", backend.name())
    } else {
        format!("{query}&backend={}", backend.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::{Params, SlewMotion};

    fn settings_of(query: &str) -> (Settings, Vec<String>) {
        let (link, errors) = params_from_query(query);
        (link.settings.expect("the query names settings"), errors)
    }

    #[test]
    fn the_issue_example() {
        let (s, errors) = settings_of("?preset=paper&length=0.4&view=boom&model=both");
        assert!(errors.is_empty(), "{errors:?}");
        assert_eq!(s.params.length, 0.4);
        assert_eq!(s.params.radius, Params::paper().radius);
        assert_eq!(
            s.preset, None,
            "an overridden preset is no longer the preset"
        );
        assert_eq!(s.view, ViewKind::Boom);
        assert_eq!(s.models, ModelChoice::Both);
    }

    #[test]
    fn an_empty_query_names_nothing() {
        for q in ["", "?", "?&&"] {
            let (link, errors) = params_from_query(q);
            assert_eq!(link, LinkState::default(), "{q}");
            assert!(errors.is_empty());
        }
        let (link, errors) = params_from_query("?paused=1&backend=webgl");
        assert!(errors.is_empty(), "{errors:?}");
        assert!(link.settings.is_none(), "start-up flags are not settings");
        assert!(link.paused);
        assert_eq!(link.backend, Backend::WebGl);
    }

    #[test]
    fn a_preset_alone_stays_that_preset() {
        let (s, errors) = settings_of("preset=fig2-a");
        assert!(errors.is_empty(), "{errors:?}");
        assert_eq!(s.preset.as_deref(), Some("fig2-a"));
        assert_eq!(s.params.length, 0.206);
        assert_eq!(query_from_state(&s), "preset=fig2-a");
        let (s, _) = settings_of("preset=stop-at-180");
        assert!(matches!(s.params.motion, SlewMotion::StartStop { .. }));
    }

    #[test]
    fn every_setting_round_trips() {
        let mut s = Settings {
            models: ModelChoice::Linear,
            view: ViewKind::Top,
            rate_input: RateInput::Omega,
            exaggeration: 12.0,
            traces: false,
            paths: PathChoice::Both,
            trace_seconds: 90.0,
            speed: 2.5,
            preset: None,
            ..Settings::default()
        };
        s.params = Params {
            radius: 1.25,
            length: 0.3,
            omega: 0.37,
            gravity: 1.62,
            mass: 250.0,
            motion: SlewMotion::StartStop {
                target_angle: 90f64.to_radians(),
                max_accel: 0.05,
            },
        };
        s.plots = PlotToggles {
            tension: false,
            sway: true,
            relative_path: false,
            absolute_path: true,
            amplitude: true,
        };
        let q = query_from_state(&s);
        assert_eq!(
            q,
            "radius=1.25&length=0.3&omega=0.37&gravity=1.62&mass=250&motion=start-stop&stop=90&accel=0.05\
             &model=linear&view=top&sway=12&traces=off&trace=90&paths=both&speed=2.5&plots=sway,absolute,amplitude"
        );
        let (back, errors) = settings_of(&q);
        assert!(errors.is_empty(), "{errors:?}");
        assert_eq!(back, s);
    }

    #[test]
    fn the_period_reads_back_as_typed() {
        let mut s = Settings {
            preset: None,
            ..Settings::default()
        };
        s.params.omega = std::f64::consts::TAU / 30.0;
        let q = query_from_state(&s);
        assert!(q.contains("period=30&"), "{q}");
        let (back, errors) = settings_of(&q);
        assert!(errors.is_empty(), "{errors:?}");
        assert_eq!(back.rate_input, RateInput::Period);
        assert!((back.params.omega - s.params.omega).abs() < 1e-15);
    }

    #[test]
    fn defaults_make_the_shortest_link() {
        assert_eq!(query_from_state(&Settings::default()), "preset=paper");
        let (s, errors) = settings_of("preset=paper");
        assert!(errors.is_empty());
        assert_eq!(s, Settings::default());
        assert_eq!(
            with_backend("preset=paper".into(), Backend::WebGl),
            "preset=paper&backend=webgl"
        );
        assert_eq!(with_backend(String::new(), Backend::Auto), "");
    }

    #[test]
    fn invalid_values_are_reported_and_ignored() {
        let (s, errors) = settings_of(
            "length=abc&radius=-3&view=sideways&model=quantum&sway=0&speed=1e9&plots=tension,pie\
             &traces=maybe&preset=nope&mass=NaN&period=inf&trace=2e3&motion=spin&stop=-5&accel=1e9&frobnicate=1",
        );
        let d = Settings::default();
        assert_eq!(s.params, d.params, "nothing invalid is applied");
        assert_eq!(s.view, d.view);
        assert_eq!(s.models, d.models);
        assert_eq!(s.exaggeration, d.exaggeration);
        assert_eq!(s.speed, d.speed);
        assert_eq!(s.plots, d.plots);
        assert_eq!(s.traces, d.traces);
        assert_eq!(s.trace_seconds, d.trace_seconds);
        assert_eq!(errors.len(), 16, "{errors:#?}");
        let all = errors.join("\n");
        for needle in [
            "length=abc ignored: not a number",
            "radius=-3 ignored: boom radius R = -3 m is out of range",
            "view=sideways ignored: it must be one of inertial, boom, top",
            "unknown plot 'pie'",
            "no such preset",
            "unknown parameter 'frobnicate'",
            "speed=1e9 ignored: it must be between 0.1 and 10×",
        ] {
            assert!(all.contains(needle), "missing «{needle}» in\n{all}");
        }
    }

    #[test]
    fn valid_values_survive_invalid_neighbours() {
        let (s, errors) = settings_of("length=0.5&radius=oops&view=top");
        assert_eq!(errors.len(), 1);
        assert_eq!(s.params.length, 0.5);
        assert_eq!(s.params.radius, Params::paper().radius);
        assert_eq!(s.view, ViewKind::Top);
    }

    #[test]
    fn motion_rules_follow_the_command_line() {
        let (s, errors) = settings_of("stop=90");
        assert!(errors.is_empty(), "{errors:?}");
        match s.params.motion {
            SlewMotion::StartStop {
                target_angle,
                max_accel,
            } => {
                assert!((target_angle - 90f64.to_radians()).abs() < 1e-15);
                assert_eq!(max_accel, scenario::DEFAULT_ACCEL);
            }
            SlewMotion::Uniform => panic!("stop= implies start-stop"),
        }
        let (s, errors) = settings_of("motion=uniform&accel=0.2");
        assert_eq!(errors.len(), 1, "{errors:?}");
        assert_eq!(s.params.motion, SlewMotion::Uniform);
        let (s, errors) = settings_of("preset=stop-at-180&accel=0.2");
        assert!(errors.is_empty());
        match s.params.motion {
            SlewMotion::StartStop {
                target_angle,
                max_accel,
            } => {
                assert!((target_angle - std::f64::consts::PI).abs() < 1e-12);
                assert_eq!(max_accel, 0.2);
            }
            SlewMotion::Uniform => panic!("the preset's motion is kept"),
        }
        let (s, errors) = settings_of("omega=0.3&period=20");
        assert_eq!(errors.len(), 1, "{errors:?}");
        assert_eq!(s.params.omega, 0.3);
        assert_eq!(s.rate_input, RateInput::Omega);
    }

    #[test]
    fn decoding_is_forgiving() {
        assert_eq!(decode("a%20b+c"), "a b c");
        assert_eq!(decode("100%"), "100%");
        assert_eq!(decode("%zz%4"), "%zz%4");
        assert_eq!(decode("%C3%A9"), "é");
        let (s, errors) = settings_of("?length=%200.5%20&plots=tension%2Csway");
        assert!(errors.is_empty(), "{errors:?}");
        assert_eq!(s.params.length, 0.5);
        assert!(s.plots.tension && s.plots.sway && !s.plots.relative_path);
        assert_eq!(encode("a b,é"), "a%20b,%C3%A9");
    }

    #[test]
    fn numbers_are_short() {
        assert_eq!(format_number(30.000000000000004), "30");
        assert_eq!(format_number(0.825), "0.825");
        assert_eq!(format_number(1e-4), "0.0001");
        assert_eq!(
            format_number(std::f64::consts::TAU / 30.0),
            "0.209439510239"
        );
    }

    proptest::proptest! {
        #[test]
        fn never_panics(q in ".{0,200}") {
            let _ = params_from_query(&q);
        }

        #[test]
        fn custom_params_round_trip(
            radius in 0.01f64..100.0,
            length in 0.01f64..100.0,
            omega in 1e-3f64..10.0,
            by_period: bool,
        ) {
            let mut s = Settings { preset: None, ..Settings::default() };
            s.params = Params { radius, length, omega, ..Params::paper() };
            s.rate_input = if by_period { RateInput::Period } else { RateInput::Omega };
            let (back, errors) = settings_of(&query_from_state(&s));
            proptest::prop_assert!(errors.is_empty(), "{:?}", errors);
            for (a, b) in [(back.params.radius, radius), (back.params.length, length), (back.params.omega, omega)] {
                proptest::prop_assert!((a - b).abs() <= 1e-11 * b, "{} vs {}", a, b);
            }
        }
    }
}
