//! Shortened paths on both paper designs, random pairs: they stay on C and continuous, are no
//! longer than the graph path, never come closer to I than T (every segment re-checked here by
//! an exact clearance solver set up from another seed than the shortener's), stay on one
//! assembly branch when avoiding (sign of g, an independent fact: every path from one branch
//! to the other crosses I), and are stationary for the discrete length where free.

use fivebar::model::{Config, Design};
use fivebar::nag::{Parallelism, SolveOptions};
use fivebar::progress::Control;
use fivebar::roadmap::build::{BuildOptions, build_roadmap};
use fivebar::roadmap::clearance::ClearanceSolver;
use fivebar::roadmap::plan::Planner;
use fivebar::roadmap::shorten::{ShortenOptions, Shortener};

/// An index below `n` from the shared SplitMix64 (the same draws as before it was shared).
fn below(rng: &mut fivebar::nag::rng::SplitMix64, n: usize) -> usize {
    (rng.next_u64() % n as u64) as usize
}

#[test]
fn shortened_paths_keep_t_stay_on_c_and_are_shorter_on_both_designs() {
    for (name, eps, pairs) in [("case1", 0.12, 3), ("case2", 0.2, 3)] {
        let design = Design::builtin(name).unwrap();
        let opts = BuildOptions {
            epsilon: Some(eps),
            ..BuildOptions::default()
        };
        let (b, report) = build_roadmap(&design, &opts, &mut |_| {}).unwrap();
        let b = std::sync::Arc::new(b);
        let t = report.threshold;
        let planner = Planner::new(&design, b.clone());
        let shortener = Shortener::new(&design, ShortenOptions::new(t)).unwrap();
        let free = Shortener::new(&design, ShortenOptions::new(0.0)).unwrap();
        let check = ClearanceSolver::new(&design, 7, &SolveOptions::default()).unwrap();
        let labels = &planner.input_modes().labels;
        let in_mode: Vec<usize> = (0..b.graph().nodes.len())
            .filter(|&i| labels[i] == Some(0))
            .collect();
        let mut rng = fivebar::nag::rng::SplitMix64::new(0x5407_2026);
        let mut tested = 0;
        let mut tries = 0;
        let sys = design.system();
        while tested < pairs {
            tries += 1;
            assert!(tries < 50, "{name}: no usable pairs");
            let (i, j) = (
                in_mode[below(&mut rng, in_mode.len())],
                in_mode[below(&mut rng, in_mode.len())],
            );
            let (s, g) = (
                Config {
                    z: b.graph().nodes[i],
                },
                Config {
                    z: b.graph().nodes[j],
                },
            );
            if s.distance(&g) < 0.5 {
                continue;
            }
            let p = planner
                .plan_shortened(&s, &g, true, &shortener, &Control::default())
                .unwrap();
            let sh = p.shortening.clone().unwrap();
            if sh.graph_segments_below_threshold > 0 {
                // The graph path itself dips below T between edges; its kept stretches are
                // not the shortener's to answer for.
                continue;
            }
            tested += 1;
            assert_eq!(p.path[0], s.z, "{name}: start moved");
            assert_eq!(*p.path.last().unwrap(), g.z, "{name}: goal moved");
            assert!(
                p.path_length <= p.path_length_graph + 1e-12,
                "{name}: {sh:?}"
            );
            assert!(!sh.fell_back_to_graph, "{name}: {sh:?}");
            let h = shortener.options().spacing;
            let branch = design.singularities(&s).input_cdf > 0.0;
            for z in &p.path {
                let c = Config { z: *z };
                assert!(design.relative_residual(&sys, &c) < 1e-9, "{name}: off C");
                assert_eq!(design.singularities(&c).input_cdf > 0.0, branch, "{name}");
            }
            for w in p.path.windows(2) {
                let d = Config { z: w[0] }.distance(&Config { z: w[1] });
                assert!(d <= 3.0 * h, "{name}: a jump of {d}");
            }
            // Every segment, exactly, by a solver from another seed.
            let mut min = f64::INFINITY;
            for w in p.path.windows(2) {
                let c = check.segment(&Config { z: w[0] }, &Config { z: w[1] }, Parallelism::Rayon);
                let failed = c.start.counts.failed + c.end.counts.failed + c.interior.failed;
                assert_eq!(failed, 0, "{name}: a clearance path failed");
                min = min.min(c.min_distance.unwrap_or(f64::INFINITY));
            }
            assert!(
                min >= t,
                "{name}: the shortened path comes within {min} < T = {t}"
            );
            let reported = sh.min_clearance.unwrap();
            assert!(
                (reported - min).abs() <= 1e-6 * t,
                "{name}: reported {reported}, rechecked {min}"
            );
            // The least clearance is exact though not every interior was solved: the rest
            // were certified by the end points' bound (docs: shorten's exact check).
            assert_eq!(sh.segments_checked, p.path.len() - 1);
            assert!(
                (1..=sh.segments_checked).contains(&sh.segments_solved),
                "{name}: {sh:?}"
            );
            println!(
                "{name}: graph {:.4} → shortened {:.4} ({:.2} %), clearance {min:.4} ≥ T = {t:.4}, \
                 {} shortcuts, {} iterations, {} of {} interiors solved, {:.0} ms",
                p.path_length_graph,
                p.path_length,
                100.0 * (1.0 - p.path_length / p.path_length_graph),
                sh.shortcuts,
                sh.relax_iterations,
                sh.segments_solved,
                sh.segments_checked,
                sh.elapsed_ms
            );
            // Without avoidance: no longer than its graph path, on C, continuous.
            let q = planner
                .plan_shortened(&s, &g, false, &free, &Control::default())
                .unwrap();
            assert!(q.path_length <= q.path_length_graph + 1e-12, "{name}");
            assert!(q.shortening.unwrap().min_clearance.is_none());
            for z in &q.path {
                assert!(design.relative_residual(&sys, &Config { z: *z }) < 1e-9);
            }
        }
    }
}

