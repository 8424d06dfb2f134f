//! What a user waits for when planning on a built roadmap, measured: building the planner and
//! the two shorteners once, then for seeded random start/goal pairs in one input mode, the
//! query (A* and shortening on C) and the exact clearance check of the shortened path, with
//! and without avoidance. `fivebar bench plan` prints it; `benches/plan.rs` runs the same
//! query under criterion.
//!
//! Times are wall-clock milliseconds on the calling thread's pool; the exact check's share is
//! the shortener's own `exact_check_ms` (every round of pin-and-retry included), the query
//! the rest of the plan's wall time.

use std::sync::Arc;
use std::time::Instant;

use serde::Serialize;

use super::build::BuildOptions;
use super::plan::Planner;
use super::roadmap::Roadmap;
use super::shorten::{ShortenError, Shortener};
use crate::model::{Config, Design};
use crate::nag::Rng;
use crate::progress::Control;

/// The most pairs one run measures.
pub const MAX_PAIRS: usize = 10_000;

/// Settings of a planning benchmark.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PlanBenchOptions {
    /// Start/goal pairs (1 to [`MAX_PAIRS`]).
    pub pairs: usize,
    /// Seed of the pair draws.
    pub seed: u64,
    /// Pairs closer than this in ℝ⁶ are drawn again (a trivial query measures nothing).
    pub min_distance: f64,
    /// Prepare the planner for many queries first ([`Planner::prepare_for_queries`]: A*'s
    /// landmark bounds, the node tree), as the app does; `false`: as a one-off `fivebar plan`.
    pub prepare: bool,
}

impl Default for PlanBenchOptions {
    fn default() -> Self {
        Self {
            pairs: 20,
            seed: 1,
            min_distance: 0.5,
            prepare: true,
        }
    }
}

/// Why a planning benchmark could not run.
#[derive(Debug, thiserror::Error)]
pub enum PlanBenchError {
    /// An option out of range.
    #[error("invalid benchmark option: {0}")]
    InvalidOption(String),
    /// The roadmap has no input mode with two nodes far enough apart.
    #[error("no input mode of the roadmap has two nodes {0} apart to plan between")]
    NoPairs(f64),
    /// A shortener could not be set up.
    #[error(transparent)]
    Shorten(#[from] ShortenError),
}

/// Median, 95th percentile and largest of a set of times, milliseconds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Spread {
    /// Median.
    pub median_ms: f64,
    /// 95th percentile (nearest rank).
    pub p95_ms: f64,
    /// Largest.
    pub max_ms: f64,
}

impl Spread {
    /// The spread of `times_ms` (all zero when empty).
    pub fn of(times_ms: &[f64]) -> Self {
        if times_ms.is_empty() {
            return Self::default();
        }
        let mut t = times_ms.to_vec();
        t.sort_by(f64::total_cmp);
        let rank = |q: f64| t[((q * t.len() as f64).ceil() as usize).clamp(1, t.len()) - 1];
        Self {
            median_ms: rank(0.5),
            p95_ms: rank(0.95),
            max_ms: t[t.len() - 1],
        }
    }
}

/// One side of the benchmark (with or without avoidance).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct PlanBenchSide {
    /// Plans that succeeded.
    pub planned: usize,
    /// Plans that failed, by message (e.g. a start inside the kerf), counted.
    pub failed: Vec<String>,
    /// A* and shortening on C (the plan's wall time less the exact check).
    pub query: Spread,
    /// The A* search alone.
    pub astar: Spread,
    /// The exact clearance check of every segment of the shortened path (0 without
    /// avoidance: T = 0 needs no check).
    pub exact_check: Spread,
    /// Whole plans (query and check).
    pub total: Spread,
}

/// A planning benchmark's result.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PlanBenchReport {
    /// Nodes of the roadmap.
    pub nodes: usize,
    /// Undirected edges of the roadmap.
    pub edges: usize,
    /// ε and T.
    pub epsilon: f64,
    /// T.
    pub threshold: f64,
    /// Building the planner (directed masks, components), once per roadmap.
    pub planner_ms: f64,
    /// Preparing it for many queries, once per roadmap (0 without).
    pub prepare_ms: f64,
    /// Setting up the two shorteners (sample of I, exact solvers), once per design and T.
    pub shorteners_ms: f64,
    /// Pairs drawn.
    pub pairs: usize,
    /// With avoidance.
    pub avoiding: PlanBenchSide,
    /// Without avoidance.
    pub free: PlanBenchSide,
}

