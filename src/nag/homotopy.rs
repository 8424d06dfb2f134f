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

/// H(x, t) = γ t G(x) + (1 − t) F(x) for square parameter-free systems G (start), F (target).
#[derive(Clone, Debug)]
pub struct StraightLineHomotopy {
    /// The start system G.
    pub start: PolySystem,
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
            eval: vec![self.start.workspace(), self.target.workspace()],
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
        self.start.evaluate(
            x,
            &[],
            None,
            &mut ws_g[0],
            &mut ws.buf_v,
            &mut ws.buf_j,
            &mut ws.buf_d,
        );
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
