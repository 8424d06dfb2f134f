//! ε-samples: every point on C, coverage measured against an independent dense check set,
//! no oversampling, and clear errors.

use fivebar::manifold::kdtree::KdTree;
use fivebar::manifold::sample::{SampleError, check_set, coverage_radius, epsilon_sample};
use fivebar::model::Design;

#[test]
fn samples_of_both_cases_are_epsilon_samples_of_c() {
    for name in ["case1", "case2"] {
        let d = Design::builtin(name).unwrap();
        let eps = 0.06;
        let s = epsilon_sample(&d, eps).unwrap();
        let sys = d.system();
        // Every sample point satisfies F(z) = 0 to rounding.
        let worst = s
            .points
            .iter()
            .map(|z| sys.relative_residual(&d.frame().z_to_canonical(z)))
            .fold(0.0, f64::max);
        assert!(worst < 1e-12, "{name}: residual {worst:e}");
        // Coverage against an independent, six times finer check set (FK and IK grids offset
        // from the sampling grids, and points along I).
        let check = check_set(&d, eps / 6.0);
        let r = coverage_radius(&s.points, &check);
        println!(
            "{name}: ε = {eps}: {} points, coverage radius {r:.5} over {} check points",
            s.points.len(),
            check.len()
        );
        assert!(r <= eps, "{name}: coverage radius {r} exceeds ε = {eps}");
        // Not oversampled: kept points are more than the greedy radius 2ε/3 apart.
        let tree = KdTree::new(&s.points);
        let mut near = Vec::new();
        for (i, p) in s.points.iter().enumerate().step_by(97) {
            near.clear();
            tree.within(p, 2.0 * eps / 3.0 * 0.999, &mut near);
            assert_eq!(
                near,
                vec![i],
                "{name}: sample points closer than the greedy radius"
            );
        }
    }
}

#[test]
fn bad_epsilons_are_refused() {
    let d = Design::builtin("case1").unwrap();
    assert!(matches!(
        epsilon_sample(&d, 0.0),
        Err(SampleError::BadEpsilon(_))
    ));
    assert!(matches!(
        epsilon_sample(&d, f64::NAN),
        Err(SampleError::BadEpsilon(_))
    ));
    assert!(matches!(
        epsilon_sample(&d, 1e-5),
        Err(SampleError::TooFine { .. })
    ));
}
