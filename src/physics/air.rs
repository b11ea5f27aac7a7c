//! The air a run's payload moves through (PHYSICS.md, "the hook block and
//! the wind"): the wind w(t) = −V(t) (cos θ, sin θ, 0), blowing *from* θ,
//! with V(t) = V0 + a discrete 1 − cos gust + seeded Kaimal turbulence
//! ([`super::wind_field`]), and the force it puts on the payload,
//! F = ½ ρ c_w A |w − v| (w − v), v the payload's inertial velocity. With
//! V = 0 the same force is the payload's quadratic drag in still air.

use super::params::{Params, Wind};
use super::wind_field::{self, Turbulence};
use glam::DVec3;

/// The air at one instant, as the equations of motion read it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Air {
    /// ½ ρ c_w A / m, 1/m (0: the air does not load the payload).
    pub coefficient: f64,
    /// The wind's velocity w, inertial (x2, y2), m/s.
    pub wind: [f64; 2],
}

impl Air {
    /// No force at all.
    pub const STILL: Air = Air {
        coefficient: 0.0,
        wind: [0.0, 0.0],
    };

    /// Whether it loads the payload.
    #[inline(always)]
    pub fn loads(&self) -> bool {
        self.coefficient != 0.0
    }

    /// The wind's velocity in boom axes at slew angle φ (rad), m/s: x1 =
    /// (sin φ, −cos φ), y1 = (cos φ, sin φ) in x2 y2.
    #[inline]
    pub fn wind_in_boom(&self, slew_angle: f64) -> DVec3 {
        let (s, c) = slew_angle.sin_cos();
        let [x, y] = self.wind;
        DVec3::new(s * x - c * y, c * x + s * y, 0.0)
    }

    /// The force per unit payload mass, boom axes, m/s², at slew angle φ
    /// (rad) on a payload of inertial velocity `inertial_velocity` (boom
    /// axes, m/s): ½ ρ c_w A |w − v| (w − v) / m.
    #[inline]
    pub fn force(&self, slew_angle: f64, inertial_velocity: DVec3) -> DVec3 {
        // Still air (drag alone) needs no turn into boom axes.
        let relative = if self.wind == [0.0, 0.0] {
            -inertial_velocity
        } else {
            self.wind_in_boom(slew_angle) - inertial_velocity
        };
        self.coefficient * relative.length() * relative
    }
}

/// The wind of a run over time.
#[derive(Debug, Clone, PartialEq)]
pub struct AirField {
    wind: Wind,
    /// ½ ρ c_w A / m, 1/m.
    coefficient: f64,
    /// −(cos θ, sin θ): the direction the air moves.
    heading: [f64; 2],
    turbulence: Option<Turbulence>,
}

impl AirField {
    /// The wind of `params` (its turbulence made from its seed).
    pub fn new(params: &Params) -> Self {
        let wind = params.wind;
        let (hx, hy) = wind.heading();
        let turbulence = (wind.turbulence > 0.0 && wind.speed > 0.0)
            .then(|| Turbulence::new(wind.turbulence, wind.speed, wind.seed as u64));
        AirField {
            wind,
            coefficient: wind.coefficient(params.mass),
            heading: [hx, hy],
            turbulence,
        }
    }

    /// Whether the air loads the payload at all.
    pub fn loads(&self) -> bool {
        self.coefficient > 0.0
    }

    /// The wind speed V(t) at the payload, m/s: the mean, the gust and the
    /// turbulence.
    #[inline]
    pub fn speed(&self, t: f64) -> f64 {
        let w = &self.wind;
        let mut v = w.speed;
        if w.has_gust() {
            v += wind_field::gust(t, w.gust_speed, w.gust_start, w.gust_duration);
        }
        if let Some(turbulence) = &self.turbulence {
            v += turbulence.at(t);
        }
        v
    }

    /// The air at time `t` (s).
    #[inline]
    pub fn at(&self, t: f64) -> Air {
        if !self.loads() {
            return Air::STILL;
        }
        let v = self.speed(t);
        Air {
            coefficient: self.coefficient,
            wind: [v * self.heading[0], v * self.heading[1]],
        }
    }

    /// The mean wind's force per unit payload mass on a payload at rest,
    /// inertial (x2, y2), m/s²: ½ ρ c_w A V0² / m along the wind.
    pub fn mean_force(&self) -> [f64; 2] {
        let f = self.coefficient * self.wind.speed * self.wind.speed;
        [f * self.heading[0], f * self.heading[1]]
    }

    /// The force per unit payload mass the wind at `t` puts on a payload
    /// at rest, inertial (x2, y2), m/s²: ½ ρ c_w A |V| V / m along the wind
    /// (what the crane's anemometer tells its controller).
    pub fn force_at(&self, t: f64) -> [f64; 2] {
        let v = if self.loads() { self.speed(t) } else { 0.0 };
        let f = self.coefficient * v.abs() * v;
        [f * self.heading[0], f * self.heading[1]]
    }

    /// The times the wind's rate jumps (the gust's two ends), s: step
    /// boundaries.
    pub fn breakpoints(&self) -> Vec<f64> {
        let w = &self.wind;
        if self.loads() && w.has_gust() {
            vec![w.gust_start, w.gust_start + w.gust_duration]
        } else {
            Vec::new()
        }
    }
}
