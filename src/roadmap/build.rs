//! The whole pipeline for one design: W → ε → sample → radius graph → the chords that follow C
//! ([`super::chord_filter`], a departure from the paper) → node and edge clearances → pruning at T
//! → input, output and input/output modes → their check against the exact topology
//! ([`super::mode_check`]).

use std::time::Instant;

use serde::Serialize;

use crate::manifold::sample::epsilon_sample;
use crate::manifold::wfs::{WfsEstimate, estimate_wfs};
use crate::model::Design;

use crate::progress::Control;

pub use super::options::{
    BuildError, BuildOptions, DEFAULT_ACCEL_SPACING, DEFAULT_EPSILON_FACTOR,
    DEFAULT_MIN_MODE_FRACTION, DEFAULT_SEED, ThresholdRule,
};

use super::accel::AccelClearance;
use super::chord_filter::{
    ChordStats, ChordTest, EdgeFlags, output_flags_from_ends, remove_off_c_chords, signs_of,
};
use super::graph::{Components, RadiusGraph, radius_for_epsilon};
use super::mode_check::{TopologyCheck, check_topology};
use super::modes::{NodeModes, min_mode_size, node_modes};
use super::prune::{Brackets, EdgeStats, Solvers, node_brackets, settle_edges};
use super::roadmap::Roadmap;

/// Kept edges whose ends have opposite signs of g (different assembly branches).
pub fn edges_joining_branches(design: &Design, graph: &RadiusGraph, keep: &[bool]) -> usize {
    let branch: Vec<bool> = graph.nodes.iter().map(|z| signs_of(design, z).0).collect();
    graph
        .undirected_edges()
        .iter()
        .zip(keep)
        .filter(|((i, j, _), k)| **k && branch[*i as usize] != branch[*j as usize])
        .count()
}

fn mode_branches(design: &Design, graph: &RadiusGraph, input: &Components) -> Vec<[usize; 2]> {
    let k = input.sizes.len().min(8);
    let mut out = vec![[0usize; 2]; k + 1];
    for (z, l) in graph.nodes.iter().zip(&input.labels) {
        let b = usize::from(!signs_of(design, z).0);
        match l {
            Some(m) if (*m as usize) < k => out[*m as usize][b] += 1,
            Some(_) => {}
            None => out[k][b] += 1,
        }
    }
    out
}

/// Time per stage, milliseconds.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct StageTimes {
    /// wfs estimate (0 with a given ε).
    pub wfs_ms: f64,
    /// ε-sample.
    pub sample_ms: f64,
    /// Radius graph.
    pub graph_ms: f64,
    /// Tube and sign tests of the chords.
    pub chord_filter_ms: f64,
    /// Generic solves of the clearance homotopies.
    pub clearance_setup_ms: f64,
    /// Node clearances.
    pub node_clearance_ms: f64,
    /// Edge pruning.
    pub edge_clearance_ms: f64,
    /// Components.
    pub modes_ms: f64,
}

