//! The Jacobian d(x, y)/d(φ, ψ) on C and the velocity ellipse.
//!
//! Conventions: base frame; J maps input rates (φ̇, ψ̇) in rad/s to end-effector velocity
//! (ẋ, ẏ) in length/s. The velocity ellipse is the image of the unit circle of input rates,
//! {J u : |u| = 1}; its semi-axes are the singular values σ1 ≥ σ2 of J and its major axis is
//! the first left singular vector.
//!
//! J comes from implicit differentiation of (F1, F2) = 0 with c_φ = cos φ etc.:
//! J = −(∂(F1,F2)/∂(x,y))⁻¹ ∂(F1,F2)/∂(φ,ψ), in the canonical frame, then rotated to the
//! base frame (J_base = R(θ) J_canonical, as φ, ψ shift by a constant). It blows up at input
//! singularities (det ∂(F1,F2)/∂(x,y) = g = 0) and loses rank at output singularities.

use serde::Serialize;

use super::config::Config;
use super::design::Design;
use super::system::{C_PHI, C_PSI, FiveBarSystem, S_PHI, S_PSI, X, Y};

/// Why the Jacobian is not available.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum VelocityError {
    /// g = 0 at the configuration: the velocity is unbounded in one direction.
    #[error("configuration is input-singular (g = {g:e}): d(x,y)/d(φ,ψ) is unbounded")]
    InputSingular {
        /// g at the configuration.
        g: f64,
    },
}

/// A 2×2 matrix, row-major: `m[row][col]`.
pub type Mat2 = [[f64; 2]; 2];

/// The velocity ellipse at P.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct VelocityEllipse {
    /// σ1, the largest speed of P per unit input rate (length/rad).
    pub semi_major: f64,
    /// σ2 (0 at an output singularity).
    pub semi_minor: f64,
    /// Direction of the major axis from the base +x axis, radians in (−π/2, π/2].
    pub major_axis_angle_rad: f64,
    /// σ1/σ2; `None` when σ2 = 0.
    pub aspect_ratio: Option<f64>,
}

impl VelocityEllipse {
    /// The ellipse of a Jacobian, by the closed-form 2×2 SVD.
    pub fn from_jacobian(j: &Mat2) -> Self {
        let [[a, b], [c, d]] = *j;
        // J Jᵀ = [[e, f], [f, h]]
        let e = a * a + b * b;
        let f = a * c + b * d;
        let h = c * c + d * d;
        let mean = 0.5 * (e + h);
        let radius = (0.5 * (e - h)).hypot(f);
        let lambda_max = mean + radius;
        let semi_major = lambda_max.sqrt();
        // σ1 σ2 = |det J| avoids the cancellation in mean − radius.
        let det = (a * d - b * c).abs();
        let semi_minor = if semi_major > 0.0 {
            det / semi_major
        } else {
            0.0
        };
        let mut angle = 0.5 * (2.0 * f).atan2(e - h);
        if angle <= -std::f64::consts::FRAC_PI_2 {
            angle += std::f64::consts::PI;
        }
        Self {
            semi_major,
            semi_minor,
            major_axis_angle_rad: angle,
            aspect_ratio: (semi_minor > 0.0).then(|| semi_major / semi_minor),
        }
    }
}

impl Design {
    /// J = d(x, y)/d(φ, ψ) at a configuration on C, base frame.
    pub fn jacobian(&self, system: &FiveBarSystem, config: &Config) -> Result<Mat2, VelocityError> {
        let zc = self.frame().z_to_canonical(&config.z);
        let jf = system.eval_jacobian_f(&zc);
        // ∂(F1,F2)/∂(x,y)
        let m = [[jf[0][X], jf[0][Y]], [jf[1][X], jf[1][Y]]];
        let g = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        // ∂F/∂φ = −s_φ ∂F/∂c_φ + c_φ ∂F/∂s_φ, likewise ψ.
        let dphi = |row: usize| -zc[S_PHI] * jf[row][C_PHI] + zc[C_PHI] * jf[row][S_PHI];
        let dpsi = |row: usize| -zc[S_PSI] * jf[row][C_PSI] + zc[C_PSI] * jf[row][S_PSI];
        let n = [[dphi(0), dpsi(0)], [dphi(1), dpsi(1)]];
        if g == 0.0 || !g.is_finite() {
            return Err(VelocityError::InputSingular { g });
        }
        // J_c = −m⁻¹ n
        let inv = [[m[1][1] / g, -m[0][1] / g], [-m[1][0] / g, m[0][0] / g]];
        let jc: Mat2 = std::array::from_fn(|r| {
            std::array::from_fn(|k| -(inv[r][0] * n[0][k] + inv[r][1] * n[1][k]))
        });
        let frame = self.frame();
        let col0 = frame.vector_to_base([jc[0][0], jc[1][0]]);
        let col1 = frame.vector_to_base([jc[0][1], jc[1][1]]);
        let jb = [[col0[0], col1[0]], [col0[1], col1[1]]];
        if jb.iter().flatten().any(|v| !v.is_finite()) {
            return Err(VelocityError::InputSingular { g });
        }
        Ok(jb)
    }

    /// The velocity ellipse at `config`.
    pub fn velocity_ellipse(
        &self,
        system: &FiveBarSystem,
        config: &Config,
    ) -> Result<VelocityEllipse, VelocityError> {
        Ok(VelocityEllipse::from_jacobian(
            &self.jacobian(system, config)?,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ellipse_of_diagonal_and_rotated_maps() {
        let e = VelocityEllipse::from_jacobian(&[[3.0, 0.0], [0.0, 1.0]]);
        assert!((e.semi_major - 3.0).abs() < 1e-15);
        assert!((e.semi_minor - 1.0).abs() < 1e-15);
        assert!(e.major_axis_angle_rad.abs() < 1e-15);
        assert_eq!(e.aspect_ratio, Some(3.0));
        // Rotate by 30°: R diag(3, 1).
        let t = 30f64.to_radians();
        let j = [[3.0 * t.cos(), -t.sin()], [3.0 * t.sin(), t.cos()]];
        let e = VelocityEllipse::from_jacobian(&j);
        assert!((e.major_axis_angle_rad - t).abs() < 1e-14);
        // Rank one: no minor axis, no aspect ratio.
        let e = VelocityEllipse::from_jacobian(&[[1.0, 2.0], [2.0, 4.0]]);
        assert_eq!(e.semi_minor, 0.0);
        assert_eq!(e.aspect_ratio, None);
    }
}
