//! Path length against resolution: the same start/goal pairs planned on roadmaps of several
//! ε at one fixed threshold T, with and without avoidance, graph path and shortened path.
//!
//! T is held fixed across ε (the paper's T = r(ε) would change the problem with the
//! resolution, not only its approximation). A length that has converged moves little between
//! the two finest ε; the graph path's length depends on the resolution (a chain of chords),
//! the shortened path's should not ([`super::shorten`]).

use std::path::Path;

use serde::Serialize;

use crate::model::{Config, Design};
use crate::nag::Parallelism;

use super::build::{BuildError, BuildOptions};
use super::clearance::ClearanceSolver;
use super::plan::Planner;
use super::shorten::Shortener;
use crate::progress::Control;

/// A start/goal pair with a name.
#[derive(Clone, Debug, Serialize)]
pub struct NamedPair {
    /// "case1", "random 2", …
    pub name: String,
    /// Start.
    pub start: Config,
    /// Goal.
    pub goal: Config,
}

/// One plan at one ε.
#[derive(Clone, Debug, Default, Serialize)]
pub struct ConvergenceCell {
    /// ε.
    pub epsilon: f64,
    /// Roadmap nodes.
    pub nodes: usize,
    /// Graph path length (`None` if planning failed).
    pub path_length_graph: Option<f64>,
    /// Shortened path length.
    pub path_length: Option<f64>,
    /// Exact least clearance of the shortened path (avoiding only).
    pub min_clearance: Option<f64>,
    /// Output singularities crossed by the shortened path.
    pub output_crossings: Option<usize>,
    /// The A* query, milliseconds.
    pub query_ms: Option<f64>,
    /// Shortening with its exact check, milliseconds.
    pub shorten_ms: Option<f64>,
    /// Of which the exact check, milliseconds.
    pub exact_check_ms: Option<f64>,
    /// Why planning failed.
    pub error: Option<String>,
}

/// One pair, one mode of planning, every ε.
#[derive(Clone, Debug, Serialize)]
pub struct ConvergenceRow {
    /// The pair's name.
    pub pair: String,
    /// Avoiding input singularities.
    pub avoid: bool,
    /// Per ε, coarsest first.
    pub cells: Vec<ConvergenceCell>,
    /// |ℓ(ε_finest) − ℓ(ε_next)| / ℓ(ε_finest) of the shortened length.
    pub shortened_change_finest: Option<f64>,
    /// The same for the graph path.
    pub graph_change_finest: Option<f64>,
}

/// The study.
#[derive(Clone, Debug, Serialize)]
pub struct ConvergenceStudy {
    /// The design's name.
    pub design: String,
    /// T, fixed.
    pub threshold: f64,
    /// The ε, coarsest first.
    pub epsilons: Vec<f64>,
    /// The pairs.
    pub pairs: Vec<NamedPair>,
    /// Two rows per pair (avoiding, not).
    pub rows: Vec<ConvergenceRow>,
}

/// `n` random pairs on one assembly branch with clearance ≥ `min_clearance` at both ends (so
/// that they can be joined keeping T when `min_clearance` ≥ T), at least `min_distance` apart.
pub fn random_pairs(
    design: &Design,
    n: usize,
    min_clearance: f64,
    min_distance: f64,
    seed: u64,
) -> Result<Vec<NamedPair>, crate::nag::critical::CriticalError> {
    let solver = ClearanceSolver::new(design, seed, &crate::nag::SolveOptions::default())?;
    let mut rng = crate::nag::rng::Rng::new(seed);
    let mut draw = |branch: i8| -> Option<Config> {
        for _ in 0..200 {
            let (phi, psi) = (
                std::f64::consts::TAU * rng.uniform(),
                std::f64::consts::TAU * rng.uniform(),
            );
            let Ok(sols) = design.forward_kinematics(phi, psi) else {
                continue;
            };
            let Some(s) = sols.iter().find(|s| s.branch == branch) else {
                continue;
            };
            let c = solver.point(&s.config, Parallelism::Rayon);
            if c.counts.failed == 0 && c.min_distance.unwrap_or(f64::INFINITY) >= min_clearance {
                return Some(s.config);
            }
        }
        None
    };
    let mut out = Vec::new();
    for k in 0..n {
        let branch = if k % 2 == 0 { 1 } else { -1 };
        for _ in 0..20 {
            let (Some(a), Some(b)) = (draw(branch), draw(branch)) else {
                continue;
            };
            if a.distance(&b) >= min_distance {
                out.push(NamedPair {
                    name: format!("random {}", k + 1),
                    start: a,
                    goal: b,
                });
                break;
            }
        }
    }
    Ok(out)
}

