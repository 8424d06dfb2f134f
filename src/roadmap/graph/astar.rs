//! A* on the CSR radius graph (ours: 2.8× faster than petgraph's on a Case 1 roadmap,
//! `benches/astar.rs`), optionally with landmark bounds ([`super::landmarks`]), and the
//! expansion of an undirected keep mask to the CSR's directed edges that it walks.

use super::RadiusGraph;
use super::landmarks::Landmarks;
use super::open_set::OpenSet;
use crate::model::config::distance as dist;

/// A* from `start` to `goal` over the edges `keep` (aligned with
/// [`RadiusGraph::undirected_edges`], given here as a per-directed-edge mask), with the
/// Euclidean heuristic (admissible: every edge weighs its Euclidean length), or with
/// `landmarks` (computed over the same mask) the larger of it and their bound. Returns the
/// node path and its length.
///
/// The open set keeps one entry per node and lowers it in place when the node improves
/// ([`super::open_set`]): on a Case 2 roadmap at ε = 0.024 (201 365 nodes, 9.7 M edges) a heap of
/// entries pushed anew on every improvement popped 66–73 % stale entries, and the search took
/// 8.4 ms a query against 6.0 ms now (median of 120 live-planner queries), expanding the same
/// nodes in the same order.
pub fn astar(
    graph: &RadiusGraph,
    directed_keep: &[bool],
    start: usize,
    goal: usize,
    landmarks: Option<&Landmarks>,
) -> Option<(Vec<usize>, f64)> {
    let n = graph.nodes.len();
    let towards = landmarks.map(|l| l.towards(goal)).unwrap_or_default();
    let h = |i: usize| {
        let euclid = dist(&graph.nodes[i], &graph.nodes[goal]);
        match landmarks {
            Some(l) => euclid.max(l.lower_bound(&towards, i)),
            None => euclid,
        }
    };
    let mut g = vec![f64::INFINITY; n];
    let mut parent = vec![u32::MAX; n];
    let mut open = OpenSet::new(n);
    g[start] = 0.0;
    open.push_or_lower(start as u32, h(start));
    while let Some(node) = open.pop() {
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
                open.push_or_lower(v as u32, cand + h(v));
            }
        }
    }
    None
}

/// Expands an undirected keep mask (aligned with [`RadiusGraph::undirected_edges`]) to the
/// CSR's directed edges, through [`RadiusGraph::undirected_index`] (linear, no hashing).
pub fn directed_mask(graph: &RadiusGraph, keep: &[bool]) -> Vec<bool> {
    graph
        .undirected_index()
        .iter()
        .map(|&u| keep[u as usize])
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::roadmap::graph::landmarks::{Landmarks, dijkstra};

    /// A* (with and without landmarks) returns paths as long as Dijkstra's distances, summed
    /// the same way, on a random geometric graph in ℝ⁶.
    #[test]
    fn astar_finds_dijkstras_distances() {
        let mut rng = crate::nag::Rng::new(4);
        let nodes: Vec<[f64; 6]> = (0..600)
            .map(|_| std::array::from_fn(|_| rng.uniform()))
            .collect();
        let g = RadiusGraph::build(nodes, 0.45);
        let keep = vec![true; g.neighbors.len()];
        let landmarks = Landmarks::select(&g, &keep, |_| true, 4);
        let mut compared = 0;
        for k in 0..30 {
            let (s, t) = ((k * 37) % 600, (k * 113 + 7) % 600);
            let exact = dijkstra(&g, &keep, s);
            let plain = astar(&g, &keep, s, t, None);
            let with = astar(&g, &keep, s, t, Some(&landmarks));
            match plain {
                Some((path, len)) => {
                    assert_eq!(len, exact[t], "{s} → {t}");
                    assert_eq!((path[0], *path.last().unwrap()), (s, t));
                    let (p2, l2) = with.expect("the same reachability");
                    assert_eq!((p2, l2), (path, len));
                    compared += 1;
                }
                None => assert!(exact[t].is_infinite() && with.is_none()),
            }
        }
        assert!(compared >= 20, "{compared}");
    }
}
