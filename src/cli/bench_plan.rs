//! `fivebar bench plan DESIGN [--eps E] [--threshold T] [--pairs N]`: what a plan costs on a
//! built roadmap — loading it from the cache, building the planner and shorteners once, then
//! the median and 95th percentile over N seeded random start/goal pairs of the query (A* and
//! shortening) and of the exact clearance check, with and without avoidance
//! ([`fivebar::roadmap::plan_bench`]). The roadmap is built first if the cache has none.

use std::sync::Arc;
use std::time::Instant;

use anyhow::{Context, Result};
use serde::Serialize;

use fivebar::roadmap::cache::{load, roadmap_file};
use fivebar::roadmap::plan_bench::{PlanBenchOptions, PlanBenchReport, PlanBenchSide, bench_plan};

use super::bench::BenchArgs;

/// `bench plan --json`.
#[derive(Serialize)]
struct BenchPlanOut {
    design: String,
    /// Reading and checking the cache file, milliseconds.
    load_ms: f64,
    /// Cache file size, bytes.
    file_bytes: u64,
    #[serde(flatten)]
    report: PlanBenchReport,
}

/// Runs `fivebar bench plan`.
pub fn run(a: &BenchArgs, json: bool) -> Result<()> {
    let name = a
        .design
        .as_deref()
        .context("`bench plan` needs a design: `fivebar bench plan case1 [--eps E]`")?;
    let design = crate::load_design(name)?;
    let opts = a.roadmap.build_options();
    // Built (or found) first, so that the load below is what a cached `plan` does.
    super::progress::load_or_build_with_bar(&design, &opts, &a.roadmap.cache)?;
    let (path, key) = roadmap_file(&design, &opts, &a.roadmap.cache);
    let t = Instant::now();
    let roadmap = load(&path, key).with_context(|| format!("reading {}", path.display()))?;
    let load_ms = t.elapsed().as_secs_f64() * 1e3;
    let file_bytes = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
    let options = PlanBenchOptions {
        pairs: a.pairs,
        seed: a.seed,
        prepare: !a.unprepared,
        ..PlanBenchOptions::default()
    };
    let report = bench_plan(&design, Arc::new(roadmap), &options)?;
    if json {
        return crate::print_json(&BenchPlanOut {
            design: design.name().to_string(),
            load_ms,
            file_bytes,
            report,
        });
    }
    println!(
        "{}: {} nodes, {} edges (ε = {:.5}, T = {:.4}); cache {:.1} MB loaded in {load_ms:.0} ms; \
         planner {:.0} ms, prepared for queries in {:.0} ms, shorteners {:.0} ms (once per roadmap)",
        design.name(),
        report.nodes,
        report.edges,
        report.epsilon,
        report.threshold,
        file_bytes as f64 / 1e6,
        report.planner_ms,
        report.prepare_ms,
        report.shorteners_ms
    );
    println!(
        "{:<18} {:>7} {:>7} {:>12} {:>12} {:>12} {:>12} {:>12}",
        "", "planned", "failed", "A* med", "query med", "query p95", "check med", "check p95"
    );
    let row = |label: &str, s: &PlanBenchSide| {
        println!(
            "{label:<18} {:>7} {:>7} {:>9.2} ms {:>9.2} ms {:>9.2} ms {:>9.1} ms {:>9.1} ms",
            s.planned,
            s.failed.len(),
            s.astar.median_ms,
            s.query.median_ms,
            s.query.p95_ms,
            s.exact_check.median_ms,
            s.exact_check.p95_ms
        );
        for f in &s.failed {
            println!("  failed: {f}");
        }
    };
    row("with avoidance", &report.avoiding);
    row("without avoidance", &report.free);
    Ok(())
}
