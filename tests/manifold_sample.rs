//! ε-samples: every point on C, coverage measured against an independent dense check set,
//! no oversampling, and clear errors.

mod common;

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
        // And against a check set that owes nothing to the sampler's charts: configurations
        // of seeded random inputs (FK, both branches) and random workspace points (IK, every
        // mode), which between them reach all of C (FK thins out near I, IK near the output
        // bounds).
        let mut rng = common::Rng::new(5);
        let p = *d.params();
        let reach = p.l1 + d.coupler_radius();
        let mut random = Vec::new();
        while random.len() < 150_000 {
            let (phi, psi) = (
                rng.uniform(-std::f64::consts::PI, std::f64::consts::PI),
                rng.uniform(-std::f64::consts::PI, std::f64::consts::PI),
            );
            if let Ok(sols) = d.forward_kinematics(phi, psi) {
                random.extend(sols.iter().map(|s| s.config.z));
            }
            let (x, y) = (
                p.a_x + rng.uniform(-reach, reach),
                p.a_y + rng.uniform(-reach, reach),
            );
            if let Ok(sols) = d.inverse_kinematics(x, y) {
                random.extend(sols.iter().map(|s| s.config.z));
            }
        }
        let r_random = coverage_radius(&s.points, &random);
        assert!(
            r_random <= eps,
            "{name}: coverage radius {r_random} over {} random configurations exceeds ε = {eps}",
            random.len()
        );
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
