//! Planning on a built roadmap: snap start and goal to nodes of the same input mode, A* with
//! the Euclidean heuristic (over the pruned graph when avoiding input singularities, over the
//! whole radius graph otherwise), densify the node path and project it back onto C, count the
//! output singularities it crosses ([`super::crossings`]). Shortening the result on C is
//! [`super::shorten`]'s.
//!
//! A [`Planner`] is built once per roadmap (and so per threshold: a new T is a new
//! [`Roadmap`]) and kept for every query: its directed edge masks come from the CSR's own
//! structure ([`RadiusGraph::undirected_index`], linear in the edges), its components from the
//! roadmap's modes. A planner that answers many queries (the app while a marker is dragged,
//! `fivebar bench plan`) prepares for them once ([`Planner::prepare_for_queries`]): landmark
//! bounds for A* ([`super::graph::landmarks`]: the same paths, fewer nodes expanded) and a
//! KD-tree of the nodes for snapping (the same nodes, without a scan of all of them); a
//! one-off plan (`fivebar plan`) does not wait for either.

use std::sync::Arc;
use std::time::Instant;

use serde::Serialize;

use crate::manifold::kdtree::KdTree;
use crate::model::{Config, Design, FiveBarSystem};

use super::crossings::{OutputCrossings, output_crossings};
use super::graph::{
    Components, DEFAULT_LANDMARKS, Landmarks, RadiusGraph, astar, components, directed_mask,
};
use super::roadmap::Roadmap;
use super::shorten::{ShortenReport, Shortener};
use crate::progress::Control;

/// Spacing at which output-singularity crossings are counted along a path
/// ([`super::crossings`]): the shortened path's spacing.
pub const CROSSING_SPACING: f64 = super::shorten::DEFAULT_SPACING;

/// Why a plan failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// The start or goal is not on C.
    #[error(
        "the {which} configuration is not on the configuration space (relative residual {residual:e})"
    )]
    NotOnManifold {
        /// "start" or "goal".
        which: &'static str,
        /// Its residual.
        residual: f64,
    },
    /// No roadmap node within the radius.
    #[error(
        "no roadmap node within r = {radius:.4} of the {which} configuration (nearest at {distance:.4})"
    )]
    NoNodeNear {
        /// "start" or "goal".
        which: &'static str,
        /// Distance to the nearest usable node.
        distance: f64,
        /// The graph radius.
        radius: f64,
    },
    /// Start and goal in different input modes.
    #[error(
        "start and goal lie in different input modes ({start_mode} and {goal_mode}): no motion \
         between them keeps clear of the input singularities at this threshold"
    )]
    DifferentInputModes {
        /// Start's mode, numbered from 1 as the legends number them.
        start_mode: u32,
        /// Goal's mode, numbered from 1.
        goal_mode: u32,
    },
    /// The start or goal lies inside the kerf around the input singularities, where no input
    /// mode is (its nearest roadmap node is closer to I than T, or was pruned away), and the
    /// nearest nodes that have a mode put start and goal in different ones.
    #[error(
        "the {which} lies inside the kerf: its nearest roadmap node is {clearance:.4} from the \
         input singularities, closer than T = {threshold:.4}, so it has no input mode. Move it \
         away from I, plan at a smaller T, or plan without avoidance"
    )]
    InsideKerf {
        /// "start" or "goal".
        which: &'static str,
        /// Clearance of its nearest roadmap node (upper end of the node's bracket).
        clearance: f64,
        /// The roadmap's T.
        threshold: f64,
    },
    /// No path (only without avoidance, in a disconnected radius graph).
    #[error("no path between the start and goal nodes in the radius graph")]
    NoPath,
    /// Shortening the path failed (or was cancelled).
    #[error("shortening the path: {0}")]
    Shorten(String),
    /// The shortener was made for another threshold than the plan needs.
    #[error(
        "the shortener keeps T = {shortener}, but this plan needs T = {needed} \
         (avoiding input singularities: the roadmap's T; not avoiding: 0)"
    )]
    ShortenerThreshold {
        /// The shortener's T.
        shortener: f64,
        /// The plan's T.
        needed: f64,
    },
}

