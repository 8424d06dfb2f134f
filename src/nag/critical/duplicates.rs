//! Paths of one target homotopy that end on the same solution: one of them jumped, and a
//! solution is missing. [`DistanceSolver::solve`] separates them after every solve (both
//! kinds, both charts), looking at every finite end point, fallbacks included
//! ([`duplicate_groups`]): the groups' members re-tracked in the projective chart, then the
//! missing solutions taken from the conjugates of the solutions found (`conjugates`), then
//! from a second solve of the target (from the generic start where the solver starts at a
//! hub, else monodromy loops at the target), then from the groups' paths tracked again in
//! double-double precision ([`super::super::precise`]), and what is still missing reported
//! as [`PathFailure::Duplicate`]. Every finite end point of a solve is then a
//! distinct solution (multiple roots, groups of singular points only, aside).
//!
//! Found in session 14 and measured in session 15 on the 2000 segments of `fivebar bench nag`
//! (`docs/nag.md`): 84 segments had a duplicate; independent solvers found all 36 distinct
//! critical points on 81 of them, the missing ones ordinary (nonsingular, κ ~ 10²–10³), so the
//! solutions were lost by jumps, not at infinity. With this, 2 segments stayed short; with
//! the conjugates and the double-double track (session 16), none.

use super::super::C64;
use super::super::homotopy::ParameterHomotopy;
use super::super::monodromy::{LoopCorners, MonodromyOptions, monodromy_solve};
use super::super::point_set::PointSet;
use super::super::precise::{PreciseOptions, track_precisely};
use super::super::rng::Rng;
use super::super::solve::{
    Parallelism, PathFailure, PathResult, PathStatus, SolveResult, duplicate_groups,
    refine_end_point, track_parameter_paths, track_paths,
};
use super::{DistanceSolver, to_chart};

/// Most monodromy loops [`DistanceSolver::solve`] runs at a target to complete solutions
/// lost to a path jump, where the solver has no second start (see `complete_missing`).
pub const COMPLETION_LOOPS: usize = 8;

