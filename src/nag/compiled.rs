//! Expanded monomials: the fast evaluator [`super::system::PolySystem`] uses when every term
//! has total degree (variables and parameters together) at most [`MAX_DEGREE`].
//!
//! A term c·x^α·p^β is stored as its coefficient, its equation, and its inputs listed with
//! repetition (x₀²·p₁ → [x₀, x₀, p₁]; inputs are the variables followed by the parameters),
//! grouped by degree and by how many of them are variables. Each group has its own loop whose
//! product and partial derivatives unroll: no power table, no exponent arithmetic, no
//! per-factor branch (2.4 % fewer instructions per segment path with the variable count a
//! constant of the loop than read from each term, session 17). The derivative with
//! respect to a repeated input is the sum over its positions (∂(x₀·x₀)/∂x₀ = x₀ + x₀), so
//! exponents need no special case. A variable's partial goes to its precomputed slot of the
//! Jacobian, a parameter's is multiplied into Σ ∂f/∂p·dp at once (no buffer of parameter
//! partials to clear and copy out). The five-bar's
//! distance systems (degree ≤ 2 in the variables, ≤ 4 with the parameters and homogenising
//! coordinates) and katsura-n take this path; systems with higher-degree terms (cyclic-n) keep
//! the general evaluator. The two give the same values to rounding (tested in `system.rs`).
//!
//! For the predictor's Taylor coefficients ([`ExpandedTerms::taylor_coefficient`]) the terms
//! of degree ≤ 2 are also kept sorted by how many of their inputs are parameters: on a path's
//! series (the variables' known below the order asked for, the parameters' affine in s)
//! most of a term's series products are zero and are left out; so are those of the terms of
//! degree 3 with one variable (x·p·p).

use super::C64;
use super::series::{MAX_SERIES_ORDER, Series, series_mul_n};

/// Highest total degree of a term the expanded form takes.
pub const MAX_DEGREE: usize = 4;

#[derive(Clone, Copy, Debug)]
struct Monomial<const D: usize> {
    coeff: C64,
    eq: u32,
    /// Input indices, with repetition, variables first.
    inputs: [u32; D],
    /// How many of the positions are variables (the first `n_x`).
    n_x: u32,
    /// Per position: a variable's slot in the Jacobian (row eq, stride n_vars), a
    /// parameter's index in dp.
    dest: [u32; D],
}

/// A term of degree ≤ 2 for [`ExpandedTerms::taylor_coefficient`]: coefficient, equation
/// and inputs (variables before parameters; a degree-1 term repeats nothing, `b` unused).
#[derive(Clone, Copy, Debug)]
struct TaylorTerm {
    coeff: C64,
    eq: u32,
    a: u32,
    b: u32,
}

/// A term c·x_a·p_b·p_c for [`ExpandedTerms::taylor_coefficient`].
#[derive(Clone, Copy, Debug)]
struct TaylorTermXpp {
    coeff: C64,
    eq: u32,
    a: u32,
    b: u32,
    c: u32,
}

/// The terms of degree ≤ 2 sorted by how many of their inputs are parameters, and those of
/// degree 3 with one variable, for the Taylor coefficients of a path (see
/// [`ExpandedTerms::taylor_coefficient`]); the other terms of degrees 3 and 4 take the general
/// series product over their classes in [`ExpandedTerms`].
#[derive(Clone, Debug, Default)]
struct TaylorTerms {
    /// c·p.
    p: Vec<TaylorTerm>,
    /// c·x_a·x_b.
    xx: Vec<TaylorTerm>,
    /// c·x_a·p_b.
    xp: Vec<TaylorTerm>,
    /// c·p_a·p_b.
    pp: Vec<TaylorTerm>,
    /// c·x_a·p_b·p_c (the line's s·u_i·u_i in the five-bar's segment system): the class
    /// `d3[1]`, with the parameters indexed from 0.
    xpp: Vec<TaylorTermXpp>,
}