/// A planned path.
#[derive(Clone, Debug, Serialize)]
pub struct PlanResult {
    /// Whether input singularities were avoided.
    pub avoid: bool,
    /// |start − goal| in ℝ⁶.
    pub ambient_distance: f64,
    /// Length of `path`: the shortened path when shortening ran, else the graph path.
    pub path_length: f64,
    /// Length of the graph path on C (`path_graph`).
    pub path_length_graph: f64,
    /// Length of the node path as chords (start and goal snapping segments included).
    pub node_path_length: f64,
    /// Roadmap nodes visited.
    pub nodes: Vec<usize>,
    /// The path: shortened on C when shortening ran, else `path_graph` (base frame).
    pub path: Vec<[f64; 6]>,
    /// The graph path: the node path densified and projected onto C (base frame).
    pub path_graph: Vec<[f64; 6]>,
    /// Output singularities crossed along `path` (sign changes of ACP and BDF at
    /// [`CROSSING_SPACING`]) and the working modes passed through.
    pub output_crossings: OutputCrossings,
    /// The same along `path_graph`.
    pub output_crossings_graph: OutputCrossings,
    /// How `path` was shortened (`None`: not shortened).
    pub shortening: Option<ShortenReport>,
    /// Smallest node clearance along the node path.
    pub min_node_clearance: f64,
    /// Densified points whose projection onto C failed (kept as chord points, off C).
    pub projection_failures: usize,
    /// The A* query alone, milliseconds.
    pub query_ms: f64,
}

/// A roadmap ready for queries, built once and kept (module doc).
pub struct Planner {
    design: Design,
    system: FiveBarSystem,
    roadmap: Arc<Roadmap>,
    /// Per directed CSR edge: kept at T.
    pruned: Vec<bool>,
    /// Per directed CSR edge: every edge (planning without avoidance).
    all: Vec<bool>,
    /// Components of the whole radius graph (made on the first plan without avoidance).
    all_components: std::sync::OnceLock<Components>,
    /// What [`Planner::prepare_for_queries`] made (until then A* uses the Euclidean bound
    /// alone and a snap scans every node).
    prepared: std::sync::OnceLock<Prepared>,
}

/// A planner's preparation for many queries.
struct Prepared {
    /// Landmark bounds over the pruned mask and over every edge.
    landmarks: [Landmarks; 2],
    /// A KD-tree of the nodes, for snapping.
    node_tree: KdTree<6>,
}

impl Planner {
    /// Prepares the directed masks and the input modes (the components of the whole radius
    /// graph wait for the first plan without avoidance).
    pub fn new(design: &Design, roadmap: Arc<Roadmap>) -> Self {
        let graph = roadmap.graph();
        let pruned = directed_mask(graph, roadmap.keep());
        roadmap.input_modes();
        Self {
            design: design.clone(),
            system: design.system(),
            pruned,
            all: vec![true; graph.neighbors.len()],
            all_components: std::sync::OnceLock::new(),
            prepared: std::sync::OnceLock::new(),
            roadmap,
        }
    }

    /// Prepares for many queries, once: [`DEFAULT_LANDMARKS`] landmarks per keep mask (the
    /// pruned graph's input modes, the whole graph's components) with their graph distances,
    /// which every later A* query uses, and the KD-tree of the nodes every later snap uses.
    /// The three run in parallel (16 Dijkstra searches in all). Returns the milliseconds
    /// spent (0 when already prepared).
    pub fn prepare_for_queries(&self) -> f64 {
        if self.prepared.get().is_some() {
            return 0.0;
        }
        let t = Instant::now();
        let graph = self.graph();
        let select = |mask: &[bool], labels: &[Option<u32>]| {
            Landmarks::select(graph, mask, |i| labels[i].is_some(), DEFAULT_LANDMARKS)
        };
        let ((avoiding, free), node_tree) = rayon::join(
            || {
                rayon::join(
                    || select(&self.pruned, &self.input_modes().labels),
                    || select(&self.all, &self.all_components().labels),
                )
            },
            || KdTree::new(&graph.nodes),
        );
        let _ = self.prepared.set(Prepared {
            landmarks: [avoiding, free],
            node_tree,
        });
        t.elapsed().as_secs_f64() * 1e3
    }

    fn all_components(&self) -> &Components {
        self.all_components.get_or_init(|| {
            let everything = vec![true; self.roadmap.keep().len()];
            components(self.graph(), &everything, true)
        })
    }

