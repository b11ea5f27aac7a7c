//! The wind at the payload (PHYSICS.md, "Beyond the paper: the hook block
//! and the wind"): a mean speed, a discrete gust and a seeded turbulent
//! speed, all in m/s,
//!
//! ```text
//! V(t) = V0 + gust(t) + turbulence(t)
//! ```
//!
//! **Gust.** The discrete "1 − cos" gust of peak G that starts at t_g and
//! lasts T_g ([`gust`]):
//!
//! ```text
//! gust(t) = ½ G (1 − cos(2π (t − t_g)/T_g))   for t_g ≤ t ≤ t_g + T_g, else 0
//! ```
//!
//! It rises from 0 to G at the middle, t_g + T_g/2, and falls back to 0, with
//! a continuous speed and rate at both ends. T_g = 0 or G = 0 is no gust.
//!
//! **Turbulence.** A zero-mean random speed with Kaimal's one-sided spectrum
//! ([`kaimal`], f in Hz)
//!
//! ```text
//! S(f) = 4 σ² (L/V0) / (1 + 6 f L/V0)^(5/3),   σ = I·V0,   L = 340.2 m
//! ```
//!
//! (I the turbulence intensity, L the integral length of IEC 61400-1 above
//! 60 m, [`KAIMAL_LENGTH`]). [`Turbulence`] synthesises it with random
//! phases and deterministic amplitudes on the harmonics f_k = k/P of the
//! period P = [`TURBULENCE_PERIOD`] = 3600 s, k = 1 … N/2 − 1, N =
//! [`TURBULENCE_SAMPLES`] = 65536 samples over P (dt = P/N ≈ 0.0549 s):
//!
//! ```text
//! x_n = Σ_k a_k cos(2π k n/N + θ_k),   a_k = c · sqrt(2 S(f_k) Δf),   Δf = 1/P
//! ```
//!
//! through one complex inverse FFT. The phases θ_k are uniform in [0, 2π),
//! drawn in the order k = 1, 2, … from a splitmix64 stream started at the
//! seed. The one factor c is chosen so that the variance over one period,
//! Σ a_k²/2, is σ² exactly: the truncated ends of the spectrum (below 1/P,
//! where Kaimal's spectrum is at its flat top, and above the Nyquist
//! frequency N/(2P) ≈ 9.1 Hz) are made up by scaling the rest, so the
//! standard deviation over the hour is exactly I·V0 and not a few per cent
//! less. The series has no mean (no k = 0 term) and repeats every hour.
//!
//! Between samples the speed is the periodic cubic B-spline that
//! interpolates the samples (C2: speed, rate and its derivative
//! continuous), evaluated in O(1) without trigonometry, so an implicit
//! integrator may call [`Turbulence::at`] at any stage time t (negative and
//! past the hour by periodicity). Kaimal's f^(−5/3) tail makes the rate's
//! spectrum (2πf)² S(f) grow as f^(1/3) up to the top harmonic, so the
//! rate is dominated by the 1–9 Hz content: its standard deviation is a
//! few σ per second (≈ 3.3 σ/s at V0 = 12 m/s, ≈ 2.5 σ/s at 5 m/s), while
//! the speed's own is set by the low frequencies.
//!
//! **Determinism.** The same seed gives the same wind bit for bit on every
//! platform (x86-64 natively, wasm32 in a browser): everything here is IEEE
//! basic arithmetic (+ − × ÷ sqrt, never fused), integer arithmetic and the
//! pure-Rust `libm` functions (`sin`, `cos`, `pow`, `cbrt`, `fmod`), never the
//! platform's maths library behind std's `f64::sin` and kin; the random
//! stream and the radix-2 FFT are written out here, and nothing iterates a
//! hash map.

use std::sync::{Arc, Mutex};

/// Air density ρ, kg/m³ (EN 13001-2), for the wind's dynamic pressure
/// ½ ρ V² (PHYSICS.md, "Beyond the paper: the hook block and the wind").
pub const AIR_DENSITY: f64 = 1.25;

/// Kaimal's integral length L, m (IEC 61400-1, heights above 60 m), in
/// [`kaimal`]'s S(f) = 4 σ² (L/V0) / (1 + 6 f L/V0)^(5/3).
pub const KAIMAL_LENGTH: f64 = 340.2;

/// The turbulence series' period P, s: [`Turbulence`] repeats every hour,
/// and its harmonics are f_k = k/P.
pub const TURBULENCE_PERIOD: f64 = 3600.0;

/// The number of samples N of the turbulence series over one period (a
/// power of two, for the radix-2 FFT): dt = P/N ≈ 0.0549 s, harmonics k = 1
/// … N/2 − 1, the highest ≈ 9.1 Hz.
pub const TURBULENCE_SAMPLES: usize = 1 << 16;

