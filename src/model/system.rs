//! The polynomial system F(z) = 0 that cuts out the configuration space C, and the
//! input-singularity polynomial g, exactly as the paper writes them.
//!
//! Conventions:
//! - Variables, in this order: z = (x, y, c_φ, s_φ, c_ψ, s_ψ) ([`VAR_NAMES`]), **canonical
//!   frame** (A at the origin, B = (b, 0) with b = |AB|); see [`super::frame`] for why this
//!   costs nothing in distances. Coefficients come from the design's numbers.
//! - F1 = |P − C|² − (p² + q²): P lies on the circle of radius |CP| about C = l1 (c_φ, s_φ).
//! - F2 is the paper's second polynomial, typed from the paper with its one unbalanced
//!   parenthesis resolved as `2 l1 l3 (l2 p − p² − q²)(c_φ c_ψ + s_φ s_ψ) + 2 b l3 (p² + q²) c_ψ`
//!   (the only reading in which every term has dimension length⁴).
//! - F3 = c_φ² + s_φ² − 1, F4 = c_ψ² + s_ψ² − 1.
//! - g = det ∂(F1, F2)/∂(x, y).
//!
//! ## The loop closure and the paper's F2
//! With u = (F − C)/l2 the unit vector of link CF and M = [[p, −q], [q, p]], P − C = M u, so
//! u = Mᵀ(P − C)/(p² + q²) and F = C + l2 Mᵀ(P − C)/(p² + q²). With D = B + l3 (c_ψ, s_ψ),
//! the closure |F − D|² = l4² becomes, after multiplying by (p² + q²)²,
//!
//! L(z) = |(p² + q²)(C − D) + l2 Mᵀ(P − C)|² − l4² (p² + q²)² = 0,
//!
//! a polynomial in z ([`FiveBarSystem::loop_closure`]). Expanding shows every term of L is
//! divisible by p² + q², and **the paper's F2 equals L / (p² + q²) modulo F3 and F4**, i.e.
//! F2 ≡ (p² + q²)·(|F − D|² − l4²). The unit tests check this term by term after reducing
//! s_φ² → 1 − c_φ², s_ψ² → 1 − c_ψ².
//!
//! ## g on C in geometric form
//! On C, ∂F1/∂(x,y) = 2(P − C)ᵀ and ∂F2/∂(x,y) = 2 l2 (F − D)ᵀ M, hence
//! g = 4 (p² + q²) · cross(F − C, F − D): g vanishes exactly where C, D, F are collinear
//! (see [`super::singularity`]).

use crate::poly::Poly;

use super::design::Design;

/// Variable names of z, in order.
pub const VAR_NAMES: [&str; 6] = ["x", "y", "c_phi", "s_phi", "c_psi", "s_psi"];

/// Index of x in z.
pub const X: usize = 0;
/// Index of y in z.
pub const Y: usize = 1;
/// Index of c_φ in z.
pub const C_PHI: usize = 2;
/// Index of s_φ in z.
pub const S_PHI: usize = 3;
/// Index of c_ψ in z.
pub const C_PSI: usize = 4;
/// Index of s_ψ in z.
pub const S_PSI: usize = 5;

/// F1..F4, g and their derivatives for one design, canonical frame.
#[derive(Clone, Debug)]
pub struct FiveBarSystem {
    /// F1..F4 as the paper writes them.
    pub f: [Poly; 4],
    /// g = det ∂(F1,F2)/∂(x,y).
    pub g: Poly,
    /// The loop closure L = (p²+q²)²(|F − D|² − l4²) derived above (not reduced).
    pub loop_closure: Poly,
    /// ∂F_i/∂z_j, row i, column j.
    pub jacobian_f: [[Poly; 6]; 4],
    /// ∂g/∂z_j.
    pub gradient_g: [Poly; 6],
}

fn vars() -> [Poly; 6] {
    std::array::from_fn(|i| Poly::var(6, i))
}

fn c(v: f64) -> Poly {
    Poly::constant(6, v)
}

