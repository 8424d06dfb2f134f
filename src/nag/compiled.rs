//! Expanded monomials: the fast evaluator [`super::system::PolySystem`] uses when every term
//! has total degree (variables and parameters together) at most [`MAX_DEGREE`].
//!
//! A term c·x^α·p^β is stored as its coefficient, its equation, and its inputs listed with
//! repetition (x₀²·p₁ → [x₀, x₀, p₁]; inputs are the variables followed by the parameters),
//! grouped by degree. Each degree has its own loop whose product and partial derivatives
//! unroll: no power table, no exponent arithmetic, no per-factor branch. The derivative with
//! respect to a repeated input is the sum over its positions (∂(x₀·x₀)/∂x₀ = x₀ + x₀), so
//! exponents need no special case, and each position's partial goes to a precomputed slot of
//! one derivative buffer (equation × input, variables and parameters alike). The five-bar's
//! distance systems (degree ≤ 2 in the variables, ≤ 4 with the parameters and homogenising
//! coordinates) and katsura-n take this path; systems with higher-degree terms (cyclic-n) keep
//! the general evaluator. The two give the same values to rounding (tested in `system.rs`).

use super::C64;
use super::system::{Series, series_mul_n};

/// Highest total degree of a term the expanded form takes.
pub const MAX_DEGREE: usize = 4;

#[derive(Clone, Copy, Debug)]
struct Monomial<const D: usize> {
    coeff: C64,
    eq: u32,
    /// Input indices, with repetition.
    inputs: [u32; D],
    /// Slot of ∂/∂input for each position in the derivative buffer (row eq, stride n_inputs).
    dest: [u32; D],
}

/// The terms of a system in expanded form (see the module docs).
#[derive(Clone, Debug)]
pub struct ExpandedTerms {
    n_inputs: usize,
    constants: Vec<(u32, C64)>,
    d1: Vec<Monomial<1>>,
    d2: Vec<Monomial<2>>,
    d3: Vec<Monomial<3>>,
    d4: Vec<Monomial<4>>,
}

impl ExpandedTerms {
    /// No terms yet, for `n_inputs` inputs (variables + parameters).
    pub fn new(n_inputs: usize) -> Self {
        Self {
            n_inputs,
            constants: Vec::new(),
            d1: Vec::new(),
            d2: Vec::new(),
            d3: Vec::new(),
            d4: Vec::new(),
        }
    }

    /// Adds the term coeff · Π input^exp of equation `eq`; false (nothing added) if its
    /// degree exceeds [`MAX_DEGREE`].
    pub fn push(
        &mut self,
        eq: usize,
        coeff: C64,
        factors: impl Iterator<Item = (u32, u32)>,
    ) -> bool {
        let mut inputs = [0u32; MAX_DEGREE];
        let mut d = 0;
        for (input, exp) in factors {
            for _ in 0..exp {
                if d == MAX_DEGREE {
                    return false;
                }
                inputs[d] = input;
                d += 1;
            }
        }
        let eq32 = eq as u32;
        let row = (eq * self.n_inputs) as u32;
        fn mono<const D: usize>(coeff: C64, eq: u32, row: u32, inputs: &[u32]) -> Monomial<D> {
            let mut m = Monomial {
                coeff,
                eq,
                inputs: [0; D],
                dest: [0; D],
            };
            m.inputs.copy_from_slice(&inputs[..D]);
            for k in 0..D {
                m.dest[k] = row + m.inputs[k];
            }
            m
        }
        match d {
            0 => self.constants.push((eq32, coeff)),
            1 => self.d1.push(mono(coeff, eq32, row, &inputs)),
            2 => self.d2.push(mono(coeff, eq32, row, &inputs)),
            3 => self.d3.push(mono(coeff, eq32, row, &inputs)),
            _ => self.d4.push(mono(coeff, eq32, row, &inputs)),
        }
        true
    }

