//! The method step by step, for teaching: one scene per stage of the roadmap — the ε-sample,
//! the radius graph, the clearance to I, the pruned graph, the input, output and
//! input/output modes, the path — each with its numbers as a caption (in the scene's title),
//! drawn on the same views as everything else. Used by the app's stage selector and by
//! `fivebar tour` (a PNG per stage and a GIF).

use super::coloring::{Coloring, scene_points};
use super::palette;
use super::views::{Scene, SceneEdges, ScenePath};
use crate::model::{Config, Design};
use crate::roadmap::Roadmap;
use crate::roadmap::modes::min_mode_size;

/// A stage of the method.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Stage {
    /// The ε-sample of C.
    Sample,
    /// The radius graph r(ε) on it (the chords that follow C).
    RadiusGraph,
    /// Each node's clearance to I.
    Clearance,
    /// The graph with the edges closer to I than T pruned.
    Pruned,
    /// Components of the pruned graph: input modes.
    InputModes,
    /// Components without edges crossing an output singularity: output modes.
    OutputModes,
    /// Both: input/output modes.
    IoModes,
    /// A planned path.
    Path,
}

impl Stage {
    /// Every stage, in the method's order.
    pub const ALL: [Stage; 8] = [
        Stage::Sample,
        Stage::RadiusGraph,
        Stage::Clearance,
        Stage::Pruned,
        Stage::InputModes,
        Stage::OutputModes,
        Stage::IoModes,
        Stage::Path,
    ];

    /// A short name (file names, the selector).
    pub fn name(self) -> &'static str {
        match self {
            Stage::Sample => "sample",
            Stage::RadiusGraph => "radius-graph",
            Stage::Clearance => "clearance",
            Stage::Pruned => "pruned-graph",
            Stage::InputModes => "input-modes",
            Stage::OutputModes => "output-modes",
            Stage::IoModes => "io-modes",
            Stage::Path => "path",
        }
    }
}

/// Edge colours: kept, pruned.
const EDGE_KEPT: [u8; 4] = [110, 110, 125, 90];
const EDGE_PRUNED: [u8; 4] = [214, 39, 40, 60];

/// The scene of `stage` for roadmap `r` (and the planned `path`, for [`Stage::Path`]), with
/// the stage's numbers as its title. `min_mode_fraction` decides which components count as
/// modes, as in the build.
pub fn stage_scene(
    design: &Design,
    r: &Roadmap,
    path: Option<&[[f64; 6]]>,
    stage: Stage,
    min_mode_fraction: f64,
) -> Result<Scene, super::RenderError> {
    let n = r.graph().nodes.len();
    let edges = r.graph().undirected_edges();
    let pruned = r.keep().iter().filter(|k| !**k).count();
    let min_size = min_mode_size(min_mode_fraction, n);
    let modes = r.modes();
    let coloring = match stage {
        Stage::Sample | Stage::RadiusGraph | Stage::Pruned => None,
        Stage::Clearance => Some(Coloring::Clearance),
        Stage::InputModes => Some(Coloring::InputMode),
        Stage::OutputModes => Some(Coloring::OutputMode),
        Stage::IoModes | Stage::Path => Some(Coloring::IoMode),
    };
    let mut s = Scene::new(design);
    match coloring {
        Some(c) => {
            let (pts, colors, legend) = scene_points(design, Some(r), c, min_mode_fraction, 0)?;
            s.set_points(pts, colors, legend);
        }
        None => s.set_points(
            r.graph().nodes.clone(),
            vec![palette::INK; n],
            vec![(format!("sample ({n} points)"), palette::INK)],
        ),
    }
    s.splat_px = if n > 20_000 { 1.5 } else { 2.6 };
    let edge_set = |keep: bool, color, label: String| SceneEdges {
        segments: edges
            .iter()
            .zip(r.keep())
            .filter(|(_, k)| **k == keep)
            .map(|(&(i, j, _), _)| (r.graph().nodes[i as usize], r.graph().nodes[j as usize]))
            .collect(),
        color,
        label,
        width_px: 0.7,
    };
    let all_edges = || SceneEdges {
        segments: edges
            .iter()
            .map(|&(i, j, _)| (r.graph().nodes[i as usize], r.graph().nodes[j as usize]))
            .collect(),
        color: EDGE_KEPT,
        label: format!("radius-graph edges ({})", edges.len()),
        width_px: 0.7,
    };
    let caption = match stage {
        Stage::Sample => format!("ε-sample: {n} points, ε = {:.4}", r.epsilon()),
        Stage::RadiusGraph => {
            s.edges.push(all_edges());
            format!(
                "radius graph: {} edges between points closer than r(ε) = {:.4}",
                edges.len(),
                r.graph().radius
            )
        }
        Stage::Clearance => {
            let (lo, hi) = r
                .node_clearance()
                .hi
                .iter()
                .fold((f64::INFINITY, 0.0f64), |(a, b), &c| (a.min(c), b.max(c)));
            format!(
                "distance to I of every node (24 homotopy paths each): {lo:.4} to {hi:.4}; \
                 T = {:.4}",
                r.threshold()
            )
        }
        Stage::Pruned => {
            s.edges.push(edge_set(
                false,
                EDGE_PRUNED,
                format!("pruned: closer to I than T ({pruned})"),
            ));
            s.edges.push(edge_set(
                true,
                EDGE_KEPT,
                format!("kept ({})", edges.len() - pruned),
            ));
            format!(
                "pruned graph: {pruned} of {} edges closer to I than T = {:.4} dropped",
                edges.len(),
                r.threshold()
            )
        }
        Stage::InputModes | Stage::OutputModes | Stage::IoModes => {
            s.edges.push(edge_set(true, EDGE_KEPT, String::new()));
            let (m, name) = match stage {
                Stage::InputModes => (&modes.input, "input"),
                Stage::OutputModes => (&modes.output, "output"),
                _ => (&modes.io, "input/output"),
            };
            format!(
                "{} {name} modes (components of ≥ {min_size} nodes; {} components in all)",
                m.count_at_least(min_size),
                m.sizes.len()
            )
        }
        Stage::Path => match path {
            Some(p) => {
                let configs: Vec<Config> = p.iter().map(|z| Config { z: *z }).collect();
                let length: f64 = p
                    .windows(2)
                    .map(|w| crate::model::config::distance(&w[0], &w[1]))
                    .sum();
                s.paths.push(ScenePath {
                    configs,
                    color: palette::PATH,
                    label: format!("path ({length:.3})"),
                    ellipses: true,
                    point_colors: Vec::new(),
                });
                format!("path avoiding I: length {length:.4}")
            }
            None => "path: none planned".to_string(),
        },
    };
    let k = Stage::ALL.iter().position(|&x| x == stage).unwrap_or(0) + 1;
    s.title = format!(
        "{}: stage {k}/{}: {caption}",
        design.name(),
        Stage::ALL.len()
    );
    Ok(s)
}
