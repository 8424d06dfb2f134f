//! Where the target homotopies start: the generic solve's parameters, or a **hub** nearer
//! the targets.
//!
//! Every target is one parameter homotopy from the start parameters p₀ to the target's. Its
//! cost grows with the way from p₀ to the target: the paths' curvature, and with it the
//! number of predictor steps. The generic solve's p₀ comes out of how the seeds are built
//! (a random point of V plus a random normal vector: |c_i| ~ 3–5 for the five-bar, whose
//! targets, points of C in the canonical frame, have |c_i| ≲ 1), so the way is long. A hub
//! is a draw from the targets' own distribution, complexified: per coordinate of the point
//! c (for lines c₀), mean + spread·ζ with ζ standard complex normal; for lines the direction
//! u is a random real unit vector plus an imaginary part of the same size, scaled so that
//! u·u = 1 (bilinear, as for every real target; an isotropic u, u·u ≈ 0, would degenerate
//! the line's parametrisation). The imaginary parts keep the hub off the real discriminant,
//! as the γ-trick does; the generic solutions are tracked to it once (projective chart), and
//! it is used only if every one arrives nonsingular and distinct ([`DistanceSolver::with_start`];
//! else the next draw, [`HUB_DRAWS`] in all, else the caller keeps the generic start). Draws
//! differ (five-bar end points 9.1–12.1 steps per path over six draws):
//! [`DistanceSolver::with_best_hub`] takes, of the accepted draws, the one that reaches a few
//! sample targets in the fewest steps.
//!
//! Measured on the five-bar (throw-away loop, 2 × 500 random configurations, one thread):
//! end points 11.6 → 9.7–9.8 accepted steps per path, 16.0 → 12.9 factorisations, 82.5 →
//! 68.9 solves, 1.25 → 0.6–0.7 rejected steps, ~12.0k → ~14–15.7k paths per second; lines
//! 17.0 → 15–16 steps, ~5.7k → ~6.4k.

use super::super::C64;
use super::super::point_set::PointSet;
use super::super::rng::Rng;
use super::super::solve::{Parallelism, track_parameter_paths};
use super::{AffineTracking, CriticalError, DistanceKind, DistanceSolver};

/// Draws of a hub [`DistanceSolver::with_hub`] tries before giving up.
pub const HUB_DRAWS: usize = 4;

/// Where the targets of a distance problem lie: per coordinate of the point c (of c₀ for
/// lines), the mean and the spread (standard deviation) over the targets expected.
#[derive(Clone, Debug, PartialEq)]
pub struct TargetSpread {
    /// Mean per coordinate.
    pub mean: Vec<f64>,
    /// Standard deviation per coordinate.
    pub spread: Vec<f64>,
}

impl DistanceSolver {
    /// This solver with its target homotopies starting at `params`: the current start
    /// solutions are tracked there (in the projective chart, sequentially) and replace them.
    /// Fails, changing nothing, unless every one arrives nonsingular, distinct from the others
    /// and finite in the affine chart where targets are tracked in it.
    pub fn with_start(&self, params: &[C64]) -> Result<Self, CriticalError> {
        assert_eq!(
            params.len(),
            self.start_params.len(),
            "start parameters of the wrong length"
        );
        let r = track_parameter_paths(
            &self.system,
            &self.coords,
            &self.start_params,
            params,
            &self.start_solutions,
            &self.options,
            Parallelism::Sequential,
        );
        let of = self.start_solutions.len();
        let arrived = r.nonsingular_endpoints();
        let mut distinct = PointSet::new();
        for x in &arrived {
            distinct.insert(x.clone(), self.options.same_point_tol);
        }
        let kept = distinct.len();
        if arrived.len() != of || kept != of {
            return Err(CriticalError::StartLost { kept, of });
        }
        let affine = match &self.affine {
            None => None,
            Some(a) => Some(
                AffineTracking::new(a.system.clone(), &arrived, &self.coords, &self.options)
                    .ok_or(CriticalError::StartLost { kept: 0, of })?,
            ),
        };
        Ok(Self {
            start_params: params.to_vec(),
            start_solutions: arrived,
            affine,
            ..self.clone()
        })
    }

    /// This solver starting from a hub drawn for `targets` (module docs), seeded; the first
    /// of [`HUB_DRAWS`] draws that [`Self::with_start`] accepts, or the last draw's error.
    pub fn with_hub(&self, targets: &TargetSpread, seed: u64) -> Result<Self, CriticalError> {
        self.with_best_hub(targets, &[], seed)
    }

    /// Like [`Self::with_hub`], but of the [`HUB_DRAWS`] draws [`Self::with_start`] accepts,
    /// the one whose homotopies reach the sample targets `samples` (parameters as for
    /// [`Self::solve`]) in the fewest steps, accepted and rejected, with no failed path and
    /// every solution finite at each (draws differ: 13.6–20.0 steps per segment path over six
    /// draws for the five-bar). With no samples, the first draw accepted.
    pub fn with_best_hub(
        &self,
        targets: &TargetSpread,
        samples: &[Vec<f64>],
        seed: u64,
    ) -> Result<Self, CriticalError> {
        let mut best: Option<(usize, Self)> = None;
        let mut last = None;
        for hub in self.hub_draws(targets, seed) {
            let moved = match self.with_start(&hub) {
                Ok(m) => m,
                Err(e) => {
                    last = Some(e);
                    continue;
                }
            };
            if samples.is_empty() {
                return Ok(moved);
            }
            let mut steps = 0;
            let mut clean = true;
            for p in samples {
                let r = moved.solve(p, Parallelism::Sequential).result;
                let c = r.counts();
                clean &= c.failed == 0 && c.finite == moved.n_paths();
                steps += r
                    .paths
                    .iter()
                    .map(|p| p.steps + p.rejected_steps)
                    .sum::<usize>();
            }
            if clean && best.as_ref().is_none_or(|(b, _)| steps < *b) {
                best = Some((steps, moved));
            }
        }
        match best {
            Some((_, s)) => Ok(s),
            None => Err(last.unwrap_or(CriticalError::StartLost {
                kept: 0,
                of: self.start_solutions.len(),
            })),
        }
    }