impl FiveBarSystem {
    /// Builds the system from a design (its canonical-frame dimensions).
    pub fn new(design: &Design) -> Self {
        let d = design.params();
        let (l1, l2, l3, l4, p, q) = (d.l1, d.l2, d.l3, d.l4, d.p, d.q);
        let bx = design.ground_length();
        let s = p * p + q * q;
        let [x, y, cf, sf, cs, ss] = vars();

        // F1 = x² + y² − 2 l1 (x c_φ + y s_φ) + l1² − p² − q²
        let x_cf_y_sf = &(&x * &cf) + &(&y * &sf);
        let f1 = &(&(&(&x * &x) + &(&y * &y)) - &x_cf_y_sf.scale(2.0 * l1)) + &c(l1 * l1 - s);

        // F2, term by term as typeset (see the module docs for the parenthesis).
        let xx_yy = &(&x * &x) + &(&y * &y);
        let x_cs_y_ss = &(&x * &cs) + &(&y * &ss);
        let x_ss_m_y_cs = &(&x * &ss) - &(&y * &cs);
        let x_sf_m_y_cf = &(&x * &sf) - &(&y * &cf);
        let cos_diff = &(&cf * &cs) + &(&sf * &ss); // cos(φ − ψ)
        let sin_diff = &(&cf * &ss) - &(&sf * &cs); // sin(ψ − φ)
        let terms = [
            xx_yy.scale(l2 * l2),
            c(l1 * l1 * ((l2 - p).powi(2) + q * q)),
            c((bx * bx + l3 * l3 - l4 * l4) * s),
            (&x_cs_y_ss.scale(p) - &x_ss_m_y_cs.scale(q)).scale(-2.0 * l2 * l3),
            (&x.scale(p) + &y.scale(q)).scale(-2.0 * bx * l2),
            cos_diff.scale(2.0 * l1 * l3 * (l2 * p - s)),
            cs.scale(2.0 * bx * l3 * s),
            (&cf.scale(l2 * p - s) + &sf.scale(l2 * q)).scale(2.0 * bx * l1),
            sin_diff.scale(-2.0 * l1 * l2 * l3 * q),
            (&x_cf_y_sf.scale(p - l2) - &x_sf_m_y_cf.scale(q)).scale(2.0 * l1 * l2),
        ];
        let f2 = terms.iter().fold(Poly::zero(6), |acc, t| &acc + t);

        let f3 = &(&(&cf * &cf) + &(&sf * &sf)) - &c(1.0);
        let f4 = &(&(&cs * &cs) + &(&ss * &ss)) - &c(1.0);

        // L = |s (C − D) + l2 Mᵀ (P − C)|² − l4² s², with C = l1 (c_φ, s_φ), D = (b, 0) + l3 (c_ψ, s_ψ).
        let dx = &x - &cf.scale(l1);
        let dy = &y - &sf.scale(l1);
        let vx = &(&(&cf.scale(l1) - &c(bx)) - &cs.scale(l3)).scale(s)
            + &(&dx.scale(p) + &dy.scale(q)).scale(l2);
        let vy =
            &(&sf.scale(l1) - &ss.scale(l3)).scale(s) + &(&dy.scale(p) - &dx.scale(q)).scale(l2);
        let loop_closure = &(&(&vx * &vx) + &(&vy * &vy)) - &c(l4 * l4 * s * s);

        let g = &(&f1.derivative(X) * &f2.derivative(Y)) - &(&f1.derivative(Y) * &f2.derivative(X));

        let f = [f1, f2, f3, f4];
        let jacobian_f = std::array::from_fn(|i| std::array::from_fn(|j| f[i].derivative(j)));
        let gradient_g = std::array::from_fn(|j| g.derivative(j));
        Self {
            f,
            g,
            loop_closure,
            jacobian_f,
            gradient_g,
        }
    }

    /// F(z) at a canonical-frame z.
    pub fn eval_f(&self, z_in_canonical: &[f64; 6]) -> [f64; 4] {
        std::array::from_fn(|i| self.f[i].eval(z_in_canonical))
    }

