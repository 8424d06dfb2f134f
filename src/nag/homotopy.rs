//! Homotopies H(x, t), tracked from t = 1 (start) to t = 0 (target), as in
//! HomotopyContinuation.jl; t may be complex (the Cauchy endgame circles t = 0).

use super::C64;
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
}

/// Scratch space for homotopy evaluation.
#[derive(Clone, Debug)]
pub struct HomotopyWorkspace {
    eval: Vec<EvalWorkspace>,
    params: Vec<C64>,
    buf_v: Vec<C64>,
    buf_j: Vec<C64>,
    buf_d: Vec<C64>,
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
        let one_minus_t = C64::new(1.0, 0.0) - t;
        for (p, (a, b)) in ws
            .params
            .iter_mut()
            .zip(self.p_start.iter().zip(&self.p_target))
        {
            *p = t * a + one_minus_t * b;
        }
        // dp/dt = p_start − p_target, precomputed in buf_d.
        self.system
            .evaluate(x, &ws.params, Some(&ws.buf_d), &mut ws.eval[0], h, jac, dt);
    }
}
