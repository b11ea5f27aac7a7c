//! The parameter table: every number a user can set, one row each. The row
//! is the only declaration of a parameter outside the physics: its key in
//! scenario files and `info --json`, its command-line flag, its URL key, its
//! sidebar label, its unit, its allowed range and how it reads and sets
//! [`Params`]. The clap flags (`cli`), the links (`share`), the sidebar
//! (`ui::sidebar`), scenario files ([`super::Scenario`]) and `info --json`
//! (`report`) all walk [`ROWS`]; none lists the parameters again.
//!
//! Adding a parameter is adding its field and physics to [`Params`] and its
//! row here.
//!
//! The slewing motion's kind is not a number: it is [`MotionKind`], keyed
//! [`MOTION_KEY`] everywhere. Rows marked `start_stop` are details of a
//! start–stop motion; giving one implies that motion (the rule lives in
//! [`super::Scenario::motion_kind`]).

use crate::physics::params::{
    Control, ControllerKind, CONTROL_PERIOD, DEFAULT_CONTROL_PERIOD, GAIN_SWAY_D, GAIN_SWAY_P,
    SENSOR_LATENCY, SENSOR_NOISE, SENSOR_RATE, SENSOR_RESOLUTION, SENSOR_SEED,
};
use crate::physics::params::{
    Limits, Wind, BOOM_INERTIA, COULOMB_FRICTION, DEFAULT_WIND_CD, DRAG, GAIN_I, GAIN_P, GRAVITY,
    GUST_DURATION, GUST_SPEED, GUST_START, HOIST, HOOK_MASS, LENGTH, MASS, MAX_ACCEL, NO_LOAD_RATE,
    OMEGA, PERIOD, RADIUS, RIGGING_LENGTH, RIGGING_MIN, SHAPER_LENGTH, SHAPER_MODES, SHAPER_ZETA,
    STALL_TORQUE, STOP_ANGLE, TORQUE_LIMIT, TROLLEY, TURBULENCE, VISCOUS_FRICTION, WIND_AREA,
    WIND_CD, WIND_FROM, WIND_SEED, WIND_SPEED,
};
use crate::physics::task::{
    Task, TASK_ANGLE, TASK_HEIGHT, TASK_HOLD, TASK_RADIUS, TASK_SIZE, TASK_SWAY,
};
use crate::physics::{Drive, DriveKind, Move, Params, ShaperKind, Shaping, SlewMotion};

/// The key of the slewing motion's kind: `--motion`, `motion=`, `[motion] kind`,
/// and `"motion"` in `info --json`.
pub const MOTION_KEY: &str = "motion";
/// The key of the drive's kind: `--drive`, `drive=`, `[drive] kind`, `"drive"` in `info --json`.
pub const DRIVE_KEY: &str = "drive";
/// The key of the input shaper: `--shaper`, `shaper=`, `[shaper] kind`,
/// `"shaper"` in `info --json`; its value is a [`ShaperKind`]'s name.
pub const SHAPER_KEY: &str = "shaper";
/// The key of the controller: `--controller`, `controller=`, `[control]
/// kind`, `"controller"` in `info --json`; its value is a
/// [`ControllerKind`]'s name.
pub const CONTROLLER_KEY: &str = "controller";

/// Where a row sits: a sidebar section, and the TOML table of scenario files.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Section {
    /// The crane, the payload, gravity and the air: top-level keys.
    Crane,
    /// The slewing motion: keys of the `[motion]` table.
    Motion,
    /// Hoisting (the cable length moves): keys of the `[hoist]` table.
    Hoist,
    /// Trolley travel (the boom radius moves): keys of the `[trolley]` table.
    Trolley,
    /// The boom driven through its inertia (eq 8): keys of the `[drive]` table.
    Drive,
    /// The input shaper (anti-sway): keys of the `[shaper]` table.
    Shaper,
    /// The hook block as a second mass: keys of the `[hook]` table.
    Hook,
    /// The wind on the payload: keys of the `[wind]` table.
    Wind,
    /// Feedback, its controller and its sensor: keys of the `[control]` table.
    Control,
    /// The task mode's zone: keys of the `[task]` table ([`TASK_ROWS`], not
    /// parameters of the crane, so not in [`Section::ALL`]).
    Task,
}

impl Section {
    /// Every section, in the order of the sidebar and of scenario files.
    pub const ALL: [Section; 9] = [
        Section::Crane,
        Section::Hook,
        Section::Wind,
        Section::Motion,
        Section::Hoist,
        Section::Trolley,
        Section::Drive,
        Section::Shaper,
        Section::Control,
    ];

