//! The Jacobian d(x,y)/d(φ,ψ) against finite differences of closed-form FK, and the velocity
//! ellipse against nalgebra's SVD.
//!
//! Forward kinematics is analytic in (φ, ψ) except at its folds, where |CD| reaches l2 + l4 or
//! |l2 − l4| (C, D, F collinear: the input singularity). Near a fold P behaves like the square
//! root of the distance δ = min(l2 + l4 − |CD|, |CD| − |l2 − l4|), so its Taylor series in φ (or
//! ψ) has radius ρ ≈ δ / max(l1, l3): |CD| moves at most l1 per radian of φ and l3 per radian of
//! ψ. The reference is Richardson's extrapolation (4 D(h/2) − D(h))/3 of central differences,
//! whose truncation error relative to |J| is O((h/ρ)⁴); with h = min(1e-4, ρ/100) that is ≈ 1e-8,
//! and the rounding error of FK differenced over h ≥ 1e-6 stays below 1e-9 relative, so 1e-6
//! relative is a wide margin over both. Configurations with ρ < 1e-4 (within ≈ 1e-4 of I in
//! input space) are not differenced; their ellipse is still checked.
//!
//! An earlier filter, a conditioning κ of the collinearities, let through a configuration with
//! κ ≈ 9 whose |CD| was 1.3e-4 short of l2 + l4 (the seed 11596219958605233692, replayed below):
//! there h = 1e-4 is comparable to ρ and the plain difference was off by 2e-6 relative while J
//! itself was right (the error fell as h⁴ with smaller steps). κ measures the wrong thing: the
//! output collinearities do not make FK singular at all, and the sine of CDF measures the
//! distance to the fold only to first order.

mod common;

use common::{Rng, assembly_width, nearest, random_design, test_designs};
use fivebar::model::{Config, Design, Mat2, VelocityEllipse};
use nalgebra::Matrix2;
use proptest::prelude::*;

/// ρ: the radius, in radians of φ or ψ, within which forward kinematics stays analytic
/// around `c` (see the module doc).
fn fold_radius(design: &Design, c: &Config) -> f64 {
    let p = design.params();
    let joints = design.joints(c);
    let cd = (joints.d[0] - joints.c[0]).hypot(joints.d[1] - joints.c[1]);
    let delta = (p.l2 + p.l4 - cd).min(cd - (p.l2 - p.l4).abs());
    delta / p.l1.max(p.l3)
}

fn fd_jacobian(design: &Design, c: &Config, h: f64) -> Mat2 {
    let (phi, psi) = (c.phi_rad(), c.psi_rad());
    let at = |dphi: f64, dpsi: f64| {
        let fks = design.forward_kinematics(phi + dphi, psi + dpsi).unwrap();
        let cands: Vec<Config> = fks.iter().map(|s| s.config).collect();
        nearest(&cands, c).p_in_base()
    };
    let (p1, m1) = (at(h, 0.0), at(-h, 0.0));
    let (p2, m2) = (at(0.0, h), at(0.0, -h));
    [
        [(p1[0] - m1[0]) / (2.0 * h), (p2[0] - m2[0]) / (2.0 * h)],
        [(p1[1] - m1[1]) / (2.0 * h), (p2[1] - m2[1]) / (2.0 * h)],
    ]
}

