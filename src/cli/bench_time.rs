//! `fivebar bench time --report DIR/report.json`: smoothing and time parametrization of a
//! demo's planned paths, as the app re-times a plan while a marker is dragged: one thread,
//! repeated, median and 95th percentile, the exact re-check of the smoothed curve timed once
//! apart. `--export FILE.json` writes the grid and every limit's rows there, for the
//! side-by-side run with toppra (`scripts/bench-vs-toppra.sh`).

use anyhow::{Context, Result};
use serde::Serialize;

use fivebar::dynamics::topp::{Discretization, TimingOptions, constraints_of, grid_limits};
use fivebar::dynamics::{Dynamics, MassModel};
use fivebar::model::Design;
use fivebar::roadmap::shorten::{ShortenOptions, Shortener};
use fivebar::roadmap::timing::{smooth_path, time_path};

#[derive(Serialize)]
struct Row {
    path: &'static str,
    points: usize,
    grid_points: usize,
    duration_s: f64,
    duration_collocation_s: f64,
    smooth_and_time_median_ms: f64,
    smooth_and_time_p95_ms: f64,
    smooth_median_ms: f64,
    exact_check_ms: Option<f64>,
    repeats: usize,
}

#[derive(Serialize)]
struct Export {
    design: String,
    path: &'static str,
    /// Grid s, rest to rest.
    s: Vec<f64>,
    /// Per grid point: rows [a, b, lo, hi] of lo ≤ a·s̈ + b·ṡ² ≤ hi.
    rows: Vec<Vec<[f64; 4]>>,
    /// Per grid point: ṡ² ≤ x_max (speed limits; null for none).
    x_max: Vec<Option<f64>>,
    duration_interpolation_s: f64,
    duration_collocation_s: f64,
}

/// Runs `fivebar bench time`.
pub fn run(a: &super::bench::BenchArgs, json: bool) -> Result<()> {
    let report = a
        .report
        .as_ref()
        .context("`bench time` needs --report DIR/report.json (written by `fivebar demo`)")?;
    let text = std::fs::read_to_string(report)
        .with_context(|| format!("cannot read {}", report.display()))?;
    let r: serde_json::Value =
        serde_json::from_str(&text).with_context(|| format!("{} is not JSON", report.display()))?;
    let case = r["case"].as_str().context("the report names no case")?;
    let design = Design::builtin(case)?;
    let threshold = r["threshold"]
        .as_f64()
        .context("the report has no threshold")?;
    let dynamics = Dynamics::new(&design, MassModel::of_design(&design)?);
    let limits = dynamics.model().limits;
    let checker = Shortener::new(&design, ShortenOptions::for_plan(true, threshold, 1))?;
    let mut rows = Vec::new();
    let mut exports = Vec::new();
    for (name, key) in [
        ("avoiding", "path_avoiding"),
        ("not avoiding", "path_not_avoiding"),
    ] {
        let path: Vec<[f64; 6]> = serde_json::from_value(r[key].clone())
            .with_context(|| format!("{key} in {}", report.display()))?;
        if path.len() < 2 {
            continue;
        }
        let options = TimingOptions::default();
        let repeats = if a.quick { 5 } else { 200 };
        let mut total = Vec::with_capacity(repeats);
        let mut smooth = Vec::with_capacity(repeats);
        let mut duration = 0.0;
        for _ in 0..repeats {
            let t0 = std::time::Instant::now();
            let plan = time_path(&dynamics, &path, &limits, &options, None)?;
            total.push(t0.elapsed().as_secs_f64() * 1e3);
            smooth.push(plan.smoothing.smooth_ms);
            duration = plan.duration_s;
        }
        let collocation = TimingOptions {
            discretization: Discretization::Collocation,
            ..options
        };
        let col = time_path(&dynamics, &path, &limits, &collocation, None)?;
        let exact_check_ms = (name == "avoiding")
            .then(|| smooth_path(&dynamics, &path, Some(&checker)))
            .transpose()?
            .map(|s| s.report.check_ms);
        let stat = |v: &mut Vec<f64>, q: f64| {
            v.sort_by(f64::total_cmp);
            v[((v.len() - 1) as f64 * q).round() as usize]
        };
        rows.push(Row {
            path: name,
            points: path.len(),
            grid_points: options.grid_points,
            duration_s: duration,
            duration_collocation_s: col.duration_s,
            smooth_and_time_median_ms: stat(&mut total, 0.5),
            smooth_and_time_p95_ms: stat(&mut total, 0.95),
            smooth_median_ms: stat(&mut smooth, 0.5),
            exact_check_ms,
            repeats,
        });
        if a.export.is_some() {
            let smoothed = smooth_path(&dynamics, &path, None)?;
            let (points, _, lims) = grid_limits(
                &dynamics,
                &smoothed.input_path,
                &constraints_of(&limits),
                options.grid_points,
            )?;
            exports.push(Export {
                design: case.to_owned(),
                path: name,
                s: points.iter().map(|p| p.s).collect(),
                rows: lims
                    .iter()
                    .map(|l| l.rows.iter().map(|r| [r.a, r.b, r.lo, r.hi]).collect())
                    .collect(),
                x_max: lims
                    .iter()
                    .map(|l| l.x_max.is_finite().then_some(l.x_max))
                    .collect(),
                duration_interpolation_s: duration,
                duration_collocation_s: col.duration_s,
            });
        }
    }
    if let Some(file) = &a.export {
        std::fs::write(file, serde_json::to_string(&exports)?)
            .with_context(|| format!("cannot write {}", file.display()))?;
        eprintln!("bench time: wrote {}", file.display());
    }
    if json {
        return crate::print_json(&rows);
    }
    for r in &rows {
        println!(
            "{} ({} points, {} grid points): switch {:.4} s (collocation {:.4} s); smooth + time \
             median {:.2} ms, p95 {:.2} ms (smoothing {:.3} ms) over {} runs on one thread{}",
            r.path,
            r.points,
            r.grid_points,
            r.duration_s,
            r.duration_collocation_s,
            r.smooth_and_time_median_ms,
            r.smooth_and_time_p95_ms,
            r.smooth_median_ms,
            r.repeats,
            r.exact_check_ms
                .map_or(String::new(), |m| format!("; exact re-check {m:.0} ms"))
        );
    }
    Ok(())
}
