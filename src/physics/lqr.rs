//! The LQR's design: the plant model of one axis, its zero-order-hold
//! discretisation at the control period, and the discrete Riccati equation.
//! Pure numbers: no simulation.
//!
//! **The plant** (PHYSICS.md, "sensors and feedback"): the paper's linear
//! boom-frame model (eq 15) with the boom at rest (φ̇ = 0, where a stop is
//! settled) and the tip's acceleration u as the input. In the *lag*
//! coordinate λ (the hook's or payload's horizontal offset from the tip,
//! counted against the tip's direction of travel: λ = x1 for the slew, where
//! u = R φ̈, and λ = −y1 for the trolley, where u = R̈) both axes read
//!
//! ```text
//! s̈ = u,   λ̈ = −(g/l) λ + u
//! ```
//!
//! with s the tip's offset from the planned motion (m). With a hook block
//! (mass m_h on the cable l, the payload m on the rigging l_r, r = m/m_h)
//! the linearised double pendulum, hook λ_h and payload λ_p:
//!
//! ```text
//! λ̈_h = u − (1 + r)(g/l) λ_h + r (g/l_r)(λ_p − λ_h)
//! λ̈_p = u − (g/l_r)(λ_p − λ_h)
//! ```
//!
//! (at u = 0 its modes are PHYSICS.md's ω₁, ω₂). The state is z = [s, ṡ,
//! λ, λ̇] or [s, ṡ, λ_h, λ̇_h, λ_p, λ̇_p]; the law u_k = −K z_k is held over
//! each control period (zero-order hold), K from the discrete algebraic
//! Riccati equation solved by the structure-preserving doubling algorithm.

/// A small dense matrix, row-major, n × m.
#[derive(Debug, Clone, PartialEq)]
pub struct Mat {
    pub rows: usize,
    pub cols: usize,
    pub data: Vec<f64>,
}

impl Mat {
    /// Zeros.
    pub fn zeros(rows: usize, cols: usize) -> Self {
        Mat {
            rows,
            cols,
            data: vec![0.0; rows * cols],
        }
    }

    /// The identity, n × n.
    pub fn eye(n: usize) -> Self {
        let mut m = Mat::zeros(n, n);
        for i in 0..n {
            m[(i, i)] = 1.0;
        }
        m
    }

    /// A diagonal matrix.
    pub fn diag(d: &[f64]) -> Self {
        let mut m = Mat::zeros(d.len(), d.len());
        for (i, v) in d.iter().enumerate() {
            m[(i, i)] = *v;
        }
        m
    }

    /// The transpose.
    pub fn t(&self) -> Mat {
        let mut m = Mat::zeros(self.cols, self.rows);
        for i in 0..self.rows {
            for j in 0..self.cols {
                m[(j, i)] = self[(i, j)];
            }
        }
        m
    }

    /// self · other.
    pub fn mul(&self, other: &Mat) -> Mat {
        assert_eq!(self.cols, other.rows);
        let mut m = Mat::zeros(self.rows, other.cols);
        // The designs' widths with the product's row held in registers.
        match other.cols {
            0 => {}
            2 => self.mul_into::<2>(other, &mut m),
            4 => self.mul_into::<4>(other, &mut m),
            6 => self.mul_into::<6>(other, &mut m),
            8 => self.mul_into::<8>(other, &mut m),
            10 => self.mul_into::<10>(other, &mut m),
            _ => self.mul_rows(other, &mut m),
        }
        m
    }

    /// [`Mat::mul`] into the zeros `m`, row by row over slices (row i of
    /// the product is Σ_k a_ik · row k of `other`, the k in order; a zero
    /// a_ik skipped).
    fn mul_rows(&self, other: &Mat, m: &mut Mat) {
        let n = other.cols;
        for (row, a_row) in m
            .data
            .chunks_exact_mut(n)
            .zip(self.data.chunks_exact(self.cols.max(1)))
        {
            for (&a, b_row) in a_row.iter().zip(other.data.chunks_exact(n)) {
                if a == 0.0 {
                    continue;
                }
                for (x, &b) in row.iter_mut().zip(b_row) {
                    *x += a * b;
                }
            }
        }
    }

