//! Small dense complex linear algebra: LU with partial pivoting into reusable buffers (its row
//! update in AVX2 + FMA on x86-64-v3 builds; the sizes 11–14 the tracker meets with the size a
//! compile-time constant), and the (row- and column-scaled) ∞-norm condition number from the
//! factors.
//!
//! The triangular solves of these small systems are bound by their dependency chain (each
//! unknown waits for the one before), not by arithmetic: U is stored with its rows divided by
//! their pivots, and every row takes its newest unknown last, after the dot product of the
//! older ones, so that one multiply-subtract links one unknown to the next (criterion
//! `lu_solve_n11` 295–302 → 227–231 ns, alternated runs on a slow hour).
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
    /// 1/u_kk: the back substitution multiplies (a complex division on its critical path
    /// costs several times a multiplication).
    inv_diag: Vec<C64>,
}

impl Lu {
    /// Buffers for n × n matrices.
    pub fn new(n: usize) -> Self {
        Self {
            n,
            lu: vec![C64::new(0.0, 0.0); n * n],
            piv: vec![0; n],
            inv_diag: vec![C64::new(0.0, 0.0); n],
        }
    }

    /// Factors `a` (row-major). Returns `false` if a pivot is exactly zero or not finite.
    /// The sizes the tracker meets (11–14: the five-bar's distance systems, affine and in
    /// their chart) have instances with the size a constant ([`Self::factor_fixed`]).
    pub fn factor(&mut self, a: &[C64]) -> bool {
        match self.n {
            11 => self.factor_fixed::<11>(a),
            12 => self.factor_fixed::<12>(a),
            13 => self.factor_fixed::<13>(a),
            14 => self.factor_fixed::<14>(a),
            _ => self.factor_any_size(a),
        }
    }

    /// [`Self::factor`] for n = N known at compile time: the same operations in the same
    /// order (bit-identical factors; a test compares them), with every loop bound and row
    /// length a constant, so that the row updates unroll and lose their bounds checks
    /// (27 % fewer instructions at n = 12; the triangular solves gained nothing this way,
    /// being bound by their dependency chain: module docs).
    #[inline(never)]
    fn factor_fixed<const N: usize>(&mut self, a: &[C64]) -> bool {
        let lu = &mut self.lu[..N * N];
        lu.copy_from_slice(&a[..N * N]);
        let (rows, _) = lu.as_chunks_mut::<N>();
        let rows: &mut [[C64; N]; N] = rows.try_into().expect("N rows of N");
        let piv: &mut [usize; N] = (&mut self.piv[..N]).try_into().expect("N pivots");
        let inv_diag: &mut [C64; N] = (&mut self.inv_diag[..N]).try_into().expect("N pivots");
        for k in 0..N {
            let mut p = k;
            let mut best = rows[k][k].l1_norm();
            for (i, row) in rows.iter().enumerate().skip(k + 1) {
                let v = row[k].l1_norm();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            piv[k] = p;
            if best <= 0.0 || !best.is_finite() {
                return false;
            }
            if p != k {
                rows.swap(k, p);
            }
            let inv = C64::new(1.0, 0.0) / rows[k][k];
            inv_diag[k] = inv;
            let (upper, lower) = rows.split_at_mut(k + 1);
            let pivot_row = &mut upper[k][k + 1..];
            for u in pivot_row.iter_mut() {
                *u *= inv;
            }
            let pivot_row = &*pivot_row;
            for row in lower.iter_mut() {
                let a = row[k];
                row[k] = a * inv;
                if a != C64::new(0.0, 0.0) {
                    sub_scaled(&mut row[k + 1..], a, pivot_row);
                }
            }
        }
        true
    }

    /// [`Self::factor`] with the size a runtime value (every size without a fixed-size
    /// instance).
    fn factor_any_size(&mut self, a: &[C64]) -> bool {
        let n = self.n;
        self.lu.copy_from_slice(&a[..n * n]);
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
            self.inv_diag[k] = inv;
            // Rows as slices (pivot row above, the updated rows below): no bounds checks in
            // the innermost loop.
            let (upper, lower) = self.lu.split_at_mut((k + 1) * n);
            // The pivot row scaled by 1/u_kk: row i −= a_ik · (u_k / u_kk) eliminates with
            // the multiplier a_ik itself, and the back substitution reads these scaled rows.
            let pivot_row = &mut upper[k * n + k + 1..(k + 1) * n];
            for u in pivot_row.iter_mut() {
                *u *= inv;
            }
            let pivot_row = &*pivot_row;
            for row in lower.chunks_exact_mut(n) {
                let a = row[k];
                row[k] = a * inv;
                if a != C64::new(0.0, 0.0) {
                    sub_scaled(&mut row[k + 1..], a, pivot_row);
                }
            }
        }
        true
    }

