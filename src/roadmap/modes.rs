//! A roadmap's three mode labellings: input modes (components of the graph pruned at T),
//! output modes (components once the edges that cross an output singularity are removed) and
//! input/output modes (both removed), and the size below which a component is a fragment
//! rather than a mode. Numbered by the crate's one rule ([`super::graph::components`]); shown
//! to users from 1 ([`NodeModes::display_label`]).

use serde::Serialize;

use super::graph::{Components, RadiusGraph, components};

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

impl NodeModes {
    /// The label a user sees for an internal label: modes are numbered from 1, as in the
    /// legends.
    pub fn display_label(label: u32) -> u32 {
        label + 1
    }
}

/// Input, output and input/output modes of a radius graph with `keep` and `crosses_output`
/// (both aligned with [`RadiusGraph::undirected_edges`]; see [`super::chord_filter`]).
pub fn node_modes(graph: &RadiusGraph, keep: &[bool], crosses_output: &[bool]) -> NodeModes {
    let (output, io) = output_and_io_modes(graph, keep, crosses_output);
    NodeModes {
        input: components(graph, keep, true),
        output,
        io,
    }
}

/// The output and input/output modes of [`node_modes`], for a caller that has the input
/// modes already.
pub(crate) fn output_and_io_modes(
    graph: &RadiusGraph,
    keep: &[bool],
    crosses_output: &[bool],
) -> (Components, Components) {
    let output_keep: Vec<bool> = crosses_output.iter().map(|c| !c).collect();
    let output = components(graph, &output_keep, true);
    let io_keep: Vec<bool> = keep
        .iter()
        .zip(crosses_output)
        .map(|(k, c)| *k && !c)
        .collect();
    let io = components(graph, &io_keep, true);
    (output, io)
}

/// Components smaller than this are listed but not counted as modes: `fraction` of the
/// `nodes`, rounded up, at least 1.
pub fn min_mode_size(fraction: f64, nodes: usize) -> usize {
    ((fraction * nodes as f64).ceil() as usize).max(1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn output_crossings_split_output_modes_but_not_input_modes() {
        // A path graph of 6 nodes; edge 2 (nodes 2–3) crosses an output singularity, edge 4
        // (nodes 4–5) is pruned.
        let nodes: Vec<[f64; 6]> = (0..6)
            .map(|i| [f64::from(i), 0.0, 0.0, 0.0, 0.0, 0.0])
            .collect();
        let g = RadiusGraph::build(nodes, 1.5);
        let keep = [true, true, true, true, false];
        let crosses = [false, false, true, false, false];
        let m = node_modes(&g, &keep, &crosses);
        assert_eq!(m.input.sizes, vec![5]);
        assert_eq!(m.output.sizes, vec![3, 3]);
        assert_eq!(m.io.sizes, vec![3, 2]);
        assert_eq!(m.input.labels[5], None);
        assert_eq!(min_mode_size(0.01, 150), 2);
        assert_eq!(min_mode_size(0.0, 150), 1);
        assert_eq!(NodeModes::display_label(0), 1);
    }
}
