//! The Jacobian d(x,y)/d(φ,ψ) against finite differences of closed-form FK, and the velocity
//! ellipse against nalgebra's SVD.
//!
//! Central differences with step h have truncation error ≈ h²/6 · |∂³P| and rounding error
//! ≈ ε ℓ / h. |∂³P| is not bounded by the conditioning κ = ℓ²/min(|ACP|,|BDF|,|CDF|) alone: a
//! random design (the seed pinned in `velocity.proptest-regressions`) has |∂³P|/6 ≈ 70 at κ ≈ 20,
//! where plain central differences at h = 1e-5 are off by 7e-6 (the error scaled exactly as h²
//! over h = 1e-4, 1e-5, 1e-6, so J itself was right). The reference is therefore Richardson's
//! extrapolation (4 D(h/2) − D(h))/3 with h = 1e-4, whose truncation error is O(h⁴) and whose
//! rounding error is ≈ ε ℓ / h ≈ 1e-12; 1e-6 relative to |J| is a wide margin over both. The check
//! stays restricted to κ ≤ 20, where derivatives of all orders are moderate.

mod common;

use common::{Rng, nearest, random_design, test_designs};
use fivebar::model::{Config, Design, Mat2, VelocityEllipse};
use nalgebra::Matrix2;
use proptest::prelude::*;

/// How close `c` is to a singularity: the largest of each collinearity's scale over its
/// value — |C − A| |P − C| / |ACP|, |D − B| |F − D| / |BDF|, |F − C| |F − D| / |CDF| — so a
/// design with a short link is not ill-conditioned everywhere merely by its proportions.
fn kappa(design: &Design, c: &Config) -> f64 {
    let s = design.singularities(c);
    let p = design.params();
    let cp = p.p.hypot(p.q);
    [
        p.l1 * cp / s.output_acp.abs(),
        p.l3 * p.l4 / s.output_bdf.abs(),
        p.l2 * p.l4 / s.input_cdf.abs(),
    ]
    .into_iter()
    .fold(0.0, f64::max)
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
            if kappa(design, &s.config) > 20.0 {
                continue;
            }
            let j = design.jacobian(&sys, &s.config).unwrap();
            let (coarse, fine) = (
                fd_jacobian(design, &s.config, 1e-4),
                fd_jacobian(design, &s.config, 5e-5),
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
            assert!(err <= 1e-6 * norm, "|J − J_fd| = {err:e}, |J| = {norm:e}");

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
            checked += 1;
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

/// The property's body: a random design from `seed`, checked at random inputs, 20 at a time,
/// until 5 configurations were checked or 4000 inputs drawn (some random designs assemble on a
/// sliver of the input torus only); the count checked, which the callers require to be
/// positive (a design none of whose draws is checked has tested nothing).
fn random_design_checks(seed: u64) -> usize {
    let mut rng = Rng::new(seed);
    let d = random_design(&mut rng);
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
/// design every configuration of which the earlier κ, against the
/// design's overall length scale, called ill-conditioned, so it checked nothing.
#[test]
fn the_recorded_regression_seeds_pass() {
    for seed in [2_903_844_737_037_757_230, 4_896_416_793_661_057_956] {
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
    let d = test_designs(1, 0).remove(0);
    let sys = d.system();
    // Far from I the Jacobian exists; its failure mode is a typed error, never NaN.
    let c = d.forward_kinematics(1.0, 2.0).unwrap()[0].config;
    assert!(d.jacobian(&sys, &c).is_ok());
    let mut rng = Rng::new(9);
    let design = random_design(&mut rng);
    let on_i = common::config_on_input_singularity(&design, 0.0)
        .expect("the random design has a configuration on I");
    // The construction is on I: g vanishes to rounding, against its scale 4(p² + q²) l2 l4.
    let p = design.params();
    let g_scale = 4.0 * (p.p * p.p + p.q * p.q) * p.l2 * p.l4;
    let g = design.g(&design.system(), &on_i);
    assert!(g.abs() <= 1e-12 * g_scale, "g = {g:e} (scale {g_scale:e})");
    match design.jacobian(&design.system(), &on_i) {
        Ok(j) => {
            // Rounding leaves g ≈ 1e-17 instead of 0: the Jacobian is then huge, never NaN.
            assert!(j.iter().flatten().all(|v| v.is_finite()));
            let norm = j.iter().flatten().map(|v| v.abs()).fold(0.0, f64::max);
            assert!(norm > 1e6, "|J| = {norm:e} at an input singularity");
        }
        Err(e) => assert!(e.to_string().contains("input-singular"), "{e}"),
    }
}