    /// The sidebar's heading.
    pub fn title(self) -> &'static str {
        match self {
            Section::Crane => "Crane",
            Section::Motion => "Slewing motion",
            Section::Hoist => "Hoist",
            Section::Trolley => "Trolley",
            Section::Drive => "Boom drive (eq 8)",
            Section::Shaper => "Anti-sway (input shaping)",
            Section::Hook => "Hook block",
            Section::Wind => "Wind",
            Section::Control => "Feedback (sensor and controller)",
            Section::Task => "Task",
        }
    }

    /// The TOML table its keys sit in (`None`: the top level).
    pub fn toml_table(self) -> Option<&'static str> {
        match self {
            Section::Crane => None,
            Section::Motion => Some(MOTION_KEY),
            Section::Hoist => Some("hoist"),
            Section::Trolley => Some("trolley"),
            Section::Drive => Some(DRIVE_KEY),
            Section::Shaper => Some(SHAPER_KEY),
            Section::Hook => Some("hook"),
            Section::Wind => Some("wind"),
            Section::Control => Some("control"),
            Section::Task => Some("task"),
        }
    }

    /// Whether the section can be switched off (its rows then apply to nothing).
    pub fn optional(self) -> bool {
        matches!(
            self,
            Section::Hoist
                | Section::Trolley
                | Section::Drive
                | Section::Shaper
                | Section::Hook
                | Section::Wind
                | Section::Control
                | Section::Task
        )
    }

    /// Whether it is on for `params` (always, for a section that is not optional).
    pub fn is_on(self, params: &Params) -> bool {
        match self {
            Section::Hoist => params.hoist.is_some(),
            Section::Trolley => params.trolley.is_some(),
            Section::Drive => params.drive.is_some(),
            Section::Shaper => params.shaper.is_on(),
            Section::Hook => params.hook_mass > 0.0 || params.rigging_length > 0.0,
            Section::Wind => params.wind.is_set(),
            Section::Control => params.control.is_on(),
            Section::Crane | Section::Motion => true,
            // The task is not the crane's: the settings hold it.
            Section::Task => false,
        }
    }

    /// Switches an optional section on (a move that holds the current value
    /// until a target is given) or off.
    pub fn switch(self, params: &mut Params, on: bool) {
        match self {
            Section::Hoist => params.hoist = on.then(|| Move::hold(params.length)),
            Section::Trolley => params.trolley = on.then(|| Move::hold(params.radius)),
            Section::Drive => {
                // A boom of the payload's own inertia at the tip, m R², by default.
                let j = (params.mass * params.radius * params.radius).max(BOOM_INERTIA.min);
                params.drive = on.then(|| Drive::new(DriveKind::Motor, j, params.omega));
            }
            Section::Shaper => {
                params.shaper = if on {
                    Shaping::new(ShaperKind::Zvd)
                } else {
                    Shaping::NONE
                }
            }
            Section::Hook => {
                // A hook block of a tenth of the load on a quarter of the
                // cable's length of rigging, by default.
                let (mass, rigging) = if on {
                    (
                        (0.1 * params.mass).max(1e-3),
                        (0.25 * params.length).max(RIGGING_MIN),
                    )
                } else {
                    (0.0, 0.0)
                };
                params.hook_mass = mass;
                params.rigging_length = rigging;
            }
            Section::Wind => {
                // A fresh breeze (10 m/s) on a square metre, by default.
                params.wind = if on {
                    Wind {
                        speed: 10.0,
                        area: 1.0,
                        ..Wind::default()
                    }
                } else {
                    Wind::default()
                }
            }
            Section::Control => {
                // The LQR with the ideal sensor at 20 Hz, by default; it
                // acts on the trolley too, which gets limits if it has none.
                if on && params.trolley.is_none() {
                    params.trolley = Some(Move::hold(params.radius));
                }
                params.control = if on {
                    Control {
                        kind: ControllerKind::Lqr,
                        ..Control::default()
                    }
                } else {
                    Control::default()
                }
            }
            Section::Crane | Section::Motion | Section::Task => {}
        }
    }
}

/// One number a user can set on a `T` (the crane's [`Params`], or the
/// task's [`Task`]), as every front end sees it.
#[derive(Debug, Clone, Copy)]
pub struct Row<T: 'static> {
    /// The key in `info --json` (snake_case); it also identifies the row.
    pub key: &'static str,
    /// The key in scenario files, inside its section's table.
    pub toml: &'static str,
    /// The command-line flag, without the leading `--`.
    pub flag: &'static str,
    /// The key in a link's query.
    pub url: &'static str,
    /// The sidebar's label, with the paper's symbol.
    pub label: &'static str,
    /// The flag's value name in `--help` (the unit).
    pub value_name: &'static str,
    /// What it is, in a few words, for `--help` and tooltips.
    pub help: &'static str,
    /// The allowed range, in the row's unit (a stop angle in degrees).
    pub limits: Limits,
    pub section: Section,
    /// Rows that set the same parameter another way (ω and T): giving this
    /// one over a base clears them, giving both at once is refused.
    pub excludes: &'static [&'static str],
    /// A detail of a start–stop motion (it implies one).
    pub start_stop: bool,
    /// A detail of the boom's drive (it needs `--drive`).
    pub drive_detail: bool,
    /// Links, scenario files and `info --json` leave the row out at this
    /// value (drag 0: the paper's still air), so that what the paper needs
    /// stays short.
    pub omitted_at: Option<f64>,
    /// The value in the row's unit, where it applies to `params`.
    pub get: fn(&T) -> Option<f64>,
    /// Where the value [`ParamRow::get`] gives is derived from the others
    /// (a speed loop's default gains), not given: writers leave it out, so
    /// that it stays derived after a round trip.
    pub derived: Option<fn(&T) -> bool>,
    /// Sets the value (in the row's unit); does nothing where it does not
    /// apply (a stop angle on a uniform slew).
    pub set: fn(&mut T, f64),
}

