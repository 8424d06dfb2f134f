//! Clearance brackets of nodes and edges, and pruning at a threshold T.
//!
//! Every node c gets a bracket [lo, hi] ∋ D(c) (its Euclidean distance in ℝ⁶ to the input
//! singularities I) and every undirected edge e = [c0, c1] a bracket ∋ D(e) (the segment's
//! distance to I). Decisions are made from the cheapest bracket that settles them:
//!
//! 1. **Node brackets** from the accelerated sample of I ([`super::accel`]): [d − δ, d] with d
//!    the distance to the nearest sample point (or exact 24-path solves when the accelerated
//!    clearance is switched off).
//! 2. **Node bounds of an edge**: every point of the segment is within |e|/2 of an end, so
//!    max((D0 + D1 − |e|)/2, min(D0, D1) − |e|/2) ≤ D(e) ≤ min(D0, D1); both sides are monotone
//!    in D0, D1, so the node brackets' lower and upper ends give a bracket of D(e).
//! 3. **Accelerated segment bracket** [D_pts − δ, D_pts], only for edges that step 2 leaves
//!    undecided at T (intersected with it).
//! 4. **Exact end points**: an end point whose own bracket contains T is solved exactly
//!    (24 paths, once per node however many edges share it), and the edge re-bracketed.
//! 5. **Exact interior**: only then the 36-path interior homotopy; D(e) = min(D0, D1, D_int),
//!    so the bracket becomes [min(lo0, lo1, D_int), min(hi0, hi1, D_int)], which no longer
//!    contains T (step 4 settled the ends).
//!
//! Edges that cross I ([`super::chord_filter`]) have the bracket [0, 0].
//!
//! Failures are conservative: a solve with a failed path is retried once along a different
//! complex detour (a second generic start system, seed + 1); if it still fails, the value
//! found is only an upper bound and the lower bound is 0 (a missing path may be the nearest
//! point of I). An edge left undecided that way is pruned at every T > 0, and counted.

use rayon::prelude::*;
use serde::Serialize;

use crate::model::Config;
use crate::nag::Parallelism;

use super::accel::AccelClearance;
use super::clearance::ClearanceSolver;
use super::graph::RadiusGraph;
use crate::progress::Control;

/// The clearance solver and, made on first need, a second one from another seed (other
/// generic parameters, so other complex paths) for retrying a solve whose path failed.
pub struct Solvers {
    primary: ClearanceSolver,
    design: crate::model::Design,
    seed: u64,
    backup: std::sync::OnceLock<Option<ClearanceSolver>>,
}

impl Solvers {
    /// Sets up the primary solver (the backup waits for a failure).
    pub fn new(
        design: &crate::model::Design,
        seed: u64,
    ) -> Result<Self, crate::nag::critical::CriticalError> {
        Ok(Self {
            primary: ClearanceSolver::new(design, seed, &crate::nag::SolveOptions::default())?,
            design: design.clone(),
            seed,
            backup: std::sync::OnceLock::new(),
        })
    }

    /// The primary solver.
    pub fn primary(&self) -> &ClearanceSolver {
        &self.primary
    }

    /// The solver for attempt 0 or 1 (`None` if the backup could not be set up).
    fn attempt(&self, k: usize) -> Option<&ClearanceSolver> {
        if k == 0 {
            return Some(&self.primary);
        }
        self.backup
            .get_or_init(|| {
                ClearanceSolver::new(
                    &self.design,
                    self.seed.wrapping_add(0x9e37_79b9),
                    &crate::nag::SolveOptions::default(),
                )
                .ok()
            })
            .as_ref()
    }
}

/// A bracket per item: lo ≤ D ≤ hi (lo = hi where exact).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Brackets {
    /// Lower bounds.
    pub lo: Vec<f64>,
    /// Upper bounds.
    pub hi: Vec<f64>,
}

impl Brackets {
    /// Number of items.
    pub fn len(&self) -> usize {
        self.lo.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.lo.is_empty()
    }

    fn contains(&self, k: usize, threshold: f64) -> bool {
        threshold > 0.0 && self.lo[k] < threshold && self.hi[k] >= threshold
    }
}

/// Clearance bounds of an edge from its end-point clearances (see the module docs).
pub fn edge_bounds(d0: f64, d1: f64, length: f64) -> (f64, f64) {
    let lower = ((d0 + d1 - length) / 2.0).max(d0.min(d1) - length / 2.0);
    (lower, d0.min(d1))
}

