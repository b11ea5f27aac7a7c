//! The 4-stage Gauss–Legendre collocation method (order 8, A-stable,
//! symmetric, symplectic): its tableau, the structure-of-arrays values at
//! its nodes the steps compute with ([`Nodes`]), and the predictor that
//! starts a step's stage iteration from the last steps' stage derivatives
//! ([`Predictor`]). Pure numerics: no crane here.
//!
//! Symplectic Runge–Kutta methods conserve every quadratic invariant of the
//! ODE exactly (Cooper 1987); the models rely on it for the cable length.

// Stage arithmetic: one index runs over several arrays at once (nodes,
// components, tableau rows), as the formulas are written.
#![allow(clippy::needless_range_loop)]

use super::linalg::{Complex, ComplexLu};
use glam::DVec3;

/// Stages of the Gauss–Legendre method.
pub const S: usize = 4;

/// `[f(0), f(1), f(2), f(3)]`: one value a node, built in place
/// (`std::array::from_fn`'s closure is not always inlined, and the step's
/// node values are built in its hottest code).
#[inline(always)]
pub fn at_nodes<T>(mut f: impl FnMut(usize) -> T) -> [T; S] {
    [f(0), f(1), f(2), f(3)]
}
// Its Butcher tableau. The nodes c are the roots of the shifted Legendre
// polynomial P4(2c − 1), c = (1 ± √(3/7 ∓ (2/7)√(6/5)))/2; a_ij = ∫₀^{c_i} L_j
// and b_j = ∫₀¹ L_j, with L_j the Lagrange basis over c. Computed in 40-digit
// arithmetic and rounded to the nearest f64; `tests::tableau_has_order_8`
// checks them.
pub const C: [f64; S] = [
    0.06943184420297371,
    0.33000947820757187,
    0.6699905217924281,
    0.9305681557970263,
];
pub const A: [[f64; S]; S] = [
    [
        0.08696371128436346,
        -0.026604180084998794,
        0.012627462689404725,
        -0.0035551496857956833,
    ],
    [
        0.18811811749986806,
        0.16303628871563652,
        -0.027880428602470895,
        0.006735500594538156,
    ],
    [
        0.16719192197418878,
        0.35395300603374397,
        0.16303628871563652,
        -0.014190694931141144,
    ],
    [
        0.1774825722545226,
        0.31344511474186837,
        0.35267675751627187,
        0.08696371128436346,
    ],
];
pub const B: [f64; S] = [
    0.17392742256872692,
    0.32607257743127305,
    0.32607257743127305,
    0.17392742256872692,
];

/// Values of one vector at the [`S`] nodes of a step, by component (`x[i]` is
/// the x component at node i), so that the stage arithmetic is plain loops
/// over the nodes.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Nodes {
    pub x: [f64; S],
    pub y: [f64; S],
    pub z: [f64; S],
}

impl Nodes {
    pub fn from_vecs(v: &[DVec3; S]) -> Self {
        Nodes {
            x: std::array::from_fn(|i| v[i].x),
            y: std::array::from_fn(|i| v[i].y),
            z: std::array::from_fn(|i| v[i].z),
        }
    }

    pub fn to_vecs(self) -> [DVec3; S] {
        std::array::from_fn(|i| DVec3::new(self.x[i], self.y[i], self.z[i]))
    }

    /// A driven boom's (φ, φ̇, integral) at the nodes.
    pub fn from_boom(b: &[[f64; 3]; S]) -> Self {
        Nodes {
            x: std::array::from_fn(|i| b[i][0]),
            y: std::array::from_fn(|i| b[i][1]),
            z: std::array::from_fn(|i| b[i][2]),
        }
    }

    pub fn to_boom(self) -> [[f64; 3]; S] {
        std::array::from_fn(|i| [self.x[i], self.y[i], self.z[i]])
    }

    pub fn splat(v: DVec3) -> Self {
        Nodes {
            x: [v.x; S],
            y: [v.y; S],
            z: [v.z; S],
        }
    }

    /// y0 + self at every node.
    #[inline(always)]
    pub fn offset(&self, y0: DVec3) -> Self {
        let mut out = *self;
        for i in 0..S {
            out.x[i] += y0.x;
            out.y[i] += y0.y;
            out.z[i] += y0.z;
        }
        out
    }