/// A planner on the roadmap of `design` at `epsilon` (T given, or the default rule's) and the
/// unconstrained shortener.
fn planner_and_free_shortener(
    design: &Design,
    epsilon: f64,
    threshold: Option<f64>,
) -> (Planner, Shortener) {
    let (roadmap, _) = build_roadmap(
        design,
        &BuildOptions {
            epsilon: Some(epsilon),
            threshold,
            ..BuildOptions::default()
        },
        &mut |_| {},
    )
    .unwrap();
    let planner = Planner::new(design, std::sync::Arc::new(roadmap));
    let free = Shortener::new(design, ShortenOptions::new(0.0)).unwrap();
    (planner, free)
}

#[test]
fn a_shortener_for_the_wrong_threshold_is_refused() {
    let design = Design::builtin("case1").unwrap();
    let (planner, free) = planner_and_free_shortener(&design, 0.2, None);
    let b = planner.roadmap().clone();
    let (s, g) = (
        Config {
            z: b.graph().nodes[0],
        },
        Config {
            z: b.graph().nodes[1],
        },
    );
    let r = planner.plan_shortened(&s, &g, true, &free, &Control::default());
    assert!(
        matches!(
            r,
            Err(fivebar::roadmap::plan::PlanError::ShortenerThreshold { .. })
        ),
        "{r:?}"
    );
}

#[test]
fn the_case1_pair_differs_in_both_working_modes_and_its_paths_cross_both_singularities() {
    use fivebar::cases::ellipse_pair::ellipse_candidates;
    let design = Design::builtin("case1").unwrap();
    let r = ellipse_candidates(&design, 4.0, 60).unwrap();
    let c = &r.candidates[r.chosen];
    assert!(c.modes[0][0] != c.modes[1][0] && c.modes[0][1] != c.modes[1][1]);
    let (b, _) = build_roadmap(
        &design,
        &BuildOptions {
            epsilon: Some(0.12),
            ..BuildOptions::default()
        },
        &mut |_| {},
    )
    .unwrap();
    let b = std::sync::Arc::new(b);
    let planner = Planner::new(&design, b.clone());
    let free = Shortener::new(&design, ShortenOptions::new(0.0)).unwrap();
    let p = planner
        .plan_shortened(
            &c.configs[0],
            &c.configs[1],
            false,
            &free,
            &Control::default(),
        )
        .unwrap();
    // Both signs differ at the ends, so both singularities are crossed an odd number of times,
    // on the shortened path and on the graph path alike.
    for x in [&p.output_crossings, &p.output_crossings_graph] {
        assert!(x.acp % 2 == 1 && x.bdf % 2 == 1, "{x:?}");
        assert!(x.total >= 2);
    }
}

