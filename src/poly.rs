//! Sparse multivariate polynomials with real (`f64`) coefficients.
//!
//! This is the bottom layer shared by `model` (which builds the five-bar system F and g from a
//! design's dimensions) and the numerical algebraic geometry above it, which compiles these
//! polynomials into its own fast evaluators. It knows algebra only: no geometry, no five-bars.
//!
//! Conventions:
//! - A polynomial lives in a fixed number of variables `n_vars`; variable `i` is `x_i`.
//! - Terms are kept in a canonical form: a `BTreeMap` from exponent vectors to non-zero
//!   coefficients, so two polynomials built in different orders compare term by term.
//! - Exact zeros produced by cancellation are removed; nothing is rounded away otherwise
//!   (use [`Poly::prune`] with an explicit tolerance when that is wanted).

use std::collections::BTreeMap;
use std::fmt;
use std::ops::{Add, Mul, Neg, Sub};

/// An exponent vector: `exps[i]` is the power of variable `i`.
pub type Exponents = Vec<u32>;

/// A sparse polynomial in `n_vars` variables with `f64` coefficients.
#[derive(Clone, Debug, PartialEq)]
pub struct Poly {
    n_vars: usize,
    terms: BTreeMap<Exponents, f64>,
}

impl Poly {
    /// The zero polynomial in `n_vars` variables.
    pub fn zero(n_vars: usize) -> Self {
        Self {
            n_vars,
            terms: BTreeMap::new(),
        }
    }

    /// The constant polynomial `c`.
    pub fn constant(n_vars: usize, c: f64) -> Self {
        let mut p = Self::zero(n_vars);
        p.add_term(vec![0; n_vars], c);
        p
    }

    /// The polynomial `x_i`.
    ///
    /// # Panics
    /// If `i >= n_vars` (a programming error, not a data error).
    pub fn var(n_vars: usize, i: usize) -> Self {
        assert!(
            i < n_vars,
            "variable index {i} out of range for {n_vars} variables"
        );
        let mut exps = vec![0; n_vars];
        exps[i] = 1;
        let mut p = Self::zero(n_vars);
        p.add_term(exps, 1.0);
        p
    }

    /// Adds `coeff · x^exps` to `self`, merging with an existing term.
    ///
    /// # Panics
    /// If `exps.len() != n_vars`.
    pub fn add_term(&mut self, exps: Exponents, coeff: f64) {
        assert_eq!(exps.len(), self.n_vars, "exponent vector of wrong length");
        if coeff == 0.0 {
            return;
        }
        let entry = self.terms.entry(exps).or_insert(0.0);
        *entry += coeff;
        if *entry == 0.0 {
            // Exact cancellation: keep the canonical form free of zero terms.
            self.terms.retain(|_, c| *c != 0.0);
        }
    }

    /// Number of variables.
    pub fn n_vars(&self) -> usize {
        self.n_vars
    }

    /// Number of non-zero terms.
    pub fn n_terms(&self) -> usize {
        self.terms.len()
    }

