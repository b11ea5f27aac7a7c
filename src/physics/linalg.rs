//! Dense linear algebra for the stage solver's Newton systems: LU
//! factorisations with partial pivoting of a square real ([`Lu`]) or
//! complex ([`ComplexLu`]) matrix, factored once and solved many times,
//! with no allocation after they are made.
//!
//! The matrices are small (4 stages × a state of 6 to 15 numbers) and
//! factored rarely (the simplified Newton iteration reuses one factorisation
//! over many steps), so plain row-major Gaussian elimination serves.

/// A square matrix, row-major, and its LU factorisation with partial
/// pivoting, in place.
#[derive(Debug, Clone, PartialEq)]
pub struct Lu {
    n: usize,
    /// Row-major: the matrix, then its factors (L below the diagonal with a
    /// unit diagonal, U on and above it).
    a: Vec<f64>,
    /// The row each elimination step swapped in.
    pivots: Vec<usize>,
    /// Whether `a` holds the factors of a non-singular matrix.
    factored: bool,
}

impl Lu {
    /// Room for an `n` × `n` matrix, all zeros.
    pub fn new(n: usize) -> Self {
        Lu {
            n,
            a: vec![0.0; n * n],
            pivots: vec![0; n],
            factored: false,
        }
    }

    /// The size n.
    pub fn size(&self) -> usize {
        self.n
    }

    /// The matrix to factor, row-major (filling it forgets the factors).
    pub fn matrix_mut(&mut self) -> &mut [f64] {
        self.factored = false;
        &mut self.a
    }

    /// Factors the matrix in place; false (and no factors) when it is
    /// singular to working precision or not finite.
    pub fn factor(&mut self) -> bool {
        let n = self.n;
        let a = &mut self.a;
        let scale = a.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        if !(scale.is_finite() && a.iter().all(|v| v.is_finite())) {
            self.factored = false;
            return false;
        }
        let tiny = scale * f64::EPSILON * 1e-3;
        for k in 0..n {
            let mut p = k;
            let mut best = a[k * n + k].abs();
            for r in k + 1..n {
                let v = a[r * n + k].abs();
                if v > best {
                    best = v;
                    p = r;
                }
            }
            if best <= tiny || best.is_nan() {
                self.factored = false;
                return false;
            }
            self.pivots[k] = p;
            if p != k {
                for c in 0..n {
                    a.swap(k * n + c, p * n + c);
                }
            }
            let inv = 1.0 / a[k * n + k];
            for r in k + 1..n {
                let f = a[r * n + k] * inv;
                if f == 0.0 {
                    continue;
                }
                a[r * n + k] = f;
                let (top, bottom) = a.split_at_mut(r * n);
                let pivot_row = &top[k * n + k + 1..k * n + n];
                for (x, p) in bottom[k + 1..n].iter_mut().zip(pivot_row) {
                    *x -= f * p;
                }
            }
        }
        self.factored = true;
        true
    }

    /// Whether the factors are there.
    pub fn is_factored(&self) -> bool {
        self.factored
    }

    /// Solves A x = b in place (`b` becomes x); false without factors.
    pub fn solve(&self, b: &mut [f64]) -> bool {
        if !self.factored || b.len() != self.n {
            return false;
        }
        let n = self.n;
        let a = &self.a;
        for k in 0..n {
            let p = self.pivots[k];
            if p != k {
                b.swap(k, p);
            }
        }
        for r in 1..n {
            let row = &a[r * n..r * n + r];
            let s: f64 = row.iter().zip(&b[..r]).map(|(l, x)| l * x).sum();
            b[r] -= s;
        }
        for r in (0..n).rev() {
            let row = &a[r * n + r + 1..r * n + n];
            let s: f64 = row.iter().zip(&b[r + 1..]).map(|(u, x)| u * x).sum();
            b[r] = (b[r] - s) / a[r * n + r];
        }
        b.iter().all(|v| v.is_finite())
    }
}

/// A complex number, for the stage solver's transformed Newton systems.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Complex {
    pub re: f64,
    pub im: f64,
}

impl Complex {
    pub const ZERO: Complex = Complex { re: 0.0, im: 0.0 };

    pub const fn new(re: f64, im: f64) -> Self {
        Complex { re, im }
    }

    pub fn conj(self) -> Self {
        Complex::new(self.re, -self.im)
    }

    pub fn norm_sqr(self) -> f64 {
        self.re * self.re + self.im * self.im
    }

    /// |z| in the max norm (cheap, for pivoting).
    pub fn abs_max(self) -> f64 {
        self.re.abs().max(self.im.abs())
    }