fn check(design: &Design, rng: &mut Rng, n: usize) -> usize {
    let sys = design.system();
    let mut checked = 0;
    for _ in 0..n {
        let (phi, psi) = (rng.uniform(-3.2, 3.2), rng.uniform(-3.2, 3.2));
        let Ok(sols) = design.forward_kinematics(phi, psi) else {
            continue;
        };
        for s in sols {
            let rho = fold_radius(design, &s.config);
            let Ok(j) = design.jacobian(&sys, &s.config) else {
                assert!(rho < 1e-4, "no Jacobian at ρ = {rho:e}");
                continue;
            };
            if rho >= 1e-4 {
                let h = (rho / 100.0).min(1e-4);
                let (coarse, fine) = (
                    fd_jacobian(design, &s.config, h),
                    fd_jacobian(design, &s.config, h / 2.0),
                );
                let fd: Mat2 = std::array::from_fn(|r| {
                    std::array::from_fn(|c| (4.0 * fine[r][c] - coarse[r][c]) / 3.0)
                });
                let norm = j.iter().flatten().map(|v| v * v).sum::<f64>().sqrt();
                let err = j
                    .iter()
                    .flatten()
                    .zip(fd.iter().flatten())
                    .map(|(a, b)| (a - b).powi(2))
                    .sum::<f64>()
                    .sqrt();
                assert!(
                    err <= 1e-6 * norm,
                    "|J − J_fd| = {err:e}, |J| = {norm:e}, ρ = {rho:e}, h = {h:e}"
                );
                checked += 1;
            }

            let e = design.velocity_ellipse(&sys, &s.config).unwrap();
            let m = Matrix2::new(j[0][0], j[0][1], j[1][0], j[1][1]);
            let svd = m.svd(true, false);
            let mut sv = [svd.singular_values[0], svd.singular_values[1]];
            sv.sort_by(|a, b| b.total_cmp(a));
            assert!((e.semi_major - sv[0]).abs() <= 1e-12 * sv[0]);
            assert!((e.semi_minor - sv[1]).abs() <= 1e-12 * sv[0]);
            // Major axis = left singular vector of σ1 (up to sign).
            let u = svd.u.unwrap();
            let k = if svd.singular_values[0] >= svd.singular_values[1] {
                0
            } else {
                1
            };
            let axis = [e.major_axis_angle_rad.cos(), e.major_axis_angle_rad.sin()];
            let dot = (axis[0] * u[(0, k)] + axis[1] * u[(1, k)]).abs();
            if sv[0] - sv[1] > 1e-6 * sv[0] {
                assert!((dot - 1.0).abs() < 1e-9, "axis misaligned: |cos| = {dot}");
            }
            assert!(e.major_axis_angle_rad > -std::f64::consts::FRAC_PI_2);
            assert!(e.major_axis_angle_rad <= std::f64::consts::FRAC_PI_2);
        }
    }
    checked
}

#[test]
fn paper_designs_jacobian_and_ellipse() {
    let mut rng = Rng::new(5);
    for d in test_designs(3, 0) {
        let n = check(&d, &mut rng, 400);
        assert!(n > 50, "{}: only {n} configurations checked", d.name());
    }
}

/// The property's body: the first random design from `seed` that assembles on a |CD| interval
/// at least 0.05 wide (a valid random design may assemble on a sliver only: seed
/// 12537334625463509802 draws one 2.6e-5 wide, every configuration of which lies within 1e-4 of
/// I, where nothing can be differenced), checked at random inputs, 20 at a time, until 5
/// configurations were checked or 4000 inputs drawn; the count checked, which the callers
/// require to be positive (a design none of whose draws is checked has tested nothing).
fn random_design_checks(seed: u64) -> usize {
    let mut rng = Rng::new(seed);
    let d = loop {
        let d = random_design(&mut rng);
        if assembly_width(&d) >= 0.05 {
            break d;
        }
    };
    let mut checked = 0;
    for _ in 0..200 {
        checked += check(&d, &mut rng, 20);
        if checked >= 5 {
            break;
        }
    }
    checked
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(100))]
    #[test]
    fn random_designs_jacobian_and_ellipse(seed in any::<u64>()) {
        let n = random_design_checks(seed);
        prop_assert!(n > 0, "seed {}: no configuration was checked", seed);
    }
}