impl DistanceSolver {
    /// Separates paths that ended on the same solution ([`duplicate_groups`]: one jumped, so a
    /// critical point is missing). First every member of every group is re-tracked in the
    /// projective chart from its start solution (either member may be the one that jumped); a
    /// group whose new ends are finite and distinct from each other and from every other
    /// path's solution takes them. For the groups left the missing solutions come from
    /// conjugates and a second solve ([`Self::complete_missing`]), then from the groups'
    /// members tracked in double-double precision ([`Self::track_members_precisely`]): each
    /// new solution found replaces one surplus member of a group (marked `retracked`; its
    /// path is then not the straight one from its start). A surplus member left without one
    /// ends as [`PathFailure::Duplicate`], counted failed: the batch reports a missing
    /// solution rather than a copy. Measured on the 2000 bench segments: 87 solves with a
    /// group (session 15), 53 settled by the re-track (54 with a quarter of the step and a
    /// 1e-12 corrector, at twice the cost), 32 of the rest completed by the second solve, one
    /// by a conjugate and one by the double-double track (session 16): none short
    /// (`docs/nag.md`).
    ///
    /// Why whole solves and not detours of single paths: a detour p_start → p_mid → target
    /// ends where the monodromy loop it makes sends the path — some solution, typically
    /// another path's — so detours of the group's members separated only 48 of the 84
    /// duplicated bench segments (branch `wip-duplicate-detours`), whereas all solutions
    /// tracked along another homotopy arrive at all solutions.
    pub(super) fn separate_duplicates(
        &self,
        result: &mut SolveResult,
        target: &[C64],
        par: Parallelism,
    ) {
        let tol = self.options.same_point_tol;
        let groups = duplicate_groups(&result.paths, tol);
        if groups.is_empty() {
            return;
        }
        let members: Vec<usize> = groups.iter().flatten().copied().collect();
        let starts: Vec<Vec<C64>> = members
            .iter()
            .map(|&i| self.start_solutions[i].clone())
            .collect();
        let straight = ParameterHomotopy {
            system: &self.system,
            p_start: self.start_params.clone(),
            p_target: target.to_vec(),
        };
        let again = track_paths(&straight, &starts, &self.coords, &self.options, par);
        let mut retracked: Vec<Option<PathResult>> = vec![None; result.paths.len()];
        for (&i, mut p) in members.iter().zip(again.paths) {
            p.index = i;
            p.retracked = true;
            retracked[i] = Some(p);
        }
        let mut left = Vec::new();
        for group in groups {
            // The group's new ends, each tested against every other path's solution and the
            // ends before it (the same-point test of `PointSet`).
            let mut known = PointSet::new();
            for (j, p) in result.paths.iter().enumerate() {
                if let Some(y) = p.finite_solution().filter(|_| !group.contains(&j)) {
                    known.push(y.clone());
                }
            }
            let separated = group.iter().all(|&i| {
                retracked[i]
                    .as_ref()
                    .and_then(PathResult::finite_solution)
                    .is_some_and(|x| known.insert(x.clone(), tol))
            });
            if separated {
                for &i in &group {
                    result.paths[i] = retracked[i].take().expect("re-tracked");
                }
            } else {
                left.push(group);
            }
        }
        if left.is_empty() {
            return;
        }
        let surplus: Vec<usize> = left.iter().flat_map(|g| g[1..].to_vec()).collect();
        let mut found = self.complete_missing(result, target, surplus.len(), par);
        if found.len() < surplus.len() {
            let members: Vec<usize> = left.iter().flatten().copied().collect();
            let more = self.track_members_precisely(
                result,
                &found,
                &members,
                target,
                surplus.len() - found.len(),
            );
            found.extend(more);
        }
        for i in surplus {
            match found.pop() {
                Some(p) => result.paths[i] = p.in_place_of(i, &result.paths[i]),
                None => {
                    let p = &mut result.paths[i];
                    p.status = PathStatus::Failed(PathFailure::Duplicate);
                    p.solution = None;
                }
            }
        }
    }

    /// Up to `missing` solutions at `target` that neither `result` nor `found` has, from the
    /// paths of `members` (the groups no double-precision route separated) tracked again in
    /// double-double precision from their start solutions in the projective chart
    /// ([`track_precisely`]). A new end point is nonsingular if its κ is below
    /// `singular_condition`, else ill-conditioned (`Singular { winding: 1 }`: finite and
    /// accurate, but beyond what double precision can refine; [`DistanceSolver::solve`]'s last
    /// step, `polish`, classifies it by double-double's bound). Measured on the 2000 bench
    /// segments (`docs/nag.md`): runs on the one segment left short, whose four missing
    /// critical points (|w| ≈ 3·10⁴, κ ≈ 2–4·10¹⁰) are near solutions at infinity, and finds
    /// all four.
    fn track_members_precisely(
        &self,
        result: &SolveResult,
        found: &[PathResult],
        members: &[usize],
        target: &[C64],
        missing: usize,
    ) -> Vec<PathResult> {
        let tol = self.options.same_point_tol;
        let mut known = result.finite_point_set();
        for x in found.iter().filter_map(PathResult::finite_solution) {
            known.insert(x.clone(), tol);
        }
        let mut more = Vec::new();
        for &i in members {
            if more.len() == missing {
                break;
            }
            let Ok(end) = track_precisely(
                &self.system,
                &self.start_params,
                target,
                &self.start_solutions[i],
                &PreciseOptions::default(),
            ) else {
                continue;
            };
            let Some(w) = self
                .coords
                .dehomogenize(&end.x, self.options.at_infinity_tol)
            else {
                continue;
            };
            if !known.insert(w.clone(), tol) {
                continue;
            }
            let status = if end.condition < self.options.singular_condition {
                PathStatus::Nonsingular
            } else {
                PathStatus::Singular { winding: 1 }
            };
            more.push(PathResult {
                index: i,
                status,
                endpoint: end.x,
                solution: Some(w),
                condition: end.condition,
                residual: end.residual,
                steps: end.steps,
                rejected_steps: end.rejected_steps,
                retracked: true,
            });
        }
        more
    }

