//! The radius graph on a sample, clearance-based pruning, modes and A*.
//!
//! Conventions: nodes are base-frame configurations; edge weights are Euclidean lengths in
//! ℝ⁶; the graph is stored as a symmetric CSR (each undirected edge twice).
//!
//! Clearance of an edge e = (c0, c1) without solving: every point of the segment is within
//! |e|/2 of an end point, so min(D(c0), D(c1)) − |e|/2 ≤ D(e) ≤ min(D(c0), D(c1)), and also
//! D(e) ≥ (D(c0) + D(c1) − |e|)/2 (the bound; the larger of the two lower bounds is
//! used). For a threshold T an edge is **kept unsolved** when its lower bound is ≥ T and
//! **pruned unsolved** when its upper bound is < T; only the edges in between need the exact
//! 36-path homotopy, and each is counted.

// Index loops over nodes and CSR ranges read best as index loops.
#![allow(clippy::needless_range_loop)]

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use rayon::prelude::*;
use serde::Serialize;

use crate::manifold::kdtree::KdTree;
use crate::model::config::distance as dist;
use crate::model::{Config, Design};
use crate::nag::Parallelism;

use super::clearance::ClearanceSolver;

/// r(ε) = 4ε√(2n/(n+1)) for n = 6.
pub fn radius_for_epsilon(epsilon: f64) -> f64 {
    let n: f64 = 6.0;
    4.0 * epsilon * (2.0 * n / (n + 1.0)).sqrt()
}

/// A symmetric radius graph in CSR form.
#[derive(Clone, Debug)]
pub struct RadiusGraph {
    /// Node positions, base frame.
    pub nodes: Vec<[f64; 6]>,
    /// CSR offsets (len = nodes + 1).
    pub offsets: Vec<u32>,
    /// CSR neighbour indices.
    pub neighbors: Vec<u32>,
    /// Edge lengths, aligned with `neighbors`.
    pub lengths: Vec<f32>,
    /// The radius.
    pub radius: f64,
}

impl RadiusGraph {
    /// All pairs within `radius`, found with a KD-tree, in parallel.
    pub fn build(nodes: Vec<[f64; 6]>, radius: f64) -> Self {
        let tree = KdTree::new(&nodes);
        let lists: Vec<Vec<(u32, f32)>> = nodes
            .par_iter()
            .enumerate()
            .map(|(i, p)| {
                let mut v = Vec::new();
                tree.within(p, radius, &mut v);
                let mut out: Vec<(u32, f32)> = v
                    .into_iter()
                    .filter(|&j| j != i)
                    .map(|j| (j as u32, dist(p, &nodes[j]) as f32))
                    .collect();
                out.sort_unstable_by_key(|e| e.0);
                out
            })
            .collect();
        let mut offsets = Vec::with_capacity(nodes.len() + 1);
        let mut neighbors = Vec::new();
        let mut lengths = Vec::new();
        offsets.push(0);
        for l in lists {
            for (j, w) in l {
                neighbors.push(j);
                lengths.push(w);
            }
            offsets.push(neighbors.len() as u32);
        }
        Self {
            nodes,
            offsets,
            neighbors,
            lengths,
            radius,
        }
    }

    /// Number of undirected edges.
    pub fn n_edges(&self) -> usize {
        self.neighbors.len() / 2
    }

    /// Neighbours of node i with edge lengths.
    pub fn edges_of(&self, i: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
        let (a, b) = (self.offsets[i] as usize, self.offsets[i + 1] as usize);
        self.neighbors[a..b]
            .iter()
            .zip(&self.lengths[a..b])
            .map(|(&j, &w)| (j as usize, f64::from(w)))
    }

    /// The undirected edges (i < j) as (i, j, length).
    pub fn undirected_edges(&self) -> Vec<(u32, u32, f32)> {
        (0..self.nodes.len())
            .flat_map(|i| {
                self.edges_of(i)
                    .filter(move |&(j, _)| j > i)
                    .map(move |(j, w)| (i as u32, j as u32, w as f32))
            })
            .collect()
    }
}

/// Clearance bounds of an edge from its end-point clearances (see the module docs).
pub fn edge_bounds(d0: f64, d1: f64, length: f64) -> (f64, f64) {
    let lower = ((d0 + d1 - length) / 2.0).max(d0.min(d1) - length / 2.0);
    (lower, d0.min(d1))
}

