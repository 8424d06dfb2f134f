//! The library's `Parallelism` argument: a roadmap built one thread at a time, on a dedicated
//! pool of two, and on the global pool is the same roadmap, bit for bit (the work is split
//! differently; every result is computed from its own inputs and seed), and a pool of no
//! threads is refused before any work.

use fivebar::model::Design;
use fivebar::nag::Parallelism;
use fivebar::roadmap::build::{BuildError, BuildOptions, build_roadmap};

#[test]
fn the_roadmap_does_not_depend_on_the_threads() {
    let design = Design::builtin("case2").unwrap();
    let build = |parallelism| {
        let options = BuildOptions {
            epsilon: Some(0.5),
            threshold: Some(0.08),
            parallelism,
            ..BuildOptions::default()
        };
        build_roadmap(&design, &options, &mut |_| {}).unwrap()
    };
    let (one, one_report) = build(Parallelism::Sequential);
    assert!(one.graph().nodes.len() > 100 && one.keep().iter().any(|k| !k));
    for par in [Parallelism::Threads(2), Parallelism::Rayon] {
        let (other, other_report) = build(par);
        assert_eq!(one.graph().nodes, other.graph().nodes, "{par:?}");
        assert_eq!(one.keep(), other.keep(), "{par:?}");
        assert_eq!(one.node_clearance(), other.node_clearance(), "{par:?}");
        assert_eq!(one.edge_clearance(), other.edge_clearance(), "{par:?}");
        assert_eq!(one.crosses_output(), other.crosses_output(), "{par:?}");
        assert_eq!(one_report.input_modes, other_report.input_modes, "{par:?}");
    }
}

#[test]
fn a_pool_of_no_threads_is_refused() {
    let design = Design::builtin("case2").unwrap();
    let options = BuildOptions {
        parallelism: Parallelism::Threads(0),
        ..BuildOptions::default()
    };
    let Err(e) = build_roadmap(&design, &options, &mut |_| {}) else {
        panic!("a pool of no threads was accepted");
    };
    assert!(
        matches!(&e, BuildError::InvalidOption(why) if why.contains("at least one thread")),
        "{e}"
    );
}