/// A row of the crane's parameters.
pub type ParamRow = Row<Params>;
/// A row of the task's numbers.
pub type TaskRow = Row<Task>;

/// Rows are the same row when their keys are.
impl<T> PartialEq for Row<T> {
    fn eq(&self, other: &Self) -> bool {
        self.key == other.key
    }
}

impl<T> Row<T> {
    /// The value the writers (links, files) give for `params`: what
    /// [`ParamRow::shown`] gives, but nothing where it is derived.
    pub fn written(&self, params: &T) -> Option<f64> {
        if self.derived.is_some_and(|derived| derived(params)) {
            return None;
        }
        self.shown(params)
    }

    /// The value `info` reports for `params`: [`ParamRow::get`] (derived
    /// ones included) but for the value the row is left out at.
    pub fn shown(&self, params: &T) -> Option<f64> {
        (self.get)(params).filter(|v| Some(*v) != self.omitted_at)
    }

    /// One line for `--help` and tooltips: what it is, its unit and range.
    pub fn help_line(&self) -> String {
        use crate::format::sig;
        let unit = if self.limits.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", self.limits.unit)
        };
        format!(
            "{}: {} ({} to {}{unit})",
            self.label,
            self.help,
            sig(self.limits.min, 6),
            sig(self.limits.max, 6)
        )
    }
}

/// The stop angle as typed: degrees, exactly the range of [`STOP_ANGLE`]
/// (rad) converted, so that every valid angle reads back valid.
pub const STOP_ANGLE_DEG: Limits = Limits {
    name: STOP_ANGLE.name,
    symbol: STOP_ANGLE.symbol,
    unit: "°",
    min: STOP_ANGLE.min.to_degrees(),
    max: STOP_ANGLE.max.to_degrees(),
};

/// One row of a move (`$field`: `hoist` or `trolley`, holding `$holds`
/// until given a target): its `$part` (target, start, speed, accel).
macro_rules! move_row {
    ($section:expr, $field:ident, $holds:ident, $limits:expr, $part:ident,
     $key:literal, $toml:literal, $flag:literal, $label:literal, $unit:literal, $help:literal) => {
        ParamRow {
            key: $key,
            toml: $toml,
            flag: $flag,
            url: $flag,
            label: $label,
            value_name: $unit,
            help: $help,
            limits: $limits.$part,
            section: $section,
            excludes: &[],
            start_stop: false,
            drive_detail: false,
            omitted_at: None,
            derived: None,
            get: |p| p.$field.map(|m| m.$part),
            set: |p, v| p.$field.get_or_insert(Move::hold(p.$holds)).$part = v,
        }
    };
}

/// One row of the boom's drive: the number `$field` of [`Drive`].
macro_rules! drive_row {
    ($field:ident, $key:literal, $toml:literal, $flag:literal, $label:literal, $unit:literal,
     $limits:expr, $help:literal) => {
        ParamRow {
            key: $key,
            toml: $toml,
            flag: $flag,
            url: $flag,
            label: $label,
            value_name: $unit,
            help: $help,
            limits: $limits,
            section: Section::Drive,
            excludes: &[],
            start_stop: false,
            drive_detail: true,
            omitted_at: None,
            derived: None,
            get: |p| p.drive.map(|d| d.$field),
            set: |p, v| {
                if let Some(d) = &mut p.drive {
                    d.$field = v;
                }
            },
        }
    };
}

/// One number of the hook block or the wind: `$get`/`$set` on [`Params`],
/// left out of links and files at `$omit` (none, still air).
macro_rules! load_row {
    ($section:expr, $key:literal, $toml:literal, $flag:literal, $label:literal, $unit:literal,
     $limits:expr, $omit:expr, $help:literal, |$p:ident| $get:expr, |$q:ident, $v:ident| $set:expr) => {
        ParamRow {
            key: $key,
            toml: $toml,
            flag: $flag,
            url: $flag,
            label: $label,
            value_name: $unit,
            help: $help,
            limits: $limits,
            section: $section,
            excludes: &[],
            start_stop: false,
            drive_detail: false,
            omitted_at: Some($omit),
            derived: None,
            get: |$p| $section.is_on($p).then(|| $get),
            set: |$q, $v| $set,
        }
    };
}

