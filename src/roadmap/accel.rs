//! Accelerated clearance: certified bounds on the distance from a configuration or a segment
//! to the input singularities I, from a dense sample of I searched through a two-level
//! hierarchy of bounding spheres over runs of consecutive curve points.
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
//! The δ above is a **heuristic** bound, not a proof: the turning between samples is
//! estimated from the chords, not bounded from the curvature of I. It is checked against the
//! exact homotopies in `tests/accel_clearance.rs`, and the build report says so
//! (`accel_delta_is_heuristic`).
//!
//! Search: the sample is a dense set on a curve, and its nearest point to a query is usually
//! far compared with the spacing, where a KD-tree has to open most cells inside the query
//! ball. Runs of consecutive points lie in small spheres instead: chunks of [`CHUNK`] points,
//! groups of [`CHUNK`] chunks; a sphere whose lower bound |q − centre| − radius is not below
//! the best distance so far is skipped, so the answer is exact (the minimum over all points).
//!
//! So [D_pts − δ, D_pts] brackets the exact clearance, and the homotopy solve is needed only
//! when the threshold T falls inside that bracket. The shortener mostly asks a yes-or-no
//! question, whether a chord keeps T by the bracket's lower end: [`AccelClearance::segment_keeps`]
//! answers it without the minimum (no order of the spheres, out at the first point too
//! near), the same answer as [`AccelClearance::segment_bounds`] at 40 % less of a Case 2
//! plan's shortening. `tests/accel_clearance.rs` checks the
//! bracket against the exact 24/36-path homotopy on random configurations and edges.

use crate::model::Design;

/// Points per chunk and chunks per group of the sphere hierarchy.
pub const CHUNK: usize = 16;

/// How far above a decision's limit a sphere's lower bound must be for the sphere to be
/// skipped: far above the rounding of the bound (~10⁻¹⁶ of coordinates of order one), far
/// below any clearance that matters, so the decision is the one the minimum gives.
const PRUNE_MARGIN: f64 = 1e-9;

/// A bounding sphere of a run of items.
#[derive(Clone, Copy, Debug)]
struct Sphere {
    centre: [f64; 6],
    radius: f64,
    start: usize,
    end: usize,
}

fn bound(points: &[[f64; 6]], start: usize, end: usize) -> Sphere {
    let n = (end - start) as f64;
    let centre: [f64; 6] =
        std::array::from_fn(|i| points[start..end].iter().map(|p| p[i]).sum::<f64>() / n);
    let radius = points[start..end]
        .iter()
        .map(|p| norm(&sub(p, &centre)))
        .fold(0.0, f64::max);
    Sphere {
        centre,
        radius,
        start,
        end,
    }
}

