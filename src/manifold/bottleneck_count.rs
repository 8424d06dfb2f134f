//! An independent count of the generic fibre of the bottleneck system of [`super::wfs`].
//!
//! The W search populates the fibre of the bottleneck system at generic parameters
//! (a, b, c, e) by monodromy, which can only find solutions it is connected to and, by itself,
//! never knows that it has found them all. This module counts that fibre by a *complete*
//! homotopy instead: the system at random real parameters is solved by the
//! multihomogeneous homotopy of its variable groups {z1}, {z2}, {λ}, {μ} (multidegrees
//! (2,0,0,0) for F(z1) − a, (0,2,0,0) for F(z2) − b, (1,1,1,0) and (1,1,0,1) for the two
//! normal conditions; Bézout number 345 600 for the five-bar), every path tracked to its end,
//! failed paths tracked again with another γ, and the distinct finite nonsingular end points
//! counted. The parameters are random real *symmetric* ones (a = b, c = −e) by default: the W
//! search's base point p0 and its real target lie in that family, so the generic count of the
//! family bounds the fibre over p0 (parameters in general position, an option, give the count
//! of the whole family, a weaker bound). Random real parameters are generic for the count
//! (real points are Zariski dense in the parameter space), and so is a random design among
//! designs. By the parameter-continuation theorem no member of the family, of any design, has
//! more isolated nonsingular solutions than its generic count, so the count bounds the fibre
//! monodromy works in: a search that has found that many solutions at p0 is complete. The count is
//! exact when no path failed (`failed == 0` after the re-tracks) and no two paths ended at
//! the same point (`duplicate_endpoints == 0`); otherwise it is reported as not certified.
//!
//! It takes ~40 minutes on two cores (2026-12-18, docs/manifold.md), so it is a command
//! (`fivebar bottleneck-count`), not part of a build.

use serde::Serialize;

use crate::nag::multihom::{bezout_number, multidegrees, multihomogeneous_homotopy};
use crate::nag::point_set::PointSet;
use crate::nag::solve::track_paths;
use crate::nag::{C64, Parallelism, PathStatus, Rng, SolveOptions, StraightLineHomotopy};
use crate::poly::Poly;

/// Settings of the count.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FibreCountOptions {
    /// Seed of the parameters, the start system and γ.
    pub seed: u64,
    /// Times a failed path is tracked again, each with a new γ.
    pub retracks: usize,
    /// Symmetric parameters (a = b, c = −e), the family of the W search's base point and
    /// target (the default), or parameters in general position.
    pub symmetric: bool,
    /// Track only the first this many start paths (a timing probe, or a quick run of the
    /// command): the count is then partial and never certified. `None`: every path.
    pub max_paths: Option<usize>,
    /// Threads ([`Parallelism::install`]).
    #[serde(skip)]
    pub parallelism: Parallelism,
}

impl Default for FibreCountOptions {
    fn default() -> Self {
        Self {
            seed: 1,
            retracks: 3,
            symmetric: true,
            max_paths: None,
            parallelism: Parallelism::Rayon,
        }
    }
}

/// The outcome of [`count_generic_fibre`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FibreCount {
    /// The multihomogeneous Bézout number: paths tracked.
    pub bezout: u128,
    /// Paths tracked: `bezout`, or fewer with [`FibreCountOptions::max_paths`].
    pub tracked: usize,
    /// Distinct finite nonsingular end points: the generic fibre's size when certified.
    pub nonsingular: usize,
    /// Paths that ended at a nonsingular point another path ended at too (path jumping).
    pub duplicate_endpoints: usize,
    /// Paths that ended at finite singular points (none are expected at generic parameters).
    pub singular: usize,
    /// Paths that went to infinity.
    pub at_infinity: usize,
    /// Paths that failed on the first track.
    pub failed_first: usize,
    /// Paths still failed after the re-tracks.
    pub failed: usize,
    /// Whether `nonsingular` is the exact generic count: every path tracked, none failed, no
    /// duplicate.
    pub certified: bool,
    /// Wall time, seconds.
    pub seconds: f64,
}

