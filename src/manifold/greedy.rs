//! Greedy subsampling: points are streamed in, and each is kept unless a kept point lies
//! within the radius ρ. Every streamed point then lies within ρ of the result, and kept points
//! are more than ρ apart.
//!
//! Look-ups go through a dense grid on (x, y, cos φ) over a box the caller gives, with cells of
//! side at least ρ (a 6-D ball of radius ρ projects into the 27 neighbouring cells); each cell
//! holds the head of a linked list through the kept points in it. Points outside the box are
//! clamped into its border cells, which only makes those cells fuller: the distance test is
//! exact, so the box affects speed, never the result. (A hash map of cells, the first version,
//! gave the same samples ~25 % slower: 27 look-ups per kept point.) The kept points that
//! answered the last queries are asked first ([`Recent`], one ring per querying thread), since
//! the points of a chart cover arrive in grid order.
//!
//! Each cell's list runs from the newest kept point to the oldest, so
//! [`GreedySubsampler::has_within_since`] asks only the points kept since a given count at
//! the cost of one look-up per cell. That is what lets the chart cover speculate on several
//! threads against a snapshot and then replay in order ([`super::chart_cover`]): a point near
//! the snapshot is near the final set too, and a point not near it needs only the points kept
//! since.

/// No point (an empty cell, the end of a cell's list, an empty slot of the ring).
const NONE: u32 = u32::MAX;

/// Most cells of the grid (4 bytes each): a box that would need more gets larger cells.
const MAX_CELLS: f64 = (1u64 << 24) as f64;

/// Size of the subsampler's ring of recent answers.
const RECENT: usize = 16;

/// Streams points, keeping each unless a kept point lies within `radius`.
pub struct GreedySubsampler {
    radius: f64,
    /// The grid: lower corner of the box in (x, y, cos φ), 1 / cell side, cells per axis.
    lo: [f64; 3],
    inv_cell: f64,
    dims: [usize; 3],
    /// Per cell, the last kept point in it.
    head: Vec<u32>,
    /// Per kept point, the kept point before it in its cell.
    next: Vec<u32>,
    kept: Vec<[f64; 6]>,
    /// The ring of recent answers of [`GreedySubsampler::offer`].
    recent: Recent,
}

/// The kept points that answered a thread's last queries (a ring): points arrive in grid
/// order, so one of them usually answers the next query too, without a look-up. Only speed
/// depends on it, never an answer: a ring may be reused with another subsampler (its entries
/// are then just other points to try).
#[derive(Clone, Debug)]
pub struct Recent {
    ring: [u32; RECENT],
    /// Next slot to overwrite.
    next: usize,
}

impl Default for Recent {
    fn default() -> Self {
        Self {
            ring: [NONE; RECENT],
            next: 0,
        }
    }
}

impl Recent {
    fn remember(&mut self, k: u32) {
        self.ring[self.next] = k;
        self.next = (self.next + 1) % RECENT;
    }
}

/// The 27 cell offsets, the point's own cell first (most rejections are found there).
const OFFSETS: [[i64; 3]; 27] = {
    let mut out = [[0i64; 3]; 27];
    let mut k = 1;
    let mut a = -1;
    while a <= 1 {
        let mut b = -1;
        while b <= 1 {
            let mut c = -1;
            while c <= 1 {
                if !(a == 0 && b == 0 && c == 0) {
                    out[k] = [a, b, c];
                    k += 1;
                }
                c += 1;
            }
            b += 1;
        }
        a += 1;
    }
    out
};

impl GreedySubsampler {
    /// An empty subsampler for points whose (x, y, cos φ) lie mostly in the box `lo`..`hi`
    /// (others are still handled exactly, only more slowly).
    pub fn new(radius: f64, lo: [f64; 3], hi: [f64; 3]) -> Self {
        let extent: [f64; 3] = std::array::from_fn(|i| (hi[i] - lo[i]).max(radius));
        let volume: f64 = extent.iter().product();
        let cell = radius.max((volume / MAX_CELLS).cbrt());
        let dims: [usize; 3] = std::array::from_fn(|i| ((extent[i] / cell).ceil() as usize).max(1));
        Self {
            radius,
            lo,
            inv_cell: 1.0 / cell,
            dims,
            head: vec![NONE; dims.iter().product()],
            next: Vec::new(),
            kept: Vec::new(),
            recent: Recent::default(),
        }
    }

