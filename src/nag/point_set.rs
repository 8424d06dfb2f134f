//! A set of points of ℂⁿ with a near-duplicate query in about log time: the same-point test
//! of monodromy (is this end point new?) and of batches (did two paths meet?), which were
//! scans over every known point (quadratic: 12 % of a W search on Case 2 by `perf`).
//!
//! Points are kept sorted by a key k(x) = Σ_j c_j Re x_j with fixed weights c_j ∈ [½, 1), so
//! |k(x) − k(y)| ≤ n ‖x − y‖∞: every point within ∞-distance d of a query lies in the key
//! window ±n·d around it, and only that window is compared exactly. Answers are the same as
//! the scan's (the window is a superset, the exact test is the scan's test).

use super::C64;
use super::linalg::{dist_inf, norm_inf};

/// Points with their insertion indices, sorted by key.
#[derive(Clone, Debug, Default)]
pub struct PointSet {
    points: Vec<Vec<C64>>,
    /// (key, index into `points`), sorted by key.
    by_key: Vec<(f64, usize)>,
}

/// The weight of coordinate j: fixed, in [½, 1), irrational steps so coordinates do not cancel
/// on structured point sets.
fn weight(j: usize) -> f64 {
    0.5 + 0.5 * ((j as f64 + 1.0) * 0.618_033_988_749_895).fract()
}

fn key(x: &[C64]) -> f64 {
    x.iter().enumerate().map(|(j, v)| weight(j) * v.re).sum()
}

impl PointSet {
    /// An empty set.
    pub fn new() -> Self {
        Self::default()
    }

    /// Points in the set.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Whether the set is empty.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// The points, in insertion order.
    pub fn points(&self) -> &[Vec<C64>] {
        &self.points
    }

    /// Takes the points out, in insertion order.
    pub fn into_points(self) -> Vec<Vec<C64>> {
        self.points
    }

    /// Adds `x` (no duplicate test); returns its index.
    pub fn push(&mut self, x: Vec<C64>) -> usize {
        let k = key(&x);
        let i = self.points.len();
        let at = self.by_key.partition_point(|&(v, _)| v < k);
        self.by_key.insert(at, (k, i));
        self.points.push(x);
        i
    }

    /// Indices of the points y with ‖y − x‖∞ ≤ `tol` · (1 + ‖x‖∞), in no particular order.
    pub fn near(&self, x: &[C64], tol: f64) -> impl Iterator<Item = usize> + '_ {
        let radius = tol * (1.0 + norm_inf(x));
        let window = radius * x.len() as f64;
        let k = key(x);
        let lo = self.by_key.partition_point(|&(v, _)| v < k - window);
        let points = &self.points;
        let x = x.to_vec();
        self.by_key[lo..]
            .iter()
            .take_while(move |&&(v, _)| v <= k + window)
            .map(|&(_, i)| i)
            .filter(move |&i| dist_inf(&points[i], &x) <= radius)
    }

    /// Whether no point is within `tol` · (1 + ‖x‖∞) of `x` (the monodromy test).
    pub fn is_new(&self, x: &[C64], tol: f64) -> bool {
        self.near(x, tol).next().is_none()
    }

    /// Adds `x` unless a point is within `tol` · (1 + ‖x‖∞); returns whether it was added.
    pub fn insert(&mut self, x: Vec<C64>, tol: f64) -> bool {
        let new = self.is_new(&x, tol);
        if new {
            self.push(x);
        }
        new
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nag::Rng;

    /// The window search answers as the scan does, on random points with planted near
    /// duplicates (and points that differ only in imaginary parts, invisible to the key).
    #[test]
    fn near_finds_what_a_scan_finds() {
        let mut rng = Rng::new(7);
        let tol = 1e-6;
        let mut set = PointSet::new();
        let mut all: Vec<Vec<C64>> = Vec::new();
        for i in 0..600 {
            let x: Vec<C64> = if i % 5 == 4 {
                // near an earlier point, within or just beyond the tolerance
                let base = &all[(rng.uniform() * all.len() as f64) as usize];
                let s = if i % 10 == 4 { 0.5 } else { 3.0 };
                base.iter()
                    .map(|v| v + C64::new(0.0, s * tol * (1.0 + norm_inf(base))))
                    .collect()
            } else {
                (0..8).map(|_| rng.complex_normal() * 3.0).collect()
            };
            let mut scan: Vec<usize> = (0..all.len())
                .filter(|&j| dist_inf(&all[j], &x) <= tol * (1.0 + norm_inf(&x)))
                .collect();
            let mut fast: Vec<usize> = set.near(&x, tol).collect();
            scan.sort_unstable();
            fast.sort_unstable();
            assert_eq!(scan, fast, "point {i}");
            assert_eq!(set.is_new(&x, tol), scan.is_empty());
            all.push(x.clone());
            set.push(x);
        }
        assert_eq!(set.len(), 600);
        assert_eq!(set.points(), &all[..]);
    }
}
