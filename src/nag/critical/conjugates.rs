//! Solutions completed by complex conjugation. The distance systems have real coefficients
//! ([`crate::poly::Poly`] is real) and [`DistanceSolver::solve`] takes real parameters, so
//! the conjugate of a critical point is a critical point: the finite solutions of a solve
//! are closed under conjugation, and a nonreal solution whose conjugate is not among them
//! names a missing solution exactly. Its conjugate is refined at the target (Newton in the
//! projective chart) and kept if it converges to that same point.
//!
//! Found in session 16 on the 2000 segments of `fivebar bench nag` (`docs/nag.md`): of the
//! two segments still short after the separation of duplicates, one (Case 1,
//! (φ, ψ) = (−2.348464, −2.293065)) missed the conjugate of an ill-conditioned solution it
//! had (|w| ≈ 1.7·10³, |λ| ≈ 1.4·10⁴, κ ≈ 6·10⁷), which every other route found only at the
//! cost of a full second solve; the other's 32 solutions are closed under conjugation
//! (8 real, 12 pairs), so conjugation cannot complete it.

use super::super::C64;
use super::super::homotopy::ParameterHomotopy;
use super::super::linalg::{dist_inf, norm_inf};
use super::super::point_set::PointSet;
use super::super::solve::{PathResult, PathStatus, SolveResult, refine_end_point};
use super::{DistanceSolver, to_chart};

impl DistanceSolver {
    /// Up to `limit` solutions at the real `target` that `known` (distinct finite solutions,
    /// affine) lacks although their conjugates are in it, each refined at the target and
    /// added to `known`. A conjugate whose Newton refinement does not converge (nonsingular,
    /// or ill-conditioned as its original may be: [`refine_end_point`]) or lands on another
    /// point is not taken. Empty for a target that is not real (nothing then pairs the
    /// solutions).
    pub(super) fn missing_conjugates(
        &self,
        known: &mut PointSet,
        target: &[C64],
        limit: usize,
    ) -> Vec<PathResult> {
        let mut found = Vec::new();
        if limit == 0 || target.iter().any(|v| v.im != 0.0) {
            return found;
        }
        let tol = self.options.same_point_tol;
        let at_target = ParameterHomotopy {
            system: &self.system,
            p_start: target.to_vec(),
            p_target: target.to_vec(),
        };
        let originals = known.points().to_vec();
        for x in originals {
            if found.len() == limit {
                break;
            }
            let conjugate: Vec<C64> = x.iter().map(C64::conj).collect();
            if !known.is_new(&conjugate, tol) {
                continue;
            }
            let start = to_chart(&conjugate, &self.coords, &self.charts);
            let Some(p) = refine_end_point(&at_target, start, &self.coords, &self.options, 0)
            else {
                continue;
            };
            // The same-point test of `PointSet`.
            let lands_there = p
                .finite_solution()
                .is_some_and(|y| dist_inf(y, &conjugate) <= tol * (1.0 + norm_inf(&conjugate)));
            if lands_there && known.insert(p.solution.clone().expect("finite"), tol) {
                found.push(p);
            }
        }
        found
    }

    /// Gives the paths of `result` that did not end finite (failed first, then at infinity)
    /// the conjugates of its nonreal solutions that it lacks ([`Self::missing_conjugates`]),
    /// each marked `retracked` with its path's step counts kept. For the solves whose
    /// duplicates were completed first (`separate_duplicates` takes conjugates before a
    /// second solve) this finds nothing more; it covers paths that failed on the way or were
    /// called infinite.
    pub(super) fn complete_conjugates(&self, result: &mut SolveResult, target: &[C64]) {
        let mut slots: Vec<usize> = (0..result.paths.len())
            .filter(|&i| matches!(result.paths[i].status, PathStatus::Failed(_)))
            .collect();
        slots.extend(
            (0..result.paths.len()).filter(|&i| result.paths[i].status == PathStatus::AtInfinity),
        );
        if slots.is_empty() {
            return;
        }
        let mut known = result.finite_point_set();
        let found = self.missing_conjugates(&mut known, target, slots.len());
        for (i, p) in slots.into_iter().zip(found) {
            result.paths[i] = p.in_place_of(i, &result.paths[i]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::duplicates::tests::{ellipse_solver, real, same};
    use super::*;
    use crate::nag::Parallelism;
    use crate::nag::solve::PathFailure;

    /// Outside the ellipse's evolute (|2c_x|^⅔ + |c_y|^⅔ > 3^⅔) two of the four critical
    /// points are a conjugate pair: either one taken out of a solve is restored exactly from
    /// the other; a real one taken out has no partner and is not (the second solve's work).
    #[test]
    fn a_lost_solution_is_restored_from_its_conjugate_and_a_real_one_is_not() {
        let solver = ellipse_solver();
        let c = [-2.5, 1.5];
        let full = solver.solve(&c, Parallelism::Sequential).result;
        assert_eq!(full.distinct_finite(), 4);
        let real_tol = solver.options.real_tol;
        let nonreal: Vec<usize> = (0..4)
            .filter(|&i| !full.paths[i].is_real(real_tol))
            .collect();
        assert_eq!(nonreal.len(), 2, "{full:?}");
        let mut untouched = full.clone();
        solver.complete_conjugates(&mut untouched, &real(&c));
        assert_eq!(untouched, full);
        for lost in 0..4 {
            let mut partial = full.clone();
            let x = partial.paths[lost].solution.take().expect("finite");
            partial.paths[lost].status = PathStatus::Failed(PathFailure::Duplicate);
            solver.complete_conjugates(&mut partial, &real(&c));
            if nonreal.contains(&lost) {
                assert_eq!(partial.distinct_finite(), 4);
                let p = &partial.paths[lost];
                assert!(p.retracked && p.is_nonsingular());
                assert!(same(&x, p.solution.as_ref().expect("finite")));
            } else {
                assert_eq!(partial.distinct_finite(), 3);
                assert!(partial.paths[lost].status == PathStatus::Failed(PathFailure::Duplicate));
            }
        }
    }

    /// A target that is not real pairs nothing: no conjugate is taken.
    #[test]
    fn a_complex_target_takes_no_conjugates() {
        let solver = ellipse_solver();
        let c = [-2.5, 1.5];
        let full = solver.solve(&c, Parallelism::Sequential).result;
        let lost = (0..4)
            .find(|&i| !full.paths[i].is_real(solver.options.real_tol))
            .expect("a nonreal critical point");
        let mut known = PointSet::new();
        for (i, p) in full.paths.iter().enumerate() {
            if let Some(x) = p.finite_solution().filter(|_| i != lost) {
                known.push(x.clone());
            }
        }
        // With the real target its conjugate is restored.
        assert_eq!(
            solver
                .missing_conjugates(&mut known.clone(), &real(&c), 1)
                .len(),
            1
        );
        let complex_target = [C64::new(-2.5, 0.1), C64::new(1.5, 0.0)];
        assert!(
            solver
                .missing_conjugates(&mut known, &complex_target, 1)
                .is_empty()
        );
        assert_eq!(known.len(), 3);
    }
}