    /// The stage increments Z_i = h Σ_j a_ij f_j from the stage derivatives `self`.
    #[inline(always)]
    pub fn combine(&self, h: f64) -> Self {
        let mut out = Nodes::default();
        for (i, row) in A.iter().enumerate() {
            let [a0, a1, a2, a3] = row.map(|a| h * a);
            out.x[i] = a0 * self.x[0] + a1 * self.x[1] + a2 * self.x[2] + a3 * self.x[3];
            out.y[i] = a0 * self.y[0] + a1 * self.y[1] + a2 * self.y[2] + a3 * self.y[3];
            out.z[i] = a0 * self.z[0] + a1 * self.z[1] + a2 * self.z[2] + a3 * self.z[3];
        }
        out
    }

    /// Σ_i weights_i v_i.
    #[inline(always)]
    pub fn weighted_sum(&self, weights: &[f64; S]) -> DVec3 {
        let [b0, b1, b2, b3] = *weights;
        DVec3::new(
            b0 * self.x[0] + b1 * self.x[1] + b2 * self.x[2] + b3 * self.x[3],
            b0 * self.y[0] + b1 * self.y[1] + b2 * self.y[2] + b3 * self.y[3],
            b0 * self.z[0] + b1 * self.z[1] + b2 * self.z[2] + b3 * self.z[3],
        )
    }

    /// self × rhs at every node.
    #[inline(always)]
    pub fn cross_into(&self, rhs: &Nodes, out: &mut Nodes) {
        for i in 0..S {
            out.x[i] = self.y[i] * rhs.z[i] - self.z[i] * rhs.y[i];
            out.y[i] = self.z[i] * rhs.x[i] - self.x[i] * rhs.z[i];
            out.z[i] = self.x[i] * rhs.y[i] - self.y[i] * rhs.x[i];
        }
    }

    /// The largest |self − other| over nodes and components.
    #[inline(always)]
    pub fn max_abs_diff(&self, other: &Nodes) -> f64 {
        // Not `f64::max`, which spends instructions on NaN: a NaN here shows up
        // in the step's result, which is checked.
        let mut m: f64 = 0.0;
        for i in 0..S {
            for d in [
                self.x[i] - other.x[i],
                self.y[i] - other.y[i],
                self.z[i] - other.z[i],
            ] {
                let d = d.abs();
                m = if d > m { d } else { m };
            }
        }
        m
    }
}

/// The first guess for a step's stage increments: the stage derivatives of the
/// last two steps (when they had the same size) on the degree-7 polynomial
/// through their eight nodes, evaluated at the new step's nodes and turned into
/// increments, Z_i = h Σ_k a_ik f(1 + c_k). At the default step this starts the
/// iteration about 50× nearer its answer than f(t_i, y0) does, which saves one
/// or two sweeps. (Going a third step back made the 3-stage method's guess
/// worse: the stage values carry an error pattern of their own, step after
/// step, which a higher degree amplifies.)
#[derive(Debug, Clone)]
pub struct Predictor {
    /// Stage derivatives by block (cable, spin) and component: the older
    /// step's nodes, then the last step's.
    history: [[[f64; 2 * S]; 3]; 2],
    /// How many steps of size `h` `history` holds (0, 1 or 2).
    len: usize,
    /// Step size, s.
    h: f64,
    /// `weights[i][j]` = h Σ_k a_ik L_j(1 + c_k): the increment at node i from
    /// history node j (L_j the Lagrange basis over the nodes c − 1 and c, in
    /// units of h from the start of the last step).
    weights: [[f64; 2 * S]; S],
}

impl Default for Predictor {
    fn default() -> Self {
        Self::new()
    }
}

impl Predictor {
    /// No history yet.
    pub fn new() -> Self {
        Predictor {
            history: [[[0.0; 2 * S]; 3]; 2],
            len: 0,
            h: 0.0,
            weights: [[0.0; 2 * S]; S],
        }
    }

    /// Forgets the history (at a corner of the slewing motion, or a split step).
    pub fn reset(&mut self) {
        self.len = 0;
    }

    /// Whether `h` is this history's step size (the steps of one interval
    /// differ by round-off only).
    pub fn same_step(&self, h: f64) -> bool {
        (h - self.h).abs() <= 1e-6 * h
    }

    /// Records the stage derivatives of a step of size `h`.
    pub fn push(&mut self, h: f64, fu: &Nodes, fw: &Nodes) {
        if !self.same_step(h) {
            self.len = 0;
            self.h = h;
            self.weights = extrapolation_weights(h);
        }
        for (block, f) in self.history.iter_mut().zip([fu, fw]) {
            for (hist, new) in block.iter_mut().zip([&f.x, &f.y, &f.z]) {
                hist.copy_within(S..2 * S, 0);
                hist[S..2 * S].copy_from_slice(new);
            }
        }
        self.len = (self.len + 1).min(2);
    }

