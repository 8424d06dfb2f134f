//! Edges that follow C: the radius graph's chords of ℝ⁶ that stand for paths on C, and the
//! ones that do not (off-C chords through ambient space between parts of C that are close in ℝ⁶).
//!
//! An edge of the radius graph is a chord c(t) = (1 − t) c0 + t c1 of ℝ⁶. The paper weighs it
//! by the chord's distance to I, on the heuristic that the chord approximates the geodesic of
//! C between its ends. That fails when r(ε) ≈ 5.24 ε exceeds the length of a bottleneck of C
//! (at the paper's ε = W/2, r ≈ 2.6 W > 2 W): the chord then jumps between two sheets of C
//! that are close in ℝ⁶ without any path on C between them near the chord. Two tests decide
//! what an edge stands for (`docs/roadmap.md` has the arguments in full):
//!
//! 1. **Tube test.** The chord is sampled at t_k = k/(m + 1), k = 1..m, with spacing
//!    |c1 − c0|/(m + 1) ≤ h, and each c(t_k) is projected onto C by minimum-norm Gauss–Newton
//!    ([`crate::model::projection`]). The edge follows C when every projection converges and
//!    lands within the tube radius δ of its chord point. Then the projected points p_0 = c0,
//!    p_1, …, p_m, p_{m+1} = c1 are consecutive points of C at most h + 2δ apart, and the
//!    polyline through them is the path on C that the edge stands for. With δ = ε and h = ε
//!    (the defaults, [`ChordTest::for_epsilon`]): a chord between two sheets that are locally
//!    parallel at distance b has a point at distance b/2 from C, and b ≥ 2W (the shortest
//!    bottleneck) ≥ 4ε for ε ≤ W/2, so it fails by a factor of two; a chord of length L ≤ r
//!    inside one sheet with curvature radius R deviates from C by its sagitta ≈ L²/(8R),
//!    within δ = ε wherever R ≥ r²/(8ε) ≈ 3.4 ε. Edges that fail are removed from the graph
//!    for every T (they stand for no path on C), counted by cause.
//! 2. **Sign test.** On C, sign(g) = sign(cross(F − C, F − D)) is the assembly branch, and g is
//!    continuous on C and vanishes exactly on I. So every path on C between configurations
//!    with opposite signs of g crosses I (intermediate value theorem), and so does a projected
//!    polyline whose interior points change sign. Such an edge stands for a path through I:
//!    its clearance is 0. It stays in the graph (planning without avoidance and the output
//!    modes may use it) and is pruned at every T > 0.

use rayon::prelude::*;
use serde::Serialize;

use crate::model::{Config, Design};

use super::graph::RadiusGraph;
use crate::progress::Control;

/// Parameters of the tube test.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ChordTest {
    /// Tube radius δ: every sampled chord point must project onto C within δ.
    pub tube: f64,
    /// Largest spacing h of the sampled chord points.
    pub spacing: f64,
}

impl ChordTest {
    /// δ = h = ε (see the module docs for why).
    pub fn for_epsilon(epsilon: f64) -> Self {
        Self {
            tube: epsilon,
            spacing: epsilon,
        }
    }
}

/// What an edge stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum ChordVerdict {
    /// A path on C that keeps the sign of g.
    Follows,
    /// A path on C that crosses I (opposite signs of g at the ends, or along the projection).
    CrossesI,
    /// A sampled chord point is farther than δ from C: an off-C chord through ambient space.
    OutsideTube,
    /// A projection did not converge (counted; the edge is removed, conservatively).
    ProjectionFailed,
}

/// What the two tests found over a graph.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct ChordStats {
    /// Tube radius δ used.
    pub tube: f64,
    /// Chord sampling spacing h used.
    pub spacing: f64,
    /// Undirected edges tested.
    pub edges_tested: usize,
    /// Chord points projected.
    pub projections: usize,
    /// Removed: a chord point farther than δ from C.
    pub removed_outside_tube: usize,
    /// Removed: a projection failed to converge.
    pub removed_projection_failed: usize,
    /// Kept with clearance 0: ends on opposite assembly branches.
    pub crossing_i_opposite_ends: usize,
    /// Kept with clearance 0: ends on the same branch, but the projected path changes sign.
    pub crossing_i_along_projection: usize,
    /// Kept edges whose ends agree in the signs of ACP and BDF but whose projection does not:
    /// they cross an output singularity twice (read at the ends alone they would not).
    pub crossing_output_along_projection: usize,
    /// Largest distance from a chord point to C among the edges that follow C.
    pub max_tube_distance_kept: f64,
}

