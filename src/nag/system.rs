//! Polynomial systems over ℂ with parameters, compiled for allocation-free evaluation.
//!
//! A [`PolySystem`] has `n_vars` variables x and `n_params` parameters p; each equation is a
//! sum of terms `c · x^α · p^β`. It is built from the real [`crate::poly::Poly`] type (whose
//! variables are x followed by p) and from complex linear forms (charts, random slices).
//!
//! Evaluation ([`PolySystem::evaluate`]) fills the values, the Jacobian with respect to x and,
//! for a direction dp in parameter space, the derivative Σ_j ∂f/∂p_j · dp_j, using a
//! precomputed table of powers and per-term prefix/suffix products: no allocation in the loop.
//!
//! While every term has total degree ≤ [`super::compiled::MAX_DEGREE`] (variables and
//! parameters together) the system also keeps its terms in expanded form, and every
//! evaluation below goes through that faster path ([`super::compiled`]); the power tables
//! serve the rest (e.g. cyclic-n), and [`PolySystem::general_only`] forces them for tests.
//!
//! [`PolySystem::evaluate_series_coeffs`] evaluates the system on truncated power series
//! (Taylor mode): given x(s) and p(s) as series in s, it returns the top coefficients (up to
//! order K ≤ [`MAX_SERIES_ORDER`], [`super::series`]) of f(x(s); p(s)). The tracker's predictor reads the path's
//! Taylor coefficients from it (one solve per order with the factorisation it already has).
//!
//! Why one file, past the ~600 lines a file may have (a quarter of it tests): one type, its
//! construction and its three evaluations (values and Jacobian, parameter derivative, series),
//! which must read the same term tables the same way; the series type is
//! [`super::series`], the expanded fast path [`super::compiled`].

use crate::poly::Poly;

use super::C64;
use super::compiled::ExpandedTerms;
use super::series::{MAX_SERIES_ORDER, SERIES_ZERO, Series, series_mul_n};

/// One factor `input^exp` of a term (input = variable index, or n_vars + parameter index).
#[derive(Clone, Copy, Debug)]
struct Factor {
    input: u32,
    exp: u32,
}

#[derive(Clone, Debug)]
struct Term {
    coeff: C64,
    /// Range into `PolySystem::factors`.
    start: u32,
    len: u32,
}

/// A term taken apart ([`PolySystem::term_list`]): equation, coefficient, factors as
/// (input, exponent).
pub(super) type TermParts = (usize, C64, Vec<(usize, u32)>);

/// A square or non-square polynomial system over ℂ with parameters.
#[derive(Clone, Debug)]
pub struct PolySystem {
    n_vars: usize,
    n_params: usize,
    /// Range of terms of each equation.
    equations: Vec<(u32, u32)>,
    terms: Vec<Term>,
    factors: Vec<Factor>,
    /// Highest exponent of each input, for the power table.
    max_exp: Vec<u32>,
    /// Offset of each input's powers in the power table.
    power_offset: Vec<usize>,
    power_len: usize,
    degrees: Vec<u32>,
    /// The same terms in expanded form, while every term's total degree is at most
    /// [`super::compiled::MAX_DEGREE`] (the fast path of every evaluation).
    expanded: Option<Box<ExpandedTerms>>,
}

/// Scratch space for [`PolySystem::evaluate`]; make one per thread with
/// [`PolySystem::workspace`].
#[derive(Clone, Debug)]
pub struct EvalWorkspace {
    powers: Vec<C64>,
    prefix: Vec<C64>,
    series_powers: Vec<Series>,
    /// Variables then parameters (the expanded evaluator's inputs).
    inputs: Vec<C64>,
    series_inputs: Vec<Series>,
}

impl PolySystem {
    /// An empty system (add equations with [`Self::push_poly`] and [`Self::push_linear`]).
    pub fn new(n_vars: usize, n_params: usize) -> Self {
        Self {
            n_vars,
            n_params,
            equations: Vec::new(),
            terms: Vec::new(),
            factors: Vec::new(),
            max_exp: vec![0; n_vars + n_params],
            power_offset: Vec::new(),
            power_len: 0,
            degrees: Vec::new(),
            expanded: Some(Box::new(ExpandedTerms::new(n_vars))),
        }
    }

