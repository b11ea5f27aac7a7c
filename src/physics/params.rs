//! Parameters of the crane and of its slewing motion, and their validation.
//!
//! Everything is SI: metres, seconds, radians, kilograms. The allowed ranges
//! below are the ones every entry point (command line, scenario files, the
//! sidebar) checks against, so that a user is told, in one sentence, which
//! parameter is wrong, what value it had and what it may be.

use super::shaper::{self, Impulses, Shaping};
use crate::format;
use serde::{Deserialize, Serialize};
use std::fmt;

/// The allowed range and the human-readable name of one scalar parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Name as a user reads it, e.g. "cable length".
    pub name: &'static str,
    /// The paper's symbol, e.g. "l".
    pub symbol: &'static str,
    /// SI unit, e.g. "m".
    pub unit: &'static str,
    /// Smallest allowed value (inclusive).
    pub min: f64,
    /// Largest allowed value (inclusive).
    pub max: f64,
}

impl Limits {
    /// Checks `value` against the range; the error names the parameter.
    pub fn check(&self, value: f64) -> Result<f64, ParamError> {
        if value.is_finite() && value >= self.min && value <= self.max {
            Ok(value)
        } else {
            Err(ParamError::OutOfRange {
                limits: *self,
                value,
            })
        }
    }
}

/// Boom radius R: horizontal distance from the slewing axis O2 to the boom tip B, m.
pub const RADIUS: Limits = Limits {
    name: "boom radius",
    symbol: "R",
    unit: "m",
    min: 0.01,
    max: 100.0,
};
/// Cable length l from the boom tip B to the payload M, m.
pub const LENGTH: Limits = Limits {
    name: "cable length",
    symbol: "l",
    unit: "m",
    min: 0.01,
    max: 100.0,
};
/// Slewing rate ω of the boom (the cruise rate of a start–stop motion), rad/s.
pub const OMEGA: Limits = Limits {
    name: "slewing rate",
    symbol: "ω",
    unit: "rad/s",
    min: 1e-4,
    max: 10.0,
};
/// Slewing period T = 2π/ω, s (the same range as [`OMEGA`], seen as a period).
pub const PERIOD: Limits = Limits {
    name: "slewing period",
    symbol: "T",
    unit: "s",
    min: std::f64::consts::TAU / OMEGA.max,
    max: std::f64::consts::TAU / OMEGA.min,
};
/// Gravitational acceleration g, m/s².
pub const GRAVITY: Limits = Limits {
    name: "gravity",
    symbol: "g",
    unit: "m/s²",
    min: 0.1,
    max: 100.0,
};
/// Payload mass m, kg (only scales the tension N in newtons).
pub const MASS: Limits = Limits {
    name: "payload mass",
    symbol: "m",
    unit: "kg",
    min: 1e-3,
    max: 1e6,
};
/// Target slew angle of a start–stop motion, rad (up to ten turns).
pub const STOP_ANGLE: Limits = Limits {
    name: "stop angle",
    symbol: "φ_stop",
    unit: "rad",
    min: 1e-3,
    max: 20.0 * std::f64::consts::PI,
};
/// Bound on the boom's angular acceleration in a start–stop motion, rad/s².
pub const MAX_ACCEL: Limits = Limits {
    name: "slewing acceleration",
    symbol: "ε",
    unit: "rad/s²",
    min: 1e-3,
    max: 100.0,
};

/// How the boom slews: the prescribed angle φ_e(t). Data, so that further
/// motions (input shaping, a torque-driven boom) slot in as new variants.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum SlewMotion {
    /// The paper's motion: φ_e = ωt from t = 0, the boom already turning at ω.
    #[default]
    Uniform,
    /// Start from rest, accelerate at `max_accel` up to ω, cruise, brake at
    /// `max_accel` and come to rest exactly at `stop_angle`, then stay.
    StartStop {
        /// Angle at which the boom stops, rad.
        stop_angle: f64,
        /// Bounded angular acceleration (and deceleration), rad/s².
        max_accel: f64,
    },
}

impl SlewMotion {
    /// The paper's experiment: stop at 180° (Section 7, Fig. 5).
    pub const STOP_AT_180: SlewMotion = SlewMotion::StartStop {
        stop_angle: std::f64::consts::PI,
        max_accel: 0.1,
    };

    /// Which kind of motion this is.
    pub fn kind(&self) -> MotionKind {
        match self {
            SlewMotion::Uniform => MotionKind::Uniform,
            SlewMotion::StartStop { .. } => MotionKind::StartStop,
        }
    }
}

/// The kinds of slewing motion, as a user chooses them (the command line's
/// `--motion`, a scenario's `[motion] kind`, a link's `motion=`, the sidebar).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize, clap::ValueEnum,
)]
#[serde(rename_all = "kebab-case")]
pub enum MotionKind {
    /// φ_e = ωt from t = 0, the boom already turning (the paper's).
    #[default]
    Uniform,
    /// Accelerate from rest, cruise at ω, brake to rest at the stop angle.
    StartStop,
}

impl MotionKind {
    /// Both kinds, in the order of the sidebar.
    pub const ALL: [MotionKind; 2] = [MotionKind::Uniform, MotionKind::StartStop];

    /// Short name, as on the command line and in scenario files.
    pub fn name(self) -> &'static str {
        match self {
            MotionKind::Uniform => "uniform",
            MotionKind::StartStop => "start-stop",
        }
    }

    /// The kind from its name.
    pub fn from_name(name: &str) -> Option<MotionKind> {
        MotionKind::ALL.into_iter().find(|k| k.name() == name)
    }

    /// The motion of this kind with its default details (a start–stop
    /// motion: the paper's experiment, 180° at 0.1 rad/s²).
    pub fn default_motion(self) -> SlewMotion {
        match self {
            MotionKind::Uniform => SlewMotion::Uniform,
            MotionKind::StartStop => SlewMotion::STOP_AT_180,
        }
    }
}

