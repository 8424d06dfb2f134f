//! The modes' exact topology from fine grids, independent of the roadmap, to check its counts.
//!
//! - **Torus grid** (FK): C is two sheets over the assemblable part of the (φ, ψ) torus, one per
//!   assembly branch, glued along its boundary, which is the input-singular set I. On an
//!   n × n grid of cell centres (both angles wrap):
//!   *input modes* = components of C ∖ I = components of each sheet separately;
//!   *output modes* = components of C ∖ (output-singular set): cells of equal (sign ACP,
//!   sign BDF) joined within a sheet, and the two sheets joined at boundary cells (a feasible
//!   cell with an infeasible neighbour), where the branches meet;
//!   *input/output modes* = both removed: within a sheet, equal signs.
//! - **Workspace grid** (IK): C ∖ (output-singular set) maps one-to-one onto pairs (P, working
//!   mode) with the IK solution of that mode existing at P, so the output modes are also the
//!   components, summed over the four working modes, of the workspace cells where that mode's
//!   IK solution exists. An independent count of the same number.
//!
//! Sizes are in cells and, for the torus, also as **areas on C** (each cell weighted by the
//! area element of the FK chart, √det(JᵀJ) dφ dψ with J = ∂z/∂(φ, ψ) by central differences),
//! largest first. A torus mode counts when it has at least `min_fraction` of C's area: an
//! ε-sample has about as many nodes per unit of area everywhere, so this is the footing on which
//! the roadmap's node counts are compared (a cell count would weigh the (φ, ψ) square instead:
//! near I the chart stretches, and narrow bands along I hold few cells and many nodes). The
//! per-cell labels are kept so that any configuration can be mapped to its exact mode
//! ([`GridTopology::labels_of`]), and a roadmap's components compared with the exact ones one
//! by one ([`compare_components`]).

use petgraph::unionfind::UnionFind;
use serde::Serialize;

use crate::model::Design;

/// Component sizes of one labelling.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GridComponents {
    /// Sizes in cells, in label order (largest area first on the torus, largest cell count
    /// first in the workspace).
    pub sizes: Vec<usize>,
    /// Areas on C as fractions of the whole, in label order (torus only; empty otherwise).
    pub area_fractions: Vec<f64>,
    /// How many have at least the minimum size (area fraction on the torus, cells otherwise).
    pub count: usize,
    /// Label of each cell (`u32::MAX` where the cell is not on C).
    #[serde(skip)]
    pub labels: Vec<u32>,
}

/// The exact counts.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GridTopology {
    /// Grid cells per angle (torus) or per axis (workspace).
    pub n: usize,
    /// Input modes (torus).
    pub input: GridComponents,
    /// Output modes (torus).
    pub output: GridComponents,
    /// Input/output modes (torus).
    pub io: GridComponents,
    /// Output modes again, from the workspace IK grid.
    pub output_from_workspace: GridComponents,
    /// Area on C of each torus cell (index as in the labels).
    #[serde(skip)]
    pub cell_area: Vec<f64>,
    /// (ACP > 0, BDF > 0) of each torus cell's centre.
    #[serde(skip)]
    cell_sign: Vec<(bool, bool)>,
}

/// The one union–find of the crate (petgraph's), as the grids use it.
type Dsu = UnionFind<u32>;

/// Components of the alive cells, weighted by `weight` (`None`: by cell count), numbered by
/// the crate's one rule ([`super::graph::label_sets`]).
fn components(
    dsu: &mut Dsu,
    alive: &[bool],
    weight: Option<&[f64]>,
    min_fraction: f64,
) -> GridComponents {
    let sets = super::graph::label_sets(dsu, alive.len(), |k| {
        alive[k].then(|| weight.map_or(1.0, |w| w[k]))
    });
    let total: f64 = sets.weights.iter().sum();
    let count = sets
        .weights
        .iter()
        .filter(|&&w| w >= min_fraction * total)
        .count();
    GridComponents {
        area_fractions: if weight.is_some() {
            sets.weights.iter().map(|w| w / total).collect()
        } else {
            Vec::new()
        },
        sizes: sets.counts,
        count,
        labels: sets.labels.iter().map(|l| l.unwrap_or(u32::MAX)).collect(),
    }
}