/// How each edge's clearance was settled.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct EdgeStats {
    /// Undirected edges.
    pub edges: usize,
    /// Kept because the lower bound was ≥ T.
    pub kept_by_bound: usize,
    /// Pruned because the upper bound was < T.
    pub pruned_by_bound: usize,
    /// Solved exactly (36-path homotopy).
    pub solved: usize,
    /// Of those, pruned.
    pub pruned_solved: usize,
    /// Failed paths in the exact solves.
    pub path_failures: usize,
    /// Kept because the accelerated bracket's lower bound was ≥ T (node bounds undecided).
    pub kept_by_accel: usize,
    /// Pruned because the accelerated bracket's upper bound was < T.
    pub pruned_by_accel: usize,
    /// Edges whose node bounds and accelerated bracket did not overlap (solved exactly; a
    /// non-zero count means a bound is wrong somewhere and deserves a look).
    pub inconsistent_brackets: usize,
}

/// Progress counters and a cancel flag shared with long stages (read from other threads).
#[derive(Debug, Default)]
pub struct Control {
    /// Set to stop: stages skip their remaining work and the build returns `Cancelled`.
    pub cancel: std::sync::atomic::AtomicBool,
    /// Items done in the current stage.
    pub done: std::sync::atomic::AtomicUsize,
    /// Items in the current stage.
    pub total: std::sync::atomic::AtomicUsize,
}

impl Control {
    /// Whether cancel was asked for.
    pub fn cancelled(&self) -> bool {
        self.cancel.load(std::sync::atomic::Ordering::Relaxed)
    }

    /// Start a stage of `total` items.
    pub fn begin(&self, total: usize) {
        self.done.store(0, std::sync::atomic::Ordering::Relaxed);
        self.total
            .store(total, std::sync::atomic::Ordering::Relaxed);
    }

    fn tick(&self) {
        self.done.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    }
}

/// Node clearances D(c), by the 24-path homotopy, in parallel over nodes.
pub fn node_clearances(solver: &ClearanceSolver, nodes: &[[f64; 6]]) -> (Vec<f64>, usize) {
    node_clearances_with(solver, nodes, &Control::default())
}

/// [`node_clearances`] with progress and cancel (cancelled nodes get +∞ and no solve).
pub fn node_clearances_with(
    solver: &ClearanceSolver,
    nodes: &[[f64; 6]],
    control: &Control,
) -> (Vec<f64>, usize) {
    control.begin(nodes.len());
    let results: Vec<(f64, usize)> = nodes
        .par_iter()
        .map(|z| {
            if control.cancelled() {
                return (f64::INFINITY, 0);
            }
            let c = solver.point(&Config { z: *z }, Parallelism::Sequential);
            control.tick();
            (c.min_distance.unwrap_or(f64::INFINITY), c.counts.failed)
        })
        .collect();
    let failures = results.iter().map(|r| r.1).sum();
    (results.into_iter().map(|r| r.0).collect(), failures)
}

/// Which undirected edges survive the threshold T, solving only the undecided ones.
pub fn prune_edges(
    solver: &ClearanceSolver,
    graph: &RadiusGraph,
    node_clearance: &[f64],
    threshold: f64,
) -> (Vec<bool>, EdgeStats) {
    let (keep, stats, _) = prune_edges_with(
        solver,
        None,
        graph,
        node_clearance,
        threshold,
        &Control::default(),
    );
    (keep, stats)
}

/// Per undirected edge, a bracket [lo, hi] of its clearance D(e) (lo = hi = D(e) where it was
/// solved exactly). Any threshold can be applied to it again; only edges whose bracket
/// contains the new T need a solve ([`rethreshold`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct EdgeClearance {
    /// Lower bounds.
    pub lo: Vec<f64>,
    /// Upper bounds.
    pub hi: Vec<f64>,
}

/// Keep mask at `threshold` from the brackets, and the edges it cannot decide (their bracket
/// strictly contains T; they need an exact solve). T ≤ 0 keeps every edge.
pub fn rethreshold(c: &EdgeClearance, threshold: f64) -> (Vec<bool>, Vec<usize>) {
    let mut undecided = Vec::new();
    let keep =
        c.lo.iter()
            .zip(&c.hi)
            .enumerate()
            .map(|(k, (&lo, &hi))| {
                if threshold <= 0.0 || lo >= threshold {
                    true
                } else if hi < threshold {
                    false
                } else {
                    undecided.push(k);
                    false
                }
            })
            .collect();
    (keep, undecided)
}