/// A trapezoidal move of the cable length (hoisting) or the boom radius
/// (trolley travel), PHYSICS.md's "Moves": from `start` to `target` at
/// most `speed`, accelerating and braking at `accel`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Move {
    /// The value it ends at (m).
    pub target: f64,
    /// When it starts, s.
    pub start: f64,
    /// Its largest rate, m/s.
    pub speed: f64,
    /// Its acceleration and braking, m/s².
    pub accel: f64,
}

impl Move {
    /// A move that keeps `value` (nothing moves until a target is given).
    pub fn hold(value: f64) -> Self {
        Move {
            target: value,
            start: 0.0,
            speed: 0.2,
            accel: 0.2,
        }
    }
}

/// The limits of a hoist's or a trolley's move: its target (the range of the
/// quantity it moves), start (s), speed (m/s) and acceleration (m/s²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MoveLimits {
    pub target: Limits,
    pub start: Limits,
    pub speed: Limits,
    pub accel: Limits,
}

impl MoveLimits {
    /// Checks every number of `m`.
    pub fn check(&self, m: &Move) -> Result<(), ParamError> {
        self.target.check(m.target)?;
        self.start.check(m.start)?;
        self.speed.check(m.speed)?;
        self.accel.check(m.accel)?;
        Ok(())
    }
}

const fn move_limits(what: [&'static str; 4], target: Limits) -> MoveLimits {
    MoveLimits {
        target: Limits {
            name: what[0],
            ..target
        },
        start: Limits {
            name: what[1],
            symbol: "t_0",
            unit: "s",
            min: 0.0,
            max: 1e5,
        },
        speed: Limits {
            name: what[2],
            symbol: "v",
            unit: "m/s",
            min: 1e-4,
            max: 10.0,
        },
        accel: Limits {
            name: what[3],
            symbol: "a",
            unit: "m/s²",
            min: 1e-4,
            max: 20.0,
        },
    }
}

/// Hoisting: the target cable length and the move's start, speed and acceleration.
pub const HOIST: MoveLimits = move_limits(
    [
        "hoist target length",
        "hoist start",
        "hoist speed",
        "hoist acceleration",
    ],
    LENGTH,
);
/// Trolley travel: the target radius and the move's start, speed and acceleration.
pub const TROLLEY: MoveLimits = move_limits(
    [
        "trolley target radius",
        "trolley start",
        "trolley speed",
        "trolley acceleration",
    ],
    RADIUS,
);
/// How the boom is driven when it is not prescribed (PHYSICS.md, eq 8).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize, clap::ValueEnum,
)]
#[serde(rename_all = "kebab-case")]
pub enum DriveKind {
    /// A motor with a linear torque–speed characteristic, M = M_stall (1 − φ̇/ω_0).
    #[default]
    Motor,
    /// A PI controller on φ̇ tracking a start–stop rate profile, its torque
    /// limited to ±M_max.
    Speed,
}

impl DriveKind {
    /// Both, in the order of the sidebar.
    pub const ALL: [DriveKind; 2] = [DriveKind::Motor, DriveKind::Speed];

    /// Short name, as on the command line and in scenario files.
    pub fn name(self) -> &'static str {
        match self {
            DriveKind::Motor => "motor",
            DriveKind::Speed => "speed",
        }
    }

    /// The kind from its name.
    pub fn from_name(name: &str) -> Option<DriveKind> {
        DriveKind::ALL.into_iter().find(|k| k.name() == name)
    }
}

/// The boom driven through its inertia: J φ̈ = M_drive − M_friction + M_cable
/// (eq 8 in full). Torques in N·m, rates in rad/s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Drive {
    pub kind: DriveKind,
    /// J, the boom's moment of inertia about the slewing axis, payload excluded, kg·m².
    pub inertia: f64,
    /// M_stall, the motor's torque at rest.
    pub stall_torque: f64,
    /// ω_0, the motor's rate without load.
    pub no_load_rate: f64,
    /// b, viscous friction, N·m·s: M_friction = b φ̇ + M_c tanh(φ̇ / 0.01 rad/s).
    pub friction: f64,
    /// M_c, Coulomb friction (smoothed over ±0.01 rad/s).
    pub coulomb: f64,
    /// M_max, the speed drive's torque limit (reached smoothly: M = M_max tanh(M_PI / M_max)).
    pub torque_limit: f64,
    /// The speed drive's proportional gain, N·m·s (`None`: 2 ζ ω_c J_eff).
    pub gain_p: Option<f64>,
    /// The speed drive's integral gain, N·m (`None`: ω_c² J_eff).
    pub gain_i: Option<f64>,
}

/// The fastest a drive may damp its boom, 1/s (see [`Drive::stiffness`]):
/// eleven decades above any crane's (a tower crane's friction acts at about
/// 1e-2 /s, its speed loop at a few /s). Up to it the exact model steps over
/// the drive's decay by Newton; above it (a boom of a microgram-metre² held
/// by 1e7 N·m·s of friction) the round-off of the drive's torque over J
/// swamps the motion and the stage equations no longer converge.
pub const MAX_DRIVE_RATE: f64 = 1e12;

/// Bandwidth ω_c (rad/s) and damping ζ of the speed loop the default gains give.
pub const SPEED_LOOP: (f64, f64) = (2.0, 1.0);
/// Rate over which Coulomb friction turns on, rad/s (tanh(φ̇ / this)).
pub const COULOMB_SMOOTHING: f64 = 0.01;