/// Kaimal's one-sided spectrum of the along-wind speed,
/// S(f) = 4 σ² (L/V0) / (1 + 6 f L/V0)^(5/3) in (m/s)²/Hz, for the standard
/// deviation σ (m/s), the mean wind V0 (m/s, > 0), the frequency f (Hz,
/// ≥ 0; 0 below it, the spectrum being one-sided) and L =
/// [`KAIMAL_LENGTH`]. Its integral over f ≥ 0 is σ². PHYSICS.md, "Beyond
/// the paper: the hook block and the wind".
pub fn kaimal(f: f64, sigma: f64, mean_speed: f64) -> f64 {
    if f < 0.0 {
        return 0.0;
    }
    let tau = KAIMAL_LENGTH / mean_speed;
    4.0 * sigma * sigma * tau / libm::pow(1.0 + 6.0 * f * tau, 5.0 / 3.0)
}

/// The discrete gust, m/s: ½ G (1 − cos(2π (t − start)/duration)) for t
/// (s) inside [start, start + duration] (s), else 0, with G = `peak` (m/s)
/// reached at the middle. A duration that is not positive (or a zero peak)
/// is no gust. PHYSICS.md, "Beyond the paper: the hook block and the
/// wind".
pub fn gust(t: f64, peak: f64, start: f64, duration: f64) -> f64 {
    // Comparisons with NaN are false: no gust then either.
    let phase = (t - start) / duration;
    let inside = duration > 0.0 && t >= start && phase <= 1.0;
    if !inside {
        return 0.0;
    }
    0.5 * peak * (1.0 - libm::cos(std::f64::consts::TAU * phase))
}

/// A seeded turbulent wind speed (m/s, zero mean, standard deviation σ =
/// I·V0 over its one-hour period) with Kaimal's spectrum: see the module
/// documentation and PHYSICS.md, "Beyond the paper: the hook block and the
/// wind". Made once per model; the coefficient buffer is shared, so clones
/// are cheap, and [`Turbulence::at`] is O(1) and allocation-free.
#[derive(Clone)]
pub struct Turbulence {
    /// σ = I·V0, m/s (0 for the zero series).
    sigma: f64,
    /// V0, m/s, as given (it sets the spectrum's shape through L/V0).
    mean_speed: f64,
    /// The seed of the phases.
    seed: u64,
    /// Samples per second, N/P, 1/s.
    samples_per_second: f64,
    /// The periodic cubic B-spline's coefficients c_{-1}, c_0, …, c_{N-1},
    /// c_N, c_{N+1} (N + 3 values, c_j = c_{j mod N}): the interval
    /// [n, n + 1) in samples uses the four from index n.
    coefficients: Arc<[f64]>,
}

impl std::fmt::Debug for Turbulence {
    /// A summary: the 65 539 coefficients are left out.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Turbulence")
            .field("sigma", &self.sigma)
            .field("mean_speed", &self.mean_speed)
            .field("seed", &self.seed)
            .field("samples", &TURBULENCE_SAMPLES)
            .field("period", &TURBULENCE_PERIOD)
            .finish_non_exhaustive()
    }
}

/// How many turbulent series [`Turbulence::new`] keeps (each 0.5 MB).
pub const KEPT_SERIES: usize = 4;

/// The value kept in `made` under `key`, else `make()`'s, kept there (the
/// oldest of [`KEPT_SERIES`] dropped). A poisoned lock keeps nothing.
fn kept<K: PartialEq, T: Clone>(made: &Mutex<Vec<(K, T)>>, key: K, make: impl FnOnce() -> T) -> T {
    if let Ok(made) = made.lock() {
        if let Some((_, t)) = made.iter().find(|(k, _)| *k == key) {
            return t.clone();
        }
    }
    let t = make();
    if let Ok(mut made) = made.lock() {
        if made.len() >= KEPT_SERIES {
            made.remove(0);
        }
        made.push((key, t.clone()));
    }
    t
}

impl PartialEq for Turbulence {
    /// Equal when the same parameters made the same series (a shared buffer
    /// is not compared value by value).
    fn eq(&self, other: &Self) -> bool {
        self.sigma.to_bits() == other.sigma.to_bits()
            && self.mean_speed.to_bits() == other.mean_speed.to_bits()
            && self.seed == other.seed
            && self.samples_per_second.to_bits() == other.samples_per_second.to_bits()
            && (Arc::ptr_eq(&self.coefficients, &other.coefficients)
                || self.coefficients == other.coefficients)
    }
}

impl Turbulence {
    /// The turbulence of intensity I = `intensity` (≥ 0, dimensionless)
    /// about the mean wind V0 = `mean_speed` (m/s, > 0), σ = I·V0, with
    /// phases from `seed`. The same arguments give the same series bit for
    /// bit on every platform. Callers validate; here I = 0, and anything
    /// that does not give a finite σ > 0 and a finite V0 > 0, gives the zero
    /// series (σ = 0). The series made last are kept ([`KEPT_SERIES`]): a
    /// model built again for the same wind (a parameter changed elsewhere,
    /// an environment reset) shares its series instead of synthesising it
    /// again, which costs several milliseconds ([`Turbulence::synthesised`]).
    pub fn new(intensity: f64, mean_speed: f64, seed: u64) -> Self {
        static MADE: Mutex<Vec<([u64; 3], Turbulence)>> = Mutex::new(Vec::new());
        let key = [intensity.to_bits(), mean_speed.to_bits(), seed];
        kept(&MADE, key, || {
            Self::synthesised(intensity, mean_speed, seed)
        })
    }

