//! Sampling plans over the unit cube [0, 1]^d of a study's varying dimensions: a full grid,
//! seeded uniform draws, a seeded Latin hypercube and a Sobol sequence. Each plan gives the
//! point of any index without generating the others' (a Slurm task computes only its chunk),
//! and the same file gives the same points on every machine.
//!
//! Sobol: the direction numbers of Joe and Kuo (`new-joe-kuo-6.21201`, dimensions 1–10, which
//! covers the ten design dimensions), points x_i = ⊕_{bit j of i} v_j / 2³² without the Gray
//! code reordering, so that point i is computed alone; the first 2^m points of any dimension are
//! then one per interval of length 2^−m (a test checks this for every dimension, and the
//! (0, m, 2)-net property of the first two dimensions).

use serde::{Deserialize, Serialize};

use super::StudyError;
use crate::nag::rng::Rng;

/// How the designs are placed in the ranges.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "plan", rename_all = "snake_case", deny_unknown_fields)]
pub enum SamplingPlan {
    /// `points` values per dimension, evenly spaced from lo to hi (both included; the midpoint
    /// for `points = 1`): points^d designs, the last dimension varying fastest.
    Grid {
        /// Values per dimension.
        points: usize,
    },
    /// `designs` independent uniform draws.
    Uniform {
        /// Number of designs.
        designs: usize,
        /// Seed.
        seed: u64,
    },
    /// A Latin hypercube of `designs` points: each dimension's range cut into `designs` equal
    /// strata, each stratum used once, the point uniform within it.
    Latin {
        /// Number of designs.
        designs: usize,
        /// Seed.
        seed: u64,
    },
    /// The first `designs` points of the Sobol sequence (a power of two keeps its balance).
    Sobol {
        /// Number of designs.
        designs: usize,
    },
}

/// (s, a, m_1..m_s) of Joe–Kuo's dimensions 2..=10 (dimension 1 is the van der Corput
/// sequence).
const JOE_KUO: [(u32, u32, &[u32]); 9] = [
    (1, 0, &[1]),
    (2, 1, &[1, 3]),
    (3, 1, &[1, 3, 1]),
    (3, 2, &[1, 1, 1]),
    (4, 1, &[1, 1, 3, 3]),
    (4, 4, &[1, 3, 5, 13]),
    (5, 2, &[1, 1, 5, 5, 17]),
    (5, 4, &[1, 1, 5, 5, 5]),
    (5, 7, &[1, 1, 7, 11, 19]),
];

/// Bits of the Sobol points.
const SOBOL_BITS: usize = 32;

/// The 32 direction numbers v_1..v_32 (scaled by 2³²) of Sobol dimension `dim` (0-based).
fn direction_numbers(dim: usize) -> [u32; SOBOL_BITS] {
    let mut v = [0u32; SOBOL_BITS];
    if dim == 0 {
        for (k, vk) in v.iter_mut().enumerate() {
            *vk = 1 << (31 - k);
        }
        return v;
    }
    let (s, a, m) = JOE_KUO[dim - 1];
    let s = s as usize;
    for k in 0..s.min(SOBOL_BITS) {
        v[k] = m[k] << (31 - k);
    }
    for k in s..SOBOL_BITS {
        let mut x = v[k - s] ^ (v[k - s] >> s);
        for j in 1..s {
            if (a >> (s - 1 - j)) & 1 == 1 {
                x ^= v[k - j];
            }
        }
        v[k] = x;
    }
    v
}

/// Coordinate `dim` of Sobol point `index`, in [0, 1).
fn sobol(index: usize, dim: usize) -> f64 {
    let v = direction_numbers(dim);
    let mut x = 0u32;
    for (k, vk) in v.iter().enumerate() {
        if (index >> k) & 1 == 1 {
            x ^= vk;
        }
    }
    f64::from(x) / 2f64.powi(SOBOL_BITS as i32)
}

impl SamplingPlan {
    /// Rejects plans with no design, or more dimensions than the plan supports.
    pub fn validate(&self, dims: usize) -> Result<(), StudyError> {
        let bad = |m: String| Err(StudyError::Invalid(m));
        match self {
            Self::Grid { points } if *points == 0 => bad("[sampling] grid needs points ≥ 1".into()),
            Self::Grid { points } => {
                let total = (*points as f64).powi(dims as i32);
                if total > 1e9 {
                    return bad(format!(
                        "[sampling] a grid of {points} points in {dims} dimensions is \
                         {total:.3e} designs"
                    ));
                }
                Ok(())
            }
            Self::Uniform { designs, .. }
            | Self::Latin { designs, .. }
            | Self::Sobol { designs }
                if *designs == 0 =>
            {
                bad("[sampling] designs must be ≥ 1".into())
            }
            Self::Sobol { designs } if *designs > 1 << SOBOL_BITS => bad(format!(
                "[sampling] sobol supports at most 2^32 designs, not {designs}"
            )),
            _ if dims > 10 => bad(format!("{dims} dimensions: a design has ten")),
            _ => Ok(()),
        }
    }

    /// Number of designs in `dims` dimensions.
    pub fn count(&self, dims: usize) -> usize {
        match self {
            Self::Grid { points } => points.pow(dims as u32),
            Self::Uniform { designs, .. }
            | Self::Latin { designs, .. }
            | Self::Sobol { designs } => *designs,
        }
    }