impl Drive {
    /// A drive of `kind` for a boom of inertia `inertia` slewing at `omega`:
    /// a motor whose stall torque starts the boom at 0.1 rad/s² and whose
    /// no-load rate is ω; a speed drive with the same torque as its limit.
    pub fn new(kind: DriveKind, inertia: f64, omega: f64) -> Self {
        Drive {
            kind,
            inertia,
            stall_torque: 0.1 * inertia,
            no_load_rate: omega,
            friction: 0.0,
            coulomb: 0.0,
            torque_limit: 0.1 * inertia,
            gain_p: None,
            gain_i: None,
        }
    }

    /// How fast the drive acts on the boom, 1/s: friction, the motor's
    /// slope M_stall/ω_0 or the speed loop's gains, and the Coulomb
    /// friction's smoothing, over J (a hanging payload adds m R² u_x², next
    /// to nothing, at the fastest time scale).
    pub fn stiffness(&self, mass: f64, radius: f64) -> f64 {
        let j = self.inertia;
        let (kp, ki) = self.gains(mass, radius);
        let drive = match self.kind {
            DriveKind::Motor => self.stall_torque / self.no_load_rate,
            DriveKind::Speed => kp + (ki * j).sqrt(),
        };
        (self.friction + drive + self.coulomb / COULOMB_SMOOTHING) / j
    }

    /// The speed loop's gains (kp, ki) for a payload `mass` at `radius`:
    /// the given ones, else those that place the loop's poles at ω_c with
    /// damping ζ ([`SPEED_LOOP`]) on J_eff = J + m R².
    pub fn gains(&self, mass: f64, radius: f64) -> (f64, f64) {
        let (wc, zeta) = SPEED_LOOP;
        let j_eff = self.inertia + mass * radius * radius;
        (
            self.gain_p.unwrap_or(2.0 * zeta * wc * j_eff),
            self.gain_i.unwrap_or(wc * wc * j_eff),
        )
    }
}

/// J, kg·m² (up to 1e12: a boom that no torque moves, the paper's uniform slew).
pub const BOOM_INERTIA: Limits = Limits {
    name: "boom inertia",
    symbol: "J",
    unit: "kg·m²",
    min: 1e-6,
    max: 1e12,
};
/// A drive torque, N·m: the pattern of [`STALL_TORQUE`] and [`TORQUE_LIMIT`].
const TORQUE: Limits = Limits {
    name: "drive torque",
    symbol: "M",
    unit: "N·m",
    min: 1e-9,
    max: 1e12,
};
/// M_stall, the motor's torque at rest, N·m.
pub const STALL_TORQUE: Limits = Limits {
    name: "stall torque",
    symbol: "M",
    ..TORQUE
};
/// M_max, the speed drive's torque limit, N·m.
pub const TORQUE_LIMIT: Limits = Limits {
    name: "torque limit",
    symbol: "M",
    ..TORQUE
};
/// ω_0, the motor's rate without load, rad/s (the range of [`OMEGA`]).
pub const NO_LOAD_RATE: Limits = Limits {
    name: "no-load rate",
    ..OMEGA
};
/// b, viscous friction, N·m·s (0 allowed).
pub const VISCOUS_FRICTION: Limits = Limits {
    name: "viscous friction",
    symbol: "b",
    unit: "N·m·s",
    min: 0.0,
    max: 1e12,
};
/// M_c, Coulomb friction, N·m (0 allowed).
pub const COULOMB_FRICTION: Limits = Limits {
    name: "Coulomb friction",
    symbol: "b",
    unit: "N·m",
    ..VISCOUS_FRICTION
};
/// The speed loop's proportional gain k_p, N·m·s (0 allowed).
pub const GAIN_P: Limits = Limits {
    name: "proportional gain",
    symbol: "k",
    unit: "N·m·s",
    min: 0.0,
    max: 1e15,
};
/// The speed loop's integral gain k_i, N·m (0 allowed).
pub const GAIN_I: Limits = Limits {
    name: "integral gain",
    symbol: "k",
    unit: "N·m",
    ..GAIN_P
};
/// The cable length an input shaper is designed for, l_d, m.
pub const SHAPER_LENGTH: Limits = Limits {
    name: "shaper design length",
    symbol: "l_d",
    ..LENGTH
};
/// The damping ratio ζ a shaper is designed for (an underdamped mode).
pub const SHAPER_ZETA: Limits = Limits {
    name: "shaper damping ratio",
    symbol: "ζ",
    unit: "",
    min: 0.0,
    max: 0.99,
};

/// How many sway modes a shaper cancels (1, or 2 with a hook block).
pub const SHAPER_MODES: Limits = Limits {
    name: "shaper modes",
    symbol: "n",
    unit: "",
    min: 1.0,
    max: 2.0,
};

/// Linear air drag on the payload, −m c v (PHYSICS.md), 1/s.
pub const DRAG: Limits = Limits {
    name: "air drag",
    symbol: "c",
    unit: "1/s",
    min: 0.0,
    max: 100.0,
};

