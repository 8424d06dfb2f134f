//! `fivebar solve-distance DESIGN --point Z [--to Z2]`: distance to I by homotopy continuation.

use anyhow::{Context, Result};
use clap::Args;
use serde::Serialize;

use fivebar::model::{Config, Design};
use fivebar::nag::{Parallelism, PathCounts, SolveOptions};
use fivebar::roadmap::clearance::ClearanceSolver;

use crate::{load_design, print_json};

/// Arguments of `fivebar solve-distance`.
#[derive(Args, Clone)]
pub struct SolveDistanceArgs {
    /// Design file (TOML) or built-in name (case1, case2).
    pub design: String,
    /// The point z: six comma-separated numbers, base frame.
    #[arg(long, allow_hyphen_values = true)]
    pub point: String,
    /// End of a segment from --point (six comma-separated numbers).
    #[arg(long, allow_hyphen_values = true)]
    pub to: Option<String>,
    /// Seed of the random choices of the generic solve.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

/// Runs the command.
pub fn run(args: &SolveDistanceArgs, json: bool) -> Result<()> {
    let SolveDistanceArgs {
        design,
        point,
        to,
        seed,
    } = args.clone();
    solve_distance(&load_design(&design)?, &point, to.as_deref(), seed, json)
}

#[derive(Serialize)]
struct DistanceReport {
    design: String,
    point: [f64; 6],
    to: Option<[f64; 6]>,
    #[serde(flatten)]
    counts: PathCounts,
    real_critical_points: usize,
    min_distance: Option<f64>,
    argmin: Option<[f64; 6]>,
    end: Option<PathCounts>,
    interior: Option<PathCounts>,
    interior_min: Option<f64>,
    t_min: Option<f64>,
    generic_endpoint_paths: usize,
    generic_segment_paths: usize,
    setup_ms: f64,
    solve_ms: f64,
}

fn solve_distance(
    design: &Design,
    point: &str,
    to: Option<&str>,
    seed: u64,
    json: bool,
) -> Result<()> {
    let p = Config::parse(point).context("--point")?;
    let q = to.map(Config::parse).transpose().context("--to")?;
    let t0 = std::time::Instant::now();
    let solver = ClearanceSolver::new(design, seed, &SolveOptions::default())
        .context("generic solve of the distance systems")?;
    let setup_ms = t0.elapsed().as_secs_f64() * 1e3;
    let t1 = std::time::Instant::now();
    let mut report = DistanceReport {
        design: design.name().to_owned(),
        point: p.z,
        to: q.map(|c| c.z),
        counts: PathCounts::default(),
        real_critical_points: 0,
        min_distance: None,
        argmin: None,
        end: None,
        interior: None,
        interior_min: None,
        t_min: None,
        generic_endpoint_paths: solver.endpoint_solver().n_paths(),
        generic_segment_paths: solver.line_solver().n_paths(),
        setup_ms,
        solve_ms: 0.0,
    };
    match q {
        None => {
            let c = solver.point(&p, Parallelism::Rayon);
            report.counts = c.counts;
            report.real_critical_points = c.real_critical_points;
            report.min_distance = c.min_distance;
            report.argmin = c.argmin;
        }
        Some(q) => {
            let s = solver.segment(&p, &q, Parallelism::Rayon);
            report.counts = s.start.counts;
            report.real_critical_points = s.start.real_critical_points;
            report.end = Some(s.end.counts);
            report.interior = Some(s.interior);
            report.interior_min = s.interior_min;
            report.min_distance = s.min_distance;
            report.argmin = s.argmin;
            report.t_min = s.t_min;
        }
    }
    report.solve_ms = t1.elapsed().as_secs_f64() * 1e3;
    if json {
        return print_json(&report);
    }
    let c = &report.counts;
    println!(
        "generic solve: {} end-point paths, {} segment paths ({:.0} ms)",
        report.generic_endpoint_paths, report.generic_segment_paths, report.setup_ms
    );
    println!(
        "start point: {} paths: {} nonsingular ({} real), {} singular, {} at infinity, {} failed",
        c.paths, c.nonsingular, c.real, c.singular, c.at_infinity, c.failed
    );
    if let Some(i) = &report.interior {
        println!(
            "interior: {} paths: {} nonsingular ({} real), {} singular, {} at infinity, {} failed",
            i.paths, i.nonsingular, i.real, i.singular, i.at_infinity, i.failed
        );
    }
    match (report.min_distance, report.argmin) {
        (Some(d), Some(w)) => {
            println!("distance to I: {d:.12}");
            println!(
                "nearest point of I: {}",
                w.map(|v| format!("{v:.9}")).join(", ")
            );
            if let Some(t) = report.t_min {
                println!("attained at t = {t:.6} on the segment");
            }
        }
        _ => println!("no real critical point found"),
    }
    println!("solve: {:.2} ms", report.solve_ms);
    let failed = report.counts.failed
        + report.end.map_or(0, |e| e.failed)
        + report.interior.map_or(0, |e| e.failed);
    if failed > 0 {
        eprintln!(
            "warning: {failed} path(s) failed; the distance is a bound from the paths that succeeded"
        );
    }
    Ok(())
}
