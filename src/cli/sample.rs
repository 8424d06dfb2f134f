//! `fivebar sample DESIGN`: an ε-sample of C, optionally checked for coverage.

use anyhow::{Context, Result};
use clap::Args;
use serde::Serialize;
use std::path::Path;

use fivebar::model::Design;
use fivebar::nag::Parallelism;

use crate::{load_design, print_json};

/// Arguments of `fivebar sample`.
#[derive(Args, Clone)]
pub struct SampleArgs {
    /// Design file (TOML) or built-in name (case1, case2).
    pub design: String,
    /// ε: every configuration is within ε of a sample point. Default: ε = factor · W / 2
    /// with W the weak-feature-size estimate from geometric 2-bottlenecks (5–20 s here).
    #[arg(long, allow_hyphen_values = true)]
    pub eps: Option<f64>,
    /// Factor on ε = factor · W / 2 (1 is the paper's 2ε = W; the default 0.5 keeps r(ε) below
    /// the shortest bottleneck 2W, see docs/roadmap.md).
    #[arg(long, default_value_t = fivebar::roadmap::build::DEFAULT_EPSILON_FACTOR)]
    pub factor: f64,
    /// Write the sample as CSV (one configuration per line: the six z coordinates, base frame).
    #[arg(long)]
    pub out: Option<std::path::PathBuf>,
    /// Also measure the coverage radius against an independent check set (slower).
    #[arg(long)]
    pub check: bool,
    /// `charts`: closed-form FK/IK charts (fast); `slices`: the general sampler, coordinate
    /// slices in rotated coordinates solved by parameter homotopies.
    #[arg(long, value_enum, default_value_t = SampleMethod::Charts)]
    pub method: SampleMethod,
    /// Wait for monodromy to saturate (eight rounds without a new generic solution) instead of
    /// stopping when the bottleneck fibre has its certified size, for comparison.
    #[arg(long)]
    pub saturated_wfs_stop: bool,
}

/// `sample --method`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum SampleMethod {
    /// Closed-form FK/IK charts (fast).
    Charts,
    /// The general sampler: coordinate slices solved by parameter homotopies.
    Slices,
}

/// Runs the command.
pub fn run(args: &SampleArgs, json: bool) -> Result<()> {
    let SampleArgs {
        design,
        eps,
        factor,
        out,
        check,
        method,
        saturated_wfs_stop,
    } = args.clone();
    let wfs_stop = fivebar::manifold::wfs::WfsStop::from_flags(false, saturated_wfs_stop);
    sample(
        &load_design(&design)?,
        eps,
        factor,
        out.as_deref(),
        check,
        method,
        wfs_stop,
        json,
    )
}

#[derive(Serialize)]
struct SampleReport {
    design: String,
    w: Option<f64>,
    wfs: Option<fivebar::manifold::wfs::WfsEstimate>,
    wfs_ms: Option<f64>,
    epsilon: f64,
    points: usize,
    fine_points: usize,
    fine_by_chart: [usize; 3],
    max_relative_residual: f64,
    coverage_radius: Option<f64>,
    check_points: Option<usize>,
    sample_ms: f64,
    check_ms: Option<f64>,
    path_failures: usize,
    out: Option<String>,
    /// `charts` or `slices`.
    method: String,
    /// The slice sampler's statistics (with `--method slices`).
    slices: Option<fivebar::manifold::slices::SliceSample>,
}