    /// (Z_u, Z_w) for a step of size `h`, if two steps of that size came before.
    #[inline(always)]
    pub fn guess(&self, h: f64) -> Option<(Nodes, Nodes)> {
        if self.len < 2 || !self.same_step(h) {
            return None;
        }
        let mut out = [Nodes::default(); 2];
        for (o, block) in out.iter_mut().zip(&self.history) {
            for (i, w) in self.weights.iter().enumerate() {
                let dot = |v: &[f64; 2 * S]| -> f64 { w.iter().zip(v).map(|(a, b)| a * b).sum() };
                o.x[i] = dot(&block[0]);
                o.y[i] = dot(&block[1]);
                o.z[i] = dot(&block[2]);
            }
        }
        Some((out[0], out[1]))
    }
}

/// See [`Predictor::weights`]: h times weights that depend on the tableau
/// only, computed once (a step cut short by a corner or a control instant
/// changes h, and the predictor asks again).
pub fn extrapolation_weights(h: f64) -> [[f64; 2 * S]; S] {
    static UNIT: std::sync::OnceLock<[[f64; 2 * S]; S]> = std::sync::OnceLock::new();
    let unit = UNIT.get_or_init(|| {
        unit_extrapolation(std::array::from_fn(|j| {
            if j < S {
                C[j] - 1.0
            } else {
                C[j - S]
            }
        }))
    });
    unit.map(|row| row.map(|w| h * w))
}

/// [`extrapolation_weights`] from the last step's nodes alone (the cubic
/// through them): the guess of the second step after a corner, whose
/// history has one step.
pub fn one_step_extrapolation_weights(h: f64) -> [[f64; S]; S] {
    static UNIT: std::sync::OnceLock<[[f64; S]; S]> = std::sync::OnceLock::new();
    let unit = UNIT.get_or_init(|| unit_extrapolation(C));
    unit.map(|row| row.map(|w| h * w))
}

/// The weights e_j that give the cubic through the last step's stage
/// derivatives at its end (the next step's start): p(t0 + h) = Σ_j e_j f_j.
/// At a corner, the old motion's rates continued to there.
pub fn one_step_end_weights() -> [f64; S] {
    static END: std::sync::OnceLock<[f64; S]> = std::sync::OnceLock::new();
    *END.get_or_init(|| std::array::from_fn(|j| lagrange(&C, j, 1.0)))
}

/// The j-th Lagrange basis polynomial through `nodes` at `x`.
fn lagrange(nodes: &[f64], j: usize, x: f64) -> f64 {
    (0..nodes.len())
        .filter(|&m| m != j)
        .map(|m| (x - nodes[m]) / (nodes[j] - nodes[m]))
        .product()
}

/// The weights w_ij, for a step of unit size, that turn stage derivatives
/// at `nodes` (step times, the last step on [0, 1]) into the next step's
/// increments Z_i = Σ_j w_ij f_j: the Lagrange polynomial through them,
/// integrated by the tableau (Σ_k a_ik p(1 + c_k)).
fn unit_extrapolation<const M: usize>(nodes: [f64; M]) -> [[f64; M]; S] {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            (0..S)
                .map(|k| A[i][k] * lagrange(&nodes, j, 1.0 + C[k]))
                .sum::<f64>()
        })
    })
}

/// The Gauss–Legendre matrix A diagonalised for the stage solver's Newton
/// systems (Hairer & Wanner, IV.8): A⁻¹ = T Γ T⁻¹ with Γ = diag(γ₀, γ̄₀,
/// γ₂, γ̄₂), the roots of det(I − γ A) = 1 − γ/2 + 3γ²/28 − γ³/84 +
/// γ⁴/1680 (the denominator of the stability function), two complex pairs.
/// The 4N × 4N system (I − h A ⊗ J) ΔZ = R then splits into two complex N ×
/// N systems (γ_k/h − J) V_k = (γ_k/h) (T⁻¹ R)_k, ΔZ = T V.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Diagonalised {
    /// γ₀ and γ₂ (positive imaginary parts; their conjugates are the others).
    pub gamma: [Complex; 2],
    /// Rows 0 and 2 of T⁻¹.
    pub t_inv: [[Complex; S]; 2],
    /// Columns 0 and 2 of T (columns 1 and 3 are their conjugates).
    pub t: [[Complex; S]; 2],
}

impl Diagonalised {
    /// [`Diagonalised::new`], computed once per process (every stage
    /// solver starts with it: a model made per episode would redo the root
    /// finding each time).
    pub fn shared() -> Self {
        static SHARED: std::sync::OnceLock<Diagonalised> = std::sync::OnceLock::new();
        *SHARED.get_or_init(Diagonalised::new)
    }