    /// [`Turbulence::new`] made afresh: one FFT of N = 65536.
    pub fn synthesised(intensity: f64, mean_speed: f64, seed: u64) -> Self {
        let sigma = intensity * mean_speed;
        let samples_per_second = TURBULENCE_SAMPLES as f64 / TURBULENCE_PERIOD;
        let valid = sigma > 0.0 && sigma.is_finite() && mean_speed > 0.0 && mean_speed.is_finite();
        let samples = if valid {
            synthesise(sigma, mean_speed, seed)
        } else {
            None
        };
        let (sigma, samples) = match samples {
            Some(samples) => (sigma, samples),
            None => (0.0, vec![0.0; TURBULENCE_SAMPLES]),
        };
        Self {
            sigma,
            mean_speed,
            seed,
            samples_per_second,
            coefficients: periodic_cubic_spline(samples).into(),
        }
    }

    /// The turbulent speed at time t (s), m/s: the periodic cubic B-spline
    /// through the samples, period [`TURBULENCE_PERIOD`]. O(1), no
    /// trigonometry; NaN for a non-finite t.
    pub fn at(&self, t: f64) -> f64 {
        let (c, s) = self.interval(t);
        let (a, b, q, d) = cubic(c);
        a + s * (b + s * (q + s * d))
    }

    /// The rate of the turbulent speed d/dt at time t (s), m/s², the
    /// derivative of the same interpolant as [`Turbulence::at`].
    pub fn rate(&self, t: f64) -> f64 {
        let (c, s) = self.interval(t);
        let (_, b, q, d) = cubic(c);
        (b + s * (2.0 * q + s * (3.0 * d))) * self.samples_per_second
    }

    /// The standard deviation σ = I·V0 it was made with, m/s (0 for the
    /// zero series); exactly that of the series over one period.
    pub fn sigma(&self) -> f64 {
        self.sigma
    }

    /// The mean wind V0 it was made for, m/s.
    pub fn mean_speed(&self) -> f64 {
        self.mean_speed
    }

    /// The seed of its phases.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The interval between samples, dt = P/N ≈ 0.0549 s.
    pub fn sample_interval(&self) -> f64 {
        TURBULENCE_PERIOD / TURBULENCE_SAMPLES as f64
    }

    /// The four B-spline coefficients of the interval holding t, and the
    /// position s ∈ [0, 1) inside it (NaN for a non-finite t).
    #[inline]
    fn interval(&self, t: f64) -> ([f64; 4], f64) {
        const MASK: i64 = TURBULENCE_SAMPLES as i64 - 1;
        let mut u = t * self.samples_per_second;
        if u.is_nan() || u.abs() >= 4.0e18 {
            // |t| past ~2·10¹⁷ s, or not finite: reduce t modulo the period
            // first (fmod is exact); NaN stays NaN.
            u = libm::fmod(t, TURBULENCE_PERIOD) * self.samples_per_second;
        }
        // floor(u) by truncation (exact; NaN gives 0), then u − floor(u) is
        // exact, and the index is floor(u) mod N (two's complement).
        let mut whole = u as i64;
        if whole as f64 > u {
            whole -= 1;
        }
        let (index, s) = ((whole & MASK) as usize, u - whole as f64);
        match self.coefficients.get(index..index + 4) {
            Some(&[c0, c1, c2, c3]) => ([c0, c1, c2, c3], s),
            _ => ([0.0; 4], s),
        }
    }
}

/// The cubic A + B s + C s² + D s³ of the uniform cubic B-spline on one
/// interval from its four coefficients c_{n−1} … c_{n+2}.
#[inline]
fn cubic([c0, c1, c2, c3]: [f64; 4]) -> (f64, f64, f64, f64) {
    const SIXTH: f64 = 1.0 / 6.0;
    let a = (c0 + 4.0 * c1 + c2) * SIXTH;
    let b = 0.5 * (c2 - c0);
    let q = 0.5 * (c0 - 2.0 * c1 + c2);
    let d = (c3 - c0 + 3.0 * (c1 - c2)) * SIXTH;
    (a, b, q, d)
}

/// splitmix64 (Steele, Lea & Flood 2014): a 64-bit state stepped by the
/// golden-ratio increment and mixed; integer arithmetic only, so the same
/// everywhere.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SplitMix64(pub u64);

impl SplitMix64 {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1) on the 2⁻⁵³ grid.
    pub fn next_unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// The amplitudes a_k, k = 0 … N/2 − 1 (a_0 = 0): a_k ∝ sqrt(S(f_k)) ∝
/// (1 + 6 f_k L/V0)^(−5/6) (the factor 4 σ² (L/V0) Δf is common to all),
/// scaled so that Σ a_k²/2 = σ². x^(−5/6) is computed as sqrt(cbrt(x))/x.
/// None if the shape degenerates (V0 so small that every term underflows).
fn amplitudes(sigma: f64, mean_speed: f64) -> Option<Vec<f64>> {
    let mut amplitudes = vec![0.0; TURBULENCE_SAMPLES / 2];
    let tau = KAIMAL_LENGTH / mean_speed;
    let mut total = 0.0;
    for (k, a) in amplitudes.iter_mut().enumerate().skip(1) {
        let x = 1.0 + 6.0 * (k as f64 / TURBULENCE_PERIOD) * tau;
        *a = libm::sqrt(libm::cbrt(x)) / x;
        total += *a * *a;
    }
    if !(total > 0.0 && total.is_finite()) {
        return None;
    }
    // a_k²/2 = σ² ŝ_k² / Σ ŝ²  ⇒  Σ a_k²/2 = σ².
    let scale = sigma * libm::sqrt(2.0 / total);
    for a in amplitudes.iter_mut() {
        *a *= scale;
    }
    Some(amplitudes)
}

