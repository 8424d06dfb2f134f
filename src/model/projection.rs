//! Projection of a point of ℝ⁶ onto the configuration space C by minimum-norm Gauss–Newton,
//! with a convergence check.
//!
//! C is cut out (in the canonical frame) by four equations equivalent to the paper's F = 0 on
//! ℝ⁶ — the same zero set, written geometrically so that they and their Jacobian cost a few
//! dozen flops:
//! - h1 = c_φ² + s_φ² − 1, h2 = c_ψ² + s_ψ² − 1 (the paper's F3, F4);
//! - h3 = |P − C|² − (p² + q²) (the paper's F1, expanded with h1);
//! - h4 = |F − D|² − l4², with F = C + (l2 / (p² + q²)) M (P − C), M = [[p, q], [−q, p]]
//!   (the paper's F2 is (p² + q²)·h4 modulo h1, h2; see [`super::system`]).
//!
//! Each step is the minimum-norm solution of J dz = −h (J is 4 × 6 and of full rank on C: C is
//! smooth), so from a point near C the iteration converges quadratically to a point of C
//! whose offset is normal to C to first order, i.e. to the nearest point up to a term of the
//! order of (distance)² × curvature. The step is invariant to scaling the rows, so mixing
//! unit-free and length² equations is harmless. Convergence means the last step is below
//! 1e-12 ℓ and every |h_i| below 1e-12 of its scale (1 for h1, h2; ℓ² for h3, h4); anything
//! else is a [`ProjectionError`], never a silently returned point.
//!
//! Inputs and outputs are base-frame configurations; the iteration runs in the canonical frame
//! (an isometry of ℝ⁶, [`super::frame`]), so distances are the same in both.

use super::design::Design;

/// Why a point could not be projected onto C.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum ProjectionError {
    /// The input has a NaN or infinite coordinate.
    #[error("cannot project a point with a non-finite coordinate")]
    NonFinite,
    /// J Jᵀ was singular or the iteration did not settle within the step budget.
    #[error(
        "Gauss–Newton projection onto C did not converge in {iterations} steps \
         (last step {last_step:.3e}, residual {residual:.3e})"
    )]
    NoConvergence {
        /// Steps taken.
        iterations: usize,
        /// Length of the last step.
        last_step: f64,
        /// Largest scaled residual at the end.
        residual: f64,
    },
}

/// A converged projection.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Projection {
    /// The point of C, base frame.
    pub z_in_base: [f64; 6],
    /// Its distance from the input point (ℝ⁶, frame-independent).
    pub distance: f64,
    /// Steps taken.
    pub iterations: usize,
}

/// Steps allowed before a projection counts as failed.
pub const MAX_PROJECTION_STEPS: usize = 30;

impl Design {
    /// The four equations h(z) and their Jacobian at a canonical-frame z (see the module docs).
    fn projection_equations(&self, z: &[f64; 6]) -> ([f64; 4], [[f64; 6]; 4]) {
        let d = self.params();
        let bx = self.ground_length();
        let s = d.p * d.p + d.q * d.q;
        let k = d.l2 / s;
        let (x, y, c1, s1, c2, s2) = (z[0], z[1], z[2], z[3], z[4], z[5]);
        let c = [d.l1 * c1, d.l1 * s1];
        let pc = [x - c[0], y - c[1]];
        // F = C + k M (P − C), M = [[p, q], [−q, p]].
        let mpc = [d.p * pc[0] + d.q * pc[1], -d.q * pc[0] + d.p * pc[1]];
        let f = [c[0] + k * mpc[0], c[1] + k * mpc[1]];
        let dj = [bx + d.l3 * c2, d.l3 * s2];
        let u = [f[0] - dj[0], f[1] - dj[1]];
        let h = [
            c1 * c1 + s1 * s1 - 1.0,
            c2 * c2 + s2 * s2 - 1.0,
            pc[0] * pc[0] + pc[1] * pc[1] - s,
            u[0] * u[0] + u[1] * u[1] - d.l4 * d.l4,
        ];
        // ∂F/∂P = k M; ∂F/∂(c1, s1) = l1 (I − k M); ∂D/∂(c2, s2) = l3 I.
        let m = [[d.p, d.q], [-d.q, d.p]];
        let dfdp = |r: usize, col: usize| k * m[r][col];
        let dfdc = |r: usize, col: usize| d.l1 * (f64::from(u8::from(r == col)) - k * m[r][col]);
        let g4 = |df: &dyn Fn(usize, usize) -> f64, col: usize| {
            2.0 * (u[0] * df(0, col) + u[1] * df(1, col))
        };
        let j = [
            [0.0, 0.0, 2.0 * c1, 2.0 * s1, 0.0, 0.0],
            [0.0, 0.0, 0.0, 0.0, 2.0 * c2, 2.0 * s2],
            [
                2.0 * pc[0],
                2.0 * pc[1],
                -2.0 * d.l1 * pc[0],
                -2.0 * d.l1 * pc[1],
                0.0,
                0.0,
            ],
            [
                g4(&dfdp, 0),
                g4(&dfdp, 1),
                g4(&dfdc, 0),
                g4(&dfdc, 1),
                -2.0 * d.l3 * u[0],
                -2.0 * d.l3 * u[1],
            ],
        ];
        (h, j)
    }

