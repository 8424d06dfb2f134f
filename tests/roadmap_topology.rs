//! The roadmap's modes are the exact topology of C ∖ I (and of C minus the output
//! singularities), mode for mode, on both paper designs at a coarse ε; no kept edge joins the
//! two assembly branches; the paper's plain radius graph, for contrast, does join them.
//!
//! The exact modes come from `fivebar topology`'s grid ([`fivebar::roadmap::topology`]), an
//! independent computation: cells of the (φ, ψ) torus by FK, glued along I, sized by area on C.

use fivebar::model::Design;
use fivebar::roadmap::build::{BuildOptions, BuildReport, ThresholdRule, build_roadmap};
use fivebar::roadmap::mode_check::ModeCheck;

fn build(name: &str, eps: f64, threshold: Option<f64>, follow_c: bool) -> BuildReport {
    build_with_rule(name, eps, threshold, follow_c, ThresholdRule::default())
}

fn build_with_rule(
    name: &str,
    eps: f64,
    threshold: Option<f64>,
    follow_c: bool,
    threshold_rule: ThresholdRule,
) -> BuildReport {
    let design = Design::builtin(name).unwrap();
    let opts = BuildOptions {
        epsilon: Some(eps),
        threshold,
        follow_c,
        threshold_rule,
        ..BuildOptions::default()
    };
    build_roadmap(&design, &opts, &mut |_| {}).unwrap().1
}

/// Counts agree mode for mode, and every mode's nodes lie in its exact mode (nodes within a
/// grid cell of a singular curve are left out of that vote) except a fraction `stray`.
fn assert_matches(name: &str, kind: &str, m: &ModeCheck, stray: f64) {
    assert!(
        m.matches,
        "{name} {kind}: {} exact, {} on the roadmap: {m:?}",
        m.exact, m.roadmap
    );
    for &(nodes, label, purity) in &m.modes {
        assert!(
            purity >= 1.0 - stray,
            "{name} {kind}: a mode of {nodes} nodes is only {purity} inside exact mode {label}"
        );
    }
}

#[test]
fn modes_equal_the_exact_topology_and_no_edge_joins_the_branches() {
    // ε near W/2 (the paper's resolution, the coarsest the method allows) and a thin kerf.
    for (name, eps, exact) in [("case1", 0.12, (2, 4, 8)), ("case2", 0.2, (2, 6, 9))] {
        let r = build(name, eps, Some(0.05), true);
        let s = r.off_c_chords_removed.expect("tube test on by default");
        println!(
            "{name}: {} nodes, {} of {} edges follow C; {s:?}; modes {}/{}/{}",
            r.nodes, r.edges, r.radius_graph_edges, r.input_modes, r.output_modes, r.io_modes
        );
        assert_eq!(r.kept_edges_joining_branches, 0, "{name}");
        assert!(
            s.removed_outside_tube > 0 && s.crossing_i_opposite_ends > 0,
            "{name}: {s:?}"
        );
        assert_eq!(s.removed_projection_failed, 0, "{name}");
        assert!(s.max_tube_distance_kept <= s.tube, "{name}");
        assert_eq!(
            (r.input_modes, r.output_modes, r.io_modes),
            exact,
            "{name}: {:?}",
            r.topology
        );
        let t = &r.topology;
        assert_eq!((t.input.exact, t.output.exact, t.io.exact), exact, "{name}");
        assert_matches(name, "input", &t.input, 0.0);
        assert_matches(name, "output", &t.output, 0.0);
        // At ε ≈ W/2 a few nodes (1.2 % of one mode of ~90 on Case 2, 0.9 % on Case 1) of an
        // input/output mode fall in a neighbouring exact one; at ε = 0.06 none do (below).
        assert_matches(name, "io", &t.io, 0.02);
        // The two input modes are the two sheets of C ∖ I, the assembly branches: every node
        // of a mode has one sign of g, and the two modes have opposite signs.
        let sheet = |b: &[usize; 2]| match (b[0] > 0, b[1] > 0) {
            (true, false) => 0,
            (false, true) => 1,
            _ => panic!("{name}: an input mode mixes the branches {b:?}"),
        };
        let (first, second) = (
            sheet(&r.input_mode_branches[0]),
            sheet(&r.input_mode_branches[1]),
        );
        assert_ne!(first, second, "{name}: {:?}", r.input_mode_branches);
    }
}

#[test]
fn at_t_equal_r_input_and_output_modes_still_match() {
    // The paper's T = r(ε) at ε = 0.06 ≈ W/4 (Case 1): the kerf is 0.31 wide and still leaves
    // every mode, io included, one to one.
    let r = build_with_rule("case1", 0.06, None, true, ThresholdRule::Radius);
    assert_eq!(r.threshold, r.radius, "the rule this test names: T = r(ε)");
    assert!(
        (r.threshold - 0.31).abs() < 0.01,
        "the kerf is {} wide",
        r.threshold
    );
    assert_eq!(r.kept_edges_joining_branches, 0);
    let t = &r.topology;
    assert_matches("case1", "input", &t.input, 0.0);
    assert_matches("case1", "output", &t.output, 0.0);
    assert_matches("case1", "io", &t.io, 0.0);
}

#[test]
fn the_papers_plain_radius_graph_joins_the_branches() {
    // Without the tube and sign tests, chords between the two sheets survive pruning at the
    // paper's T = r(ε) and merge what should be two input modes (or at least join them).
    let r = build_with_rule("case1", 0.12, None, false, ThresholdRule::Radius);
    assert_eq!(r.threshold, r.radius, "the rule this test names: T = r(ε)");
    assert!(r.off_c_chords_removed.is_none());
    assert!(
        r.kept_edges_joining_branches > 0,
        "expected off-C chords between the sheets: {:?}",
        r.input_mode_branches
    );
}
