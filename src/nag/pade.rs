//! The tracker's predictor: the path's Taylor coefficients x₁, x₂, x₃ at the current point,
//! a Padé (2,1) approximant built from them, and the trust region the approximant can be used
//! in (after S. Timme, "Mixed precision path tracking for polynomial homotopy continuation",
//! 2020, the method of HomotopyContinuation.jl).
//!
//! Along the segment t(s) = t0 + dt·s the path x(s) satisfies H(x(s), t(s)) ≡ 0. Writing
//! x(s) = x₀ + x₁ s + x₂ s² + …, the s^k coefficient of H(x₀ + … + x_{k−1} s^{k−1}, t(s))
//! plus J x_k must vanish (J = ∂H/∂x at x₀), so each order costs one series evaluation
//! ([`super::Homotopy::taylor_coefficient`]) and one solve with the factorisation the corrector
//! already made — no new factorisation.
//!
//! Per coordinate the approximant is x₀ + Δ(x₁ + Δ x₂ / (1 − Δ x₃/x₂)), which matches the
//! Taylor series to order 3 (local error O(Δ⁴)) and has a pole at Δ = x₂/x₃. The trust region
//! τ = ‖x₂‖∞/‖x₃‖∞ estimates the distance to the nearest singularity of the path (a pole, a
//! nearby path) in s; the tracker keeps its steps below τ/2. (HomotopyContinuation.jl takes
//! min_i |x₂ᵢ/x₃ᵢ| coordinate by coordinate; on katsura-6 that doubled the steps here,
//! limited by coordinates passing an inflection, x₂ᵢ ≈ 0, which are no singularity of the
//! path — those coordinates fall back to their Taylor polynomial instead.)

use super::C64;
use super::homotopy::{Homotopy, HomotopyWorkspace};
use super::linalg::{Lu, norm_inf, norm_inf_of};
use super::series::{SERIES_ZERO, Series};

/// The highest Taylor coefficient computed.
pub const ORDER: usize = 3;

/// Taylor coefficients and trust region at one point of a path.
pub struct PadePredictor {
    /// Per variable: coefficients x₀ … x₃ (x₄ slot unused).
    tx: Vec<Series>,
    rhs: Vec<C64>,
    trust_region: f64,
}

impl PadePredictor {
    /// Buffers for n variables.
    pub fn new(n: usize) -> Self {
        Self {
            tx: vec![SERIES_ZERO; n],
            rhs: vec![C64::default(); n],
            trust_region: f64::INFINITY,
        }
    }

    /// Computes x₁ … x₃ at x (on the path at t0, direction dt = dt/ds) with `lu`, a
    /// factorisation of ∂H/∂x at or next to x. False if a coefficient is not finite.
    #[allow(clippy::too_many_arguments)]
    pub fn localize<H: Homotopy>(
        &mut self,
        homotopy: &H,
        ws: &mut HomotopyWorkspace,
        lu: &Lu,
        x: &[C64],
        t0: C64,
        dt: C64,
    ) -> bool {
        for (s, xi) in self.tx.iter_mut().zip(x) {
            *s = SERIES_ZERO;
            s[0] = *xi;
        }
        for k in 1..=ORDER {
            homotopy.taylor_coefficient(&self.tx, t0, dt, k, ws, &mut self.rhs);
            for r in self.rhs.iter_mut() {
                *r = -*r;
            }
            lu.solve(&mut self.rhs);
            if !norm_inf(&self.rhs).is_finite() {
                return false;
            }
            for (s, r) in self.tx.iter_mut().zip(&self.rhs) {
                s[k] = *r;
            }
        }
        self.trust_region = self.estimate_trust_region();
        true
    }

    /// ‖x₂‖∞/‖x₃‖∞ (Cauchy–Hadamard: a singularity of the path at distance ρ makes the
    /// coefficients grow like ρ^{−k}); falls back to ‖x₁‖/‖x₂‖, and is ∞ for a path that
    /// does not bend.
    fn estimate_trust_region(&self) -> f64 {
        let norm = |k: usize| norm_inf_of(self.tx.iter().map(|s| s[k]));
        let (n1, n2, n3) = (norm(1), norm(2), norm(3));
        if n3 > 0.0 && n2 > 0.0 {
            n2 / n3
        } else if n2 > 0.0 {
            n1 / n2
        } else {
            f64::INFINITY
        }
    }

