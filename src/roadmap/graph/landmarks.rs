//! Landmark lower bounds for A* (ALT: A*, landmarks, triangle inequality; Goldberg and
//! Harrelson, "Computing the shortest path: A* search meets graph theory", SODA 2005).
//!
//! For a landmark L and the graph distance d over the kept edges, the triangle inequality
//! gives d(v, goal) ≥ |d(L, goal) − d(L, v)| (the graph is undirected), a bound that follows
//! the graph where the Euclidean distance in ℝ⁶ cuts across C and across the removed kerf.
//! Both bounds are consistent, and so is their maximum, which [`super::astar`] uses: the path
//! it finds is still a shortest one; it expands fewer nodes on the way.
//!
//! Landmarks are chosen by farthest-point selection in graph distance among the nodes a
//! component labelling keeps (a component without a landmark counts as infinitely far, so
//! every component large enough to be a mode gets one before any gets a second), one
//! Dijkstra search per landmark over the same directed keep mask the queries walk. Distances
//! are stored node-major (a node's bounds are one cache line for 8 landmarks).

use super::RadiusGraph;
use super::open_set::OpenSet;

/// Landmarks a planner prepares per keep mask.
pub const DEFAULT_LANDMARKS: usize = 8;

/// Graph distances from `source` over the directed edges `directed_keep` (∞ where
/// unreachable), summed in the order A* sums them (f64 of the f32 lengths).
pub fn dijkstra(graph: &RadiusGraph, directed_keep: &[bool], source: usize) -> Vec<f64> {
    let n = graph.nodes.len();
    let mut d = vec![f64::INFINITY; n];
    let mut open = OpenSet::new(n);
    d[source] = 0.0;
    open.push_or_lower(source as u32, 0.0);
    while let Some(node) = open.pop() {
        let u = node as usize;
        let (a, b) = (graph.offsets[u] as usize, graph.offsets[u + 1] as usize);
        for k in a..b {
            if !directed_keep[k] {
                continue;
            }
            let v = graph.neighbors[k] as usize;
            let cand = d[u] + f64::from(graph.lengths[k]);
            if cand < d[v] {
                d[v] = cand;
                open.push_or_lower(v as u32, cand);
            }
        }
    }
    d
}

/// Graph distances from a few landmarks, for A*'s lower bound.
#[derive(Clone, Debug, PartialEq)]
pub struct Landmarks {
    /// The landmark nodes.
    sources: Vec<u32>,
    /// d(L_l, v) at `v * sources.len() + l` (∞: another component).
    distances: Vec<f64>,
}

impl Landmarks {
    /// Up to `count` landmarks among the nodes `usable` accepts, by farthest-point selection
    /// over `directed_keep` (module docs), the first the lowest-indexed usable node's farthest
    /// node. Empty when no node is usable.
    pub fn select(
        graph: &RadiusGraph,
        directed_keep: &[bool],
        usable: impl Fn(usize) -> bool,
        count: usize,
    ) -> Self {
        let n = graph.nodes.len();
        let mut sources: Vec<u32> = Vec::with_capacity(count);
        let mut columns: Vec<Vec<f64>> = Vec::with_capacity(count);
        // The least distance of each usable node to the landmarks so far (∞: none in its
        // component yet); −1 for the nodes that may not be landmarks.
        let mut nearest: Vec<f64> = (0..n)
            .map(|v| if usable(v) { f64::INFINITY } else { -1.0 })
            .collect();
        let Some(seed) = (0..n).find(|&v| usable(v)) else {
            return Self {
                sources,
                distances: Vec::new(),
            };
        };
        // The seed's farthest node in its component, as the first landmark.
        let from_seed = dijkstra(graph, directed_keep, seed);
        let mut next = (0..n)
            .filter(|&v| nearest[v] >= 0.0 && from_seed[v].is_finite())
            .max_by(|&a, &b| from_seed[a].total_cmp(&from_seed[b]).then(b.cmp(&a)))
            .unwrap_or(seed);
        while sources.len() < count {
            let d = dijkstra(graph, directed_keep, next);
            for v in 0..n {
                if nearest[v] >= 0.0 {
                    nearest[v] = nearest[v].min(d[v]);
                }
            }
            sources.push(next as u32);
            columns.push(d);
            // The farthest usable node from every landmark (the first of those tied).
            let best = (0..n)
                .filter(|&v| nearest[v] > 0.0)
                .max_by(|&a, &b| nearest[a].total_cmp(&nearest[b]).then(b.cmp(&a)));
            match best {
                Some(v) => next = v,
                None => break,
            }
        }
        let l = sources.len();
        let mut distances = vec![0.0; n * l];
        for (j, col) in columns.iter().enumerate() {
            for v in 0..n {
                distances[v * l + j] = col[v];
            }
        }
        Self { sources, distances }
    }

    /// The landmark nodes.
    pub fn sources(&self) -> &[u32] {
        &self.sources
    }

    /// The bound's data for paths to `goal`: (landmark, d(L, goal)) where finite.
    pub fn towards(&self, goal: usize) -> Vec<(usize, f64)> {
        let l = self.sources.len();
        (0..l)
            .map(|j| (j, self.distances[goal * l + j]))
            .filter(|(_, d)| d.is_finite())
            .collect()
    }

    /// max over `towards` of |d(L, goal) − d(L, v)|: a lower bound of d(v, goal) for `v` in
    /// the goal's component (0 without landmarks).
    #[inline]
    pub fn lower_bound(&self, towards: &[(usize, f64)], v: usize) -> f64 {
        let l = self.sources.len();
        let row = &self.distances[v * l..(v + 1) * l];
        towards
            .iter()
            .map(|&(j, dg)| (dg - row[j]).abs())
            .fold(0.0, f64::max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A path 0–1–2–3 of unit steps along x and a separate pair 4–5: landmarks cover both
    /// components, and the bound never exceeds the graph distance.
    #[test]
    fn landmarks_cover_each_component_and_bound_the_distance() {
        let p = |x: f64, y: f64| [x, y, 0.0, 0.0, 0.0, 0.0];
        let nodes = vec![
            p(0.0, 0.0),
            p(1.0, 0.0),
            p(2.0, 0.0),
            p(3.0, 0.0),
            p(10.0, 0.0),
            p(11.0, 0.0),
        ];
        let g = RadiusGraph::build(nodes, 1.01);
        let keep = vec![true; g.neighbors.len()];
        let lm = Landmarks::select(&g, &keep, |_| true, 3);
        assert_eq!(lm.sources().len(), 3);
        let in_first = lm.sources().iter().filter(|&&s| s < 4).count();
        assert!((1..3).contains(&in_first), "{:?}", lm.sources());
        // The first landmark is an end of the path (the seed 0's farthest node: 3).
        assert_eq!(lm.sources()[0], 3);
        for goal in 0..4 {
            let exact = dijkstra(&g, &keep, goal);
            let towards = lm.towards(goal);
            for v in 0..4 {
                let b = lm.lower_bound(&towards, v);
                assert!(b <= exact[v] + 1e-12, "{v} → {goal}: {b} > {}", exact[v]);
            }
        }
        // On a path graph a landmark at an end gives the exact distance.
        let towards = lm.towards(0);
        assert!((lm.lower_bound(&towards, 2) - 2.0).abs() < 1e-6);
    }
}