    /// Computes the roots (Durand–Kerner) and eigenvectors in f64.
    pub fn new() -> Self {
        let c = Complex::new;
        // z⁴ − 20z³ + 180z² − 840z + 1680 = 1680 det(I − zA).
        let poly = |z: Complex| {
            let mut p = Complex::ZERO;
            for k in [1.0, -20.0, 180.0, -840.0, 1680.0] {
                p = p * z + c(k, 0.0);
            }
            p
        };
        let mut roots = [c(0.4, 0.9), c(0.4, 0.9), c(0.4, 0.9), c(0.4, 0.9)];
        let mut seed = c(1.0, 0.0);
        for r in roots.iter_mut() {
            *r = seed.scale(5.0);
            seed = seed * c(0.4, 0.9);
        }
        for _ in 0..200 {
            for i in 0..S {
                let mut d = c(1.0, 0.0);
                for j in 0..S {
                    if i != j {
                        d = d * (roots[i] - roots[j]);
                    }
                }
                roots[i] = roots[i] - poly(roots[i]) / d;
            }
        }
        let mut upper: Vec<Complex> = roots.iter().copied().filter(|r| r.im > 0.0).collect();
        upper.sort_by(|a, b| a.re.total_cmp(&b.re));
        let gamma = [upper[0], upper[1]];
        // An eigenvector of A⁻¹ for γ: (I − γ A) v = 0 with v₃ = 1.
        let vector = |g: Complex| -> [Complex; S] {
            let mut lu = ComplexLu::<{ S - 1 }>::default();
            let mut b = [Complex::ZERO; S - 1];
            for r in 0..S - 1 {
                for col in 0..S - 1 {
                    let delta = if r == col { 1.0 } else { 0.0 };
                    lu.matrix_mut()[r][col] = c(delta, 0.0) - g.scale(A[r][col]);
                }
                b[r] = g.scale(A[r][S - 1]);
            }
            let solved = lu.factor() && lu.solve(&mut b);
            debug_assert!(solved);
            [b[0], b[1], b[2], c(1.0, 0.0)]
        };
        let (v0, v2) = (vector(gamma[0]), vector(gamma[1]));
        let columns = [v0, v0.map(Complex::conj), v2, v2.map(Complex::conj)];
        // T⁻¹ row by row: solve Tᵀ x = e_k.
        let mut lu = ComplexLu::<S>::default();
        for r in 0..S {
            for (col, v) in columns.iter().enumerate() {
                lu.matrix_mut()[r][col] = v[r];
            }
        }
        let factored = lu.factor();
        debug_assert!(factored);
        let mut t_inv = [[Complex::ZERO; S]; S];
        for j in 0..S {
            let mut e = [Complex::ZERO; S];
            e[j] = c(1.0, 0.0);
            lu.solve(&mut e);
            for k in 0..S {
                t_inv[k][j] = e[k];
            }
        }
        Diagonalised {
            gamma,
            t_inv: [t_inv[0], t_inv[2]],
            t: [v0, v2],
        }
    }
}