    /// [`Mat::mul_rows`] for `other` N wide: each row of the product summed
    /// in an array of N (the same sums in the same order, so the same
    /// bits), which the compiler keeps in registers.
    fn mul_into<const N: usize>(&self, other: &Mat, m: &mut Mat) {
        debug_assert_eq!(other.cols, N);
        for (row, a_row) in m
            .data
            .chunks_exact_mut(N)
            .zip(self.data.chunks_exact(self.cols.max(1)))
        {
            let mut sum = [0.0; N];
            for (&a, b_row) in a_row.iter().zip(other.data.chunks_exact(N)) {
                if a == 0.0 {
                    continue;
                }
                for (x, &b) in sum.iter_mut().zip(b_row) {
                    *x += a * b;
                }
            }
            row.copy_from_slice(&sum);
        }
    }

    /// self + s · other.
    pub fn add(&self, s: f64, other: &Mat) -> Mat {
        let mut m = self.clone();
        for (a, b) in m.data.iter_mut().zip(&other.data) {
            *a += s * b;
        }
        m
    }

    /// self · s.
    pub fn scale(&self, s: f64) -> Mat {
        let mut m = self.clone();
        m.data.iter_mut().for_each(|a| *a *= s);
        m
    }

    /// The largest |entry|.
    pub fn max_abs(&self) -> f64 {
        self.data.iter().fold(0.0, |m, a| m.max(a.abs()))
    }

    /// The inverse (`None` when singular): [`Mat::solve`] of the identity.
    pub fn inverse(&self) -> Option<Mat> {
        self.solve(&Mat::eye(self.rows))
    }

    /// self⁻¹ · rhs, by Gauss–Jordan elimination with partial pivoting on
    /// the rows of [self | rhs], one row operation a slice (`None` when
    /// self is singular).
    pub fn solve(&self, rhs: &Mat) -> Option<Mat> {
        let (n, m) = (self.rows, rhs.cols);
        assert_eq!(self.cols, n);
        assert_eq!(rhs.rows, n);
        let w = n + m;
        let mut aug = vec![0.0; n * w];
        for (row, (a, b)) in aug.chunks_exact_mut(w.max(1)).zip(
            self.data
                .chunks_exact(n.max(1))
                .zip(rhs.data.chunks_exact(m.max(1))),
        ) {
            row[..n].copy_from_slice(a);
            row[n..].copy_from_slice(b);
        }
        for c in 0..n {
            let p =
                (c..n).max_by(|&i, &j| aug[i * w + c].abs().total_cmp(&aug[j * w + c].abs()))?;
            let pivot = aug[p * w + c];
            if pivot == 0.0 || !pivot.is_finite() {
                return None;
            }
            for j in c..w {
                aug.swap(c * w + j, p * w + j);
            }
            let d = 1.0 / pivot;
            // The columns left of c are zero in every row but their own.
            aug[c * w + c..(c + 1) * w].iter_mut().for_each(|x| *x *= d);
            let (before, rest) = aug.split_at_mut(c * w);
            let (pivot_row, after) = rest.split_at_mut(w);
            let pivot_row = &pivot_row[c..];
            for row in before.chunks_exact_mut(w).chain(after.chunks_exact_mut(w)) {
                let f = row[c];
                if f != 0.0 {
                    for (x, &y) in row[c..].iter_mut().zip(pivot_row) {
                        *x -= f * y;
                    }
                }
            }
        }
        let mut out = Mat::zeros(n, m);
        for (row, a) in out
            .data
            .chunks_exact_mut(m.max(1))
            .zip(aug.chunks_exact(w.max(1)))
        {
            row.copy_from_slice(&a[n..]);
        }
        Some(out)
    }

    /// The columns `from..to` of self.
    pub fn columns(&self, from: usize, to: usize) -> Mat {
        let mut out = Mat::zeros(self.rows, to - from);
        for (row, a) in out
            .data
            .chunks_exact_mut((to - from).max(1))
            .zip(self.data.chunks_exact(self.cols.max(1)))
        {
            row.copy_from_slice(&a[from..to]);
        }
        out
    }