    /// The same system without its expanded form: every evaluation takes the general
    /// power-table path (to test the two against each other, and to benchmark them).
    pub fn general_only(&self) -> Self {
        Self {
            expanded: None,
            ..self.clone()
        }
    }

    /// Whether evaluation takes the expanded-monomial path ([`super::compiled`]).
    pub fn is_expanded(&self) -> bool {
        self.expanded.is_some()
    }

    /// The system whose equations are `polys`, each a polynomial in `n_vars + n_params`
    /// variables (x first, then p).
    pub fn from_polys(polys: &[Poly], n_vars: usize, n_params: usize) -> Self {
        let mut s = Self::new(n_vars, n_params);
        for p in polys {
            s.push_poly(p);
        }
        s
    }

    /// Appends an equation given by a real polynomial in x ++ p.
    pub fn push_poly(&mut self, p: &Poly) {
        assert_eq!(
            p.n_vars(),
            self.n_vars + self.n_params,
            "polynomial must live in n_vars + n_params variables"
        );
        let terms: Vec<(C64, Vec<u32>)> = p
            .terms()
            .map(|(e, c)| (C64::new(c, 0.0), e.clone()))
            .collect();
        self.push_terms(&terms);
    }

    /// Appends the equation Σ coeffs[i]·x_i + constant = 0 (a chart or a slice).
    pub fn push_linear(&mut self, coeffs: &[C64], constant: C64) {
        assert_eq!(coeffs.len(), self.n_vars, "one coefficient per variable");
        let n = self.n_vars + self.n_params;
        let mut terms = Vec::new();
        for (i, c) in coeffs.iter().enumerate() {
            let mut e = vec![0; n];
            e[i] = 1;
            terms.push((*c, e));
        }
        terms.push((constant, vec![0; n]));
        self.push_terms(&terms);
    }

    /// Appends an equation from complex terms (exponents over x ++ p).
    pub fn push_terms(&mut self, terms: &[(C64, Vec<u32>)]) {
        let n = self.n_vars + self.n_params;
        let first = self.terms.len() as u32;
        let mut degree = 0;
        for (coeff, exps) in terms {
            assert_eq!(exps.len(), n, "exponent vector of wrong length");
            if *coeff == C64::new(0.0, 0.0) {
                continue;
            }
            let start = self.factors.len() as u32;
            let mut d = 0;
            for (input, &exp) in exps.iter().enumerate() {
                if exp > 0 {
                    self.factors.push(Factor {
                        input: input as u32,
                        exp,
                    });
                    self.max_exp[input] = self.max_exp[input].max(exp);
                    if input < self.n_vars {
                        d += exp;
                    }
                }
            }
            degree = degree.max(d);
            let eq = self.equations.len();
            let fs = &self.factors[start as usize..];
            if let Some(x) = &mut self.expanded
                && !x.push(eq, *coeff, fs.iter().map(|f| (f.input, f.exp)))
            {
                self.expanded = None;
            }
            self.terms.push(Term {
                coeff: *coeff,
                start,
                len: self.factors.len() as u32 - start,
            });
        }
        self.equations.push((first, self.terms.len() as u32));
        self.degrees.push(degree);
        self.rebuild_power_table();
    }

    fn rebuild_power_table(&mut self) {
        self.power_offset.clear();
        let mut off = 0;
        for &m in &self.max_exp {
            self.power_offset.push(off);
            off += m as usize + 1;
        }
        self.power_len = off;
    }

    /// Number of variables.
    pub fn n_vars(&self) -> usize {
        self.n_vars
    }

    /// Number of parameters.
    pub fn n_params(&self) -> usize {
        self.n_params
    }

