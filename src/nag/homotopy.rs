//! Homotopies H(x, t), tracked from t = 1 (start) to t = 0 (target), as in
//! HomotopyContinuation.jl; t may be complex (the Cauchy endgame circles t = 0).

use super::C64;
use super::series::{SERIES_ZERO, Series, series_mul};
use super::system::{EvalWorkspace, PolySystem};

/// A square homotopy H: ℂⁿ × ℂ → ℂⁿ.
pub trait Homotopy: Sync {
    /// n.
    fn n(&self) -> usize;
    /// Scratch space for one thread.
    fn workspace(&self) -> HomotopyWorkspace;
    /// H(x, t), ∂H/∂x (row-major n × n) and ∂H/∂t.
    fn evaluate(
        &self,
        x: &[C64],
        t: C64,
        ws: &mut HomotopyWorkspace,
        h: &mut [C64],
        jac: &mut [C64],
        dt: &mut [C64],
    );
    /// H(x, t) only (the simplified Newton iterations of the corrector).
    fn evaluate_values(&self, x: &[C64], t: C64, ws: &mut HomotopyWorkspace, h: &mut [C64]);
    /// The s^order coefficient (1 ≤ order ≤ [`super::series::MAX_SERIES_ORDER`]) of
    /// H(x(s), t0 + dt·s), one per equation, for the series `x` (one per variable;
    /// coefficients from `order` up must be zero: the one being solved for and beyond). The
    /// tracker's predictor reads the path's Taylor coefficients from it.
    #[allow(clippy::too_many_arguments)] // the hot kernel: plain slices, no allocation
    fn taylor_coefficient(
        &self,
        x: &[Series],
        t0: C64,
        dt: C64,
        order: usize,
        ws: &mut HomotopyWorkspace,
        out: &mut [C64],
    );
}

/// Scratch space for homotopy evaluation.
#[derive(Clone, Debug)]
pub struct HomotopyWorkspace {
    eval: Vec<EvalWorkspace>,
    params: Vec<C64>,
    buf_v: Vec<C64>,
    buf_j: Vec<C64>,
    buf_d: Vec<C64>,
    series_params: Vec<Series>,
    series_buf: Vec<Series>,
    series_g: Vec<[C64; 2]>,
    series_f: Vec<[C64; 2]>,
}

/// Products of affine linear forms: equation i is Π_k (a_ik · x + b_ik). The start systems of
/// multihomogeneous homotopies have this shape, and are evaluated in this form (never
/// expanded).
#[derive(Clone, Debug)]
pub struct LinearProducts {
    /// Number of variables.
    pub n_vars: usize,
    /// Per equation, its factors (coefficients, constant).
    pub equations: Vec<Vec<(Vec<C64>, C64)>>,
}

/// Most linear factors per equation of a [`LinearProducts`] system.
pub const MAX_FACTORS: usize = 32;

impl LinearProducts {
    fn evaluate(&self, x: &[C64], values: &mut [C64], jac: &mut [C64]) {
        let n = self.n_vars;
        for (i, factors) in self.equations.iter().enumerate() {
            let row = &mut jac[i * n..(i + 1) * n];
            row.fill(C64::default());
            // Start systems have one factor per unit of degree: a small stack buffer suffices.
            let mut vals = [C64::default(); MAX_FACTORS];
            assert!(factors.len() <= MAX_FACTORS, "too many linear factors");
            for (v, (a, b)) in vals.iter_mut().zip(factors) {
                *v = a.iter().zip(x).map(|(ai, xi)| ai * xi).sum::<C64>() + b;
            }
            let vals = &vals[..factors.len()];
            let mut prefix = C64::new(1.0, 0.0);
            for (k, (a, _)) in factors.iter().enumerate() {
                let rest: C64 = prefix * vals[k + 1..].iter().product::<C64>();
                for (r, ai) in row.iter_mut().zip(a) {
                    *r += rest * ai;
                }
                prefix *= vals[k];
            }
            values[i] = prefix;
        }
    }

