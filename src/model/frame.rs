//! The rigid change between the base frame and the canonical frame.
//!
//! The base frame is the one a design is written in (A and B anywhere). The canonical frame
//! puts A at the origin and B on the +x axis, which is the frame in which the paper writes F
//! (a_x = a_y = b_y = 0). Angles φ, ψ are measured from each frame's +x axis, so
//! `angle_in_canonical = angle_in_base − angle_rad`.
//!
//! On configurations z = (x, y, cos φ, sin φ, cos ψ, sin ψ) the change of frame is
//! `z_in_canonical = Q·(z_in_base − (a_x, a_y, 0, 0, 0, 0))` with Q block-diagonal of three
//! copies of the same plane rotation R(−angle_rad). Q is orthogonal, so the change is an
//! isometry of R^6: **ambient distances between configurations, and from configurations to
//! sets such as the input-singularity curve I, are the same in both frames.** The numerics can
//! therefore work in the canonical frame and report in the base frame without conversion of
//! distances. The same holds for the determinant g of ∂(F1,F2)/∂(x,y): a rotation of (x, y) has
//! determinant 1.

use serde::Serialize;

/// The canonical frame expressed in the base frame.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct CanonicalFrame {
    /// Ground pivot A, base frame: the canonical origin.
    pub origin_in_base: [f64; 2],
    /// Angle of the canonical +x axis (direction A → B) from the base +x axis, radians.
    pub angle_rad: f64,
    /// |AB|.
    ground_length: f64,
    cos: f64,
    sin: f64,
}

impl CanonicalFrame {
    /// The frame with origin `a_in_base` and +x towards `b_in_base`. The pivots must differ
    /// (validated by [`super::Design::new`]).
    pub fn from_pivots(a_in_base: [f64; 2], b_in_base: [f64; 2]) -> Self {
        let dx = b_in_base[0] - a_in_base[0];
        let dy = b_in_base[1] - a_in_base[1];
        let ground_length = dx.hypot(dy);
        Self {
            origin_in_base: a_in_base,
            angle_rad: dy.atan2(dx),
            ground_length,
            cos: dx / ground_length,
            sin: dy / ground_length,
        }
    }

    /// |AB|.
    pub fn ground_length(&self) -> f64 {
        self.ground_length
    }

    /// Rotates a vector from base to canonical axes (no translation).
    pub fn vector_to_canonical(&self, v_in_base: [f64; 2]) -> [f64; 2] {
        [
            self.cos * v_in_base[0] + self.sin * v_in_base[1],
            -self.sin * v_in_base[0] + self.cos * v_in_base[1],
        ]
    }

    /// Rotates a vector from canonical to base axes (no translation).
    pub fn vector_to_base(&self, v_in_canonical: [f64; 2]) -> [f64; 2] {
        [
            self.cos * v_in_canonical[0] - self.sin * v_in_canonical[1],
            self.sin * v_in_canonical[0] + self.cos * v_in_canonical[1],
        ]
    }

    /// A point from base to canonical coordinates.
    pub fn point_to_canonical(&self, p_in_base: [f64; 2]) -> [f64; 2] {
        self.vector_to_canonical([
            p_in_base[0] - self.origin_in_base[0],
            p_in_base[1] - self.origin_in_base[1],
        ])
    }

    /// A point from canonical to base coordinates.
    pub fn point_to_base(&self, p_in_canonical: [f64; 2]) -> [f64; 2] {
        let v = self.vector_to_base(p_in_canonical);
        [v[0] + self.origin_in_base[0], v[1] + self.origin_in_base[1]]
    }

    /// An input angle from base to canonical (radians, not wrapped).
    pub fn angle_to_canonical(&self, angle_in_base_rad: f64) -> f64 {
        angle_in_base_rad - self.angle_rad
    }

    /// An input angle from canonical to base (radians, not wrapped).
    pub fn angle_to_base(&self, angle_in_canonical_rad: f64) -> f64 {
        angle_in_canonical_rad + self.angle_rad
    }

