//! Small dense complex linear algebra: LU with partial pivoting into reusable buffers, and an
//! ∞-norm condition number.
//!
//! Moduli in the hot loops are `sqrt(re² + im²)` ([`abs`]), not `hypot`: libm's `hypot`
//! guards against overflow at |z| ~ 1e154 at several times the cost, and the tracker's
//! divergence bound (1e10) keeps every value far from that range.

use super::C64;

/// An LU factorisation with partial pivoting of an n × n complex matrix (row-major), reusing
/// its buffers between factorisations.
#[derive(Clone, Debug)]
pub struct Lu {
    n: usize,
    lu: Vec<C64>,
    piv: Vec<usize>,
    norm_inf: f64,
}

impl Lu {
    /// Buffers for n × n matrices.
    pub fn new(n: usize) -> Self {
        Self {
            n,
            lu: vec![C64::new(0.0, 0.0); n * n],
            piv: vec![0; n],
            norm_inf: 0.0,
        }
    }

    /// Factors `a` (row-major). Returns `false` if a pivot is exactly zero or not finite.
    pub fn factor(&mut self, a: &[C64]) -> bool {
        let n = self.n;
        self.lu.copy_from_slice(&a[..n * n]);
        // ‖A‖∞ is needed only by `condition_inf`: computed there from the stored rows'
        // norms, set here lazily (NaN = not yet known).
        self.norm_inf = f64::NAN;
        for k in 0..n {
            // pivot: largest |a_ik| (1-norm of the complex entry, cheaper than the modulus)
            let mut p = k;
            let mut best = self.lu[k * n + k].l1_norm();
            for i in k + 1..n {
                let v = self.lu[i * n + k].l1_norm();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            self.piv[k] = p;
            if best <= 0.0 || !best.is_finite() {
                return false;
            }
            if p != k {
                for j in 0..n {
                    self.lu.swap(k * n + j, p * n + j);
                }
            }
            let inv = C64::new(1.0, 0.0) / self.lu[k * n + k];
            // Rows as slices (pivot row above, the updated rows below): no bounds checks in
            // the innermost loop.
            let (upper, lower) = self.lu.split_at_mut((k + 1) * n);
            let pivot_row = &upper[k * n + k + 1..(k + 1) * n];
            for row in lower.chunks_exact_mut(n) {
                let m = row[k] * inv;
                row[k] = m;
                if m != C64::new(0.0, 0.0) {
                    for (x, u) in row[k + 1..].iter_mut().zip(pivot_row) {
                        *x -= m * u;
                    }
                }
            }
        }
        true
    }

    /// Solves A x = b in place (after a successful [`Self::factor`]).
    pub fn solve(&self, b: &mut [C64]) {
        let n = self.n;
        for k in 0..n {
            b.swap(k, self.piv[k]);
        }
        for i in 1..n {
            let row = &self.lu[i * n..i * n + i];
            let s = row.iter().zip(&b[..i]).fold(b[i], |s, (l, x)| s - l * x);
            b[i] = s;
        }
        for i in (0..n).rev() {
            let row = &self.lu[i * n + i + 1..(i + 1) * n];
            let s = row
                .iter()
                .zip(&b[i + 1..])
                .fold(b[i], |s, (u, x)| s - u * x);
            b[i] = s / self.lu[i * n + i];
        }
    }

    /// Factors `a` and records ‖a‖∞ for [`Self::condition_inf`].
    pub fn factor_with_norm(&mut self, a: &[C64]) -> bool {
        let n = self.n;
        let norm = (0..n)
            .map(|r| a[r * n..(r + 1) * n].iter().map(abs).sum::<f64>())
            .fold(0.0, f64::max);
        let ok = self.factor(a);
        self.norm_inf = norm;
        ok
    }

    /// κ∞(A) = ‖A‖∞ ‖A⁻¹‖∞, computed from the explicit inverse (n solves; for end points,
    /// not for the tracking loop). Needs a factorisation by [`Self::factor_with_norm`].
    pub fn condition_inf(&self) -> f64 {
        assert!(
            !self.norm_inf.is_nan(),
            "condition_inf needs factor_with_norm"
        );
        let n = self.n;
        let mut row_sums = vec![0.0; n];
        let mut col = vec![C64::new(0.0, 0.0); n];
        for j in 0..n {
            col.fill(C64::new(0.0, 0.0));
            col[j] = C64::new(1.0, 0.0);
            self.solve(&mut col);
            for (s, v) in row_sums.iter_mut().zip(&col) {
                *s += abs(v);
            }
        }
        self.norm_inf * row_sums.into_iter().fold(0.0, f64::max)
    }
}

/// |z| as sqrt(re² + im²) (see the module docs).
#[inline]
pub fn abs(z: &C64) -> f64 {
    z.norm_sqr().sqrt()
}

/// max of squared moduli, NaN if any entry is NaN.
#[inline]
fn max_sqr(it: impl Iterator<Item = f64>) -> f64 {
    let mut m = 0.0f64;
    for a in it {
        if a.is_nan() {
            return f64::NAN;
        }
        m = m.max(a);
    }
    m
}

/// ‖v‖∞ (NaN if an entry is NaN, so callers' finiteness checks see it).
pub fn norm_inf(v: &[C64]) -> f64 {
    norm_inf_of(v.iter().copied())
}

/// ‖·‖∞ of the entries an iterator yields (NaN if one is NaN).
pub fn norm_inf_of(v: impl Iterator<Item = C64>) -> f64 {
    max_sqr(v.map(|z| z.norm_sqr())).sqrt()
}

/// ‖a − b‖∞ (NaN if an entry is NaN).
pub fn dist_inf(a: &[C64], b: &[C64]) -> f64 {
    max_sqr(a.iter().zip(b).map(|(x, y)| (x - y).norm_sqr())).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_and_estimates_condition() {
        let a = [
            C64::new(0.0, 0.0),
            C64::new(2.0, 1.0),
            C64::new(1.0, 0.0),
            C64::new(3.0, 0.0),
        ];
        let mut lu = Lu::new(2);
        assert!(lu.factor_with_norm(&a));
        let x = [C64::new(1.0, -1.0), C64::new(0.5, 2.0)];
        let mut b = [a[0] * x[0] + a[1] * x[1], a[2] * x[0] + a[3] * x[1]];
        lu.solve(&mut b);
        assert!(dist_inf(&b, &x) < 1e-15);
        assert!(lu.condition_inf() >= 1.0);
        assert!(norm_inf(&[C64::new(1.0, 0.0), C64::new(f64::NAN, 0.0)]).is_nan());
        assert!((norm_inf(&[C64::new(3.0, 4.0), C64::new(-1.0, 0.0)]) - 5.0).abs() < 1e-15);
        let singular = [
            C64::new(1.0, 0.0),
            C64::new(2.0, 0.0),
            C64::new(2.0, 0.0),
            C64::new(4.0, 0.0),
        ];
        assert!(!lu.factor(&singular));
    }
}
