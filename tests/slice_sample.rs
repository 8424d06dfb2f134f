//! The general (closed-form-free) sampler: coordinate slices in rotated coordinates solved by
//! parameter homotopies. Checked against the independent check set like the closed-form one.

mod common;

use fivebar::manifold::sample::{check_set, coverage_radius};
use fivebar::manifold::slices::slice_sample;
use fivebar::model::{Config, Design};

/// Case 2 at ε = 0.3, about 1.3 W (W = 0.238) and within reach of the resolutions a coarse
/// build uses (the slices' cost grows as 1/ε²: 1.8 M paths here, the default ε = W/4 would be
/// 16 times that); Case 1 and a random valid design at ε = 1.0, where nothing but the general
/// machinery runs (no closed-form kinematics).
#[test]
fn slice_sample_is_an_epsilon_sample_of_c() {
    check(&Design::builtin("case2").unwrap(), 0.3);
    check(&Design::builtin("case1").unwrap(), 1.0);
    check(&common::random_design(&mut common::Rng::new(2026)), 1.0);
}

fn check(design: &Design, eps: f64) {
    let design = design.clone();
    let s = slice_sample(
        &design,
        eps,
        5,
        fivebar::nag::Parallelism::Rayon,
        &mut |_, _| {},
    )
    .unwrap();
    // Every generic slice of C has the same number of complex points, the degree of C: four
    // quadrics cut by two generic hyperplanes bound it by Bézout's 16, and the five-bar's is 14
    // (the other two paths go to infinity) on both paper designs and a random one, on every
    // coordinate pair (docs/manifold.md). A lost or spurious slice solution changes it.
    let d = 14;
    assert!(
        !s.degree_per_pair.is_empty() && s.degree_per_pair.iter().all(|&k| k == d),
        "{:?}",
        s.degree_per_pair
    );
    let system = design.system();
    for z in &s.points {
        assert!(design.relative_residual(&system, &Config { z: *z }) < 1e-8);
    }
    let check = check_set(&design, 0.05);
    let cov = coverage_radius(&s.points, &check);
    println!(
        "{}: slices: ε = {eps}, δ = {:.4}, {} slices, degree {d}, {} paths ({} failed), {} fine points, {} kept, coverage {cov:.4}",
        design.name(),
        s.delta,
        s.slices,
        s.paths,
        s.failed_paths,
        s.fine_points,
        s.n_points
    );
    assert!(cov <= eps, "coverage {cov} > ε = {eps}");
    // Failures are counted; a working tracker loses few.
    assert!(
        s.failed_paths * 100 <= s.paths,
        "{} of {} paths failed",
        s.failed_paths,
        s.paths
    );
}
