//! Greedy subsampling: points are streamed in, and each is kept unless a kept point lies
//! within the radius ρ. Every streamed point then lies within ρ of the result, and kept points
//! are more than ρ apart.
//!
//! Look-ups go through a hash grid on (x, y, cos φ) with cells of size ρ (a 6-D ball of radius
//! ρ projects into the 27 neighbouring cells), keyed by the cell index packed into a u64 and
//! hashed multiplicatively; the kept points that answered the last queries are asked first,
//! since the points of a chart cover arrive in grid order.

use std::collections::HashMap;

/// A multiplicative hash for the subsampler's integer cell keys (std's SipHash is built to
/// resist adversarial keys, which these are not, and costs most of the greedy step).
#[derive(Default, Clone, Copy)]
pub struct CellHasher(u64);

impl std::hash::Hasher for CellHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.write_u64(u64::from(*b));
        }
    }
    fn write_u64(&mut self, v: u64) {
        self.0 = (self.0.rotate_left(5) ^ v).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
    fn write_i64(&mut self, v: i64) {
        self.write_u64(v as u64);
    }
    fn write_usize(&mut self, v: usize) {
        self.write_u64(v as u64);
    }
}

type CellMap = HashMap<u64, Vec<u32>, std::hash::BuildHasherDefault<CellHasher>>;

/// Packs a cell index (21 bits per coordinate, two's complement) into one hash key.
fn cell_key(c: [i64; 3]) -> u64 {
    let m = (1u64 << 21) - 1;
    ((c[0] as u64) & m) | (((c[1] as u64) & m) << 21) | (((c[2] as u64) & m) << 42)
}

/// Size of the subsampler's ring of recent answers.
const RECENT: usize = 16;

/// Streams points, keeping each unless a kept point lies within `radius`.
pub struct GreedySubsampler {
    radius: f64,
    cells: CellMap,
    kept: Vec<[f64; 6]>,
    /// The kept points that answered the last queries (a ring): points arrive in grid order,
    /// so one of them usually answers the next query too, without a look-up.
    recent: std::cell::Cell<[u32; RECENT]>,
    /// Next slot of `recent` to overwrite.
    recent_next: std::cell::Cell<usize>,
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
    /// An empty subsampler.
    pub fn new(radius: f64) -> Self {
        Self {
            radius,
            cells: CellMap::default(),
            kept: Vec::new(),
            recent: std::cell::Cell::new([u32::MAX; RECENT]),
            recent_next: std::cell::Cell::new(0),
        }
    }

    fn cell(&self, z: &[f64; 6]) -> [i64; 3] {
        [0, 1, 2].map(|i| (z[i] / self.radius).floor() as i64)
    }

    /// Whether a kept point lies within `r` ≤ the subsampling radius of `z`.
    pub fn has_within(&self, z: &[f64; 6], r: f64) -> bool {
        debug_assert!(r <= self.radius);
        let r2 = r * r;
        let near = |k: u32| {
            let p = &self.kept[k as usize];
            p.iter().zip(z).map(|(a, b)| (a - b) * (a - b)).sum::<f64>() <= r2
        };
        let recent = self.recent.get();
        if recent.iter().any(|&k| k != u32::MAX && near(k)) {
            return true;
        }
        let c = self.cell(z);
        for o in &OFFSETS {
            if let Some(v) = self
                .cells
                .get(&cell_key([c[0] + o[0], c[1] + o[1], c[2] + o[2]]))
                && let Some(&k) = v.iter().find(|&&k| near(k))
            {
                let mut ring = recent;
                let slot = self.recent_next.get();
                ring[slot] = k;
                self.recent.set(ring);
                self.recent_next.set((slot + 1) % RECENT);
                return true;
            }
        }
        false
    }

    /// Offers a point; returns whether it was kept.
    pub fn offer(&mut self, z: [f64; 6]) -> bool {
        if self.has_within(&z, self.radius) {
            return false;
        }
        let c = self.cell(&z);
        self.cells
            .entry(cell_key(c))
            .or_default()
            .push(self.kept.len() as u32);
        self.kept.push(z);
        true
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