    /// The roadmap it plans on.
    pub fn roadmap(&self) -> &Arc<Roadmap> {
        &self.roadmap
    }

    /// The design it plans for.
    pub fn design(&self) -> &Design {
        &self.design
    }

    fn graph(&self) -> &RadiusGraph {
        self.roadmap.graph()
    }

    /// The input-mode label of every node (`None`: removed as isolated).
    pub fn input_modes(&self) -> &Components {
        self.roadmap.input_modes()
    }

    /// The nearest roadmap node to `c` among those `usable` accepts, and its distance.
    fn nearest_node(&self, c: &Config, usable: impl Fn(usize) -> bool) -> Option<(usize, f64)> {
        self.graph()
            .nodes
            .iter()
            .enumerate()
            .filter(|(i, _)| usable(*i))
            .map(|(i, z)| (i, Config { z: *z }.distance(c)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
    }

    fn snap(
        &self,
        which: &'static str,
        c: &Config,
        comps: &Components,
    ) -> Result<usize, PlanError> {
        let residual = self.design.relative_residual(&self.system, c);
        if residual > 1e-6 {
            return Err(PlanError::NotOnManifold { which, residual });
        }
        let usable = |i: usize| comps.labels[i].is_some();
        let radius = self.graph().radius;
        // With the node tree, the usable nodes within the radius (the nearest of them, ties
        // to the lower index, as the scan decides); the scan where there is no tree or none
        // is that near (then only to say how far the nearest is).
        let near = self.prepared.get().and_then(|prepared| {
            let mut within = Vec::new();
            prepared.node_tree.within(&c.z, radius, &mut within);
            within
                .into_iter()
                .filter(|&i| usable(i))
                .map(|i| {
                    (
                        i,
                        Config {
                            z: self.graph().nodes[i],
                        }
                        .distance(c),
                    )
                })
                .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)))
        });
        let (best, d) = match near {
            Some(found) => found,
            None => self.nearest_node(c, usable).ok_or(PlanError::NoNodeNear {
                which,
                distance: f64::INFINITY,
                radius,
            })?,
        };
        if d > self.graph().radius {
            return Err(PlanError::NoNodeNear {
                which,
                distance: d,
                radius: self.graph().radius,
            });
        }
        Ok(best)
    }

    /// Plans from `start` to `goal` on the graph (no shortening).
    pub fn plan(
        &self,
        start: &Config,
        goal: &Config,
        avoid: bool,
    ) -> Result<PlanResult, PlanError> {
        self.plan_with(start, goal, avoid, None, &Control::default())
    }

    /// Plans from `start` to `goal` and shortens the graph path on C with `shortener`, which
    /// must keep the plan's threshold: the roadmap's T when avoiding, 0 when not.
    pub fn plan_shortened(
        &self,
        start: &Config,
        goal: &Config,
        avoid: bool,
        shortener: &Shortener,
        control: &Control,
    ) -> Result<PlanResult, PlanError> {
        let needed = if avoid { self.roadmap.threshold() } else { 0.0 };
        let has = shortener.options().threshold;
        if has != needed {
            return Err(PlanError::ShortenerThreshold {
                shortener: has,
                needed,
            });
        }
        self.plan_with(start, goal, avoid, Some(shortener), control)
    }

    fn plan_with(
        &self,
        start: &Config,
        goal: &Config,
        avoid: bool,
        shortener: Option<&Shortener>,
        control: &Control,
    ) -> Result<PlanResult, PlanError> {
        let comps = if avoid {
            self.input_modes()
        } else {
            self.all_components()
        };
        let s = self.snap("start", start, comps)?;
        let g = self.snap("goal", goal, comps)?;
        let (ls, lg) = (
            comps.labels[s].expect("snapped"),
            comps.labels[g].expect("snapped"),
        );
        if avoid && ls != lg {
            // Inside the kerf, the nearest labelled node can be any mode's: say so first.
            for (which, c) in [("start", start), ("goal", goal)] {
                let (k, _) = self.nearest_node(c, |_| true).expect("a roadmap has nodes");
                let clearance = self.roadmap.node_clearance().hi[k];
                let threshold = self.roadmap.threshold();
                if clearance < threshold || self.input_modes().labels[k].is_none() {
                    return Err(PlanError::InsideKerf {
                        which,
                        clearance,
                        threshold,
                    });
                }
            }
            return Err(PlanError::DifferentInputModes {
                start_mode: super::modes::NodeModes::display_label(ls),
                goal_mode: super::modes::NodeModes::display_label(lg),
            });
        }
        let mask = if avoid { &self.pruned } else { &self.all };
        let t = Instant::now();
        let graph = self.graph();
        let landmarks = self
            .prepared
            .get()
            .map(|p| &p.landmarks[usize::from(!avoid)]);
        let (nodes, len) = astar(graph, mask, s, g, landmarks).ok_or(PlanError::NoPath)?;
        let query_ms = t.elapsed().as_secs_f64() * 1e3;
        let mut coarse = vec![start.z];
        coarse.extend(nodes.iter().map(|&i| graph.nodes[i]));
        coarse.push(goal.z);
        let node_path_length = len
            + start.distance(&Config { z: graph.nodes[s] })
            + goal.distance(&Config { z: graph.nodes[g] });
        let (path_graph, projection_failures) = self.densify(&coarse, graph.radius / 16.0);
        let path_length_graph = super::shorten::polyline_length(&path_graph);
        let output_crossings_graph = output_crossings(&self.design, &path_graph, CROSSING_SPACING);
        let (path, shortening) = match shortener {
            Some(sh) => {
                let r = sh
                    .shorten(&path_graph, control)
                    .map_err(|e| PlanError::Shorten(e.to_string()))?;
                (r.path, Some(r.report))
            }
            None => (path_graph.clone(), None),
        };
        let output_crossings = if shortening.is_some() {
            output_crossings(&self.design, &path, CROSSING_SPACING)
        } else {
            output_crossings_graph.clone()
        };
        Ok(PlanResult {
            avoid,
            ambient_distance: start.distance(goal),
            path_length: super::shorten::polyline_length(&path),
            path_length_graph,
            node_path_length,
            min_node_clearance: nodes
                .iter()
                .map(|&i| self.roadmap.node_clearance().hi[i])
                .fold(f64::INFINITY, f64::min),
            nodes,
            path,
            path_graph,
            output_crossings,
            output_crossings_graph,
            shortening,
            projection_failures,
            query_ms,
        })
    }

    /// Interpolates each segment at spacing ≤ `step` and projects the points onto C
    /// ([`Design::project_onto_c`]); returns the path and the number of points whose projection
    /// failed (kept as chord points, off C, and counted).
    fn densify(&self, coarse: &[[f64; 6]], step: f64) -> (Vec<[f64; 6]>, usize) {
        let mut out = vec![coarse[0]];
        let mut failures = 0;
        for w in coarse.windows(2) {
            let d = Config { z: w[0] }.distance(&Config { z: w[1] });
            let k = (d / step).ceil().max(1.0) as usize;
            for j in 1..=k {
                let t = j as f64 / k as f64;
                let z: [f64; 6] = std::array::from_fn(|i| w[0][i] + t * (w[1][i] - w[0][i]));
                if j == k {
                    out.push(w[1]);
                } else {
                    match self.design.project_onto_c(&z) {
                        Ok(p) => out.push(p.z_in_base),
                        Err(_) => {
                            failures += 1;
                            out.push(z);
                        }
                    }
                }
            }
        }
        (out, failures)
    }
}

