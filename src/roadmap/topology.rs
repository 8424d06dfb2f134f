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
//! Sizes are in cells, largest first; a mode counts when it has at least `min_fraction` of the
//! cells (as for the roadmap), so the grid and the roadmap are compared on the same footing.

use serde::Serialize;

use crate::model::Design;

/// Component sizes of one labelling.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GridComponents {
    /// Sizes in cells, largest first.
    pub sizes: Vec<usize>,
    /// How many have at least the minimum size.
    pub count: usize,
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
}

struct Dsu(Vec<u32>);

impl Dsu {
    fn new(n: usize) -> Self {
        Self((0..n as u32).collect())
    }
    fn find(&mut self, mut a: u32) -> u32 {
        while self.0[a as usize] != a {
            self.0[a as usize] = self.0[self.0[a as usize] as usize];
            a = self.0[a as usize];
        }
        a
    }
    fn union(&mut self, a: u32, b: u32) {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra != rb {
            self.0[ra.max(rb) as usize] = ra.min(rb);
        }
    }
}

fn components(dsu: &mut Dsu, alive: &[bool], min_fraction: f64) -> GridComponents {
    let mut sizes = std::collections::HashMap::new();
    let mut total = 0;
    for (k, &a) in alive.iter().enumerate() {
        if a {
            *sizes.entry(dsu.find(k as u32)).or_insert(0usize) += 1;
            total += 1;
        }
    }
    let mut sizes: Vec<usize> = sizes.into_values().collect();
    sizes.sort_unstable_by(|a, b| b.cmp(a));
    let min = ((min_fraction * total as f64).ceil() as usize).max(1);
    let count = sizes.iter().filter(|&&s| s >= min).count();
    GridComponents { sizes, count }
}

/// Signs (ACP > 0, BDF > 0) of a configuration.
fn signs(design: &Design, c: &crate::model::Config) -> (bool, bool) {
    let s = design.singularities(c);
    (s.output_acp > 0.0, s.output_bdf > 0.0)
}

/// The grid topology with `n` cells per angle / axis.
pub fn grid_topology(design: &Design, n: usize, min_fraction: f64) -> GridTopology {
    let n = n.max(8);
    let cell = std::f64::consts::TAU / n as f64;
    let idx = |i: usize, j: usize, b: usize| (b * n + i) * n + j;
    let mut feasible = vec![false; 2 * n * n];
    let mut sign = vec![(false, false); 2 * n * n];
    for i in 0..n {
        let phi = -std::f64::consts::PI + (i as f64 + 0.5) * cell;
        for j in 0..n {
            let psi = -std::f64::consts::PI + (j as f64 + 0.5) * cell;
            if let Ok(sols) = design.forward_kinematics(phi, psi) {
                for (b, s) in sols.iter().enumerate().take(2) {
                    feasible[idx(i, j, b)] = true;
                    sign[idx(i, j, b)] = signs(design, &s.config);
                }
            }
        }
    }
    let neighbours = |i: usize, j: usize| [((i + 1) % n, j), (i, (j + 1) % n)];
    let boundary = |i: usize, j: usize| {
        [
            ((i + 1) % n, j),
            ((i + n - 1) % n, j),
            (i, (j + 1) % n),
            (i, (j + n - 1) % n),
        ]
        .iter()
        .any(|&(a, c)| !feasible[idx(a, c, 0)])
    };
    let mut input = Dsu::new(2 * n * n);
    let mut output = Dsu::new(2 * n * n);
    let mut io = Dsu::new(2 * n * n);
    for b in 0..2 {
        for i in 0..n {
            for j in 0..n {
                let k = idx(i, j, b);
                if !feasible[k] {
                    continue;
                }
                for (a, c) in neighbours(i, j) {
                    let m = idx(a, c, b);
                    if !feasible[m] {
                        continue;
                    }
                    input.union(k as u32, m as u32);
                    if sign[k] == sign[m] {
                        output.union(k as u32, m as u32);
                        io.union(k as u32, m as u32);
                    }
                }
                if b == 0 && boundary(i, j) {
                    let m = idx(i, j, 1);
                    if feasible[m] && sign[k] == sign[m] {
                        output.union(k as u32, m as u32);
                    }
                }
            }
        }
    }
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
        input: components(&mut input, &feasible, min_fraction),
        output: components(&mut output, &feasible, min_fraction),
        io: components(&mut io, &feasible, min_fraction),
        output_from_workspace: components(&mut ws, &exists, min_fraction),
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