/// The N samples x_n = Σ_k a_k cos(2π k n/N + θ_k) over one period: X_k =
/// a_k e^{iθ_k} for k = 1 … N/2 − 1, 0 elsewhere, through the inverse DFT
/// x_n = Re Σ_k X_k e^{2πi k n/N}.
fn synthesise(sigma: f64, mean_speed: f64, seed: u64) -> Option<Vec<f64>> {
    let mut re = amplitudes(sigma, mean_speed)?;
    re.resize(TURBULENCE_SAMPLES, 0.0);
    let mut im = vec![0.0; TURBULENCE_SAMPLES];
    let mut phases = SplitMix64(seed);
    for (r, i) in re
        .iter_mut()
        .zip(im.iter_mut())
        .take(TURBULENCE_SAMPLES / 2)
        .skip(1)
    {
        let theta = std::f64::consts::TAU * phases.next_unit();
        let a = *r;
        *r = a * libm::cos(theta);
        *i = a * libm::sin(theta);
    }
    fft(&mut re, &mut im, 1.0);
    Some(re)
}

/// e^{sign·2πi j/n} for j = 0 … n/2 − 1 (n a power of two ≥ 2), as (cos,
/// sin) tables: libm's cos and sin on the first octant, the rest by the
/// exact symmetries cos(π/2 − x) = sin x and cos(π/2 + x) = −sin x (so the
/// quarter turn is exactly (0, 1)).
fn twiddles(n: usize, sign: f64) -> (Vec<f64>, Vec<f64>) {
    let (half, quarter, eighth) = (n / 2, n / 4, n / 8);
    let (mut cos, mut sin): (Vec<f64>, Vec<f64>) =
        (Vec::with_capacity(half), Vec::with_capacity(half));
    for j in 0..half {
        let (c, s) = if j <= eighth {
            let angle = std::f64::consts::TAU * j as f64 / n as f64;
            (libm::cos(angle), libm::sin(angle))
        } else if j <= quarter {
            (sin[quarter - j], cos[quarter - j])
        } else {
            (-sin[j - quarter], cos[j - quarter])
        };
        cos.push(c);
        sin.push(s);
    }
    for s in sin.iter_mut() {
        *s *= sign;
    }
    (cos, sin)
}

/// The in-place radix-2 decimation-in-time DFT X_k = Σ_j x_j e^{sign·2πi
/// kj/n} (no 1/n), sign = −1 forward, +1 inverse, with [`twiddles`]. Does
/// nothing unless both slices have the same power-of-two length ≥ 2.
fn fft(re: &mut [f64], im: &mut [f64], sign: f64) {
    let n = re.len();
    if n < 2 || !n.is_power_of_two() || im.len() != n {
        return;
    }
    let bits = n.trailing_zeros();
    for i in 0..n {
        let j = i.reverse_bits() >> (usize::BITS - bits);
        if j > i {
            re.swap(i, j);
            im.swap(i, j);
        }
    }
    let (tw_re, tw_im) = twiddles(n, sign);
    let (mut w_re, mut w_im): (Vec<f64>, Vec<f64>) =
        (Vec::with_capacity(n / 2), Vec::with_capacity(n / 2));
    let mut len = 2;
    while len <= n {
        let half = len / 2;
        let stride = n / len;
        w_re.clear();
        w_im.clear();
        w_re.extend(tw_re.iter().step_by(stride).take(half));
        w_im.extend(tw_im.iter().step_by(stride).take(half));
        for (block_re, block_im) in re.chunks_exact_mut(len).zip(im.chunks_exact_mut(len)) {
            let (lo_re, hi_re) = block_re.split_at_mut(half);
            let (lo_im, hi_im) = block_im.split_at_mut(half);
            let lo = lo_re.iter_mut().zip(lo_im.iter_mut());
            let hi = hi_re.iter_mut().zip(hi_im.iter_mut());
            let w = w_re.iter().zip(w_im.iter());
            for (((ur, ui), (qr, qi)), (&wr, &wi)) in lo.zip(hi).zip(w) {
                let vr = *qr * wr - *qi * wi;
                let vi = *qr * wi + *qi * wr;
                let (a, b) = (*ur, *ui);
                *ur = a + vr;
                *ui = b + vi;
                *qr = a - vr;
                *qi = b - vi;
            }
        }
        len *= 2;
    }
}