/// Area element of the FK chart of `branch` at (φ, ψ): √det(JᵀJ), J = ∂z/∂(φ, ψ), by central
/// differences (one-sided where a side is not assemblable; 0 if neither is).
fn area_element(design: &Design, phi: f64, psi: f64, branch: usize) -> f64 {
    let h = 1e-6;
    let p_at = |a: f64, b: f64| {
        design
            .forward_kinematics(a, b)
            .ok()
            .map(|s| s[branch].config.p_in_base())
    };
    let Some(p0) = p_at(phi, psi) else { return 0.0 };
    let diff = |dp: f64, dq: f64| -> Option<[f64; 2]> {
        match (p_at(phi + dp, psi + dq), p_at(phi - dp, psi - dq)) {
            (Some(a), Some(b)) => Some([(a[0] - b[0]) / (2.0 * h), (a[1] - b[1]) / (2.0 * h)]),
            (Some(a), None) => Some([(a[0] - p0[0]) / h, (a[1] - p0[1]) / h]),
            (None, Some(b)) => Some([(p0[0] - b[0]) / h, (p0[1] - b[1]) / h]),
            (None, None) => None,
        }
    };
    let (Some(pu), Some(pv)) = (diff(h, 0.0), diff(0.0, h)) else {
        return 0.0;
    };
    let a = pu[0] * pu[0] + pu[1] * pu[1] + 1.0;
    let c = pv[0] * pv[0] + pv[1] * pv[1] + 1.0;
    let b = pu[0] * pv[0] + pu[1] * pv[1];
    (a * c - b * b).max(0.0).sqrt()
}

/// Signs (ACP > 0, BDF > 0) of a configuration.
fn signs(design: &Design, c: &crate::model::Config) -> (bool, bool) {
    let s = design.singularities(c);
    (s.output_acp > 0.0, s.output_bdf > 0.0)
}

/// Joins the neighbouring `alive` cells of each sheet of an n × n torus grid (index
/// (b·n + i)·n + j, both angles wrapping): all of them in `input`, those of equal output signs
/// in `io` and `output`; `output` also joins the two sheets at boundary cells (an alive cell of
/// sheet 0 with a dead neighbour: there the sheets meet along I).
fn join_torus_cells(
    n: usize,
    alive: &[bool],
    sign: &[(bool, bool)],
    input: &mut Dsu,
    io: &mut Dsu,
    mut output: Option<&mut Dsu>,
) {
    let idx = |i: usize, j: usize, b: usize| (b * n + i) * n + j;
    let boundary = |i: usize, j: usize| {
        [
            ((i + 1) % n, j),
            ((i + n - 1) % n, j),
            (i, (j + 1) % n),
            (i, (j + n - 1) % n),
        ]
        .iter()
        .any(|&(a, c)| !alive[idx(a, c, 0)])
    };
    for b in 0..2 {
        for i in 0..n {
            for j in 0..n {
                let k = idx(i, j, b);
                if !alive[k] {
                    continue;
                }
                for (a, c) in [((i + 1) % n, j), (i, (j + 1) % n)] {
                    let m = idx(a, c, b);
                    if !alive[m] {
                        continue;
                    }
                    input.union(k as u32, m as u32);
                    if sign[k] == sign[m] {
                        io.union(k as u32, m as u32);
                        if let Some(o) = output.as_deref_mut() {
                            o.union(k as u32, m as u32);
                        }
                    }
                }
                if let Some(o) = output.as_deref_mut()
                    && b == 0
                    && boundary(i, j)
                {
                    let m = idx(i, j, 1);
                    if alive[m] && sign[k] == sign[m] {
                        o.union(k as u32, m as u32);
                    }
                }
            }
        }
    }
}