/// Solve the listed edges exactly and narrow their brackets to the value; returns the
/// number of failed paths.
pub fn solve_edges(
    solver: &ClearanceSolver,
    graph: &RadiusGraph,
    clearance: &mut EdgeClearance,
    which: &[usize],
    control: &Control,
) -> usize {
    let edges = graph.undirected_edges();
    control.begin(which.len());
    let solved: Vec<(usize, Option<f64>, usize)> = which
        .par_iter()
        .map(|&k| {
            if control.cancelled() {
                return (k, None, 0);
            }
            let (i, j, _) = edges[k];
            let s = solver.segment(
                &Config {
                    z: graph.nodes[i as usize],
                },
                &Config {
                    z: graph.nodes[j as usize],
                },
                Parallelism::Sequential,
            );
            control.tick();
            let failed = s.start.counts.failed + s.end.counts.failed + s.interior.failed;
            (k, Some(s.min_distance.unwrap_or(f64::INFINITY)), failed)
        })
        .collect();
    let mut failures = 0;
    for (k, d, f) in solved {
        if let Some(d) = d {
            clearance.lo[k] = d;
            clearance.hi[k] = d;
        }
        failures += f;
    }
    failures
}

/// [`prune_edges`] with the accelerated brackets (when given), progress and cancel (after
/// cancel, undecided edges are left unsolved; the caller must discard the result). Returns the
/// keep mask, the statistics and every edge's clearance bracket.
pub fn prune_edges_with(
    solver: &ClearanceSolver,
    accel: Option<&super::accel::AccelClearance>,
    graph: &RadiusGraph,
    node_clearance: &[f64],
    threshold: f64,
    control: &Control,
) -> (Vec<bool>, EdgeStats, EdgeClearance) {
    let edges = graph.undirected_edges();
    control.begin(edges.len());
    // Brackets: node bounds ∩ accelerated bounds.
    let brackets: Vec<(f64, f64, bool)> = edges
        .par_iter()
        .map_init(Vec::new, |scratch, &(i, j, w)| {
            control.tick();
            let (lo, hi) = edge_bounds(
                node_clearance[i as usize],
                node_clearance[j as usize],
                f64::from(w),
            );
            match accel {
                Some(a) => {
                    let (alo, ahi) = a.segment_bounds(
                        &graph.nodes[i as usize],
                        &graph.nodes[j as usize],
                        scratch,
                    );
                    // Both are rigorous up to rounding; an empty intersection beyond the
                    // solvers' accuracy means one is wrong: flag it (solved exactly).
                    let tol = 1e-8 * (1.0 + ahi.abs());
                    if alo > hi + tol || lo > ahi + tol {
                        (lo.min(alo), hi.max(ahi), true)
                    } else {
                        (lo.max(alo), hi.min(ahi).max(lo.max(alo)), false)
                    }
                }
                None => (lo, hi, false),
            }
        })
        .collect();
    let node_only: Vec<(f64, f64)> = edges
        .iter()
        .map(|&(i, j, w)| {
            edge_bounds(
                node_clearance[i as usize],
                node_clearance[j as usize],
                f64::from(w),
            )
        })
        .collect();
    let mut clearance = EdgeClearance {
        lo: brackets.iter().map(|b| b.0).collect(),
        hi: brackets.iter().map(|b| b.1).collect(),
    };
    let inconsistent: Vec<usize> = brackets
        .iter()
        .enumerate()
        .filter(|(_, b)| b.2)
        .map(|(k, _)| k)
        .collect();
    let (_, mut undecided) = rethreshold(&clearance, threshold);
    undecided.extend(inconsistent.iter().copied().filter(|_| threshold > 0.0));
    undecided.sort_unstable();
    undecided.dedup();
    let mut stats = EdgeStats {
        edges: edges.len(),
        inconsistent_brackets: inconsistent.len(),
        ..EdgeStats::default()
    };
    stats.path_failures = solve_edges(solver, graph, &mut clearance, &undecided, control);
    let (keep, still) = rethreshold(&clearance, threshold);
    debug_assert!(control.cancelled() || still.is_empty());
    stats.solved = undecided.len();
    let solved: std::collections::HashSet<usize> = undecided.iter().copied().collect();
    for (k, &kept) in keep.iter().enumerate() {
        if solved.contains(&k) {
            if !kept {
                stats.pruned_solved += 1;
            }
            continue;
        }
        let (nlo, nhi) = node_only[k];
        let by_nodes = threshold <= 0.0 || nlo >= threshold || nhi < threshold;
        match (kept, by_nodes) {
            (true, true) => stats.kept_by_bound += 1,
            (false, true) => stats.pruned_by_bound += 1,
            (true, false) => stats.kept_by_accel += 1,
            (false, false) => stats.pruned_by_accel += 1,
        }
    }
    (keep, stats, clearance)
}