/// The coefficients of the periodic cubic B-spline through the samples x
/// (x_n = (c_{n−1} + 4 c_n + c_{n+1})/6), padded to c_{−1} … c_{N+1}: the
/// exact inverse filter 6/(q⁻¹ + 4 + q) as a causal and an anticausal
/// first-order recursion with pole z = √3 − 2 (Unser 1999), started from
/// their periodic steady states (sums truncated where |z|^k < 10⁻³⁶). The
/// causal pass runs in place in x.
fn periodic_cubic_spline(mut x: Vec<f64>) -> Vec<f64> {
    const TERMS: usize = 64;
    let n = x.len();
    if n == 0 {
        return vec![0.0; 3];
    }
    let z = libm::sqrt(3.0) - 2.0;
    let (mut first, mut power) = (0.0, 1.0);
    for k in 0..TERMS {
        first += power * 6.0 * x[(n - k % n) % n];
        power *= z;
    }
    x[0] = first;
    for i in 1..n {
        x[i] = 6.0 * x[i] + z * x[i - 1];
    }
    let causal = x;
    // c_j at padded[j + 1].
    let mut padded = vec![0.0; n + 3];
    let (mut last, mut power) = (0.0, z);
    for k in 0..TERMS {
        last -= power * causal[(n - 1 + k) % n];
        power *= z;
    }
    padded[n] = last;
    for i in (0..n - 1).rev() {
        padded[i + 1] = z * (padded[i + 2] - causal[i]);
    }
    padded[0] = padded[n];
    padded[n + 1] = padded[1];
    padded[n + 2] = padded[2];
    padded
}

#[cfg(test)]
mod tests {
    //! The checks may use std's maths (Welch's window, direct sums): only
    //! the module's own synthesis has to be the same on every platform.
    use super::*;

    const P: f64 = TURBULENCE_PERIOD;

    /// `at` every `step` s over [0, P).
    fn record(turbulence: &Turbulence, step: f64) -> Vec<f64> {
        let count = (P / step).round() as usize;
        (0..count).map(|i| turbulence.at(i as f64 * step)).collect()
    }

    fn mean_and_std(x: &[f64]) -> (f64, f64) {
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        let var = x.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / x.len() as f64;
        (mean, var.sqrt())
    }

    /// Welch's one-sided density, (unit)²/Hz at f_k = k fs/segment, k = 0 …
    /// segment/2: periodic Hann window, segments every `hop` samples,
    /// wrapping past the end when `circular` (for a periodic record), each
    /// |X_k|² / (fs Σ w²), doubled for 0 < k < segment/2, averaged.
    fn welch(x: &[f64], fs: f64, segment: usize, hop: usize, circular: bool) -> Vec<f64> {
        let window: Vec<f64> = (0..segment)
            .map(|i| 0.5 * (1.0 - (std::f64::consts::TAU * i as f64 / segment as f64).cos()))
            .collect();
        let power: f64 = window.iter().map(|w| w * w).sum();
        let starts: Vec<usize> = if circular {
            (0..x.len() / hop).map(|s| s * hop).collect()
        } else {
            (0..=(x.len() - segment) / hop).map(|s| s * hop).collect()
        };
        let mut density = vec![0.0; segment / 2 + 1];
        for &start in &starts {
            let mut re: Vec<f64> = (0..segment)
                .map(|i| x[(start + i) % x.len()] * window[i])
                .collect();
            let mut im = vec![0.0; segment];
            fft(&mut re, &mut im, -1.0);
            for (k, d) in density.iter_mut().enumerate() {
                let two_sided = (re[k] * re[k] + im[k] * im[k]) / (fs * power);
                let one_sided = if k == 0 || k == segment / 2 { 1.0 } else { 2.0 };
                *d += one_sided * two_sided / starts.len() as f64;
            }
        }
        density
    }

    /// The ratios (Welch / Kaimal) averaged over bands 1/8 decade wide from
    /// 0.005 to 0.5 Hz, each band the mean over the bins inside it.
    fn band_ratios(density: &[f64], fs: f64, segment: usize, sigma: f64, v0: f64) -> Vec<f64> {
        let bands = 16;
        (0..bands)
            .filter_map(|b| {
                let lo = 0.005 * 10f64.powf(b as f64 / 8.0);
                let hi = 0.005 * 10f64.powf((b + 1) as f64 / 8.0);
                let (mut est, mut model, mut count) = (0.0, 0.0, 0);
                for (k, d) in density.iter().enumerate() {
                    let f = k as f64 * fs / segment as f64;
                    if f >= lo && f < hi {
                        est += d;
                        model += kaimal(f, sigma, v0);
                        count += 1;
                    }
                }
                (count > 0).then(|| est / model)
            })
            .collect()
    }

    #[test]
    fn a_wind_made_again_shares_its_series() {
        let made = Mutex::new(Vec::new());
        let mut calls = 0;
        let mut make = |key: u64| {
            kept(&made, key, || {
                calls += 1;
                Arc::<[f64]>::from(vec![key as f64; 3])
            })
        };
        let (a, b) = (make(1), make(1));
        assert!(Arc::ptr_eq(&a, &b));
        for key in 2..=KEPT_SERIES as u64 + 1 {
            make(key);
        }
        // 1 was the oldest of KEPT_SERIES + 1: made again.
        let again = make(1);
        assert!(!Arc::ptr_eq(&a, &again) && a == again);
        assert_eq!(calls, KEPT_SERIES + 2);
        // And the turbulence itself: the kept series is the one synthesised.
        let kept = Turbulence::new(0.11, 9.0, 31);
        assert_eq!(kept, Turbulence::synthesised(0.11, 9.0, 31));
    }