    /// Projects `z_in_base` onto C (see the module docs).
    pub fn project_onto_c(&self, z_in_base: &[f64; 6]) -> Result<Projection, ProjectionError> {
        if z_in_base.iter().any(|v| !v.is_finite()) {
            return Err(ProjectionError::NonFinite);
        }
        let frame = self.frame();
        let mut z = frame.z_to_canonical(z_in_base);
        let l = self.length_scale();
        let scale = [1.0, 1.0, l * l, l * l];
        let step_tol = 1e-12 * l.max(1.0);
        let mut last_step = f64::INFINITY;
        let mut res = f64::INFINITY;
        for it in 0..MAX_PROJECTION_STEPS {
            let (h, j) = self.projection_equations(&z);
            res = (0..4).map(|i| h[i].abs() / scale[i]).fold(0.0, f64::max);
            if !res.is_finite() {
                break;
            }
            if res <= 1e-12 && last_step <= step_tol {
                let out = frame.z_to_base(&z);
                return Ok(Projection {
                    z_in_base: out,
                    distance: super::config::distance(&out, z_in_base),
                    iterations: it,
                });
            }
            // Minimum-norm step: dz = −Jᵀ (J Jᵀ)⁻¹ h.
            let jm = nalgebra::Matrix4x6::from_fn(|r, c| j[r][c]);
            let jjt: nalgebra::Matrix4<f64> = jm * jm.transpose();
            let Some(chol) = jjt.cholesky() else { break };
            let y = chol.solve(&nalgebra::Vector4::from_column_slice(&h));
            let dz = jm.transpose() * y;
            for i in 0..6 {
                z[i] -= dz[i];
            }
            last_step = dz.norm();
        }
        Err(ProjectionError::NoConvergence {
            iterations: MAX_PROJECTION_STEPS,
            last_step,
            residual: res,
        })
    }
}