    /// Solves A x = b in place (after a successful [`Self::factor`]).
    pub fn solve(&self, b: &mut [C64]) {
        let n = self.n;
        if n == 0 {
            return;
        }
        let b = &mut b[..n];
        for k in 0..n {
            b.swap(k, self.piv[k]);
        }
        // Each row's newest unknown (the one just computed) enters last, after the dot
        // product of the older ones: the chain from one unknown to the next is a single
        // multiply-subtract (with the newest first, as a plain dot product over the row
        // takes it in the back substitution, the whole partial sum it starts waits for it).
        for i in 1..n {
            let row = &self.lu[i * n..i * n + i];
            let older = dot(&row[..i - 1], &b[..i - 1]);
            b[i] = (b[i] - older) - row[i - 1] * b[i - 1];
        }
        // U x = y with U's rows stored divided by their pivots (unit diagonal):
        // x_i = y_i / u_ii − Σ_{j>i} (u_ij / u_ii) x_j.
        b[n - 1] *= self.inv_diag[n - 1];
        for i in (0..n - 1).rev() {
            let row = &self.lu[i * n + i + 1..(i + 1) * n];
            let older = dot(&row[1..], &b[i + 2..]);
            b[i] = (b[i] * self.inv_diag[i] - older) - row[0] * b[i + 1];
        }
    }

    /// κ∞(R A D) with D = diag(`col_scale`) and R scaling each row of A D to unit ∞-norm, for
    /// the matrix A these factors belong to (`a`, unfactored, row-major): since
    /// (R A D)⁻¹ = D⁻¹ A⁻¹ R⁻¹, the factors of A serve, and no second factorisation is
    /// needed (n solves for the explicit inverse; for end points, not for the tracking loop).
    /// ∞ if a row of A D is zero. With unit `col_scale` and rows of unit ∞-norm this is
    /// κ∞(A) itself.
    pub fn scaled_condition_inf(&self, a: &[C64], col_scale: &[f64]) -> f64 {
        let n = self.n;
        // ‖R A D‖∞ and the row maxima m_r (R = diag(1/m_r)).
        let mut row_max = vec![0.0f64; n];
        let mut norm = 0.0f64;
        for (r, m) in row_max.iter_mut().enumerate() {
            let (mut max, mut sum) = (0.0f64, 0.0);
            for (v, d) in a[r * n..(r + 1) * n].iter().zip(col_scale) {
                let e = abs(v) * d;
                max = max.max(e);
                sum += e;
            }
            if max <= 0.0 || !max.is_finite() {
                return f64::INFINITY;
            }
            *m = max;
            norm = norm.max(sum / max);
        }
        // ‖D⁻¹ A⁻¹ R⁻¹‖∞: column j of A⁻¹ times m_j, row i divided by d_i.
        let mut sums = vec![0.0f64; n];
        let mut col = vec![C64::new(0.0, 0.0); n];
        for j in 0..n {
            col.fill(C64::new(0.0, 0.0));
            col[j] = C64::new(1.0, 0.0);
            self.solve(&mut col);
            for (s, v) in sums.iter_mut().zip(&col) {
                *s += abs(v) * row_max[j];
            }
        }
        let inv_norm = sums
            .iter()
            .zip(col_scale)
            .map(|(s, d)| s / d)
            .fold(0.0, f64::max);
        norm * inv_norm
    }
}

/// x_j −= m · u_j (equal lengths): the row update of the factorisation.
#[inline(always)]
fn sub_scaled(x: &mut [C64], m: C64, u: &[C64]) {
    #[cfg(all(
        target_arch = "x86_64",
        target_feature = "avx2",
        target_feature = "fma"
    ))]
    // SAFETY: the target features are enabled at compile time.
    unsafe {
        simd::sub_scaled(x, m, u)
    }
    #[cfg(not(all(
        target_arch = "x86_64",
        target_feature = "avx2",
        target_feature = "fma"
    )))]
    sub_scaled_portable(x, m, u)
}