/// The hook block's mass m_h, kg (0: no hook block, the payload hangs from
/// the tip; PHYSICS.md, "the hook block and the wind").
pub const HOOK_MASS: Limits = Limits {
    name: "hook mass",
    symbol: "m_h",
    unit: "kg",
    min: 0.0,
    max: 1e6,
};
/// The rigging's (slings') length l_r from the hook to the payload's mass
/// point, m (0: none, without a hook block).
pub const RIGGING_LENGTH: Limits = Limits {
    name: "rigging length",
    symbol: "l_r",
    unit: "m",
    min: 0.0,
    max: 100.0,
};
/// The rigging's shortest length where there is a hook block, m.
pub const RIGGING_MIN: f64 = 0.01;
/// The mean wind V0 at the payload, m/s.
pub const WIND_SPEED: Limits = Limits {
    name: "wind speed",
    symbol: "V0",
    unit: "m/s",
    min: 0.0,
    max: 60.0,
};
/// The direction the wind blows from, θ, degrees counterclockwise from +x2
/// seen from above.
pub const WIND_FROM: Limits = Limits {
    name: "wind direction",
    symbol: "θ",
    unit: "°",
    min: 0.0,
    max: 360.0,
};
/// The payload's area facing the wind A, m².
pub const WIND_AREA: Limits = Limits {
    name: "wind area",
    symbol: "A",
    unit: "m²",
    min: 0.0,
    max: 1000.0,
};
/// The payload's force coefficient c_w (about 1.2–2 for a box).
pub const WIND_CD: Limits = Limits {
    name: "wind force coefficient",
    symbol: "c_w",
    unit: "",
    min: 0.0,
    max: 5.0,
};
/// A discrete 1 − cos gust's peak G over the mean wind, m/s.
pub const GUST_SPEED: Limits = Limits {
    name: "gust speed",
    symbol: "G",
    unit: "m/s",
    min: 0.0,
    max: 60.0,
};
/// When the gust starts, t_g, s.
pub const GUST_START: Limits = Limits {
    name: "gust start",
    symbol: "t_g",
    unit: "s",
    min: 0.0,
    max: 1e6,
};
/// How long the gust lasts, T_g, s.
pub const GUST_DURATION: Limits = Limits {
    name: "gust duration",
    symbol: "T_g",
    unit: "s",
    min: 0.0,
    max: 3600.0,
};
/// The turbulence intensity I = σ/V0.
pub const TURBULENCE: Limits = Limits {
    name: "turbulence intensity",
    symbol: "I",
    unit: "",
    min: 0.0,
    max: 1.0,
};
/// The turbulence's seed, a whole number.
pub const WIND_SEED: Limits = Limits {
    name: "wind seed",
    symbol: "N",
    unit: "",
    min: 0.0,
    max: 4294967295.0,
};

/// The built-in controllers (PHYSICS.md, "sensors and feedback"): none (the
/// planned motion as it is), sway-damping PD feedback, or an LQR designed
/// on the paper's linear boom-frame model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ControllerKind {
    #[default]
    None,
    Pd,
    Lqr,
}

impl ControllerKind {
    /// Every choice, `none` first.
    pub const ALL: [ControllerKind; 3] = [
        ControllerKind::None,
        ControllerKind::Pd,
        ControllerKind::Lqr,
    ];

    /// The name in flags, files, links and tables.
    pub fn name(self) -> &'static str {
        match self {
            ControllerKind::None => "none",
            ControllerKind::Pd => "pd",
            ControllerKind::Lqr => "lqr",
        }
    }

    /// The choice called `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }

    /// The sidebar's label.
    pub fn label(self) -> &'static str {
        match self {
            ControllerKind::None => "none (open loop)",
            ControllerKind::Pd => "PD sway damping",
            ControllerKind::Lqr => "LQR",
        }
    }
}

/// The sway sensor (PHYSICS.md): the hook's (without a hook block, the
/// payload's) horizontal offset from the tip in boom axes, sampled at
/// `rate`, delivered `latency` later, with seeded white noise and a
/// resolution. All zero: the ideal sensor, which reads the exact state at
/// each control instant.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct SensorSpec {
    /// Samples per second f_s, Hz (0: one exact reading at each control instant).
    pub rate: f64,
    /// The delay τ from a sample to its delivery, s.
    pub latency: f64,
    /// The white noise's standard deviation σ on each axis, m.
    pub noise: f64,
    /// The quantisation step of a reading, m (0: none).
    pub resolution: f64,
    /// The noise's seed (a whole number).
    pub seed: f64,
}

impl SensorSpec {
    /// Whether it is the ideal sensor.
    pub fn is_ideal(&self) -> bool {
        self.rate == 0.0 && self.latency == 0.0 && self.noise == 0.0 && self.resolution == 0.0
    }
}

/// A run's feedback: which controller, its control period, its gains and
/// its sensor.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Control {
    pub kind: ControllerKind,
    /// The control period T_c, s: the controller acts at t = k·T_c.
    pub period: f64,
    /// PD: the tip's speed per metre of sway g_p, 1/s (`None`: derived,
    /// [`Control::pd_gains`]).
    pub gain_p: Option<f64>,
    /// PD: the tip's speed per unit sway speed g_d (`None`: derived).
    pub gain_d: Option<f64>,
    pub sensor: SensorSpec,
}

/// The control period a controller has until one is given, s (20 Hz).
pub const DEFAULT_CONTROL_PERIOD: f64 = 0.05;

/// The damping ratio the PD's default gains give the sway (ζ_c).
pub const PD_DAMPING: f64 = 0.5;

impl Default for Control {
    fn default() -> Self {
        Control {
            kind: ControllerKind::None,
            period: DEFAULT_CONTROL_PERIOD,
            gain_p: None,
            gain_d: None,
            sensor: SensorSpec::default(),
        }
    }
}

impl Control {
    /// Whether a controller closes the loop.
    pub fn is_on(&self) -> bool {
        self.kind != ControllerKind::None
    }