/// Plans every pair at every ε (roadmaps from `cache_dir` or built and saved there).
pub fn convergence_study(
    design: &Design,
    pairs: &[NamedPair],
    epsilons: &[f64],
    threshold: f64,
    seed: u64,
    cache_dir: &Path,
    progress: &mut (dyn FnMut(&str) + Send),
) -> Result<ConvergenceStudy, BuildError> {
    if !(threshold.is_finite() && threshold >= 0.0) {
        return Err(BuildError::InvalidOption(format!(
            "threshold T = {threshold} must be a finite number ≥ 0"
        )));
    }
    if epsilons.is_empty() || epsilons.iter().any(|e| !(e.is_finite() && *e > 0.0)) {
        return Err(BuildError::InvalidOption(format!(
            "every ε must be a positive number, got {epsilons:?}"
        )));
    }
    let mut eps = epsilons.to_vec();
    eps.sort_by(|a, b| b.total_cmp(a));
    let options = |e: f64| BuildOptions {
        epsilon: Some(e),
        threshold: Some(threshold),
        seed,
        ..BuildOptions::default()
    };
    let (avoiding, free) = Shortener::for_plans(design, threshold, seed)
        .map_err(|e| BuildError::InvalidOption(e.to_string()))?;
    let mut rows: Vec<ConvergenceRow> = pairs
        .iter()
        .flat_map(|p| {
            [true, false].map(|avoid| ConvergenceRow {
                pair: p.name.clone(),
                avoid,
                cells: Vec::new(),
                shortened_change_finest: None,
                graph_change_finest: None,
            })
        })
        .collect();
    for &e in &eps {
        let (r, _) = super::cache::load_or_build(
            design,
            &options(e),
            cache_dir,
            progress,
            &Control::default(),
        )?;
        let nodes = r.graph().nodes.len();
        let planner = Planner::new(design, std::sync::Arc::new(r));
        for (k, p) in pairs.iter().enumerate() {
            for (j, avoid) in [true, false].into_iter().enumerate() {
                let sh = if avoid { &avoiding } else { &free };
                let planned =
                    planner.plan_shortened(&p.start, &p.goal, avoid, sh, &Control::default());
                let mut cell = ConvergenceCell {
                    epsilon: e,
                    nodes,
                    ..ConvergenceCell::default()
                };
                match planned {
                    Ok(plan) => {
                        let sh = plan.shortening.as_ref();
                        cell.path_length_graph = Some(plan.path_length_graph);
                        cell.path_length = Some(plan.path_length);
                        cell.min_clearance = sh.and_then(|s| s.min_clearance);
                        cell.output_crossings = Some(plan.output_crossings.total);
                        cell.query_ms = Some(plan.query_ms);
                        cell.shorten_ms = sh.map(|s| s.elapsed_ms);
                        cell.exact_check_ms = sh.map(|s| s.exact_check_ms);
                    }
                    Err(err) => cell.error = Some(err.to_string()),
                }
                progress(&format!(
                    "ε = {e:.4}: {} {}: graph {:?}, shortened {:?}",
                    p.name,
                    if avoid { "avoiding" } else { "not avoiding" },
                    cell.path_length_graph,
                    cell.path_length
                ));
                rows[2 * k + j].cells.push(cell);
            }
        }
    }
    for row in &mut rows {
        let n = row.cells.len();
        if n >= 2 {
            let change = |f: fn(&ConvergenceCell) -> Option<f64>| {
                let (a, b) = (f(&row.cells[n - 1])?, f(&row.cells[n - 2])?);
                Some((a - b).abs() / a)
            };
            row.shortened_change_finest = change(|c| c.path_length);
            row.graph_change_finest = change(|c| c.path_length_graph);
        }
    }
    Ok(ConvergenceStudy {
        design: design.name().to_string(),
        threshold,
        epsilons: eps,
        pairs: pairs.to_vec(),
        rows,
    })
}