    /// Whether this is the zero polynomial.
    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }

    /// Terms in canonical (lexicographic exponent) order.
    pub fn terms(&self) -> impl Iterator<Item = (&Exponents, f64)> {
        self.terms.iter().map(|(e, c)| (e, *c))
    }

    /// Coefficient of `x^exps` (0 when absent).
    pub fn coeff(&self, exps: &[u32]) -> f64 {
        self.terms.get(exps).copied().unwrap_or(0.0)
    }

    /// Total degree (0 for constants, and for the zero polynomial).
    pub fn degree(&self) -> u32 {
        self.terms
            .keys()
            .map(|e| e.iter().sum::<u32>())
            .max()
            .unwrap_or(0)
    }

    /// Largest absolute coefficient (0 for the zero polynomial).
    pub fn max_abs_coeff(&self) -> f64 {
        self.terms.values().fold(0.0, |m, c| m.max(c.abs()))
    }

    /// Value at `point`.
    ///
    /// # Panics
    /// If `point.len() != n_vars`.
    pub fn eval(&self, point: &[f64]) -> f64 {
        assert_eq!(point.len(), self.n_vars, "point of wrong dimension");
        self.terms.iter().map(|(e, c)| c * monomial(e, point)).sum()
    }

    /// Σ |c_α| |point^α|: the magnitude of the terms at `point`.
    ///
    /// The rounding error of evaluating the polynomial in floating point is bounded by a
    /// small multiple of `eps · eval_abs`, so residuals are judged relative to this scale.
    pub fn eval_abs(&self, point: &[f64]) -> f64 {
        assert_eq!(point.len(), self.n_vars, "point of wrong dimension");
        self.terms
            .iter()
            .map(|(e, c)| (c * monomial(e, point)).abs())
            .sum()
    }

    /// Partial derivative with respect to variable `i`.
    pub fn derivative(&self, i: usize) -> Self {
        assert!(i < self.n_vars, "variable index out of range");
        let mut d = Self::zero(self.n_vars);
        for (e, c) in &self.terms {
            if e[i] > 0 {
                let mut e2 = e.clone();
                e2[i] -= 1;
                d.add_term(e2, c * f64::from(e[i]));
            }
        }
        d
    }

    /// All partial derivatives, in variable order.
    pub fn gradient(&self) -> Vec<Self> {
        (0..self.n_vars).map(|i| self.derivative(i)).collect()
    }

    /// `self · c`.
    pub fn scale(&self, c: f64) -> Self {
        let mut out = Self::zero(self.n_vars);
        for (e, v) in &self.terms {
            out.add_term(e.clone(), v * c);
        }
        out
    }

    /// `self` divided by its largest absolute coefficient, so that it is 1 (how the homotopy
    /// systems take their equations: rescaling an equation does not move its zeros).
    pub fn normalized(&self) -> Self {
        self.scale(1.0 / self.max_abs_coeff())
    }

    /// `self^k` by repeated squaring.
    pub fn pow(&self, mut k: u32) -> Self {
        let mut base = self.clone();
        let mut acc = Self::constant(self.n_vars, 1.0);
        while k > 0 {
            if k & 1 == 1 {
                acc = &acc * &base;
            }
            base = &base * &base;
            k >>= 1;
        }
        acc
    }

    /// Substitutes `x_i^2 → rhs` repeatedly (for as long as some term has `x_i` to a power ≥ 2).
    ///
    /// With `rhs` free of `x_i`, this is the normal form modulo `x_i^2 − rhs`; the five-bar uses
    /// it with `s^2 → 1 − c^2` to reduce modulo the Pythagorean identities.
    pub fn reduce_square(&self, i: usize, rhs: &Self) -> Self {
        assert!(i < self.n_vars, "variable index out of range");
        assert_eq!(rhs.n_vars, self.n_vars, "mismatched variable counts");
        assert!(
            rhs.terms.keys().all(|e| e[i] == 0),
            "rhs must not contain the reduced variable"
        );
        let mut out = Self::zero(self.n_vars);
        for (e, c) in &self.terms {
            let k = e[i] / 2;
            let mut e_rest = e.clone();
            e_rest[i] -= 2 * k;
            let mut mono = Self::zero(self.n_vars);
            mono.add_term(e_rest, *c);
            out = &out + &(&mono * &rhs.pow(k));
        }
        out
    }

    /// The same polynomial in a larger variable space: variable `i` becomes variable
    /// `var_map[i]` of `n_vars`.
    pub fn embed(&self, n_vars: usize, var_map: &[usize]) -> Self {
        assert_eq!(var_map.len(), self.n_vars, "one target index per variable");
        let mut out = Self::zero(n_vars);
        for (e, c) in &self.terms {
            let mut e2 = vec![0; n_vars];
            for (i, &k) in e.iter().enumerate() {
                e2[var_map[i]] += k;
            }
            out.add_term(e2, *c);
        }
        out
    }

    /// Fixes the last `values.len()` variables at `values`: a polynomial in the remaining
    /// `n_vars − values.len()` variables.
    pub fn specialize_tail(&self, values: &[f64]) -> Self {
        let keep = self.n_vars - values.len();
        let mut out = Self::zero(keep);
        for (e, c) in &self.terms {
            let factor: f64 = e[keep..]
                .iter()
                .zip(values)
                .map(|(k, v)| v.powi(*k as i32))
                .product();
            out.add_term(e[..keep].to_vec(), c * factor);
        }
        out
    }

    /// Drops terms with `|c| <= tol`.
    pub fn prune(&self, tol: f64) -> Self {
        let mut out = Self::zero(self.n_vars);
        for (e, c) in &self.terms {
            if c.abs() > tol {
                out.add_term(e.clone(), *c);
            }
        }
        out
    }

    /// Composition with an affine map: returns `q(y) = self(M·y + b)`, where `M` is
    /// `n_vars × n_vars` in row-major order.
    pub fn compose_affine(&self, m_row_major: &[f64], b: &[f64]) -> Self {
        let n = self.n_vars;
        assert_eq!(m_row_major.len(), n * n, "matrix of wrong size");
        assert_eq!(b.len(), n, "offset of wrong size");
        let images: Vec<Self> = (0..n)
            .map(|i| {
                let mut p = Self::constant(n, b[i]);
                for j in 0..n {
                    p = &p + &Self::var(n, j).scale(m_row_major[i * n + j]);
                }
                p
            })
            .collect();
        let mut out = Self::zero(n);
        for (e, c) in &self.terms {
            let mut term = Self::constant(n, *c);
            for (i, &k) in e.iter().enumerate() {
                if k > 0 {
                    term = &term * &images[i].pow(k);
                }
            }
            out = &out + &term;
        }
        out
    }
}