    /// The PD's gains (g_p in 1/s, g_d without unit) for sway frequency
    /// `k` = √(g/l) (rad/s): the given ones, else g_p = 2 ζ_c k with ζ_c =
    /// [`PD_DAMPING`] and g_d = 0. A tip moving at −g_p times the sway turns
    /// the pendulum ẍ + k²x = 0 into ẍ + g_p ẋ + k² x = 0: damping ratio
    /// g_p/(2k) (and g_d lowers its frequency to k/√(1 + g_d)).
    pub fn pd_gains(&self, k: f64) -> (f64, f64) {
        (
            self.gain_p.unwrap_or(2.0 * PD_DAMPING * k),
            self.gain_d.unwrap_or(0.0),
        )
    }
}

/// T_c, s.
pub const CONTROL_PERIOD: Limits = Limits {
    name: "control period",
    symbol: "T_c",
    unit: "s",
    min: 1e-3,
    max: 10.0,
};
/// g_p, 1/s.
pub const GAIN_SWAY_P: Limits = Limits {
    name: "sway gain",
    symbol: "g_p",
    unit: "1/s",
    min: 0.0,
    max: 100.0,
};
/// g_d, no unit.
pub const GAIN_SWAY_D: Limits = Limits {
    name: "sway-rate gain",
    symbol: "g_d",
    unit: "",
    min: 0.0,
    max: 100.0,
};
/// f_s, Hz (0: the ideal sensor).
pub const SENSOR_RATE: Limits = Limits {
    name: "sensor rate",
    symbol: "f_s",
    unit: "Hz",
    min: 0.0,
    max: 10000.0,
};
/// τ, s.
pub const SENSOR_LATENCY: Limits = Limits {
    name: "sensor latency",
    symbol: "τ",
    unit: "s",
    min: 0.0,
    max: 10.0,
};
/// σ, m.
pub const SENSOR_NOISE: Limits = Limits {
    name: "sensor noise",
    symbol: "σ",
    unit: "m",
    min: 0.0,
    max: 10.0,
};
/// The quantisation step, m.
pub const SENSOR_RESOLUTION: Limits = Limits {
    name: "sensor resolution",
    symbol: "q",
    unit: "m",
    min: 0.0,
    max: 10.0,
};
/// The sensor noise's seed, a whole number.
pub const SENSOR_SEED: Limits = Limits {
    name: "sensor seed",
    symbol: "N",
    unit: "",
    min: 0.0,
    max: 4294967295.0,
};

/// The wind at the payload (PHYSICS.md, "the hook block and the wind"):
/// air moving at w(t) = −V(t) (cos θ, sin θ, 0), blowing from θ, with V(t)
/// = V0 + a 1 − cos gust + seeded Kaimal turbulence; it loads the payload
/// with ½ ρ c_w A |w − v| (w − v). All zero: still air, and no quadratic
/// drag.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Wind {
    /// The mean wind V0, m/s.
    pub speed: f64,
    /// The direction it blows from θ, degrees counterclockwise from +x2.
    pub from_deg: f64,
    /// The payload's area facing the wind A, m².
    pub area: f64,
    /// The payload's force coefficient c_w.
    pub cd: f64,
    /// The gust's peak G over V0, m/s (0: no gust).
    pub gust_speed: f64,
    /// The gust's start t_g, s.
    pub gust_start: f64,
    /// The gust's duration T_g, s.
    pub gust_duration: f64,
    /// The turbulence intensity I = σ/V0 (0: none).
    pub turbulence: f64,
    /// The turbulence's seed (a whole number).
    pub seed: f64,
}

/// The force coefficient a wind has until one is given (a box's low end).
pub const DEFAULT_WIND_CD: f64 = 1.2;

impl Default for Wind {
    fn default() -> Self {
        Wind {
            speed: 0.0,
            from_deg: 0.0,
            area: 0.0,
            cd: DEFAULT_WIND_CD,
            gust_speed: 0.0,
            gust_start: 0.0,
            gust_duration: 0.0,
            turbulence: 0.0,
            seed: 0.0,
        }
    }
}

impl Wind {
    /// Whether anything is set (not still air with the default coefficient).
    pub fn is_set(&self) -> bool {
        *self != Wind::default()
    }

    /// Whether the air loads the payload at all: an area and a force
    /// coefficient (in still air the same term is a quadratic drag).
    pub fn loads(&self) -> bool {
        self.area > 0.0 && self.cd > 0.0
    }

    /// The same air at rest: its area and force coefficient (the quadratic
    /// drag of a payload moving through still air), no mean wind, gust or
    /// turbulence.
    pub fn still(&self) -> Wind {
        Wind {
            area: self.area,
            cd: self.cd,
            ..Wind::default()
        }
    }

    /// The same air with its mean wind only: no gust, no turbulence.
    pub fn mean(&self) -> Wind {
        Wind {
            gust_speed: 0.0,
            gust_start: 0.0,
            gust_duration: 0.0,
            turbulence: 0.0,
            seed: 0.0,
            ..*self
        }
    }

    /// Whether the air moves (a mean wind, a gust or turbulence).
    pub fn blows(&self) -> bool {
        self.speed > 0.0 || self.gust_speed > 0.0
    }

    /// Whether a gust acts (a peak and a duration).
    pub fn has_gust(&self) -> bool {
        self.gust_speed > 0.0 && self.gust_duration > 0.0
    }

    /// ½ ρ c_w A / m, 1/m: the quadratic force per unit payload mass is
    /// this times |w − v| (w − v).
    pub fn coefficient(&self, mass: f64) -> f64 {
        if self.loads() {
            0.5 * super::wind_field::AIR_DENSITY * self.cd * self.area / mass
        } else {
            0.0
        }
    }

    /// The fastest rate (1/s) at which the air's force on a payload of
    /// `mass` (kg) changes its velocity, moving at up to `speed` (m/s)
    /// through the air: d|F/m|/dv ≤ 2 ½ρc_wA/m |w − v|, with |w| bounded by
    /// V0 + G + 4σ.
    pub fn rate(&self, mass: f64, speed: f64) -> f64 {
        let gusty = self.speed + self.gust_speed + 4.0 * self.turbulence * self.speed;
        2.0 * self.coefficient(mass) * (gusty + speed)
    }