    /// Values into `values` and every partial derivative into `derivs` (row-major, one row
    /// of `n_inputs` per equation), at the inputs `v` (variables then parameters).
    pub fn evaluate(&self, v: &[C64], values: &mut [C64], derivs: &mut [C64]) {
        let zero = C64::new(0.0, 0.0);
        values.fill(zero);
        derivs.fill(zero);
        for &(eq, c) in &self.constants {
            values[eq as usize] += c;
        }
        accumulate(&self.d1, v, values, derivs);
        accumulate(&self.d2, v, values, derivs);
        accumulate(&self.d3, v, values, derivs);
        accumulate(&self.d4, v, values, derivs);
    }

    /// Values only.
    pub fn evaluate_values(&self, v: &[C64], values: &mut [C64]) {
        values.fill(C64::new(0.0, 0.0));
        for &(eq, c) in &self.constants {
            values[eq as usize] += c;
        }
        accumulate_values(&self.d1, v, values);
        accumulate_values(&self.d2, v, values);
        accumulate_values(&self.d3, v, values);
        accumulate_values(&self.d4, v, values);
    }

    /// The coefficients N − TOP … N − 1 of each equation on the series inputs `s` (only
    /// their first N coefficients are read).
    pub fn series_top<const N: usize, const TOP: usize>(
        &self,
        s: &[Series],
        out: &mut [[C64; TOP]],
    ) {
        let zero = C64::new(0.0, 0.0);
        out.fill([zero; TOP]);
        if N == TOP {
            for &(eq, c) in &self.constants {
                out[eq as usize][0] += c;
            }
        }
        for t in &self.d1 {
            let a = &s[t.inputs[0] as usize];
            let o = &mut out[t.eq as usize];
            for c in 0..TOP {
                o[c] += t.coeff * a[N - TOP + c];
            }
        }
        series_accumulate::<2, N, TOP>(&self.d2, s, out);
        series_accumulate::<3, N, TOP>(&self.d3, s, out);
        series_accumulate::<4, N, TOP>(&self.d4, s, out);
    }
}

#[inline(always)]
fn accumulate<const D: usize>(
    terms: &[Monomial<D>],
    v: &[C64],
    values: &mut [C64],
    derivs: &mut [C64],
) {
    for t in terms {
        let mut f = [C64::new(0.0, 0.0); D];
        for k in 0..D {
            f[k] = v[t.inputs[k] as usize];
        }
        // prefix[k] = c · Π_{i<k} f_i; the partial at position k is prefix[k] · Π_{i>k} f_i.
        let mut prefix = [C64::new(0.0, 0.0); D];
        let mut acc = t.coeff;
        for k in 0..D {
            prefix[k] = acc;
            acc *= f[k];
        }
        values[t.eq as usize] += acc;
        derivs[t.dest[D - 1] as usize] += prefix[D - 1];
        let mut suffix = f[D - 1];
        for k in (0..D - 1).rev() {
            derivs[t.dest[k] as usize] += prefix[k] * suffix;
            suffix *= f[k];
        }
    }
}

#[inline(always)]
fn accumulate_values<const D: usize>(terms: &[Monomial<D>], v: &[C64], values: &mut [C64]) {
    for t in terms {
        let mut acc = t.coeff;
        for k in 0..D {
            acc *= v[t.inputs[k] as usize];
        }
        values[t.eq as usize] += acc;
    }
}

#[inline(always)]
fn series_accumulate<const D: usize, const N: usize, const TOP: usize>(
    terms: &[Monomial<D>],
    s: &[Series],
    out: &mut [[C64; TOP]],
) {
    for t in terms {
        let mut prod = [C64::new(0.0, 0.0); N];
        prod.copy_from_slice(&s[t.inputs[0] as usize][..N]);
        for k in 1..D - 1 {
            prod = series_mul_n(&prod, &s[t.inputs[k] as usize]);
        }
        // Only the top coefficients of the last product are needed.
        let last = &s[t.inputs[D - 1] as usize];
        let o = &mut out[t.eq as usize];
        for c in 0..TOP {
            let order = N - TOP + c;
            let mut sum = C64::new(0.0, 0.0);
            for i in 0..=order {
                sum += prod[i] * last[order - i];
            }
            o[c] += t.coeff * sum;
        }
    }
}
