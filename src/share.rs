//! Shareable state: the scenario and the display settings as URL query
//! parameters, read by the web app when it starts and written by its
//! "Copy link" button. Pure functions on [`Settings`], no browser: tested
//! natively. The query is `application/x-www-form-urlencoded`
//! (`form_urlencoded` reads and writes it).
//!
//! ```text
//! ?preset=paper&length=0.4&view=boom&model=both
//! ```
//!
//! | key        | value                                                                  |
//! |------------|------------------------------------------------------------------------|
//! | `preset`   | a preset name: the base that the parameters below override (`paper` when absent) |
//! | each row of the parameter table ([`crate::scenario::table`]) | its number, in the row's unit: `radius`, `length`, `omega` or `period` (the sidebar then shows ω or T; not both), `gravity`, `mass`, `stop` (degrees), `accel` |
//! | `motion`   | `uniform` or `start-stop` (`stop` or `accel` imply `start-stop`)       |
//! | `drive`, `shaper` | the boom drive's and the input shaper's kinds           |
//! | each row of the display table ([`crate::settings::DISPLAY_ROWS`]) | `model` (`linear`, `nonlinear` or `exact`, `both`), `view`, `crane`, `exaggerate` (older links: `sway`), `trails` `on`/`off` (`traces`), `trail` its length in s (`trace`), `paths`, `speed`, `plots` (a comma list, or `none`) |
//! | `paused`   | `1`: start paused (start-up only; not written by "Copy link")          |
//! | `backend`  | `webgpu`, `webgl` or `auto` (the default: WebGPU, else WebGL2); kept in the link |
//!
//! A link that names anything describes the whole state: what it leaves out
//! takes the default (so [`query_from_state`] writes only what differs). A
//! value that does not parse or is out of range is reported, one sentence
//! each, and ignored; so is an unknown key. Nothing here panics on input.

use crate::format;
use crate::physics::params::Limits;
use crate::physics::{ControllerKind, DriveKind, MotionKind, ShaperKind};
use crate::scenario::table::{self, Section, CONTROLLER_KEY, DRIVE_KEY, MOTION_KEY, SHAPER_KEY};
use crate::scenario::{self, Scenario};
use crate::settings::{display_row, RateInput, Settings, StartUp, DISPLAY_ROWS, SWITCH_WORDS};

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
    /// Every backend, as the query names them.
    pub const ALL: [Backend; 3] = [Backend::Auto, Backend::WebGpu, Backend::WebGl];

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
    /// What the app starts with: every setting when the link names any
    /// (`start.settings`; the defaults for what it leaves out), and whether
    /// it starts paused.
    pub start: StartUp,
    /// The graphics backend asked for.
    pub backend: Backend,
}

/// The keys that are not rows of the parameter table, in the order
/// [`query_from_state`] writes them.
const START_KEYS: &[&str] = &["paused", "backend"];

/// Every key a link may hold.
fn keys() -> Vec<&'static str> {
    let mut k = vec!["preset"];
    k.extend(table::ROWS.iter().map(|r| r.url));
    k.extend(table::TASK_ROWS.iter().map(|r| r.url));
    k.push(MOTION_KEY);
    k.push(DRIVE_KEY);
    k.push(SHAPER_KEY);
    k.push(CONTROLLER_KEY);
    k.extend(DISPLAY_ROWS.iter().filter(|r| r.in_links).map(|r| r.key));
    k.extend(START_KEYS);
    k
}

/// A number for a link: the shortest text that reads back within 12
/// significant digits (`30`, not `30.000000000000004`).
pub fn format_number(v: f64) -> String {
    format::sig(v, 12)
}