    /// [self | other], side by side.
    pub fn beside(&self, other: &Mat) -> Mat {
        assert_eq!(self.rows, other.rows);
        let w = self.cols + other.cols;
        let mut out = Mat::zeros(self.rows, w);
        for (row, (a, b)) in out.data.chunks_exact_mut(w.max(1)).zip(
            self.data
                .chunks_exact(self.cols.max(1))
                .zip(other.data.chunks_exact(other.cols.max(1))),
        ) {
            row[..self.cols].copy_from_slice(a);
            row[self.cols..].copy_from_slice(b);
        }
        out
    }

    /// The matrix exponential e^self, by scaling and squaring of a
    /// degree-16 Taylor polynomial (the small, well-scaled matrices here).
    pub fn expm(&self) -> Mat {
        let norm = self.max_abs() * self.rows as f64;
        let squarings = if norm > 0.5 {
            (norm / 0.5).log2().ceil() as i32
        } else {
            0
        };
        let a = self.scale(0.5f64.powi(squarings));
        let mut term = Mat::eye(self.rows);
        let mut sum = Mat::eye(self.rows);
        for k in 1..=16 {
            term = term.mul(&a).scale(1.0 / k as f64);
            sum = sum.add(1.0, &term);
        }
        for _ in 0..squarings {
            sum = sum.mul(&sum);
        }
        sum
    }
}

impl std::ops::Index<(usize, usize)> for Mat {
    type Output = f64;
    fn index(&self, (i, j): (usize, usize)) -> &f64 {
        &self.data[i * self.cols + j]
    }
}

impl std::ops::IndexMut<(usize, usize)> for Mat {
    fn index_mut(&mut self, (i, j): (usize, usize)) -> &mut f64 {
        &mut self.data[i * self.cols + j]
    }
}

/// The hook block as the design sees it: r = m/m_h and the rigging l_r, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HookModel {
    pub ratio: f64,
    pub rigging: f64,
}

/// The continuous plant (A, B) of one axis for a cable of `length` (m)
/// under `gravity` (m/s²), with a hook block or without.
pub fn plant(gravity: f64, length: f64, hook: Option<HookModel>) -> (Mat, Mat) {
    match hook {
        None => {
            let mut a = Mat::zeros(4, 4);
            a[(0, 1)] = 1.0;
            a[(2, 3)] = 1.0;
            a[(3, 2)] = -gravity / length;
            let b = Mat {
                rows: 4,
                cols: 1,
                data: vec![0.0, 1.0, 0.0, 1.0],
            };
            (a, b)
        }
        Some(h) => {
            let (r, lr) = (h.ratio, h.rigging);
            let mut a = Mat::zeros(6, 6);
            a[(0, 1)] = 1.0;
            a[(2, 3)] = 1.0;
            a[(4, 5)] = 1.0;
            a[(3, 2)] = -(1.0 + r) * gravity / length - r * gravity / lr;
            a[(3, 4)] = r * gravity / lr;
            a[(5, 2)] = gravity / lr;
            a[(5, 4)] = -gravity / lr;
            let b = Mat {
                rows: 6,
                cols: 1,
                data: vec![0.0, 1.0, 0.0, 1.0, 0.0, 1.0],
            };
            (a, b)
        }
    }
}

/// The coupled plant of both axes while the boom turns at `rate` φ̇
/// (rad/s): eq 15 in the lag coordinates, λ_x = x1 and λ_y = −y1 (the
/// centrifugal φ̇² R, a constant, goes into the equilibrium),
///
/// ```text
/// λ̈_x = (φ̇² − g/l) λ_x − 2 φ̇ λ̇_y + u_x,   λ̈_y = (φ̇² − g/l) λ_y + 2 φ̇ λ̇_x + u_y,
/// ```
///
/// with the tip offsets s̈_x = u_x (slew, R φ̈) and s̈_y = u_y (trolley, R̈).
/// The state is [s_x, ṡ_x, λ_x, λ̇_x, s_y, ṡ_y, λ_y, λ̇_y]; at φ̇ = 0 it is
/// two copies of [`plant`]'s.
pub fn plant_coupled(gravity: f64, length: f64, rate: f64) -> (Mat, Mat) {
    let mut a = Mat::zeros(8, 8);
    let mut b = Mat::zeros(8, 2);
    let stiffness = rate * rate - gravity / length;
    for (axis, o) in [0usize, 4].into_iter().enumerate() {
        a[(o, o + 1)] = 1.0;
        a[(o + 2, o + 3)] = 1.0;
        a[(o + 3, o + 2)] = stiffness;
        b[(o + 1, axis)] = 1.0;
        b[(o + 3, axis)] = 1.0;
    }
    a[(3, 7)] = -2.0 * rate;
    a[(7, 3)] = 2.0 * rate;
    (a, b)
}