/// One number of the feedback: `$get`/`$set` on [`Params`]' control,
/// left out of links and files at `$omit`.
macro_rules! control_row {
    ($key:literal, $toml:literal, $flag:literal, $label:literal, $unit:literal,
     $limits:expr, $omit:expr, $help:literal, |$p:ident| $get:expr, |$q:ident, $v:ident| $set:expr) => {
        load_row!(
            Section::Control,
            $key,
            $toml,
            $flag,
            $label,
            $unit,
            $limits,
            $omit,
            $help,
            |$p| $get,
            |$q, $v| $set
        )
    };
}

/// A PD gain: the given one or the one derived from the sway frequency.
macro_rules! gain_row {
    ($key:literal, $toml:literal, $flag:literal, $label:literal, $unit:literal, $limits:expr,
     $help:literal, $field:ident, $index:tt) => {
        ParamRow {
            key: $key,
            toml: $toml,
            flag: $flag,
            url: $flag,
            label: $label,
            value_name: $unit,
            help: $help,
            limits: $limits,
            section: Section::Control,
            excludes: &[],
            start_stop: false,
            drive_detail: false,
            omitted_at: None,
            derived: Some(|p| p.control.$field.is_none()),
            get: |p| {
                (p.control.kind == ControllerKind::Pd)
                    .then(|| p.control.pd_gains((p.gravity / p.length).sqrt()).$index)
            },
            set: |p, v| p.control.$field = Some(v),
        }
    };
}

