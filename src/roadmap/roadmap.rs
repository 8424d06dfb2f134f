//! The roadmap of one design at one resolution and threshold: the radius graph on an ε-sample
//! of C (only the chords that follow C), the clearance bracket of every node and edge, the
//! keep mask at T, the output-crossing flags, and the input, output and input/output modes
//! they define. [`super::build`] makes one, [`super::cache`] stores and loads one,
//! [`Roadmap::with_threshold`] re-prunes one at another T, and the planner, the renderer and
//! the app read one.
//!
//! Conventions: nodes are base-frame configurations z ∈ ℝ⁶; clearances are distances in ℝ⁶
//! to the input-singularity curve I (frame-independent); every per-edge array is aligned with
//! [`RadiusGraph::undirected_edges`].

use std::sync::OnceLock;

use crate::model::Design;
use crate::progress::Control;

use super::graph::{Components, RadiusGraph, components};
use super::modes::{NodeModes, output_and_io_modes};
use super::options::{BuildError, BuildOptions};
use super::prune::Brackets;
use super::prune::rethreshold;

/// A built roadmap (see the module doc). Immutable: a new threshold gives a new roadmap.
#[derive(Clone, Debug)]
pub struct Roadmap {
    epsilon: f64,
    threshold: f64,
    graph: RadiusGraph,
    node_clearance: Brackets,
    edge_clearance: Brackets,
    keep: Vec<bool>,
    crosses_output: Vec<bool>,
    input_modes: OnceLock<Components>,
    modes: OnceLock<NodeModes>,
}

impl Roadmap {
    /// A roadmap from its parts. Panics when the per-node or per-edge arrays do not match the
    /// graph (a bug in the caller, never a property of the input: the cache reader checks
    /// lengths before it gets here).
    pub fn from_parts(
        epsilon: f64,
        threshold: f64,
        graph: RadiusGraph,
        node_clearance: Brackets,
        edge_clearance: Brackets,
        keep: Vec<bool>,
        crosses_output: Vec<bool>,
    ) -> Self {
        let (n, m) = (graph.nodes.len(), graph.n_edges());
        assert_eq!(node_clearance.lo.len(), n, "node brackets");
        assert_eq!(node_clearance.hi.len(), n, "node brackets");
        assert_eq!(edge_clearance.lo.len(), m, "edge brackets");
        assert_eq!(edge_clearance.hi.len(), m, "edge brackets");
        assert_eq!(keep.len(), m, "keep mask");
        assert_eq!(crosses_output.len(), m, "output-crossing flags");
        Self {
            epsilon,
            threshold,
            graph,
            node_clearance,
            edge_clearance,
            keep,
            crosses_output,
            input_modes: OnceLock::new(),
            modes: OnceLock::new(),
        }
    }

    /// [`Roadmap::from_parts`] with the modes already computed (the build has them).
    pub(crate) fn with_modes(mut self, modes: NodeModes) -> Self {
        self.input_modes = OnceLock::from(modes.input.clone());
        self.modes = OnceLock::from(modes);
        self
    }

    /// ε of the sample.
    pub fn epsilon(&self) -> f64 {
        self.epsilon
    }

    /// The threshold T the keep mask is for.
    pub fn threshold(&self) -> f64 {
        self.threshold
    }

    /// The radius graph (nodes, CSR edges, r(ε)).
    pub fn graph(&self) -> &RadiusGraph {
        &self.graph
    }

    /// Bracket of D(c) per node (the upper end within the accelerated bracket width of the
    /// exact value, or exact).
    pub fn node_clearance(&self) -> &Brackets {
        &self.node_clearance
    }

    /// Clearance bracket per undirected edge (exact where solved; re-thresholding needs no
    /// solve outside them).
    pub fn edge_clearance(&self) -> &Brackets {
        &self.edge_clearance
    }

    /// Undirected edges kept at T.
    pub fn keep(&self) -> &[bool] {
        &self.keep
    }

    /// Per undirected edge: it crosses an output singularity.
    pub fn crosses_output(&self) -> &[bool] {
        &self.crosses_output
    }

    /// The input modes alone (computed on first use; what planning needs).
    pub fn input_modes(&self) -> &Components {
        self.input_modes
            .get_or_init(|| components(&self.graph, &self.keep, true))
    }

    /// The input, output and input/output modes (computed on first use).
    pub fn modes(&self) -> &NodeModes {
        self.modes.get_or_init(|| {
            let (output, io) = output_and_io_modes(&self.graph, &self.keep, &self.crosses_output);
            NodeModes {
                input: self.input_modes().clone(),
                output,
                io,
            }
        })
    }

    /// The roadmap pruned at another threshold from the stored brackets: every decided edge
    /// is reused; only edges whose bracket contains `threshold` are settled again (the
    /// accelerated bracket, then exact end points and interiors, [`super::prune`]). Returns
    /// the number of exact solves (end points and interiors) that took.
    pub fn with_threshold(
        &self,
        design: &Design,
        threshold: f64,
        options: &BuildOptions,
        control: &Control,
    ) -> Result<(Roadmap, usize), BuildError> {
        options
            .parallelism
            .install(|| self.rethreshold_stages(design, threshold, options, control))
    }

    /// The work of [`Roadmap::with_threshold`], on the pool it installed.
    fn rethreshold_stages(
        &self,
        design: &Design,
        threshold: f64,
        options: &BuildOptions,
        control: &Control,
    ) -> Result<(Roadmap, usize), BuildError> {
        let (_, undecided) = rethreshold(&self.edge_clearance, threshold);
        let mut edge_clearance = self.edge_clearance.clone();
        let mut nodes = self.node_clearance.clone();
        let mut exact_solves = 0;
        let keep = if undecided.is_empty() {
            rethreshold(&edge_clearance, threshold).0
        } else {
            let solvers = super::prune::Solvers::new(design, options.seed)?;
            let accel = (options.accel_spacing > 0.0).then(|| {
                super::accel::AccelClearance::new(design, options.accel_spacing * self.epsilon)
            });
            let mut stats = super::prune::EdgeStats::default();
            let keep = super::prune::settle_edges(
                &solvers,
                accel.as_ref(),
                &self.graph,
                &mut nodes,
                &[],
                &mut edge_clearance,
                threshold,
                control,
                &mut stats,
            );
            exact_solves = stats.node_solves + stats.solved;
            keep
        };
        if control.cancelled() {
            return Err(BuildError::Cancelled);
        }
        Ok((
            Roadmap::from_parts(
                self.epsilon,
                threshold,
                self.graph.clone(),
                nodes,
                edge_clearance,
                keep,
                self.crosses_output.clone(),
            ),
            exact_solves,
        ))
    }
}