/// The zero-order-hold discretisation of (A, B) over `period` (s):
/// e^{[A B; 0 0] T} = [A_d B_d; 0 I].
pub fn discretize(a: &Mat, b: &Mat, period: f64) -> (Mat, Mat) {
    let (n, m) = (a.rows, b.cols);
    let mut aug = Mat::zeros(n + m, n + m);
    for i in 0..n {
        for j in 0..n {
            aug[(i, j)] = a[(i, j)] * period;
        }
        for j in 0..m {
            aug[(i, n + j)] = b[(i, j)] * period;
        }
    }
    let e = aug.expm();
    let mut ad = Mat::zeros(n, n);
    let mut bd = Mat::zeros(n, m);
    for i in 0..n {
        for j in 0..n {
            ad[(i, j)] = e[(i, j)];
        }
        for j in 0..m {
            bd[(i, j)] = e[(i, n + j)];
        }
    }
    (ad, bd)
}

/// A discrete LQR: the gain K (u = −K z), the Riccati solution P (the cost
/// to go from z is zᵀ P z) and the closed loop A_d − B_d K.
#[derive(Debug, Clone, PartialEq)]
pub struct Design {
    pub gain: Mat,
    pub cost: Mat,
    pub closed_loop: Mat,
}

/// Solves the discrete algebraic Riccati equation P = Q + AᵀPA −
/// AᵀPB (R + BᵀPB)⁻¹ BᵀPA by the structure-preserving doubling algorithm
/// (A_{k+1} = A_k (I + G_k H_k)⁻¹ A_k, G_{k+1} = G_k + A_k (I + G_k H_k)⁻¹
/// G_k A_kᵀ, H_{k+1} = H_k + A_kᵀ H_k (I + G_k H_k)⁻¹ A_k, from A, B R⁻¹ Bᵀ,
/// Q; H → P quadratically), then K = (R + BᵀPB)⁻¹ BᵀPA. `None` when it
/// does not converge (an undetectable or unstabilisable plant).
pub fn dlqr(ad: &Mat, bd: &Mat, q: &Mat, r: &Mat) -> Option<Design> {
    let n = ad.rows;
    let r_inv = r.inverse()?;
    let mut a = ad.clone();
    let mut g = bd.mul(&r_inv).mul(&bd.t());
    let mut h = q.clone();
    let eye = Mat::eye(n);
    for _ in 0..100 {
        // (I + G H)⁻¹ [A | G], one elimination for both.
        let solved = eye.add(1.0, &g.mul(&h)).solve(&a.beside(&g))?;
        let (wa, wg) = (solved.columns(0, n), solved.columns(n, 2 * n));
        let at = a.t();
        let h_next = h.add(1.0, &at.mul(&h).mul(&wa));
        let g_next = g.add(1.0, &a.mul(&wg).mul(&at));
        a = a.mul(&wa);
        let change = h_next.add(-1.0, &h).max_abs();
        h = h_next;
        g = g_next;
        if !h.max_abs().is_finite() {
            return None;
        }
        if change <= 1e-14 * h.max_abs() {
            let p = h;
            let btp = bd.t().mul(&p);
            let gain = r.add(1.0, &btp.mul(bd)).solve(&btp.mul(ad))?;
            let closed_loop = ad.add(-1.0, &bd.mul(&gain));
            return Some(Design {
                gain,
                cost: p,
                closed_loop,
            });
        }
    }
    None
}

/// The design weights of one axis, by Bryson's rule: each state's and
/// the input's largest acceptable value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Weights {
    /// The tip's offset from the planned motion, m.
    pub offset: f64,
    /// The sway (each body's lag), m.
    pub sway: f64,
    /// The input: the axis's acceleration limit at the tip, m/s².
    pub accel: f64,
    /// The payload's own displacement s − λ from where the plan has it, m
    /// (infinite: not weighted).
    pub payload: f64,
}