    /// The unit vector the air moves along, inertial (x2, y2, 0): −(cos θ, sin θ, 0).
    pub fn heading(&self) -> (f64, f64) {
        let theta = self.from_deg.to_radians();
        (-theta.cos(), -theta.sin())
    }

    /// Checks the wind's numbers and their combinations.
    fn validate(&self) -> Result<(), ParamError> {
        WIND_SPEED.check(self.speed)?;
        WIND_FROM.check(self.from_deg)?;
        WIND_AREA.check(self.area)?;
        WIND_CD.check(self.cd)?;
        GUST_SPEED.check(self.gust_speed)?;
        GUST_START.check(self.gust_start)?;
        GUST_DURATION.check(self.gust_duration)?;
        TURBULENCE.check(self.turbulence)?;
        WIND_SEED.check(self.seed)?;
        let sentence = |s: &str| Err(ParamError::Combination(s.to_string()));
        if self.seed.fract() != 0.0 {
            return sentence(&format!(
                "the wind seed N = {} must be a whole number from 0 to 4294967295",
                self.seed
            ));
        }
        if self.gust_speed > 0.0 && self.gust_duration == 0.0 {
            return sentence(
                "a gust (--gust-speed) needs a duration: give --gust-duration S (above 0, up to 3600 s)",
            );
        }
        if self.gust_duration > 0.0 && self.gust_speed == 0.0 {
            return sentence(
                "a gust duration (--gust-duration) needs a gust: give --gust-speed M/S (above 0, up to 60 m/s)",
            );
        }
        if self.turbulence > 0.0 && self.speed == 0.0 {
            return sentence(
                "turbulence (--turbulence I = σ/V0) is a fraction of the mean wind, and there is none: \
                 give --wind-speed M/S (above 0, up to 60 m/s)",
            );
        }
        if self.blows() && !self.loads() {
            return sentence(
                "the wind needs the payload's area facing it and its force coefficient: give \
                 --wind-area M² (above 0, up to 1000 m²) and --wind-cd C (above 0, up to 5)",
            );
        }
        Ok(())
    }
}

/// Everything that defines one run: the crane, gravity, the payload and the slewing motion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Params {
    /// Boom radius R, m.
    pub radius: f64,
    /// Cable length l, m.
    pub length: f64,
    /// Slewing rate ω (cruise rate for a start–stop motion), rad/s.
    pub omega: f64,
    /// Gravitational acceleration g, m/s².
    pub gravity: f64,
    /// Payload mass m, kg.
    pub mass: f64,
    /// The prescribed slewing motion φ_e(t).
    pub motion: SlewMotion,
    /// Hoisting: the cable length moves to a target (`None`: l stays).
    #[serde(default)]
    pub hoist: Option<Move>,
    /// Trolley travel: the boom radius moves to a target (`None`: R stays).
    #[serde(default)]
    pub trolley: Option<Move>,
    /// Linear air drag c, 1/s (the payload feels −m c v in still air; 0: the paper).
    #[serde(default)]
    pub drag: f64,
    /// The boom driven through its inertia instead of prescribed (`None`:
    /// the slewing motion above). A speed drive tracks the rate profile of
    /// the start–stop motion (its stop angle and acceleration, the cruise
    /// rate ω).
    #[serde(default)]
    pub drive: Option<Drive>,
    /// An input shaper on the start–stop moves' rate commands (and a speed
    /// drive's reference); [`Shaping::NONE`]: unshaped.
    #[serde(default, deserialize_with = "super::shaper::deserialize_shaping")]
    pub shaper: Shaping,
    /// The hook block's mass m_h, kg (0: none; the payload hangs from the
    /// tip on the cable).
    #[serde(default)]
    pub hook_mass: f64,
    /// The rigging's length l_r from the hook to the payload, m (0 without
    /// a hook block).
    #[serde(default)]
    pub rigging_length: f64,
    /// The wind on the payload.
    #[serde(default)]
    pub wind: Wind,
    /// Feedback: a controller, its period and its sensor.
    #[serde(default)]
    pub control: Control,
}

impl Params {
    /// The paper's Section 5 experiment: R = 0.492 m, l = 0.825 m, T = 30 s, g = 9.81 m/s².
    pub fn paper() -> Self {
        Params {
            radius: 0.492,
            length: 0.825,
            omega: std::f64::consts::TAU / 30.0,
            gravity: 9.81,
            mass: 1.0,
            motion: SlewMotion::Uniform,
            hoist: None,
            trolley: None,
            drag: 0.0,
            drive: None,
            shaper: Shaping::NONE,
            hook_mass: 0.0,
            rigging_length: 0.0,
            wind: Wind::default(),
            control: Control::default(),
        }
    }

    /// The impulses of the linear shaper this crane plans with (for the
    /// exact shaper, its starting point): designed at √(g/l_d), or with a
    /// hook block at the double pendulum's first mode ω1 at the design
    /// length, convolved with the same shaper at ω2 for two modes.
    pub fn shaper_design(&self) -> Impulses {
        let s = self.shaper;
        if !self.has_hook() {
            return s.design(self.gravity, self.length);
        }
        let (w1, w2) = shaper::pendulum_modes(
            self.gravity,
            s.length(self.length),
            self.rigging_length,
            self.hook_mass,
            self.mass,
        );
        let first = shaper::design(s.kind, w1, s.zeta);
        if s.modes == 2 {
            first.then(&shaper::design(s.kind, w2, s.zeta))
        } else {
            first
        }
    }