    fn evaluate_series(&self, x: &[Series], order: usize, out: &mut [Series]) {
        for (o, factors) in out.iter_mut().zip(&self.equations) {
            let mut prod = SERIES_ZERO;
            prod[0] = C64::new(1.0, 0.0);
            for (a, b) in factors {
                let mut l = SERIES_ZERO;
                l[0] = *b;
                for (ai, xi) in a.iter().zip(x) {
                    for k in 0..=order {
                        l[k] += ai * xi[k];
                    }
                }
                prod = series_mul(&prod, &l, order);
            }
            *o = prod;
        }
    }
}

/// The start system G of a [`StraightLineHomotopy`].
#[derive(Clone, Debug)]
pub enum StartSystem {
    /// A polynomial system (e.g. x_i^{d_i} − x_h^{d_i}).
    Poly(PolySystem),
    /// Products of linear forms (multihomogeneous start systems).
    LinearProducts(LinearProducts),
}

/// H(x, t) = γ t G(x) + (1 − t) F(x) for square parameter-free systems G (start), F (target).
#[derive(Clone, Debug)]
pub struct StraightLineHomotopy {
    /// The start system G.
    pub start: StartSystem,
    /// The target system F.
    pub target: PolySystem,
    /// γ, a random complex number (the γ-trick keeps paths away from singularities for t > 0).
    pub gamma: C64,
}

impl Homotopy for StraightLineHomotopy {
    fn n(&self) -> usize {
        self.target.n_vars()
    }

    fn workspace(&self) -> HomotopyWorkspace {
        let n = self.n();
        HomotopyWorkspace {
            eval: vec![
                match &self.start {
                    StartSystem::Poly(p) => p.workspace(),
                    StartSystem::LinearProducts(_) => PolySystem::new(0, 0).workspace(),
                },
                self.target.workspace(),
            ],
            params: Vec::new(),
            buf_v: vec![C64::default(); n],
            buf_j: vec![C64::default(); n * n],
            buf_d: vec![C64::default(); n],
            series_params: Vec::new(),
            series_buf: vec![SERIES_ZERO; n],
            series_g: vec![[C64::default(); 2]; n],
            series_f: vec![[C64::default(); 2]; n],
        }
    }

    fn evaluate(
        &self,
        x: &[C64],
        t: C64,
        ws: &mut HomotopyWorkspace,
        h: &mut [C64],
        jac: &mut [C64],
        dt: &mut [C64],
    ) {
        let n = self.n();
        let (ws_g, ws_f) = ws.eval.split_at_mut(1);
        match &self.start {
            StartSystem::Poly(p) => p.evaluate(
                x,
                &[],
                None,
                &mut ws_g[0],
                &mut ws.buf_v,
                &mut ws.buf_j,
                &mut ws.buf_d,
            ),
            StartSystem::LinearProducts(l) => l.evaluate(x, &mut ws.buf_v, &mut ws.buf_j),
        }
        self.target.evaluate(x, &[], None, &mut ws_f[0], h, jac, dt);
        let a = self.gamma * t;
        let b = C64::new(1.0, 0.0) - t;
        for i in 0..n {
            let g = ws.buf_v[i];
            let f = h[i];
            h[i] = a * g + b * f;
            dt[i] = self.gamma * g - f;
        }
        for k in 0..n * n {
            jac[k] = a * ws.buf_j[k] + b * jac[k];
        }
    }

    fn evaluate_values(&self, x: &[C64], t: C64, ws: &mut HomotopyWorkspace, h: &mut [C64]) {
        let (ws_g, ws_f) = ws.eval.split_at_mut(1);
        match &self.start {
            StartSystem::Poly(p) => p.evaluate_values(x, &[], &mut ws_g[0], &mut ws.buf_v),
            StartSystem::LinearProducts(l) => l.evaluate(x, &mut ws.buf_v, &mut ws.buf_j),
        }
        self.target.evaluate_values(x, &[], &mut ws_f[0], h);
        let a = self.gamma * t;
        let b = C64::new(1.0, 0.0) - t;
        for (hi, g) in h.iter_mut().zip(&ws.buf_v) {
            *hi = a * g + b * *hi;
        }
    }