fn monomial(exps: &[u32], point: &[f64]) -> f64 {
    exps.iter()
        .zip(point)
        .filter(|(k, _)| **k > 0)
        .map(|(k, x)| x.powi(*k as i32))
        .product()
}

impl Add for &Poly {
    type Output = Poly;
    fn add(self, rhs: &Poly) -> Poly {
        assert_eq!(self.n_vars, rhs.n_vars, "mismatched variable counts");
        let mut out = self.clone();
        for (e, c) in &rhs.terms {
            out.add_term(e.clone(), *c);
        }
        out
    }
}

impl Sub for &Poly {
    type Output = Poly;
    fn sub(self, rhs: &Poly) -> Poly {
        self + &(-rhs)
    }
}

impl Neg for &Poly {
    type Output = Poly;
    fn neg(self) -> Poly {
        self.scale(-1.0)
    }
}

impl Mul for &Poly {
    type Output = Poly;
    fn mul(self, rhs: &Poly) -> Poly {
        assert_eq!(self.n_vars, rhs.n_vars, "mismatched variable counts");
        let mut out = Poly::zero(self.n_vars);
        for (e1, c1) in &self.terms {
            for (e2, c2) in &rhs.terms {
                let e: Exponents = e1.iter().zip(e2).map(|(a, b)| a + b).collect();
                out.add_term(e, c1 * c2);
            }
        }
        out
    }
}

impl Add for Poly {
    type Output = Poly;
    fn add(self, rhs: Poly) -> Poly {
        &self + &rhs
    }
}

impl Sub for Poly {
    type Output = Poly;
    fn sub(self, rhs: Poly) -> Poly {
        &self - &rhs
    }
}

impl Mul for Poly {
    type Output = Poly;
    fn mul(self, rhs: Poly) -> Poly {
        &self * &rhs
    }
}

impl Mul<f64> for &Poly {
    type Output = Poly;
    fn mul(self, rhs: f64) -> Poly {
        self.scale(rhs)
    }
}

impl Mul<f64> for Poly {
    type Output = Poly;
    fn mul(self, rhs: f64) -> Poly {
        self.scale(rhs)
    }
}

impl fmt::Display for Poly {
    /// Prints with variables named `x0, x1, …`; see [`Poly::display_with`] for own names.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let names: Vec<String> = (0..self.n_vars).map(|i| format!("x{i}")).collect();
        let refs: Vec<&str> = names.iter().map(String::as_str).collect();
        f.write_str(&self.display_with(&refs))
    }
}