/// Union–find.
struct Dsu(Vec<u32>);

impl Dsu {
    fn new(n: usize) -> Self {
        Self((0..n as u32).collect())
    }
    fn find(&mut self, x: u32) -> u32 {
        let mut r = x;
        while self.0[r as usize] != r {
            r = self.0[r as usize];
        }
        let mut y = x;
        while self.0[y as usize] != r {
            let next = self.0[y as usize];
            self.0[y as usize] = r;
            y = next;
        }
        r
    }
    fn union(&mut self, a: u32, b: u32) {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra != rb {
            self.0[ra.max(rb) as usize] = ra.min(rb);
        }
    }
}

/// Connected components: a label per node (`None` for nodes with no edge when
/// `drop_isolated`), and the component sizes, largest first.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Components {
    /// Component label per node (labels ordered by decreasing size).
    pub labels: Vec<Option<u32>>,
    /// Sizes, largest first.
    pub sizes: Vec<usize>,
}

impl Components {
    /// Components with at least `min_size` nodes.
    pub fn count_at_least(&self, min_size: usize) -> usize {
        self.sizes.iter().filter(|&&s| s >= min_size).count()
    }
}

/// Components of the subgraph of `graph` whose undirected edges `keep` (aligned with
/// [`RadiusGraph::undirected_edges`]).
pub fn components(graph: &RadiusGraph, keep: &[bool], drop_isolated: bool) -> Components {
    let n = graph.nodes.len();
    let mut dsu = Dsu::new(n);
    let mut degree = vec![0u32; n];
    for (&(i, j, _), &k) in graph.undirected_edges().iter().zip(keep) {
        if k {
            dsu.union(i, j);
            degree[i as usize] += 1;
            degree[j as usize] += 1;
        }
    }
    let mut size_of_root = std::collections::HashMap::new();
    for i in 0..n {
        if drop_isolated && degree[i] == 0 {
            continue;
        }
        *size_of_root.entry(dsu.find(i as u32)).or_insert(0usize) += 1;
    }
    let mut roots: Vec<(u32, usize)> = size_of_root.into_iter().collect();
    roots.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    let label_of: std::collections::HashMap<u32, u32> = roots
        .iter()
        .enumerate()
        .map(|(k, r)| (r.0, k as u32))
        .collect();
    let labels = (0..n)
        .map(|i| {
            if drop_isolated && degree[i] == 0 {
                None
            } else {
                Some(label_of[&dsu.find(i as u32)])
            }
        })
        .collect();
    Components {
        labels,
        sizes: roots.into_iter().map(|r| r.1).collect(),
    }
}

/// Whether the edge between two configurations crosses an output singularity: the sign of
/// the A,C,P or of the B,D,F collinearity function differs at its ends.
pub fn crosses_output_singularity(design: &Design, a: &[f64; 6], b: &[f64; 6]) -> bool {
    let sa = design.singularities(&Config { z: *a });
    let sb = design.singularities(&Config { z: *b });
    sa.output_acp.signum() != sb.output_acp.signum()
        || sa.output_bdf.signum() != sb.output_bdf.signum()
}

#[derive(Copy, Clone, PartialEq)]
struct Open {
    f: f64,
    node: u32,
}

impl Eq for Open {}

impl Ord for Open {
    fn cmp(&self, other: &Self) -> Ordering {
        other.f.total_cmp(&self.f).then(other.node.cmp(&self.node))
    }
}

impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// A* from `start` to `goal` over the edges `keep` (aligned with
/// [`RadiusGraph::undirected_edges`], given here as a per-directed-edge mask), with the
/// Euclidean heuristic (admissible: every edge weighs its Euclidean length). Returns the node
/// path and its length.
pub fn astar(
    graph: &RadiusGraph,
    directed_keep: &[bool],
    start: usize,
    goal: usize,
) -> Option<(Vec<usize>, f64)> {
    let n = graph.nodes.len();
    let h = |i: usize| dist(&graph.nodes[i], &graph.nodes[goal]);
    let mut g = vec![f64::INFINITY; n];
    let mut parent = vec![u32::MAX; n];
    let mut heap = BinaryHeap::new();
    g[start] = 0.0;
    heap.push(Open {
        f: h(start),
        node: start as u32,
    });
    while let Some(Open { node, .. }) = heap.pop() {
        let u = node as usize;
        if u == goal {
            let mut path = vec![goal];
            let mut c = goal;
            while c != start {
                c = parent[c] as usize;
                path.push(c);
            }
            path.reverse();
            return Some((path, g[goal]));
        }
        let (a, b) = (graph.offsets[u] as usize, graph.offsets[u + 1] as usize);
        for k in a..b {
            if !directed_keep[k] {
                continue;
            }
            let v = graph.neighbors[k] as usize;
            let cand = g[u] + f64::from(graph.lengths[k]);
            if cand < g[v] {
                g[v] = cand;
                parent[v] = u as u32;
                heap.push(Open {
                    f: cand + h(v),
                    node: v as u32,
                });
            }
        }
    }
    None
}

/// Expands an undirected keep mask (aligned with [`RadiusGraph::undirected_edges`]) to the
/// CSR's directed edges.
pub fn directed_mask(graph: &RadiusGraph, keep: &[bool]) -> Vec<bool> {
    let mut map = std::collections::HashMap::with_capacity(keep.len());
    for (&(i, j, _), &k) in graph.undirected_edges().iter().zip(keep) {
        map.insert((i, j), k);
    }
    let mut out = Vec::with_capacity(graph.neighbors.len());
    for i in 0..graph.nodes.len() {
        for (j, _) in graph.edges_of(i) {
            let key = if i < j {
                (i as u32, j as u32)
            } else {
                (j as u32, i as u32)
            };
            out.push(map[&key]);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line_graph() -> RadiusGraph {
        // Points on a line in the x coordinate, spacing 1, radius 1.5: a path graph.
        let nodes: Vec<[f64; 6]> = (0..6)
            .map(|i| [f64::from(i), 0.0, 0.0, 0.0, 0.0, 0.0])
            .collect();
        RadiusGraph::build(nodes, 1.5)
    }

    #[test]
    fn radius_graph_is_symmetric_and_within_radius() {
        let g = line_graph();
        assert_eq!(g.n_edges(), 5);
        for i in 0..g.nodes.len() {
            for (j, w) in g.edges_of(i) {
                assert!(w <= 1.5);
                assert!(g.edges_of(j).any(|(k, _)| k == i));
            }
        }
        assert!((radius_for_epsilon(1.0) - 4.0 * (12.0f64 / 7.0).sqrt()).abs() < 1e-15);
    }

    #[test]
    fn components_and_astar() {
        let g = line_graph();
        let mut keep = vec![true; g.n_edges()];
        keep[2] = false; // cut between nodes 2 and 3
        let c = components(&g, &keep, true);
        assert_eq!(c.sizes, vec![3, 3]);
        assert_eq!(c.labels[0], c.labels[2]);
        assert_ne!(c.labels[2], c.labels[3]);
        let dm = directed_mask(&g, &keep);
        assert!(astar(&g, &dm, 0, 5).is_none());
        let all = directed_mask(&g, &vec![true; g.n_edges()]);
        let (path, len) = astar(&g, &all, 0, 5).unwrap();
        assert_eq!(path, vec![0, 1, 2, 3, 4, 5]);
        assert!((len - 5.0).abs() < 1e-6);
    }

    #[test]
    fn edge_bounds_bracket_the_clearance() {
        let (lo, hi) = edge_bounds(1.0, 0.8, 0.4);
        assert!((lo - 0.7).abs() < 1e-15 && hi == 0.8);
    }
}