/// `v` for a link, short ([`format_number`]) unless its 12 digits would
/// round it out of `limits` (a rate at its slowest, written as a period):
/// then the shortest text that reads back exactly.
fn number_within(v: f64, limits: &Limits) -> String {
    let short = format_number(v);
    match short.parse::<f64>() {
        Ok(x) if limits.check(x).is_ok() || limits.check(v).is_err() => short,
        _ => format::round_trip(v),
    }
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

/// One of `choices` by its name (`name(choice)`), or the sentence listing them.
fn parse_choice<T: Copy>(
    key: &str,
    value: &str,
    choices: &[T],
    name: impl Fn(T) -> &'static str,
    errors: &mut Errors,
) -> Option<T> {
    let v = value.trim().to_ascii_lowercase();
    if let Some(c) = choices.iter().find(|&&c| name(c) == v) {
        return Some(*c);
    }
    let names: Vec<&str> = choices.iter().map(|&c| name(c)).collect();
    errors.ignored(
        key,
        value,
        format!("it must be one of {}", names.join(", ")),
    );
    None
}

fn parse_bool(key: &str, value: &str, errors: &mut Errors) -> Option<bool> {
    let word = value.trim().to_ascii_lowercase();
    let found = SWITCH_WORDS.iter().find(|(w, _)| *w == word);
    if found.is_none() {
        let words: Vec<&str> = SWITCH_WORDS.iter().map(|(w, _)| *w).collect();
        errors.ignored(
            key,
            value,
            format!("it must be one of {}", words.join(", ")),
        );
    }
    found.map(|(_, on)| *on)
}

/// Decoded key–value pairs of a query (with or without its leading `?`).
fn pairs(query: &str) -> Vec<(String, String)> {
    let q = query.trim();
    let q = q.strip_prefix('?').unwrap_or(q);
    form_urlencoded::parse(q.as_bytes())
        .map(|(k, v)| (k.into_owned(), v.into_owned()))
        .collect()
}

/// Reads one display setting into `s` through its row of
/// [`DISPLAY_ROWS`] (false: not a display setting's key or alias, or not
/// one links carry).
fn display_setting(k: &str, v: &str, s: &mut Settings, errors: &mut Errors) -> bool {
    let Some(row) = display_row(k).filter(|r| r.in_links) else {
        return false;
    };
    if let Err(why) = row.read(v, s) {
        errors.ignored(k, v, why);
    }
    true
}

/// The state a URL query describes, and one sentence for each value that was
/// ignored (unknown key, not a number, out of range, …).
pub fn params_from_query(query: &str) -> (LinkState, Vec<String>) {
    let mut r = Reading::default();
    for (key, value) in pairs(query) {
        r.pair(&key, &value);
    }
    r.finish()
}

/// A query being read: what it says so far, and what it said wrong.
struct Reading {
    link: LinkState,
    settings: Settings,
    /// A key other than the start-up flags (`paused`, `backend`) was given.
    names_settings: bool,
    /// The preset the parameters override.
    preset: Option<String>,
    /// The parameters given, over the preset.
    over: Scenario,
    errors: Errors,
}

impl Default for Reading {
    fn default() -> Self {
        Reading {
            link: LinkState::default(),
            settings: Settings::default(),
            names_settings: false,
            preset: None,
            over: Scenario::default(),
            errors: Errors(Vec::new()),
        }
    }
}

impl Reading {
    fn pair(&mut self, k: &str, v: &str) {
        if k != "paused" && k != "backend" {
            self.names_settings = true;
        }
        if let Some(row) = table::ROWS.iter().find(|r| r.url == k) {
            self.param(row, k, v);
        } else if let Some(row) = table::TASK_ROWS.iter().find(|r| r.url == k) {
            if let Some(x) = parse_limited(k, v, &row.limits, &mut self.errors) {
                self.over.set_task(row, x);
            }
        } else if !display_setting(k, v, &mut self.settings, &mut self.errors) {
            self.start_up(k, v);
        }
    }

    /// A row of the parameter table.
    fn param(&mut self, row: &'static table::ParamRow, k: &str, v: &str) {
        let Some(x) = parse_limited(k, v, &row.limits, &mut self.errors) else {
            return;
        };
        let taken = row
            .excludes
            .iter()
            .find_map(|e| self.over.get(e).and(table::row(e)));
        if let Some(other) = taken {
            let why = format!(
                "{} {}= is given too; give one of them",
                other.limits.name, other.url
            );
            self.errors.ignored(k, v, why);
            return;
        }
        self.over.set(row, x);
        if let Some(r) = RateInput::for_key(row.key) {
            self.settings.rate_input = r;
        }
    }

    /// The preset, the motion, and the start-up keys.
    fn start_up(&mut self, k: &str, v: &str) {
        let errors = &mut self.errors;
        match k {
            "preset" => {
                let name = v.trim();
                if scenario::preset_names().contains(&name) {
                    self.preset = Some(name.to_string());
                } else {
                    let names = scenario::preset_names().join(", ");
                    errors.ignored(k, v, format!("no such preset; the presets are {names}"));
                }
            }
            MOTION_KEY => {
                let kind = parse_choice(k, v, &MotionKind::ALL, MotionKind::name, errors);
                self.over.motion = kind.or(self.over.motion);
            }
            DRIVE_KEY => {
                let kind = parse_choice(k, v, &DriveKind::ALL, DriveKind::name, errors);
                self.over.drive = kind.or(self.over.drive);
            }
            SHAPER_KEY => {
                let kind = parse_choice(k, v, &ShaperKind::ALL, ShaperKind::name, errors);
                self.over.shaper = kind.or(self.over.shaper);
            }
            CONTROLLER_KEY => {
                let kind = parse_choice(k, v, &ControllerKind::ALL, ControllerKind::name, errors);
                self.over.controller = kind.or(self.over.controller);
            }
            "paused" => {
                if let Some(b) = parse_bool(k, v, errors) {
                    self.link.start.paused = b;
                }
            }
            "backend" => {
                let v = if v.trim().eq_ignore_ascii_case("webgl2") {
                    "webgl"
                } else {
                    v
                };
                if let Some(b) = parse_choice(k, v, &Backend::ALL, Backend::name, errors) {
                    self.link.backend = b;
                }
            }
            _ => errors.0.push(format!(
                "unknown parameter '{k}' ignored; the parameters are {}",
                keys().join(", ")
            )),
        }
    }

    /// The parameters, by the scenario's rules (what they refuse is
    /// reported and dropped), and the link.
    fn finish(mut self) -> (LinkState, Vec<String>) {
        if let Err(e) = self.over.motion_kind("the link") {
            self.errors.0.push(format!("{e}: ignored"));
            self.over = self.over.without_conflicts();
        }
        let base_name = self.preset.unwrap_or_else(|| "paper".to_string());
        let base = scenario::preset(&base_name).unwrap_or_default();
        let overridden = !self.over.is_empty();
        let scenario = base.overridden_by(&self.over);
        match scenario.params("the link") {
            Ok(p) => {
                self.settings.params = p;
                self.settings.preset = (!overridden).then_some(base_name);
                self.settings.task = scenario.task;
                // The load's size of a `payload-size=` key, else the scenario's.
                if self.settings.payload_size.is_none() {
                    self.settings.payload_size = scenario.payload_size;
                }
            }
            Err(e) => self
                .errors
                .0
                .push(format!("the parameters were refused: {e}")),
        }
        if self.names_settings {
            self.link.start.settings = Some(self.settings);
        }
        (self.link, self.errors.0)
    }
}

/// The query (without `?`) that describes `settings`: the preset's name
/// when the parameters are a preset's, else every parameter that applies
/// (ω or T as the sidebar types it); then each display setting that differs
/// from the default.
pub fn query_from_state(settings: &Settings) -> String {
    let mut parts: Vec<(&str, String)> = Vec::new();
    let p = &settings.params;
    let preset = settings.preset.as_deref().and_then(|name| {
        let s = scenario::preset(name).ok()?;
        let q = s.params(name).ok()?;
        Some((q, s.task))
    });
    let preset_matches = preset.is_some_and(|(q, _)| q == *p);
    let preset_task = preset.and_then(|(_, task)| task);
    match settings.preset.as_deref() {
        Some(name) if preset_matches => parts.push(("preset", name.to_string())),
        _ => {
            for sec in Section::ALL {
                if sec == Section::Motion && p.motion.kind() != MotionKind::Uniform {
                    parts.push((MOTION_KEY, p.motion.kind().name().to_string()));
                }
                if let (Section::Drive, Some(d)) = (sec, p.drive) {
                    parts.push((DRIVE_KEY, d.kind.name().to_string()));
                }
                if sec == Section::Shaper && p.shaper.is_on() {
                    parts.push((SHAPER_KEY, p.shaper.kind.name().to_string()));
                }
                if sec == Section::Control && p.control.is_on() {
                    parts.push((CONTROLLER_KEY, p.control.kind.name().to_string()));
                }
                for row in table::section(sec) {
                    let other_rate =
                        RateInput::for_key(row.key).is_some_and(|r| r != settings.rate_input);
                    if let (Some(v), false) = (row.written(p), other_rate) {
                        parts.push((row.url, number_within(v, &row.limits)));
                    }
                }
            }
        }
    }
    // The task, whole, unless it is the preset's own.
    if let Some(task) = settings
        .task
        .filter(|t| !(preset_matches && preset_task == Some(*t)))
    {
        for row in table::TASK_ROWS {
            if let Some(v) = (row.get)(&task) {
                parts.push((row.url, number_within(v, &row.limits)));
            }
        }
    }
    let d = Settings::default();
    for row in DISPLAY_ROWS.iter().filter(|r| r.in_links) {
        let value = row.text(settings);
        if value != row.text(&d) {
            parts.push((row.key, value));
        }
    }
    let encode = |v: &str| -> String {
        // Commas stay readable: they need no escape in a query.
        form_urlencoded::byte_serialize(v.as_bytes())
            .collect::<String>()
            .replace("%2C", ",")
    };
    parts
        .iter()
        .map(|(k, v)| format!("{k}={}", encode(v)))
        .collect::<Vec<_>>()
        .join("&")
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
    use crate::choices::PlotToggles;
    use crate::physics::{Params, SlewMotion};

    use crate::choices::{Paths, View};
    use crate::physics::Models;
    type ModelChoice = Models;
    type ViewKind = View;
    type PathChoice = Paths;

    fn settings_of(query: &str) -> (Settings, Vec<String>) {
        let (link, errors) = params_from_query(query);
        (
            link.start.settings.expect("the query names settings"),
            errors,
        )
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
        assert!(
            link.start.settings.is_none(),
            "start-up flags are not settings"
        );
        assert!(link.start.paused);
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
            trails: false,
            paths: PathChoice::Both,
            trail_seconds: 90.0,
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
                stop_angle: 90f64.to_radians(),
                max_accel: 0.05,
            },
            ..Params::paper()
        };
        s.plots = PlotToggles {
            tension: false,
            sway: true,
            relative_path: false,
            absolute_path: true,
            amplitude: true,
            ..PlotToggles::NONE
        };
        let q = query_from_state(&s);
        assert_eq!(
            q,
            "radius=1.25&length=0.3&omega=0.37&gravity=1.62&mass=250&motion=start-stop&stop=90&accel=0.05\
             &model=linear&view=top&exaggerate=12&trails=off&trail=90&paths=both&speed=2.5&plots=sway,absolute,amplitude"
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
        assert_eq!(s.trails, d.trails);
        assert_eq!(s.trail_seconds, d.trail_seconds);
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
                stop_angle,
                max_accel,
            } => {
                assert!((stop_angle - 90f64.to_radians()).abs() < 1e-15);
                assert_eq!(SlewMotion::STOP_AT_180.kind(), MotionKind::StartStop);
                assert_eq!(max_accel, 0.1);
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
                stop_angle,
                max_accel,
            } => {
                assert!((stop_angle - std::f64::consts::PI).abs() < 1e-12);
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
        let (s, errors) = settings_of("?length=%200.5%20&plots=tension%2Csway");
        assert!(errors.is_empty(), "{errors:?}");
        assert_eq!(s.params.length, 0.5);
        assert!(s.plots.tension && s.plots.sway && !s.plots.relative_path);
        let (s, errors) = settings_of("length=0.5+&view=%zz");
        assert_eq!(s.params.length, 0.5);
        assert_eq!(errors.len(), 1, "{errors:?}");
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

    /// 10,000 cases, or more where `PROPTEST_CASES` asks for more.
    fn link_cases() -> proptest::test_runner::Config {
        let asked = std::env::var("PROPTEST_CASES")
            .ok()
            .and_then(|v| v.trim().parse::<u32>().ok());
        proptest::test_runner::Config {
            cases: asked.map_or(10_000, |n| n.max(10_000)),
            failure_persistence: None,
            ..proptest::test_runner::Config::default()
        }
    }

    proptest::proptest! {
        #![proptest_config(link_cases())]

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
