//! Accelerated clearance: certified bounds on the distance from a configuration or a segment
//! to the input singularities I, from a dense sample of I and a KD-tree.
//!
//! The real points of I on C are exactly the input-singularity curves of
//! [`crate::model::curves`] (C, D, F collinear ⇔ g = 0 on C). They are traced in closed form
//! with consecutive points at most `spacing` apart in R⁶. With q_k the sample and
//! D_pts(e) = min_k dist(q_k, e):
//! - D(e) ≤ D_pts(e), because every q_k lies on I;
//! - D(e) ≥ D_pts(e) − δ, where δ bounds how far a point of I can be from the nearest sample.
//!   For the arc between consecutive samples with chord c and tangent turning θ < π, the arc
//!   length is at most c / cos(θ/2), so every point of it is within δ_i = c / (2 cos(θ/2)) of
//!   an end; θ is estimated from the turning of the neighbouring chords, doubled for safety,
//!   and δ = max_i δ_i.
//!
//! So [D_pts − δ, D_pts] brackets the exact clearance, and the homotopy solve is needed only
//! when the threshold T falls inside that bracket. `tests/accel_clearance.rs` checks the
//! bracket against the exact 24/36-path homotopy on random configurations and edges.

use crate::manifold::kdtree::KdTree;
use crate::model::Design;

/// The sample of I with its certified gap.
pub struct AccelClearance {
    points: Vec<[f64; 6]>,
    tree: KdTree<6>,
    /// Largest distance from a point of I to the nearest sample (the bracket width).
    pub delta: f64,
}

fn sub(a: &[f64; 6], b: &[f64; 6]) -> [f64; 6] {
    std::array::from_fn(|i| a[i] - b[i])
}

fn dot(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    (0..6).map(|i| a[i] * b[i]).sum()
}

fn norm(a: &[f64; 6]) -> f64 {
    dot(a, a).sqrt()
}

/// Distance from `q` to the segment a → b.
pub fn point_segment_distance(q: &[f64; 6], a: &[f64; 6], b: &[f64; 6]) -> f64 {
    let ab = sub(b, a);
    let aq = sub(q, a);
    let len2 = dot(&ab, &ab);
    let t = if len2 > 0.0 {
        (dot(&aq, &ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let p: [f64; 6] = std::array::from_fn(|i| a[i] + t * ab[i]);
    norm(&sub(q, &p))
}

impl AccelClearance {
    /// Sample I with consecutive points at most `spacing` apart (base frame).
    pub fn new(design: &Design, spacing: f64) -> Self {
        let curves = design.singular_curves_with_gap(720, spacing);
        let mut points = Vec::new();
        let mut delta: f64 = 0.0;
        for line in &curves.input {
            let zs: Vec<[f64; 6]> = line.iter().map(|c| c.z).collect();
            let n = zs.len();
            let chord = |i: usize| sub(&zs[(i + 1) % n], &zs[i % n]);
            let angle = |u: &[f64; 6], v: &[f64; 6]| {
                let (nu, nv) = (norm(u), norm(v));
                if nu == 0.0 || nv == 0.0 {
                    0.0
                } else {
                    (dot(u, v) / (nu * nv)).clamp(-1.0, 1.0).acos()
                }
            };
            for i in 0..n.saturating_sub(1) {
                let c = chord(i);
                let cl = norm(&c);
                let prev = if i > 0 { angle(&chord(i - 1), &c) } else { 0.0 };
                let next = if i + 2 < n {
                    angle(&c, &chord(i + 1))
                } else {
                    0.0
                };
                let theta = (2.0 * prev.max(next)).min(0.9 * std::f64::consts::PI);
                delta = delta.max(0.5 * cl / (0.5 * theta).cos());
            }
            points.extend(zs);
        }
        let tree = KdTree::new(&points);
        Self {
            points,
            tree,
            delta,
        }
    }

    /// Number of sample points of I.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Whether I has no real points (then every clearance is +∞).
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// Bracket [lo, hi] of the distance from `z` to I.
    pub fn point_bounds(&self, z: &[f64; 6]) -> (f64, f64) {
        match self.tree.nearest(z) {
            Some((_, d)) => ((d - self.delta).max(0.0), d),
            None => (f64::INFINITY, f64::INFINITY),
        }
    }

    /// Bracket [lo, hi] of the distance from the segment a → b to I.
    pub fn segment_bounds(
        &self,
        a: &[f64; 6],
        b: &[f64; 6],
        scratch: &mut Vec<usize>,
    ) -> (f64, f64) {
        let m: [f64; 6] = std::array::from_fn(|i| 0.5 * (a[i] + b[i]));
        let half = 0.5 * norm(&sub(b, a));
        let Some((_, d_mid)) = self.tree.nearest(&m) else {
            return (f64::INFINITY, f64::INFINITY);
        };
        // Any sample nearer the segment than the nearest-to-midpoint one lies within
        // d_mid + |e|/2 of the midpoint.
        scratch.clear();
        self.tree.within(&m, d_mid + half, scratch);
        let mut best = d_mid;
        for &k in scratch.iter() {
            best = best.min(point_segment_distance(&self.points[k], a, b));
        }
        ((best - self.delta).max(0.0), best)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn point_segment_distance_cases() {
        let a = [0.0; 6];
        let mut b = [0.0; 6];
        b[0] = 2.0;
        let mut q = [0.0; 6];
        q[0] = 1.0;
        q[3] = 0.5;
        assert!((point_segment_distance(&q, &a, &b) - 0.5).abs() < 1e-15);
        q[0] = 3.0;
        assert!((point_segment_distance(&q, &a, &b) - 1.25f64.sqrt()).abs() < 1e-15);
        assert!((point_segment_distance(&q, &a, &a) - (9.0f64 + 0.25).sqrt()).abs() < 1e-15);
    }

    #[test]
    fn bracket_width_follows_the_spacing() {
        let d = Design::builtin("case2").unwrap();
        let coarse = AccelClearance::new(&d, 0.02);
        let fine = AccelClearance::new(&d, 0.005);
        assert!(fine.len() > 3 * coarse.len());
        assert!(coarse.delta <= 0.6 * 0.02 && coarse.delta >= 0.4 * 0.005);
        assert!(fine.delta <= 0.6 * 0.005, "δ = {}", fine.delta);
        // Samples of I are on I: g vanishes there.
        let sys = d.system();
        for z in fine.points.iter().step_by(97) {
            let g = d.g(&sys, &crate::model::Config { z: *z });
            assert!(g.abs() < 1e-8 * d.length_scale().powi(4));
        }
    }
}