/// What a designer must know when a planned path comes closer to I than the threshold T it was
/// planned for, given its clearances at evenly spaced points from start to goal (as
/// [`clearance_along`] returns them); `None` when it keeps T. The graph's edges keep T as
/// chords; the path runs on C within the tube around them, and its first and last legs join
/// start and goal to their nearest nodes, which no threshold constrains: a start or goal
/// inside the kerf cannot be reached keeping T at all.
pub fn kerf_warning(clearance_along_path: &[f64], threshold: f64) -> Option<String> {
    let min = clearance_along_path
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    if threshold <= 0.0 || clearance_along_path.is_empty() || min >= threshold {
        return None;
    }
    let (start, goal) = (
        clearance_along_path[0],
        clearance_along_path[clearance_along_path.len() - 1],
    );
    let ends = match (start < threshold, goal < threshold) {
        (true, true) => format!(
            "start ({start:.4}) and goal ({goal:.4}) both lie inside the kerf, so no path between \
             them keeps T"
        ),
        (true, false) => {
            format!("the start itself lies inside the kerf ({start:.4} from I), so no path keeps T")
        }
        (false, true) => {
            format!("the goal itself lies inside the kerf ({goal:.4} from I), so no path keeps T")
        }
        (false, false) => format!(
            "start and goal keep T ({start:.4}, {goal:.4}); the path leaves it between edges, \
             where it runs on C inside the tube around the graph's chords"
        ),
    };
    Some(format!(
        "the path comes within {min:.4} of the input singularities, closer than T = \
         {threshold:.4}: {ends}"
    ))
}