    /// The cell of `z`, clamped into the grid.
    fn cell(&self, z: &[f64; 6]) -> [usize; 3] {
        std::array::from_fn(|i| {
            let c = ((z[i] - self.lo[i]) * self.inv_cell).floor();
            c.clamp(0.0, (self.dims[i] - 1) as f64) as usize
        })
    }

    fn index(&self, c: [usize; 3]) -> usize {
        (c[0] * self.dims[1] + c[1]) * self.dims[2] + c[2]
    }

    /// Whether a kept point lies within `r` ≤ the subsampling radius of `z`; `recent` is the
    /// calling thread's ring of recent answers.
    pub fn has_within(&self, z: &[f64; 6], r: f64, recent: &mut Recent) -> bool {
        debug_assert!(r <= self.radius);
        let r2 = r * r;
        if recent
            .ring
            .iter()
            .any(|&k| (k as usize) < self.kept.len() && self.near(k, z, r2))
        {
            return true;
        }
        let mut found = None;
        self.each_cell_list(z, |mut k| {
            while k != NONE {
                if self.near(k, z, r2) {
                    found = Some(k);
                    return true;
                }
                k = self.next[k as usize];
            }
            false
        });
        if let Some(k) = found {
            recent.remember(k);
        }
        found.is_some()
    }

    /// Whether one of the points kept since the first `since` lies within `r` ≤ the
    /// subsampling radius of `z` (one look-up per neighbouring cell: the lists run newest
    /// first).
    pub fn has_within_since(&self, z: &[f64; 6], r: f64, since: usize) -> bool {
        debug_assert!(r <= self.radius);
        if since >= self.kept.len() {
            return false;
        }
        let r2 = r * r;
        let since = since as u32;
        self.each_cell_list(z, |mut k| {
            while k != NONE && k >= since {
                if self.near(k, z, r2) {
                    return true;
                }
                k = self.next[k as usize];
            }
            false
        })
    }

    fn near(&self, k: u32, z: &[f64; 6], r2: f64) -> bool {
        let p = &self.kept[k as usize];
        p.iter().zip(z).map(|(a, b)| (a - b) * (a - b)).sum::<f64>() <= r2
    }

    /// Calls `visit` with the head of each of the 27 cell lists around `z` (inside the grid)
    /// until it returns true; returns whether one did.
    fn each_cell_list(&self, z: &[f64; 6], mut visit: impl FnMut(u32) -> bool) -> bool {
        let c = self.cell(z);
        for o in &OFFSETS {
            let mut n = [0usize; 3];
            let mut inside = true;
            for i in 0..3 {
                let v = c[i] as i64 + o[i];
                inside &= v >= 0 && v < self.dims[i] as i64;
                n[i] = v.max(0) as usize;
            }
            if inside && visit(self.head[self.index(n)]) {
                return true;
            }
        }
        false
    }

    /// Offers a point; returns whether it was kept.
    pub fn offer(&mut self, z: [f64; 6]) -> bool {
        let mut recent = std::mem::take(&mut self.recent);
        let near = self.has_within(&z, self.radius, &mut recent);
        self.recent = recent;
        if near {
            return false;
        }
        self.keep(z);
        true
    }

    /// Offers a point known to have no kept point among the first `since` within the radius
    /// (the caller asked a snapshot of that many); returns whether it was kept. The result is
    /// that of [`GreedySubsampler::offer`] whenever the caller's knowledge is true.
    pub fn offer_since(&mut self, z: [f64; 6], since: usize) -> bool {
        if self.has_within_since(&z, self.radius, since) {
            return false;
        }
        self.keep(z);
        true
    }

    fn keep(&mut self, z: [f64; 6]) {
        let cell = self.index(self.cell(&z));
        let k = self.kept.len() as u32;
        self.next.push(self.head[cell]);
        self.head[cell] = k;
        self.kept.push(z);
    }