    fn taylor_coefficient(
        &self,
        x: &[Series],
        t0: C64,
        dt: C64,
        order: usize,
        ws: &mut HomotopyWorkspace,
        out: &mut [C64],
    ) {
        let (ws_g, ws_f) = ws.eval.split_at_mut(1);
        // Coefficients order − 1 and order of G(x(s)) and F(x(s)).
        let (g, f) = (&mut ws.series_g, &mut ws.series_f);
        match &self.start {
            StartSystem::Poly(p) => p.evaluate_series_coeffs::<2>(order, x, &[], &mut ws_g[0], g),
            StartSystem::LinearProducts(l) => {
                l.evaluate_series(x, order, &mut ws.series_buf);
                for (gi, s) in g.iter_mut().zip(&ws.series_buf) {
                    *gi = [s[order - 1], s[order]];
                }
            }
        }
        self.target
            .evaluate_series_coeffs::<2>(order, x, &[], &mut ws_f[0], f);
        // H = γ t(s) G + (1 − t(s)) F with t(s) = t0 + dt·s.
        let a = self.gamma * t0;
        let b = C64::new(1.0, 0.0) - t0;
        let ga = self.gamma * dt;
        for ((o, g), f) in out.iter_mut().zip(g.iter()).zip(f.iter()) {
            *o = a * g[1] + b * f[1] + ga * g[0] - dt * f[0];
        }
    }
}

/// H(x, t) = F(x; t·p_start + (1 − t)·p_target): a straight segment in parameter space.
#[derive(Clone, Debug)]
pub struct ParameterHomotopy<'a> {
    /// F(x; p), square in x.
    pub system: &'a PolySystem,
    /// Parameters at t = 1.
    pub p_start: Vec<C64>,
    /// Parameters at t = 0.
    pub p_target: Vec<C64>,
}

impl ParameterHomotopy<'_> {
    /// p(t) = t·p_start + (1 − t)·p_target into `out`.
    fn params_at(&self, t: C64, out: &mut [C64]) {
        let one_minus_t = C64::new(1.0, 0.0) - t;
        for (p, (a, b)) in out.iter_mut().zip(self.p_start.iter().zip(&self.p_target)) {
            *p = t * a + one_minus_t * b;
        }
    }
}

impl Homotopy for ParameterHomotopy<'_> {
    fn n(&self) -> usize {
        self.system.n_vars()
    }

    fn workspace(&self) -> HomotopyWorkspace {
        HomotopyWorkspace {
            eval: vec![self.system.workspace()],
            params: vec![C64::default(); self.system.n_params()],
            buf_v: Vec::new(),
            buf_j: Vec::new(),
            buf_d: self
                .p_start
                .iter()
                .zip(&self.p_target)
                .map(|(a, b)| a - b)
                .collect(),
            series_params: vec![SERIES_ZERO; self.system.n_params()],
            series_buf: Vec::new(),
            series_g: Vec::new(),
            series_f: Vec::new(),
        }
    }

    fn evaluate(
        &self,
        x: &[C64],
        t: C64,
        ws: &mut HomotopyWorkspace,
        h: &mut [C64],
        jac: &mut [C64],
        dt: &mut [C64],
    ) {
        self.params_at(t, &mut ws.params);
        // dp/dt = p_start − p_target, precomputed in buf_d.
        self.system
            .evaluate(x, &ws.params, Some(&ws.buf_d), &mut ws.eval[0], h, jac, dt);
    }

    fn evaluate_values(&self, x: &[C64], t: C64, ws: &mut HomotopyWorkspace, h: &mut [C64]) {
        self.params_at(t, &mut ws.params);
        self.system
            .evaluate_values(x, &ws.params, &mut ws.eval[0], h);
    }

    fn taylor_coefficient(
        &self,
        x: &[Series],
        t0: C64,
        dt: C64,
        order: usize,
        ws: &mut HomotopyWorkspace,
        out: &mut [C64],
    ) {
        // p(s) = t(s)·p_start + (1 − t(s))·p_target = p(t0) + dt·(p_start − p_target)·s.
        let one_minus_t = C64::new(1.0, 0.0) - t0;
        for (ps, (a, b)) in ws
            .series_params
            .iter_mut()
            .zip(self.p_start.iter().zip(&self.p_target))
        {
            *ps = SERIES_ZERO;
            ps[0] = t0 * a + one_minus_t * b;
            ps[1] = dt * (a - b);
        }
        self.system
            .evaluate_taylor_coefficient(order, x, &ws.series_params, &mut ws.eval[0], out);
    }
}
