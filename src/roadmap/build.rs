//! The whole pipeline of the paper for one design: W → ε → sample → radius graph → node and
//! edge clearances → pruning at T → input, output and input/output modes.

use std::time::Instant;

use serde::Serialize;

use crate::manifold::sample::epsilon_sample;
use crate::manifold::wfs::{WfsEstimate, WfsOptions, estimate_wfs};
use crate::model::Design;
use crate::nag::SolveOptions;

use super::accel::AccelClearance;
use super::clearance::ClearanceSolver;
use super::graph::{
    Components, Control, EdgeClearance, EdgeStats, RadiusGraph, components,
    crosses_output_singularity, node_clearances_with, prune_edges_with, radius_for_epsilon,
};

/// The three mode labellings of the nodes.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NodeModes {
    /// Components of the pruned graph.
    pub input: Components,
    /// Components after removing the edges that cross an output singularity (not pruned).
    pub output: Components,
    /// Both removed.
    pub io: Components,
}

/// Input, output and input/output modes of a radius graph with `keep` (aligned with
/// [`RadiusGraph::undirected_edges`]).
pub fn node_modes(design: &Design, graph: &RadiusGraph, keep: &[bool]) -> NodeModes {
    let crossing: Vec<bool> = graph
        .undirected_edges()
        .iter()
        .map(|&(i, j, _)| {
            crosses_output_singularity(design, &graph.nodes[i as usize], &graph.nodes[j as usize])
        })
        .collect();
    let input = components(graph, keep, true);
    let output_keep: Vec<bool> = crossing.iter().map(|c| !c).collect();
    let output = components(graph, &output_keep, true);
    let io_keep: Vec<bool> = keep.iter().zip(&crossing).map(|(k, c)| *k && !c).collect();
    let io = components(graph, &io_keep, true);
    NodeModes { input, output, io }
}

/// Kept edges whose ends have opposite signs of g (different assembly branches).
pub fn edges_joining_branches(design: &Design, graph: &RadiusGraph, keep: &[bool]) -> usize {
    let branch: Vec<bool> = graph
        .nodes
        .iter()
        .map(|z| {
            design
                .singularities(&crate::model::Config { z: *z })
                .input_cdf
                > 0.0
        })
        .collect();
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
        let b = usize::from(
            design
                .singularities(&crate::model::Config { z: *z })
                .input_cdf
                <= 0.0,
        );
        match l {
            Some(m) if (*m as usize) < k => out[*m as usize][b] += 1,
            Some(_) => {}
            None => out[k][b] += 1,
        }
    }
    out
}

/// Components smaller than this are listed but not counted as modes: `fraction` of the
/// `nodes`, rounded up, at least 1.
pub fn min_mode_size(fraction: f64, nodes: usize) -> usize {
    ((fraction * nodes as f64).ceil() as usize).max(1)
}

/// Build settings.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct BuildOptions {
    /// ε; `None` derives it from the wfs estimate as `factor · W / 2`.
    pub epsilon: Option<f64>,
    /// Safety factor on ε.
    pub factor: f64,
    /// Pruning threshold T; `None` means T = r(ε), the paper's choice.
    pub threshold: Option<f64>,
    /// Components smaller than this fraction of the nodes are listed but not counted as modes.
    pub min_mode_fraction: f64,
    /// Seed.
    pub seed: u64,
    /// Spacing of the sample of I for the accelerated clearance brackets, as a fraction of ε
    /// (0 disables them: only node bounds, then exact solves).
    pub accel_spacing: f64,
    /// Sample C with the general coordinate-slice sampler (parameter homotopies) instead of
    /// the closed-form charts.
    pub general_sampler: bool,
}