/// The LQR of one axis for a cable of `length` (m) under `gravity`, a hook
/// block or none, at the control `period` (s), with `weights`:
/// Q = diag(1/s², 0, 1/λ², 1/(kλ)², …) + (s − λ_p)²/payload², R = 1/u².
pub fn design(
    gravity: f64,
    length: f64,
    hook: Option<HookModel>,
    period: f64,
    weights: Weights,
) -> Option<Design> {
    let (a, b) = plant(gravity, length, hook);
    let (ad, bd) = discretize(&a, &b, period);
    let k = (gravity / length).sqrt();
    let sway = 1.0 / (weights.sway * weights.sway);
    let rate = 1.0 / (k * k * weights.sway * weights.sway);
    let mut q = vec![1.0 / (weights.offset * weights.offset), 0.0, sway, rate];
    if hook.is_some() {
        // The payload is what must settle; the hook is weighted a tenth.
        q[2] *= 0.1;
        q[3] *= 0.1;
        q.extend([sway, rate]);
    }
    let r = Mat::diag(&[1.0 / (weights.accel * weights.accel)]);
    let mut q = Mat::diag(&q);
    // (s − λ_p)² / payload², λ_p the payload's lag.
    let (p, c) = (
        if hook.is_some() { 4 } else { 2 },
        (weights.payload * weights.payload).recip(),
    );
    q[(0, 0)] += c;
    q[(p, p)] += c;
    q[(0, p)] -= c;
    q[(p, 0)] -= c;
    dlqr(&ad, &bd, &q, &r)
}