/// The terms of a system in expanded form (see the module docs).
#[derive(Clone, Debug)]
pub struct ExpandedTerms {
    /// Inputs below this index are variables, the others parameters.
    n_vars: usize,
    constants: Vec<(u32, C64)>,
    /// The terms of degree D, by how many of their inputs are variables (`dD[n_x]`): the
    /// Jacobian loop of each class has a constant trip count ([`accumulate`]).
    d1: [Vec<Monomial<1>>; 2],
    d2: [Vec<Monomial<2>>; 3],
    d3: [Vec<Monomial<3>>; 4],
    d4: [Vec<Monomial<4>>; 5],
    taylor: TaylorTerms,
}

impl ExpandedTerms {
    /// No terms yet; inputs below `n_vars` are variables, the others parameters.
    pub fn new(n_vars: usize) -> Self {
        Self {
            n_vars,
            constants: Vec::new(),
            d1: Default::default(),
            d2: Default::default(),
            d3: Default::default(),
            d4: Default::default(),
            taylor: TaylorTerms::default(),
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
        let n_vars = self.n_vars as u32;
        fn mono<const D: usize>(coeff: C64, eq: u32, n_vars: u32, inputs: &[u32]) -> Monomial<D> {
            let mut m = Monomial {
                coeff,
                eq,
                inputs: [0; D],
                n_x: 0,
                dest: [0; D],
            };
            m.inputs.copy_from_slice(&inputs[..D]);
            for k in 0..D {
                let input = m.inputs[k];
                if input < n_vars {
                    m.n_x += 1;
                    m.dest[k] = eq * n_vars + input;
                } else {
                    m.dest[k] = input - n_vars;
                }
            }
            m
        }
        // Inputs sorted: the variables of a term come before its parameters.
        inputs[..d].sort_unstable();
        let is_param = |i: u32| i >= n_vars;
        // Taylor terms index the variables and the parameters separately.
        let tt = |a: u32, b: u32| TaylorTerm {
            coeff,
            eq: eq32,
            a,
            b,
        };
        match d {
            1 if is_param(inputs[0]) => self.taylor.p.push(tt(inputs[0] - n_vars, 0)),
            2 => match (is_param(inputs[0]), is_param(inputs[1])) {
                (false, false) => self.taylor.xx.push(tt(inputs[0], inputs[1])),
                (false, true) => self.taylor.xp.push(tt(inputs[0], inputs[1] - n_vars)),
                _ => self
                    .taylor
                    .pp
                    .push(tt(inputs[0] - n_vars, inputs[1] - n_vars)),
            },
            3 if !is_param(inputs[0]) && is_param(inputs[1]) => {
                self.taylor.xpp.push(TaylorTermXpp {
                    coeff,
                    eq: eq32,
                    a: inputs[0],
                    b: inputs[1] - n_vars,
                    c: inputs[2] - n_vars,
                })
            }
            _ => {}
        }
        match d {
            0 => self.constants.push((eq32, coeff)),
            1 => {
                let m = mono(coeff, eq32, n_vars, &inputs);
                self.d1[m.n_x as usize].push(m)
            }
            2 => {
                let m = mono(coeff, eq32, n_vars, &inputs);
                self.d2[m.n_x as usize].push(m)
            }
            3 => {
                let m = mono(coeff, eq32, n_vars, &inputs);
                self.d3[m.n_x as usize].push(m)
            }
            _ => {
                let m = mono(coeff, eq32, n_vars, &inputs);
                self.d4[m.n_x as usize].push(m)
            }
        }
        true
    }

    /// At the inputs `v` (variables then parameters): the values into `values`, ∂f/∂x into
    /// `jac` (row-major, one row of n_vars per equation) and, for a direction `dp` in
    /// parameter space, Σ_j ∂f/∂p_j · dp_j into `dvalues_dp` (zero without one). The
    /// parameters' partials go straight into that sum, never into a buffer of their own.
    pub fn evaluate(
        &self,
        v: &[C64],
        dp: Option<&[C64]>,
        values: &mut [C64],
        jac: &mut [C64],
        dvalues_dp: &mut [C64],
    ) {
        let zero = C64::new(0.0, 0.0);
        values.fill(zero);
        jac.fill(zero);
        dvalues_dp.fill(zero);
        for &(eq, c) in &self.constants {
            values[eq as usize] += c;
        }
        let dp = dp.unwrap_or(&[]);
        let out = &mut (values, jac, dvalues_dp);
        accumulate::<1, 0>(&self.d1[0], v, dp, out);
        accumulate::<1, 1>(&self.d1[1], v, dp, out);
        accumulate::<2, 0>(&self.d2[0], v, dp, out);
        accumulate::<2, 1>(&self.d2[1], v, dp, out);
        accumulate::<2, 2>(&self.d2[2], v, dp, out);
        accumulate::<3, 0>(&self.d3[0], v, dp, out);
        accumulate::<3, 1>(&self.d3[1], v, dp, out);
        accumulate::<3, 2>(&self.d3[2], v, dp, out);
        accumulate::<3, 3>(&self.d3[3], v, dp, out);
        accumulate::<4, 0>(&self.d4[0], v, dp, out);
        accumulate::<4, 1>(&self.d4[1], v, dp, out);
        accumulate::<4, 2>(&self.d4[2], v, dp, out);
        accumulate::<4, 3>(&self.d4[3], v, dp, out);
        accumulate::<4, 4>(&self.d4[4], v, dp, out);
    }

    /// Values only.
    pub fn evaluate_values(&self, v: &[C64], values: &mut [C64]) {
        values.fill(C64::new(0.0, 0.0));
        for &(eq, c) in &self.constants {
            values[eq as usize] += c;
        }
        for class in &self.d1 {
            accumulate_values(class, v, values);
        }
        for class in &self.d2 {
            accumulate_values(class, v, values);
        }
        for class in &self.d3 {
            accumulate_values(class, v, values);
        }
        for class in &self.d4 {
            accumulate_values(class, v, values);
        }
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
        for t in self.d1.iter().flatten() {
            let a = &s[t.inputs[0] as usize];
            let o = &mut out[t.eq as usize];
            for c in 0..TOP {
                o[c] += t.coeff * a[N - TOP + c];
            }
        }
        for class in &self.d2 {
            series_accumulate::<2, N, TOP>(class, s, out);
        }
        for class in &self.d3 {
            series_accumulate::<3, N, TOP>(class, s, out);
        }
        for class in &self.d4 {
            series_accumulate::<4, N, TOP>(class, s, out);
        }
    }
}

impl ExpandedTerms {
    /// The s^order coefficient (1 ≤ order ≤ [`MAX_SERIES_ORDER`]) of each equation on the
    /// series of the variables `x` and of the parameters `p` (`inputs`: scratch for both side
    /// by side), for the Taylor coefficients of a path: the variables' series must
    /// be zero from `order` up (the coefficient being solved for and beyond), the
    /// parameters' affine in s (zero from 2 up), as the predictor's are. The same result as
    /// [`Self::series_top`]`::<order + 1, 1>`, without the products that are zero then: for a
    /// term x_a·x_b only Σ_{0<i<order} a_i b_{order−i}, for x_a·p_b only a_{order−1}·b_1, for
    /// x_a·p_b·p_c only x_{order−1}·q_1 + x_{order−2}·q_2 (q = p_b·p_c), for x_a alone
    /// nothing. (On the end-point distance system, all of whose terms have degree ≤ 2, that
    /// is 3 products per term over the orders 1–3 instead of 9; the segment system's terms
    /// of degree 3 are all x·p·p, and before they had their own case, copying the inputs and
    /// multiplying out their series took about half of the segment paths' Taylor work.)
    pub fn taylor_coefficient(
        &self,
        order: usize,
        x: &[Series],
        p: &[Series],
        inputs: &mut [Series],
        out: &mut [C64],
    ) {
        assert!(
            (1..=MAX_SERIES_ORDER).contains(&order),
            "series order {order} out of range 1..={MAX_SERIES_ORDER}"
        );
        let zero = C64::new(0.0, 0.0);
        debug_assert!(x.iter().all(|v| v[order..].iter().all(|c| *c == zero)));
        debug_assert!(p.iter().all(|v| v[2..].iter().all(|c| *c == zero)));
        out.fill(zero);
        let t = &self.taylor;
        if order == 1 {
            for m in &t.p {
                out[m.eq as usize] += m.coeff * p[m.a as usize][1];
            }
        }
        match order {
            1 => {}
            2 => xx_coefficient::<2>(&t.xx, x, out),
            3 => xx_coefficient::<3>(&t.xx, x, out),
            _ => xx_coefficient::<4>(&t.xx, x, out),
        }
        for m in &t.xp {
            out[m.eq as usize] += m.coeff * (x[m.a as usize][order - 1] * p[m.b as usize][1]);
        }
        if order <= 2 {
            for m in &t.pp {
                let (a, b) = (&p[m.a as usize], &p[m.b as usize]);
                let v = if order == 1 {
                    a[0] * b[1] + a[1] * b[0]
                } else {
                    a[1] * b[1]
                };
                out[m.eq as usize] += m.coeff * v;
            }
        }
        // x·p·p: with q = p_b·p_c (degree 2 in s), Σ_{i<order} x_i q_{order−i}.
        for m in &t.xpp {
            let (x, b, c) = (&x[m.a as usize], &p[m.b as usize], &p[m.c as usize]);
            let q1 = b[0] * c[1] + b[1] * c[0];
            let mut v = x[order - 1] * q1;
            if order >= 2 {
                v += x[order - 2] * (b[1] * c[1]);
            }
            out[m.eq as usize] += m.coeff * v;
        }
        // The other terms of degrees 3 and 4: the general product on the inputs side by side.
        if self.d3_but_xpp().iter().all(|c| c.is_empty()) && self.d4.iter().all(Vec::is_empty) {
            return;
        }
        inputs[..x.len()].copy_from_slice(x);
        inputs[x.len()..x.len() + p.len()].copy_from_slice(p);
        let out1: &mut [[C64; 1]] = out.as_chunks_mut::<1>().0;
        match order {
            1 => self.higher_degrees::<2>(inputs, out1),
            2 => self.higher_degrees::<3>(inputs, out1),
            3 => self.higher_degrees::<4>(inputs, out1),
            _ => self.higher_degrees::<5>(inputs, out1),
        }
    }