    /// Number of equations.
    pub fn n_equations(&self) -> usize {
        self.equations.len()
    }

    /// Total degree of each equation in the variables (parameters not counted).
    pub fn degrees(&self) -> &[u32] {
        &self.degrees
    }

    /// Number of terms, all equations together.
    pub fn n_terms(&self) -> usize {
        self.terms.len()
    }

    /// Every term as (equation, coefficient, factors as (input, exponent)), inputs numbered
    /// variables first, then parameters: for an evaluator in another number type
    /// ([`super::precise`]).
    pub(super) fn term_list(&self) -> Vec<TermParts> {
        let mut out = Vec::with_capacity(self.terms.len());
        for (eq, &(a, b)) in self.equations.iter().enumerate() {
            for term in &self.terms[a as usize..b as usize] {
                let factors = self.factors[term.start as usize..(term.start + term.len) as usize]
                    .iter()
                    .map(|f| (f.input as usize, f.exp))
                    .collect();
                out.push((eq, term.coeff, factors));
            }
        }
        out
    }

    /// Scratch space for evaluation.
    pub fn workspace(&self) -> EvalWorkspace {
        let max_factors = self.terms.iter().map(|t| t.len as usize).max().unwrap_or(0);
        EvalWorkspace {
            powers: vec![C64::new(0.0, 0.0); self.power_len],
            prefix: vec![C64::new(0.0, 0.0); max_factors + 1],
            series_powers: vec![SERIES_ZERO; self.power_len],
            inputs: vec![C64::new(0.0, 0.0); self.n_vars + self.n_params],
            series_inputs: vec![SERIES_ZERO; self.n_vars + self.n_params],
        }
    }

    fn fill_inputs(&self, x: &[C64], p: &[C64], ws: &mut EvalWorkspace) {
        ws.inputs[..self.n_vars].copy_from_slice(x);
        ws.inputs[self.n_vars..].copy_from_slice(p);
    }

    fn fill_powers(&self, x: &[C64], p: &[C64], ws: &mut EvalWorkspace) {
        for input in 0..self.n_vars + self.n_params {
            let v = if input < self.n_vars {
                x[input]
            } else {
                p[input - self.n_vars]
            };
            let off = self.power_offset[input];
            let mut acc = C64::new(1.0, 0.0);
            ws.powers[off] = acc;
            for k in 1..=self.max_exp[input] as usize {
                acc *= v;
                ws.powers[off + k] = acc;
            }
        }
    }

    /// Coefficients order + 1 − TOP … order of f(x(s); p(s)) into `out` (`TOP` per equation,
    /// lowest first), 1 ≤ order ≤ [`MAX_SERIES_ORDER`]: [`Self::evaluate_series_top`] with its
    /// series length N = order + 1 chosen at run time (one monomorphised kernel per order, so
    /// the series loops unroll).
    pub fn evaluate_series_coeffs<const TOP: usize>(
        &self,
        order: usize,
        x: &[Series],
        p: &[Series],
        ws: &mut EvalWorkspace,
        out: &mut [[C64; TOP]],
    ) {
        match order {
            1 => self.evaluate_series_top::<2, TOP>(x, p, ws, out),
            2 => self.evaluate_series_top::<3, TOP>(x, p, ws, out),
            3 => self.evaluate_series_top::<4, TOP>(x, p, ws, out),
            4 => self.evaluate_series_top::<5, TOP>(x, p, ws, out),
            _ => panic!("series order {order} out of range 1..={MAX_SERIES_ORDER}"),
        }
    }

