//! Connected components by union–find (petgraph's, the one union–find of the crate) and the
//! one rule by which every labelling of the crate numbers its sets: by decreasing weight,
//! then decreasing count, ties by smallest member — independent of how the union–find picks
//! its roots. The roadmap's modes use it here; the exact topology's grids
//! ([`crate::roadmap::topology`]) use [`label_sets`] with cell areas as weights.

use petgraph::unionfind::UnionFind;
use serde::Serialize;

use super::RadiusGraph;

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
    let sets = label_sets(&mut uf, n, |i| {
        (!drop_isolated || degree[i] > 0).then_some(1.0)
    });
    Components {
        labels: sets.labels,
        sizes: sets.counts,
    }
}

/// The sets of a union–find over `n` members, numbered by the crate's rule.
#[derive(Clone, Debug, PartialEq)]
pub struct LabelledSets {
    /// Label of each member (`None` for those left out).
    pub labels: Vec<Option<u32>>,
    /// Members per set, in label order.
    pub counts: Vec<usize>,
    /// Summed weight per set, in label order.
    pub weights: Vec<f64>,
}

/// Labels the sets of `uf` among the members for which `weight(i)` is `Some`: label 0 is
/// the heaviest set, ties by more members, then by smallest member.
pub fn label_sets(
    uf: &mut UnionFind<u32>,
    n: usize,
    weight: impl Fn(usize) -> Option<f64>,
) -> LabelledSets {
    let mut by_root: std::collections::HashMap<u32, (usize, f64, u32)> =
        std::collections::HashMap::new();
    let mut root_of = vec![u32::MAX; n];
    for (i, root) in root_of.iter_mut().enumerate() {
        if let Some(w) = weight(i) {
            *root = uf.find_mut(i as u32);
            let e = by_root.entry(*root).or_insert((0, 0.0, i as u32));
            e.0 += 1;
            e.1 += w;
        }
    }
    let mut roots: Vec<(u32, usize, f64, u32)> = by_root
        .into_iter()
        .map(|(r, (c, w, m))| (r, c, w, m))
        .collect();
    roots.sort_by(|a, b| b.2.total_cmp(&a.2).then(b.1.cmp(&a.1)).then(a.3.cmp(&b.3)));
    let label_of: std::collections::HashMap<u32, u32> = roots
        .iter()
        .enumerate()
        .map(|(k, r)| (r.0, k as u32))
        .collect();
    LabelledSets {
        labels: root_of
            .iter()
            .map(|r| (*r != u32::MAX).then(|| label_of[r]))
            .collect(),
        counts: roots.iter().map(|r| r.1).collect(),
        weights: roots.iter().map(|r| r.2).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sets_are_numbered_by_weight_then_count_then_smallest_member() {
        // Members 0..6: {0, 5} weight 2, {1, 2} weight 2 (smallest member 1 > 0, so second),
        // {3} weight 3 (heaviest), {4} left out.
        let mut uf = UnionFind::<u32>::new(6);
        uf.union(5, 0);
        uf.union(2, 1);
        let w = [1.0, 1.0, 1.0, 3.0, 1.0, 1.0];
        let s = label_sets(&mut uf, 6, |i| (i != 4).then_some(w[i]));
        assert_eq!(
            s.labels,
            vec![Some(1), Some(2), Some(2), Some(0), None, Some(1)]
        );
        assert_eq!(s.counts, vec![1, 2, 2]);
        assert_eq!(s.weights, vec![3.0, 2.0, 2.0]);
    }
}