impl Default for Diagonalised {
    fn default() -> Self {
        Self::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The simplifying conditions B(8), C(4) and D(4), which give order 8, and
    /// the nodes as roots of the shifted Legendre polynomial.
    #[test]
    fn tableau_has_order_8() {
        let close = |a: f64, b: f64, what: &str| {
            assert!((a - b).abs() < 2e-16, "{what}: {a} vs {b}");
        };
        for k in 1..=8 {
            let sum: f64 = (0..S).map(|j| B[j] * C[j].powi(k - 1)).sum();
            close(sum, 1.0 / k as f64, &format!("B({k})"));
        }
        for i in 0..S {
            for k in 1..=4 {
                let sum: f64 = (0..S).map(|j| A[i][j] * C[j].powi(k - 1)).sum();
                close(sum, C[i].powi(k) / k as f64, &format!("C({k}), row {i}"));
            }
        }
        for j in 0..S {
            for k in 1..=4 {
                let sum: f64 = (0..S).map(|i| B[i] * C[i].powi(k - 1) * A[i][j]).sum();
                let want = B[j] * (1.0 - C[j].powi(k)) / k as f64;
                close(sum, want, &format!("D({k}), column {j}"));
            }
        }
        for c in C {
            let p4 = (((70.0 * c - 140.0) * c + 90.0) * c - 20.0) * c + 1.0;
            assert!(p4.abs() < 1e-14, "P4*({c}) = {p4}");
        }
    }

    /// T Γ T⁻¹ is A⁻¹: T Γ T⁻¹ A = I.
    #[test]
    fn the_diagonalised_tableau_is_a_inverse() {
        let d = Diagonalised::new();
        let c = Complex::new;
        let t: [[Complex; S]; S] =
            std::array::from_fn(|i| [d.t[0][i], d.t[0][i].conj(), d.t[1][i], d.t[1][i].conj()]);
        let gamma = [d.gamma[0], d.gamma[0].conj(), d.gamma[1], d.gamma[1].conj()];
        let t_inv: [[Complex; S]; S] = [
            d.t_inv[0],
            d.t_inv[0].map(Complex::conj),
            d.t_inv[1],
            d.t_inv[1].map(Complex::conj),
        ];
        for i in 0..S {
            for j in 0..S {
                // (T Γ T⁻¹ A)_ij
                let mut sum = Complex::ZERO;
                for k in 0..S {
                    for l in 0..S {
                        sum = sum + t[i][k] * gamma[k] * t_inv[k][l].scale(A[l][j]);
                    }
                }
                let want = if i == j { 1.0 } else { 0.0 };
                assert!(
                    (sum - c(want, 0.0)).abs_max() < 1e-12,
                    "({i}, {j}): {sum:?}"
                );
            }
        }
        // The roots: 1680 det(I − γA) vanishes.
        for g in d.gamma {
            let mut p = Complex::ZERO;
            for k in [1.0, -20.0, 180.0, -840.0, 1680.0] {
                p = p * g + c(k, 0.0);
            }
            assert!(p.abs_max() < 1e-9, "{g:?}: {p:?}");
        }
    }

    /// Stage derivatives that are polynomials of degree 7 in time are
    /// extrapolated exactly, and turned into increments h Σ a_ik f(t_k).
    #[test]
    fn predictor_is_exact_for_degree_7() {
        let h = 0.13;
        let poly = |k: usize, t: f64| -> f64 {
            let coeffs = [
                0.3 + k as f64,
                -1.1,
                0.7,
                2.0 - k as f64,
                -0.4,
                0.25,
                -0.9,
                0.6,
            ];
            coeffs.iter().rev().fold(0.0, |acc, c| acc * t + c)
        };
        let derivatives = |start: f64| {
            let at = |k: usize| std::array::from_fn(|i| poly(k, start + C[i] * h));
            (
                Nodes {
                    x: at(0),
                    y: at(1),
                    z: at(2),
                },
                Nodes {
                    x: at(3),
                    y: at(4),
                    z: at(5),
                },
            )
        };
        let mut predictor = Predictor::new();
        assert!(predictor.guess(h).is_none());
        for start in [-h, 0.0] {
            let (fu, fw) = derivatives(start);
            predictor.push(h, &fu, &fw);
        }
        let (zu, zw) = predictor.guess(h).expect("two steps of size h");
        let (fu, fw) = derivatives(h);
        for (got, want) in [(zu, fu.combine(h)), (zw, fw.combine(h))] {
            assert!(got.max_abs_diff(&want) < 1e-12, "{got:?} vs {want:?}");
        }
        assert!(predictor.guess(0.5 * h).is_none(), "another step size");
        predictor.reset();
        assert!(predictor.guess(h).is_none(), "after a reset");
    }
    /// From one step alone: stage derivatives that are cubics in time are
    /// extrapolated exactly (and a quartic is not: the weights use only
    /// that step's four nodes).
    #[test]
    fn the_one_step_predictor_is_exact_for_cubics() {
        let h = 0.07;
        let weights = one_step_extrapolation_weights(h);
        let increments = |f: &dyn Fn(f64) -> f64| -> ([f64; S], [f64; S]) {
            let last: [f64; S] = std::array::from_fn(|j| f(C[j] * h));
            let next: [f64; S] = std::array::from_fn(|k| f(h + C[k] * h));
            let guessed = std::array::from_fn(|i| (0..S).map(|j| weights[i][j] * last[j]).sum());
            let exact = std::array::from_fn(|i| h * (0..S).map(|k| A[i][k] * next[k]).sum::<f64>());
            (guessed, exact)
        };
        let miss = |(g, e): ([f64; S], [f64; S])| {
            g.iter()
                .zip(&e)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max)
        };
        let cubic = |t: f64| 0.4 - 1.3 * t + 2.1 * t * t - 5.0 * t * t * t;
        assert!(miss(increments(&cubic)) < 1e-15, "{:?}", increments(&cubic));
        let quartic = |t: f64| cubic(t) + 300.0 * t.powi(4);
        assert!(miss(increments(&quartic)) > 1e-9);
    }
}