    pub fn is_finite(self) -> bool {
        self.re.is_finite() && self.im.is_finite()
    }

    pub fn scale(self, k: f64) -> Self {
        Complex::new(self.re * k, self.im * k)
    }
}

impl std::ops::Add for Complex {
    type Output = Complex;
    #[inline(always)]
    fn add(self, o: Complex) -> Complex {
        Complex::new(self.re + o.re, self.im + o.im)
    }
}

impl std::ops::Sub for Complex {
    type Output = Complex;
    #[inline(always)]
    fn sub(self, o: Complex) -> Complex {
        Complex::new(self.re - o.re, self.im - o.im)
    }
}

impl std::ops::Mul for Complex {
    type Output = Complex;
    #[inline(always)]
    fn mul(self, o: Complex) -> Complex {
        Complex::new(
            self.re * o.re - self.im * o.im,
            self.re * o.im + self.im * o.re,
        )
    }
}

impl std::ops::Div for Complex {
    type Output = Complex;
    #[inline(always)]
    fn div(self, o: Complex) -> Complex {
        let d = o.norm_sqr();
        Complex::new(
            (self.re * o.re + self.im * o.im) / d,
            (self.im * o.re - self.re * o.im) / d,
        )
    }
}

/// The complex counterpart of [`Lu`] for an N × N matrix of a size known
/// when compiling (the stage solver's state): fixed arrays, so the loops
/// unroll and nothing is checked at run time, factored in place with partial
/// pivoting, the pivots' reciprocals kept for the solves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComplexLu<const N: usize> {
    a: [[Complex; N]; N],
    pivots: [usize; N],
    inverse_diagonal: [Complex; N],
    factored: bool,
}

impl<const N: usize> Default for ComplexLu<N> {
    fn default() -> Self {
        ComplexLu {
            a: [[Complex::ZERO; N]; N],
            pivots: [0; N],
            inverse_diagonal: [Complex::ZERO; N],
            factored: false,
        }
    }
}

impl<const N: usize> ComplexLu<N> {
    /// The matrix to factor, by rows (filling it forgets the factors).
    pub fn matrix_mut(&mut self) -> &mut [[Complex; N]; N] {
        self.factored = false;
        &mut self.a
    }

    /// Factors the matrix in place; false when it is singular to working
    /// precision or not finite.
    pub fn factor(&mut self) -> bool {
        let a = &mut self.a;
        if !a.iter().flatten().all(|v| v.is_finite()) {
            self.factored = false;
            return false;
        }
        let scale = a.iter().flatten().fold(0.0_f64, |m, v| m.max(v.abs_max()));
        let tiny = scale * f64::EPSILON * 1e-3;
        for k in 0..N {
            let mut p = k;
            let mut best = a[k][k].abs_max();
            for (r, row) in a.iter().enumerate().skip(k + 1) {
                let v = row[k].abs_max();
                if v > best {
                    best = v;
                    p = r;
                }
            }
            if best <= tiny {
                self.factored = false;
                return false;
            }
            self.pivots[k] = p;
            a.swap(k, p);
            let inv = Complex::new(1.0, 0.0) / a[k][k];
            self.inverse_diagonal[k] = inv;
            let pivot_row = a[k];
            for row in a.iter_mut().skip(k + 1) {
                if row[k] == Complex::ZERO {
                    continue;
                }
                let f = row[k] * inv;
                row[k] = f;
                for c in k + 1..N {
                    row[c] = row[c] - f * pivot_row[c];
                }
            }
        }
        self.factored = true;
        true
    }

    /// [`ComplexLu::solve`] of two systems at once, `self` for `b` and
    /// `other` for `c`: the same operations for each (the same bits), the
    /// two substitutions side by side, whose sums do not wait on each other.
    pub fn solve_with(
        &self,
        b: &mut [Complex; N],
        other: &ComplexLu<N>,
        c: &mut [Complex; N],
    ) -> bool {
        solve_side_by_side([self, other], [b, c])
    }

    /// Solves A x = b in place; false without factors or for a non-finite x.
    pub fn solve(&self, b: &mut [Complex; N]) -> bool {
        solve_side_by_side([self], [b])
    }
}

