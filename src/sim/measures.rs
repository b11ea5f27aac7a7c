//! How a run settles, stops, sways and what its drives do (PHYSICS.md,
//! "sensors and feedback"): the measures of `slewsway info`, `slewsway
//! compare` and the app's pinned runs, taken on the exact model.

use crate::physics::{antisway, ExactModel, Motions, Params};

/// The band `settle_time` is judged by unless `--settle-band` is given, m.
pub const SETTLE_BAND: f64 = 0.05;

/// How a run (open loop or controlled) settles and what it costs
/// (PHYSICS.md, "sensors and feedback"), measured on the exact model on a
/// 0.01 s grid from t = 0 until `window` s after the reference motion ends
/// (and after the gust, if any).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measures {
    /// The band, m, and the window, s.
    pub band: f64,
    pub window: f64,
    /// When the planned (reference) motion ends, s (`None`: it never does).
    pub reference_end: Option<f64>,
    /// Seconds after the reference ends until the payload stays within the
    /// band of its static equilibrium below the tip (under the mean wind);
    /// `None` if it is not within the band at the window's end.
    pub settle_time: Option<f64>,
    /// The final boom angle minus its target (the plan's), rad.
    pub stop_error: Option<f64>,
    /// The largest and the root-mean-square sway (the payload's horizontal
    /// distance from the tip's vertical) over the run, m.
    pub peak_sway: f64,
    pub rms_sway: f64,
    /// The largest |φ̈| (rad/s²), |R̈| and |l̈| (m/s²): the drives' effort.
    pub peak_slew_accel: f64,
    pub peak_trolley_accel: f64,
    pub peak_hoist_accel: f64,
    /// With a gust: the payload's largest horizontal excursion from where
    /// it hung when the gust began, m.
    pub gust_excursion: Option<f64>,
}

impl Measures {
    /// Measures the run of `params` following `motions` (an operator's
    /// track) or its planned motion, with `band` (m) and `window` (s).
    pub fn measure(
        params: &Params,
        motions: Option<Motions>,
        window: f64,
        band: f64,
    ) -> Option<Self> {
        let mut model = match motions {
            Some(m) => ExactModel::operated(params, m).ok()?,
            None => antisway::model(params).ok()?,
        };
        let reference_end = model.motions().rest_time();
        let w = params.wind;
        let gust =
            (w.has_gust() && w.loads()).then_some((w.gust_start, w.gust_start + w.gust_duration));
        let end = reference_end.unwrap_or(0.0).max(gust.map_or(0.0, |g| g.1)) + window;
        if !(end.is_finite() && end <= 1e5) {
            return None;
        }
        // The static equilibrium's offset from the tip under the mean wind,
        // inertial (horizontal).
        let air = crate::physics::air::AirField::new(params);
        let [fx, fy] = air.mean_force();
        let ratio = params.hook_mass / params.mass;
        let (cable, rigging) =
            crate::physics::hook::hanging(params.gravity, ratio, glam::DVec3::new(fx, fy, 0.0));
        let lean = (params.length * cable + params.rigging_length * rigging).truncate();
        let dt = 0.01;
        let n = (end / dt).ceil() as u64;
        let mut m = Measures {
            band,
            window,
            reference_end,
            settle_time: None,
            stop_error: None,
            peak_sway: 0.0,
            rms_sway: 0.0,
            peak_slew_accel: 0.0,
            peak_trolley_accel: 0.0,
            peak_hoist_accel: 0.0,
            gust_excursion: gust.map(|_| 0.0),
        };
        let (mut sum, mut last_outside, mut hung) = (0.0, None, None);
        for i in 0..=n {
            let t = i as f64 / 100.0;
            model.advance_to(t).ok()?;
            let s = model.sample();
            if !s.is_finite() {
                return None;
            }
            let k = model.kinematics(t);
            let (sin, cos) = s.slew_angle.sin_cos();
            let tip = glam::DVec2::new(cos, sin) * s.radius;
            let world = s.payload_in_world.truncate();
            let offset = world - tip;
            let sway = offset.length();
            m.peak_sway = m.peak_sway.max(sway);
            sum += sway * sway;
            m.peak_slew_accel = m.peak_slew_accel.max(k.slew.accel.abs());
            m.peak_trolley_accel = m.peak_trolley_accel.max(k.radius.accel.abs());
            m.peak_hoist_accel = m.peak_hoist_accel.max(k.length.accel.abs());
            if let Some((start, _)) = gust {
                if t >= start {
                    let from = *hung.get_or_insert(world);
                    let e = m.gust_excursion.get_or_insert(0.0);
                    *e = e.max((world - from).length());
                }
            }
            if reference_end.is_some_and(|r| t >= r) && (offset - lean).length() > band {
                last_outside = Some(t);
            }
            if i == n {
                if let Some(r) = reference_end {
                    m.settle_time = match last_outside {
                        None => Some(0.0),
                        Some(o) if o < t => Some(o + dt - r).map(|v| v.max(0.0)),
                        Some(_) => None,
                    };
                    let planned = model.motions().planned_at(t).slew.value;
                    m.stop_error = Some(s.slew_angle - planned);
                }
            }
        }
        m.rms_sway = (sum / (n + 1) as f64).sqrt();
        Some(m)
    }
}
