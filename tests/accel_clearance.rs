//! The accelerated clearance brackets the exact one (24/36-path homotopies) on random
//! configurations and random edges of both paper designs.

mod common;

use common::Rng;
use fivebar::model::{Config, Design};
use fivebar::nag::{Parallelism, SolveOptions};
use fivebar::roadmap::accel::AccelClearance;
use fivebar::roadmap::clearance::ClearanceSolver;

fn random_config(design: &Design, rng: &mut Rng) -> Config {
    loop {
        let (phi, psi) = (rng.uniform(-3.2, 3.2), rng.uniform(-3.2, 3.2));
        if let Ok(s) = design.forward_kinematics(phi, psi) {
            return s[(rng.next_u64() % 2) as usize].config;
        }
    }
}

/// A configuration near `c` (perturbed inputs, same branch when it exists).
fn nearby(design: &Design, c: &Config, step: f64, rng: &mut Rng) -> Option<Config> {
    let (phi, psi) = (
        c.phi_rad() + rng.uniform(-step, step),
        c.psi_rad() + rng.uniform(-step, step),
    );
    let sols = design.forward_kinematics(phi, psi).ok()?;
    sols.iter()
        .map(|s| s.config)
        .min_by(|a, b| a.distance(c).total_cmp(&b.distance(c)))
}

#[test]
fn accelerated_bounds_bracket_the_exact_clearance() {
    for (name, seed) in [("case1", 11u64), ("case2", 12)] {
        let design = Design::builtin(name).unwrap();
        let accel = AccelClearance::new(&design, 0.004 * design.length_scale());
        let exact = ClearanceSolver::new(&design, 7, &SolveOptions::default()).unwrap();
        // The exact solver's end points are accurate to ~1e-10 relative; allow 1e-8 · scale.
        let tol = 1e-8 * design.length_scale();
        let mut rng = Rng::new(seed);
        let (mut points, mut edges, mut widths) = (0, 0, 0.0f64);
        for _ in 0..100 {
            let c = random_config(&design, &mut rng);
            let e = exact.point(&c, Parallelism::Sequential);
            assert_eq!(e.counts.failed, 0, "{name}: exact point solve failed paths");
            let d = e.min_distance.expect("I is not empty");
            let (lo, hi) = accel.point_bounds(&c.z);
            assert!(
                lo - tol <= d && d <= hi + tol,
                "{name}: point {d} not in [{lo}, {hi}]"
            );
            points += 1;
            let Some(c1) = nearby(&design, &c, 0.5, &mut rng) else {
                continue;
            };
            let s = exact.segment(&c, &c1, Parallelism::Sequential);
            let d = s.min_distance.expect("finite");
            let (lo, hi) = accel.segment_bounds(&c.z, &c1.z);
            assert!(
                lo - tol <= d && d <= hi + tol,
                "{name}: edge {d} not in [{lo}, {hi}] (|e| = {})",
                c.distance(&c1)
            );
            widths = widths.max(hi - lo);
            edges += 1;
        }
        // Most random configurations have a neighbour within 0.5 on C: the edge checks above
        // must have run on most of them, not been skipped.
        assert!(
            edges >= 70,
            "{name}: only {edges} of {points} edges were checked"
        );
        println!(
            "{name}: {points} points, {edges} edges bracketed; δ = {:.2e}, widest bracket {widths:.2e}",
            accel.delta
        );
    }
}
