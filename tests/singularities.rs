//! Singularity functions: g against its geometric form, sign changes across the singular
//! curves along sampled paths on C, and the paper's F2 against the derived loop closure.

mod common;

use common::{
    Rng, config_on_acp_singularity, config_on_bdf_singularity, config_on_input_singularity,
    nearest, random_design, test_designs,
};
use fivebar::model::{Config, Design, FiveBarSystem};
use proptest::prelude::*;

/// Relative error of g against 4(p²+q²)·cross(F − C, F − D) on C, judged against the
/// rounding scale Σ|terms of g| at z.
fn g_geometric_error(design: &Design, sys: &FiveBarSystem, config: &Config) -> f64 {
    let zc = design.frame().z_to_canonical(&config.z);
    let s = design.params().p.powi(2) + design.params().q.powi(2);
    let g = sys.eval_g(&zc);
    let geo = 4.0 * s * design.singularities(config).input_cdf;
    (g - geo).abs() / sys.g.eval_abs(&zc)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(100))]

    #[test]
    fn g_is_four_s_times_cdf_on_c(seed in any::<u64>()) {
        let mut rng = Rng::new(seed);
        // Redraw until the design assembles on a usable interval of |CD| (a sliver would check
        // nothing), then draw inputs until 20 configurations are checked.
        let design = (0..100)
            .map(|_| random_design(&mut rng))
            .find(|d| common::assembly_width(d) >= 0.05)
            .expect("a random design that assembles on a |CD| interval ≥ 0.05 wide");
        let sys = design.system();
        let mut checked = 0;
        for _ in 0..4000 {
            if checked >= 20 {
                break;
            }
            let (phi, psi) = (rng.uniform(-3.2, 3.2), rng.uniform(-3.2, 3.2));
            if let Ok(sols) = design.forward_kinematics(phi, psi) {
                for s in sols {
                    let err = g_geometric_error(&design, &sys, &s.config);
                    prop_assert!(err < 1e-12, "relative error {:e}", err);
                    checked += 1;
                }
            }
        }
        prop_assert!(checked >= 20, "only {} configurations checked", checked);
    }

    #[test]
    fn paper_f2_matches_loop_closure_for_random_designs(seed in any::<u64>()) {
        let mut rng = Rng::new(seed);
        let design = random_design(&mut rng);
        let sys = design.system();
        let s = design.params().p.powi(2) + design.params().q.powi(2);
        let lhs = FiveBarSystem::reduce_mod_circles(&sys.f[1]);
        let rhs = FiveBarSystem::reduce_mod_circles(&sys.loop_closure.scale(1.0 / s));
        let diff = (&lhs - &rhs).max_abs_coeff();
        let scale = lhs.max_abs_coeff().max(rhs.max_abs_coeff());
        prop_assert!(diff <= 256.0 * f64::EPSILON * scale, "{:e} vs {:e}", diff, scale);
    }
}

/// Walks a straight workspace segment through `center` with IK, following the working mode
/// continuously from `center`, and returns the configurations (without `center`).
fn ik_walk(
    design: &Design,
    center: &Config,
    dir: [f64; 2],
    half_len: f64,
    n: usize,
) -> Vec<Config> {
    let p0 = center.p_in_base();
    let mut path = Vec::with_capacity(2 * n + 1);
    for side in [-1.0, 1.0] {
        let mut prev = *center;
        let mut half = Vec::new();
        for k in 1..=n {
            let t = side * half_len * k as f64 / n as f64;
            let iks = design
                .inverse_kinematics(p0[0] + t * dir[0], p0[1] + t * dir[1])
                .expect("IK along the walk");
            let cands: Vec<Config> = iks.iter().map(|s| s.config).collect();
            prev = nearest(&cands, &prev);
            half.push(prev);
        }
        if side < 0.0 {
            half.reverse();
            path.extend(half);
        } else {
            path.extend(half);
        }
    }
    path
}

/// Walks φ through `center` with ψ fixed, following the FK branch continuously. The center
/// itself (on the singular curve, where the functions are rounding noise) is left out.
fn fk_walk_phi(design: &Design, center: &Config, half: f64, n: usize) -> Vec<Config> {
    let (phi0, psi0) = (center.phi_rad(), center.psi_rad());
    let mut path = Vec::new();
    for side in [-1.0, 1.0] {
        let mut prev = *center;
        let mut part = Vec::new();
        for k in 1..=n {
            let t = side * half * k as f64 / n as f64;
            let fks = design
                .forward_kinematics(phi0 + t, psi0)
                .expect("FK along the walk");
            let cands: Vec<Config> = fks.iter().map(|s| s.config).collect();
            prev = nearest(&cands, &prev);
            part.push(prev);
        }
        if side < 0.0 {
            part.reverse();
            path.extend(part);
        } else {
            path.extend(part);
        }
    }
    path
}

