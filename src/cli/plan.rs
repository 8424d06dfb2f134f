//! `fivebar plan DESIGN --start Z --goal Z`: plan on the (cached) roadmap, shorten the path on
//! C keeping T, measure its clearance, and print the lengths, the output singularities crossed
//! and the clearance.

use anyhow::Result;
use clap::Args;
use serde::Serialize;

use fivebar::roadmap::cache::Provenance;
use fivebar::roadmap::plan::{
    CROSSING_SPACING, PlanResult, Planner, clearance_along, clearance_along_with, kerf_warning,
};
use fivebar::roadmap::shorten::{ShortenOptions, Shortener};
use fivebar::roadmap::trajectory::trajectory;

/// Arguments of `fivebar plan`.
#[derive(Args)]
pub struct PlanArgs {
    /// Design file (TOML) or built-in name (case1, case2).
    pub design: String,
    #[command(flatten)]
    pub endpoints: super::args::EndpointArgs,
    /// Plan on the whole radius graph, without input-singularity avoidance.
    #[arg(long)]
    pub no_avoid: bool,
    /// Keep the graph path: do not shorten it on C.
    #[arg(long)]
    pub no_shorten: bool,
    /// Also write the joint trajectory along the path as CSV
    /// (s,t,phi_rad,psi_rad,x,y,working_mode; angles unwrapped).
    #[arg(long, value_name = "FILE.csv")]
    pub trajectory: Option<std::path::PathBuf>,
    /// Also smooth the path to C², time it under the motors' limits (TOPP-RA) and report the
    /// switch time and peak torques (`fivebar time` writes the timed trajectory).
    #[arg(long)]
    pub timed: bool,
    #[command(flatten)]
    pub motors: super::time::MotorArgs,
    #[command(flatten)]
    pub roadmap: super::args::RoadmapArgs,
}

/// `plan --json`: the plan and the clearance along its path.
#[derive(Serialize)]
struct PlanOut<'a> {
    #[serde(flatten)]
    plan: &'a PlanResult,
    /// Distance to I at 24 evenly spaced points of the path.
    clearance_along_path: &'a [f64],
    clearance_along_path_min: f64,
    clearance_path_failures: usize,
    /// Set when the path comes closer to I than T, with the reason.
    kerf_warning: Option<String>,
    /// With `--timed`: the smoothed, timed path (switch time, peak torques, model).
    #[serde(skip_serializing_if = "Option::is_none")]
    timing: Option<&'a fivebar::roadmap::timing::TimedPlan>,
}

/// What a plan computed, before it is printed.
pub struct Planned {
    /// The plan.
    pub result: PlanResult,
    /// Clearance at 24 points, the failed paths.
    pub clearance: (Vec<f64>, usize),
    /// The kerf warning, if any.
    pub warning: Option<String>,
    /// With `--timed` (or `fivebar time`): the timed path.
    pub timing: Option<fivebar::roadmap::timing::TimedPlan>,
}

/// Runs `fivebar plan`.
pub fn run(a: &PlanArgs, json: bool) -> Result<()> {
    let planned = compute(a)?;
    let (result, (clearance, failures), warning) =
        (&planned.result, &planned.clearance, &planned.warning);
    let min_clearance = clearance.iter().copied().fold(f64::INFINITY, f64::min);
    if json {
        return crate::print_json(&PlanOut {
            plan: result,
            clearance_along_path: clearance,
            clearance_along_path_min: min_clearance,
            clearance_path_failures: *failures,
            kerf_warning: warning.clone(),
            timing: planned.timing.as_ref(),
        });
    }
    print_plan(result, min_clearance, *failures);
    if let Some(t) = &planned.timing {
        super::time::print_timing(t);
    }
    Ok(())
}

