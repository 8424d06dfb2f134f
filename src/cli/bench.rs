//! `fivebar bench nag`: paths per second of the homotopy engine on standard systems and on the
//! five-bar's clearance homotopies, one thread and all threads; the arguments of every
//! `bench` (`render` is [`super::bench_render`], `plan` [`super::bench_plan`]).

use std::time::Instant;

use anyhow::Result;
use rayon::prelude::*;
use serde::Serialize;

use fivebar::model::Design;
use fivebar::nag::benchmark_systems::{cyclic, katsura};
use fivebar::nag::{Parallelism, SolveOptions, SolveResult, TrackerOptions, solve_total_degree};
use fivebar::roadmap::clearance::ClearanceSolver;

/// One benchmark row (the JSON schema of `bench nag --json`).
#[derive(Serialize)]
pub struct BenchRow {
    /// Workload name.
    pub name: String,
    /// Paths tracked per run.
    pub paths: usize,
    /// Paths per second on one thread.
    pub paths_per_s_1thread: f64,
    /// Paths per second on all threads (rayon's pool).
    pub paths_per_s_all: f64,
    /// Threads in "all".
    pub threads: usize,
    /// Mean accepted steps per path.
    pub mean_steps: f64,
    /// Failed paths (per run).
    pub failed: usize,
    /// Nonsingular end points (per run; for the five-bar rows the fewest in one solve).
    pub nonsingular: usize,
    /// Finite end points, fewest in one solve (five-bar rows; per run for the others).
    pub min_finite: usize,
    /// Distinct finite end points, fewest in one solve (five-bar rows; per run for the
    /// others): below `min_finite` where paths ended on the same point.
    pub min_distinct: usize,
    /// Solves with fewer distinct finite end points than paths (five-bar rows; 0 for the
    /// others, whose total-degree paths also end at infinity).
    pub short_solves: usize,
}

fn time<T>(f: impl FnOnce() -> T) -> (T, f64) {
    let t = Instant::now();
    let v = f();
    (v, t.elapsed().as_secs_f64())
}

fn total_degree_row(name: &str, polys: &[fivebar::poly::Poly], o: &SolveOptions) -> BenchRow {
    let o = *o;
    let (r1, t1) = time(|| solve_total_degree(polys, 1, &o, Parallelism::Threads(1)));
    let (_, ta) = time(|| solve_total_degree(polys, 1, &o, Parallelism::Rayon));
    let c = r1.counts();
    BenchRow {
        name: name.to_owned(),
        paths: c.paths,
        paths_per_s_1thread: c.paths as f64 / t1,
        paths_per_s_all: c.paths as f64 / ta,
        threads: rayon::current_num_threads(),
        mean_steps: r1.mean_steps(),
        failed: c.failed,
        nonsingular: c.nonsingular,
        min_finite: c.finite,
        min_distinct: r1.distinct_finite(),
        short_solves: 0,
    }
}

/// `n` configurations of `design` at seeded random inputs (base frame), each with a
/// neighbour for a short segment.
fn targets(
    design: &Design,
    n: usize,
    seed: u64,
) -> Vec<(fivebar::model::Config, fivebar::model::Config)> {
    let mut rng = fivebar::nag::Rng::new(seed);
    let mut out = Vec::new();
    while out.len() < n {
        let phi = std::f64::consts::PI * (2.0 * rng.uniform() - 1.0);
        let psi = std::f64::consts::PI * (2.0 * rng.uniform() - 1.0);
        if let (Ok(a), Ok(b)) = (
            design.forward_kinematics(phi, psi),
            design.forward_kinematics(phi + 0.03, psi - 0.02),
        ) {
            out.push((a[0].config, b[0].config));
        }
    }
    out
}