/// Solves `lus[q]` x = `bs[q]` in place for each q, the K substitutions
/// side by side (the operations of each as if alone); false without
/// factors or for a non-finite x.
#[inline(always)]
#[allow(clippy::needless_range_loop)] // r, j: the matrix's row and column; q: the system
fn solve_side_by_side<const N: usize, const K: usize>(
    lus: [&ComplexLu<N>; K],
    mut bs: [&mut [Complex; N]; K],
) -> bool {
    if !lus.iter().all(|lu| lu.factored) {
        return false;
    }
    for (lu, b) in lus.iter().zip(bs.iter_mut()) {
        for k in 0..N {
            b.swap(k, lu.pivots[k]);
        }
    }
    for r in 1..N {
        let mut s = [Complex::ZERO; K];
        for j in 0..r {
            for q in 0..K {
                s[q] = s[q] + lus[q].a[r][j] * bs[q][j];
            }
        }
        for q in 0..K {
            bs[q][r] = bs[q][r] - s[q];
        }
    }
    for r in (0..N).rev() {
        let mut s = [Complex::ZERO; K];
        for j in r + 1..N {
            for q in 0..K {
                s[q] = s[q] + lus[q].a[r][j] * bs[q][j];
            }
        }
        for q in 0..K {
            bs[q][r] = (bs[q][r] - s[q]) * lus[q].inverse_diagonal[r];
        }
    }
    bs.iter().all(|b| b.iter().all(|v| v.is_finite()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_system_that_needs_pivoting() {
        // A zero on the diagonal: the first row must be swapped.
        let m = [
            [0.0, 2.0, 1.0, -1.0],
            [3.0, -1.0, 0.5, 2.0],
            [1.0, 1.0, 4.0, 0.0],
            [-2.0, 0.0, 1.0, 5.0],
        ];
        let x = [1.5, -2.0, 0.25, 3.0];
        let b: Vec<f64> = m
            .iter()
            .map(|row| row.iter().zip(&x).map(|(a, v)| a * v).sum())
            .collect();
        let mut lu = Lu::new(4);
        for (r, row) in m.iter().enumerate() {
            lu.matrix_mut()[r * 4..r * 4 + 4].copy_from_slice(row);
        }
        assert!(lu.factor());
        let mut sol = b.clone();
        assert!(lu.solve(&mut sol));
        for (s, want) in sol.iter().zip(x) {
            assert!((s - want).abs() < 1e-14, "{sol:?}");
        }
        // Twice with the same factors.
        let mut again = b;
        assert!(lu.solve(&mut again));
        assert_eq!(again, sol);
    }

    #[test]
    fn solves_a_complex_system() {
        let c = Complex::new;
        let m = [
            [c(0.0, 0.0), c(2.0, 1.0), c(1.0, -1.0)],
            [c(3.0, 0.5), c(-1.0, 0.0), c(0.5, 2.0)],
            [c(1.0, 1.0), c(1.0, -2.0), c(4.0, 0.0)],
        ];
        let x = [c(1.5, -0.5), c(-2.0, 0.25), c(0.25, 3.0)];
        let b: Vec<Complex> = m
            .iter()
            .map(|row| {
                row.iter()
                    .zip(&x)
                    .fold(Complex::ZERO, |s, (a, v)| s + *a * *v)
            })
            .collect();
        let mut lu = ComplexLu::<3>::default();
        *lu.matrix_mut() = m;
        assert!(lu.factor());
        let mut sol = [b[0], b[1], b[2]];
        assert!(lu.solve(&mut sol));
        for (s, want) in sol.iter().zip(x) {
            assert!((*s - want).abs_max() < 1e-14, "{sol:?}");
        }
        assert_eq!(c(1.0, 2.0) / c(1.0, 2.0), c(1.0, 0.0));
        // Two systems side by side: each exactly as alone.
        let mut other = ComplexLu::<3>::default();
        *other.matrix_mut() = [
            [c(2.0, -1.0), c(0.5, 0.0), c(0.0, 1.0)],
            [c(0.0, 0.0), c(1.0, 1.0), c(-3.0, 0.5)],
            [c(1.5, 0.0), c(0.0, -2.0), c(1.0, 0.0)],
        ];
        assert!(other.factor());
        let (mut first, mut second) = ([b[0], b[1], b[2]], [b[2], b[0], b[1]]);
        let mut alone = second;
        assert!(other.solve(&mut alone));
        assert!(lu.solve_with(&mut first, &other, &mut second));
        assert_eq!((first, second), (sol, alone));
    }

    #[test]
    fn a_singular_matrix_is_refused() {
        let mut lu = Lu::new(2);
        lu.matrix_mut().copy_from_slice(&[1.0, 2.0, 2.0, 4.0]);
        assert!(!lu.factor());
        assert!(!lu.solve(&mut [1.0, 1.0]));
        lu.matrix_mut().copy_from_slice(&[1.0, f64::NAN, 0.0, 1.0]);
        assert!(!lu.factor());
    }
}
