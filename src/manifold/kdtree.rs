//! A static KD-tree over points of ℝ⁶ (or any fixed dimension D): nearest neighbour and
//! radius queries. Built once, in O(n log n); queries return indices into the input slice.

/// A KD-tree over `points` (which it borrows by index, not by reference: it stores a copy of
/// the coordinates in tree order for cache-friendly queries).
#[derive(Clone, Debug)]
pub struct KdTree<const D: usize> {
    points: Vec<[f64; D]>,
    index: Vec<usize>,
    nodes: Vec<Node>,
}

#[derive(Clone, Copy, Debug)]
struct Node {
    /// Range [start, end) of `points` under this node.
    start: usize,
    end: usize,
    /// Split dimension and value (leaves: usize::MAX).
    dim: usize,
    split: f64,
    left: usize,
    right: usize,
}

const LEAF: usize = 16;

fn dist2<const D: usize>(a: &[f64; D], b: &[f64; D]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

impl<const D: usize> KdTree<D> {
    /// Builds the tree.
    pub fn new(points: &[[f64; D]]) -> Self {
        let mut order: Vec<usize> = (0..points.len()).collect();
        let mut nodes = Vec::new();
        if !points.is_empty() {
            build(points, &mut order, 0, points.len(), &mut nodes);
        }
        Self {
            points: order.iter().map(|&i| points[i]).collect(),
            index: order,
            nodes,
        }
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Whether the tree is empty.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// The nearest point to `q`: (index into the input, distance); `None` if empty.
    pub fn nearest(&self, q: &[f64; D]) -> Option<(usize, f64)> {
        if self.nodes.is_empty() {
            return None;
        }
        let mut best = (usize::MAX, f64::INFINITY);
        self.nearest_in(0, q, &mut best);
        Some((self.index[best.0], best.1.sqrt()))
    }

    fn nearest_in(&self, node: usize, q: &[f64; D], best: &mut (usize, f64)) {
        let n = self.nodes[node];
        if n.dim == usize::MAX {
            for k in n.start..n.end {
                let d = dist2(&self.points[k], q);
                if d < best.1 {
                    *best = (k, d);
                }
            }
            return;
        }
        let diff = q[n.dim] - n.split;
        let (near, far) = if diff < 0.0 {
            (n.left, n.right)
        } else {
            (n.right, n.left)
        };
        self.nearest_in(near, q, best);
        if diff * diff < best.1 {
            self.nearest_in(far, q, best);
        }
    }

    /// Whether some point lies within distance `r` of `q`.
    pub fn any_within(&self, q: &[f64; D], r: f64) -> bool {
        !self.nodes.is_empty() && self.any_in(0, q, r * r)
    }

    fn any_in(&self, node: usize, q: &[f64; D], r2: f64) -> bool {
        let n = self.nodes[node];
        if n.dim == usize::MAX {
            return (n.start..n.end).any(|k| dist2(&self.points[k], q) <= r2);
        }
        let diff = q[n.dim] - n.split;
        let (near, far) = if diff < 0.0 {
            (n.left, n.right)
        } else {
            (n.right, n.left)
        };
        self.any_in(near, q, r2) || (diff * diff <= r2 && self.any_in(far, q, r2))
    }

    /// All points within distance `r` of `q` (indices into the input, unsorted), appended to
    /// `out`.
    pub fn within(&self, q: &[f64; D], r: f64, out: &mut Vec<usize>) {
        if !self.nodes.is_empty() {
            self.within_in(0, q, r * r, out);
        }
    }

    fn within_in(&self, node: usize, q: &[f64; D], r2: f64, out: &mut Vec<usize>) {
        let n = self.nodes[node];
        if n.dim == usize::MAX {
            for k in n.start..n.end {
                if dist2(&self.points[k], q) <= r2 {
                    out.push(self.index[k]);
                }
            }
            return;
        }
        let diff = q[n.dim] - n.split;
        let (near, far) = if diff < 0.0 {
            (n.left, n.right)
        } else {
            (n.right, n.left)
        };
        self.within_in(near, q, r2, out);
        if diff * diff <= r2 {
            self.within_in(far, q, r2, out);
        }
    }
}

fn build<const D: usize>(
    points: &[[f64; D]],
    order: &mut [usize],
    start: usize,
    end: usize,
    nodes: &mut Vec<Node>,
) -> usize {
    let id = nodes.len();
    nodes.push(Node {
        start,
        end,
        dim: usize::MAX,
        split: 0.0,
        left: 0,
        right: 0,
    });
    if end - start <= LEAF {
        return id;
    }
    // Split on the dimension of largest spread, at the median.
    let mut dim = 0;
    let mut spread = -1.0;
    for (d, _) in [(); D].iter().enumerate() {
        let (lo, hi) = order[start..end]
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &i| {
                (lo.min(points[i][d]), hi.max(points[i][d]))
            });
        if hi - lo > spread {
            spread = hi - lo;
            dim = d;
        }
    }
    let mid = start + (end - start) / 2;
    order[start..end].select_nth_unstable_by(mid - start, |&a, &b| {
        points[a][dim].total_cmp(&points[b][dim])
    });
    let split = points[order[mid]][dim];
    let left = build(points, order, start, mid, nodes);
    let right = build(points, order, mid, end, nodes);
    nodes[id] = Node {
        start,
        end,
        dim,
        split,
        left,
        right,
    };
    id
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_brute_force() {
        let mut s = 1u64;
        let mut rnd = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let pts: Vec<[f64; 6]> = (0..2000).map(|_| std::array::from_fn(|_| rnd())).collect();
        let tree = KdTree::new(&pts);
        for _ in 0..100 {
            let q: [f64; 6] = std::array::from_fn(|_| rnd());
            let (i, d) = tree.nearest(&q).unwrap();
            let (bi, bd) = pts
                .iter()
                .enumerate()
                .map(|(k, p)| (k, dist2(p, &q).sqrt()))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .unwrap();
            assert_eq!(i, bi);
            assert!((d - bd).abs() < 1e-15);
            let mut w = Vec::new();
            tree.within(&q, 0.3, &mut w);
            let mut brute: Vec<usize> = (0..pts.len())
                .filter(|&k| dist2(&pts[k], &q) <= 0.09)
                .collect();
            w.sort_unstable();
            brute.sort_unstable();
            assert_eq!(w, brute);
            assert_eq!(tree.any_within(&q, 0.3), !brute.is_empty());
        }
    }
}