    /// The trust region τ (in s) at the last localised point.
    pub fn trust_region(&self) -> f64 {
        self.trust_region
    }

    /// The Padé (2,1) prediction at s = ds into `out`. A coordinate whose approximant has
    /// its pole near the step (|1 − Δ x₃/x₂| < 1/2, e.g. where x₂ᵢ is tiny: an inflection of
    /// that coordinate, not a singularity of the path) uses its Taylor polynomial instead.
    pub fn predict(&self, ds: f64, out: &mut [C64]) {
        for (o, s) in out.iter_mut().zip(&self.tx) {
            let d = C64::new(1.0, 0.0) - s[3] / s[2] * ds;
            *o = if d.re.is_finite() && d.im.is_finite() && d.norm_sqr() >= 0.25 {
                s[0] + (s[1] + s[2] / d * ds) * ds
            } else {
                s[0] + (s[1] + (s[2] + s[3] * ds) * ds) * ds
            };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nag::Rng;
    use crate::nag::benchmark_systems::katsura;
    use crate::nag::solve::total_degree_homotopy;
    use crate::nag::tracker::{Tracker, TrackerOptions};

    /// The Taylor coefficients agree with finite differences of the path itself (points on
    /// the path at s = ±h, ±2h found by Newton from the prediction).
    #[test]
    fn taylor_coefficients_match_the_path() {
        let mut rng = Rng::new(3);
        let (h, starts, _) = total_degree_homotopy(&katsura(3), &mut rng);
        let n = starts[0].len();
        let mut tracker = Tracker::new(&h, TrackerOptions::default());
        // A point inside the path, at t = 0.7.
        let mut x = starts[1].clone();
        tracker
            .track(&mut x, C64::new(1.0, 0.0), C64::new(0.7, 0.0))
            .expect("tracks");
        let t0 = C64::new(0.7, 0.0);
        let dt = C64::new(-1.0, 0.0);
        tracker.newton(&mut x, t0, 5, 1e-15);
        let mut ws = h.workspace();
        let (mut hv, mut jac, mut dh) = (
            vec![C64::default(); n],
            vec![C64::default(); n * n],
            vec![C64::default(); n],
        );
        h.evaluate(&x, t0, &mut ws, &mut hv, &mut jac, &mut dh);
        let mut lu = Lu::new(n);
        assert!(lu.factor(&jac));
        let mut p = PadePredictor::new(n);
        assert!(p.localize(&h, &mut ws, &lu, &x, t0, dt));
        let step = 1e-3;
        let at = |s: f64, tracker: &mut Tracker<'_, _>| {
            let mut y = vec![C64::default(); n];
            p.predict(s, &mut y);
            let r = tracker.newton(&mut y, t0 + dt * s, 10, 1e-15);
            assert!(r.converged);
            y
        };
        let (p1, m1, p2, m2) = (
            at(step, &mut tracker),
            at(-step, &mut tracker),
            at(2.0 * step, &mut tracker),
            at(-2.0 * step, &mut tracker),
        );
        for i in 0..n {
            let d1 = (p1[i] - m1[i]) / (2.0 * step);
            let d2 = (p1[i] - 2.0 * x[i] + m1[i]) / (2.0 * step * step);
            let d3 = (p2[i] - 2.0 * p1[i] + 2.0 * m1[i] - m2[i]) / (12.0 * step.powi(3));
            let s = &p.tx[i];
            let scale = 1.0 + s[1].norm() + s[2].norm() + s[3].norm();
            assert!(
                (d1 - s[1]).norm() < 1e-3 * scale,
                "x1 {i}: {d1} vs {}",
                s[1]
            );
            assert!(
                (d2 - s[2]).norm() < 1e-3 * scale,
                "x2 {i}: {d2} vs {}",
                s[2]
            );
            assert!(
                (d3 - s[3]).norm() < 1e-2 * scale,
                "x3 {i}: {d3} vs {}",
                s[3]
            );
        }
    }
}
