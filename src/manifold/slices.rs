//! The general ε-sampler: a grid of coordinate slices in randomly rotated coordinates
//! (Di Rocco–Eklund–Gäfvert), solved by parameter homotopies — no closed-form kinematics.
//!
//! C is a surface (d = 2) in R⁶. In coordinates y = Q z (Q a random rotation; the raw (cos, sin)
//! coordinate slices are not transversal to C) every pair (i, j) of the six coordinates and
//! every grid value (a, b) ∈ (δℤ + δ/2)² within the bounding box gives a slice
//! {y_i = a, y_j = b}; C ∩ slice is the square system F(z) = 0, Q_i·z = a, Q_j·z = b. For each pair
//! the system is solved once at a generic complex parameter (total degree at a real random
//! parameter, then a parameter homotopy to a complex one), and then tracked to every grid
//! parameter; the real solutions are the fine points. Every failed path is counted.
//!
//! Guarantee (first order in δ / reach): at x ∈ C with an orthonormal tangent basis B (6 × 2),
//! Cauchy–Binet gives Σ_I det(B_I)² = 1 over the 15 coordinate pairs, so some pair has
//! |det B_I| ≥ 1/√15 and C is locally a graph over (y_i, y_j) with ‖B_I⁻¹‖ ≤ √15. The grid value
//! nearest to (y_i(x), y_j(x)) is within δ√2/2, so a slice point lies within
//! c δ = (√2/2)·√15 δ ≈ 2.74 δ of x (plus O(δ²/reach)). With δ = ε/(2c) the fine points are an
//! ε/2-sample; greedy subsampling at radius ε/2 keeps an ε-sample. The measured coverage against
//! the independent check set is what the tests assert.

use rayon::prelude::*;
use serde::Serialize;

use super::greedy::GreedySubsampler;
use super::sample::SampleError;
use crate::model::Design;
use crate::nag::rng::Rng;
use crate::nag::solve::{PathStatus, solve_total_degree, track_parameter_paths};
use crate::nag::system::PolySystem;
use crate::nag::{C64, Coordinates, Parallelism, SolveOptions};
use crate::poly::Poly;

/// c in the module docs: the first-order coverage of the slice points per unit δ.
pub const SLICE_COVERAGE_FACTOR: f64 = 2.738_612_787_525_83; // √2/2 · √15

/// What the slice sampler did.
#[derive(Clone, Debug, Serialize)]
pub struct SliceSample {
    /// The ε-sample, base frame.
    #[serde(skip)]
    pub points: Vec<[f64; 6]>,
    /// Number of points.
    pub n_points: usize,
    /// ε.
    pub epsilon: f64,
    /// Grid spacing δ.
    pub delta: f64,
    /// Slices solved.
    pub slices: usize,
    /// Complex solutions of a generic slice (the degree of C), per coordinate pair.
    pub degree_per_pair: Vec<usize>,
    /// Paths tracked.
    pub paths: usize,
    /// Paths that failed every route (counted, never dropped silently).
    pub failed_paths: usize,
    /// Real solutions found (fine points before subsampling).
    pub fine_points: usize,
}

/// Limit on the number of slices (each tracks deg C paths).
pub const MAX_SLICES: usize = 400_000;

fn random_rotation(rng: &mut Rng) -> [[f64; 6]; 6] {
    let m = nalgebra::Matrix6::from_fn(|_, _| rng.normal());
    let q = m.qr().q();
    std::array::from_fn(|i| std::array::from_fn(|j| q[(i, j)]))
}

/// An ε-sample of C by coordinate slices. `progress(done, total)` after each pair; every
/// homotopy runs on `par`'s pool.
pub fn slice_sample(
    design: &Design,
    epsilon: f64,
    seed: u64,
    par: Parallelism,
    progress: &mut (dyn FnMut(usize, usize) + Send),
) -> Result<SliceSample, SampleError> {
    par.install(|| slice_pairs(design, epsilon, seed, progress))
}