    /// The subsampling radius ρ.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// Number of kept points.
    pub fn len(&self) -> usize {
        self.kept.len()
    }

    /// Whether none is kept yet.
    pub fn is_empty(&self) -> bool {
        self.kept.is_empty()
    }

    /// The kept points.
    pub fn into_points(self) -> Vec<[f64; 6]> {
        self.kept
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The grid keeps exactly the points a brute-force greedy pass keeps, also for points
    /// outside the box (clamped into its border cells) and for a box too small for one cell
    /// per radius.
    #[test]
    fn keeps_what_a_brute_force_greedy_keeps() {
        let mut rng = crate::nag::Rng::new(3);
        let points: Vec<[f64; 6]> = (0..3000)
            .map(|_| {
                // spread in (x, y, cos φ), nearly flat in the rest: most points are rejected
                std::array::from_fn(|i| (if i < 3 { 3.0 } else { 0.1 }) * (rng.uniform() - 0.5))
            })
            .collect();
        let radius = 0.4;
        let mut brute: Vec<[f64; 6]> = Vec::new();
        for z in &points {
            let near = brute.iter().any(|p| {
                p.iter().zip(z).map(|(a, b)| (a - b) * (a - b)).sum::<f64>() <= radius * radius
            });
            if !near {
                brute.push(*z);
            }
        }
        assert!(brute.len() > 100 && brute.len() < 2000, "{}", brute.len());
        for (lo, hi) in [
            ([-1.0; 3], [1.0; 3]),
            ([0.0; 3], [0.1; 3]),
            ([-2.0; 3], [2.0; 3]),
        ] {
            let mut g = GreedySubsampler::new(radius, lo, hi);
            for z in &points {
                g.offer(*z);
            }
            assert_eq!(g.into_points(), brute, "box {lo:?}..{hi:?}");
        }
    }

    /// `has_within_since` sees exactly the points kept from `since` on, and `offer_since`
    /// keeps what `offer` keeps when the caller's claim about the older points is true.
    #[test]
    fn queries_since_a_count_see_only_the_newer_points() {
        let mut rng = crate::nag::Rng::new(5);
        let mut point = || -> [f64; 6] {
            std::array::from_fn(|i| (if i < 3 { 2.0 } else { 0.2 }) * (rng.uniform() - 0.5))
        };
        let radius = 0.3;
        let mut g = GreedySubsampler::new(radius, [-1.0; 3], [1.0; 3]);
        for _ in 0..400 {
            g.offer(point());
        }
        let kept = g.kept.clone();
        assert!(kept.len() > 50, "{}", kept.len());
        let brute = |z: &[f64; 6], r: f64, since: usize| {
            kept[since..]
                .iter()
                .any(|p| p.iter().zip(z).map(|(a, b)| (a - b) * (a - b)).sum::<f64>() <= r * r)
        };
        let mut recent = Recent::default();
        for _ in 0..2000 {
            let z = point();
            for since in [0, 7, kept.len() / 2, kept.len() - 1, kept.len()] {
                for r in [radius, 0.5 * radius] {
                    assert_eq!(g.has_within_since(&z, r, since), brute(&z, r, since));
                }
            }
            assert_eq!(g.has_within(&z, radius, &mut recent), brute(&z, radius, 0));
        }
        // Offer the same stream two ways: directly, and after a snapshot query.
        let stream: Vec<[f64; 6]> = (0..600).map(|_| point()).collect();
        let mut direct = GreedySubsampler::new(radius, [-1.0; 3], [1.0; 3]);
        let mut by_snapshot = GreedySubsampler::new(radius, [-1.0; 3], [1.0; 3]);
        for chunk in stream.chunks(37) {
            let since = by_snapshot.len();
            let near: Vec<bool> = chunk
                .iter()
                .map(|z| by_snapshot.has_within(z, radius, &mut recent))
                .collect();
            for (z, near) in chunk.iter().zip(near) {
                let kept = !near && by_snapshot.offer_since(*z, since);
                assert_eq!(kept, direct.offer(*z));
            }
        }
        assert_eq!(direct.into_points(), by_snapshot.into_points());
    }
}
