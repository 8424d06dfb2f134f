//! The radius graph on a sample as a symmetric CSR (this file), with [`components`]
//! (union–find components and the crate's one labelling rule), [`astar`] (A* on the CSR),
//! [`landmarks`] (its landmark lower bounds and Dijkstra's search) and `open_set` (the
//! decrease-key heap both searches use).
//!
//! Conventions: nodes are base-frame configurations; edge weights are Euclidean lengths in
//! ℝ⁶; the graph is stored as a symmetric CSR (each undirected edge twice).
//!
//! Clearances and pruning live in [`super::prune`]; which edges follow C in
//! [`super::chord_filter`].

// Index loops over nodes and CSR ranges read best as index loops.
#![allow(clippy::needless_range_loop)]

pub mod astar;
pub mod components;
pub mod landmarks;
mod open_set;

use rayon::prelude::*;

use crate::manifold::kdtree::KdTree;
use crate::model::config::distance as dist;

pub use astar::{astar, directed_mask};
pub use components::{Components, LabelledSets, components, label_sets};
pub use landmarks::{DEFAULT_LANDMARKS, Landmarks, dijkstra};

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

    /// For every directed CSR edge k (i → j, aligned with `neighbors`), the index of its
    /// undirected edge in [`RadiusGraph::undirected_edges`]' order (the same for i → j and
    /// j → i). Linear in the edges: the undirected list is the CSR's upper triangle in order,
    /// and the lower triangle of row i meets rows j < i in increasing i, so one cursor per row
    /// finds each reverse edge without a search.
    pub fn undirected_index(&self) -> Vec<u32> {
        let n = self.nodes.len();
        let mut out = vec![u32::MAX; self.neighbors.len()];
        // cursor[j]: the next upper-triangle entry of row j still to be matched.
        let mut cursor: Vec<usize> = (0..n)
            .map(|j| {
                let (a, b) = (self.offsets[j] as usize, self.offsets[j + 1] as usize);
                a + self.neighbors[a..b].partition_point(|&k| (k as usize) < j)
            })
            .collect();
        let mut next = 0u32;
        for i in 0..n {
            let (a, b) = (self.offsets[i] as usize, self.offsets[i + 1] as usize);
            for k in a..b {
                let j = self.neighbors[k] as usize;
                if j > i {
                    out[k] = next;
                    next += 1;
                } else {
                    let r = cursor[j];
                    debug_assert_eq!(self.neighbors[r] as usize, i, "asymmetric CSR");
                    out[k] = out[r];
                    cursor[j] += 1;
                }
            }
        }
        out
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
        let u = g.undirected_index();
        assert_eq!(u.len(), 2 * g.n_edges());
        for (i, j, _) in g.undirected_edges() {
            let k_ij = (g.offsets[i as usize]..g.offsets[i as usize + 1])
                .find(|&k| g.neighbors[k as usize] == j)
                .unwrap();
            let k_ji = (g.offsets[j as usize]..g.offsets[j as usize + 1])
                .find(|&k| g.neighbors[k as usize] == i)
                .unwrap();
            assert_eq!(u[k_ij as usize], u[k_ji as usize]);
        }
        assert!(astar(&g, &dm, 0, 5, None).is_none());
        let all = directed_mask(&g, &vec![true; g.n_edges()]);
        let (path, len) = astar(&g, &all, 0, 5, None).unwrap();
        assert_eq!(path, vec![0, 1, 2, 3, 4, 5]);
        assert!((len - 5.0).abs() < 1e-6);
    }
}