    /// Up to `missing` solutions at `target` that no path of `result` has: first the
    /// conjugates the solutions lack ([`Self::missing_conjugates`], exact and a Newton
    /// refinement each), then from a second,
    /// independent solve of the target: where the target homotopies start at a hub, the generic
    /// solutions tracked from the generic parameters (projective chart), their new nonsingular
    /// end points taken. Without a hub that would repeat the first solve, so monodromy runs
    /// from the target instead: loops target → p1 → p2 → target through random complex
    /// parameters (projective chart), tracking every distinct finite solution known (an
    /// ill-conditioned one may come back nonsingular, and must not count as new), at most
    /// [`COMPLETION_LOOPS`] loops, each new end point refined at the target
    /// ([`refine_end_point`]) and kept if nonsingular; a loop permutes the solutions, so the
    /// images of all known ones include the missing one unless the loop fixes it. Measured on
    /// the 2000 bench segments (`docs/nag.md`): after the generic start's solve, loops found
    /// nothing more and cost ~35 segment solves on each segment that stays short, so with a
    /// hub they do not run.
    fn complete_missing(
        &self,
        result: &SolveResult,
        target: &[C64],
        missing: usize,
        par: Parallelism,
    ) -> Vec<PathResult> {
        let tol = self.options.same_point_tol;
        let mut all_finite = result.finite_point_set();
        // Conjugates first: exact and cheap (a Newton refinement each).
        let mut found = self.missing_conjugates(&mut all_finite, target, missing);
        if found.len() == missing {
            return found;
        }
        if self.starts_at_hub() {
            let second = track_parameter_paths(
                &self.system,
                &self.coords,
                &self.generic.params,
                target,
                &self.generic.solutions,
                &self.options,
                par,
            );
            for p in second.paths {
                if found.len() < missing
                    && let Some(w) = p.solution.as_ref().filter(|_| p.is_nonsingular())
                    && all_finite.insert(w.clone(), tol)
                {
                    found.push(p);
                }
            }
            return found;
        }
        // Seeds in the chart: every distinct finite solution known.
        let seeds: Vec<Vec<C64>> = all_finite
            .points()
            .iter()
            .map(|x| to_chart(x, &self.coords, &self.charts))
            .collect();
        let options = MonodromyOptions {
            target_count: Some(seeds.len() + missing - found.len()),
            max_stale_loops: COMPLETION_LOOPS,
            max_loops: COMPLETION_LOOPS,
            solve: self.options,
            // Loops growing from half the target's size: a real target can sit far from the
            // discriminant or close to it.
            corners: LoopCorners::AroundStart {
                first: 0.5,
                growth: 1.5,
                sizes: COMPLETION_LOOPS,
            },
        };
        // Seeded by the target, so a solve is reproducible.
        let seed = target.iter().fold(0x636f_6d70_6c65_7465u64, |h, v| {
            (h ^ v.re.to_bits()).wrapping_mul(0x0100_0000_01b3) ^ v.im.to_bits()
        });
        let mut rng = Rng::new(seed);
        let mono = monodromy_solve(
            &self.system,
            &self.coords,
            target.to_vec(),
            seeds,
            &mut rng,
            &options,
            par,
        );
        let at_target = ParameterHomotopy {
            system: &self.system,
            p_start: target.to_vec(),
            p_target: target.to_vec(),
        };
        for x in mono.solutions {
            if found.len() == missing {
                break;
            }
            let Some(p) = refine_end_point(&at_target, x, &self.coords, &self.options, 0) else {
                continue;
            };
            let Some(w) = p.solution.as_ref().filter(|_| p.is_nonsingular()) else {
                continue;
            };
            if all_finite.insert(w.clone(), tol) {
                found.push(p);
            }
        }
        found
    }
}