    /// Whether a hook block hangs between the cable and the rigging (a
    /// double pendulum).
    pub fn has_hook(&self) -> bool {
        self.hook_mass > 0.0
    }

    /// True when the crane is the paper's: a fixed cable length and radius,
    /// no drag (the exact model then runs its fast path, and the linear
    /// model may apply).
    pub fn is_rigid(&self) -> bool {
        let still = |m: Option<Move>, now: f64| m.is_none_or(|m| m.target == now);
        still(self.hoist, self.length)
            && still(self.trolley, self.radius)
            && self.drag == 0.0
            && self.drive.is_none()
            && !self.has_hook()
            && !self.wind.loads()
    }

    /// Slewing period T = 2π/ω, s.
    pub fn period(&self) -> f64 {
        std::f64::consts::TAU / self.omega
    }

    /// Checks every parameter against its range; the first bad one is reported.
    pub fn validate(&self) -> Result<(), ParamError> {
        RADIUS.check(self.radius)?;
        LENGTH.check(self.length)?;
        OMEGA.check(self.omega)?;
        GRAVITY.check(self.gravity)?;
        MASS.check(self.mass)?;
        if let SlewMotion::StartStop {
            stop_angle,
            max_accel,
        } = self.motion
        {
            STOP_ANGLE.check(stop_angle)?;
            MAX_ACCEL.check(max_accel)?;
        }
        for (m, limits) in [(self.hoist, HOIST), (self.trolley, TROLLEY)] {
            if let Some(m) = m {
                limits.check(&m)?;
            }
        }
        DRAG.check(self.drag)?;
        if let Some(d) = self.drive {
            BOOM_INERTIA.check(d.inertia)?;
            STALL_TORQUE.check(d.stall_torque)?;
            NO_LOAD_RATE.check(d.no_load_rate)?;
            VISCOUS_FRICTION.check(d.friction)?;
            COULOMB_FRICTION.check(d.coulomb)?;
            TORQUE_LIMIT.check(d.torque_limit)?;
            if let Some(g) = d.gain_p {
                GAIN_P.check(g)?;
            }
            if let Some(g) = d.gain_i {
                GAIN_I.check(g)?;
            }
            let rate = d.stiffness(self.mass, self.radius);
            if rate.is_nan() || rate > MAX_DRIVE_RATE {
                return Err(ParamError::DriveTooStiff { rate });
            }
        }
        HOOK_MASS.check(self.hook_mass)?;
        RIGGING_LENGTH.check(self.rigging_length)?;
        if self.has_hook() && self.rigging_length < RIGGING_MIN {
            return Err(ParamError::Combination(format!(
                "a hook block (--hook-mass {} kg) needs the rigging from the hook to the payload: \
                 give --rigging-length M (0.01 to 100 m)",
                format::sig(self.hook_mass, 6)
            )));
        }
        if !self.has_hook() && self.rigging_length > 0.0 {
            return Err(ParamError::Combination(
                "a rigging length (--rigging-length) needs a hook block to hang from: give \
                 --hook-mass KG (above 0, up to 1e6 kg)"
                    .to_string(),
            ));
        }
        self.wind.validate()?;
        self.validate_control()?;
        if self.shaper.is_on() {
            if let Some(l) = self.shaper.design_length {
                SHAPER_LENGTH.check(l)?;
            }
            SHAPER_ZETA.check(self.shaper.zeta)?;
            if !(1..=2).contains(&self.shaper.modes) {
                return Err(ParamError::Combination(
                    "the shaper cancels 1 or 2 sway modes: give --shaper-modes 1 or 2".to_string(),
                ));
            }
            if self.shaper.modes == 2 && !self.has_hook() {
                return Err(ParamError::Combination(
                    "two-mode shaping (--shaper-modes 2) needs a second mode, a hook block: give \
                     --hook-mass KG and --rigging-length M"
                        .to_string(),
                ));
            }
            if !self.can_shape() {
                return Err(ParamError::ShaperNeedsStartStop);
            }
        }
        Ok(())
    }

    /// Whether the motion can be shaped: a start–stop slew, or a speed
    /// drive (which tracks one).
    pub fn can_shape(&self) -> bool {
        match self.drive {
            Some(d) => d.kind == DriveKind::Speed,
            None => matches!(self.motion, SlewMotion::StartStop { .. }),
        }
    }

    /// Validated copy: `Ok(self)` when every parameter is in range.
    /// Checks the controller, its sensor and what it needs to act on.
    fn validate_control(&self) -> Result<(), ParamError> {
        let c = &self.control;
        CONTROL_PERIOD.check(c.period)?;
        for (g, limits) in [(c.gain_p, GAIN_SWAY_P), (c.gain_d, GAIN_SWAY_D)] {
            if let Some(g) = g {
                limits.check(g)?;
            }
        }
        let s = &c.sensor;
        SENSOR_RATE.check(s.rate)?;
        SENSOR_LATENCY.check(s.latency)?;
        SENSOR_NOISE.check(s.noise)?;
        SENSOR_RESOLUTION.check(s.resolution)?;
        SENSOR_SEED.check(s.seed)?;
        let sentence = |s: String| Err(ParamError::Combination(s));
        if s.seed.fract() != 0.0 {
            return sentence(format!(
                "the sensor seed N = {} must be a whole number from 0 to 4294967295",
                s.seed
            ));
        }
        if !c.is_on() {
            return Ok(());
        }
        if c.kind == ControllerKind::Lqr && (c.gain_p.is_some() || c.gain_d.is_some()) {
            return sentence(
                "--gain-sway-p and --gain-sway-d are the PD controller's gains; the LQR derives its own from its weights: give --controller pd, or leave the gains out"
                    .to_string(),
            );
        }
        let name = c.kind.name();
        if self.trolley.is_none() {
            return sentence(format!(
                "the {name} controller damps the radial sway with the trolley, and this crane has no trolley limits: give a [trolley] table (or --trolley-speed M/S and --trolley-accel M/S²)"
            ));
        }
        match self.drive.map(|d| d.kind) {
            Some(DriveKind::Motor) => {
                return sentence(format!(
                    "the {name} controller commands the slew rate, which a motor drive (--drive motor) has no input for: give a prescribed slew (no --drive)"
                ))
            }
            Some(DriveKind::Speed) => {
                return sentence(format!(
                    "the {name} controller commands the slew rate on top of a prescribed one; on a speed-driven boom (--drive speed) that is not built yet: give a prescribed slew (no --drive)"
                ))
            }
            None => {}
        }
        Ok(())
    }