/// Every parameter, in the order of the sidebar, `--help`, links and files.
pub const ROWS: &[ParamRow] = &[
    ParamRow {
        key: "radius",
        toml: "radius",
        flag: "radius",
        url: "radius",
        label: "Boom radius R",
        value_name: "M",
        help: "horizontal distance from the slewing axis to the boom tip",
        limits: RADIUS,
        section: Section::Crane,
        excludes: &[],
        start_stop: false,
        drive_detail: false,
        omitted_at: None,
        derived: None,
        get: |p| Some(p.radius),
        set: |p, v| p.radius = v,
    },
    ParamRow {
        key: "length",
        toml: "length",
        flag: "length",
        url: "length",
        label: "Cable length l",
        value_name: "M",
        help: "from the boom tip to the payload",
        limits: LENGTH,
        section: Section::Crane,
        excludes: &[],
        start_stop: false,
        drive_detail: false,
        omitted_at: None,
        derived: None,
        get: |p| Some(p.length),
        set: |p, v| p.length = v,
    },
    ParamRow {
        key: "omega",
        toml: "omega",
        flag: "omega",
        url: "omega",
        label: "Slewing rate ω",
        value_name: "RAD/S",
        help: "the boom's rate (a start–stop motion's cruise rate)",
        limits: OMEGA,
        section: Section::Crane,
        excludes: &["period"],
        start_stop: false,
        drive_detail: false,
        omitted_at: None,
        derived: None,
        get: |p| Some(p.omega),
        set: |p, v| p.omega = v,
    },
    ParamRow {
        key: "period",
        toml: "period",
        flag: "period",
        url: "period",
        label: "Slewing period T",
        value_name: "S",
        help: "the time of one turn, T = 2π/ω",
        limits: PERIOD,
        section: Section::Crane,
        excludes: &["omega"],
        start_stop: false,
        drive_detail: false,
        omitted_at: None,
        derived: None,
        get: |p| Some(p.period()),
        set: |p, v| p.omega = std::f64::consts::TAU / v,
    },
    ParamRow {
        key: "gravity",
        toml: "gravity",
        flag: "gravity",
        url: "gravity",
        label: "Gravity g",
        value_name: "M/S²",
        help: "gravitational acceleration",
        limits: GRAVITY,
        section: Section::Crane,
        excludes: &[],
        start_stop: false,
        drive_detail: false,
        omitted_at: None,
        derived: None,
        get: |p| Some(p.gravity),
        set: |p, v| p.gravity = v,
    },
    ParamRow {
        key: "mass",
        toml: "mass",
        flag: "mass",
        url: "mass",
        label: "Payload mass m",
        value_name: "KG",
        help: "only scales the tension N in newtons",
        limits: MASS,
        section: Section::Crane,
        excludes: &[],
        start_stop: false,
        drive_detail: false,
        omitted_at: None,
        derived: None,
        get: |p| Some(p.mass),
        set: |p, v| p.mass = v,
    },
    ParamRow {
        key: "drag",
        toml: "drag",
        flag: "drag",
        url: "drag",
        label: "Air drag c",
        value_name: "1/S",
        help: "linear drag on the payload, the force −m c v in still air",
        limits: DRAG,
        section: Section::Crane,
        excludes: &[],
        start_stop: false,
        drive_detail: false,
        omitted_at: Some(0.0),
        derived: None,
        get: |p| Some(p.drag),
        set: |p, v| p.drag = v,
    },
    ParamRow {
        key: "stop_angle_deg",
        toml: "stop_angle_deg",
        flag: "stop-angle",
        url: "stop",
        label: "Stop angle",
        value_name: "DEG",
        help: "where a start–stop slew brings the boom to rest (implies start-stop)",
        limits: STOP_ANGLE_DEG,
        section: Section::Motion,
        excludes: &[],
        start_stop: true,
        drive_detail: false,
        omitted_at: None,
        derived: None,
        get: |p| match p.motion {
            SlewMotion::StartStop { stop_angle, .. } => Some(stop_angle.to_degrees()),
            SlewMotion::Uniform => None,
        },
        set: |p, v| {
            if let SlewMotion::StartStop { stop_angle, .. } = &mut p.motion {
                *stop_angle = v.to_radians().clamp(STOP_ANGLE.min, STOP_ANGLE.max);
            }
        },
    },
    ParamRow {
        key: "accel",
        toml: "accel",
        flag: "accel",
        url: "accel",
        label: "Acceleration ε",
        value_name: "RAD/S²",
        help: "a start–stop slew's bounded acceleration and braking (implies start-stop)",
        limits: MAX_ACCEL,
        section: Section::Motion,
        excludes: &[],
        start_stop: true,
        drive_detail: false,
        omitted_at: None,
        derived: None,
        get: |p| match p.motion {
            SlewMotion::StartStop { max_accel, .. } => Some(max_accel),
            SlewMotion::Uniform => None,
        },
        set: |p, v| {
            if let SlewMotion::StartStop { max_accel, .. } = &mut p.motion {
                *max_accel = v;
            }
        },
    },
    move_row!(
        Section::Hoist,
        hoist,
        length,
        HOIST,
        target,
        "hoist_to",
        "to",
        "hoist-to",
        "Target length",
        "M",
        "the cable length the hoist brings the payload to"
    ),
    move_row!(
        Section::Hoist,
        hoist,
        length,
        HOIST,
        start,
        "hoist_start",
        "start",
        "hoist-start",
        "Start at",
        "S",
        "when hoisting starts"
    ),
    move_row!(
        Section::Hoist,
        hoist,
        length,
        HOIST,
        speed,
        "hoist_speed",
        "speed",
        "hoist-speed",
        "Hoist speed",
        "M/S",
        "the hoist's largest rate"
    ),
    move_row!(
        Section::Hoist,
        hoist,
        length,
        HOIST,
        accel,
        "hoist_accel",
        "accel",
        "hoist-accel",
        "Hoist accel.",
        "M/S²",
        "the hoist's acceleration and braking"
    ),
    move_row!(
        Section::Trolley,
        trolley,
        radius,
        TROLLEY,
        target,
        "trolley_to",
        "to",
        "trolley-to",
        "Target radius",
        "M",
        "the boom radius the trolley travels to"
    ),
    move_row!(
        Section::Trolley,
        trolley,
        radius,
        TROLLEY,
        start,
        "trolley_start",
        "start",
        "trolley-start",
        "Start at",
        "S",
        "when the trolley starts"
    ),
    move_row!(
        Section::Trolley,
        trolley,
        radius,
        TROLLEY,
        speed,
        "trolley_speed",
        "speed",
        "trolley-speed",
        "Trolley speed",
        "M/S",
        "the trolley's largest rate"
    ),
    move_row!(
        Section::Trolley,
        trolley,
        radius,
        TROLLEY,
        accel,
        "trolley_accel",
        "accel",
        "trolley-accel",
        "Trolley accel.",
        "M/S²",
        "the trolley's acceleration and braking"
    ),
    drive_row!(
        inertia,
        "boom_inertia",
        "inertia",
        "boom-inertia",
        "Boom inertia J",
        "KG·M²",
        BOOM_INERTIA,
        "the boom's moment of inertia about the slewing axis, payload excluded"
    ),
    drive_row!(
        stall_torque,
        "stall_torque",
        "stall_torque",
        "stall-torque",
        "Stall torque",
        "N·M",
        STALL_TORQUE,
        "the motor's torque at rest"
    ),
    drive_row!(
        no_load_rate,
        "no_load_rate",
        "no_load_rate",
        "no-load-rate",
        "No-load rate ω0",
        "RAD/S",
        NO_LOAD_RATE,
        "the motor's rate without load"
    ),
    drive_row!(
        friction,
        "friction",
        "friction",
        "friction",
        "Friction b",
        "N·M·S",
        VISCOUS_FRICTION,
        "viscous friction, M = b φ̇"
    ),
    drive_row!(
        coulomb,
        "coulomb_friction",
        "coulomb",
        "coulomb-friction",
        "Coulomb friction",
        "N·M",
        COULOMB_FRICTION,
        "dry friction, M_c tanh(φ̇ / 0.01 rad/s)"
    ),
    drive_row!(
        torque_limit,
        "torque_limit",
        "torque_limit",
        "torque-limit",
        "Torque limit",
        "N·M",
        TORQUE_LIMIT,
        "the speed drive's largest torque"
    ),
    ParamRow {
        key: "gain_p",
        toml: "gain_p",
        flag: "gain-p",
        url: "gain-p",
        label: "Gain kp",
        value_name: "N·M·S",
        help: "the speed loop's proportional gain (default 2ζω_c(J + mR²), ω_c = 2 rad/s, ζ = 1)",
        limits: GAIN_P,
        section: Section::Drive,
        excludes: &[],
        start_stop: false,
        drive_detail: true,
        omitted_at: None,
        derived: Some(|p| p.drive.is_none_or(|d| d.gain_p.is_none())),
        get: |p| p.drive.map(|d| d.gains(p.mass, p.radius).0),
        set: |p, v| {
            if let Some(d) = &mut p.drive {
                d.gain_p = Some(v);
            }
        },
    },
    ParamRow {
        key: "gain_i",
        toml: "gain_i",
        flag: "gain-i",
        url: "gain-i",
        label: "Gain ki",
        value_name: "N·M",
        help: "the speed loop's integral gain (default ω_c²(J + mR²))",
        limits: GAIN_I,
        section: Section::Drive,
        excludes: &[],
        start_stop: false,
        drive_detail: true,
        omitted_at: None,
        derived: Some(|p| p.drive.is_none_or(|d| d.gain_i.is_none())),
        get: |p| p.drive.map(|d| d.gains(p.mass, p.radius).1),
        set: |p, v| {
            if let Some(d) = &mut p.drive {
                d.gain_i = Some(v);
            }
        },
    },
    ParamRow {
        key: "shaper_length",
        toml: "length",
        flag: "shaper-length",
        url: "shaper_length",
        label: "Design length l_d",
        value_name: "M",
        help:
            "the cable length the shaper is designed for, ω_n = √(g/l_d) (default: the actual one)",
        limits: SHAPER_LENGTH,
        section: Section::Shaper,
        excludes: &[],
        start_stop: false,
        drive_detail: false,
        omitted_at: None,
        derived: None,
        get: |p| p.shaper.design_length.filter(|_| p.shaper.is_on()),
        set: |p, v| {
            if p.shaper.is_on() {
                p.shaper.design_length = Some(v);
            }
        },
    },
    ParamRow {
        key: "shaper_zeta",
        toml: "zeta",
        flag: "shaper-zeta",
        url: "shaper_zeta",
        label: "Design damping ζ",
        value_name: "Z",
        help: "the damping ratio the shaper is designed for (below 1)",
        limits: SHAPER_ZETA,
        section: Section::Shaper,
        excludes: &[],
        start_stop: false,
        drive_detail: false,
        omitted_at: Some(0.0),
        derived: None,
        get: |p| p.shaper.is_on().then_some(p.shaper.zeta),
        set: |p, v| {
            if p.shaper.is_on() {
                p.shaper.zeta = v;
            }
        },
    },
    ParamRow {
        key: "shaper_modes",
        toml: "modes",
        flag: "shaper-modes",
        url: "shaper_modes",
        label: "Modes cancelled",
        value_name: "1|2",
        help: "1: the first sway mode; 2: with a hook block, both modes of the double pendulum",
        limits: SHAPER_MODES,
        section: Section::Shaper,
        excludes: &[],
        start_stop: false,
        drive_detail: false,
        omitted_at: Some(1.0),
        derived: None,
        get: |p| p.shaper.is_on().then_some(f64::from(p.shaper.modes)),
        set: |p, v| {
            if p.shaper.is_on() {
                // Not a whole number: no mode count, which validation refuses.
                p.shaper.modes = if v == 1.0 || v == 2.0 { v as u8 } else { 0 };
            }
        },
    },
    load_row!(
        Section::Hook,
        "hook_mass",
        "mass",
        "hook-mass",
        "Hook mass m_h",
        "KG",
        HOOK_MASS,
        0.0,
        "the hook block's mass, a second pendulum mass (0: none)",
        |p| p.hook_mass,
        |p, v| p.hook_mass = v
    ),
    load_row!(
        Section::Hook,
        "rigging_length",
        "rigging_length",
        "rigging-length",
        "Rigging length l_r",
        "M",
        RIGGING_LENGTH,
        0.0,
        "the slings from the hook to the payload's mass point (with a hook block)",
        |p| p.rigging_length,
        |p, v| p.rigging_length = v
    ),
    load_row!(
        Section::Wind,
        "wind_speed",
        "speed",
        "wind-speed",
        "Mean wind V0",
        "M/S",
        WIND_SPEED,
        0.0,
        "the mean wind at the payload",
        |p| p.wind.speed,
        |p, v| p.wind.speed = v
    ),
    load_row!(
        Section::Wind,
        "wind_from",
        "from",
        "wind-from",
        "Wind from θ",
        "DEG",
        WIND_FROM,
        0.0,
        "the direction the wind blows from, counterclockwise from +x2",
        |p| p.wind.from_deg,
        |p, v| p.wind.from_deg = v
    ),
    load_row!(
        Section::Wind,
        "wind_area",
        "area",
        "wind-area",
        "Wind area A",
        "M²",
        WIND_AREA,
        0.0,
        "the payload's area facing the wind",
        |p| p.wind.area,
        |p, v| p.wind.area = v
    ),
    load_row!(
        Section::Wind,
        "wind_cd",
        "cd",
        "wind-cd",
        "Force coefficient c_w",
        "C",
        WIND_CD,
        DEFAULT_WIND_CD,
        "the payload's force coefficient (about 1.2–2 for a box; default 1.2)",
        |p| p.wind.cd,
        |p, v| p.wind.cd = v
    ),
    load_row!(
        Section::Wind,
        "gust_speed",
        "gust_speed",
        "gust-speed",
        "Gust peak G",
        "M/S",
        GUST_SPEED,
        0.0,
        "a discrete ½G(1 − cos) gust's peak over the mean wind",
        |p| p.wind.gust_speed,
        |p, v| p.wind.gust_speed = v
    ),
    load_row!(
        Section::Wind,
        "gust_start",
        "gust_start",
        "gust-start",
        "Gust start t_g",
        "S",
        GUST_START,
        0.0,
        "when the gust starts",
        |p| p.wind.gust_start,
        |p, v| p.wind.gust_start = v
    ),
    load_row!(
        Section::Wind,
        "gust_duration",
        "gust_duration",
        "gust-duration",
        "Gust duration T_g",
        "S",
        GUST_DURATION,
        0.0,
        "how long the gust lasts",
        |p| p.wind.gust_duration,
        |p, v| p.wind.gust_duration = v
    ),
    load_row!(
        Section::Wind,
        "turbulence",
        "turbulence",
        "turbulence",
        "Turbulence I",
        "I",
        TURBULENCE,
        0.0,
        "the turbulence intensity σ/V0 (Kaimal spectrum, L = 340.2 m)",
        |p| p.wind.turbulence,
        |p, v| p.wind.turbulence = v
    ),
    load_row!(
        Section::Wind,
        "wind_seed",
        "seed",
        "wind-seed",
        "Turbulence seed N",
        "N",
        WIND_SEED,
        0.0,
        "the turbulence's seed (the same seed, the same wind everywhere)",
        |p| p.wind.seed,
        |p, v| p.wind.seed = v
    ),
    control_row!(
        "control_period",
        "period",
        "control-period",
        "Control period T_c",
        "S",
        CONTROL_PERIOD,
        DEFAULT_CONTROL_PERIOD,
        "the controller acts at t = k·T_c (default 0.05 s, 20 Hz)",
        |p| p.control.period,
        |p, v| p.control.period = v
    ),
    gain_row!(
        "gain_sway_p",
        "gain_sway_p",
        "gain-sway-p",
        "Sway gain g_p",
        "1/S",
        GAIN_SWAY_P,
        "PD: the tip's correction speed per metre of sway (default 2·0.5·√(g/l): sway damping ratio 0.5)",
        gain_p,
        0
    ),
    gain_row!(
        "gain_sway_d",
        "gain_sway_d",
        "gain-sway-d",
        "Sway-rate gain g_d",
        "G",
        GAIN_SWAY_D,
        "PD: the tip's correction speed per unit sway speed (default 0)",
        gain_d,
        1
    ),
    control_row!(
        "sensor_rate",
        "sensor_rate",
        "sensor-rate",
        "Sensor rate f_s",
        "HZ",
        SENSOR_RATE,
        0.0,
        "the sway sensor's samples per second (0: the ideal sensor, read at each control instant)",
        |p| p.control.sensor.rate,
        |p, v| p.control.sensor.rate = v
    ),
    control_row!(
        "sensor_latency",
        "sensor_latency",
        "sensor-latency",
        "Sensor latency τ",
        "S",
        SENSOR_LATENCY,
        0.0,
        "the delay from a sample to the controller",
        |p| p.control.sensor.latency,
        |p, v| p.control.sensor.latency = v
    ),
    control_row!(
        "sensor_noise",
        "sensor_noise",
        "sensor-noise",
        "Sensor noise σ",
        "M",
        SENSOR_NOISE,
        0.0,
        "the seeded white noise on each sway reading (standard deviation)",
        |p| p.control.sensor.noise,
        |p, v| p.control.sensor.noise = v
    ),
    control_row!(
        "sensor_resolution",
        "sensor_resolution",
        "sensor-resolution",
        "Sensor resolution q",
        "M",
        SENSOR_RESOLUTION,
        0.0,
        "the step a reading is rounded to (0: none)",
        |p| p.control.sensor.resolution,
        |p, v| p.control.sensor.resolution = v
    ),
    control_row!(
        "sensor_seed",
        "sensor_seed",
        "sensor-seed",
        "Sensor noise seed N",
        "N",
        SENSOR_SEED,
        0.0,
        "the sensor noise's seed (the same seed, the same readings everywhere)",
        |p| p.control.sensor.seed,
        |p, v| p.control.sensor.seed = v
    ),
];