#[cfg(test)]
pub(super) mod tests {
    use super::super::super::linalg::{dist_inf, norm_inf};
    use super::super::{DistanceKind, TargetSpread};
    use super::*;
    use crate::nag::SolveOptions;
    use crate::poly::Poly;

    /// The ellipse x²/4 + y² = 1 in ℝ²: four critical points of the distance from a
    /// generic point (its ED degree). (The generic solve's monodromy, whose loop corners are
    /// standard normal, saturates below 4 with some seeds — 3 with seed 4, 1 with seed 5 —
    /// as such loops rarely go round the evolute, which reaches out to |c| = 3; seeds 0–3
    /// find 4. `docs/nag.md`.)
    pub(in crate::nag::critical) fn ellipse_solver() -> DistanceSolver {
        let (x, y) = (Poly::var(2, 0), Poly::var(2, 1));
        let ellipse = &(&(&x * &x).scale(0.25) + &(&y * &y)) - &Poly::constant(2, 1.0);
        DistanceSolver::new(
            &[ellipse],
            DistanceKind::Endpoint,
            None,
            2,
            &SolveOptions::default(),
            Parallelism::Sequential,
        )
        .expect("solver")
    }

    pub(in crate::nag::critical) fn real(c: &[f64]) -> Vec<C64> {
        c.iter().map(|&v| C64::new(v, 0.0)).collect()
    }

    pub(in crate::nag::critical) fn same(a: &[C64], b: &[C64]) -> bool {
        dist_inf(a, b) <= 1e-8 * (1.0 + norm_inf(a))
    }

    /// A solution taken out of a solve is found again by the second solve: from the generic
    /// start where the solver starts at a hub, by monodromy at the target where it does not.
    #[test]
    fn a_missing_solution_is_completed_with_and_without_a_hub() {
        let generic = ellipse_solver();
        assert_eq!(generic.n_paths(), 4);
        let spread = TargetSpread {
            mean: vec![0.0, 0.0],
            spread: vec![1.5, 1.0],
        };
        let hub = generic.with_hub(&spread, 3).expect("hub");
        for solver in [&generic, &hub] {
            for c in [[0.7, 0.3], [-2.5, 1.5], [0.1, -0.05]] {
                let full = solver.solve(&c, Parallelism::Sequential).result;
                assert_eq!(full.distinct_finite(), 4);
                for lost in 0..4 {
                    let mut partial = full.clone();
                    let x = partial.paths[lost].solution.take().expect("finite");
                    partial.paths[lost].status = PathStatus::Failed(PathFailure::Duplicate);
                    let found =
                        solver.complete_missing(&partial, &real(&c), 1, Parallelism::Sequential);
                    assert_eq!(found.len(), 1, "hub {} {c:?}", solver.starts_at_hub());
                    let y = found[0].solution.as_ref().expect("finite");
                    assert!(same(&x, y), "{x:?} vs {y:?}");
                    assert!(found[0].is_nonsingular());
                }
            }
        }
    }

    /// A path made to end on another path's solution is re-tracked back to its own, and a
    /// solve with nothing duplicated is left as it is.
    #[test]
    fn a_copied_end_point_is_separated_by_the_re_track() {
        let solver = ellipse_solver();
        let c = [1.2, -0.4];
        let clean = solver.solve(&c, Parallelism::Sequential).result;
        let mut untouched = clean.clone();
        solver.separate_duplicates(&mut untouched, &real(&c), Parallelism::Sequential);
        assert_eq!(untouched, clean);
        let mut copied = clean.clone();
        copied.paths[0] = PathResult {
            index: 0,
            ..clean.paths[2].clone()
        };
        assert_eq!(copied.distinct_finite(), 3);
        solver.separate_duplicates(&mut copied, &real(&c), Parallelism::Sequential);
        assert_eq!(copied.distinct_finite(), 4);
        assert_eq!(copied.counts().failed, 0);
        let x = clean.paths[0].solution.as_ref().expect("finite");
        let y = copied.paths[0].solution.as_ref().expect("finite");
        assert!(same(x, y), "{x:?} vs {y:?}");
        assert!(copied.paths[0].retracked);
    }
}
