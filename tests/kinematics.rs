//! Forward/inverse kinematics against the polynomial system and against each other.
//!
//! Tolerances: a configuration computed in closed form to full accuracy has a relative residual
//! |F_i| / Σ|terms of F_i| of a few ulps, so 1e-12 leaves three orders of margin. Round trips
//! lose accuracy near singularities, where a circle intersection of half-height h has an error
//! of about ε·ℓ²/h (ℓ the length scale). The round-trip tolerance is therefore
//! 1e-13 · ℓ · κ_in · κ_out with κ_in = ℓ² / |CDF| and κ_out = ℓ² / min(|ACP|, |BDF|) (the
//! singularity functions being h times a length): a round trip computes one map and inverts
//! the other, so the first map's error is amplified by the second's conditioning. For angles
//! it is divided by the shortest link length (an angle error is a position error over a
//! link). The first version used max(κ_in, κ_out) and no link factor; random designs found by
//! proptest failed it by 12 % and 37 % (seeds pinned in `kinematics.proptest-regressions`).
//! A third factor, max(1, l2/|CP|), is the coupler's: IK finds F by turning C → P through the
//! coupler's angle, so an error δ in C or P turns the coupler by δ/|CP| and moves F by
//! l2·δ/|CP|. A random design with P almost on C (|CP| = 0.018, l2 = 0.95) failed without it
//! by 17 % (ψ off by 4.5e-11 rad, φ by 7e-15): `the_designs_that_failed_earlier_models_pass`.

mod common;

use common::{Rng, dist2, random_design, test_designs};
use fivebar::model::{Config, Design};
use proptest::prelude::*;

fn conditioning(design: &Design, config: &Config) -> f64 {
    // A round trip computes one map and then inverts the other: the first one's error
    // (∝ its own κ) is amplified by the second's κ, so the bound is the product of the input
    // (C, D, F) and output (A, C, P and B, D, F) conditionings.
    let s = design.singularities(config);
    let l = design.length_scale();
    let kappa_in = (l * l / s.input_cdf.abs()).max(1.0);
    let kappa_out = (l * l / s.output_acp.abs().min(s.output_bdf.abs())).max(1.0);
    // IK turns the coupler by the direction of P − C: an error δ in C or P turns it by
    // δ/|CP| and moves F by l2·δ/|CP| before the right dyad is solved.
    let coupler = (design.params().l2 / design.coupler_radius()).max(1.0);
    kappa_in * kappa_out * coupler
}

fn shortest_link(design: &Design) -> f64 {
    let p = design.params();
    [p.l1, p.l2, p.l3, p.l4]
        .into_iter()
        .fold(f64::INFINITY, f64::min)
}

fn angle_gap(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(std::f64::consts::TAU);
    d.min(std::f64::consts::TAU - d)
}

fn check_design(design: &Design, rng: &mut Rng, n_inputs: usize) -> (usize, usize) {
    let sys = design.system();
    let l = design.length_scale();
    let (mut n_fk, mut n_ik) = (0, 0);
    for _ in 0..n_inputs {
        let phi = rng.uniform(-std::f64::consts::PI, std::f64::consts::PI);
        let psi = rng.uniform(-std::f64::consts::PI, std::f64::consts::PI);
        if let Ok(sols) = design.forward_kinematics(phi, psi) {
            for s in sols {
                n_fk += 1;
                let r = design.relative_residual(&sys, &s.config);
                assert!(
                    r <= 1e-12,
                    "FK residual {r:e} ({design:?}, φ {phi}, ψ {psi})"
                );
                // IK ∘ FK: the inputs come back among the working modes.
                let p = s.config.p_in_base();
                let iks = design.inverse_kinematics(p[0], p[1]).unwrap_or_else(|e| {
                    panic!("IK of an FK point failed: {e} ({design:?}, φ {phi}, ψ {psi})")
                });
                // Angles are positions divided by a link length: the position error bound
                // 1e-13 ℓ κ becomes 1e-13 κ ℓ / l_min in radians.
                let tol = 1e-13 * conditioning(design, &s.config) * l / shortest_link(design);
                let best = iks
                    .iter()
                    .map(|ik| {
                        angle_gap(ik.config.phi_rad(), phi).max(angle_gap(ik.config.psi_rad(), psi))
                    })
                    .fold(f64::INFINITY, f64::min);
                assert!(best <= tol, "IK∘FK angle error {best:e} > {tol:e}");
            }
        }
        // A random workspace point near the mechanism.
        let x = design.params().a_x + rng.uniform(-1.5, 1.5) * l;
        let y = design.params().a_y + rng.uniform(-1.5, 1.5) * l;
        if let Ok(iks) = design.inverse_kinematics(x, y) {
            assert!(iks.len() <= 4);
            for ik in iks {
                n_ik += 1;
                let r = design.relative_residual(&sys, &ik.config);
                assert!(r <= 1e-12, "IK residual {r:e} ({design:?}, x {x}, y {y})");
                // The working-mode labels are the signs of the output-singularity functions.
                let s = design.singularities(&ik.config);
                assert_eq!(ik.left, s.output_acp.signum() as i8);
                assert_eq!(ik.right, s.output_bdf.signum() as i8);
                // FK ∘ IK: P comes back on one of the two branches.
                let fks = design
                    .forward_kinematics(ik.config.phi_rad(), ik.config.psi_rad())
                    .unwrap_or_else(|e| panic!("FK of IK angles failed: {e}"));
                let tol = 1e-13 * l * conditioning(design, &ik.config);
                let best = fks
                    .iter()
                    .map(|f| dist2(f.config.p_in_base(), [x, y]))
                    .fold(f64::INFINITY, f64::min);
                assert!(best <= tol, "FK∘IK position error {best:e} > {tol:e}");
            }
        }
    }
    (n_fk, n_ik)
}