impl Design {
    /// An orthonormal basis (base frame) of the tangent plane of C at `z_in_base`: the null
    /// space of the 4 × 6 Jacobian of the projection equations, from the orthogonal projector
    /// I − Jᵀ(JJᵀ)⁻¹J applied to the coordinate axes and Gram–Schmidt on the two largest
    /// images. `None` where J is rank-deficient (not on the smooth part of C) or `z_in_base` is
    /// not finite. The point should be on C (for a point off C this is the tangent plane of the
    /// level set through it).
    pub fn tangent_basis(&self, z_in_base: &[f64; 6]) -> Option<[[f64; 6]; 2]> {
        if z_in_base.iter().any(|v| !v.is_finite()) {
            return None;
        }
        let frame = self.frame();
        let zc = frame.z_to_canonical(z_in_base);
        let (_, j) = self.projection_equations(&zc);
        let jm = nalgebra::Matrix4x6::from_fn(|r, c| j[r][c]);
        let chol = (jm * jm.transpose()).cholesky()?;
        let project = |v: &nalgebra::Vector6<f64>| v - jm.transpose() * chol.solve(&(jm * v));
        let mut images: Vec<nalgebra::Vector6<f64>> = (0..6)
            .map(|i| {
                project(&nalgebra::Vector6::from_fn(|r, _| {
                    f64::from(u8::from(r == i))
                }))
            })
            .collect();
        images.sort_by(|a, b| b.norm_squared().total_cmp(&a.norm_squared()));
        let e0 = images[0].normalize();
        // The image with the largest component orthogonal to e0.
        let e1 = images[1..]
            .iter()
            .map(|v| v - e0 * e0.dot(v))
            .max_by(|a, b| a.norm_squared().total_cmp(&b.norm_squared()))?;
        if !(e0.norm() > 0.5 && e1.norm() > 1e-6) {
            return None;
        }
        let e1 = e1.normalize();
        // Canonical → base is affine with an orthogonal linear part: map vectors as
        // differences of mapped points.
        let origin = frame.z_to_base(&zc);
        let to_base = |v: &nalgebra::Vector6<f64>| -> [f64; 6] {
            let moved: [f64; 6] = std::array::from_fn(|i| zc[i] + v[i]);
            let b = frame.z_to_base(&moved);
            std::array::from_fn(|i| b[i] - origin[i])
        };
        Some([to_base(&e0), to_base(&e1)])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Config;

    #[test]
    fn points_of_c_project_to_themselves_and_offsets_come_back() {
        for name in ["case1", "case2"] {
            let d = Design::builtin(name).unwrap();
            let sys = d.system();
            for (phi, psi) in [(1.0, 2.0), (0.3, -0.4), (2.5, 0.1)] {
                let Ok(fk) = d.forward_kinematics(phi, psi) else {
                    continue;
                };
                for s in fk {
                    let z = s.config.z;
                    let p = d.project_onto_c(&z).unwrap();
                    assert!(p.distance < 1e-12, "{name}: {}", p.distance);
                    // A small offset comes back to C, no farther than the offset.
                    let off: [f64; 6] = std::array::from_fn(|i| z[i] + 1e-3 * (i as f64 - 2.5));
                    let q = d.project_onto_c(&off).unwrap();
                    let r = d.relative_residual(&sys, &Config { z: q.z_in_base });
                    assert!(r < 1e-12, "{name}: residual {r}");
                    let offset = crate::model::config::distance(&off, &z);
                    assert!(
                        q.distance <= offset * (1.0 + 1e-9),
                        "{} > {offset}",
                        q.distance
                    );
                }
            }
        }
    }

    #[test]
    fn tangent_bases_are_orthonormal_and_tangent_to_c() {
        let d = Design::builtin("case1").unwrap();
        for (phi, psi) in [(1.0, 2.0), (0.3, -0.4), (2.5, 0.1)] {
            let Ok(fk) = d.forward_kinematics(phi, psi) else {
                continue;
            };
            for s in fk {
                let z = s.config.z;
                let [a, b] = d.tangent_basis(&z).unwrap();
                let dot = |u: &[f64; 6], v: &[f64; 6]| (0..6).map(|i| u[i] * v[i]).sum::<f64>();
                assert!((dot(&a, &a) - 1.0).abs() < 1e-12 && (dot(&b, &b) - 1.0).abs() < 1e-12);
                assert!(dot(&a, &b).abs() < 1e-12);
                // A step of length t along a tangent leaves C by O(t²) (curvature), not O(t).
                for t in [1e-3, 1e-4] {
                    for e in [a, b] {
                        let moved: [f64; 6] = std::array::from_fn(|i| z[i] + t * e[i]);
                        let back = d.project_onto_c(&moved).unwrap().distance;
                        assert!(back < 50.0 * t * t, "t {t}: off C by {back}");
                    }
                }
            }
        }
        assert!(d.tangent_basis(&[f64::NAN; 6]).is_none());
    }

    #[test]
    fn non_finite_input_is_an_error() {
        let d = Design::builtin("case1").unwrap();
        let z = [f64::NAN, 0.0, 1.0, 0.0, 1.0, 0.0];
        assert_eq!(d.project_onto_c(&z), Err(ProjectionError::NonFinite));
    }
}
