//! The five-bar's distance-to-I problems: generic critical-point counts (24 from a point, 36
//! from a line), their independent check by a multihomogeneous homotopy, the paper's Bézout
//! count, degenerate designs, parameter homotopies to many points of C, and the minimum
//! distance against brute force over a dense sample of I.

mod common;

use common::{Rng, random_design};
use fivebar::model::{Design, DesignParams};
use fivebar::nag::critical::{
    DistanceKind, DistanceSolver, distance_polys, paper_fritz_john_system, witness_points,
};
use fivebar::nag::multihom::{bezout_number, multidegrees, solve_multihomogeneous};
use fivebar::nag::{Parallelism, SolveOptions};
use fivebar::poly::Poly;
use fivebar::roadmap::clearance::configuration_spread;

/// F1..F4 and g, canonical frame: the equations of I.
fn i_equations(d: &Design) -> Vec<Poly> {
    let s = d.system();
    let mut e = s.f.to_vec();
    e.push(s.g.clone());
    e
}

fn solvers(d: &Design) -> (DistanceSolver, DistanceSolver) {
    solvers_expecting(d, Some(24), Some(36))
}

/// The two generic solvers; `None` lets monodromy run until it saturates instead of stopping
/// at the count it is told (so the count it reaches is its own finding).
fn solvers_expecting(
    d: &Design,
    endpoint: Option<usize>,
    line: Option<usize>,
) -> (DistanceSolver, DistanceSolver) {
    let eqs = i_equations(d);
    let o = SolveOptions::default();
    let ep = DistanceSolver::new(
        &eqs,
        DistanceKind::Endpoint,
        endpoint,
        1,
        &o,
        Parallelism::Rayon,
    )
    .expect("endpoint solver");
    let ln = DistanceSolver::new(&eqs, DistanceKind::Line, line, 2, &o, Parallelism::Rayon)
        .expect("line solver");
    (ep, ln)
}

