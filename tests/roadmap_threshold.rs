//! Re-pruning at another T from the stored clearance brackets gives exactly the keep mask of
//! a fresh build at that T, and solves only the edges whose bracket contains T.

use fivebar::model::Design;
use fivebar::progress::Control;
use fivebar::roadmap::Roadmap;
use fivebar::roadmap::build::{BuildOptions, build_roadmap};
use fivebar::roadmap::prune::rethreshold;

fn cached(design: &Design, eps: f64, t: f64) -> (Roadmap, fivebar::roadmap::prune::EdgeStats) {
    let opts = BuildOptions {
        epsilon: Some(eps),
        threshold: Some(t),
        ..BuildOptions::default()
    };
    let (roadmap, report) = build_roadmap(design, &opts, &mut |_| {}).unwrap();
    (roadmap, report.edge_stats)
}

#[test]
fn changing_t_reuses_the_brackets_and_matches_a_fresh_build() {
    let design = Design::builtin("case2").unwrap();
    let (t1, t2) = (0.15, 0.3);
    let (r1, s1) = cached(&design, 0.45, t1);
    // Every edge was decided: as crossing I, by node bounds, by the accelerated brackets, by
    // exact end points or by an interior solve.
    assert_eq!(
        s1.crossing_i
            + s1.kept_by_bound
            + s1.pruned_by_bound
            + s1.kept_by_accel
            + s1.pruned_by_accel
            + s1.decided_by_exact_ends
            + s1.solved,
        s1.edges,
        "{s1:?}"
    );
    assert_eq!(s1.undecided_pruned, 0, "no solve failed for good: {s1:?}");
    assert_eq!(
        s1.inconsistent_brackets, 0,
        "node bounds and accelerated brackets disagree"
    );
    assert!(
        s1.kept_by_accel + s1.pruned_by_accel > 0,
        "the brackets did some work: {s1:?}"
    );
    // Brackets are ordered, exact where solved.
    assert!(
        r1.edge_clearance()
            .lo
            .iter()
            .zip(&r1.edge_clearance().hi)
            .all(|(l, h)| l <= h)
    );
    let (_, undecided) = rethreshold(r1.edge_clearance(), t2);
    let (r2, solved) = r1
        .with_threshold(&design, t2, &BuildOptions::default(), &Control::default())
        .unwrap();
    // The exact solves are a small part of the edges whose stored bracket contains T2 (most
    // are settled by the accelerated bracket), and of all edges.
    assert!(
        solved <= undecided.len() && solved < r1.keep().len() / 20,
        "{solved} exact solves for {} undecided of {} edges",
        undecided.len(),
        r1.keep().len()
    );
    println!(
        "T = {t1}: {s1:?}; re-pruning at T = {t2}: {solved} exact solves, {} edges",
        r1.keep().len()
    );
    let (fresh, _) = cached(&design, 0.45, t2);
    assert_eq!(fresh.graph().nodes, r2.graph().nodes, "same sample");
    let differ = fresh
        .keep()
        .iter()
        .zip(r2.keep())
        .filter(|(a, b)| a != b)
        .count();
    assert_eq!(differ, 0, "{differ} edges decided differently");
    // And T ≤ 0 keeps everything without any solve.
    let (keep0, und0) = rethreshold(r1.edge_clearance(), 0.0);
    assert!(keep0.iter().all(|&k| k) && und0.is_empty());
}