    #[test]
    fn the_same_seed_repeats_bit_for_bit_and_another_differs() {
        let a = Turbulence::synthesised(0.15, 12.0, 7);
        let b = Turbulence::synthesised(0.15, 12.0, 7);
        let c = Turbulence::synthesised(0.15, 12.0, 8);
        assert_eq!(a, b);
        assert_ne!(a, c);
        let mut differ = 0;
        for i in 0..20_000 {
            let t = i as f64 * 0.1793;
            assert_eq!(a.at(t).to_bits(), b.at(t).to_bits(), "t = {t}");
            assert_eq!(a.rate(t).to_bits(), b.rate(t).to_bits(), "t = {t}");
            if a.at(t).to_bits() != c.at(t).to_bits() {
                differ += 1;
            }
        }
        assert!(
            differ > 19_900,
            "another seed should give another wind ({differ} differ)"
        );
        let clone = a.clone();
        assert!(Arc::ptr_eq(&clone.coefficients, &a.coefficients));
    }

    #[test]
    fn the_standard_deviation_is_i_v0_and_the_mean_zero() {
        for (v0, intensity) in [(12.0, 0.15), (5.0, 0.25)] {
            let turbulence = Turbulence::new(intensity, v0, 2024);
            let sigma = intensity * v0;
            assert_eq!(turbulence.sigma(), sigma);
            let (mean, std) = mean_and_std(&record(&turbulence, 0.1));
            let rates: Vec<f64> = (0..36_000)
                .map(|i| turbulence.rate(i as f64 * 0.1))
                .collect();
            println!(
                "V0 = {v0}, I = {intensity}: rate std = {:.3} σ/s",
                mean_and_std(&rates).1 / sigma
            );
            println!(
                "V0 = {v0}, I = {intensity}: std/σ = {:.6}, mean/σ = {:.2e}",
                std / sigma,
                mean / sigma
            );
            assert!((std / sigma - 1.0).abs() < 0.05, "std {std} for σ {sigma}");
            assert!(mean.abs() < 0.05 * sigma, "mean {mean} for σ {sigma}");
        }
    }

    #[test]
    fn the_samples_carry_exactly_the_variance_and_the_fft_matches_the_sum() {
        let (sigma, v0, seed) = (1.8, 12.0, 99);
        let x = synthesise(sigma, v0, seed).unwrap();
        let n = x.len() as f64;
        let mean = x.iter().sum::<f64>() / n;
        let var = x.iter().map(|v| v * v).sum::<f64>() / n;
        assert!(mean.abs() < 1e-12 * sigma, "mean {mean}");
        assert!(
            (var / (sigma * sigma) - 1.0).abs() < 1e-12,
            "variance {var}"
        );
        let a = amplitudes(sigma, v0).unwrap();
        assert!((a.iter().map(|a| a * a / 2.0).sum::<f64>() / (sigma * sigma) - 1.0).abs() < 1e-13);
        // x_n = Σ a_k cos(2π k n/N + θ_k), summed directly at a few n.
        let mut phases = SplitMix64(seed);
        let theta: Vec<f64> = (1..a.len())
            .map(|_| std::f64::consts::TAU * phases.next_unit())
            .collect();
        for index in [0usize, 1, 777, 32_768, 65_535] {
            let direct: f64 = (1..a.len())
                .map(|k| {
                    let arg = std::f64::consts::TAU * ((k * index) % TURBULENCE_SAMPLES) as f64 / n;
                    a[k] * (arg + theta[k - 1]).cos()
                })
                .sum();
            assert!(
                (direct - x[index]).abs() < 1e-11 * sigma,
                "n = {index}: {direct} vs {}",
                x[index]
            );
        }
        // The spline interpolates them.
        let turbulence = Turbulence::new(0.15, v0, seed);
        let dt = turbulence.sample_interval();
        for index in (0..TURBULENCE_SAMPLES).step_by(997) {
            let at = turbulence.at(index as f64 * dt);
            assert!(
                (at - x[index]).abs() < 1e-12 * sigma,
                "n = {index}: {at} vs {}",
                x[index]
            );
        }
    }

    #[test]
    fn welch_is_normalised_on_white_noise() {
        let (fs, count, variance): (f64, usize, f64) = (10.0, 36_000, 4.0);
        let mut noise = SplitMix64(5);
        let half_width = (3.0 * variance).sqrt();
        let x: Vec<f64> = (0..count)
            .map(|_| half_width * (2.0 * noise.next_unit() - 1.0))
            .collect();
        let (_, std) = mean_and_std(&x);
        let segment = 1 << 13;
        let density = welch(&x, fs, segment, segment / 2, false);
        let df = fs / segment as f64;
        let total: f64 = density.iter().sum::<f64>() * df;
        let level = density[1..segment / 2].iter().sum::<f64>() / (segment / 2 - 1) as f64;
        println!(
            "white noise: ΣSΔf/var = {:.4}, level/(2var/fs) = {:.4}",
            total / (std * std),
            level * fs / (2.0 * std * std)
        );
        assert!(
            (total / (std * std) - 1.0).abs() < 0.03,
            "Σ S Δf = {total} for {}",
            std * std
        );
        assert!(
            (level * fs / (2.0 * variance) - 1.0).abs() < 0.03,
            "level {level}"
        );
    }