/// Indices k where f changes sign strictly between path[k] and path[k+1].
fn sign_changes(values: &[f64]) -> Vec<usize> {
    values
        .windows(2)
        .enumerate()
        .filter(|(_, w)| w[0] * w[1] < 0.0)
        .map(|(k, _)| k)
        .collect()
}

#[test]
fn g_changes_sign_across_i_where_c_d_f_become_collinear() {
    let mut crossings = 0;
    for (k, design) in test_designs(11, 8).iter().enumerate() {
        let sys = design.system();
        let l = design.length_scale();
        let Some(on_i) = config_on_input_singularity(design, 0.1 * k as f64) else {
            continue;
        };
        // The construction really is on C and on I.
        assert!(design.relative_residual(&sys, &on_i) < 1e-12);
        let cdf = design.singularities(&on_i).input_cdf;
        assert!(
            cdf.abs() < 1e-12 * l * l,
            "{}: CDF = {cdf:e}",
            design.name()
        );
        // IK near an input singularity is regular unless P is also output-singular.
        let s = design.singularities(&on_i);
        if s.output_acp.abs() < 1e-2 * l * l || s.output_bdf.abs() < 1e-2 * l * l {
            continue;
        }
        let dir = [0.6f64, 0.8f64];
        let path = ik_walk(design, &on_i, dir, 1e-5 * l, 20);
        let g: Vec<f64> = path.iter().map(|c| design.g(&sys, c)).collect();
        let geo: Vec<f64> = path
            .iter()
            .map(|c| design.singularities(c).input_cdf)
            .collect();
        let changes = sign_changes(&g);
        assert_eq!(
            changes.len(),
            1,
            "{}: g changes sign at {changes:?}",
            design.name()
        );
        assert_eq!(changes, sign_changes(&geo), "{}", design.name());
        // g and the geometric form agree in sign everywhere along the path.
        for (a, b) in g.iter().zip(&geo) {
            assert_eq!(a.signum(), b.signum());
        }
        crossings += 1;
    }
    assert!(crossings >= 6, "only {crossings} designs gave a crossing");
}

#[test]
fn output_functions_change_sign_where_the_jacobian_loses_rank() {
    let mut crossings = 0;
    for (k, design) in test_designs(23, 8).iter().enumerate() {
        let sys = design.system();
        let l = design.length_scale();
        for (which, on_s) in [
            ("ACP", config_on_acp_singularity(design, 0.2 * k as f64)),
            ("BDF", config_on_bdf_singularity(design, 0.2 * k as f64)),
        ] {
            let Some(on_s) = on_s else { continue };
            assert!(design.relative_residual(&sys, &on_s) < 1e-12);
            let s = design.singularities(&on_s);
            let value = if which == "ACP" {
                s.output_acp
            } else {
                s.output_bdf
            };
            assert!(value.abs() < 1e-12 * l * l, "{which} = {value:e}");
            // FK is regular here unless the point is also input-singular.
            if s.input_cdf.abs() < 1e-2 * l * l {
                continue;
            }
            // Rank loss of d(x,y)/d(φ,ψ): det J = 0 relative to |J|².
            let j = design.jacobian(&sys, &on_s).unwrap();
            let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
            let norm2: f64 = j.iter().flatten().map(|v| v * v).sum();
            assert!(
                det.abs() < 1e-10 * norm2,
                "{which}: det J = {det:e}, |J|² = {norm2:e}"
            );
            // Walk φ through it (ψ fixed): the function changes sign once, and so does det J,
            // at the same step. (At B,D,F collinear the kernel of J is pure ψ̇, so a ψ-walk
            // would only touch the singular curve; φ is transverse to both.)
            let path = fk_walk_phi(design, &on_s, 1e-5, 20);
            let vals: Vec<f64> = path
                .iter()
                .map(|c| {
                    let s = design.singularities(c);
                    if which == "ACP" {
                        s.output_acp
                    } else {
                        s.output_bdf
                    }
                })
                .collect();
            let dets: Vec<f64> = path
                .iter()
                .map(|c| {
                    let j = design.jacobian(&sys, c).unwrap();
                    j[0][0] * j[1][1] - j[0][1] * j[1][0]
                })
                .collect();
            let changes = sign_changes(&vals);
            assert_eq!(changes.len(), 1, "{} {which}: {changes:?}", design.name());
            assert_eq!(changes, sign_changes(&dets), "{} {which}", design.name());
            crossings += 1;
        }
    }
    assert!(crossings >= 10, "only {crossings} crossings");
}