/// The portable row update (what builds without AVX2 + FMA run); compiled and tested in
/// every build, so the path CI's x86-64-v3 build does not take is still checked.
#[inline(always)]
#[cfg_attr(
    all(
        target_arch = "x86_64",
        target_feature = "avx2",
        target_feature = "fma",
        not(test)
    ),
    allow(dead_code)
)]
fn sub_scaled_portable(x: &mut [C64], m: C64, u: &[C64]) {
    for (x, u) in x.iter_mut().zip(u) {
        *x -= m * u;
    }
}

/// The AVX2 + FMA row update for x86-64-v3 builds: two complex numbers per 256-bit register
/// (re, im interleaved as in `C64`), each complex product in two fused multiply-adds (the
/// compiler vectorises the portable loop without FMA; criterion: the n = 20 factorisation
/// 3.1–3.9 µs → 2.0–2.7 µs, n = 11 0.67–0.80 → 0.50–0.58 µs, alternated runs). It rounds
/// differently from the portable loop (fused), equally accurately; a test compares the two on
/// random data. Tried and not kept: the same treatment of the triangular solves' dot
/// products (twice: before and after the newest-last order of the module docs; no faster
/// either time), and factors kept by columns so that the solves become such updates too (no
/// faster: at these lengths the solves are bound by their dependency chain).
#[cfg(all(
    target_arch = "x86_64",
    target_feature = "avx2",
    target_feature = "fma"
))]
mod simd {
    use super::C64;
    use std::arch::x86_64::*;

    /// x_j −= m · u_j. Per pair: y = x − m_re·u, then y + (m_im, −m_im)·(u_im, u_re).
    #[inline(always)]
    pub(super) unsafe fn sub_scaled(x: &mut [C64], m: C64, u: &[C64]) {
        let n = x.len().min(u.len());
        let xp = x.as_mut_ptr() as *mut f64;
        let up = u.as_ptr() as *const f64;
        // SAFETY (whole body): j + 2 ≤ n keeps every 4-double load and store inside both
        // slices; C64 is two f64 (re, im), unaligned loads.
        unsafe {
            let mre = _mm256_set1_pd(m.re);
            let malt = _mm256_setr_pd(m.im, -m.im, m.im, -m.im);
            let mut j = 0;
            while j + 2 <= n {
                let uv = _mm256_loadu_pd(up.add(2 * j));
                let us = _mm256_permute_pd::<0b0101>(uv);
                let xv = _mm256_loadu_pd(xp.add(2 * j));
                let y = _mm256_fnmadd_pd(mre, uv, xv);
                _mm256_storeu_pd(xp.add(2 * j), _mm256_fmadd_pd(malt, us, y));
                j += 2;
            }
            if j < n {
                x[j] -= m * u[j];
            }
        }
    }
}