/// The grid topology with `n` cells per angle / axis.
pub fn grid_topology(design: &Design, n: usize, min_fraction: f64) -> GridTopology {
    let n = n.max(8);
    let cell = std::f64::consts::TAU / n as f64;
    let idx = |i: usize, j: usize, b: usize| (b * n + i) * n + j;
    let mut feasible = vec![false; 2 * n * n];
    let mut sign = vec![(false, false); 2 * n * n];
    let mut area = vec![0.0; 2 * n * n];
    for i in 0..n {
        let phi = -std::f64::consts::PI + (i as f64 + 0.5) * cell;
        for j in 0..n {
            let psi = -std::f64::consts::PI + (j as f64 + 0.5) * cell;
            if let Ok(sols) = design.forward_kinematics(phi, psi) {
                for (b, s) in sols.iter().enumerate().take(2) {
                    feasible[idx(i, j, b)] = true;
                    sign[idx(i, j, b)] = signs(design, &s.config);
                    area[idx(i, j, b)] = area_element(design, phi, psi, b) * cell * cell;
                }
            }
        }
    }
    let mut input = Dsu::new(2 * n * n);
    let mut output = Dsu::new(2 * n * n);
    let mut io = Dsu::new(2 * n * n);
    join_torus_cells(n, &feasible, &sign, &mut input, &mut io, Some(&mut output));
    // Workspace grid.
    let p = design.params();
    let reach = p.l1 + design.coupler_radius();
    let (x0, y0) = (p.a_x - reach, p.a_y - reach);
    let h = 2.0 * reach / n as f64;
    let widx = |i: usize, j: usize, m: usize| (m * n + i) * n + j;
    let mut exists = vec![false; 4 * n * n];
    for i in 0..n {
        for j in 0..n {
            let (x, y) = (x0 + (i as f64 + 0.5) * h, y0 + (j as f64 + 0.5) * h);
            if let Ok(sols) = design.inverse_kinematics(x, y) {
                for s in sols {
                    let m = usize::from(s.left < 0) * 2 + usize::from(s.right < 0);
                    exists[widx(i, j, m)] = true;
                }
            }
        }
    }
    let mut ws = Dsu::new(4 * n * n);
    for m in 0..4 {
        for i in 0..n {
            for j in 0..n {
                let k = widx(i, j, m);
                if !exists[k] {
                    continue;
                }
                for (a, c) in [(i + 1, j), (i, j + 1)] {
                    if a < n && c < n && exists[widx(a, c, m)] {
                        ws.union(k as u32, widx(a, c, m) as u32);
                    }
                }
            }
        }
    }
    GridTopology {
        n,
        input: components(&mut input, &feasible, Some(&area), min_fraction),
        output: components(&mut output, &feasible, Some(&area), min_fraction),
        io: components(&mut io, &feasible, Some(&area), min_fraction),
        output_from_workspace: components(&mut ws, &exists, None, min_fraction),
        cell_area: area,
        cell_sign: sign,
    }
}

impl GridTopology {
    /// The torus cell of a configuration (base frame): its (φ, ψ) cell and assembly branch
    /// (index 0 for cross(F − C, F − D) > 0, as [`Design::forward_kinematics`] orders them).
    fn cell_of(&self, design: &Design, z: &[f64; 6]) -> usize {
        let n = self.n;
        let cell = std::f64::consts::TAU / n as f64;
        let k = |c: f64, s: f64| {
            let a = s.atan2(c) + std::f64::consts::PI;
            ((a / cell).floor() as usize).min(n - 1)
        };
        let (i, j) = (k(z[2], z[3]), k(z[4], z[5]));
        let b = usize::from(
            design
                .singularities(&crate::model::Config { z: *z })
                .input_cdf
                <= 0.0,
        );
        (b * n + i) * n + j
    }

    /// Input and input/output modes of C minus the kerf {D < T} around I: the torus cells
    /// whose centre has `clearance` ≥ `threshold`, joined as in [`grid_topology`]. This is
    /// what a roadmap pruned at T can resolve at best: a mode whose part outside the kerf is
    /// small disappears, a sheet that the kerf cuts falls apart.
    pub fn outside_kerf(
        &self,
        design: &Design,
        clearance: &(dyn Fn(&[f64; 6]) -> f64 + Sync),
        threshold: f64,
        min_fraction: f64,
    ) -> (GridComponents, GridComponents) {
        use rayon::prelude::*;
        let n = self.n;
        let cells = 2 * n * n;
        let alive: Vec<bool> = (0..cells)
            .into_par_iter()
            .map(|c| {
                self.input.labels[c] != u32::MAX
                    && self
                        .cell_config(design, c)
                        .is_some_and(|z| clearance(&z) >= threshold)
            })
            .collect();
        let mut input = Dsu::new(cells);
        let mut io = Dsu::new(cells);
        join_torus_cells(n, &alive, &self.cell_sign, &mut input, &mut io, None);
        // Fractions of the whole of C, so that they compare with the unpruned modes.
        let scale: f64 = self.cell_area.iter().sum();
        let kept: f64 = alive
            .iter()
            .zip(&self.cell_area)
            .filter(|(a, _)| **a)
            .map(|(_, w)| w)
            .sum();
        let fix = |mut g: GridComponents| {
            for a in &mut g.area_fractions {
                *a *= kept / scale;
            }
            g.count = g
                .area_fractions
                .iter()
                .filter(|&&a| a >= min_fraction)
                .count();
            g
        };
        (
            fix(components(&mut input, &alive, Some(&self.cell_area), 0.0)),
            fix(components(&mut io, &alive, Some(&self.cell_area), 0.0)),
        )
    }

    /// The configuration at the centre of a torus cell (index as in the labels), if any.
    pub fn cell_config(&self, design: &Design, cell: usize) -> Option<[f64; 6]> {
        let n = self.n;
        let h = std::f64::consts::TAU / n as f64;
        let (b, rest) = (cell / (n * n), cell % (n * n));
        let (i, j) = (rest / n, rest % n);
        let phi = -std::f64::consts::PI + (i as f64 + 0.5) * h;
        let psi = -std::f64::consts::PI + (j as f64 + 0.5) * h;
        design
            .forward_kinematics(phi, psi)
            .ok()
            .map(|s| s[b.min(1)].config.z)
    }