/// The sample of I with its bracket width.
pub struct AccelClearance {
    points: Vec<[f64; 6]>,
    chunks: Vec<Sphere>,
    groups: Vec<Sphere>,
    /// Largest distance from a point of I to the nearest sample (the bracket width; a
    /// heuristic bound, see the module docs).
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
        let chunks: Vec<Sphere> = (0..points.len())
            .step_by(CHUNK)
            .map(|s| bound(&points, s, (s + CHUNK).min(points.len())))
            .collect();
        let groups: Vec<Sphere> = (0..chunks.len())
            .step_by(CHUNK)
            .map(|g| {
                let end = (g + CHUNK).min(chunks.len());
                let pts = bound(&points, chunks[g].start, chunks[end - 1].end);
                // The group's radius must cover its chunks' spheres (it does: they bound the
                // same points), kept as the points' bound; chunk indices in start..end.
                Sphere {
                    start: g,
                    end,
                    ..pts
                }
            })
            .collect();
        Self {
            points,
            chunks,
            groups,
            delta,
        }
    }

    /// The least of `dist(k)` over all sample points, given `lower(sphere)`, a lower bound of
    /// `dist` over the points inside a sphere.
    fn min_over_points(
        &self,
        dist: &dyn Fn(&[f64; 6]) -> f64,
        lower: &dyn Fn(&Sphere) -> f64,
    ) -> Option<f64> {
        self.argmin_over_points(dist, lower).map(|(d, _)| d)
    }

    /// [`Self::min_over_points`] with the index of a sample point attaining it.
    fn argmin_over_points(
        &self,
        dist: &dyn Fn(&[f64; 6]) -> f64,
        lower: &dyn Fn(&Sphere) -> f64,
    ) -> Option<(f64, usize)> {
        if self.points.is_empty() {
            return None;
        }
        let search = |g: usize, best: &mut (f64, usize)| {
            let group = &self.groups[g];
            for chunk in &self.chunks[group.start..group.end] {
                if lower(chunk) >= best.0 {
                    continue;
                }
                for (k, p) in self.points[chunk.start..chunk.end].iter().enumerate() {
                    let d = dist(p);
                    if d < best.0 {
                        *best = (d, chunk.start + k);
                    }
                }
            }
        };
        // The group of least bound first (it usually holds the minimum), then, in order of
        // their bounds, only the groups below what it gave: sorting those few instead of all
        // groups (the sort was a tenth of a Case 2 plan's shortening).
        let bounds: Vec<f64> = self.groups.iter().map(lower).collect();
        let first = (0..bounds.len())
            .min_by(|&a, &b| bounds[a].total_cmp(&bounds[b]))
            .expect("a sample has groups");
        let mut best = (f64::INFINITY, 0);
        search(first, &mut best);
        let mut order: Vec<(f64, usize)> = (0..bounds.len())
            .filter(|&g| g != first && bounds[g] < best.0)
            .map(|g| (bounds[g], g))
            .collect();
        order.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
        for (lb, g) in order {
            if lb >= best.0 {
                break;
            }
            search(g, &mut best);
        }
        Some(best)
    }

    /// Whether every sample point has `dist` at least `limit` (by `lower(sphere)`, a lower
    /// bound of `dist` over a sphere's points, spheres certainly above are skipped: their
    /// bound is above `limit` by more than rounding can move it). The decision
    /// [`Self::min_over_points`] ≥ `limit` without the minimum: no order, and it stops at the
    /// first point below.
    fn all_points_at_least(
        &self,
        dist: &dyn Fn(&[f64; 6]) -> f64,
        lower: &dyn Fn(&Sphere) -> f64,
        limit: f64,
    ) -> bool {
        let skip = limit + PRUNE_MARGIN;
        for group in &self.groups {
            if lower(group) >= skip {
                continue;
            }
            for chunk in &self.chunks[group.start..group.end] {
                if lower(chunk) >= skip {
                    continue;
                }
                if self.points[chunk.start..chunk.end]
                    .iter()
                    .any(|p| dist(p) < limit)
                {
                    return false;
                }
            }
        }
        true
    }

    /// The sample point of I nearest to `z` and its distance (`None` when I has no real
    /// points). The true nearest point of I is within [`Self::delta`] of the bracket this
    /// gives; the direction z − nearest approximates the gradient of the distance to I.
    pub fn nearest_sample(&self, z: &[f64; 6]) -> Option<(f64, [f64; 6])> {
        self.argmin_over_points(&|p| norm(&sub(p, z)), &|s| {
            norm(&sub(&s.centre, z)) - s.radius
        })
        .map(|(d, k)| (d, self.points[k]))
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
        let d = self.min_over_points(&|p| norm(&sub(p, z)), &|s| {
            norm(&sub(&s.centre, z)) - s.radius
        });
        match d {
            Some(d) => ((d - self.delta).max(0.0), d),
            None => (f64::INFINITY, f64::INFINITY),
        }
    }

    /// Whether the segment a → b keeps `threshold` > 0 by the bracket's lower end:
    /// `segment_bounds(a, b).0 >= threshold`, decided without the minimum (every sample point
    /// at least threshold + δ away; `true` when I has no real points).
    pub fn segment_keeps(&self, a: &[f64; 6], b: &[f64; 6], threshold: f64) -> bool {
        debug_assert!(threshold > 0.0);
        let delta = self.delta;
        // d − δ ≥ T for every point, in the same rounding as (min d) − δ ≥ T.
        self.all_points_at_least(
            &|p| point_segment_distance(p, a, b) - delta,
            &|s| point_segment_distance(&s.centre, a, b) - s.radius - delta,
            threshold,
        )
    }

    /// Whether the bracket's upper end is below `threshold`: `segment_bounds(a, b).1 <
    /// threshold` (some sample point of I nearer than it, so the segment certainly comes
    /// closer), decided without the minimum.
    pub fn segment_certainly_below(&self, a: &[f64; 6], b: &[f64; 6], threshold: f64) -> bool {
        !self.points.is_empty()
            && !self.all_points_at_least(
                &|p| point_segment_distance(p, a, b),
                &|s| point_segment_distance(&s.centre, a, b) - s.radius,
                threshold,
            )
    }

    /// Bracket [lo, hi] of the distance from the segment a → b to I.
    pub fn segment_bounds(&self, a: &[f64; 6], b: &[f64; 6]) -> (f64, f64) {
        let d = self.min_over_points(&|p| point_segment_distance(p, a, b), &|s| {
            point_segment_distance(&s.centre, a, b) - s.radius
        });
        match d {
            Some(d) => ((d - self.delta).max(0.0), d),
            None => (f64::INFINITY, f64::INFINITY),
        }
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

    /// The decisions and the nearest-point search give what brute force over every sample
    /// point gives: on 400 seeded segments between FK configurations of Case 2, the nearest
    /// sample distance equals the minimum over all points, and `segment_keeps`
    /// (`segment_certainly_below`) at thresholds at, just below and just above the bracket's
    /// lower (upper) end says what `segment_bounds` says.
    #[test]
    fn decisions_and_nearest_points_agree_with_brute_force() {
        let d = Design::builtin("case2").unwrap();
        let accel = AccelClearance::new(&d, 0.01);
        let mut rng = crate::nag::Rng::new(5);
        let mut checked = 0;
        while checked < 400 {
            let (phi, psi) = (6.3 * rng.uniform(), 6.3 * rng.uniform());
            let step = 0.3 * rng.uniform();
            let (Ok(a), Ok(b)) = (
                d.forward_kinematics(phi, psi),
                d.forward_kinematics(phi + step, psi - step),
            ) else {
                continue;
            };
            checked += 1;
            let (a, b) = (a[0].config.z, b[0].config.z);
            let brute = accel
                .points
                .iter()
                .map(|p| norm(&sub(p, &a)))
                .fold(f64::INFINITY, f64::min);
            let (near, _) = accel.nearest_sample(&a).unwrap();
            assert_eq!(near, brute);
            let (lo, hi) = accel.segment_bounds(&a, &b);
            for t in [
                lo,
                lo * (1.0 - 1e-12),
                lo * (1.0 + 1e-12),
                0.5 * lo,
                2.0 * lo + 0.01,
            ] {
                if t > 0.0 {
                    assert_eq!(accel.segment_keeps(&a, &b, t), lo >= t, "lo {lo}, t {t}");
                }
            }
            for t in [
                hi,
                hi * (1.0 - 1e-12),
                hi * (1.0 + 1e-12),
                0.5 * hi,
                2.0 * hi,
            ] {
                let below = accel.segment_certainly_below(&a, &b, t);
                assert_eq!(below, hi < t, "hi {hi}, t {t}");
            }
        }
    }

    #[test]
    fn bracket_width_follows_the_spacing() {
        let d = Design::builtin("case2").unwrap();
        let coarse = AccelClearance::new(&d, 0.02);
        let fine = AccelClearance::new(&d, 0.005);
        assert!(fine.len() > 3 * coarse.len());
        assert!(coarse.delta <= 0.6 * 0.02 && coarse.delta >= 0.4 * 0.005);
        assert!(fine.delta <= 0.6 * 0.005, "δ = {}", fine.delta);
        // The hierarchy's answer is the brute-force minimum over the sample.
        let z = [0.3, 0.9, 1.0, 0.0, 0.0, 1.0];
        let w = [0.1, 1.1, 0.6, 0.8, 0.8, 0.6];
        let brute = fine
            .points
            .iter()
            .map(|p| norm(&sub(p, &z)))
            .fold(f64::INFINITY, f64::min);
        assert_eq!(fine.point_bounds(&z).1, brute);
        let brute = fine
            .points
            .iter()
            .map(|p| point_segment_distance(p, &z, &w))
            .fold(f64::INFINITY, f64::min);
        assert_eq!(fine.segment_bounds(&z, &w).1, brute);
        // Samples of I are on I: g vanishes there.
        let sys = d.system();
        for z in fine.points.iter().step_by(97) {
            let g = d.g(&sys, &crate::model::Config { z: *z });
            assert!(g.abs() < 1e-8 * d.length_scale().powi(4));
        }
    }
}