impl Default for BuildOptions {
    fn default() -> Self {
        Self {
            epsilon: None,
            factor: 1.0,
            threshold: None,
            min_mode_fraction: 0.01,
            seed: 1,
            accel_spacing: 0.02,
            general_sampler: false,
        }
    }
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
    /// Undirected edges of the radius graph.
    pub edges: usize,
    /// Edges removed at T.
    pub edges_pruned: usize,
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
    /// Smallest, median and largest node clearance.
    pub node_clearance_min_median_max: [f64; 3],
    /// Failed paths in node clearances.
    pub node_clearance_failures: usize,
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

/// Why a build failed.
#[derive(Debug, thiserror::Error)]
pub enum BuildError {
    /// No geometric bottleneck, so no ε.
    #[error("no geometric bottleneck was found, so W and ε are undefined; give ε explicitly")]
    NoBottleneck,
    /// The homotopy set-up failed.
    #[error(transparent)]
    Critical(#[from] crate::nag::critical::CriticalError),
    /// Sampling was refused.
    #[error(transparent)]
    Sample(#[from] crate::manifold::sample::SampleError),
    /// The user cancelled.
    #[error("the roadmap build was cancelled")]
    Cancelled,
}

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

/// Runs the pipeline; `progress` receives one line per stage.
pub fn build_roadmap(
    design: &Design,
    options: &BuildOptions,
    progress: &mut dyn FnMut(&str),
) -> Result<Built, BuildError> {
    build_roadmap_with(design, options, progress, &Control::default())
}

/// [`build_roadmap`] with progress counters and cancel (checked between stages and inside
/// the clearance stages; a cancelled build returns [`BuildError::Cancelled`]).
pub fn build_roadmap_with(
    design: &Design,
    options: &BuildOptions,
    progress: &mut dyn FnMut(&str),
    control: &Control,
) -> Result<Built, BuildError> {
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
            let est = estimate_wfs(
                design,
                &WfsOptions {
                    seed: options.seed,
                    ..WfsOptions::default()
                },
                &mut |e| {
                    progress(&format!(
                        "wfs round {}: {} generic solutions, {} geometric bottlenecks",
                        e.rounds, e.generic_solutions, e.geometric_bottlenecks
                    ))
                },
            )?;
            let w = est.w.ok_or(BuildError::NoBottleneck)?;
            (options.factor * w / 2.0, Some(est))
        }
    };
    times.wfs_ms = ms(t);
    check()?;
    let t = Instant::now();
    let points = if options.general_sampler {
        let s =
            crate::manifold::slices::slice_sample(design, epsilon, options.seed, &mut |_, _| {})?;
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
    times.sample_ms = ms(t);
    progress(&format!(
        "sample: {} points (ε = {epsilon:.6})",
        points.len()
    ));
    let radius = radius_for_epsilon(epsilon);
    let threshold = options.threshold.unwrap_or(radius);
    let t = Instant::now();
    let graph = RadiusGraph::build(points, radius);
    times.graph_ms = ms(t);
    check()?;
    progress(&format!(
        "radius graph: {} edges (r = {radius:.6})",
        graph.n_edges()
    ));
    let t = Instant::now();
    let solver = ClearanceSolver::new(design, options.seed, &SolveOptions::default())?;
    times.clearance_setup_ms = ms(t);
    let t = Instant::now();
    let (dn, node_failures) = node_clearances_with(&solver, &graph.nodes, control);
    times.node_clearance_ms = ms(t);
    check()?;
    progress("node clearances done");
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
    let (keep, edge_stats, edge_clearance) =
        prune_edges_with(&solver, accel.as_ref(), &graph, &dn, threshold, control);
    times.edge_clearance_ms = ms(t);
    check()?;
    progress(&format!(
        "edges: {} kept by bound, {} pruned by bound, {} solved",
        edge_stats.kept_by_bound, edge_stats.pruned_by_bound, edge_stats.solved
    ));
    let t = Instant::now();
    let NodeModes { input, output, io } = node_modes(design, &graph, &keep);
    times.modes_ms = ms(t);
    let n = graph.nodes.len();
    let min_mode_size = min_mode_size(options.min_mode_fraction, n);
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
        edges: graph.n_edges(),
        edges_pruned: keep.iter().filter(|k| !**k).count(),
        isolated_nodes_removed: input.labels.iter().filter(|l| l.is_none()).count(),
        kept_edges_joining_branches: edges_joining_branches(design, &graph, &keep),
        input_mode_branches: mode_branches(design, &graph, &input),
        edge_stats,
        node_clearance_min_median_max: [sorted[0], sorted[n / 2], sorted[n - 1]],
        node_clearance_failures: node_failures,
        input_modes: input.count_at_least(min_mode_size),
        output_modes: output.count_at_least(min_mode_size),
        io_modes: io.count_at_least(min_mode_size),
        min_mode_size,
        component_sizes: ComponentSizes {
            input: input.sizes.clone(),
            output: output.sizes,
            io: io.sizes,
        },
        times,
    };
    Ok(Built {
        report,
        graph,
        node_clearance: dn,
        keep,
        edge_clearance,
    })
}

/// A build's report and data.
pub struct Built {
    /// The report.
    pub report: BuildReport,
    /// The radius graph.
    pub graph: RadiusGraph,
    /// D(c) per node.
    pub node_clearance: Vec<f64>,
    /// Undirected edges kept at T.
    pub keep: Vec<bool>,
    /// Clearance bracket of every undirected edge (exact where solved).
    pub edge_clearance: EdgeClearance,
}