    /// The [`HUB_DRAWS`] candidate hubs for `targets` (module docs), seeded.
    fn hub_draws(&self, targets: &TargetSpread, seed: u64) -> Vec<Vec<C64>> {
        let n = self.n;
        assert!(
            targets.mean.len() == n && targets.spread.len() == n,
            "target spread needs {n} coordinates"
        );
        let mut rng = Rng::new(seed);
        let mut draws = Vec::with_capacity(HUB_DRAWS);
        for _ in 0..HUB_DRAWS {
            let mut params: Vec<C64> = (0..n)
                .map(|i| C64::new(targets.mean[i], 0.0) + rng.complex_normal() * targets.spread[i])
                .collect();
            if self.kind == DistanceKind::Line {
                let e: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
                let e_norm = e.iter().map(|v| v * v).sum::<f64>().sqrt();
                let scale = 1.0 / (n as f64).sqrt();
                let u: Vec<C64> = e
                    .iter()
                    .map(|v| C64::new(v / e_norm, scale * rng.normal()))
                    .collect();
                let uu: C64 = u.iter().map(|v| v * v).sum();
                let root = uu.sqrt();
                params.extend(u.iter().map(|v| v / root));
            }
            draws.push(params);
        }
        draws
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nag::SolveOptions;
    use crate::poly::Poly;

    /// The unit circle x² + y² − 1 in ℝ²: two critical points of the distance from a generic
    /// point, one at distance |c| − 1 from an outside point c.
    fn circle_solver() -> DistanceSolver {
        let (x, y) = (Poly::var(2, 0), Poly::var(2, 1));
        let circle = &(&(&x * &x) + &(&y * &y)) - &Poly::constant(2, 1.0);
        DistanceSolver::new(
            &[circle],
            DistanceKind::Endpoint,
            None,
            3,
            &SolveOptions::default(),
            Parallelism::Sequential,
        )
        .expect("solver")
    }

    #[test]
    fn a_hub_start_finds_the_same_critical_points() {
        let generic = circle_solver();
        assert_eq!(generic.n_paths(), 2);
        assert!(!generic.starts_at_hub());
        let spread = TargetSpread {
            mean: vec![0.5, 0.0],
            spread: vec![1.0, 1.0],
        };
        let hub = generic.with_hub(&spread, 9).expect("hub");
        assert!(hub.starts_at_hub());
        assert_ne!(hub.start_params(), generic.start_params());
        for c in [[2.0f64, 0.0], [0.3, -0.4], [-1.5, 2.0]] {
            let want = (c[0] * c[0] + c[1] * c[1]).sqrt() - 1.0;
            for s in [&generic, &hub] {
                let r = s.solve(&c, Parallelism::Sequential);
                assert_eq!(r.counts.finite, 2);
                let got = r
                    .min_distance(None)
                    .expect("a real critical point")
                    .distance;
                assert!((got.abs() - want.abs()).abs() < 1e-12, "{got} vs {want}");
            }
        }
    }

    /// Choosing among the draws by the steps to sample targets takes the draw with the
    /// fewest.
    #[test]
    fn the_best_hub_is_the_draw_with_the_fewest_steps_to_the_samples() {
        let generic = circle_solver();
        let spread = TargetSpread {
            mean: vec![0.0, 0.0],
            spread: vec![1.5, 1.5],
        };
        let samples = vec![vec![2.0, 0.5], vec![-0.7, 1.9], vec![0.4, -2.5]];
        let steps = |s: &DistanceSolver| -> usize {
            samples
                .iter()
                .map(|p| {
                    let r = s.solve(p, Parallelism::Sequential).result;
                    r.paths
                        .iter()
                        .map(|p| p.steps + p.rejected_steps)
                        .sum::<usize>()
                })
                .sum()
        };
        let each: Vec<usize> = generic
            .hub_draws(&spread, 4)
            .iter()
            .filter_map(|h| generic.with_start(h).ok())
            .map(|s| steps(&s))
            .collect();
        let best = generic
            .with_best_hub(&spread, &samples, 4)
            .expect("best hub");
        assert!(best.starts_at_hub());
        assert_eq!(steps(&best), *each.iter().min().unwrap(), "{each:?}");
        assert!(
            each.iter().any(|&s| s > steps(&best)),
            "the draws differ: {each:?}"
        );
    }

    /// From the centre of the circle every point of it is critical: the two solutions meet
    /// the degenerate parameter and cannot arrive as two distinct nonsingular points, so the
    /// start is refused and the solver unchanged.
    #[test]
    fn a_start_that_loses_solutions_is_refused() {
        let generic = circle_solver();
        let centre = [C64::new(0.0, 0.0), C64::new(0.0, 0.0)];
        match generic.with_start(&centre) {
            Err(CriticalError::StartLost { kept, of }) => {
                assert_eq!(of, 2);
                assert!(kept < 2);
            }
            other => panic!("expected StartLost, got {other:?}"),
        }
    }
}