/// One number of the task (`$field` of [`Task`], in `$limits`' unit).
macro_rules! task_row {
    ($key:literal, $toml:literal, $flag:literal, $label:literal, $value_name:literal,
     $limits:expr, $help:literal,
     |$t:ident| $get:expr, |$u:ident, $v:ident| $set:expr) => {
        TaskRow {
            key: $key,
            toml: $toml,
            flag: $flag,
            url: $flag,
            label: $label,
            value_name: $value_name,
            help: $help,
            limits: $limits,
            section: Section::Task,
            excludes: &[],
            start_stop: false,
            drive_detail: false,
            omitted_at: None,
            derived: None,
            get: |$t| Some($get),
            set: |$u, $v| $set,
        }
    };
}

/// Every number of the task mode's zone, in the order of files, links and
/// the sidebar: keys `task-…` on the command line and in links (a crane
/// whose scenario has no task gets [`Task::for_crane`]'s zone under
/// them), `[task]` in files.
pub const TASK_ROWS: &[TaskRow] = &[
    task_row!(
        "task_angle",
        "angle_deg",
        "task-angle",
        "zone angle φ",
        "DEG",
        TASK_ANGLE,
        "the zone's slew angle, counterclockwise from x2",
        |t| t.angle.to_degrees(),
        |t, v| t.angle = v.to_radians()
    ),
    task_row!(
        "task_radius",
        "radius",
        "task-radius",
        "zone radius from the axis",
        "M",
        TASK_RADIUS,
        "the zone centre's distance from the slewing axis",
        |t| t.radius,
        |t, v| t.radius = v
    ),
    task_row!(
        "task_height",
        "height",
        "task-height",
        "zone height z2",
        "M",
        TASK_HEIGHT,
        "the zone centre's height z2 (0 at the boom tip, −l hanging at rest)",
        |t| t.height,
        |t, v| t.height = v
    ),
    task_row!(
        "task_size",
        "size",
        "task-size",
        "zone size (radius, half-height)",
        "M",
        TASK_SIZE,
        "the zone's horizontal radius and vertical half-height",
        |t| t.size,
        |t, v| t.size = v
    ),
    task_row!(
        "task_sway",
        "sway",
        "task-sway",
        "sway threshold",
        "M",
        TASK_SWAY,
        "the sway the payload must stay under in the zone",
        |t| t.sway,
        |t, v| t.sway = v
    ),
    task_row!(
        "task_hold",
        "hold",
        "task-hold",
        "hold for",
        "S",
        TASK_HOLD,
        "how long the payload must stay inside and still",
        |t| t.hold,
        |t, v| t.hold = v
    ),
];