    pub fn validated(self) -> Result<Self, ParamError> {
        self.validate().map(|()| self)
    }
}

impl Default for Params {
    fn default() -> Self {
        Params::paper()
    }
}

/// Why a set of parameters cannot be used (by a model, or at all).
#[derive(Debug, Clone, PartialEq)]
pub enum ParamError {
    /// A parameter is not finite or outside its allowed range.
    OutOfRange { limits: Limits, value: f64 },
    /// The linear model needs ω < k = √(g/l) (eq 18); it has no meaning otherwise.
    LinearNeedsSlowSlew { omega: f64, k: f64 },
    /// The linear model predicts a sway that reaches the cable length: it is not small.
    LinearSwayNotSmall { sway: f64, length: f64 },
    /// The analytic solution is for the paper's uniform slew only.
    LinearNeedsUniform,
    /// The analytic solution is for a fixed cable length and radius without drag.
    LinearNeedsRigid,
    /// The drive damps the boom faster than [`MAX_DRIVE_RATE`].
    DriveTooStiff { rate: f64 },
    /// An input shaper on a motion that has no rate command to shape.
    ShaperNeedsStartStop,
    /// Settings that are each in range but do not go together (one sentence
    /// that names them and says what to give).
    Combination(String),
    /// The linear model has no hook block and no wind.
    LinearNeedsSinglePendulum,
    /// The exact shaper's design failed (the exact model did not converge
    /// on a candidate command).
    ShaperFailed { reason: String },
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ParamError::OutOfRange { limits: l, value } => f.write_str(&format::out_of_range(
                &format!("{} {}", l.name, l.symbol),
                *value,
                l.unit,
                l.min,
                l.max,
            )),
            ParamError::LinearNeedsSlowSlew { omega, k } => write!(
                f,
                "the linear model needs a slewing rate ω below the pendulum frequency k = √(g/l) = {k:.6} rad/s \
                 (eqs 18, 21: at ω ≥ k the dynamic deflection y_dyn = ω²Rl/(g − ω²l) has no meaning), \
                 but ω = {omega:.6} rad/s; use the nonlinear model, a shorter cable or a slower slew"
            ),
            ParamError::LinearSwayNotSmall { sway, length } => write!(
                f,
                "the linear model predicts a sway of up to {} m on a {} m cable, which is not a small \
                 oscillation; use the nonlinear model, a longer cable or a slower slew",
                format::sig(*sway, 4),
                format::sig(*length, 4)
            ),
            ParamError::LinearNeedsUniform => write!(
                f,
                "the linear model (the paper's analytic solution, eqs 18–23) is for a uniform slew only; \
                 use the nonlinear model for a start–stop motion"
            ),
            ParamError::ShaperNeedsStartStop => write!(
                f,
                "an input shaper shapes the rate command of a start–stop slew (or a speed drive's \
                 reference), and a uniform slew or a motor drive has none: give --motion start-stop \
                 (or a stop angle) or --shaper none"
            ),
            ParamError::Combination(sentence) => f.write_str(sentence),
            ParamError::LinearNeedsSinglePendulum => write!(
                f,
                "the linear model (the paper's analytic solution, eqs 18–23) is for a single pendulum \
                 in still air; use the nonlinear model with a hook block or wind"
            ),
            ParamError::ShaperFailed { reason } => {
                write!(f, "the exact shaper could not be designed: {reason}")
            }
            ParamError::DriveTooStiff { rate } => write!(
                f,
                "the boom drive damps the boom at {} /s ((friction + stall torque/no-load rate, or \
                 the speed loop's gains)/J), above the {} /s it may: give a larger boom inertia or \
                 smaller torques, friction or gains",
                format::sig(*rate, 4),
                format::sig(MAX_DRIVE_RATE, 4)
            ),
            ParamError::LinearNeedsRigid => write!(
                f,
                "the linear model (the paper's analytic solution, eqs 18–23) is for a fixed cable length \
                 and boom radius in still air only; use the nonlinear model with hoisting, trolley travel or drag"
            ),
        }
    }
}

impl std::error::Error for ParamError {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_is_valid() {
        assert!(Params::paper().validate().is_ok());
    }

    #[test]
    fn error_names_parameter_value_and_range() {
        let p = Params {
            length: -1.0,
            ..Params::paper()
        };
        let msg = p.validate().unwrap_err().to_string();
        assert_eq!(
            msg,
            "cable length l = -1 m is out of range: it must be between 0.01 and 100 m"
        );
        let p = Params {
            omega: f64::NAN,
            ..Params::paper()
        };
        let msg = p.validate().unwrap_err().to_string();
        assert!(
            msg.starts_with("slewing rate ω = NaN rad/s is not a finite number"),
            "{msg}"
        );
    }
}