    /// The s^order coefficient of f(x(s); p(s)) for a path's Taylor coefficients: the
    /// series of x zero from `order` up, those of p affine in s (a parameter homotopy's).
    /// The same as [`Self::evaluate_series_coeffs`]`::<1>`, faster on expanded systems
    /// ([`ExpandedTerms::taylor_coefficient`] leaves out the products that are zero then).
    pub fn evaluate_taylor_coefficient(
        &self,
        order: usize,
        x: &[Series],
        p: &[Series],
        ws: &mut EvalWorkspace,
        out: &mut [C64],
    ) {
        debug_assert_eq!(x.len(), self.n_vars);
        debug_assert_eq!(p.len(), self.n_params);
        let m = self.equations.len();
        if let Some(expanded) = &self.expanded {
            expanded.taylor_coefficient(order, x, p, &mut ws.series_inputs, &mut out[..m]);
            return;
        }
        let out1: &mut [[C64; 1]] = out[..m].as_chunks_mut::<1>().0;
        self.evaluate_series_coeffs::<1>(order, x, p, ws, out1);
    }

    /// The top `TOP` coefficients (orders N − TOP … N − 1) of f(x(s); p(s)) into `out`
    /// (`TOP` per equation, lowest first): each term's last factor is multiplied in for those
    /// coefficients only, which is all a predictor needs (see [`super::pade`]).
    pub fn evaluate_series_top<const N: usize, const TOP: usize>(
        &self,
        x: &[Series],
        p: &[Series],
        ws: &mut EvalWorkspace,
        out: &mut [[C64; TOP]],
    ) {
        debug_assert!(N <= MAX_SERIES_ORDER + 1 && TOP <= N);
        debug_assert_eq!(x.len(), self.n_vars);
        debug_assert_eq!(p.len(), self.n_params);
        if let Some(expanded) = &self.expanded {
            ws.series_inputs[..self.n_vars].copy_from_slice(x);
            ws.series_inputs[self.n_vars..].copy_from_slice(p);
            expanded.series_top::<N, TOP>(&ws.series_inputs, out);
            return;
        }
        let zero = C64::new(0.0, 0.0);
        let head = |u: &Series| -> [C64; N] {
            let mut h = [zero; N];
            h.copy_from_slice(&u[..N]);
            h
        };
        for input in 0..self.n_vars + self.n_params {
            let u = head(if input < self.n_vars {
                &x[input]
            } else {
                &p[input - self.n_vars]
            });
            let off = self.power_offset[input];
            let mut acc = [zero; N];
            acc[0] = C64::new(1.0, 0.0);
            ws.series_powers[off][..N].copy_from_slice(&acc);
            for k in 1..=self.max_exp[input] as usize {
                acc = if k == 1 { u } else { series_mul_n(&acc, &u) };
                ws.series_powers[off + k][..N].copy_from_slice(&acc);
            }
        }
        for (eq, &(a, b)) in self.equations.iter().enumerate() {
            let mut sum = [zero; TOP];
            for term in &self.terms[a as usize..b as usize] {
                let fs = &self.factors[term.start as usize..(term.start + term.len) as usize];
                let power = |f: &Factor| -> &Series {
                    &ws.series_powers[self.power_offset[f.input as usize] + f.exp as usize]
                };
                let Some((last, rest)) = fs.split_last() else {
                    // A constant term: only coefficient 0.
                    if N - TOP == 0 {
                        sum[0] += term.coeff;
                    }
                    continue;
                };
                let last = power(last);
                match rest {
                    [] => {
                        for c in 0..TOP {
                            sum[c] += term.coeff * last[N - TOP + c];
                        }
                    }
                    [first, more @ ..] => {
                        let mut prod = head(power(first));
                        for f in more {
                            prod = series_mul_n(&prod, &head(power(f)));
                        }
                        for c in 0..TOP {
                            let order = N - TOP + c;
                            let mut v = zero;
                            for i in 0..=order {
                                v += prod[i] * last[order - i];
                            }
                            sum[c] += term.coeff * v;
                        }
                    }
                }
            }
            out[eq] = sum;
        }
    }