/// The work of [`slice_sample`], on the pool it installed.
fn slice_pairs(
    design: &Design,
    epsilon: f64,
    seed: u64,
    progress: &mut (dyn FnMut(usize, usize) + Send),
) -> Result<SliceSample, SampleError> {
    if !(epsilon.is_finite() && epsilon > 0.0) {
        return Err(SampleError::BadEpsilon(epsilon));
    }
    let delta = epsilon / (2.0 * SLICE_COVERAGE_FACTOR);
    let p = design.params();
    // Canonical frame: |P| ≤ l1 + ρ, and the four (cos, sin) coordinates have norm √2, so every
    // rotated coordinate is bounded by |z| ≤ √((l1 + ρ)² + 2).
    let bound = ((p.l1 + design.coupler_radius()).powi(2) + 2.0).sqrt();
    let n_grid = (2.0 * bound / delta).ceil() as usize;
    let n_slices = 15 * n_grid * n_grid;
    if n_slices > MAX_SLICES {
        return Err(SampleError::TooFine {
            epsilon,
            estimate: n_slices as f64,
            limit: MAX_SLICES as f64,
        });
    }
    let grid: Vec<f64> = (0..n_grid)
        .map(|k| -bound + delta * (k as f64 + 0.5))
        .collect();
    let system = design.system();
    let mut rng = Rng::new(seed);
    let q = random_rotation(&mut rng);
    let options = SolveOptions::default();
    let scale = design.length_scale();
    let frame = *design.frame();
    let mut fine = Vec::new();
    let (mut paths, mut failed, mut slices) = (0usize, 0usize, 0usize);
    let mut degree_per_pair = Vec::new();
    let pairs: Vec<(usize, usize)> = (0..6)
        .flat_map(|i| (i + 1..6).map(move |j| (i, j)))
        .collect();
    for (done, &(i, j)) in pairs.iter().enumerate() {
        // The parametrised system in z ++ (a, b).
        let mut sys = PolySystem::new(6, 2);
        let embed: Vec<usize> = (0..6).collect();
        for f in &system.f {
            sys.push_poly(&f.embed(8, &embed));
        }
        for (row, param) in [(i, 6usize), (j, 7)] {
            let mut terms: Vec<(C64, Vec<u32>)> = (0..6)
                .map(|k| {
                    let mut e = vec![0; 8];
                    e[k] = 1;
                    (C64::new(q[row][k], 0.0), e)
                })
                .collect();
            let mut e = vec![0; 8];
            e[param] = 1;
            terms.push((C64::new(-1.0, 0.0), e));
            sys.push_terms(&terms);
        }
        // Generic real parameter: total degree on the specialised real system.
        let p_real = [rng.normal(), rng.normal()];
        let mut polys: Vec<Poly> = system.f.to_vec();
        for (row, val) in [(i, p_real[0]), (j, p_real[1])] {
            let mut l = Poly::zero(6);
            for k in 0..6 {
                let mut e = vec![0; 6];
                e[k] = 1;
                l.add_term(e, q[row][k]);
            }
            l.add_term(vec![0; 6], -val);
            polys.push(l);
        }
        let start = solve_total_degree(
            &polys,
            seed ^ (done as u64 + 1),
            &options,
            Parallelism::Rayon,
        );
        let starts_real = start.nonsingular_solutions();
        // Then to a generic complex parameter.
        let p_star = [rng.complex_normal(), rng.complex_normal()];
        let pr = [C64::new(p_real[0], 0.0), C64::new(p_real[1], 0.0)];
        let to_star = track_parameter_paths(
            &sys,
            &Coordinates::Affine,
            &pr,
            &p_star,
            &starts_real,
            &options,
            Parallelism::Rayon,
        );
        let starts = to_star.nonsingular_solutions();
        degree_per_pair.push(starts.len());
        let targets: Vec<[f64; 2]> = grid
            .iter()
            .flat_map(|&a| grid.iter().map(move |&b| [a, b]))
            .collect();
        let results: Vec<(Vec<[f64; 6]>, usize, usize)> = targets
            .par_iter()
            .map(|t| {
                let target = [C64::new(t[0], 0.0), C64::new(t[1], 0.0)];
                let r = track_parameter_paths(
                    &sys,
                    &Coordinates::Affine,
                    &p_star,
                    &target,
                    &starts,
                    &options,
                    Parallelism::Sequential,
                );
                let mut pts = Vec::new();
                let mut failed = 0;
                for path in &r.paths {
                    if matches!(path.status, PathStatus::Failed(_)) {
                        failed += 1;
                        continue;
                    }
                    let Some(x) = &path.solution else { continue };
                    if x.iter().any(|v| v.im.abs() > 1e-8 * scale) {
                        continue;
                    }
                    let z: [f64; 6] = std::array::from_fn(|k| x[k].re);
                    if system.relative_residual(&z) < 1e-8 {
                        pts.push(frame.z_to_base(&z));
                    }
                }
                (pts, r.paths.len(), failed)
            })
            .collect();
        for (pts, n, f) in results {
            fine.extend(pts);
            paths += n;
            failed += f;
        }
        slices += targets.len();
        progress(done + 1, pairs.len());
    }
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for z in &fine {
        for i in 0..3 {
            lo[i] = lo[i].min(z[i]);
            hi[i] = hi[i].max(z[i]);
        }
    }
    if fine.is_empty() {
        (lo, hi) = ([0.0; 3], [0.0; 3]);
    }
    let mut greedy = GreedySubsampler::new(epsilon / 2.0, lo, hi);
    for z in &fine {
        greedy.offer(*z);
    }
    let points = greedy.into_points();
    Ok(SliceSample {
        n_points: points.len(),
        points,
        epsilon,
        delta,
        slices,
        degree_per_pair,
        paths,
        failed_paths: failed,
        fine_points: fine.len(),
    })
}
