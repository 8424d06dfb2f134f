//! A roadmap's modes against the exact topology: every mode of a build matched one to one
//! with the modes of `fivebar topology`'s area-weighted torus grid ([`super::topology`]), and
//! the counts compared with the exact modes of C minus the kerf {D < T} around I, which is
//! what pruning at T can resolve at best (`docs/roadmap.md`).

use serde::Serialize;

use crate::model::Design;

use super::accel::AccelClearance;
use super::graph::Components;
use super::modes::NodeModes;

/// One kind of mode, roadmap against the exact topology (`fivebar topology`'s grid, sizes as
/// areas on C, [`super::topology`]).
#[derive(Clone, Debug, Serialize)]
pub struct ModeCheck {
    /// Modes counted on the roadmap (components of at least `min_mode_size` nodes).
    pub roadmap: usize,
    /// Modes of the exact topology (components of at least `min_mode_fraction` of C's area).
    pub exact: usize,
    /// Whether the counts agree and every counted roadmap mode is a distinct exact mode.
    pub matches: bool,
    /// Counted roadmap modes: (nodes, exact label, fraction of its nodes in that label).
    pub modes: Vec<(usize, u32, f64)>,
    /// Exact modes that no counted roadmap mode lies in: (label, area fraction, area fraction
    /// of its part farther than T from I). The second small means the kerf of width T around
    /// I leaves too little of the region for a mode of `min_mode_size` nodes.
    pub missing: Vec<(u32, f64, f64)>,
    /// Counted roadmap modes in the same exact mode as a larger one: (nodes, label).
    pub extra: Vec<(usize, u32)>,
}

/// The roadmap's modes against the exact topology.
#[derive(Clone, Debug, Serialize)]
pub struct TopologyCheck {
    /// Grid cells per angle.
    pub grid: usize,
    /// Input modes.
    pub input: ModeCheck,
    /// Output modes.
    pub output: ModeCheck,
    /// Input/output modes.
    pub io: ModeCheck,
    /// The exact modes of C minus the kerf {D < T} around I (T > 0 with the accelerated
    /// clearance on): what pruning at T can resolve at best.
    pub outside_kerf: Option<KerfCheck>,
}

/// Exact modes of C minus the kerf of width T around I.
#[derive(Clone, Debug, Serialize)]
pub struct KerfCheck {
    /// T.
    pub threshold: f64,
    /// Input modes outside the kerf (of at least the mode fraction of C's area).
    pub input: usize,
    /// Input/output modes outside the kerf.
    pub io: usize,
    /// Their areas as fractions of C, largest first (the first 12).
    pub input_area_fractions: Vec<f64>,
    /// Likewise for the input/output modes.
    pub io_area_fractions: Vec<f64>,
    /// Whether the roadmap's input and input/output mode counts equal these.
    pub matches_roadmap: bool,
}

/// Grid size of the exact topology every build is checked against. 400² cells give the
/// same counts, but Case 1 has two input/output regions joined by a channel about 2π/700 wide
/// in (φ, ψ), which 600² cells still cut and 800², 1200², 1600² all resolve (docs/roadmap.md).
pub const TOPOLOGY_GRID: usize = 800;

/// Grid size for the exact modes outside the kerf (each cell needs a clearance query).
pub const KERF_GRID: usize = 400;

/// Compares the three mode labellings of a roadmap with the exact topology.
pub fn check_topology(
    design: &Design,
    nodes: &[[f64; 6]],
    modes: &NodeModes,
    min_mode_size: usize,
    min_fraction: f64,
    threshold: f64,
    accel: Option<&AccelClearance>,
) -> TopologyCheck {
    use super::topology::{compare_components, grid_topology};
    let grid = grid_topology(design, TOPOLOGY_GRID, min_fraction);
    let total: f64 = grid.cell_area.iter().sum();
    let one = |exact: &super::topology::GridComponents, roadmap: &Components| {
        let m = compare_components(
            design,
            &grid,
            exact,
            nodes,
            roadmap,
            min_mode_size,
            min_fraction,
        );
        let counted: Vec<(usize, u32, f64)> = m
            .roadmap
            .iter()
            .copied()
            .filter(|r| r.0 >= min_mode_size)
            .collect();
        let missing = m
            .missing
            .iter()
            .map(|&(label, area)| {
                let outside = accel.map_or(f64::NAN, |a| {
                    exact
                        .labels
                        .iter()
                        .enumerate()
                        .filter(|(_, l)| **l == label)
                        .filter_map(|(c, _)| grid.cell_config(design, c).map(|z| (c, z)))
                        .filter(|(_, z)| a.point_bounds(z).1 >= threshold)
                        .map(|(c, _)| grid.cell_area[c])
                        .sum::<f64>()
                        / total
                });
                (label, area, outside)
            })
            .collect::<Vec<_>>();
        ModeCheck {
            roadmap: counted.len(),
            exact: exact.count,
            matches: counted.len() == exact.count && missing.is_empty() && m.extra.is_empty(),
            modes: counted,
            missing,
            extra: m.extra,
        }
    };
    let (input, output, io) = (
        one(&grid.input, &modes.input),
        one(&grid.output, &modes.output),
        one(&grid.io, &modes.io),
    );
    let outside_kerf = accel.filter(|_| threshold > 0.0).map(|a| {
        let coarse = grid_topology(design, KERF_GRID, min_fraction);
        let (kerf_input, kerf_io) =
            coarse.outside_kerf(design, &|z| a.point_bounds(z).1, threshold, min_fraction);
        KerfCheck {
            threshold,
            input: kerf_input.count,
            io: kerf_io.count,
            input_area_fractions: kerf_input.area_fractions.into_iter().take(12).collect(),
            io_area_fractions: kerf_io.area_fractions.into_iter().take(12).collect(),
            matches_roadmap: kerf_input.count == input.roadmap && kerf_io.count == io.roadmap,
        }
    });
    TopologyCheck {
        grid: TOPOLOGY_GRID,
        input,
        output,
        io,
        outside_kerf,
    }
}