impl Poly {
    /// Human-readable form with the given variable names.
    pub fn display_with(&self, names: &[&str]) -> String {
        assert_eq!(names.len(), self.n_vars, "one name per variable");
        if self.terms.is_empty() {
            return "0".to_owned();
        }
        let mut s = String::new();
        // Highest degree first reads more naturally.
        let mut terms: Vec<_> = self.terms.iter().collect();
        terms.sort_by(|a, b| {
            let da: u32 = a.0.iter().sum();
            let db: u32 = b.0.iter().sum();
            db.cmp(&da).then_with(|| b.0.cmp(a.0))
        });
        for (k, (e, c)) in terms.into_iter().enumerate() {
            let sign = if *c < 0.0 { "-" } else { "+" };
            if k == 0 {
                if *c < 0.0 {
                    s.push('-');
                }
            } else {
                s.push_str(&format!(" {sign} "));
            }
            let mono: Vec<String> = e
                .iter()
                .zip(names)
                .filter(|(k, _)| **k > 0)
                .map(|(k, n)| {
                    if *k == 1 {
                        (*n).to_owned()
                    } else {
                        format!("{n}^{k}")
                    }
                })
                .collect();
            if mono.is_empty() {
                s.push_str(&format!("{}", c.abs()));
            } else {
                s.push_str(&format!("{}*{}", c.abs(), mono.join("*")));
            }
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn xy() -> (Poly, Poly) {
        (Poly::var(2, 0), Poly::var(2, 1))
    }

    #[test]
    fn arithmetic_and_eval() {
        let (x, y) = xy();
        // (x + 2y)^2 = x^2 + 4xy + 4y^2
        let p = (&x + &y.scale(2.0)).pow(2);
        assert_eq!(p.n_terms(), 3);
        assert_eq!(p.coeff(&[2, 0]), 1.0);
        assert_eq!(p.coeff(&[1, 1]), 4.0);
        assert_eq!(p.coeff(&[0, 2]), 4.0);
        assert_eq!(p.degree(), 2);
        assert_eq!(p.eval(&[1.5, -0.25]), (1.5f64 - 0.5).powi(2));
    }

    #[test]
    fn cancellation_leaves_canonical_zero() {
        let (x, y) = xy();
        let p = &(&x * &y) - &(&y * &x);
        assert!(p.is_zero());
        assert_eq!(p, Poly::zero(2));
    }

    #[test]
    fn derivative_matches_power_rule() {
        let (x, y) = xy();
        let p = &x.pow(3) * &y.pow(2); // x^3 y^2
        let dx = p.derivative(0);
        assert_eq!(dx.coeff(&[2, 2]), 3.0);
        let dy = p.derivative(1);
        assert_eq!(dy.coeff(&[3, 1]), 2.0);
        assert!(Poly::constant(2, 5.0).derivative(0).is_zero());
    }

    #[test]
    fn reduce_square_is_normal_form_mod_pythagoras() {
        // s^4 mod (s^2 - (1 - c^2)) = (1 - c^2)^2
        let (c, s) = xy();
        let one_minus_c2 = &Poly::constant(2, 1.0) - &c.pow(2);
        let r = s.pow(4).reduce_square(1, &one_minus_c2);
        assert_eq!(r, one_minus_c2.pow(2));
        // odd powers keep one factor of s
        let r3 = s.pow(3).reduce_square(1, &one_minus_c2);
        assert_eq!(r3, &s * &one_minus_c2);
    }

    #[test]
    fn compose_affine_matches_pointwise() {
        let (x, y) = xy();
        let p = &(&x.pow(2) * &y) + &x.scale(3.0);
        let m = [0.6, -0.8, 0.8, 0.6];
        let b = [0.3, -1.2];
        let q = p.compose_affine(&m, &b);
        for pt in [[0.1, 0.2], [-1.0, 2.5], [3.0, -0.7]] {
            let img = [
                m[0] * pt[0] + m[1] * pt[1] + b[0],
                m[2] * pt[0] + m[3] * pt[1] + b[1],
            ];
            let lhs = q.eval(&pt);
            let rhs = p.eval(&img);
            assert!(
                (lhs - rhs).abs() <= 1e-12 * (1.0 + rhs.abs()),
                "{lhs} vs {rhs}"
            );
        }
    }

    #[test]
    fn embed_moves_variables() {
        let (x, y) = xy();
        let p = &(&x * &y.pow(2)) + &x;
        let q = p.embed(4, &[3, 1]);
        assert_eq!(q.coeff(&[0, 2, 0, 1]), 1.0);
        assert_eq!(q.coeff(&[0, 0, 0, 1]), 1.0);
        assert_eq!(q.eval(&[9.0, 2.0, 9.0, 3.0]), p.eval(&[3.0, 2.0]));
    }

    #[test]
    fn specialize_tail_fixes_variables() {
        let (x, y) = xy();
        let p = &(&x * &y.pow(2)) + &y.scale(3.0);
        let q = p.specialize_tail(&[2.0]);
        assert_eq!(q.n_vars(), 1);
        assert_eq!(q.eval(&[1.5]), p.eval(&[1.5, 2.0]));
    }

    #[test]
    fn display_is_readable() {
        let (x, y) = xy();
        let p = &(&x.pow(2) - &y.scale(2.0)) + &Poly::constant(2, 1.0);
        assert_eq!(p.display_with(&["x", "y"]), "1*x^2 - 2*y + 1");
    }
}
