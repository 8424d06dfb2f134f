//! A* on the CSR radius graph (ours: 2.8× faster than petgraph's on a Case 1 roadmap,
//! `benches/astar.rs`), optionally with landmark bounds ([`super::landmarks`]), and the
//! expansion of an undirected keep mask to the CSR's directed edges that it walks.

use super::RadiusGraph;
use super::landmarks::Landmarks;
use crate::model::config::distance as dist;

/// The open set: a 4-ary min-heap of (f, node) with each node's position, so an improved node
/// moves up in place (decrease-key) instead of being pushed again. Ordered by f, then by node
/// index: the order in which a heap of entries pushed anew on every improvement (the stale
/// ones skipped) pops its live entries, so the search expands the same nodes in the same
/// order. On a Case 2 roadmap at ε = 0.024 that heap held ~3 stale entries per live one.
struct OpenSet {
    heap: Vec<(f64, u32)>,
    /// Position of each node in `heap` (`u32::MAX`: not in it).
    pos: Vec<u32>,
}

impl OpenSet {
    fn new(n: usize) -> Self {
        Self {
            heap: Vec::new(),
            pos: vec![u32::MAX; n],
        }
    }

    #[inline]
    fn before(a: (f64, u32), b: (f64, u32)) -> bool {
        a.0 < b.0 || (a.0 == b.0 && a.1 < b.1)
    }

    #[inline]
    fn place(&mut self, i: usize, item: (f64, u32)) {
        self.heap[i] = item;
        self.pos[item.1 as usize] = i as u32;
    }

    /// Puts `node` in with key `f`, or lowers its key to `f` (never raises it).
    fn push_or_lower(&mut self, node: u32, f: f64) {
        let at = self.pos[node as usize];
        let mut i = if at == u32::MAX {
            self.heap.push((f, node));
            self.heap.len() - 1
        } else {
            at as usize
        };
        let item = (f, node);
        while i > 0 {
            let up = (i - 1) / 4;
            if !Self::before(item, self.heap[up]) {
                break;
            }
            let moved = self.heap[up];
            self.place(i, moved);
            i = up;
        }
        self.place(i, item);
    }

    /// The node of least key, removed.
    fn pop(&mut self) -> Option<u32> {
        let top = *self.heap.first()?;
        self.pos[top.1 as usize] = u32::MAX;
        let last = self.heap.pop().expect("non-empty");
        if self.heap.is_empty() {
            return Some(top.1);
        }
        let n = self.heap.len();
        let mut i = 0;
        loop {
            let first = 4 * i + 1;
            if first >= n {
                break;
            }
            let mut best = first;
            for c in first + 1..(first + 4).min(n) {
                if Self::before(self.heap[c], self.heap[best]) {
                    best = c;
                }
            }
            if !Self::before(self.heap[best], last) {
                break;
            }
            let moved = self.heap[best];
            self.place(i, moved);
            i = best;
        }
        self.place(i, last);
        Some(top.1)
    }
}

/// A* from `start` to `goal` over the edges `keep` (aligned with
/// [`RadiusGraph::undirected_edges`], given here as a per-directed-edge mask), with the
/// Euclidean heuristic (admissible: every edge weighs its Euclidean length), or with
/// `landmarks` (computed over the same mask) the larger of it and their bound. Returns the
/// node path and its length.
///
/// The open set keeps one entry per node and lowers it in place when the node improves
/// ([`OpenSet`]): on a Case 2 roadmap at ε = 0.024 (201 365 nodes, 9.7 M edges) a heap of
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

    /// The open set pops by (key, node), keys lowered in place included.
    #[test]
    fn the_open_set_pops_in_key_then_node_order() {
        let mut open = OpenSet::new(50);
        let mut rng = crate::nag::Rng::new(9);
        let mut keys = vec![f64::INFINITY; 50];
        for _ in 0..200 {
            let v = ((rng.uniform() * 50.0) as usize).min(49);
            let f = (rng.uniform() * 10.0).floor(); // ties on purpose
            if f < keys[v] {
                keys[v] = f;
                open.push_or_lower(v as u32, f);
            }
        }
        let mut want: Vec<(f64, u32)> = (0..50)
            .filter(|&v| keys[v].is_finite())
            .map(|v| (keys[v], v as u32))
            .collect();
        want.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let got: Vec<u32> = std::iter::from_fn(|| open.pop()).collect();
        assert_eq!(got, want.iter().map(|w| w.1).collect::<Vec<_>>());
    }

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