/// Σ a_i b_i (equal lengths), in four independent partial sums: a single running
/// sum makes every multiply-add wait for the previous one, and the triangular solves of the
/// small systems here are bound by that latency, not by arithmetic.
#[inline(always)]
fn dot(a: &[C64], b: &[C64]) -> C64 {
    debug_assert_eq!(a.len(), b.len());
    let zero = C64::new(0.0, 0.0);
    let mut acc = [zero; 4];
    let (a4, a_rest) = a.as_chunks::<4>();
    let (b4, b_rest) = b.as_chunks::<4>();
    for (x, y) in a4.iter().zip(b4) {
        for k in 0..4 {
            acc[k] += x[k] * y[k];
        }
    }
    let mut s = (acc[0] + acc[1]) + (acc[2] + acc[3]);
    for (x, y) in a_rest.iter().zip(b_rest) {
        s += x * y;
    }
    s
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
        assert!(lu.factor(&a));
        let x = [C64::new(1.0, -1.0), C64::new(0.5, 2.0)];
        let mut b = [a[0] * x[0] + a[1] * x[1], a[2] * x[0] + a[3] * x[1]];
        lu.solve(&mut b);
        assert!(dist_inf(&b, &x) < 1e-15);
        assert!(lu.scaled_condition_inf(&a, &[1.0, 1.0]) >= 1.0);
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

    /// The row update agrees with the plain complex arithmetic to rounding, for every length
    /// 0..=23 (odd lengths exercise the tail).
    #[test]
    fn the_row_update_agrees_with_plain_complex_arithmetic() {
        let mut rng = crate::nag::Rng::new(11);
        for n in 0..=23 {
            let a: Vec<C64> = (0..n).map(|_| rng.complex_normal()).collect();
            let b: Vec<C64> = (0..n).map(|_| rng.complex_normal()).collect();
            let m = rng.complex_normal();
            // Both the dispatched update (AVX2 + FMA on x86-64-v3) and the portable one,
            // against the product written out in real arithmetic.
            type Update = fn(&mut [C64], C64, &[C64]);
            let updates: [(&str, Update); 2] = [
                ("dispatched", sub_scaled),
                ("portable", sub_scaled_portable),
            ];
            for (name, update) in updates {
                let mut x = a.clone();
                update(&mut x, m, &b);
                for j in 0..n {
                    let want = C64::new(
                        a[j].re - (m.re * b[j].re - m.im * b[j].im),
                        a[j].im - (m.re * b[j].im + m.im * b[j].re),
                    );
                    let size = abs(&a[j]) + abs(&m) * abs(&b[j]);
                    // within a few units of rounding (ε/2) of the exact value
                    assert!(
                        abs(&(x[j] - want)) <= 4.0 * f64::EPSILON * size,
                        "{name}: n = {n}, j = {j}"
                    );
                }
            }
        }
    }

    /// The fixed-size factorisations give the same factors as the size-generic one, bit for
    /// bit (same operations in the same order), at every size with an instance, and so the
    /// same solutions.
    #[test]
    fn fixed_size_factors_equal_the_generic_ones_bit_for_bit() {
        let mut rng = crate::nag::Rng::new(17);
        for n in 10..=15 {
            let a: Vec<C64> = (0..n * n).map(|_| rng.complex_normal()).collect();
            let mut fixed = Lu::new(n);
            let mut generic = Lu::new(n);
            assert!(fixed.factor(&a));
            assert!(generic.factor_any_size(&a));
            assert_eq!(fixed.lu, generic.lu, "n = {n}");
            assert_eq!(fixed.piv, generic.piv, "n = {n}");
            assert_eq!(fixed.inv_diag, generic.inv_diag, "n = {n}");
            // A matrix with a zero column is refused by both.
            let zero_col: Vec<C64> = (0..n * n)
                .map(|k| if k % n == 0 { C64::new(0.0, 0.0) } else { a[k] })
                .collect();
            assert!(!fixed.factor(&zero_col), "n = {n}");
            assert!(!generic.factor_any_size(&zero_col), "n = {n}");
        }
    }

    #[test]
    fn scaled_condition_from_the_factors_equals_that_of_the_scaled_matrix() {
        let mut rng = crate::nag::Rng::new(5);
        let n = 7;
        let a: Vec<C64> = (0..n * n).map(|_| rng.complex_normal()).collect();
        let d: Vec<f64> = (0..n).map(|i| 1.0 + 3.0 * i as f64).collect();
        let mut m = a.clone();
        for r in 0..n {
            let row = &mut m[r * n..(r + 1) * n];
            for (v, dj) in row.iter_mut().zip(&d) {
                *v *= *dj;
            }
            let max = row.iter().map(abs).fold(0.0, f64::max);
            for v in row.iter_mut() {
                *v /= max;
            }
        }
        // κ∞(M) = ‖M‖∞ ‖M⁻¹‖∞ of the scaled matrix itself, from its explicit inverse.
        let mut lu = Lu::new(n);
        assert!(lu.factor(&m));
        let row_norm = |v: &[C64], r: usize| v[r * n..(r + 1) * n].iter().map(abs).sum::<f64>();
        let m_norm = (0..n).map(|r| row_norm(&m, r)).fold(0.0, f64::max);
        let mut inverse = vec![C64::new(0.0, 0.0); n * n];
        for j in 0..n {
            let mut col = vec![C64::new(0.0, 0.0); n];
            col[j] = C64::new(1.0, 0.0);
            lu.solve(&mut col);
            for i in 0..n {
                inverse[i * n + j] = col[i];
            }
        }
        let direct = m_norm * (0..n).map(|r| row_norm(&inverse, r)).fold(0.0, f64::max);
        assert!(lu.factor(&a));
        let reused = lu.scaled_condition_inf(&a, &d);
        assert!(
            (reused - direct).abs() <= 1e-10 * direct,
            "{reused} vs {direct}"
        );
    }
}