/// End-point and segment rows over `n_targets` configurations of each built-in design, with
/// the tracker `options` (`suffix` names the variant).
fn fivebar_rows(n_targets: usize, options: &SolveOptions, suffix: &str) -> Result<Vec<BenchRow>> {
    let mut jobs = Vec::new();
    for (k, name) in ["case1", "case2"].into_iter().enumerate() {
        let d = Design::builtin(name)?;
        let solver = ClearanceSolver::new(&d, 1, options)?;
        let frame = *d.frame();
        let canon: Vec<([f64; 6], [f64; 6])> = targets(&d, n_targets, 11 + k as u64)
            .iter()
            .map(|(a, b)| (frame.z_to_canonical(&a.z), frame.z_to_canonical(&b.z)))
            .collect();
        jobs.push((solver, canon));
    }
    let endpoint = |s: &ClearanceSolver, c: &[f64; 6]| {
        s.endpoint_solver().solve(c, Parallelism::Sequential).result
    };
    let segment = |s: &ClearanceSolver, a: &[f64; 6], b: &[f64; 6]| {
        s.line_solver()
            .solve_segment(a, b, Parallelism::Sequential)
            .0
            .result
    };
    let summarize = |name: &str, rs: &[SolveResult], t1: f64, ta: f64| {
        let distinct: Vec<usize> = rs.iter().map(SolveResult::distinct_finite).collect();
        let paths: usize = rs.iter().map(|r| r.paths.len()).sum();
        let steps: f64 = rs
            .iter()
            .map(|r| r.mean_steps() * r.paths.len() as f64)
            .sum();
        BenchRow {
            name: format!("{name}{suffix}"),
            paths: paths / rs.len(),
            paths_per_s_1thread: paths as f64 / t1,
            paths_per_s_all: paths as f64 / ta,
            threads: rayon::current_num_threads(),
            mean_steps: steps / paths as f64,
            failed: rs.iter().map(|r| r.counts().failed).sum(),
            nonsingular: rs.iter().map(|r| r.counts().nonsingular).min().unwrap_or(0),
            min_finite: rs.iter().map(|r| r.counts().finite).min().unwrap_or(0),
            min_distinct: distinct.iter().copied().min().unwrap_or(0),
            short_solves: rs
                .iter()
                .zip(&distinct)
                .filter(|(r, d)| **d < r.paths.len())
                .count(),
        }
    };
    let all_ends = || {
        jobs.iter()
            .flat_map(|(s, c)| c.iter().map(move |(a, _)| (s, a)))
    };
    // Segments over the first fifth of the configurations (36 paths each, and slower).
    let n_segs = n_targets.div_ceil(5);
    let all_segs = || {
        jobs.iter()
            .flat_map(move |(s, c)| c.iter().take(n_segs).map(move |(a, b)| (s, a, b)))
    };
    let (r1, t1) = time(|| all_ends().map(|(s, a)| endpoint(s, a)).collect::<Vec<_>>());
    let ends: Vec<_> = all_ends().collect();
    let (_, ta) = time(|| {
        ends.par_iter()
            .map(|(s, a)| endpoint(s, a))
            .collect::<Vec<_>>()
    });
    let row_e = summarize("fivebar_endpoint", &r1, t1, ta);
    let (r1, t1) = time(|| {
        all_segs()
            .map(|(s, a, b)| segment(s, a, b))
            .collect::<Vec<_>>()
    });
    let segs: Vec<_> = all_segs().collect();
    let (_, ta) = time(|| {
        segs.par_iter()
            .map(|(s, a, b)| segment(s, a, b))
            .collect::<Vec<_>>()
    });
    let row_s = summarize("fivebar_segment", &r1, t1, ta);
    Ok(vec![row_e, row_s])
}

/// The systems of `scripts/bench-vs-bertini.sh`: katsura-6/8/10, cyclic-6, and the five-bar's
/// end-point distance system at Case 1's configuration (φ, ψ) = (1, 2), solved from scratch by
/// the total-degree homotopy (2048 paths), as Bertini solves it there.
pub fn run_compare() -> Result<Vec<BenchRow>> {
    use fivebar::nag::critical::{DistanceKind, distance_polys};
    let mut rows = Vec::new();
    for n in [6, 8, 10] {
        rows.push(total_degree_row(
            &format!("katsura{n}"),
            &katsura(n),
            &SolveOptions::default(),
        ));
    }
    rows.push(total_degree_row(
        "cyclic6",
        &cyclic(6),
        &SolveOptions::default(),
    ));
    let d = Design::builtin("case1")?;
    let z = d.forward_kinematics(1.0, 2.0)?[0].config.z;
    let eqs: Vec<_> = fivebar::roadmap::clearance::input_singularity_equations(&d)
        .iter()
        .map(fivebar::poly::Poly::normalized)
        .collect();
    let polys = distance_polys(&eqs, DistanceKind::Endpoint, &d.frame().z_to_canonical(&z));
    rows.push(total_degree_row(
        "fivebar_endpoint_total_degree",
        &polys,
        &SolveOptions::default(),
    ));
    Ok(rows)
}