/// A dense sample of I (canonical frame): the sampler's walk along C, D, F collinear from
/// `per_angle` values of φ and of ψ, stretched and folded dyad (closed-form geometry, no
/// homotopy involved).
fn sample_i(d: &Design, per_angle: usize) -> Vec<[f64; 6]> {
    fivebar::manifold::sample::input_singularity_points(d, per_angle, 0.0)
        .iter()
        .map(|z| d.frame().z_to_canonical(z))
        .collect()
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

#[test]
fn generic_counts_are_24_from_a_point_and_36_from_a_line() {
    let mut rng = Rng::new(77);
    let mut designs = common::test_designs(1, 0);
    designs.push(random_design(&mut rng));
    designs.push(random_design(&mut rng));
    for d in &designs {
        // Not told the counts: monodromy saturates, so a spurious or a lost solution would
        // show as 23, 25, 35 or 37 (the stop at a known count could not see a spurious one).
        let (ep, ln) = solvers_expecting(d, None, None);
        println!(
            "{}: endpoint {} ({} loops, {} of {} segments lost), line {} ({} loops, {} of {} lost)",
            d.name(),
            ep.n_paths(),
            ep.generic().loops,
            ep.generic().paths_lost,
            ep.generic().paths_tracked,
            ln.n_paths(),
            ln.generic().loops,
            ln.generic().paths_lost,
            ln.generic().paths_tracked
        );
        assert_eq!(ep.n_paths(), 24, "{}", d.name());
        assert_eq!(ln.n_paths(), 36, "{}", d.name());
        // I has degree 12 (two degree-6 curves): a witness set has 12 points.
        let scaled: Vec<Poly> = i_equations(d)
            .iter()
            .map(|f| f.scale(1.0 / f.max_abs_coeff()))
            .collect();
        let w = witness_points(
            &scaled,
            &mut fivebar::nag::Rng::new(3),
            &SolveOptions::default(),
        );
        assert_eq!(w.len(), 12, "{}: deg I", d.name());
    }
}

#[test]
fn the_papers_fritz_john_system_has_bezout_number_1152() {
    let d = Design::builtin("case1").unwrap();
    let eqs = i_equations(&d);
    let c0 = [0.1, 0.8, 0.6, 0.8, -0.6, 0.8];
    let c1 = [0.2, 0.7, 0.8, 0.6, -0.8, 0.6];
    let j = paper_fritz_john_system(&eqs, &c0, &c1);
    assert_eq!(j.len(), 14);
    let groups = vec![(0..7).collect::<Vec<_>>(), (7..14).collect::<Vec<_>>()];
    let degrees = multidegrees(&j, &groups);
    assert_eq!(bezout_number(&degrees, &[7, 7]), 1152);
}

#[test]
fn multihomogeneous_solve_confirms_the_parameter_homotopy() {
    // One real target, solved twice independently: by the 2-homogeneous homotopy (groups w and
    // λ, Bézout 192) from scratch, and by the 24-path parameter homotopy. Same critical points.
    let d = Design::builtin("case1").unwrap();
    let (ep, _) = solvers(&d);
    let cfg = d.forward_kinematics(1.0, 2.0).unwrap()[1].config;
    let c = d.frame().z_to_canonical(&cfg.z);
    let eqs = i_equations(&d);
    let polys = distance_polys(&eqs, DistanceKind::Endpoint, &c);
    let groups = vec![(0..6).collect::<Vec<_>>(), (6..11).collect::<Vec<_>>()];
    assert_eq!(bezout_number(&multidegrees(&polys, &groups), &[6, 5]), 192);
    let mh = solve_multihomogeneous(
        &polys,
        &groups,
        11,
        &SolveOptions::default(),
        Parallelism::Rayon,
    );
    let counts = mh.counts();
    println!("multihomogeneous: {counts:?}");
    assert_eq!(counts.paths, 192);
    assert_eq!(counts.nonsingular, 24, "{counts:?}");
    let ph = ep.solve(&c, Parallelism::Sequential);
    assert_eq!(ph.counts.nonsingular, 24);
    // Same w's (λ differ by the solver's equation scaling).
    let w_mh: Vec<Vec<_>> = mh
        .nonsingular_solutions()
        .iter()
        .map(|x| x[..6].to_vec())
        .collect();
    for p in ph.result.paths.iter().filter(|p| p.is_nonsingular()) {
        let w = &p.solution.as_ref().unwrap()[..6];
        let best = w_mh
            .iter()
            .map(|v| {
                v.iter()
                    .zip(w)
                    .map(|(a, b)| (a - b).norm())
                    .fold(0.0, f64::max)
            })
            .fold(f64::INFINITY, f64::min);
        assert!(
            best < 1e-8,
            "critical point not found by the multihomogeneous solve: {best:e}"
        );
    }
}

#[test]
fn equal_distal_links_change_the_counts() {
    // l2 = l4: the folded dyad closes only with C = D, which happens at two input pairs, each
    // with F free on a circle: I = the degree-6 stretched curve + two circles (degree 2 each),
    // degree 10, and the point count drops to 12 + 2 + 2 = 16. Found by monodromy, confirmed
    // by the multihomogeneous homotopy.
    let base = *Design::builtin("case1").unwrap().params();
    let d = Design::new(
        "equal-distal",
        DesignParams {
            l4: base.l2,
            ..base
        },
    )
    .unwrap();
    let eqs = i_equations(&d);
    let scaled: Vec<Poly> = eqs
        .iter()
        .map(|f| f.scale(1.0 / f.max_abs_coeff()))
        .collect();
    let w = witness_points(
        &scaled,
        &mut fivebar::nag::Rng::new(3),
        &SolveOptions::default(),
    );
    assert_eq!(w.len(), 10, "deg I");
    let (ep, ln) = solvers(&d);
    println!(
        "equal distal links: endpoint {}, line {}",
        ep.n_paths(),
        ln.n_paths()
    );
    assert_eq!(ep.n_paths(), 16);
    let cfg = d.forward_kinematics(0.9, 2.1).unwrap()[0].config;
    let c = d.frame().z_to_canonical(&cfg.z);
    let polys = distance_polys(&eqs, DistanceKind::Endpoint, &c);
    let groups = vec![(0..6).collect::<Vec<_>>(), (6..11).collect::<Vec<_>>()];
    let mh = solve_multihomogeneous(
        &polys,
        &groups,
        5,
        &SolveOptions::default(),
        Parallelism::Rayon,
    );
    assert_eq!(mh.counts().nonsingular, 16, "{:?}", mh.counts());
    // Lines: 18 for the sextic and 4 for each circle.
    let mut lp = c.to_vec();
    lp.extend([0.5, -0.1, 0.3, 0.6, -0.2, 0.5].map(|v: f64| v / 1.0198039027185568));
    let polys = distance_polys(&eqs, DistanceKind::Line, &lp);
    let groups = vec![
        (0..6).chain([11]).collect::<Vec<_>>(),
        (6..11).collect::<Vec<_>>(),
    ];
    let mh = solve_multihomogeneous(
        &polys,
        &groups,
        6,
        &SolveOptions::default(),
        Parallelism::Rayon,
    );
    println!(
        "equal distal links, line, multihomogeneous: {:?}",
        mh.counts()
    );
    assert_eq!(mh.counts().nonsingular, 26, "{:?}", mh.counts());
    assert_eq!(ln.n_paths(), 26);
}

#[test]
fn parameter_homotopy_recovers_the_full_count_at_points_of_c() {
    for name in ["case1", "case2"] {
        let d = Design::builtin(name).unwrap();
        let (ep, _) = solvers(&d);
        let mut rng = Rng::new(13);
        let mut targets = 0;
        let mut total_failed = 0;
        while targets < 150 {
            let (phi, psi) = (rng.uniform(-3.2, 3.2), rng.uniform(-3.2, 3.2));
            let Ok(sols) = d.forward_kinematics(phi, psi) else {
                continue;
            };
            for s in sols {
                let c = d.frame().z_to_canonical(&s.config.z);
                let r = ep.solve(&c, Parallelism::Sequential);
                total_failed += r.counts.failed;
                assert_eq!(r.counts.nonsingular, 24, "{name} at {c:?}: {:?}", r.counts);
                // Every real critical point lies on I.
                for rc in &r.real {
                    let w: [f64; 6] = rc.w.clone().try_into().unwrap();
                    let res = d.system().relative_residual(&w);
                    assert!(res < 1e-9, "critical point off C: {res:e}");
                }
                targets += 1;
            }
        }
        assert_eq!(total_failed, 0, "{name}: failed paths");
    }
}

#[test]
fn minimum_distance_matches_brute_force_over_dense_i() {
    for name in ["case1", "case2"] {
        let d = Design::builtin(name).unwrap();
        let (ep, ln) = solvers(&d);
        let samples = sample_i(&d, 40_000);
        // Spacing of the sample: the brute-force minimum exceeds the true one by at most about
        // half the largest gap between neighbouring samples.
        let tol = 2e-4;
        let mut rng = Rng::new(99);
        let mut checked = 0;
        while checked < 12 {
            let (phi, psi) = (rng.uniform(-3.2, 3.2), rng.uniform(-3.2, 3.2));
            let Ok(sols) = d.forward_kinematics(phi, psi) else {
                continue;
            };
            let c = d.frame().z_to_canonical(&sols[0].config.z);
            let brute = samples
                .iter()
                .map(|s| dist(s, &c))
                .fold(f64::INFINITY, f64::min);
            let r = ep.solve(&c, Parallelism::Sequential);
            let best = r
                .min_distance(None)
                .expect("a real critical point")
                .distance;
            assert!(
                best <= brute + 1e-9,
                "{name}: HC {best} above brute force {brute}"
            );
            assert!(
                brute - best <= tol,
                "{name}: HC {best} vs brute force {brute}"
            );

            // A short segment from here: interior minimum against brute force along it.
            let Ok(sols2) = d.forward_kinematics(phi + 0.05, psi - 0.04) else {
                continue;
            };
            let c1 = d.frame().z_to_canonical(&sols2[0].config.z);
            let (seg, len) = ln.solve_segment(&c, &c1, Parallelism::Sequential);
            assert_eq!(seg.counts.nonsingular, 36, "{:?}", seg.counts);
            let interior = seg.min_distance(Some((0.0, len))).map(|r| r.distance);
            let r1 = ep.solve(&c1, Parallelism::Sequential);
            let end1 = r1.min_distance(None).unwrap().distance;
            let hc_segment = interior.unwrap_or(f64::INFINITY).min(best).min(end1);
            let brute_segment = (0..=200)
                .map(|k| {
                    let t = k as f64 / 200.0;
                    let p: Vec<f64> = c.iter().zip(&c1).map(|(a, b)| a + t * (b - a)).collect();
                    samples
                        .iter()
                        .map(|s| dist(s, &p))
                        .fold(f64::INFINITY, f64::min)
                })
                .fold(f64::INFINITY, f64::min);
            assert!(
                hc_segment <= brute_segment + 1e-9,
                "{name}: segment {hc_segment} > {brute_segment}"
            );
            assert!(
                brute_segment - hc_segment <= tol + len / 200.0,
                "{name}: segment {hc_segment} vs {brute_segment}"
            );
            checked += 1;
        }
    }
}

#[test]
fn distance_solves_are_identical_sequential_and_parallel() {
    let d = Design::builtin("case2").unwrap();
    let (ep, _) = solvers(&d);
    let c = d
        .frame()
        .z_to_canonical(&d.forward_kinematics(0.3, 1.1).unwrap()[0].config.z);
    let a = ep.solve(&c, Parallelism::Sequential);
    let b = ep.solve(&c, Parallelism::Threads(2));
    assert_eq!(a.result, b.result);
}

#[test]
fn random_designs_have_24_and_36_finite_solutions_at_every_sampled_target() {
    // Property test of the tracker (Padé predictor, affine charts with the projective
    // re-track): every sampled configuration of a random design has 24 distinct finite
    // critical points, every sampled segment 36, and no path fails — from the generic start and from the hub
    // the clearance solver moves it to, which must also agree on the nearest critical
    // distance (two different homotopies to the same critical points).
    let mut rng = Rng::new(2026);
    let mut designs = 0;
    while designs < 3 {
        let d = random_design(&mut rng);
        let (ep_generic, ln_generic) = solvers(&d);
        assert_eq!(
            (ep_generic.n_paths(), ln_generic.n_paths()),
            (24, 36),
            "{}",
            d.name()
        );
        designs += 1;
        let spread = configuration_spread(&d).expect("reachable inputs");
        let ep_hub = ep_generic.with_hub(&spread, 5).expect("end-point hub");
        let ln_hub = ln_generic.with_hub(&spread, 6).expect("line hub");
        assert!(ep_hub.starts_at_hub() && ln_hub.starts_at_hub());
        let nearest = |r: &fivebar::nag::critical::CriticalPoints, range| {
            r.min_distance(range).map(|c| c.distance)
        };
        let agree = |a: Option<f64>, b: Option<f64>| match (a, b) {
            (Some(a), Some(b)) => (a - b).abs() <= 1e-9 * (1.0 + a),
            (None, None) => true,
            _ => false,
        };
        let (mut points, mut segments) = (0, 0);
        let mut tries = 0;
        while (points < 40 || segments < 12) && tries < 5000 {
            tries += 1;
            let (phi, psi) = (rng.uniform(-3.2, 3.2), rng.uniform(-3.2, 3.2));
            let Ok(sols) = d.forward_kinematics(phi, psi) else {
                continue;
            };
            let c = d.frame().z_to_canonical(&sols[0].config.z);
            let mut minima = Vec::new();
            for ep in [&ep_generic, &ep_hub] {
                let r = ep.solve(&c, Parallelism::Sequential);
                assert_eq!(r.counts.failed, 0, "{}: {:?}", d.name(), r.counts);
                assert_eq!(r.counts.finite, 24, "{} at {c:?}: {:?}", d.name(), r.counts);
                assert_eq!(r.result.distinct_finite(), 24, "{} at {c:?}", d.name());
                minima.push(nearest(&r, None));
            }
            assert!(
                agree(minima[0], minima[1]),
                "{} at {c:?}: {minima:?}",
                d.name()
            );
            points += 1;
            if segments < 12
                && let Ok(sols2) = d.forward_kinematics(phi + 0.04, psi - 0.03)
            {
                let c1 = d.frame().z_to_canonical(&sols2[0].config.z);
                let mut minima = Vec::new();
                for ln in [&ln_generic, &ln_hub] {
                    let (seg, len) = ln.solve_segment(&c, &c1, Parallelism::Sequential);
                    assert_eq!(seg.counts.failed, 0, "{}: {:?}", d.name(), seg.counts);
                    assert_eq!(seg.counts.finite, 36, "{}: {:?}", d.name(), seg.counts);
                    assert_eq!(seg.result.distinct_finite(), 36, "{}", d.name());
                    minima.push(nearest(&seg, Some((0.0, len))));
                }
                assert!(agree(minima[0], minima[1]), "{}: {minima:?}", d.name());
                segments += 1;
            }
        }
        assert!(
            points >= 40 && segments >= 12,
            "{}: too few targets",
            d.name()
        );
    }
}

/// The solve of one bench-style segment (the bench's neighbour: φ + 0.03, ψ − 0.02).
fn bench_segment(design: &str, phi: f64, psi: f64) -> fivebar::nag::critical::CriticalPoints {
    use fivebar::roadmap::clearance::ClearanceSolver;
    let d = Design::builtin(design).unwrap();
    let solver = ClearanceSolver::new(&d, 1, &SolveOptions::default()).unwrap();
    let a = d.forward_kinematics(phi, psi).unwrap()[0].config;
    let b = d.forward_kinematics(phi + 0.03, psi - 0.02).unwrap()[0].config;
    let frame = d.frame();
    solver
        .line_solver()
        .solve_segment(
            &frame.z_to_canonical(&a.z),
            &frame.z_to_canonical(&b.z),
            Parallelism::Sequential,
        )
        .0
}

/// A Case 2 segment (found by `fivebar bench nag`'s targets) whose line system has very
/// large finite critical points (|x| ~ 10³–10⁴ in the affine chart, condition ~10⁸–10⁹).
/// Session 10: the affine track ended them as winding-1 endgame estimates and the projective
/// re-track called two of them infinite (34 finite). Now the affine tracks reach t = 0, their
/// end points are refined in the chart from there, where double precision leaves them
/// ill-conditioned, and the double-double refinement (`nag/critical/polish.rs`) makes them
/// what they are: nonsingular, κ far above double precision's 1e10 bound's reach (≥ 1e7),
/// residual at the double-double floor. 36 finite and nonsingular, pairwise distinct (a point
/// refined onto another path's would show as a duplicate).
#[test]
fn large_finite_critical_points_of_a_segment_are_kept() {
    let seg = bench_segment("case2", -1.235011, -1.278532);
    assert_eq!(seg.counts.failed, 0, "{:?}", seg.counts);
    assert_eq!(seg.counts.finite, 36, "{:?}", seg.counts);
    assert_eq!(seg.counts.nonsingular, 36, "{:?}", seg.counts);
    let options = SolveOptions::default();
    let polished = seg
        .result
        .paths
        .iter()
        .filter(|p| p.retracked && p.condition > 1e7 && p.residual < 1e-20)
        .count();
    assert!(polished >= 1, "{:?}", seg.counts);
    let mut distinct = fivebar::nag::point_set::PointSet::new();
    for p in &seg.result.paths {
        distinct.insert(p.solution.clone().unwrap(), options.same_point_tol);
    }
    assert_eq!(distinct.len(), 36);
}

/// A solution's class does not depend on the route its path took. The same 300 bench-style
/// segments of each design are solved from two generic starts (seeds 1 and 2: other start
/// parameters, so other paths): every segment has 36 nonsingular interior solutions from both,
/// and the classes add up to the paths. Before the double-double refinement of the end points
/// double precision left singular (`nag/critical/polish.rs`), 2 (Case 1) and 8 (Case 2) of
/// these segments had different counts from the two seeds (35, 34 or 32 nonsingular: large
/// ill-conditioned solutions, κ ~ 10⁷–10⁹, whose double-precision Newton stalled above the
/// acceptance tolerance or not, depending on where the path arrived).
#[test]
fn a_solutions_class_does_not_depend_on_the_route_its_path_took() {
    use fivebar::roadmap::clearance::ClearanceSolver;
    let options = SolveOptions::default();
    for (k, name) in ["case1", "case2"].into_iter().enumerate() {
        let d = Design::builtin(name).unwrap();
        let seeds = [1, 2].map(|seed| ClearanceSolver::new(&d, seed, &options).unwrap());
        let frame = d.frame();
        // The bench's targets (`fivebar bench nag`): seeded inputs, a neighbour each.
        let mut rng = fivebar::nag::Rng::new(11 + k as u64);
        let mut segments = 0;
        while segments < 300 {
            let phi = std::f64::consts::PI * (2.0 * rng.uniform() - 1.0);
            let psi = std::f64::consts::PI * (2.0 * rng.uniform() - 1.0);
            let (Ok(a), Ok(b)) = (
                d.forward_kinematics(phi, psi),
                d.forward_kinematics(phi + 0.03, psi - 0.02),
            ) else {
                continue;
            };
            segments += 1;
            let (a, b) = (
                frame.z_to_canonical(&a[0].config.z),
                frame.z_to_canonical(&b[0].config.z),
            );
            let counts = seeds.each_ref().map(|s| {
                s.line_solver()
                    .solve_segment(&a, &b, Parallelism::Sequential)
                    .0
                    .counts
            });
            for c in &counts {
                assert_eq!(
                    c.nonsingular + c.singular + c.at_infinity + c.failed,
                    c.paths,
                    "{name} segment {segments}: {c:?}"
                );
                assert_eq!(
                    c.nonsingular, 36,
                    "{name} segment {segments} ({phi}, {psi}): {c:?}"
                );
            }
            assert_eq!(
                (counts[0].nonsingular, counts[0].singular, counts[0].real),
                (counts[1].nonsingular, counts[1].singular, counts[1].real),
                "{name} segment {segments} ({phi}, {psi}): seeds 1 and 2 differ"
            );
        }
    }
}

/// Bench segments on which a path ended on another path's solution (found by checking every
/// bench segment's solutions for distinctness; 84 of 2000 before `separate_duplicates`), one
/// with two such groups. The re-track of the groups' members does not separate them all (it
/// lands on the same solutions again), and the second solve from the generic start supplies
/// the missing ones.
/// Four independent solves (other generic start parameters, both charts) find the same 36
/// distinct points on each. Before the fix each reported 36 finite with 1–2 of them copies.
#[test]
fn paths_that_end_on_another_paths_solution_are_separated() {
    for (design, phi, psi) in [
        ("case1", -2.998898, -2.565487),
        ("case1", 2.846288, -2.533667),
        ("case2", 2.511531, -2.731750),
    ] {
        let seg = bench_segment(design, phi, psi);
        assert_eq!(
            seg.counts.failed, 0,
            "{design} {phi} {psi}: {:?}",
            seg.counts
        );
        assert_eq!(
            seg.counts.finite, 36,
            "{design} {phi} {psi}: {:?}",
            seg.counts
        );
        assert_eq!(seg.result.distinct_finite(), 36, "{design} {phi} {psi}");
    }
}

/// The session-10 segment (Case 1, (φ, ψ) = (−2.864532, −3.131516)), near parameters where
/// four critical points are at infinity: those four (two conjugate pairs at |w| ≈ 3.0·10⁴
/// and 3.3·10⁴, κ ≈ 2–4·10¹⁰) are beyond double precision — four paths end on other paths'
/// solutions however they are tracked in double, and no double-precision route found more
/// than 33 — and the double-double track of the groups' members (`nag/precise.rs`) reaches
/// all four: 36 distinct, nothing failed, the four with residuals at the double-double floor
/// and κ above double precision's bound (1e10) but below double-double's
/// (`PRECISE_SINGULAR_CONDITION` = 1e15), so nonsingular. Fails without the double-double
/// track (32 distinct, four `Duplicate`).
#[test]
fn a_segment_near_solutions_at_infinity_gets_all_36_in_double_double() {
    use fivebar::nag::PathStatus;
    let seg = bench_segment("case1", -2.864532, -3.131516);
    let c = seg.counts;
    assert_eq!(c.failed, 0, "{c:?}");
    assert_eq!(seg.result.distinct_finite(), 36, "{c:?}");
    assert_eq!(c.nonsingular, 36, "{c:?}");
    let huge: Vec<_> = seg
        .result
        .paths
        .iter()
        .filter(|p| {
            p.finite_solution()
                .is_some_and(|x| x[..6].iter().any(|v| v.norm() > 1e4))
        })
        .collect();
    assert_eq!(huge.len(), 4, "{c:?}");
    for p in huge {
        assert_eq!(p.status, PathStatus::Nonsingular, "{p:?}");
        assert!(p.condition > 1e10 && p.residual < 1e-25, "{p:?}");
        assert!(!p.is_real(1e-8), "{p:?}");
    }
}

/// A bench segment (Case 1, (φ, ψ) = (−2.348464, −2.293065)) whose solve ends one short of
/// 36 distinct after the separation of duplicates: the missing critical point is the
/// conjugate of an ill-conditioned one it has (|w| ≈ 1.7·10³, κ ≈ 6·10⁷), and the target is
/// real, so conjugation restores it (`nag/critical/conjugates.rs`). Fails without that: 35
/// distinct and one `Duplicate` path.
#[test]
fn a_solution_missing_beside_its_conjugate_is_restored() {
    let seg = bench_segment("case1", -2.348464, -2.293065);
    let c = seg.counts;
    assert_eq!(c.failed, 0, "{c:?}");
    assert_eq!(c.finite, 36, "{c:?}");
    assert_eq!(seg.result.distinct_finite(), 36, "{c:?}");
}

/// The clearance solvers report the generic counts they reached (`build`'s report prints
/// them, with a warning when short): 24 and 36 for Case 1, fewer end-point critical points
/// (16) for a design with equal distal links.
#[test]
fn clearance_solvers_report_their_generic_counts() {
    use fivebar::roadmap::clearance::{
        ClearanceSolver, GENERIC_ENDPOINT_PATHS, GENERIC_SEGMENT_PATHS,
    };
    let options = SolveOptions::default();
    let case1 = Design::builtin("case1").unwrap();
    let solver = ClearanceSolver::new(&case1, 1, &options).unwrap();
    assert_eq!(
        solver.generic_counts(),
        [GENERIC_ENDPOINT_PATHS, GENERIC_SEGMENT_PATHS]
    );
    let base = *case1.params();
    let degenerate = Design::new(
        "equal-distal",
        DesignParams {
            l4: base.l2,
            ..base
        },
    )
    .unwrap();
    let counts = ClearanceSolver::new(&degenerate, 1, &options)
        .unwrap()
        .generic_counts();
    assert_eq!(counts[0], 16, "{counts:?}");
    assert!(counts[1] < GENERIC_SEGMENT_PATHS, "{counts:?}");
}

/// Monodromy can saturate short of the generic counts from one seed (over 16 random designs,
/// seed 1 gave design 10's end-point solve 23 of 24 and seed 2 design 15's line solve 34 of
/// 36, with no path lost); given the count it expects, `DistanceSolver::new` repeats such a
/// solve from other seeds. Every one of the 16 reaches 24 and 36. Fails without the retry.
#[test]
fn generic_solves_of_random_designs_reach_24_and_36() {
    let mut rng = Rng::new(2026);
    for i in 0..16 {
        let d = random_design(&mut rng);
        let (ep, ln) = solvers(&d);
        assert_eq!((ep.n_paths(), ln.n_paths()), (24, 36), "random design {i}");
    }
}