/// What a build produced (the `fivebar build --json` schema).
#[derive(Clone, Debug, Serialize)]
pub struct BuildReport {
    /// Design name.
    pub design: String,
    /// W (when estimated).
    pub w: Option<f64>,
    /// The wfs search.
    pub wfs: Option<WfsEstimate>,
    /// ε.
    pub epsilon: f64,
    /// r(ε).
    pub radius: f64,
    /// T.
    pub threshold: f64,
    /// Nodes of the radius graph.
    pub nodes: usize,
    /// Greedy subsampling radius ρ of the sample: its points are more than ρ apart, and
    /// the measured coverage (`fivebar sample --check`) is just under ε.
    pub sample_spacing: f64,
    /// Undirected edges of the radius graph.
    pub edges: usize,
    /// 2 · edges / nodes.
    pub mean_degree: f64,
    /// Edges removed at T (of `edges`, which follow C).
    pub edges_pruned: usize,
    /// Edges of the plain radius graph, before the chords that do not follow C were removed.
    pub radius_graph_edges: usize,
    /// The tube and sign tests ([`super::chord_filter`]); `None` when switched off.
    pub off_c_chords_removed: Option<ChordStats>,
    /// Bracket width δ of the accelerated clearance (0 when off). δ comes from the chords and
    /// turning of the sampled curve of I with the turning doubled: a heuristic bound, checked
    /// against the exact homotopies in tests, not a proof.
    pub accel_delta: f64,
    /// Whether `accel_delta` is a heuristic rather than a proved bound (it is).
    pub accel_delta_is_heuristic: bool,
    /// Nodes left without an edge after pruning (removed).
    pub isolated_nodes_removed: usize,
    /// Kept edges whose end points lie on different assembly branches (sign of g). On C the
    /// branches meet only at I, so such an edge is a chord through ambient space between two
    /// parts of C that are close in R⁶: it can merge input modes (see docs/roadmap.md).
    pub kept_edges_joining_branches: usize,
    /// Nodes on branch g > 0 and g < 0 in each input mode (largest first, up to 8), and among
    /// the isolated nodes (last entry).
    pub input_mode_branches: Vec<[usize; 2]>,
    /// How edge clearances were settled.
    pub edge_stats: EdgeStats,
    /// Smallest, median and largest node clearance (upper ends of the node brackets).
    pub node_clearance_min_median_max: [f64; 3],
    /// Failed paths in node clearances (after retries; the affected brackets start at 0).
    pub node_clearance_failures: usize,
    /// The generic counts of critical points the clearance solvers reached, [end point,
    /// line] ([`super::clearance::ClearanceSolver::generic_counts`]).
    pub generic_critical_points: [usize; 2],
    /// The counts of a generic design, [`super::clearance::GENERIC_ENDPOINT_PATHS`] and
    /// [`super::clearance::GENERIC_SEGMENT_PATHS`]: fewer above mean every clearance
    /// homotopy had fewer paths (a degenerate design, or a generic solve that saturated
    /// short after every seed).
    pub generic_critical_points_expected: [usize; 2],
    /// Input modes (components of the pruned graph of at least `min_mode_size` nodes).
    pub input_modes: usize,
    /// Output modes (components after removing output-singularity crossings).
    pub output_modes: usize,
    /// Input/output modes (both removals).
    pub io_modes: usize,
    /// The size threshold for counting a component as a mode.
    pub min_mode_size: usize,
    /// Every component's size, per kind.
    pub component_sizes: ComponentSizes,
    /// The modes against the exact topology.
    pub topology: TopologyCheck,
    /// Stage times.
    pub times: StageTimes,
}

/// Component sizes, largest first.
#[derive(Clone, Debug, Serialize)]
pub struct ComponentSizes {
    /// Of the pruned graph.
    pub input: Vec<usize>,
    /// Of the output-mode graph.
    pub output: Vec<usize>,
    /// Of the input/output graph.
    pub io: Vec<usize>,
}

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

/// Runs the pipeline; `progress` receives one line per stage.
pub fn build_roadmap(
    design: &Design,
    options: &BuildOptions,
    progress: &mut (dyn FnMut(&str) + Send),
) -> Result<(Roadmap, BuildReport), BuildError> {
    build_roadmap_with(design, options, progress, &Control::default())
}

/// [`build_roadmap`] with progress counters and cancel (checked between stages and inside
/// the clearance stages; a cancelled build returns [`BuildError::Cancelled`]).
pub fn build_roadmap_with(
    design: &Design,
    options: &BuildOptions,
    progress: &mut (dyn FnMut(&str) + Send),
    control: &Control,
) -> Result<(Roadmap, BuildReport), BuildError> {
    build_roadmap_from(design, options, None, progress, control)
}

/// The wfs search with the build's seed, reporting each round to `progress`.
pub fn estimate_design_wfs(
    design: &Design,
    options: &BuildOptions,
    progress: &mut (dyn FnMut(&str) + Send),
) -> Result<WfsEstimate, BuildError> {
    Ok(estimate_wfs(design, &options.wfs_options(), &mut |e| {
        progress(&e.round_line())
    })?)
}