#[test]
fn from_inside_the_kerf_the_path_climbs_out_then_keeps_t() {
    use fivebar::cases::ellipse_pair::ellipse_candidates;
    // The Case 1 pair lies inside a kerf of T = 0.3 (its ends are 0.26 and 0.17 from I).
    let design = Design::builtin("case1").unwrap();
    let r = ellipse_candidates(&design, 4.0, 60).unwrap();
    let c = &r.candidates[r.chosen];
    let t = 0.3;
    let (b, _) = build_roadmap(
        &design,
        &BuildOptions {
            epsilon: Some(0.12),
            threshold: Some(t),
            ..BuildOptions::default()
        },
        &mut |_| {},
    )
    .unwrap();
    let b = std::sync::Arc::new(b);
    let planner = Planner::new(&design, b.clone());
    let shortener = Shortener::new(&design, ShortenOptions::new(t)).unwrap();
    let p = planner
        .plan_shortened(
            &c.configs[0],
            &c.configs[1],
            true,
            &shortener,
            &Control::default(),
        )
        .unwrap();
    let sh = p.shortening.clone().unwrap();
    assert!(sh.kerf_exit_points > 0, "{sh:?}");
    let check = ClearanceSolver::new(&design, 7, &SolveOptions::default()).unwrap();
    let point = |z: &[f64; 6]| {
        let c = check.point(&Config { z: *z }, Parallelism::Rayon);
        assert_eq!(c.counts.failed, 0);
        c.min_distance.unwrap()
    };
    let cl: Vec<f64> = p.path.iter().map(point).collect();
    assert!(
        cl[0] < t && cl[cl.len() - 1] < t,
        "the ends are inside the kerf"
    );
    let i0 = cl.iter().position(|&x| x >= t).unwrap();
    let i1 = cl.iter().rposition(|&x| x >= t).unwrap();
    // Climbs out and comes back down monotonically (steepest ascent of the clearance).
    for k in 0..i0 {
        assert!(cl[k + 1] > cl[k], "not climbing at {k}: {:?}", &cl[..=i0]);
    }
    for k in i1..cl.len() - 1 {
        assert!(cl[k + 1] < cl[k], "not descending at {k}");
    }
    // In between, every segment keeps T (exact).
    for w in p.path[i0..=i1].windows(2) {
        let s = check.segment(&Config { z: w[0] }, &Config { z: w[1] }, Parallelism::Rayon);
        assert!(s.min_distance.unwrap() >= t, "{:?}", s.min_distance);
    }
}

/// Regression (session 18): with the goal on an output singularity, the unconstrained
/// shortener returned paths longer than the graph path it started from (8.66 against 6.93 on
/// this roadmap, without a projection failure). A shortened path is never longer than its
/// input: every goal on both output-singularity curves, planned without avoidance.
#[test]
fn goals_on_output_singularities_are_never_lengthened() {
    let design = Design::builtin("case2").unwrap();
    let (planner, free) = planner_and_free_shortener(&design, 0.45, Some(0.1));
    let start = design.forward_kinematics(1.2, -0.5).unwrap()[0].config;
    let curves = design.singular_curves(360);
    let mut planned = 0;
    for line in curves.output_acp.iter().chain(&curves.output_bdf) {
        for goal in line.iter().step_by((line.len() / 12).max(1)) {
            let Ok(p) = planner.plan_shortened(&start, goal, false, &free, &Control::default())
            else {
                continue;
            };
            planned += 1;
            assert!(
                p.path_length <= p.path_length_graph * (1.0 + 1e-12),
                "goal {:?}: shortened {} > graph {}",
                goal.z,
                p.path_length,
                p.path_length_graph
            );
            assert_eq!(*p.path.last().unwrap(), goal.z);
        }
    }
    assert!(planned >= 20, "only {planned} goals planned");
}

/// The app's offer for an end point inside the kerf (`Shortener::leave_kerf`): the Case 1
/// pair's ends, 0.26 and 0.17 from I, moved out of a kerf of T = 0.3 by steepest ascent end
/// on C, on the same side of I (the ascent never crosses it), at least T + margin from I by
/// the exact clearance; with T = 0 there is no kerf and no offer.
#[test]
fn leave_kerf_moves_an_end_point_out_by_the_margin_asked() {
    use fivebar::cases::ellipse_pair::ellipse_candidates;
    let design = Design::builtin("case1").unwrap();
    let r = ellipse_candidates(&design, 4.0, 60).unwrap();
    let pair = &r.candidates[r.chosen].configs;
    let (t, margin) = (0.3, 0.05);
    let shortener = Shortener::new(&design, ShortenOptions::new(t)).unwrap();
    let check = ClearanceSolver::new(&design, 7, &SolveOptions::default()).unwrap();
    let clearance = |c: &Config| {
        let p = check.point(c, Parallelism::Rayon);
        assert_eq!(p.counts.failed, 0);
        p.min_distance.unwrap()
    };
    let sys = design.system();
    for c in pair {
        let before = clearance(c);
        assert!(before < t, "the pair's end is inside the kerf ({before})");
        let moved = Config {
            z: shortener
                .leave_kerf(&c.z, margin)
                .expect("the ascent reaches the goal"),
        };
        let after = clearance(&moved);
        assert!(after >= t + margin, "{before} → {after}");
        assert!(design.relative_residual(&sys, &moved) < 1e-9);
        let side = |c: &Config| design.singularities(c).input_cdf.signum();
        assert_eq!(side(c), side(&moved), "the ascent crossed I");
    }
    let free = Shortener::new(&design, ShortenOptions::new(0.0)).unwrap();
    assert!(free.leave_kerf(&pair[0].z, margin).is_none());
}
