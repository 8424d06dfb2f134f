//! Point colourings: by mode labels (roadmap components), by clearance, or by what the model
//! alone says (working mode = signs of the two output functions; assembly branch = sign of g).

use super::canvas::Rgba;
use super::palette;
use crate::model::Design;
use crate::roadmap::graph::Components;

/// How to colour the points of C.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Coloring {
    /// Roadmap input modes.
    InputMode,
    /// Roadmap output modes.
    OutputMode,
    /// Roadmap input/output modes.
    IoMode,
    /// Node clearance D(c).
    Clearance,
    /// Signs of (A,C,P, B,D,F) collinearity: the local output mode, no roadmap needed.
    WorkingMode,
    /// Sign of g: the assembly branch, no roadmap needed.
    Branch,
}

impl Coloring {
    /// Whether it needs a roadmap.
    pub fn needs_roadmap(self) -> bool {
        matches!(
            self,
            Self::InputMode | Self::OutputMode | Self::IoMode | Self::Clearance
        )
    }
}

/// Colours of component labels: the counted modes (size ≥ `min_size`) in palette order, the
/// fragments grey, removed (isolated) nodes light grey.
pub fn by_labels(
    comps: &Components,
    min_size: usize,
    what: &str,
) -> (Vec<Rgba>, Vec<(String, Rgba)>) {
    let counted = comps.count_at_least(min_size);
    let colors = comps
        .labels
        .iter()
        .map(|l| match l {
            Some(k) if (*k as usize) < counted => palette::mode_color(*k as usize),
            Some(_) => palette::FRAGMENT,
            None => [225, 225, 225, 255],
        })
        .collect();
    let mut legend: Vec<(String, Rgba)> = (0..counted.min(12))
        .map(|k| {
            (
                format!("{what} mode {} ({} nodes)", k + 1, comps.sizes[k]),
                palette::mode_color(k),
            )
        })
        .collect();
    let fragments = comps.sizes.len() - counted;
    if fragments > 0 {
        legend.push((
            format!("{fragments} fragments < {min_size} nodes"),
            palette::FRAGMENT,
        ));
    }
    (colors, legend)
}

/// Viridis over [0, max clearance].
pub fn by_clearance(clearance: &[f64]) -> (Vec<Rgba>, Vec<(String, Rgba)>) {
    let max = clearance
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max)
        .max(1e-12);
    let colors = clearance
        .iter()
        .map(|&d| palette::viridis(d / max))
        .collect();
    let legend = vec![
        ("clearance 0".to_string(), palette::viridis(0.0)),
        (format!("{:.3}", 0.5 * max), palette::viridis(0.5)),
        (format!("{max:.3} (distance to I)"), palette::viridis(1.0)),
    ];
    (colors, legend)
}

/// The working mode of each point: signs of the A,C,P and B,D,F functions.
pub fn by_working_mode(design: &Design, points: &[[f64; 6]]) -> (Vec<Rgba>, Vec<(String, Rgba)>) {
    let idx = |z: &[f64; 6]| {
        let s = design.singularities(&crate::model::Config { z: *z });
        (usize::from(s.output_acp < 0.0) << 1) | usize::from(s.output_bdf < 0.0)
    };
    let colors = points.iter().map(|z| palette::mode_color(idx(z))).collect();
    let names = [
        "ACP +, BDF +",
        "ACP +, BDF −",
        "ACP −, BDF +",
        "ACP −, BDF −",
    ];
    let legend = names
        .iter()
        .enumerate()
        .map(|(k, n)| (format!("working mode {n}"), palette::mode_color(k)))
        .collect();
    (colors, legend)
}

/// The assembly branch of each point: sign of C,D,F (= sign of g on C).
pub fn by_branch(design: &Design, points: &[[f64; 6]]) -> (Vec<Rgba>, Vec<(String, Rgba)>) {
    let colors = points
        .iter()
        .map(|z| {
            let s = design.singularities(&crate::model::Config { z: *z });
            palette::mode_color(usize::from(s.input_cdf < 0.0))
        })
        .collect();
    let legend = vec![
        ("assembly branch g > 0".to_string(), palette::mode_color(0)),
        ("assembly branch g < 0".to_string(), palette::mode_color(1)),
    ];
    (colors, legend)
}

/// Points, their colours and the legend.
pub type ColoredPoints = (Vec<[f64; 6]>, Vec<Rgba>, Vec<(String, Rgba)>);

/// Points and colours for a scene: the roadmap's nodes when there is a roadmap, else the
/// closed-form FK grid of `grid_n × grid_n` inputs (both branches).
pub fn scene_points(
    design: &Design,
    roadmap: Option<&crate::roadmap::Roadmap>,
    coloring: Coloring,
    min_mode_fraction: f64,
    grid_n: usize,
) -> Result<ColoredPoints, super::RenderError> {
    let Some(r) = roadmap else {
        if coloring.needs_roadmap() {
            return Err(super::RenderError::Scene(format!(
                "colouring by {coloring:?} needs a roadmap"
            )));
        }
        let pts = super::views::Scene::fk_grid_points(design, grid_n);
        let (c, l) = match coloring {
            Coloring::Branch => by_branch(design, &pts),
            _ => by_working_mode(design, &pts),
        };
        return Ok((pts, c, l));
    };
    let pts = r.graph().nodes.clone();
    let min_size = crate::roadmap::modes::min_mode_size(min_mode_fraction, pts.len());
    let (c, l) = match coloring {
        Coloring::Clearance => by_clearance(&r.node_clearance().hi),
        Coloring::WorkingMode => by_working_mode(design, &pts),
        Coloring::Branch => by_branch(design, &pts),
        modes => {
            let m = r.modes();
            match modes {
                Coloring::InputMode => by_labels(&m.input, min_size, "input"),
                Coloring::OutputMode => by_labels(&m.output, min_size, "output"),
                _ => by_labels(&m.io, min_size, "input/output"),
            }
        }
    };
    Ok((pts, c, l))
}
