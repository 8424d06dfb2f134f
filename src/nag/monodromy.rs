//! Monodromy solving: populate the solutions of F(x; p0) = 0 at generic parameters p0 by
//! tracking known solutions around random loops p0 → p1 → p2 → p0 in parameter space.
//!
//! Each loop permutes the solutions (the monodromy action), so new ones appear. It stops when
//! a known count is reached, or after `max_stale_loops` consecutive loops that found nothing
//! new (the count is then a lower bound, reported as such), or after `max_loops`.

use super::C64;
use super::point_set::PointSet;
use super::rng::Rng;
use super::solve::{Coordinates, Parallelism, SolveOptions, track_parameter_paths};
use super::system::PolySystem;

/// Monodromy settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MonodromyOptions {
    /// Stop as soon as this many solutions are known.
    pub target_count: Option<usize>,
    /// Stop after this many loops in a row without a new solution.
    pub max_stale_loops: usize,
    /// Most loops.
    pub max_loops: usize,
    /// Tracking settings.
    pub solve: SolveOptions,
    /// Where the loops' corners p1, p2 are drawn.
    pub corners: LoopCorners,
}

/// Where a loop's corners p1, p2 lie.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LoopCorners {
    /// Standard complex normal entries (HC.jl's choice; for systems scaled to order one).
    StandardNormal,
    /// p0 + r·ζ, ζ standard complex normal, with r = `first`·(1 + ‖p0‖∞)·`growth`^j on loop
    /// j + 1, j cycling through 0..`sizes`: loops of several sizes from a p0 whose
    /// discriminant may be near or far. (The ellipse x²/4 + y² = 1, distance from the real point
    /// (0.7, 0.3): standard normal corners permuted its 4 critical points in 1 of 8 loops,
    /// corners three times as far in 4 of 8; its discriminant, the evolute, reaches out to
    /// |c| = 3.)
    AroundStart {
        /// Radius of the first loop, relative to 1 + ‖p0‖∞.
        first: f64,
        /// Factor per loop.
        growth: f64,
        /// Sizes before the cycle starts again (at least 1).
        sizes: usize,
    },
}

impl Default for MonodromyOptions {
    fn default() -> Self {
        Self {
            target_count: None,
            max_stale_loops: 12,
            max_loops: 200,
            solve: SolveOptions::default(),
            corners: LoopCorners::StandardNormal,
        }
    }
}

/// Why monodromy stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum MonodromyStop {
    /// The target count was reached.
    TargetReached,
    /// `max_stale_loops` loops found nothing new.
    Saturated,
    /// `max_loops` ran out.
    LoopLimit,
}

/// The solutions at the generic parameters, with bookkeeping.
#[derive(Clone, Debug, PartialEq)]
pub struct MonodromyResult {
    /// The generic parameters p0.
    pub params: Vec<C64>,
    /// Distinct nonsingular solutions at p0 (in the system's coordinates).
    pub solutions: Vec<Vec<C64>>,
    /// Loops run.
    pub loops: usize,
    /// Path segments tracked.
    pub paths_tracked: usize,
    /// Path segments that did not end nonsingular (failed, diverged or singular).
    pub paths_lost: usize,
    /// Why it stopped.
    pub stop: MonodromyStop,
}

fn random_params(n: usize, rng: &mut Rng) -> Vec<C64> {
    (0..n).map(|_| rng.complex_normal()).collect()
}

/// Runs monodromy from `seeds` (solutions at `p0`, in the coordinates `coords` of `system`).
pub fn monodromy_solve(
    system: &PolySystem,
    coords: &Coordinates,
    p0: Vec<C64>,
    seeds: Vec<Vec<C64>>,
    rng: &mut Rng,
    options: &MonodromyOptions,
    par: Parallelism,
) -> MonodromyResult {
    let tol = options.solve.same_point_tol;
    let mut solutions = PointSet::new();
    for s in seeds {
        solutions.insert(s, tol);
    }
    let mut result = MonodromyResult {
        params: p0.clone(),
        solutions: Vec::new(),
        loops: 0,
        paths_tracked: 0,
        paths_lost: 0,
        stop: MonodromyStop::LoopLimit,
    };
    let mut stale = 0;
    let reached = |n: usize| options.target_count.is_some_and(|t| n >= t);
    while result.loops < options.max_loops && !reached(solutions.len()) {
        result.loops += 1;
        let (p1, p2) = match options.corners {
            LoopCorners::StandardNormal => {
                (random_params(p0.len(), rng), random_params(p0.len(), rng))
            }
            LoopCorners::AroundStart {
                first,
                growth,
                sizes,
            } => {
                let j = (result.loops - 1) % sizes.max(1);
                let r = first * (1.0 + super::linalg::norm_inf(&p0)) * growth.powi(j as i32);
                let mut corner =
                    || -> Vec<C64> { p0.iter().map(|a| a + rng.complex_normal() * r).collect() };
                (corner(), corner())
            }
        };
        let mut current = solutions.points().to_vec();
        for (a, b) in [(&p0, &p1), (&p1, &p2), (&p2, &p0)] {
            let r = track_parameter_paths(system, coords, a, b, &current, &options.solve, par);
            result.paths_tracked += current.len();
            current = r.nonsingular_endpoints();
            result.paths_lost += r.paths.len() - current.len();
        }
        let before = solutions.len();
        for s in current {
            solutions.insert(s, tol);
        }
        if solutions.len() == before {
            stale += 1;
            if stale >= options.max_stale_loops {
                result.stop = MonodromyStop::Saturated;
                break;
            }
        } else {
            stale = 0;
        }
    }
    if reached(solutions.len()) {
        result.stop = MonodromyStop::TargetReached;
    }
    result.solutions = solutions.into_points();
    result
}