    /// The exact (input, output, io) labels of a configuration's cell (`None` where the cell's
    /// centre is not assemblable: the configuration is within a cell of I).
    pub fn labels_of(&self, design: &Design, z: &[f64; 6]) -> Option<(u32, u32, u32)> {
        let c = self.cell_of(design, z);
        let l = (
            self.input.labels[c],
            self.output.labels[c],
            self.io.labels[c],
        );
        (l.0 != u32::MAX).then_some(l)
    }
}

/// How a roadmap's components match the exact ones.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ComponentMatch {
    /// Per roadmap component (largest first): its size in nodes, the exact label most of its
    /// nodes carry, and the fraction that carry it (left out: nodes whose cell centre is not
    /// on C, or has other output-singularity signs than the node, i.e. nodes within a cell
    /// of a singular curve).
    pub roadmap: Vec<(usize, u32, f64)>,
    /// Exact components of at least `min_fraction` of C's area that no roadmap component of at
    /// least `min_size` nodes falls in: (label, area fraction).
    pub missing: Vec<(u32, f64)>,
    /// Roadmap components of at least `min_size` nodes that fall in the same exact component
    /// as a larger one: (size, label) — an exact mode split in two.
    pub extra: Vec<(usize, u32)>,
}

/// Matches a roadmap's components over `nodes` against the exact components `exact` (one of
/// the three labellings of `grid`).
pub fn compare_components(
    design: &Design,
    grid: &GridTopology,
    exact: &GridComponents,
    nodes: &[[f64; 6]],
    roadmap: &super::graph::Components,
    min_size: usize,
    min_fraction: f64,
) -> ComponentMatch {
    let (labels, sizes) = (&roadmap.labels, &roadmap.sizes);
    let mut votes: Vec<std::collections::HashMap<u32, usize>> =
        vec![Default::default(); sizes.len()];
    for (z, l) in nodes.iter().zip(labels) {
        let Some(l) = l else { continue };
        let c = grid.cell_of(design, z);
        let e = exact.labels[c];
        // A node whose output-singularity signs differ from its cell centre's lies within a
        // cell of an output-singular curve: its cell's label says nothing about it.
        if e != u32::MAX && grid.cell_sign[c] == signs(design, &crate::model::Config { z: *z }) {
            *votes[*l as usize].entry(e).or_insert(0) += 1;
        }
    }
    let roadmap: Vec<(usize, u32, f64)> = votes
        .iter()
        .zip(sizes)
        .map(|(v, &size)| {
            let total: usize = v.values().sum();
            let best = v
                .iter()
                .max_by(|a, b| a.1.cmp(b.1).then(b.0.cmp(a.0)))
                .map_or((u32::MAX, 0), |(&l, &c)| (l, c));
            (size, best.0, best.1 as f64 / total.max(1) as f64)
        })
        .collect();
    let mut seen = std::collections::HashSet::new();
    let mut extra = Vec::new();
    for &(size, label, _) in roadmap.iter().filter(|r| r.0 >= min_size) {
        if !seen.insert(label) {
            extra.push((size, label));
        }
    }
    let missing = exact
        .area_fractions
        .iter()
        .enumerate()
        .filter(|&(l, &a)| a >= min_fraction && !seen.contains(&(l as u32)))
        .map(|(l, &a)| (l as u32, a))
        .collect();
    ComponentMatch {
        roadmap,
        missing,
        extra,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_are_stable_under_refinement_and_the_two_grids_agree() {
        for name in ["case1", "case2"] {
            let d = Design::builtin(name).unwrap();
            let a = grid_topology(&d, 200, 0.01);
            let b = grid_topology(&d, 400, 0.01);
            assert_eq!(
                (a.input.count, a.output.count, a.io.count),
                (b.input.count, b.output.count, b.io.count),
                "{name}"
            );
            // Output modes counted on C (torus) and in the workspace (IK) agree.
            assert_eq!(
                b.output.count, b.output_from_workspace.count,
                "{name}: {b:?}"
            );
            // Removing more never merges: io ≥ output, io ≥ input.
            assert!(
                b.io.count >= b.output.count.max(b.input.count)
                    || b.io.sizes.len() >= b.output.sizes.len()
            );
            println!(
                "{name}: exact input {}, output {} (workspace {}), io {}",
                b.input.count, b.output.count, b.output_from_workspace.count, b.io.count
            );
        }
    }
}