/// Signs (assembly branch: cross(F − C, F − D) > 0, i.e. g > 0 on C; ACP > 0; BDF > 0) of a
/// configuration.
pub fn signs_of(design: &Design, z: &[f64; 6]) -> (bool, bool, bool) {
    let s = design.singularities(&Config { z: *z });
    (s.input_cdf > 0.0, s.output_acp > 0.0, s.output_bdf > 0.0)
}

/// What a chord was found to be.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChordFinding {
    /// The verdict.
    pub verdict: ChordVerdict,
    /// Largest distance from a sampled chord point to C.
    pub worst: f64,
    /// Whether the ends or the projected points differ in the signs of ACP or BDF.
    pub crosses_output: bool,
}

/// The verdict on the chord a → b whose ends have the signs `ends` ([`signs_of`]);
/// `projections` counts the points projected.
pub fn chord_verdict(
    design: &Design,
    a: &[f64; 6],
    b: &[f64; 6],
    ends: ((bool, bool, bool), (bool, bool, bool)),
    test: &ChordTest,
    projections: &mut usize,
) -> ChordFinding {
    let length = crate::model::config::distance(a, b);
    let m = ((length / test.spacing).ceil() as usize)
        .saturating_sub(1)
        .max(1);
    let (sa, sb) = ends;
    let mut crosses = sa.0 != sb.0;
    let mut crosses_output = (sa.1, sa.2) != (sb.1, sb.2);
    let mut worst: f64 = 0.0;
    let found = |verdict, worst, crosses_output| ChordFinding {
        verdict,
        worst,
        crosses_output,
    };
    for k in 1..=m {
        let t = k as f64 / (m + 1) as f64;
        let c: [f64; 6] = std::array::from_fn(|i| a[i] + t * (b[i] - a[i]));
        *projections += 1;
        match design.project_onto_c(&c) {
            Ok(p) => {
                worst = worst.max(p.distance);
                if p.distance > test.tube {
                    return found(ChordVerdict::OutsideTube, worst, true);
                }
                let s = signs_of(design, &p.z_in_base);
                crosses |= s.0 != sa.0;
                crosses_output |= (s.1, s.2) != (sa.1, sa.2);
            }
            Err(_) => return found(ChordVerdict::ProjectionFailed, worst, true),
        }
    }
    let verdict = if crosses {
        ChordVerdict::CrossesI
    } else {
        ChordVerdict::Follows
    };
    found(verdict, worst, crosses_output)
}

/// Per undirected edge of a filtered graph (in [`RadiusGraph::undirected_edges`] order).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct EdgeFlags {
    /// The edge stands for a path through I (clearance 0).
    pub crosses_i: Vec<bool>,
    /// The edge crosses an output singularity (at its ends or along its projection).
    pub crosses_output: Vec<bool>,
}

/// The output-singularity flags from the end points alone (for a graph whose chords were not
/// projected, the paper's variant).
pub fn output_flags_from_ends(design: &Design, graph: &RadiusGraph) -> Vec<bool> {
    let signs: Vec<(bool, bool, bool)> = graph
        .nodes
        .par_iter()
        .map(|z| signs_of(design, z))
        .collect();
    graph
        .undirected_edges()
        .iter()
        .map(|&(i, j, _)| {
            let (a, b) = (signs[i as usize], signs[j as usize]);
            (a.1, a.2) != (b.1, b.2)
        })
        .collect()
}