    /// The classes of degree 3 the Taylor kernel takes by the general series product: all but
    /// x·p·p (one variable), which has its own formula.
    fn d3_but_xpp(&self) -> [&Vec<Monomial<3>>; 3] {
        [&self.d3[0], &self.d3[2], &self.d3[3]]
    }

    /// The terms of degree 3 other than x·p·p and those of degree 4, by the general series
    /// product.
    fn higher_degrees<const N: usize>(&self, s: &[Series], out: &mut [[C64; 1]]) {
        for class in self.d3_but_xpp() {
            series_accumulate::<3, N, 1>(class, s, out);
        }
        for class in &self.d4 {
            series_accumulate::<4, N, 1>(class, s, out);
        }
    }
}

/// Σ_{0<i<K} a_i b_{K−i} for each term x_a·x_b (the products with a_K or b_K, zero on a
/// path's series, left out).
#[inline(always)]
fn xx_coefficient<const K: usize>(terms: &[TaylorTerm], s: &[Series], out: &mut [C64]) {
    sum_by_equation(
        terms,
        |m| m.eq,
        out,
        |m| {
            let (a, b) = (&s[m.a as usize], &s[m.b as usize]);
            let mut v = a[1] * b[K - 1];
            for i in 2..K {
                v += a[i] * b[K - i];
            }
            m.coeff * v
        },
    );
}

/// out[eq(t)] += value(t) for every term. Terms come grouped by equation (as they are
/// pushed; any order gives the same sums, only slower): the sums of one equation run in two
/// registers, alternately, and go to `out` once, instead of chaining every addition of an
/// equation through memory (a store-to-load round trip each).
#[inline(always)]
fn sum_by_equation<T>(
    terms: &[T],
    eq: impl Fn(&T) -> u32,
    out: &mut [C64],
    value: impl Fn(&T) -> C64,
) {
    let Some(first) = terms.first() else {
        return;
    };
    let mut sums = EquationSums::new(eq(first));
    let mut pairs = terms.chunks_exact(2);
    for pair in &mut pairs {
        if eq(&pair[0]) == sums.current && eq(&pair[1]) == sums.current {
            sums.even += value(&pair[0]);
            sums.odd += value(&pair[1]);
        } else {
            for t in pair {
                sums.add(eq(t), value(t), out);
            }
        }
    }
    for t in pairs.remainder() {
        sums.add(eq(t), value(t), out);
    }
    sums.add(u32::MAX, C64::new(0.0, 0.0), out);
}

/// The running sums of [`sum_by_equation`]: the equation being summed and its two partial
/// sums.
struct EquationSums {
    current: u32,
    even: C64,
    odd: C64,
}

impl EquationSums {
    #[inline(always)]
    fn new(eq: u32) -> Self {
        let zero = C64::new(0.0, 0.0);
        Self {
            current: eq,
            even: zero,
            odd: zero,
        }
    }