/// Why the count stopped without a result.
#[derive(Debug, thiserror::Error, PartialEq, Eq)]
pub enum FibreCountError {
    /// The progress callback asked to stop.
    #[error("the bottleneck fibre count was cancelled after {done} of {total} paths")]
    Cancelled {
        /// Paths tracked.
        done: usize,
        /// Paths in all.
        total: usize,
    },
}

/// The bottleneck system of {f = 0} (each polynomial scaled as in the W search) at random
/// real parameters (a, b, c, e) drawn from `rng` (symmetric ones, a = b and c = −e, if
/// `symmetric`), as polynomials in its variables z1, z2, λ, μ, with the variable groups
/// {z1}, {z2}, {λ}, {μ}.
pub fn bottleneck_system_at_random_parameters(
    f_in: &[Poly],
    symmetric: bool,
    rng: &mut Rng,
) -> (Vec<Poly>, Vec<Vec<usize>>) {
    let f: Vec<Poly> = f_in.iter().map(Poly::normalized).collect();
    let (n, k) = (f[0].n_vars(), f.len());
    let (polys, nv, np) = super::bottleneck_equations::bottleneck_polys(&f);
    let mut parameters: Vec<f64> = (0..np).map(|_| rng.normal()).collect();
    if symmetric {
        // a (k), b (k), c (n), e (n): b = a, e = −c.
        for j in 0..k {
            parameters[k + j] = parameters[j];
        }
        for i in 0..n {
            parameters[2 * k + n + i] = -parameters[2 * k + i];
        }
    }
    let polys = polys
        .iter()
        .map(|p| p.specialize_tail(&parameters))
        .collect();
    let groups = vec![
        (0..n).collect(),
        (n..2 * n).collect(),
        (2 * n..2 * n + k).collect(),
        (2 * n + k..nv).collect(),
    ];
    (polys, groups)
}

/// Where a path ended, and its solution if finite.
type End = Option<(PathStatus, Option<Vec<C64>>)>;

/// Paths tracked between two calls of the progress callback.
const CHUNK: usize = 4096;

/// Counts the generic fibre of the bottleneck system of {f = 0} (module docs). `progress`
/// gets (paths done, paths in all) after every chunk and returns `false` to cancel.
pub fn count_generic_fibre(
    f: &[Poly],
    options: &FibreCountOptions,
    progress: &mut (dyn FnMut(usize, usize) -> bool + Send),
) -> Result<FibreCount, FibreCountError> {
    options
        .parallelism
        .install(|| count_on_pool(f, options, progress))
}