/// Plans (and, with `--timed`, times) as `fivebar plan` does; prints only progress and
/// warnings, on stderr.
pub fn compute(a: &PlanArgs) -> Result<Planned> {
    let design = crate::load_design(&a.design)?;
    let (s, g) = a.endpoints.configs(&design)?;
    if a.timed {
        // A bad [dynamics] table or limit is refused before any roadmap is built.
        a.motors.resolve(&design)?;
    }
    let avoid = !a.no_avoid;
    let opts = a.roadmap.build_options();
    let (roadmap, provenance) =
        super::progress::load_or_build_with_bar(&design, &opts, &a.roadmap.cache)?;
    if let Provenance::Loaded(path) = &provenance {
        eprintln!("plan: loaded the roadmap from {}", path.display());
    }
    let roadmap = std::sync::Arc::new(roadmap);
    let planner = Planner::new(&design, roadmap.clone());
    let shortener = if a.no_shorten {
        None
    } else {
        Some(Shortener::new(
            &design,
            ShortenOptions::for_plan(avoid, roadmap.threshold(), opts.seed),
        )?)
    };
    let result = match &shortener {
        None => planner.plan(&s, &g, avoid)?,
        Some(sh) => super::progress::with_progress("plan: shortening", |c, _| {
            planner.plan_shortened(&s, &g, avoid, sh, c)
        })?,
    };
    // The shortener's exact solvers (same seed) when it set them up, else a fresh set-up.
    let (clearance, failures) = match shortener.as_ref().and_then(|sh| sh.clearance_solver()) {
        Some(solver) => clearance_along_with(solver, &result.path, 24),
        None => clearance_along(&design, &result.path, 24, opts.seed)?,
    };
    let warning = if avoid {
        kerf_warning(&clearance, roadmap.threshold())
    } else {
        None
    };
    if let Some(w) = &warning {
        eprintln!("plan: warning: {w}");
    }
    if let Some(file) = &a.trajectory {
        use anyhow::Context;
        let tr = trajectory(&design, &result.path, CROSSING_SPACING);
        std::fs::write(file, tr.to_csv())
            .with_context(|| format!("cannot write {}", file.display()))?;
        eprintln!(
            "plan: wrote {} ({} samples, {} output singularities crossed)",
            file.display(),
            tr.samples.len(),
            tr.crossings.len()
        );
    }
    let timing = if a.timed {
        // The avoiding path's smoothed curve is re-checked against T by the same exact check.
        let checker = if avoid { shortener.as_ref() } else { None };
        Some(super::time::time_plan(
            &design,
            &result.path,
            checker,
            &a.motors,
        )?)
    } else {
        None
    };
    Ok(Planned {
        result,
        clearance: (clearance, failures),
        warning,
        timing,
    })
}

fn print_plan(result: &PlanResult, min_clearance: f64, failures: usize) {
    let avoid = result.avoid;
    println!(
        "{} path: ambient distance {:.6}, path length {:.6} (graph path {:.6}, node chords {:.6}), \
         {} nodes, A* {:.2} ms",
        if avoid { "avoiding" } else { "not avoiding" },
        result.ambient_distance,
        result.path_length,
        result.path_length_graph,
        result.node_path_length,
        result.nodes.len(),
        result.query_ms
    );
    let c = &result.output_crossings;
    println!(
        "output singularities crossed: {} (ACP {}, BDF {}; graph path {}), modes {}",
        c.total,
        c.acp,
        c.bdf,
        result.output_crossings_graph.total,
        c.modes_visited.join(" → ")
    );
    if let Some(sh) = &result.shortening {
        println!(
            "shortened in {:.0} ms: {} shortcuts, {} relaxation iterations, {} pinned points, \
             {} repair rounds{}; clearance of all {} segments ≥ {} (exact least value; {} \
             interiors solved, the rest bounded by their end points; {} failed paths)",
            sh.elapsed_ms,
            sh.shortcuts,
            sh.relax_iterations,
            sh.pinned_points,
            sh.repair_rounds,
            if sh.fell_back_to_graph {
                " (fell back to the graph path)"
            } else {
                ""
            },
            sh.segments_checked,
            sh.min_clearance
                .map_or("— (not checked: no threshold)".to_string(), |m| format!(
                    "{m:.4}"
                )),
            sh.segments_solved,
            sh.failed_paths
        );
    }
    println!(
        "smallest node clearance {:.4}, smallest clearance at 24 points of the path {:.4} ({} failed paths)",
        result.min_node_clearance, min_clearance, failures
    );
}