/// Clearance (distance to I, 24-path homotopy) at `n` evenly spaced points of a path, and the
/// number of failed paths (counted, never dropped). Sets up its own solver; with one at hand
/// (a [`super::shorten::Shortener`]'s), use [`clearance_along_with`].
pub fn clearance_along(
    design: &Design,
    path: &[[f64; 6]],
    n: usize,
    seed: u64,
) -> Result<(Vec<f64>, usize), crate::nag::critical::CriticalError> {
    let solver =
        super::clearance::ClearanceSolver::new(design, seed, &crate::nag::SolveOptions::default())?;
    Ok(clearance_along_with(&solver, path, n))
}

/// [`clearance_along`] with a solver already set up.
pub fn clearance_along_with(
    solver: &super::clearance::ClearanceSolver,
    path: &[[f64; 6]],
    n: usize,
) -> (Vec<f64>, usize) {
    let n = n.min(path.len()).max(1);
    let mut out = Vec::with_capacity(n);
    let mut failures = 0;
    for k in 0..n {
        let idx = if n == 1 {
            0
        } else {
            k * (path.len() - 1) / (n - 1)
        };
        let c = solver.point(&Config { z: path[idx] }, crate::nag::Parallelism::Rayon);
        failures += c.counts.failed;
        out.push(c.min_distance.unwrap_or(f64::INFINITY));
    }
    (out, failures)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kerf_warnings_name_the_cause() {
        assert_eq!(kerf_warning(&[0.9, 0.7, 0.8], 0.5), None);
        assert_eq!(kerf_warning(&[0.9, 0.1, 0.8], 0.0), None);
        let w = kerf_warning(&[0.9, 0.6, 0.39], 0.55).unwrap();
        assert!(
            w.contains("within 0.3900") && w.contains("goal itself"),
            "{w}"
        );
        let w = kerf_warning(&[0.9, 0.4, 0.8], 0.55).unwrap();
        assert!(w.contains("between edges"), "{w}");
    }
    use crate::roadmap::graph::RadiusGraph;
    use crate::roadmap::prune::Brackets;

    /// A roadmap on `g` with every node at clearance 1 and the edges `keep`.
    fn roadmap_of(g: &RadiusGraph, keep: Vec<bool>) -> Arc<Roadmap> {
        roadmap_with_clearance(g, keep, vec![1.0; g.nodes.len()])
    }

    /// A roadmap on `g` (T = 0.1) with the node clearances `clearance` and the edges `keep`.
    fn roadmap_with_clearance(
        g: &RadiusGraph,
        keep: Vec<bool>,
        clearance: Vec<f64>,
    ) -> Arc<Roadmap> {
        let m = g.n_edges();
        Arc::new(Roadmap::from_parts(
            0.05,
            0.1,
            g.clone(),
            Brackets {
                lo: clearance.clone(),
                hi: clearance,
            },
            Brackets {
                lo: vec![1.0; m],
                hi: vec![1.0; m],
            },
            keep,
            vec![false; m],
        ))
    }

    /// FK configurations of one branch of Case 1 on a coarse input grid (a chart of C).
    fn grid_roadmap(d: &Design) -> RadiusGraph {
        let mut nodes = Vec::new();
        for i in 0..40 {
            for j in 0..40 {
                let (phi, psi) = (-3.1 + 0.155 * f64::from(i), -3.1 + 0.155 * f64::from(j));
                if let Ok(s) = d.forward_kinematics(phi, psi) {
                    nodes.push(s[0].config.z);
                }
            }
        }
        RadiusGraph::build(nodes, 0.25)
    }

    #[test]
    fn plans_follow_the_graph_and_stay_on_c() {
        let d = Design::builtin("case1").unwrap();
        let g = grid_roadmap(&d);
        let p = Planner::new(&d, roadmap_of(&g, vec![true; g.n_edges()]));
        let big = p
            .input_modes()
            .labels
            .iter()
            .position(|l| *l == Some(0))
            .unwrap();
        let other = p
            .input_modes()
            .labels
            .iter()
            .enumerate()
            .filter(|(_, l)| **l == Some(0))
            .map(|(i, _)| i)
            .max_by(|&a, &b| {
                let da = Config { z: g.nodes[a] }.distance(&Config { z: g.nodes[big] });
                let db = Config { z: g.nodes[b] }.distance(&Config { z: g.nodes[big] });
                da.total_cmp(&db)
            })
            .unwrap();
        let (s, t) = (Config { z: g.nodes[big] }, Config { z: g.nodes[other] });
        let r = p.plan(&s, &t, true).unwrap();
        assert!(r.path_length >= r.ambient_distance - 1e-12);
        assert!(r.node_path_length >= r.ambient_distance - 1e-9);
        let sys = d.system();
        for z in &r.path {
            assert!(d.relative_residual(&sys, &Config { z: *z }) < 1e-10);
        }
        // Cutting every edge leaves only isolated nodes: nothing to snap to.
        let p2 = Planner::new(&d, roadmap_of(&g, vec![false; g.n_edges()]));
        assert!(matches!(
            p2.plan(&s, &t, true),
            Err(PlanError::NoNodeNear { .. })
        ));
        // A point off C is refused.
        let mut off = s;
        off.z[0] += 0.1;
        assert!(matches!(
            p.plan(&off, &t, true),
            Err(PlanError::NotOnManifold { .. })
        ));
    }

    #[test]
    fn different_input_modes_are_refused() {
        let d = Design::builtin("case1").unwrap();
        let g = grid_roadmap(&d);
        // Keep only edges between nodes with x of the same sign: at least two modes.
        let keep: Vec<bool> = g
            .undirected_edges()
            .iter()
            .map(|&(i, j, _)| (g.nodes[i as usize][0] > 0.2) == (g.nodes[j as usize][0] > 0.2))
            .collect();
        let p = Planner::new(&d, roadmap_of(&g, keep));
        let labels = &p.input_modes().labels;
        let a = (0..g.nodes.len())
            .find(|&i| labels[i].is_some() && g.nodes[i][0] > 0.5)
            .unwrap();
        let b = (0..g.nodes.len())
            .find(|&i| labels[i].is_some() && g.nodes[i][0] < -0.1)
            .unwrap();
        if labels[a] != labels[b] {
            let r = p.plan(&Config { z: g.nodes[a] }, &Config { z: g.nodes[b] }, true);
            assert!(
                matches!(r, Err(PlanError::DifferentInputModes { .. })),
                "{r:?}"
            );
            // Modes are named as the legends number them, from 1.
            let msg = r.unwrap_err().to_string();
            assert!(
                msg.contains(&format!(
                    "({} and {})",
                    labels[a].unwrap() + 1,
                    labels[b].unwrap() + 1
                )),
                "{msg}"
            );
            // A start whose nearest node is inside the kerf is told so, not "another mode".
            let mut clearance = vec![1.0; g.nodes.len()];
            clearance[a] = 0.05;
            let keep2: Vec<bool> = g
                .undirected_edges()
                .iter()
                .map(|&(i, j, _)| (g.nodes[i as usize][0] > 0.2) == (g.nodes[j as usize][0] > 0.2))
                .collect();
            let p2 = Planner::new(&d, roadmap_with_clearance(&g, keep2, clearance));
            let r = p2.plan(&Config { z: g.nodes[a] }, &Config { z: g.nodes[b] }, true);
            match r {
                Err(PlanError::InsideKerf { which, .. }) => assert_eq!(which, "start"),
                other => panic!("{other:?}"),
            }
            // Without avoidance the whole radius graph is used.
            assert!(
                p.plan(&Config { z: g.nodes[a] }, &Config { z: g.nodes[b] }, false)
                    .is_ok()
            );
        } else {
            panic!("the cut did not separate the two nodes");
        }
    }
}