/// [`build_roadmap_with`] with the wfs estimate already known (`Some`: it is used when ε is
/// to be derived from W instead of searching again; the caller vouches that it is this
/// design's, with this seed).
pub fn build_roadmap_from(
    design: &Design,
    options: &BuildOptions,
    known_wfs: Option<WfsEstimate>,
    progress: &mut (dyn FnMut(&str) + Send),
    control: &Control,
) -> Result<(Roadmap, BuildReport), BuildError> {
    options.validate()?;
    options
        .parallelism
        .install(|| build_stages(design, options, known_wfs, progress, control))
}

/// The stages of [`build_roadmap_from`], on the pool it installed.
fn build_stages(
    design: &Design,
    options: &BuildOptions,
    known_wfs: Option<WfsEstimate>,
    progress: &mut (dyn FnMut(&str) + Send),
    control: &Control,
) -> Result<(Roadmap, BuildReport), BuildError> {
    let check = || {
        if control.cancelled() {
            Err(BuildError::Cancelled)
        } else {
            Ok(())
        }
    };
    let mut times = StageTimes::default();
    let t = Instant::now();
    let (epsilon, wfs) = match options.epsilon {
        Some(e) => (e, None),
        None => {
            let est = match known_wfs {
                Some(est) => est,
                None => estimate_design_wfs(design, options, progress)?,
            };
            let w = est.w.ok_or(BuildError::NoBottleneck)?;
            (options.factor * w / 2.0, Some(est))
        }
    };
    times.wfs_ms = ms(t);
    check()?;
    let t = Instant::now();
    let points = if options.general_sampler {
        let s = crate::manifold::slices::slice_sample(
            design,
            epsilon,
            options.seed,
            options.parallelism,
            &mut |_, _| {},
        )?;
        progress(&format!(
            "slice sample: {} slices of degree {:?}, {} paths, {} failed",
            s.slices,
            s.degree_per_pair.first(),
            s.paths,
            s.failed_paths
        ));
        s.points
    } else {
        epsilon_sample(design, epsilon)?.points
    };
    let sample_spacing = if options.general_sampler {
        epsilon / 2.0
    } else {
        crate::manifold::sample::SampleDensity::default()
            .spacings(epsilon)
            .2
    };
    times.sample_ms = ms(t);
    progress(&format!(
        "sample: {} points (ε = {epsilon:.6})",
        points.len()
    ));
    let radius = radius_for_epsilon(epsilon);
    let threshold = options.threshold_for(epsilon);
    let t = Instant::now();
    let graph = RadiusGraph::build(points, radius);
    times.graph_ms = ms(t);
    check()?;
    let radius_graph_edges = graph.n_edges();
    progress(&format!(
        "radius graph: {radius_graph_edges} edges (r = {radius:.6})"
    ));
    let t = Instant::now();
    let (graph, flags, off_c_chords) = if options.follow_c {
        let test = ChordTest::for_epsilon(epsilon);
        let (g, f, s) = remove_off_c_chords(design, graph, &test, control);
        progress(&format!(
            "chords that follow C: {} removed outside the tube δ = {:.4}, {} failed projections, \
             {} cross I",
            s.removed_outside_tube,
            test.tube,
            s.removed_projection_failed,
            s.crossing_i_opposite_ends + s.crossing_i_along_projection
        ));
        (g, f, Some(s))
    } else {
        let crosses_output = output_flags_from_ends(design, &graph);
        let flags = EdgeFlags {
            crosses_i: Vec::new(),
            crosses_output,
        };
        (graph, flags, None)
    };
    times.chord_filter_ms = ms(t);
    check()?;
    let t = Instant::now();
    let solvers = Solvers::new(design, options.seed)?;
    times.clearance_setup_ms = ms(t);
    let generic_critical_points = solvers.primary().generic_counts();
    let generic_critical_points_expected = [
        super::clearance::GENERIC_ENDPOINT_PATHS,
        super::clearance::GENERIC_SEGMENT_PATHS,
    ];
    progress(&format!(
        "clearance solvers: {} end-point and {} line critical points at generic parameters{}",
        generic_critical_points[0],
        generic_critical_points[1],
        if generic_critical_points == generic_critical_points_expected {
            String::new()
        } else {
            format!(
                " — FEWER than a generic design's {} and {}",
                generic_critical_points_expected[0], generic_critical_points_expected[1]
            )
        }
    ));
    let t = Instant::now();
    let accel = (options.accel_spacing > 0.0).then(|| {
        let a = AccelClearance::new(design, options.accel_spacing * epsilon);
        progress(&format!(
            "accelerated clearance: {} points of I, bracket width δ = {:.2e}",
            a.len(),
            a.delta
        ));
        a
    });
    let (mut nodes, mut edge_stats) =
        node_brackets(&solvers, accel.as_ref(), &graph.nodes, control);
    times.node_clearance_ms = ms(t);
    let node_failures = edge_stats.path_failures;
    check()?;
    progress("node clearances done");
    let t = Instant::now();
    let mut edge_clearance = Brackets::default();
    let keep = settle_edges(
        &solvers,
        accel.as_ref(),
        &graph,
        &mut nodes,
        &flags.crosses_i,
        &mut edge_clearance,
        threshold,
        control,
        &mut edge_stats,
    );
    times.edge_clearance_ms = ms(t);
    check()?;
    progress(&format!(
        "edges: {} cross I, {} kept and {} pruned by node bounds, {} and {} by the accelerated \
         brackets, {} end points and {} interiors solved",
        edge_stats.crossing_i,
        edge_stats.kept_by_bound,
        edge_stats.pruned_by_bound,
        edge_stats.kept_by_accel,
        edge_stats.pruned_by_accel,
        edge_stats.node_solves,
        edge_stats.solved
    ));
    let t = Instant::now();
    let modes = node_modes(&graph, &keep, &flags.crosses_output);
    let n = graph.nodes.len();
    let min_mode_size = min_mode_size(options.min_mode_fraction, n);
    let topology = check_topology(
        design,
        &graph.nodes,
        &modes,
        min_mode_size,
        options.min_mode_fraction,
        threshold,
        accel.as_ref(),
    );
    let NodeModes {
        input,
        output: output_modes,
        io: io_modes,
    } = modes;
    times.modes_ms = ms(t);
    let dn = nodes.hi.clone();
    let mut sorted = dn.clone();
    sorted.sort_by(f64::total_cmp);
    let report = BuildReport {
        design: design.name().to_owned(),
        w: wfs.as_ref().and_then(|w| w.w),
        wfs,
        epsilon,
        radius,
        threshold,
        nodes: n,
        sample_spacing,
        edges: graph.n_edges(),
        mean_degree: 2.0 * graph.n_edges() as f64 / n.max(1) as f64,
        edges_pruned: keep.iter().filter(|k| !**k).count(),
        radius_graph_edges,
        off_c_chords_removed: off_c_chords,
        accel_delta: accel.as_ref().map_or(0.0, |a| a.delta),
        accel_delta_is_heuristic: accel.is_some(),
        isolated_nodes_removed: input.labels.iter().filter(|l| l.is_none()).count(),
        kept_edges_joining_branches: edges_joining_branches(design, &graph, &keep),
        input_mode_branches: mode_branches(design, &graph, &input),
        edge_stats,
        node_clearance_min_median_max: [sorted[0], sorted[n / 2], sorted[n - 1]],
        node_clearance_failures: node_failures,
        generic_critical_points,
        generic_critical_points_expected,
        input_modes: input.count_at_least(min_mode_size),
        output_modes: output_modes.count_at_least(min_mode_size),
        io_modes: io_modes.count_at_least(min_mode_size),
        min_mode_size,
        component_sizes: ComponentSizes {
            input: input.sizes.clone(),
            output: output_modes.sizes.clone(),
            io: io_modes.sizes.clone(),
        },
        topology,
        times,
    };
    let roadmap = Roadmap::from_parts(
        epsilon,
        threshold,
        graph,
        nodes,
        edge_clearance,
        keep,
        flags.crosses_output,
    )
    .with_modes(NodeModes {
        input,
        output: output_modes,
        io: io_modes,
    });
    Ok((roadmap, report))
}
