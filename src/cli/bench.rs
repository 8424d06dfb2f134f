//! `fivebar bench nag`: paths per second of the homotopy engine on standard systems and on the
//! five-bar's clearance homotopies, one thread and all threads.

use std::time::Instant;

use anyhow::Result;
use rayon::prelude::*;
use serde::Serialize;

use fivebar::model::Design;
use fivebar::nag::systems::{cyclic, katsura};
use fivebar::nag::{Parallelism, SolveOptions, SolveResult, solve_total_degree};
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
    /// Nonsingular end points (per run).
    pub nonsingular: usize,
}

fn time<T>(f: impl FnOnce() -> T) -> (T, f64) {
    let t = Instant::now();
    let v = f();
    (v, t.elapsed().as_secs_f64())
}

fn total_degree_row(name: &str, polys: &[fivebar::poly::Poly]) -> BenchRow {
    let o = SolveOptions::default();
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
    }
}

/// Configurations of Case 1 on a grid of inputs, base frame, with a neighbour for segments.
fn case1_targets(
    n: usize,
) -> (
    Design,
    Vec<(fivebar::model::Config, fivebar::model::Config)>,
) {
    let d = Design::builtin("case1").expect("built-in");
    let mut out = Vec::new();
    let mut k = 0u32;
    while out.len() < n {
        let phi = -3.0 + 0.37 * f64::from(k % 17);
        let psi = -3.0 + 0.41 * f64::from(k / 17 % 15);
        k += 1;
        if let (Ok(a), Ok(b)) = (
            d.forward_kinematics(phi, psi),
            d.forward_kinematics(phi + 0.03, psi - 0.02),
        ) {
            out.push((a[0].config, b[0].config));
        }
    }
    (d, out)
}

fn fivebar_rows(n_targets: usize) -> Result<Vec<BenchRow>> {
    let (d, targets) = case1_targets(n_targets);
    let solver = ClearanceSolver::new(&d, 1, &SolveOptions::default())?;
    let ep = solver.endpoint_solver();
    let ln = solver.line_solver();
    let frame = *d.frame();
    let endpoint = |c: &fivebar::model::Config| {
        ep.solve(&frame.z_to_canonical(&c.z), Parallelism::Sequential)
            .result
    };
    let segment = |a: &fivebar::model::Config, b: &fivebar::model::Config| {
        ln.solve_segment(
            &frame.z_to_canonical(&a.z),
            &frame.z_to_canonical(&b.z),
            Parallelism::Sequential,
        )
        .0
        .result
    };
    let summarize = |name: &str, rs: &[SolveResult], t1: f64, ta: f64| {
        let paths: usize = rs.iter().map(|r| r.paths.len()).sum();
        let steps: f64 = rs
            .iter()
            .map(|r| r.mean_steps() * r.paths.len() as f64)
            .sum();
        BenchRow {
            name: name.to_owned(),
            paths: paths / rs.len(),
            paths_per_s_1thread: paths as f64 / t1,
            paths_per_s_all: paths as f64 / ta,
            threads: rayon::current_num_threads(),
            mean_steps: steps / paths as f64,
            failed: rs.iter().map(|r| r.counts().failed).sum(),
            nonsingular: rs.iter().map(|r| r.counts().nonsingular).sum::<usize>() / rs.len(),
        }
    };
    let (r1, t1) = time(|| targets.iter().map(|(a, _)| endpoint(a)).collect::<Vec<_>>());
    let (_, ta) = time(|| {
        targets
            .par_iter()
            .map(|(a, _)| endpoint(a))
            .collect::<Vec<_>>()
    });
    let row_e = summarize("fivebar_endpoint", &r1, t1, ta);
    let (r1, t1) = time(|| {
        targets
            .iter()
            .map(|(a, b)| segment(a, b))
            .collect::<Vec<_>>()
    });
    let (_, ta) = time(|| {
        targets
            .par_iter()
            .map(|(a, b)| segment(a, b))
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
        rows.push(total_degree_row(&format!("katsura{n}"), &katsura(n)));
    }
    rows.push(total_degree_row("cyclic6", &cyclic(6)));
    let d = Design::builtin("case1")?;
    let z = d.forward_kinematics(1.0, 2.0)?[0].config.z;
    let eqs: Vec<_> = fivebar::roadmap::clearance::input_singularity_equations(&d)
        .iter()
        .map(|f| f.scale(1.0 / f.max_abs_coeff()))
        .collect();
    let polys = distance_polys(&eqs, DistanceKind::Endpoint, &d.frame().z_to_canonical(&z));
    rows.push(total_degree_row("fivebar_endpoint_total_degree", &polys));
    Ok(rows)
}

/// Runs the benchmarks; `quick` swaps katsura-10 and cyclic-7 for katsura-8 and cyclic-6 and
/// uses fewer five-bar targets.
pub fn run(quick: bool) -> Result<Vec<BenchRow>> {
    let mut rows = Vec::new();
    if quick {
        rows.push(total_degree_row("katsura8", &katsura(8)));
        rows.push(total_degree_row("cyclic6", &cyclic(6)));
        rows.extend(fivebar_rows(20)?);
    } else {
        rows.push(total_degree_row("katsura10", &katsura(10)));
        rows.push(total_degree_row("cyclic7", &cyclic(7)));
        rows.extend(fivebar_rows(100)?);
    }
    Ok(rows)
}