/// The LQR of both axes at once on [`plant_coupled`] at slew rate `rate`
/// (rad/s), with each axis's `weights` (slew, trolley): Q and R as
/// [`design`]'s, per axis.
pub fn design_coupled(
    gravity: f64,
    length: f64,
    rate: f64,
    period: f64,
    weights: [Weights; 2],
) -> Option<Design> {
    let (a, b) = plant_coupled(gravity, length, rate);
    let (ad, bd) = discretize(&a, &b, period);
    let k = (gravity / length).sqrt();
    let mut q = Vec::new();
    let mut r = Vec::new();
    for w in weights {
        q.extend([
            1.0 / (w.offset * w.offset),
            0.0,
            1.0 / (w.sway * w.sway),
            1.0 / (k * k * w.sway * w.sway),
        ]);
        r.push(1.0 / (w.accel * w.accel));
    }
    let mut q = Mat::diag(&q);
    for (axis, w) in weights.iter().enumerate() {
        // (s − λ)² / payload²: on s, on λ and their cross term.
        let (o, c) = (4 * axis, (w.payload * w.payload).recip());
        q[(o, o)] += c;
        q[(o + 2, o + 2)] += c;
        q[(o, o + 2)] -= c;
        q[(o + 2, o)] -= c;
    }
    dlqr(&ad, &bd, &q, &Mat::diag(&r))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_exponential_of_a_rotation_is_its_cosine_and_sine() {
        let mut a = Mat::zeros(2, 2);
        a[(0, 1)] = 3.0;
        a[(1, 0)] = -3.0;
        let e = a.expm();
        assert!((e[(0, 0)] - 3f64.cos()).abs() < 1e-13);
        assert!((e[(0, 1)] - 3f64.sin()).abs() < 1e-13);
    }

    #[test]
    fn a_solve_needing_pivots_gives_back_its_right_side() {
        // A zero on the diagonal (a pivot must come from below), 3 × 3,
        // with two right sides; and a singular matrix.
        let mut a = Mat::zeros(3, 3);
        a.data = vec![0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 4.0, -1.0, 3.0];
        let mut b = Mat::zeros(3, 2);
        b.data = vec![1.0, 0.0, 2.0, -1.0, 0.5, 3.0];
        let x = a.solve(&b).expect("regular");
        let back = a.mul(&x);
        for (got, want) in back.data.iter().zip(&b.data) {
            assert!((got - want).abs() < 1e-14, "{got} against {want}");
        }
        let inverse = a.inverse().expect("regular");
        assert!(a.mul(&inverse).add(-1.0, &Mat::eye(3)).max_abs() < 1e-15);
        let mut singular = a.clone();
        singular.data[6..].copy_from_slice(&[1.0, 3.0, 1.0]); // row 0 + row 1
        assert!(singular.solve(&b).is_none());
        assert_eq!(a.beside(&b).columns(3, 5), b);
    }

    #[test]
    fn a_double_integrator_discretises_to_its_closed_form() {
        let (a, b) = plant(9.81, 1e12, None);
        let (ad, bd) = discretize(&a, &b, 0.1);
        assert!((ad[(0, 1)] - 0.1).abs() < 1e-15);
        assert!((bd[(0, 0)] - 0.005).abs() < 1e-15 && (bd[(1, 0)] - 0.1).abs() < 1e-15);
    }

    #[test]
    fn the_riccati_solution_satisfies_its_equation() {
        for hook in [
            None,
            Some(HookModel {
                ratio: 10.0,
                rigging: 4.0,
            }),
        ] {
            let w = Weights {
                offset: 0.5,
                sway: 0.05,
                accel: 0.5,
                payload: f64::INFINITY,
            };
            let d = design(9.81, 30.0, hook, 0.05, w).unwrap();
            let (a, b) = plant(9.81, 30.0, hook);
            let (ad, bd) = discretize(&a, &b, 0.05);
            let n = ad.rows;
            let k = (9.81f64 / 30.0).sqrt();
            let mut q = vec![4.0, 0.0, 400.0, 400.0 / (k * k)];
            if hook.is_some() {
                q[2] *= 0.1;
                q[3] *= 0.1;
                q.extend([400.0, 400.0 / (k * k)]);
            }
            let q = Mat::diag(&q);
            let r = Mat::diag(&[4.0]);
            let p = &d.cost;
            let btp = bd.t().mul(p);
            let s = r.add(1.0, &btp.mul(&bd)).inverse().unwrap();
            let rhs = q
                .add(1.0, &ad.t().mul(p).mul(&ad))
                .add(-1.0, &ad.t().mul(&p.mul(&bd)).mul(&s).mul(&btp).mul(&ad));
            assert!(rhs.add(-1.0, p).max_abs() < 1e-9 * p.max_abs(), "n = {n}");
        }
    }

    /// The closed loop of the design is stable, and running it from any
    /// state costs exactly what the design says: Σ (zᵀQz + uᵀRu) = z₀ᵀ P z₀.
    #[test]
    fn the_closed_loop_is_stable_and_costs_what_it_was_designed_to() {
        let w = |accel| Weights {
            offset: 1.0,
            sway: 0.2,
            accel,
            payload: f64::INFINITY,
        };
        for rate in [0.0, 0.1] {
            let d = design_coupled(9.81, 30.0, rate, 0.05, [w(0.5), w(1.2)]).unwrap();
            let (a, b) = plant_coupled(9.81, 30.0, rate);
            let (ad, bd) = discretize(&a, &b, 0.05);
            assert!(
                d.closed_loop
                    .add(-1.0, &ad.add(-1.0, &bd.mul(&d.gain)))
                    .max_abs()
                    < 1e-15
            );
            let k2 = 9.81 / 30.0;
            let q = Mat::diag(&[1.0, 0.0, 25.0, 25.0 / k2, 1.0, 0.0, 25.0, 25.0 / k2]);
            let r = Mat::diag(&[4.0, 1.0 / 1.44]);
            let mut z = Mat {
                rows: 8,
                cols: 1,
                data: vec![0.3, -0.1, 1.0, 0.2, -0.4, 0.0, 0.5, -0.3],
            };
            let predicted = z.t().mul(&d.cost).mul(&z).data[0];
            let mut cost = 0.0;
            for _ in 0..20_000 {
                let u = d.gain.mul(&z).scale(-1.0);
                cost += z.t().mul(&q).mul(&z).data[0] + u.t().mul(&r).mul(&u).data[0];
                z = d.closed_loop.mul(&z);
            }
            // Stable: the state has decayed to nothing after 1000 s.
            assert!(z.max_abs() < 1e-9, "rate {rate}: {:?}", z.data);
            assert!(
                (cost / predicted - 1.0).abs() < 1e-9,
                "{cost} against {predicted}"
            );
        }
    }
}