    #[test]
    fn the_spectrum_is_kaimal_s() {
        // One hour of `at` at 0.1 s, Hann segments of 2^13 samples (819.2 s).
        // The asserted estimate takes its segments every 2000 samples (76 %
        // overlap) round the periodic hour: offsets evenly spread over the
        // period make the cross terms between harmonics up to 18 apart
        // (4 bins) average out, so the estimate is the Kaimal spectrum seen
        // through the window, not a random draw; the plain 50 % Welch on the
        // same hour has only ~7 segments, a ±35 % scatter in the lowest
        // bands, and is printed and held to a looser bound.
        let (fs, segment) = (10.0, 1 << 13);
        for (v0, intensity, seed) in [(12.0, 0.15, 1), (5.0, 0.25, 2)] {
            let turbulence = Turbulence::new(intensity, v0, seed);
            let sigma = intensity * v0;
            let x = record(&turbulence, 1.0 / fs);
            let circular = band_ratios(&welch(&x, fs, segment, 2000, true), fs, segment, sigma, v0);
            let plain = band_ratios(
                &welch(&x, fs, segment, segment / 2, false),
                fs,
                segment,
                sigma,
                v0,
            );
            let worst = |r: &[f64]| {
                r.iter().copied().fold(1.0, |w: f64, r| {
                    if (r - 1.0).abs() > (w - 1.0).abs() {
                        r
                    } else {
                        w
                    }
                })
            };
            println!(
                "V0 = {v0}, I = {intensity}: bands {:?}",
                circular
                    .iter()
                    .map(|r| format!("{r:.3}"))
                    .collect::<Vec<_>>()
            );
            println!(
                "V0 = {v0}, I = {intensity}: worst band ratio {:.4} (circular, 76 % overlap), {:.4} (plain 50 %)",
                worst(&circular),
                worst(&plain)
            );
            assert_eq!(circular.len(), 16);
            for r in &circular {
                assert!((r - 1.0).abs() < 0.2, "band ratio {r}");
            }
            for r in &plain {
                assert!((r - 1.0).abs() < 0.6, "plain Welch band ratio {r}");
            }
        }
    }

    #[test]
    fn the_gust_is_one_minus_cosine() {
        let (peak, start, duration) = (6.0, 10.0, 8.0);
        assert_eq!(gust(start - 1e-9, peak, start, duration), 0.0);
        assert_eq!(gust(0.0, peak, start, duration), 0.0);
        assert_eq!(gust(start + duration + 1e-9, peak, start, duration), 0.0);
        assert_eq!(gust(1e6, peak, start, duration), 0.0);
        assert_eq!(gust(start + duration / 2.0, peak, start, duration), peak);
        assert!((gust(start + duration / 4.0, peak, start, duration) - peak / 2.0).abs() < 1e-12);
        for edge in [start, start + duration] {
            for side in [-1e-7, 0.0, 1e-7] {
                assert!(
                    gust(edge + side, peak, start, duration).abs() < 1e-12,
                    "at {}",
                    edge + side
                );
            }
        }
        assert_eq!(gust(12.0, peak, start, 0.0), 0.0);
        assert_eq!(gust(12.0, 0.0, start, duration), 0.0);
        assert_eq!(gust(f64::NAN, peak, start, duration), 0.0);
    }

    #[test]
    fn a_golden_value_pins_the_wind_on_every_platform() {
        // What libm's pure-Rust sin/cos/cbrt and IEEE basic arithmetic give
        // on every platform: computed once on x86-64 Linux, and the same bits
        // came out of a wasm32-unknown-unknown build run in Node (V8), at
        // opt-level 0, 3 and "s" alike. A change here means the wind of a
        // saved scenario changed.
        let turbulence = Turbulence::new(0.15, 12.0, 42);
        let value = turbulence.at(123.456);
        println!(
            "golden: at(123.456) = {value:.17e} (bits {:#018x})",
            value.to_bits()
        );
        assert_eq!(value.to_bits(), GOLDEN_BITS, "{value:.17e}");
    }

    const GOLDEN_BITS: u64 = 0xbfa7_5806_c4c8_f5a1; // -4.55934634414731990e-2

    /// d²/dt² of the interpolant at t, m/s³.
    fn acceleration(turbulence: &Turbulence, t: f64) -> f64 {
        let (c, s) = turbulence.interval(t);
        let (_, _, q, d) = cubic(c);
        (2.0 * q + 6.0 * d * s) * turbulence.samples_per_second * turbulence.samples_per_second
    }

