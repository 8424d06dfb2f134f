//! The open set of A* and Dijkstra's search on the radius graph: a 4-ary min-heap with each
//! node's position, so a node whose cost improves is lowered in place.

/// The open set: a 4-ary min-heap of (f, node) with each node's position, so an improved node
/// moves up in place (decrease-key) instead of being pushed again. Ordered by f, then by node
/// index: the order in which a heap of entries pushed anew on every improvement (the stale
/// ones skipped) pops its live entries, so the search expands the same nodes in the same
/// order. On a Case 2 roadmap at ε = 0.024 that heap held ~3 stale entries per live one.
pub(super) struct OpenSet {
    heap: Vec<(f64, u32)>,
    /// Position of each node in `heap` (`u32::MAX`: not in it).
    pos: Vec<u32>,
}

impl OpenSet {
    pub(super) fn new(n: usize) -> Self {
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
    pub(super) fn push_or_lower(&mut self, node: u32, f: f64) {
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
    pub(super) fn pop(&mut self) -> Option<u32> {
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

#[cfg(test)]
mod tests {
    use super::*;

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
}