/// How the clearances were settled.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct EdgeStats {
    /// Undirected edges.
    pub edges: usize,
    /// Edges that cross I (clearance 0, pruned at every T > 0).
    pub crossing_i: usize,
    /// Kept because the node bounds' lower end was ≥ T.
    pub kept_by_bound: usize,
    /// Pruned because the node bounds' upper end was < T.
    pub pruned_by_bound: usize,
    /// Kept because the accelerated bracket's lower end was ≥ T.
    pub kept_by_accel: usize,
    /// Pruned because the accelerated bracket's upper end was < T.
    pub pruned_by_accel: usize,
    /// Decided after exact end-point solves, without an interior solve.
    pub decided_by_exact_ends: usize,
    /// Exact end-point solves (24 paths each, one per node).
    pub node_solves: usize,
    /// Exact interior solves (36 paths each).
    pub solved: usize,
    /// Of the edges that needed any exact solve, pruned.
    pub pruned_solved: usize,
    /// Failed paths over all exact solves, after the retry (counted, never dropped).
    pub path_failures: usize,
    /// Solves retried along a second detour because a path failed.
    pub retried_solves: usize,
    /// Edges still undecided after their solves because of failures: pruned, conservatively.
    pub undecided_pruned: usize,
    /// Edges whose node bounds and accelerated bracket did not overlap (beyond 1e-8
    /// relative): a bound is wrong somewhere; they are solved exactly. 0 in every build.
    pub inconsistent_brackets: usize,
}

/// Progress-free keep mask at `threshold` from the brackets, and the edges it cannot decide
/// (their bracket contains T). T ≤ 0 keeps every edge; undecided edges are not kept.
pub fn rethreshold(c: &Brackets, threshold: f64) -> (Vec<bool>, Vec<usize>) {
    let mut undecided = Vec::new();
    let keep = (0..c.len())
        .map(|k| {
            if threshold <= 0.0 || c.lo[k] >= threshold {
                true
            } else if c.hi[k] < threshold {
                false
            } else {
                undecided.push(k);
                false
            }
        })
        .collect();
    (keep, undecided)
}

/// An exact clearance as a bracket: [d, d] when every path was classified, [0, d] (d the best
/// found, +∞ if none) when a path failed.
fn exact_bracket(min_distance: Option<f64>, failed: usize) -> (f64, f64) {
    let hi = min_distance.unwrap_or(f64::INFINITY);
    if failed == 0 { (hi, hi) } else { (0.0, hi) }
}

/// Runs `solve` with the primary solver and, if a path failed, once more with the second one;
/// returns the last attempt's bracket ([`exact_bracket`]), its failed paths and whether it
/// was retried.
fn retrying(
    solvers: &Solvers,
    solve: impl Fn(&ClearanceSolver) -> (Option<f64>, usize),
) -> ((f64, f64), usize, bool) {
    let mut last = ((0.0, f64::INFINITY), 0, false);
    for (attempt, solver) in (0..2).map_while(|k| solvers.attempt(k).map(|s| (k, s))) {
        let (d, failed) = solve(solver);
        last = (exact_bracket(d, failed), failed, attempt > 0);
        if failed == 0 {
            break;
        }
    }
    last
}

/// Exact clearance of one node, retried once on a failure (see [`retrying`]).
fn solve_node(solvers: &Solvers, z: &[f64; 6]) -> ((f64, f64), usize, bool) {
    retrying(solvers, |solver| {
        let c = solver.point(&Config { z: *z }, Parallelism::Sequential);
        (c.min_distance, c.counts.failed)
    })
}

/// Exact interior clearance of a segment, retried once on a failure (see [`retrying`]). No
/// interior critical point with 0 < t < 1 means the minimum is at an end: +∞ here.
fn solve_interior(solvers: &Solvers, a: &[f64; 6], b: &[f64; 6]) -> ((f64, f64), usize, bool) {
    retrying(solvers, |solver| {
        let (d, counts) = solver.interior(
            &Config { z: *a },
            &Config { z: *b },
            Parallelism::Sequential,
        );
        (d, counts.failed)
    })
}

