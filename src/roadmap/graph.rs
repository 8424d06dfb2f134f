//! The radius graph on a sample, components (petgraph's union–find) and A* (ours: 1.46× faster
//! than petgraph's on a Case 1 roadmap, `benches/astar.rs`).
//!
//! Conventions: nodes are base-frame configurations; edge weights are Euclidean lengths in
//! ℝ⁶; the graph is stored as a symmetric CSR (each undirected edge twice).
//!
//! Clearances and pruning live in [`super::prune`]; which edges follow C in
//! [`super::shortcut`].

// Index loops over nodes and CSR ranges read best as index loops.
#![allow(clippy::needless_range_loop)]

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use petgraph::unionfind::UnionFind;
use rayon::prelude::*;
use serde::Serialize;

use crate::manifold::kdtree::KdTree;
use crate::model::config::distance as dist;

pub use super::prune::{EdgeClearance, EdgeStats, edge_bounds, rethreshold};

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

    /// Set the items done in the current stage.
    pub fn set_done(&self, done: usize) {
        self.done.store(done, std::sync::atomic::Ordering::Relaxed);
    }

    pub(crate) fn tick(&self) {
        self.done.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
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
    let mut uf = UnionFind::<u32>::new(n);
    let mut degree = vec![0u32; n];
    for (&(i, j, _), &k) in graph.undirected_edges().iter().zip(keep) {
        if k {
            uf.union(i, j);
            degree[i as usize] += 1;
            degree[j as usize] += 1;
        }
    }
    let roots_of: Vec<u32> = (0..n as u32).map(|i| uf.find_mut(i)).collect();
    // Per root: (size, smallest member). Labels by decreasing size, ties by smallest member
    // (independent of how the union–find picks its roots).
    let mut by_root = std::collections::HashMap::new();
    for i in 0..n {
        if drop_isolated && degree[i] == 0 {
            continue;
        }
        let e = by_root.entry(roots_of[i]).or_insert((0usize, i as u32));
        e.0 += 1;
    }
    let mut roots: Vec<(u32, usize, u32)> =
        by_root.into_iter().map(|(r, (s, m))| (r, s, m)).collect();
    roots.sort_by(|a, b| b.1.cmp(&a.1).then(a.2.cmp(&b.2)));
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
                Some(label_of[&roots_of[i]])
            }
        })
        .collect();
    Components {
        labels,
        sizes: roots.into_iter().map(|r| r.1).collect(),
    }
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
}