/// The graph with the edges that do not follow C removed, the flags of the remaining edges,
/// and the counts.
pub fn remove_off_c_chords(
    design: &Design,
    graph: RadiusGraph,
    test: &ChordTest,
    control: &Control,
) -> (RadiusGraph, EdgeFlags, ChordStats) {
    let n = graph.nodes.len();
    let signs: Vec<(bool, bool, bool)> = graph
        .nodes
        .par_iter()
        .map(|z| signs_of(design, z))
        .collect();
    let branch: Vec<bool> = signs.iter().map(|s| s.0).collect();
    control.begin(n);
    // Verdicts on the slots (i, j) with j > i, per node.
    let per_node: Vec<(Vec<ChordFinding>, usize, f64)> = (0..n)
        .into_par_iter()
        .map(|i| {
            let mut projections = 0;
            let mut worst: f64 = 0.0;
            let out = graph
                .edges_of(i)
                .filter(|&(j, _)| j > i)
                .map(|(j, _)| {
                    let f = chord_verdict(
                        design,
                        &graph.nodes[i],
                        &graph.nodes[j],
                        (signs[i], signs[j]),
                        test,
                        &mut projections,
                    );
                    if matches!(f.verdict, ChordVerdict::Follows | ChordVerdict::CrossesI) {
                        worst = worst.max(f.worst);
                    }
                    f
                })
                .collect();
            control.tick();
            (out, projections, worst)
        })
        .collect();
    let mut stats = ChordStats {
        tube: test.tube,
        spacing: test.spacing,
        ..ChordStats::default()
    };
    for (v, p, w) in &per_node {
        stats.projections += p;
        stats.max_tube_distance_kept = stats.max_tube_distance_kept.max(*w);
        for f in v {
            stats.edges_tested += 1;
            match f.verdict {
                ChordVerdict::Follows => {}
                ChordVerdict::CrossesI => {}
                ChordVerdict::OutsideTube => stats.removed_outside_tube += 1,
                ChordVerdict::ProjectionFailed => stats.removed_projection_failed += 1,
            }
        }
    }
    // The verdict of any slot: from i's own list for j > i, else from j's list.
    let verdict = |i: usize, j: usize| -> ChordFinding {
        let (lo, hi) = if i < j { (i, j) } else { (j, i) };
        let (a, b) = (graph.offsets[lo] as usize, graph.offsets[lo + 1] as usize);
        let row = &graph.neighbors[a..b];
        let first_above = row.partition_point(|&k| (k as usize) <= lo);
        let pos = row
            .binary_search(&(hi as u32))
            .expect("the radius graph is symmetric");
        per_node[lo].0[pos - first_above]
    };
    let mut offsets = Vec::with_capacity(n + 1);
    let mut neighbors = Vec::new();
    let mut lengths = Vec::new();
    let mut flags = EdgeFlags::default();
    offsets.push(0u32);
    for i in 0..n {
        let (a, b) = (graph.offsets[i] as usize, graph.offsets[i + 1] as usize);
        for k in a..b {
            let j = graph.neighbors[k] as usize;
            let f = verdict(i, j);
            if matches!(f.verdict, ChordVerdict::Follows | ChordVerdict::CrossesI) {
                neighbors.push(j as u32);
                lengths.push(graph.lengths[k]);
                if j > i {
                    let c = f.verdict == ChordVerdict::CrossesI;
                    flags.crosses_i.push(c);
                    flags.crosses_output.push(f.crosses_output);
                    if f.crosses_output && (signs[i].1, signs[i].2) == (signs[j].1, signs[j].2) {
                        stats.crossing_output_along_projection += 1;
                    }
                    if c {
                        if branch[i] == branch[j] {
                            stats.crossing_i_along_projection += 1;
                        } else {
                            stats.crossing_i_opposite_ends += 1;
                        }
                    }
                }
            }
        }
        offsets.push(neighbors.len() as u32);
    }
    let filtered = RadiusGraph {
        nodes: graph.nodes,
        offsets,
        neighbors,
        lengths,
        radius: graph.radius,
    };
    (filtered, flags, stats)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_short_chord_follows_c_and_a_chord_between_branches_crosses_i() {
        let d = Design::builtin("case2").unwrap();
        let fk = d.forward_kinematics(1.0, -0.5).unwrap();
        let near = d.forward_kinematics(1.02, -0.49).unwrap();
        let test = ChordTest::for_epsilon(0.05);
        let mut n = 0;
        let (a, b) = (fk[0].config.z, near[0].config.z);
        let br = (signs_of(&d, &a), signs_of(&d, &b));
        assert_eq!(br.0, br.1);
        let f = chord_verdict(&d, &a, &b, br, &test, &mut n);
        assert_eq!(f.verdict, ChordVerdict::Follows);
        assert!(f.worst < 1e-3 && n >= 1 && !f.crosses_output);
        // The two FK solutions at the same inputs are on opposite branches.
        let (a, b) = (fk[0].config.z, fk[1].config.z);
        let br = (signs_of(&d, &a), signs_of(&d, &b));
        assert_ne!(br.0.0, br.1.0);
        let wide = ChordTest::for_epsilon(10.0);
        let f = chord_verdict(&d, &a, &b, br, &wide, &mut n);
        assert_eq!(f.verdict, ChordVerdict::CrossesI);
    }

    #[test]
    fn a_chord_far_from_c_is_outside_the_tube() {
        // The two FK solutions at the same inputs differ only in P; the chord's midpoint
        // has the mean P, which is far from C when the two P are far apart.
        let d = Design::builtin("case2").unwrap();
        let fk = d.forward_kinematics(1.0, -0.5).unwrap();
        let (a, b) = (fk[0].config.z, fk[1].config.z);
        let gap = crate::model::config::distance(&a, &b);
        assert!(gap > 0.2, "{gap}");
        let test = ChordTest::for_epsilon(0.05 * gap);
        let mut n = 0;
        let br = (signs_of(&d, &a), signs_of(&d, &b));
        let f = chord_verdict(&d, &a, &b, br, &test, &mut n);
        assert_eq!(
            f.verdict,
            ChordVerdict::OutsideTube,
            "worst distance {}",
            f.worst
        );
    }
}