    /// Adds `v` to equation `eq`, first flushing the sums of the current equation to `out`
    /// when `eq` is another (`u32::MAX`: flush only, at the end).
    #[inline(always)]
    fn add(&mut self, eq: u32, v: C64, out: &mut [C64]) {
        if eq != self.current {
            out[self.current as usize] += self.even + self.odd;
            *self = Self::new(eq);
        }
        self.even += v;
    }
}

/// Values, ∂/∂x and Σ ∂/∂p·dp of the terms of degree D with NX variables among their inputs
/// (the first NX; `dp` empty: no parameter direction, its partials skipped), into `out` =
/// (values, Jacobian, Σ ∂/∂p·dp). With NX a constant the partials stay in registers and
/// every loop unrolls (with the count read from each term, they went through the stack).
#[inline(always)]
fn accumulate<const D: usize, const NX: usize>(
    terms: &[Monomial<D>],
    v: &[C64],
    dp: &[C64],
    out: &mut (&mut [C64], &mut [C64], &mut [C64]),
) {
    let zero = C64::new(0.0, 0.0);
    let (values, jac, dvalues_dp) = out;
    for t in terms {
        debug_assert_eq!(t.n_x as usize, NX);
        let mut f = [zero; D];
        for k in 0..D {
            f[k] = v[t.inputs[k] as usize];
        }
        // prefix[k] = c · Π_{i<k} f_i; the partial at position k is prefix[k] · Π_{i>k} f_i.
        let mut prefix = [zero; D];
        let mut acc = t.coeff;
        for k in 0..D {
            prefix[k] = acc;
            acc *= f[k];
        }
        values[t.eq as usize] += acc;
        let mut partial = [zero; D];
        partial[D - 1] = prefix[D - 1];
        let mut suffix = f[D - 1];
        for k in (0..D - 1).rev() {
            partial[k] = prefix[k] * suffix;
            suffix *= f[k];
        }
        for k in 0..NX {
            jac[t.dest[k] as usize] += partial[k];
        }
        if NX < D && !dp.is_empty() {
            let mut d = zero;
            for k in NX..D {
                d += partial[k] * dp[t.dest[k] as usize];
            }
            dvalues_dp[t.eq as usize] += d;
        }
    }
}

#[inline(always)]
fn accumulate_values<const D: usize>(terms: &[Monomial<D>], v: &[C64], values: &mut [C64]) {
    sum_by_equation(
        terms,
        |t| t.eq,
        values,
        |t| {
            let mut acc = t.coeff;
            for k in 0..D {
                acc *= v[t.inputs[k] as usize];
            }
            acc
        },
    );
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