    #[test]
    fn the_interpolant_is_continuous_across_samples() {
        let turbulence = Turbulence::new(0.15, 12.0, 3);
        let c = &turbulence.coefficients;
        let piece = |n: usize| {
            let (a, b, q, d) = cubic([c[n], c[n + 1], c[n + 2], c[n + 3]]);
            (a, b, q, d)
        };
        let scale = turbulence.sigma();
        for n in (0..TURBULENCE_SAMPLES)
            .step_by(331)
            .chain([TURBULENCE_SAMPLES - 1])
        {
            let (a, b, q, d) = piece(n);
            let (a1, b1, q1, _) = piece((n + 1) % TURBULENCE_SAMPLES);
            // Value, slope and curvature at the end of n = at the start of n + 1.
            assert!((a + b + q + d - a1).abs() < 1e-12 * scale, "value at {n}");
            assert!(
                (b + 2.0 * q + 3.0 * d - b1).abs() < 1e-12 * scale,
                "slope at {n}"
            );
            assert!(
                (2.0 * q + 6.0 * d - 2.0 * q1).abs() < 1e-11 * scale,
                "curvature at {n}"
            );
        }
        // Through the public functions, straddling sample boundaries.
        let dt = turbulence.sample_interval();
        for n in [1usize, 100, 4095, 65_535, 65_536, 70_000] {
            let t = n as f64 * dt;
            let h = 1e-10 * t.max(1.0);
            let (lo, hi) = (turbulence.at(t - h), turbulence.at(t + h));
            let slope = turbulence.rate(t);
            // Up to the rounding of t ± h itself (a few ulp of t at the slope).
            let rounding = 8.0 * f64::EPSILON * t * slope.abs();
            assert!(
                (hi - lo - 2.0 * h * slope).abs() < 1e-12 * scale + rounding,
                "value at n = {n}"
            );
            // The rate moves by 2h × its own (continuous) derivative.
            let (rlo, rhi) = (turbulence.rate(t - h), turbulence.rate(t + h));
            let change = 2.0 * h * acceleration(&turbulence, t);
            let rate_scale = scale * turbulence.samples_per_second;
            assert!(
                (rhi - rlo - change).abs() < 1e-7 * rate_scale,
                "rate at n = {n}: {rlo} vs {rhi}"
            );
        }
        // The rate is the derivative of the speed.
        for t in [0.3, 17.01, 1234.5678, 3599.99] {
            let h = 1e-5;
            let numeric = (turbulence.at(t + h) - turbulence.at(t - h)) / (2.0 * h);
            assert!(
                (numeric - turbulence.rate(t)).abs() < 1e-6 * scale * 100.0,
                "rate at {t}"
            );
        }
        // Periodic, for negative times and past the hour too.
        for t in [0.0, 1.5, 600.25, 3599.9] {
            assert!((turbulence.at(t + P) - turbulence.at(t)).abs() < 1e-9 * scale);
            assert!((turbulence.at(t - P) - turbulence.at(t)).abs() < 1e-9 * scale);
        }
        assert!((turbulence.at(-1.0) - turbulence.at(P - 1.0)).abs() < 1e-9 * scale);
        // Finite everywhere, huge times included; no panic on non-finite.
        for t in [1e9, -1e12, 1e30, -1e300, f64::MAX, f64::MIN_POSITIVE] {
            assert!(
                turbulence.at(t).is_finite() && turbulence.rate(t).is_finite(),
                "t = {t}"
            );
        }
        assert!(turbulence.at(f64::NAN).is_nan());
        let _ = (
            turbulence.at(f64::INFINITY),
            turbulence.rate(f64::NEG_INFINITY),
        );
    }

    #[test]
    fn degenerate_inputs_give_the_zero_series() {
        for (intensity, v0) in [
            (0.0, 12.0),
            (-0.1, 12.0),
            (0.1, 0.0),
            (0.1, -3.0),
            (f64::NAN, 10.0),
            (1e300, 1e300),
            (0.1, 1e-310),
        ] {
            let turbulence = Turbulence::new(intensity, v0, 1);
            assert_eq!(turbulence.sigma(), 0.0, "I = {intensity}, V0 = {v0}");
            assert_eq!(turbulence.at(12.3), 0.0);
            assert_eq!(turbulence.rate(12.3), 0.0);
        }
        // Extreme but valid: finite.
        for (intensity, v0) in [(1e-300, 1.0), (0.2, 1e-290), (0.2, 1e290)] {
            let turbulence = Turbulence::new(intensity, v0, 1);
            assert!(
                turbulence.at(12.3).is_finite(),
                "I = {intensity}, V0 = {v0}"
            );
        }
        assert_eq!(kaimal(-1.0, 1.0, 10.0), 0.0);
    }

    #[test]
    fn kaimal_integrates_to_the_variance() {
        // ∫ S df over f ≥ 0 = σ², numerically on a log grid.
        let (sigma, v0) = (1.8, 12.0);
        let mut integral = 0.0;
        let steps = 200_000;
        let (lo, hi): (f64, f64) = (1e-9, 1e9);
        let ratio = (hi / lo).ln() / steps as f64;
        for i in 0..steps {
            let f = lo * ((i as f64 + 0.5) * ratio).exp();
            integral += kaimal(f, sigma, v0) * f * ratio;
        }
        assert!(
            (integral / (sigma * sigma) - 1.0).abs() < 1e-3,
            "{integral}"
        );
    }
}