/// Runs the benchmarks with the default (Padé) tracker; `quick` swaps katsura-10 and cyclic-7
/// for katsura-8 and cyclic-6 and uses 20 instead of 5000 configurations per design (segments
/// from the first fifth of them). The full
/// run adds the same rows with the RK4 predictor (`…_rk4`), side by side.
pub fn run(quick: bool) -> Result<Vec<BenchRow>> {
    let pade = SolveOptions::default();
    let rk4 = SolveOptions {
        tracker: TrackerOptions::rk4(),
        ..SolveOptions::default()
    };
    let mut rows = Vec::new();
    if quick {
        rows.push(total_degree_row("katsura8", &katsura(8), &pade));
        rows.push(total_degree_row("cyclic6", &cyclic(6), &pade));
        rows.extend(fivebar_rows(20, &pade, "")?);
    } else {
        for (o, suffix) in [(&pade, ""), (&rk4, "_rk4")] {
            rows.push(total_degree_row(
                &format!("katsura10{suffix}"),
                &katsura(10),
                o,
            ));
            rows.push(total_degree_row(&format!("cyclic7{suffix}"), &cyclic(7), o));
            rows.extend(fivebar_rows(5000, o, suffix)?);
        }
    }
    Ok(rows)
}

/// What `fivebar bench` measures.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum BenchWhat {
    /// Homotopy solves of the distance-to-I systems (and, with --compare, Bertini's).
    Nag,
    /// Offscreen frame times with a 100k-point manifold.
    Render,
    /// Planning on a built roadmap: load, planner, queries and exact checks.
    Plan,
    /// Smoothing and timing a demo's paths under the motors (`--report DIR/report.json`).
    Time,
}

/// Arguments of `fivebar bench`.
#[derive(clap::Args, Clone)]
pub struct BenchArgs {
    /// What to benchmark.
    #[arg(value_enum)]
    pub what: BenchWhat,
    /// `nag`: smaller systems, fewer targets; `render`: fewer splats, smaller frames, a short
    /// GIF (checks that it works; not the documented figures).
    #[arg(long)]
    pub quick: bool,
    /// The systems of scripts/bench-vs-bertini.sh instead.
    #[arg(long)]
    pub compare: bool,
    /// `bench plan`: the design (file or built-in name).
    pub design: Option<String>,
    /// `bench plan`: the roadmap's ε and T, and its cache.
    #[command(flatten)]
    pub roadmap: super::args::RoadmapArgs,
    /// `bench plan`: random start/goal pairs (same input mode, seeded).
    #[arg(long, default_value_t = 20)]
    pub pairs: usize,
    /// `bench plan`: seed of the pairs.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// `bench plan`: without preparing the planner for many queries (A*'s landmark bounds,
    /// the node tree for snapping): what a one-off `fivebar plan` does.
    #[arg(long)]
    pub unprepared: bool,
    /// `bench time`: a demo's report.json, whose paths are timed.
    #[arg(long, value_name = "REPORT.json")]
    pub report: Option<std::path::PathBuf>,
    /// `bench time`: write the grid and the limits' rows as JSON (for scripts/bench-vs-toppra.sh).
    #[arg(long, value_name = "FILE.json")]
    pub export: Option<std::path::PathBuf>,
}

/// Runs `fivebar bench`.
pub fn run_cmd(a: &BenchArgs, json: bool) -> anyhow::Result<()> {
    let (quick, compare) = (a.quick, a.compare);
    if a.what == BenchWhat::Plan {
        return super::bench_plan::run(a, json);
    }
    if a.what == BenchWhat::Time {
        return super::bench_time::run(a, json);
    }
    if a.what == BenchWhat::Render {
        #[cfg(feature = "gui")]
        return super::bench_render::bench_render(quick, json);
        #[cfg(not(feature = "gui"))]
        anyhow::bail!("`bench render` needs the GUI stack (built without the `gui` feature)");
    }
    let rows = if compare { run_compare()? } else { run(quick)? };
    if json {
        return crate::print_json(&rows);
    }
    println!(
        "{:<22} {:>7} {:>14} {:>14} {:>8} {:>10} {:>7} {:>10} {:>12} {:>6}",
        "system",
        "paths",
        "paths/s 1thr",
        "paths/s all",
        "threads",
        "mean steps",
        "failed",
        "min finite",
        "min distinct",
        "short"
    );
    for r in &rows {
        println!(
            "{:<22} {:>7} {:>14.0} {:>14.0} {:>8} {:>10.1} {:>7} {:>10} {:>12} {:>6}",
            r.name,
            r.paths,
            r.paths_per_s_1thread,
            r.paths_per_s_all,
            r.threads,
            r.mean_steps,
            r.failed,
            r.min_finite,
            r.min_distinct,
            r.short_solves
        );
    }
    Ok(())
}