/// The task's row with this key.
pub fn task_row(key: &str) -> Option<&'static TaskRow> {
    TASK_ROWS.iter().find(|r| r.key == key)
}

/// The row with this key.
pub fn row(key: &str) -> Option<&'static ParamRow> {
    ROWS.iter().find(|r| r.key == key)
}

/// The rows of `section`, in order.
pub fn section(section: Section) -> impl Iterator<Item = &'static ParamRow> {
    ROWS.iter().filter(move |r| r.section == section)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique() {
        for names in [
            ROWS.iter().map(|r| r.key).collect::<Vec<_>>(),
            ROWS.iter().map(|r| r.flag).collect(),
            ROWS.iter().map(|r| r.url).collect(),
        ] {
            let mut sorted = names.clone();
            sorted.sort_unstable();
            sorted.dedup();
            assert_eq!(sorted.len(), names.len(), "{names:?}");
            assert!(!names.contains(&MOTION_KEY));
        }
        for r in ROWS {
            for other in r.excludes {
                assert!(row(other).is_some_and(|o| o.excludes.contains(&r.key)));
            }
        }
    }

    /// Each row reads back what it sets, over its whole range.
    #[test]
    fn get_reads_back_set() {
        let base = Params {
            motion: SlewMotion::STOP_AT_180,
            drive: Some(Drive::new(DriveKind::Speed, 1.0, 0.2)),
            shaper: Shaping::new(ShaperKind::Zvd),
            hook_mass: 2.0,
            rigging_length: 0.5,
            wind: Wind {
                speed: 5.0,
                area: 1.0,
                ..Wind::default()
            },
            control: Control {
                kind: ControllerKind::Pd,
                ..Control::default()
            },
            ..Params::paper()
        };
        for r in ROWS {
            for v in [
                r.limits.min,
                r.limits.max,
                0.5 * (r.limits.min + r.limits.max),
            ] {
                // A mode count is a whole number: 1 or 2.
                if r.key == "shaper_modes" && v.fract() != 0.0 {
                    continue;
                }
                let mut p = base;
                (r.set)(&mut p, v);
                let back = (r.get)(&p).unwrap();
                assert!(
                    (back - v).abs() <= 1e-9 * v.abs(),
                    "{}: {v} → {back}",
                    r.key
                );
            }
        }
        let uniform = Params::paper();
        for r in ROWS.iter().filter(|r| r.start_stop) {
            assert_eq!((r.get)(&uniform), None, "{}", r.key);
        }
    }
}