fn count_on_pool(
    f: &[Poly],
    options: &FibreCountOptions,
    progress: &mut (dyn FnMut(usize, usize) -> bool + Send),
) -> Result<FibreCount, FibreCountError> {
    let clock = std::time::Instant::now();
    let mut rng = Rng::new(options.seed);
    let (polys, groups) = bottleneck_system_at_random_parameters(f, options.symmetric, &mut rng);
    let sizes: Vec<usize> = groups.iter().map(Vec::len).collect();
    let bezout = bezout_number(&multidegrees(&polys, &groups), &sizes);
    let (homotopy, mut starts, coords) = multihomogeneous_homotopy(&polys, &groups, &mut rng);
    if let Some(m) = options.max_paths {
        starts.truncate(m);
    }
    // The paths need a short endgame only: the points counted are nonsingular (winding 1),
    // and a path to infinity is classified by its homogenising coordinates. On a sample of
    // 864 paths the default endgame (winding ≤ 16, 10 radii) gave the same classes 20 %
    // slower.
    let mut solve = SolveOptions::default();
    solve.cauchy.max_winding = 4;
    solve.cauchy.max_rounds = 6;
    let total = starts.len();
    let mut statuses: Vec<End> = vec![None; total];
    for (c, chunk) in starts.chunks(CHUNK).enumerate() {
        let r = track_paths(&homotopy, chunk, &coords, &solve, Parallelism::Rayon);
        for p in r.paths {
            statuses[c * CHUNK + p.index] = Some((p.status, p.solution));
        }
        let done = c * CHUNK + chunk.len();
        if !progress(done, total) {
            return Err(FibreCountError::Cancelled { done, total });
        }
    }
    let failed = |s: &[End]| -> Vec<usize> {
        (0..s.len())
            .filter(|&i| matches!(s[i], Some((PathStatus::Failed(_), _))))
            .collect()
    };
    let failed_first = failed(&statuses).len();
    // Failed paths again, each time with a new γ (the start system and its solutions do not
    // depend on γ).
    for _ in 0..options.retracks {
        let again = failed(&statuses);
        if again.is_empty() {
            break;
        }
        let h = StraightLineHomotopy {
            gamma: rng.unit_complex(),
            ..homotopy.clone()
        };
        let chunk: Vec<Vec<C64>> = again.iter().map(|&i| starts[i].clone()).collect();
        let r = track_paths(&h, &chunk, &coords, &solve, Parallelism::Rayon);
        for (&i, p) in again.iter().zip(r.paths) {
            statuses[i] = Some((p.status, p.solution));
        }
    }
    let mut found = PointSet::new();
    let (mut duplicate_endpoints, mut singular, mut at_infinity, mut failed_n) = (0, 0, 0, 0);
    for s in statuses.into_iter().flatten() {
        match s {
            (PathStatus::Nonsingular, Some(x)) => {
                if !found.insert(x, solve.same_point_tol) {
                    duplicate_endpoints += 1;
                }
            }
            (PathStatus::Singular { .. }, _) => singular += 1,
            (PathStatus::AtInfinity, _) => at_infinity += 1,
            _ => failed_n += 1,
        }
    }
    Ok(FibreCount {
        bezout,
        tracked: total,
        nonsingular: found.len(),
        duplicate_endpoints,
        singular,
        at_infinity,
        failed_first,
        failed: failed_n,
        certified: total as u128 == bezout && failed_n == 0 && duplicate_endpoints == 0,
        seconds: clock.elapsed().as_secs_f64(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The two-ellipse curve of the W tests (`wfs::tests::two_ellipses`): its bottleneck
    /// fibre has 140 points, found before by total-degree homotopies (1024 paths) at random
    /// real shifts, symmetric and not (docs/manifold.md); the multihomogeneous count (288
    /// paths) must agree, certified.
    #[test]
    fn the_count_of_the_two_ellipse_fibre_agrees_with_total_degree() {
        let (f, _) = crate::manifold::wfs::tests::two_ellipses();
        for symmetric in [true, false] {
            let options = FibreCountOptions {
                symmetric,
                ..FibreCountOptions::default()
            };
            let count = count_generic_fibre(&f, &options, &mut |_, _| true).unwrap();
            assert_eq!(count.bezout, 288, "{count:?}");
            assert!(count.certified, "{count:?}");
            assert_eq!(count.nonsingular, 140, "symmetric {symmetric}: {count:?}");
            assert_eq!(count.nonsingular + count.at_infinity + count.singular, 288);
            assert_eq!(count.tracked, 288);
        }
    }

    /// A run over the first paths only says so and is never certified; every path it
    /// tracked has one class.
    #[test]
    fn a_partial_count_is_not_certified() {
        let (f, _) = crate::manifold::wfs::tests::two_ellipses();
        let options = FibreCountOptions {
            max_paths: Some(40),
            ..FibreCountOptions::default()
        };
        let count = count_generic_fibre(&f, &options, &mut |_, _| true).unwrap();
        assert_eq!((count.bezout, count.tracked), (288, 40), "{count:?}");
        assert!(!count.certified, "{count:?}");
        let classes = count.nonsingular
            + count.duplicate_endpoints
            + count.at_infinity
            + count.singular
            + count.failed;
        assert_eq!(classes, 40, "{count:?}");
    }

    /// A cancelled count says how far it got.
    #[test]
    fn a_cancelled_count_is_an_error() {
        let f = vec![&(&Poly::var(2, 0) * &Poly::var(2, 0)) - &Poly::var(2, 1)];
        let err =
            count_generic_fibre(&f, &FibreCountOptions::default(), &mut |_, _| false).unwrap_err();
        assert!(
            matches!(err, FibreCountError::Cancelled { done, total } if done == total && total > 0),
            "{err:?}"
        );
    }
}