    /// A configuration vector z from base to canonical frame.
    pub fn z_to_canonical(&self, z_in_base: &[f64; 6]) -> [f64; 6] {
        let p = self.point_to_canonical([z_in_base[0], z_in_base[1]]);
        let u = self.vector_to_canonical([z_in_base[2], z_in_base[3]]);
        let v = self.vector_to_canonical([z_in_base[4], z_in_base[5]]);
        [p[0], p[1], u[0], u[1], v[0], v[1]]
    }

    /// A configuration vector z from canonical to base frame.
    pub fn z_to_base(&self, z_in_canonical: &[f64; 6]) -> [f64; 6] {
        let p = self.point_to_base([z_in_canonical[0], z_in_canonical[1]]);
        let u = self.vector_to_base([z_in_canonical[2], z_in_canonical[3]]);
        let v = self.vector_to_base([z_in_canonical[4], z_in_canonical[5]]);
        [p[0], p[1], u[0], u[1], v[0], v[1]]
    }

    /// The map z_in_canonical = M·z_in_base + b as (M row-major 6×6, b), for composing
    /// polynomials written in the canonical frame into base-frame polynomials.
    pub fn canonical_from_base_affine(&self) -> ([f64; 36], [f64; 6]) {
        let mut m = [0.0; 36];
        for block in 0..3 {
            let i = 2 * block;
            m[i * 6 + i] = self.cos;
            m[i * 6 + i + 1] = self.sin;
            m[(i + 1) * 6 + i] = -self.sin;
            m[(i + 1) * 6 + i + 1] = self.cos;
        }
        let o = self.point_to_canonical([0.0, 0.0]);
        let b = [o[0], o[1], 0.0, 0.0, 0.0, 0.0];
        (m, b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::config::distance as dist;

    #[test]
    fn pivots_land_on_canonical_axis() {
        let f = CanonicalFrame::from_pivots([0.259, 0.586], [0.060, 0.590]);
        let a = f.point_to_canonical([0.259, 0.586]);
        let b = f.point_to_canonical([0.060, 0.590]);
        assert!(a[0].abs() < 1e-15 && a[1].abs() < 1e-15);
        assert!((b[0] - f.ground_length()).abs() < 1e-15 && b[1].abs() < 1e-15);
    }

    #[test]
    fn round_trip_and_isometry() {
        let f = CanonicalFrame::from_pivots([0.066, 0.815], [-0.642, 0.845]);
        let (t1, t2) = (0.7f64, -2.1f64);
        let z1 = [0.3, -0.2, t1.cos(), t1.sin(), t2.cos(), t2.sin()];
        let z2 = [-1.1, 0.9, t2.cos(), t2.sin(), t1.cos(), t1.sin()];
        let back = f.z_to_base(&f.z_to_canonical(&z1));
        assert!(dist(&back, &z1) < 1e-15);
        let d_base = dist(&z1, &z2);
        let d_can = dist(&f.z_to_canonical(&z1), &f.z_to_canonical(&z2));
        assert!((d_base - d_can).abs() < 1e-14, "{d_base} vs {d_can}");
        // The affine form agrees with the direct map.
        let (m, b) = f.canonical_from_base_affine();
        let direct = f.z_to_canonical(&z1);
        for i in 0..6 {
            let v: f64 = (0..6).map(|j| m[i * 6 + j] * z1[j]).sum::<f64>() + b[i];
            assert!((v - direct[i]).abs() < 1e-15);
        }
    }

    #[test]
    fn angles_shift_by_frame_angle() {
        let f = CanonicalFrame::from_pivots([1.0, 1.0], [1.0, 3.0]);
        assert!((f.angle_rad - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert!((f.angle_to_canonical(f.angle_to_base(0.4)) - 0.4).abs() < 1e-15);
        let c = f.vector_to_canonical([0.0, 1.0]);
        assert!((c[0] - 1.0).abs() < 1e-15 && c[1].abs() < 1e-15);
    }
}