    /// Point `index` in [0, 1]^dims.
    pub fn point(&self, index: usize, dims: usize) -> Vec<f64> {
        match self {
            Self::Grid { points } => {
                let mut rest = index;
                let mut u = vec![0.0; dims];
                for k in (0..dims).rev() {
                    let i = rest % points;
                    rest /= points;
                    u[k] = if *points == 1 {
                        0.5
                    } else {
                        i as f64 / (*points - 1) as f64
                    };
                }
                u
            }
            Self::Uniform { seed, .. } => {
                let mut rng = Rng::new(seed ^ (index as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
                (0..dims).map(|_| rng.uniform()).collect()
            }
            Self::Latin { designs, seed } => (0..dims)
                .map(|k| {
                    let stratum = latin_permutation(*designs, *seed, k)[index];
                    let mut rng = Rng::new(
                        seed.wrapping_add(0x5851_F42D_4C95_7F2D)
                            ^ ((index * 16 + k) as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15),
                    );
                    (stratum as f64 + rng.uniform()) / *designs as f64
                })
                .collect(),
            Self::Sobol { .. } => (0..dims).map(|k| sobol(index, k)).collect(),
        }
    }
}

/// The stratum of each design in dimension `dim`: a seeded Fisher–Yates shuffle of 0..n.
fn latin_permutation(n: usize, seed: u64, dim: usize) -> Vec<usize> {
    let mut rng = Rng::new(seed ^ (dim as u64 + 1).wrapping_mul(0xD1B5_4A32_D192_ED03));
    let mut perm: Vec<usize> = (0..n).collect();
    for i in (1..n).rev() {
        let j = (rng.next_u64() % (i as u64 + 1)) as usize;
        perm.swap(i, j);
    }
    perm
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The first 2^m points of every Sobol dimension put one point in each interval of
    /// length 2^−m, and dimensions 1 and 2 put one in each of the 2^m boxes 2^−a × 2^−(m−a),
    /// a ≤ m (a (0, m, 2)-net).
    #[test]
    fn sobol_points_are_nets() {
        for m in 1..=10 {
            let n = 1usize << m;
            for dim in 0..10 {
                let mut seen = vec![false; n];
                for i in 0..n {
                    let x = sobol(i, dim);
                    assert!((0.0..1.0).contains(&x));
                    let cell = (x * n as f64) as usize;
                    assert!(
                        !seen[cell],
                        "dimension {dim}, m = {m}: two points in cell {cell}"
                    );
                    seen[cell] = true;
                }
            }
            // Dimensions 1 and 2 form a (0, m, 2)-net.
            for a in 0..=m {
                let (nx, ny) = (1usize << a, 1usize << (m - a));
                let mut seen = vec![false; n];
                for i in 0..n {
                    let (x, y) = (sobol(i, 0), sobol(i, 1));
                    let cell = (x * nx as f64) as usize * ny + (y * ny as f64) as usize;
                    assert!(!seen[cell], "m = {m}, box {nx}×{ny}: two points in {cell}");
                    seen[cell] = true;
                }
            }
        }
    }

    #[test]
    fn sobol_starts_as_published() {
        // The second dimension (s = 1, a = 0, m1 = 1): v1 = 1/2, v2 = v1 ⊕ v1/2 = 3/4, so in
        // index order without the Gray code x = 0, v1, v2, v1 ⊕ v2 = 0, 1/2, 3/4, 1/4.
        let xs: Vec<f64> = (0..4).map(|i| sobol(i, 1)).collect();
        assert_eq!(xs, vec![0.0, 0.5, 0.75, 0.25]);
    }

    #[test]
    fn latin_hypercube_uses_each_stratum_once() {
        let plan = SamplingPlan::Latin {
            designs: 37,
            seed: 5,
        };
        for dim in 0..4 {
            let mut seen = [false; 37];
            for i in 0..37 {
                let u = plan.point(i, 4)[dim];
                let s = (u * 37.0) as usize;
                assert!(!seen[s], "stratum {s} twice in dimension {dim}");
                seen[s] = true;
            }
        }
    }

    #[test]
    fn grid_covers_both_ends_and_counts() {
        let plan = SamplingPlan::Grid { points: 3 };
        assert_eq!(plan.count(2), 9);
        assert_eq!(plan.point(0, 2), vec![0.0, 0.0]);
        assert_eq!(plan.point(1, 2), vec![0.0, 0.5]);
        assert_eq!(plan.point(8, 2), vec![1.0, 1.0]);
        assert_eq!(SamplingPlan::Grid { points: 1 }.point(0, 3), vec![0.5; 3]);
    }

    #[test]
    fn uniform_points_are_reproducible_and_in_the_cube() {
        let plan = SamplingPlan::Uniform {
            designs: 10,
            seed: 3,
        };
        for i in 0..10 {
            let u = plan.point(i, 3);
            assert_eq!(u, plan.point(i, 3));
            assert!(u.iter().all(|v| (0.0..1.0).contains(v)));
        }
        assert_ne!(plan.point(0, 3), plan.point(1, 3));
    }
}