#[allow(clippy::too_many_arguments)]
fn sample(
    design: &Design,
    eps: Option<f64>,
    factor: f64,
    out: Option<&Path>,
    check: bool,
    method: SampleMethod,
    wfs_stop: fivebar::manifold::wfs::WfsStop,
    json: bool,
) -> Result<()> {
    use fivebar::manifold::sample::{check_set, coverage_radius, epsilon_sample};
    use fivebar::manifold::wfs::{WfsOptions, estimate_wfs};
    anyhow::ensure!(
        factor.is_finite() && factor > 0.0,
        "--factor must be positive, got {factor}"
    );
    let (eps, wfs, wfs_ms) = match eps {
        Some(e) => (e, None, None),
        None => {
            let t = std::time::Instant::now();
            let options = WfsOptions {
                stop: wfs_stop,
                ..WfsOptions::default()
            };
            let est = estimate_wfs(design, &options, &mut |e| {
                eprintln!(
                    "wfs: round {:>2}: {} generic solutions, {} real bottlenecks ({} geometric), shortest {}",
                    e.rounds,
                    e.generic_solutions,
                    e.real_bottlenecks,
                    e.geometric_bottlenecks,
                    e.shortest
                        .as_ref()
                        .map_or_else(|| "none yet".to_owned(), |b| format!("{:.6}", b.length))
                );
            })
            .context("weak feature size estimate")?;
            let w = est.w.context(
                "no geometric bottleneck was found, so W and ε are undefined; pass --eps",
            )?;
            (
                factor * w / 2.0,
                Some(est),
                Some(t.elapsed().as_secs_f64() * 1e3),
            )
        }
    };
    let t0 = std::time::Instant::now();
    let (s, slices) = if method == SampleMethod::Slices {
        let ss = fivebar::manifold::slices::slice_sample(
            design,
            eps,
            1,
            Parallelism::Rayon,
            &mut |k, n| eprintln!("slices: coordinate pair {k}/{n}"),
        )?;
        let s = fivebar::manifold::sample::Sample {
            points: ss.points.clone(),
            epsilon: eps,
            fine_points: ss.fine_points,
            fine_by_chart: [0; 3],
        };
        (s, Some(ss))
    } else {
        (epsilon_sample(design, eps)?, None)
    };
    let sample_ms = t0.elapsed().as_secs_f64() * 1e3;
    let sys = design.system();
    let max_relative_residual = s
        .points
        .iter()
        .map(|z| sys.relative_residual(&design.frame().z_to_canonical(z)))
        .fold(0.0, f64::max);
    let (coverage, check_points, check_ms) = if check {
        let t1 = std::time::Instant::now();
        let set = check_set(design, eps / 6.0);
        let r = coverage_radius(&s.points, &set);
        (
            Some(r),
            Some(set.len()),
            Some(t1.elapsed().as_secs_f64() * 1e3),
        )
    } else {
        (None, None, None)
    };
    if let Some(path) = out {
        use std::io::Write;
        let file = std::fs::File::create(path)
            .with_context(|| format!("cannot create {}", path.display()))?;
        let mut w = std::io::BufWriter::new(file);
        writeln!(w, "x,y,cos_phi,sin_phi,cos_psi,sin_psi")?;
        for z in &s.points {
            writeln!(w, "{},{},{},{},{},{}", z[0], z[1], z[2], z[3], z[4], z[5])?;
        }
        w.flush()?;
    }
    let path_failures = wfs
        .as_ref()
        .map_or(0, |w| w.target_failures + w.monodromy_lost)
        + slices.as_ref().map_or(0, |s| s.failed_paths);
    let report = SampleReport {
        design: design.name().to_owned(),
        w: wfs.as_ref().and_then(|w| w.w),
        wfs,
        wfs_ms,
        epsilon: eps,
        points: s.points.len(),
        fine_points: s.fine_points,
        fine_by_chart: s.fine_by_chart,
        max_relative_residual,
        coverage_radius: coverage,
        check_points,
        sample_ms,
        check_ms,
        path_failures,
        out: out.map(|p| p.display().to_string()),
        method: format!("{method:?}").to_lowercase(),
        slices,
    };
    if json {
        return print_json(&report);
    }
    if let (Some(w), Some(est), Some(ms)) = (report.w, &report.wfs, report.wfs_ms) {
        println!(
            "weak feature size estimate W = {w:.6} (half the shortest of {} geometric \
             bottlenecks among {} real ones; {} generic solutions, {} rounds, stopped: {}; \
             {} target paths failed) in {ms:.0} ms",
            est.geometric_bottlenecks,
            est.real_bottlenecks,
            est.generic_solutions,
            est.rounds,
            est.stop,
            est.target_failures
        );
    }
    if let Some(ss) = &report.slices {
        println!(
            "ε-sample of {} by coordinate slices: ε = {eps}, {} points (from {} real slice points; \
             δ = {:.4}, {} slices of degree {}, {} paths, {} failed) in {:.0} ms",
            report.design,
            report.points,
            ss.fine_points,
            ss.delta,
            ss.slices,
            ss.degree_per_pair.first().copied().unwrap_or(0),
            ss.paths,
            ss.failed_paths,
            sample_ms
        );
    } else {
        println!(
            "ε-sample of {}: ε = {eps}, {} points (from a fine cover of {}: FK {}, IK {}, along I {}) in {:.0} ms",
            report.design,
            report.points,
            report.fine_points,
            s.fine_by_chart[0],
            s.fine_by_chart[1],
            s.fine_by_chart[2],
            sample_ms
        );
    }
    println!("largest relative residual of F on the sample: {max_relative_residual:.1e}");
    if let (Some(r), Some(n)) = (coverage, check_points) {
        println!(
            "coverage: every one of {n} check points is within {r:.5} of the sample ({:.2} ε)",
            r / eps
        );
    }
    if let Some(p) = &report.out {
        println!("wrote {p}");
    }
    Ok(())
}