    /// |F_i(z)| / Σ|terms of F_i at z|, the largest over i: a residual relative to the
    /// rounding scale of evaluating F at z (≈ 1e-16 for a point on C computed to full accuracy).
    pub fn relative_residual(&self, z_in_canonical: &[f64; 6]) -> f64 {
        self.f
            .iter()
            .map(|fi| {
                let scale = fi.eval_abs(z_in_canonical);
                let v = fi.eval(z_in_canonical).abs();
                if scale > 0.0 { v / scale } else { v }
            })
            .fold(0.0, f64::max)
    }

    /// g(z) at a canonical-frame z.
    pub fn eval_g(&self, z_in_canonical: &[f64; 6]) -> f64 {
        self.g.eval(z_in_canonical)
    }

    /// ∂F/∂z at a canonical-frame z (4 × 6).
    pub fn eval_jacobian_f(&self, z_in_canonical: &[f64; 6]) -> [[f64; 6]; 4] {
        std::array::from_fn(|i| std::array::from_fn(|j| self.jacobian_f[i][j].eval(z_in_canonical)))
    }

    /// ∇g at a canonical-frame z.
    pub fn eval_gradient_g(&self, z_in_canonical: &[f64; 6]) -> [f64; 6] {
        std::array::from_fn(|j| self.gradient_g[j].eval(z_in_canonical))
    }

    /// Reduces a polynomial modulo F3 and F4 (s_φ² → 1 − c_φ², s_ψ² → 1 − c_ψ²): the normal
    /// form in which two polynomials equal on the torus of (c, s) pairs agree term by term.
    pub fn reduce_mod_circles(p: &Poly) -> Poly {
        let [_, _, cf, _, cs, _] = vars();
        let one_minus_cf2 = &c(1.0) - &(&cf * &cf);
        let one_minus_cs2 = &c(1.0) - &(&cs * &cs);
        p.reduce_square(S_PHI, &one_minus_cf2)
            .reduce_square(S_PSI, &one_minus_cs2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn max_coeff_diff(a: &Poly, b: &Poly) -> (f64, f64) {
        let diff = a - b;
        let scale = a.max_abs_coeff().max(b.max_abs_coeff());
        (diff.max_abs_coeff(), scale)
    }

    #[test]
    fn degrees_and_shapes() {
        let d = Design::builtin("case1").unwrap();
        let sys = FiveBarSystem::new(&d);
        assert_eq!(sys.f[0].degree(), 2);
        assert_eq!(sys.f[1].degree(), 2);
        assert_eq!(sys.f[2].degree(), 2);
        assert_eq!(sys.f[3].degree(), 2);
        assert_eq!(sys.g.degree(), 2);
        // s = p² + q² is a number, so v is affine in z and L = |v|² − l4² s² is quadratic.
        assert_eq!(sys.loop_closure.degree(), 2);
    }

    #[test]
    fn paper_f2_is_loop_closure_over_p2_plus_q2_mod_circles() {
        for name in ["case1", "case2"] {
            let d = Design::builtin(name).unwrap();
            let sys = FiveBarSystem::new(&d);
            let s = d.params().p.powi(2) + d.params().q.powi(2);
            let lhs = FiveBarSystem::reduce_mod_circles(&sys.f[1]);
            let rhs = FiveBarSystem::reduce_mod_circles(&sys.loop_closure.scale(1.0 / s));
            let (diff, scale) = max_coeff_diff(&lhs, &rhs);
            // Coefficients are sums of a handful of products of the design numbers: rounding
            // leaves a few ulps of the largest coefficient.
            assert!(
                diff <= 64.0 * f64::EPSILON * scale,
                "{name}: {diff:e} vs scale {scale:e}"
            );
            // And the same monomials appear on both sides (no term is zero on one side only).
            for (e, v) in rhs.terms() {
                if v.abs() > 64.0 * f64::EPSILON * scale {
                    assert!(
                        lhs.coeff(e) != 0.0,
                        "{name}: monomial {e:?} missing from F2"
                    );
                }
            }
            // Without the reduction they are not equal: the identity really needs F3, F4.
            let (raw_diff, _) = max_coeff_diff(&sys.f[1], &sys.loop_closure.scale(1.0 / s));
            assert!(raw_diff > 1e-6 * scale);
        }
    }
}