/// The seeds in `tests/velocity.proptest-regressions`, replayed every time whatever
/// proptest's file persistence does: the first failed an earlier check; the second is a
/// design every configuration of which an earlier κ, against the design's overall length
/// scale, called ill-conditioned, so it checked nothing; the third differenced FK across a
/// step comparable to its distance to a fold (module doc); the fourth draws a design that
/// assembles on a sliver only.
#[test]
fn the_recorded_regression_seeds_pass() {
    for seed in [
        2_903_844_737_037_757_230,
        4_896_416_793_661_057_956,
        11_596_219_958_605_233_692,
        12_537_334_625_463_509_802,
    ] {
        assert!(random_design_checks(seed) >= 5, "seed {seed}");
    }
}

#[test]
fn the_ellipse_is_the_image_of_the_unit_circle() {
    let d = test_designs(1, 0).remove(0);
    let sys = d.system();
    let c = d.forward_kinematics(1.0, 2.0).unwrap()[0].config;
    let j = d.jacobian(&sys, &c).unwrap();
    let e = VelocityEllipse::from_jacobian(&j);
    // Every image point J u, |u| = 1, lies on the ellipse with these axes.
    let (ca, sa) = (e.major_axis_angle_rad.cos(), e.major_axis_angle_rad.sin());
    let mut max_speed: f64 = 0.0;
    for k in 0..360 {
        let t = f64::from(k).to_radians();
        let v = [
            j[0][0] * t.cos() + j[0][1] * t.sin(),
            j[1][0] * t.cos() + j[1][1] * t.sin(),
        ];
        let along = v[0] * ca + v[1] * sa;
        let across = -v[0] * sa + v[1] * ca;
        let q = (along / e.semi_major).powi(2) + (across / e.semi_minor).powi(2);
        assert!((q - 1.0).abs() < 1e-10, "{q}");
        max_speed = max_speed.max(v[0].hypot(v[1]));
    }
    assert!((max_speed - e.semi_major).abs() < 1e-3 * e.semi_major);
}

#[test]
fn jacobian_is_refused_exactly_on_i() {
    // C, F, D collinear in exact arithmetic: g, a polynomial in small binary fractions, is
    // exactly 0 there.
    let d = common::collinear_design();
    let sys = d.system();
    let on_i = fivebar::model::Config {
        z: common::COLLINEAR_ON_I,
    };
    assert_eq!(
        d.relative_residual(&sys, &on_i),
        0.0,
        "the configuration is on C"
    );
    assert_eq!(d.g(&sys, &on_i), 0.0);
    assert_eq!(
        d.jacobian(&sys, &on_i),
        Err(fivebar::model::VelocityError::InputSingular { g: 0.0 })
    );
    // Near I at a generic point (Case 1's), |J| grows as 1/g: |J|·|g| tends to a constant as
    // the inputs approach it (g ~ √δ). (At the collinear design's point above, where C and D
    // both sit at tangency, |CD| is stationary in both inputs and |J| stays bounded: a
    // degenerate point of I's image, not a generic one.)
    let case1 = fivebar::model::Design::builtin("case1").unwrap();
    let sys1 = case1.system();
    let star = common::config_on_input_singularity(&case1, 0.3).expect("case 1 meets I");
    let size = |delta: f64| {
        let c = [1.0, -1.0]
            .into_iter()
            .flat_map(|side: f64| {
                case1
                    .forward_kinematics(star.phi_rad() + side * delta, star.psi_rad())
                    .ok()
            })
            .next()
            .expect("one side of I assembles")[0]
            .config;
        let g = case1.g(&sys1, &c);
        let j = case1.jacobian(&sys1, &c).unwrap();
        let norm = j.iter().flatten().map(|v| v * v).sum::<f64>().sqrt();
        (g.abs(), norm)
    };
    let (g1, j1) = size(1e-6);
    let (g2, j2) = size(1e-8);
    assert!(g2 < 0.2 * g1, "g shrinks towards I: {g1:e} → {g2:e}");
    let (k1, k2) = (j1 * g1, j2 * g2);
    assert!(
        (k1 / k2 - 1.0).abs() < 0.05,
        "|J|·|g| = {k1:e} and {k2:e}: not ~ 1/g"
    );
}