/// `pairs` seeded random pairs of nodes in one input mode (a mode drawn with probability
/// proportional to its size), at least `min_distance` apart.
fn draw_pairs(
    roadmap: &Roadmap,
    options: &PlanBenchOptions,
) -> Result<Vec<(usize, usize)>, PlanBenchError> {
    let labels = &roadmap.modes().input.labels;
    let members: Vec<usize> = (0..labels.len()).filter(|&i| labels[i].is_some()).collect();
    if members.len() < 2 {
        return Err(PlanBenchError::NoPairs(options.min_distance));
    }
    let nodes = &roadmap.graph().nodes;
    let mut rng = Rng::new(options.seed);
    let below = |rng: &mut Rng, n: usize| ((rng.uniform() * n as f64) as usize).min(n - 1);
    let mut out = Vec::with_capacity(options.pairs);
    let mut tries = 0;
    while out.len() < options.pairs {
        tries += 1;
        if tries > 100 * options.pairs + 1000 {
            return Err(PlanBenchError::NoPairs(options.min_distance));
        }
        let i = members[below(&mut rng, members.len())];
        let j = members[below(&mut rng, members.len())];
        if labels[i] == labels[j]
            && crate::model::config::distance(&nodes[i], &nodes[j]) >= options.min_distance
        {
            out.push((i, j));
        }
    }
    Ok(out)
}

/// Runs the benchmark on `roadmap` (see the module doc).
pub fn bench_plan(
    design: &Design,
    roadmap: Arc<Roadmap>,
    options: &PlanBenchOptions,
) -> Result<PlanBenchReport, PlanBenchError> {
    if !(1..=MAX_PAIRS).contains(&options.pairs) {
        return Err(PlanBenchError::InvalidOption(format!(
            "pairs must be 1 to {MAX_PAIRS}, got {}",
            options.pairs
        )));
    }
    if !(options.min_distance.is_finite() && options.min_distance >= 0.0) {
        return Err(PlanBenchError::InvalidOption(format!(
            "the least pair distance must be a number ≥ 0, got {}",
            options.min_distance
        )));
    }
    let pairs = draw_pairs(&roadmap, options)?;
    let t = Instant::now();
    let planner = Planner::new(design, roadmap.clone());
    let planner_ms = t.elapsed().as_secs_f64() * 1e3;
    let prepare_ms = if options.prepare {
        planner.prepare_for_queries()
    } else {
        0.0
    };
    let seed = BuildOptions::default().seed;
    let t = Instant::now();
    let (avoiding_sh, free_sh) = Shortener::for_plans(design, roadmap.threshold(), seed)?;
    let shorteners_ms = t.elapsed().as_secs_f64() * 1e3;
    let nodes = &roadmap.graph().nodes;
    let side = |avoid: bool, shortener: &Shortener| {
        let mut s = PlanBenchSide::default();
        let (mut query, mut astar, mut exact, mut total) = (vec![], vec![], vec![], vec![]);
        for &(i, j) in &pairs {
            let (start, goal) = (Config { z: nodes[i] }, Config { z: nodes[j] });
            let t = Instant::now();
            let r = planner.plan_shortened(&start, &goal, avoid, shortener, &Control::default());
            let wall_ms = t.elapsed().as_secs_f64() * 1e3;
            match r {
                Ok(p) => {
                    s.planned += 1;
                    let check = p.shortening.as_ref().map_or(0.0, |r| r.exact_check_ms);
                    query.push(wall_ms - check);
                    exact.push(check);
                    astar.push(p.query_ms);
                    total.push(wall_ms);
                }
                Err(e) => s.failed.push(e.to_string()),
            }
        }
        s.query = Spread::of(&query);
        s.astar = Spread::of(&astar);
        s.exact_check = Spread::of(&exact);
        s.total = Spread::of(&total);
        s
    };
    let avoiding = side(true, &avoiding_sh);
    let free = side(false, &free_sh);
    Ok(PlanBenchReport {
        nodes: nodes.len(),
        edges: roadmap.graph().n_edges(),
        epsilon: roadmap.epsilon(),
        threshold: roadmap.threshold(),
        planner_ms,
        prepare_ms,
        shorteners_ms,
        pairs: pairs.len(),
        avoiding,
        free,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spreads_use_nearest_ranks() {
        let s = Spread::of(&[5.0, 1.0, 3.0, 2.0, 4.0]);
        assert_eq!((s.median_ms, s.p95_ms, s.max_ms), (3.0, 5.0, 5.0));
        let one = Spread::of(&[7.0]);
        assert_eq!((one.median_ms, one.p95_ms), (7.0, 7.0));
        assert_eq!(Spread::of(&[]), Spread::default());
        let twenty: Vec<f64> = (1..=20).map(f64::from).collect();
        assert_eq!(Spread::of(&twenty).p95_ms, 19.0);
    }
}