/// Node brackets for every node: from the accelerated sample of I, or exact solves.
pub fn node_brackets(
    solvers: &Solvers,
    accel: Option<&AccelClearance>,
    nodes: &[[f64; 6]],
    control: &Control,
) -> (Brackets, EdgeStats) {
    control.begin(nodes.len());
    let results: Vec<((f64, f64), usize, bool)> = nodes
        .par_iter()
        .map(|z| {
            if control.cancelled() {
                return ((0.0, f64::INFINITY), 0, false);
            }
            let r = match accel {
                Some(a) => (a.point_bounds(z), 0, false),
                None => solve_node(solvers, z),
            };
            control.tick();
            r
        })
        .collect();
    let mut stats = EdgeStats::default();
    if accel.is_none() {
        stats.node_solves = nodes.len();
    }
    for r in &results {
        stats.path_failures += r.1;
        stats.retried_solves += usize::from(r.2);
    }
    let brackets = Brackets {
        lo: results.iter().map(|r| r.0.0).collect(),
        hi: results.iter().map(|r| r.0.1).collect(),
    };
    (brackets, stats)
}

/// Settles every edge at `threshold`: fills `edges` (every undirected edge's bracket, or
/// [0, 0] where `crosses_i`), narrowing `nodes` where end points are solved; returns the keep
/// mask. `edges` may come in already filled (re-thresholding): then only the edges whose
/// bracket contains T are worked on.
#[allow(clippy::too_many_arguments)]
pub fn settle_edges(
    solvers: &Solvers,
    accel: Option<&AccelClearance>,
    graph: &RadiusGraph,
    nodes: &mut Brackets,
    crosses_i: &[bool],
    edges: &mut Brackets,
    threshold: f64,
    control: &Control,
    stats: &mut EdgeStats,
) -> Vec<bool> {
    let list = graph.undirected_edges();
    let fresh = edges.is_empty();
    stats.edges = list.len();
    control.begin(list.len());
    let node_bound = |nodes: &Brackets, k: usize| {
        let (i, j, w) = list[k];
        let (i, j) = (i as usize, j as usize);
        let lo = edge_bounds(nodes.lo[i], nodes.lo[j], f64::from(w))
            .0
            .max(0.0);
        (lo, nodes.hi[i].min(nodes.hi[j]))
    };
    if fresh {
        let b: Vec<(f64, f64)> = (0..list.len())
            .into_par_iter()
            .map(|k| {
                if crosses_i.get(k).copied().unwrap_or(false) {
                    (0.0, 0.0)
                } else {
                    node_bound(nodes, k)
                }
            })
            .collect();
        edges.lo = b.iter().map(|v| v.0).collect();
        edges.hi = b.iter().map(|v| v.1).collect();
        stats.crossing_i = crosses_i.iter().filter(|c| **c).count();
    }
    // Which step decided each edge (for the statistics): 0 node bounds, 1 accel, 2 exact ends,
    // 3 interior solve.
    let mut step = vec![0u8; list.len()];
    let undecided: Vec<usize> = (0..list.len())
        .filter(|&k| edges.contains(k, threshold))
        .collect();
    // Step 3: accelerated segment brackets for the undecided.
    let mut inconsistent = Vec::new();
    if let Some(a) = accel {
        let refined: Vec<(usize, f64, f64, bool)> = undecided
            .par_iter()
            .map(|&k| {
                let (i, j, _) = list[k];
                let (alo, ahi) =
                    a.segment_bounds(&graph.nodes[i as usize], &graph.nodes[j as usize]);
                let (lo, hi) = (edges.lo[k], edges.hi[k]);
                let tol = 1e-8 * (1.0 + ahi.abs());
                if alo > hi + tol || lo > ahi + tol {
                    (k, lo.min(alo), hi.max(ahi), true)
                } else {
                    let nlo = lo.max(alo);
                    (k, nlo, hi.min(ahi).max(nlo), false)
                }
            })
            .collect();
        for (k, lo, hi, bad) in refined {
            edges.lo[k] = lo;
            edges.hi[k] = hi;
            step[k] = 1;
            if bad {
                inconsistent.push(k);
            }
        }
    }
    stats.inconsistent_brackets += inconsistent.len();
    let mut undecided: Vec<usize> = undecided
        .into_iter()
        .filter(|&k| edges.contains(k, threshold))
        .chain(inconsistent.iter().copied().filter(|_| threshold > 0.0))
        .collect();
    undecided.sort_unstable();
    undecided.dedup();
    // Step 4: exact end points whose bracket contains T.
    let mut ends: Vec<usize> = undecided
        .iter()
        .flat_map(|&k| [list[k].0 as usize, list[k].1 as usize])
        .filter(|&i| nodes.contains(i, threshold))
        .collect();
    ends.sort_unstable();
    ends.dedup();
    control.begin(ends.len() + undecided.len());
    let solved_ends: Vec<(usize, (f64, f64), usize, bool)> = ends
        .par_iter()
        .map(|&i| {
            if control.cancelled() {
                return (i, (nodes.lo[i], nodes.hi[i]), 0, false);
            }
            let (b, f, r) = solve_node(solvers, &graph.nodes[i]);
            control.tick();
            (i, b, f, r)
        })
        .collect();
    stats.node_solves += solved_ends.len();
    for (i, (lo, hi), f, r) in solved_ends {
        // Narrow, never widen: both brackets hold.
        nodes.lo[i] = nodes.lo[i].max(lo);
        nodes.hi[i] = nodes.hi[i].min(hi).max(nodes.lo[i]);
        stats.path_failures += f;
        stats.retried_solves += usize::from(r);
    }
    for &k in &undecided {
        let (lo, hi) = node_bound(nodes, k);
        edges.lo[k] = edges.lo[k].max(lo);
        edges.hi[k] = edges.hi[k].min(hi).max(edges.lo[k]);
        step[k] = 2;
    }
    // Step 5: interior solves for what is left.
    let interior: Vec<usize> = undecided
        .iter()
        .copied()
        .filter(|&k| edges.contains(k, threshold))
        .collect();
    let solved: Vec<(usize, (f64, f64), usize, bool)> = interior
        .par_iter()
        .map(|&k| {
            let (i, j, _) = list[k];
            if control.cancelled() {
                return (k, (edges.lo[k], edges.hi[k]), 0, false);
            }
            let (b, f, r) =
                solve_interior(solvers, &graph.nodes[i as usize], &graph.nodes[j as usize]);
            control.tick();
            (k, b, f, r)
        })
        .collect();
    stats.solved += solved.len();
    for (k, (ilo, ihi), f, r) in solved {
        let (i, j, _) = list[k];
        let (i, j) = (i as usize, j as usize);
        edges.lo[k] = nodes.lo[i].min(nodes.lo[j]).min(ilo);
        edges.hi[k] = nodes.hi[i].min(nodes.hi[j]).min(ihi).max(edges.lo[k]);
        step[k] = 3;
        stats.path_failures += f;
        stats.retried_solves += usize::from(r);
    }
    let (keep, still) = rethreshold(edges, threshold);
    stats.undecided_pruned += still.len();
    for k in 0..list.len() {
        if crosses_i.get(k).copied().unwrap_or(false) && fresh {
            continue;
        }
        let kept = keep[k];
        if !fresh && step[k] == 0 {
            continue;
        }
        match (step[k], kept) {
            (0, true) => stats.kept_by_bound += 1,
            (0, false) => stats.pruned_by_bound += 1,
            (1, true) => stats.kept_by_accel += 1,
            (1, false) => stats.pruned_by_accel += 1,
            (2, k2) => {
                stats.decided_by_exact_ends += 1;
                stats.pruned_solved += usize::from(!k2);
            }
            (_, k2) => stats.pruned_solved += usize::from(!k2),
        }
    }
    keep
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edge_bounds_bracket_the_clearance() {
        let (lo, hi) = edge_bounds(1.0, 0.8, 0.4);
        assert!((lo - 0.7).abs() < 1e-15 && hi == 0.8);
    }

    #[test]
    fn a_failed_solve_is_never_far_away() {
        assert_eq!(exact_bracket(Some(0.4), 0), (0.4, 0.4));
        assert_eq!(exact_bracket(Some(0.4), 1), (0.0, 0.4));
        assert_eq!(exact_bracket(None, 2), (0.0, f64::INFINITY));
        // An undecided bracket is not kept at any T > 0 that it contains.
        let b = Brackets {
            lo: vec![0.0, 0.5],
            hi: vec![0.4, 0.5],
        };
        let (keep, undecided) = rethreshold(&b, 0.3);
        assert_eq!(keep, vec![false, true]);
        assert_eq!(undecided, vec![0]);
    }
}