    /// Values only.
    pub fn evaluate_values(
        &self,
        x: &[C64],
        p: &[C64],
        ws: &mut EvalWorkspace,
        values: &mut [C64],
    ) {
        if let Some(expanded) = &self.expanded {
            self.fill_inputs(x, p, ws);
            expanded.evaluate_values(&ws.inputs, &mut values[..self.equations.len()]);
            return;
        }
        self.fill_powers(x, p, ws);
        for (eq, &(a, b)) in self.equations.iter().enumerate() {
            let mut sum = C64::new(0.0, 0.0);
            for term in &self.terms[a as usize..b as usize] {
                let mut prod = term.coeff;
                for f in &self.factors[term.start as usize..(term.start + term.len) as usize] {
                    prod *= ws.powers[self.power_offset[f.input as usize] + f.exp as usize];
                }
                sum += prod;
            }
            values[eq] = sum;
        }
    }

    /// Values, the Jacobian ∂f/∂x (row-major, `n_equations × n_vars`) and, when `dp` is given,
    /// the directional parameter derivative Σ_j ∂f/∂p_j dp_j.
    #[allow(clippy::too_many_arguments)] // the hot kernel: plain slices, no allocation
    pub fn evaluate(
        &self,
        x: &[C64],
        p: &[C64],
        dp: Option<&[C64]>,
        ws: &mut EvalWorkspace,
        values: &mut [C64],
        jac_x: &mut [C64],
        dvalues_dp: &mut [C64],
    ) {
        debug_assert_eq!(x.len(), self.n_vars);
        debug_assert_eq!(p.len(), self.n_params);
        let n = self.n_vars;
        let zero = C64::new(0.0, 0.0);
        if let Some(expanded) = &self.expanded {
            let m = self.equations.len();
            self.fill_inputs(x, p, ws);
            expanded.evaluate(
                &ws.inputs,
                dp,
                &mut values[..m],
                &mut jac_x[..m * n],
                &mut dvalues_dp[..m],
            );
            return;
        }
        self.fill_powers(x, p, ws);
        jac_x[..self.equations.len() * n].fill(zero);
        for (eq, &(a, b)) in self.equations.iter().enumerate() {
            let mut sum = zero;
            let mut dsum = zero;
            let row = &mut jac_x[eq * n..(eq + 1) * n];
            for term in &self.terms[a as usize..b as usize] {
                let fs = &self.factors[term.start as usize..(term.start + term.len) as usize];
                // prefix[k] = Π_{i<k} factor_i
                ws.prefix[0] = term.coeff;
                for (k, f) in fs.iter().enumerate() {
                    let v = ws.powers[self.power_offset[f.input as usize] + f.exp as usize];
                    ws.prefix[k + 1] = ws.prefix[k] * v;
                }
                sum += ws.prefix[fs.len()];
                // Walk back with the suffix product to get each partial derivative.
                let mut suffix = C64::new(1.0, 0.0);
                for (k, f) in fs.iter().enumerate().rev() {
                    let off = self.power_offset[f.input as usize];
                    let d = ws.powers[off + f.exp as usize - 1] * f64::from(f.exp);
                    let partial = ws.prefix[k] * d * suffix;
                    let input = f.input as usize;
                    if input < n {
                        row[input] += partial;
                    } else if let Some(dp) = dp {
                        dsum += partial * dp[input - n];
                    }
                    suffix *= ws.powers[off + f.exp as usize];
                }
            }
            values[eq] = sum;
            dvalues_dp[eq] = dsum;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_jacobian_and_parameter_derivative() {
        // f = p0 x0^2 x1 + 3 x1 - p0^2,  in (x0, x1; p0)
        let x0 = Poly::var(3, 0);
        let x1 = Poly::var(3, 1);
        let p0 = Poly::var(3, 2);
        let f = &(&(&(&p0 * &x0.pow(2)) * &x1) + &x1.scale(3.0)) - &p0.pow(2);
        let sys = PolySystem::from_polys(&[f], 2, 1);
        let mut ws = sys.workspace();
        let x = [C64::new(0.5, 0.2), C64::new(-1.0, 0.3)];
        let p = [C64::new(2.0, -0.5)];
        let dp = [C64::new(0.1, 0.7)];
        let (mut v, mut j, mut dv) = (
            [C64::default(); 1],
            [C64::default(); 2],
            [C64::default(); 1],
        );
        sys.evaluate(&x, &p, Some(&dp), &mut ws, &mut v, &mut j, &mut dv);
        let expect = p[0] * x[0] * x[0] * x[1] + 3.0 * x[1] - p[0] * p[0];
        assert!((v[0] - expect).norm() < 1e-14);
        let dx0 = p[0] * 2.0 * x[0] * x[1];
        let dx1 = p[0] * x[0] * x[0] + 3.0;
        assert!((j[0] - dx0).norm() < 1e-14 && (j[1] - dx1).norm() < 1e-14);
        let dpp = (x[0] * x[0] * x[1] - 2.0 * p[0]) * dp[0];
        assert!((dv[0] - dpp).norm() < 1e-14);
        let mut v2 = [C64::default(); 1];
        sys.evaluate_values(&x, &p, &mut ws, &mut v2);
        assert_eq!(v2[0], v[0]);
        assert_eq!(sys.degrees(), &[3]);
    }

    /// A random system of 3 equations in (x0, x1, x2; p0, p1) with terms of total degree up
    /// to `max_degree` (variables and parameters together), exponents up to 3.
    fn random_system(rng: &mut crate::nag::Rng, max_degree: u32) -> PolySystem {
        let mut sys = PolySystem::new(3, 2);
        for _ in 0..3 {
            let mut terms = Vec::new();
            while terms.len() < 9 {
                let e: Vec<u32> = (0..5).map(|_| (rng.uniform() * 4.0) as u32).collect();
                if e.iter().sum::<u32>() <= max_degree {
                    terms.push((rng.complex_normal(), e));
                }
            }
            terms.push((rng.complex_normal(), vec![0; 5]));
            sys.push_terms(&terms);
        }
        sys
    }

    /// `count` series with random coefficients 0..`nonzero`, zero above.
    fn random_series(rng: &mut crate::nag::Rng, count: usize, nonzero: usize) -> Vec<Series> {
        (0..count)
            .map(|_| {
                let mut s = SERIES_ZERO;
                for c in &mut s[..nonzero] {
                    *c = rng.complex_normal();
                }
                s
            })
            .collect()
    }

    #[test]
    fn the_expanded_evaluator_agrees_with_the_general_one() {
        let mut rng = crate::nag::Rng::new(17);
        for _ in 0..20 {
            let sys = random_system(&mut rng, 4);
            assert!(sys.is_expanded());
            let general = sys.general_only();
            assert!(!general.is_expanded());
            let (mut ws, mut wg) = (sys.workspace(), general.workspace());
            let x: Vec<C64> = (0..3).map(|_| rng.complex_normal()).collect();
            let p: Vec<C64> = (0..2).map(|_| rng.complex_normal()).collect();
            let dp: Vec<C64> = (0..2).map(|_| rng.complex_normal()).collect();
            let close = |a: &[C64], b: &[C64]| {
                let scale = 1.0 + b.iter().map(|v| v.norm()).fold(0.0, f64::max);
                a.iter()
                    .zip(b)
                    .all(|(u, v)| (u - v).norm() <= 1e-13 * scale)
            };
            let mut out = [[C64::default(); 3]; 2];
            let mut jac = [[C64::default(); 9]; 2];
            let mut dv = [[C64::default(); 3]; 2];
            for (k, (s, w)) in [(&sys, &mut ws), (&general, &mut wg)]
                .into_iter()
                .enumerate()
            {
                s.evaluate(&x, &p, Some(&dp), w, &mut out[k], &mut jac[k], &mut dv[k]);
            }
            assert!(close(&out[0], &out[1]) && close(&jac[0], &jac[1]) && close(&dv[0], &dv[1]));
            let mut vals = [[C64::default(); 3]; 2];
            sys.evaluate_values(&x, &p, &mut ws, &mut vals[0]);
            general.evaluate_values(&x, &p, &mut wg, &mut vals[1]);
            assert!(close(&vals[0], &vals[1]) && close(&vals[0], &out[0]));
            // Series: every order, one and two top coefficients.
            let full = MAX_SERIES_ORDER + 1;
            let (xs, ps) = (
                random_series(&mut rng, 3, full),
                random_series(&mut rng, 2, full),
            );
            for order in 1..=MAX_SERIES_ORDER {
                let mut top1 = [[[C64::default(); 1]; 3]; 2];
                sys.evaluate_series_coeffs::<1>(order, &xs, &ps, &mut ws, &mut top1[0]);
                general.evaluate_series_coeffs::<1>(order, &xs, &ps, &mut wg, &mut top1[1]);
                let mut top2 = [[[C64::default(); 2]; 3]; 2];
                sys.evaluate_series_coeffs::<2>(order, &xs, &ps, &mut ws, &mut top2[0]);
                general.evaluate_series_coeffs::<2>(order, &xs, &ps, &mut wg, &mut top2[1]);
                assert!(
                    close(top1[0].as_flattened(), top1[1].as_flattened()),
                    "order {order}"
                );
                assert!(
                    close(top2[0].as_flattened(), top2[1].as_flattened()),
                    "order {order}"
                );
                // The top of the two-coefficient call is the one-coefficient call.
                for eq in 0..3 {
                    assert!(
                        (top2[0][eq][1] - top1[0][eq][0]).norm()
                            <= 1e-13 * (1.0 + top1[0][eq][0].norm())
                    );
                }
            }
        }
        // A term of degree 5 sends the whole system to the general path.
        let mut sys = PolySystem::new(1, 0);
        sys.push_terms(&[(C64::new(1.0, 0.0), vec![5])]);
        assert!(!sys.is_expanded());
    }

    /// On a path's series (the variables' zero from `order` up, the parameters' affine) the
    /// Taylor kernel, which leaves out the products that are zero there, gives what the
    /// general series evaluation of all the coefficients gives, on systems with terms of
    /// every degree and every mix of variables and parameters.
    #[test]
    fn the_taylor_kernel_agrees_with_the_full_series_on_path_series() {
        let mut rng = crate::nag::Rng::new(29);
        for _ in 0..20 {
            let sys = random_system(&mut rng, 4);
            assert!(sys.is_expanded());
            let general = sys.general_only();
            let (mut ws, mut wg) = (sys.workspace(), general.workspace());
            let ps = random_series(&mut rng, 2, 2);
            for order in 1..=MAX_SERIES_ORDER {
                let xs = random_series(&mut rng, 3, order);
                let mut fast = [C64::default(); 3];
                let mut full = [[C64::default(); 1]; 3];
                let mut fast_general = [C64::default(); 3];
                sys.evaluate_taylor_coefficient(order, &xs, &ps, &mut ws, &mut fast);
                general.evaluate_series_coeffs::<1>(order, &xs, &ps, &mut wg, &mut full);
                general.evaluate_taylor_coefficient(order, &xs, &ps, &mut wg, &mut fast_general);
                for eq in 0..3 {
                    let want = full[eq][0];
                    let tol = 1e-13 * (1.0 + want.norm());
                    assert!(
                        (fast[eq] - want).norm() <= tol,
                        "order {order}, eq {eq}: {} vs {want}",
                        fast[eq]
                    );
                    assert!((fast_general[eq] - want).norm() <= tol);
                }
            }
        }
    }

    #[test]
    fn linear_equations() {
        let mut sys = PolySystem::new(2, 0);
        sys.push_linear(
            &[C64::new(1.0, 1.0), C64::new(2.0, 0.0)],
            C64::new(-1.0, 0.0),
        );
        let mut ws = sys.workspace();
        let x = [C64::new(1.0, 0.0), C64::new(0.0, 1.0)];
        let mut v = [C64::default(); 1];
        sys.evaluate_values(&x, &[], &mut ws, &mut v);
        assert!((v[0] - C64::new(0.0, 3.0)).norm() < 1e-15);
    }
}