#[test]
fn paper_designs_fk_ik_on_c_and_round_trips() {
    let mut rng = Rng::new(7);
    for design in test_designs(1, 0) {
        let (n_fk, n_ik) = check_design(&design, &mut rng, 2000);
        assert!(
            n_fk > 500 && n_ik > 200,
            "{}: {n_fk} FK, {n_ik} IK",
            design.name()
        );
    }
}

/// Checks `design` in rounds of 40 draws until 8 FK configurations and one IK point were
/// checked (or 50 rounds); the counts.
fn check_to_target(design: &Design, rng: &mut Rng) -> (usize, usize) {
    let (mut n_fk, mut n_ik) = (0, 0);
    for _ in 0..50 {
        let (f, i) = check_design(design, rng, 40);
        (n_fk, n_ik) = (n_fk + f, n_ik + i);
        if n_fk >= 8 && n_ik >= 1 {
            break;
        }
    }
    (n_fk, n_ik)
}

/// The random designs that failed earlier tolerance models, run every time (proptest's file
/// persistence does not find this crate's source from `tests/`, so its pinned seeds are not
/// replayed): the two of `kinematics.proptest-regressions` and the one with P almost on C.
#[test]
fn the_designs_that_failed_earlier_models_pass() {
    for seed in [
        14679133379622083499,
        18432995354934728853,
        10884908282525269587,
    ] {
        let mut rng = Rng::new(seed);
        let design = random_design(&mut rng);
        // The replay counts, to the property test's own target.
        let (n_fk, n_ik) = check_to_target(&design, &mut rng);
        assert!(
            n_fk >= 8 && n_ik >= 1,
            "seed {seed}: {n_fk} FK and {n_ik} IK checked"
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// On a design redrawn until it assembles on a |CD| interval ≥ 0.05 wide, draws until 8 FK
    /// configurations and one IK point were checked (or 2000 of each), and requires that target.
    #[test]
    fn random_designs_fk_ik_on_c_and_round_trips(seed in any::<u64>()) {
        let mut rng = Rng::new(seed);
        // Redraw until the design assembles on a usable interval (a sliver checks nothing).
        let design = (0..100)
            .map(|_| random_design(&mut rng))
            .find(|d| common::assembly_width(d) >= 0.05)
            .expect("a random design that assembles on a |CD| interval ≥ 0.05 wide");
        let (n_fk, n_ik) = check_to_target(&design, &mut rng);
        prop_assert!(n_fk >= 8 && n_ik >= 1, "seed {}: {} FK and {} IK checked", seed, n_fk, n_ik);
    }

    /// The same rule for the branch signs: regular configurations (|g| > 1e-9) checked.
    #[test]
    fn fk_branches_carry_the_sign_of_g(seed in any::<u64>()) {
        let mut rng = Rng::new(seed);
        let design = (0..100)
            .map(|_| random_design(&mut rng))
            .find(|d| common::assembly_width(d) >= 0.05)
            .expect("a random design that assembles on a |CD| interval ≥ 0.05 wide");
        let sys = design.system();
        let mut checked = 0;
        for _ in 0..2000 {
            let phi = rng.uniform(-3.2, 3.2);
            let psi = rng.uniform(-3.2, 3.2);
            if let Ok(sols) = design.forward_kinematics(phi, psi) {
                for s in sols {
                    let g = design.g(&sys, &s.config);
                    if s.branch != 0 && g.abs() > 1e-9 {
                        prop_assert_eq!(s.branch, g.signum() as i8);
                        checked += 1;
                    }
                }
            }
            if checked >= 20 {
                break;
            }
        }
        prop_assert!(checked >= 20, "seed {}: {} configurations checked", seed, checked);
    }
}

#[test]
fn both_fk_branches_and_four_ik_modes_exist_for_case1() {
    let d = Design::builtin("case1").unwrap();
    let sols = d.forward_kinematics(1.0, 2.0).unwrap();
    assert_eq!(sols[0].branch, 1);
    assert_eq!(sols[1].branch, -1);
    // Some workspace point has all four working modes, each with its own label.
    let mut found = false;
    'outer: for i in 0..60 {
        for j in 0..60 {
            let x = -0.6 + 0.03 * f64::from(i);
            let y = 0.0 + 0.03 * f64::from(j);
            if let Ok(iks) = d.inverse_kinematics(x, y)
                && iks.len() == 4
            {
                let mut labels: Vec<_> = iks.iter().map(|s| (s.left, s.right)).collect();
                labels.sort();
                assert_eq!(labels, vec![(-1, -1), (-1, 1), (1, -1), (1, 1)]);
                found = true;
                break 'outer;
            }
        }
    }
    assert!(found, "no point with four IK solutions found");
}

#[test]
fn unreachable_fk_reports_distances() {
    let d = Design::builtin("case2").unwrap();
    let mut n_unreachable = 0;
    for i in 0..50 {
        for j in 0..50 {
            let phi = -3.0 + 0.12 * f64::from(i);
            let psi = -3.0 + 0.12 * f64::from(j);
            if let Err(e) = d.forward_kinematics(phi, psi) {
                let msg = e.to_string();
                assert!(msg.contains("|CD|"), "{msg}");
                n_unreachable += 1;
            }
        }
    }
    // |CD| spans [0, 1.774] while the dyad closes only on [0.31, 1.354]: the input torus has holes.
    assert!(n_unreachable > 0, "no unreachable inputs on the grid");
}
