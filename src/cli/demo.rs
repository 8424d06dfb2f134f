//! `fivebar demo case1|case2 --out DIR`: find the case study's configurations by search,
//! build (or load) the roadmap, plan with and without avoidance, measure clearance along the
//! path, write `DIR/report.json` and, with the GUI stack, the pictures.

use std::path::Path;

use anyhow::{Context, Result, bail};
use serde::Serialize;

use std::sync::Arc;

use fivebar::cases::ceiling_floor::ceiling_over_floor;
use fivebar::cases::ellipse_pair::ellipse_candidates;
use fivebar::cases::tangent_points::ceiling_and_floor;
use fivebar::model::{Config, Design};
use fivebar::roadmap::Roadmap;
use fivebar::roadmap::build::BuildOptions;
use fivebar::roadmap::cache::Provenance;
use fivebar::roadmap::modes::min_mode_size;
use fivebar::roadmap::plan::{
    PlanResult, Planner, clearance_along, clearance_along_with, kerf_warning,
};
use fivebar::roadmap::shorten::Shortener;

/// The demo report (`DIR/report.json`).
#[derive(Serialize)]
pub struct DemoReport {
    pub case: String,
    pub design: String,
    /// What the case search found (the ellipse pair or the ceiling/floor pair).
    pub search: serde_json::Value,
    pub start: [f64; 6],
    pub goal: [f64; 6],
    pub ambient_distance: f64,
    /// Lengths of the shortened paths on C.
    pub path_length_avoiding: Option<f64>,
    pub path_length_not_avoiding: Option<f64>,
    /// Lengths of the graph paths they were shortened from.
    pub path_length_graph_avoiding: Option<f64>,
    pub path_length_graph_not_avoiding: Option<f64>,
    /// The shortened paths themselves (base-frame configurations; empty when that plan
    /// failed).
    pub path_avoiding: Vec<[f64; 6]>,
    pub path_not_avoiding: Vec<[f64; 6]>,
    /// How the paths were shortened (exact clearance of every segment of the avoiding one).
    pub shortening_avoiding: Option<fivebar::roadmap::shorten::ShortenReport>,
    pub shortening_not_avoiding: Option<fivebar::roadmap::shorten::ShortenReport>,
    /// Why a plan failed, when one did.
    pub plan_errors: Vec<String>,
    /// Set when the avoiding path comes closer to I than T, with the reason
    /// (`roadmap::plan::kerf_warning`).
    pub kerf_warning: Option<String>,
    /// Output singularities crossed along the (shortened) paths.
    pub output_crossings_avoiding: Option<fivebar::roadmap::crossings::OutputCrossings>,
    pub output_crossings_not_avoiding: Option<fivebar::roadmap::crossings::OutputCrossings>,
    /// Distance to I at evenly spaced points of the avoiding path (homotopy, 24 paths each).
    pub clearance_along_path: Vec<f64>,
    pub clearance_along_path_min: Option<f64>,
    pub clearance_path_failures: usize,
    // Build fields.
    pub epsilon: f64,
    pub radius: f64,
    pub threshold: f64,
    pub nodes: usize,
    pub edges: usize,
    pub edges_pruned: usize,
    pub input_modes: usize,
    pub output_modes: usize,
    pub io_modes: usize,
    pub min_mode_size: usize,
    pub component_sizes: serde_json::Value,
    pub roadmap: String,
    pub query_ms_avoiding: Option<f64>,
    /// Switch times under the default motors (the design's `[dynamics]` or the documented
    /// defaults), rest to rest, of the smoothed paths; `None` where timing failed.
    pub switch_time_avoiding_s: Option<f64>,
    pub switch_time_not_avoiding_s: Option<f64>,
    /// Peak |τ_φ|, |τ_ψ| of those switches, N·m.
    pub peak_torque_avoiding: Option<[f64; 2]>,
    pub peak_torque_not_avoiding: Option<[f64; 2]>,
    /// The whole timing of each path (model, limits, smoothing, peaks).
    pub timing_avoiding: Option<fivebar::roadmap::timing::TimedPlan>,
    pub timing_not_avoiding: Option<fivebar::roadmap::timing::TimedPlan>,
    /// Why timing a path failed, when it did.
    pub timing_errors: Vec<String>,
    pub images: Vec<String>,
}

/// Arguments of `fivebar demo`.
#[derive(clap::Args, Clone)]
pub struct DemoCmdArgs {
    /// Which case study.
    #[arg(value_enum)]
    pub case: super::args::CaseChoice,
    /// Output folder.
    #[arg(long)]
    pub out: std::path::PathBuf,
    #[command(flatten)]
    pub roadmap: super::args::RoadmapArgs,
    /// Only the report, no pictures.
    #[arg(long)]
    pub no_images: bool,
    /// Frames of path.gif (0: none).
    #[arg(long, default_value_t = 60)]
    pub frames: usize,
}

/// Runs `fivebar demo`.
pub fn run(a: &DemoCmdArgs, json: bool) -> Result<()> {
    let report = demo(&DemoArgs {
        case: a.case.name(),
        out: &a.out,
        options: a.roadmap.build_options(),
        cache: &a.roadmap.cache,
        images: !a.no_images,
        frames: a.frames,
    })?;
    if json {
        return crate::print_json(&report);
    }
    // The result on stdout (progress and stage lines went to stderr).
    let fmt =
        |v: Option<f64>, digits: usize| v.map_or("—".to_string(), |x| format!("{x:.digits$}"));
    println!(
        "{}: ε = {:.4}, T = {:.4}, {} nodes; {} input, {} output, {} input/output modes",
        report.case,
        report.epsilon,
        report.threshold,
        report.nodes,
        report.input_modes,
        report.output_modes,
        report.io_modes
    );
    println!(
        "path avoiding I: length {} (graph {}), clearance ≥ {}, switch {} s; not avoiding: \
         length {}, switch {} s",
        fmt(report.path_length_avoiding, 4),
        fmt(report.path_length_graph_avoiding, 4),
        // a lower bound, rounded down
        fmt(
            report
                .clearance_along_path_min
                .map(|c| (c * 1e4).floor() / 1e4),
            4
        ),
        fmt(report.switch_time_avoiding_s, 4),
        fmt(report.path_length_not_avoiding, 4),
        fmt(report.switch_time_not_avoiding_s, 4)
    );
    for e in report.plan_errors.iter().chain(&report.timing_errors) {
        println!("failed: {e}");
    }
    if let Some(w) = &report.kerf_warning {
        println!("warning: {w}");
    }
    println!(
        "wrote {} and {} pictures",
        a.out.join("report.json").display(),
        report.images.len()
    );
    Ok(())
}

/// What [`demo`] needs.
pub struct DemoArgs<'a> {
    pub case: &'a str,
    pub out: &'a Path,
    pub options: BuildOptions,
    pub cache: &'a Path,
    pub images: bool,
    #[cfg_attr(not(feature = "gui"), allow(dead_code))]
    pub frames: usize,
}

/// The demo end to end; returns the report it wrote to `DIR/report.json`.
pub fn demo(a: &DemoArgs) -> Result<DemoReport> {
    let design = Design::builtin(a.case).with_context(|| format!("`{}`", a.case))?;
    let (search, start, goal) = match a.case {
        "case1" => {
            let r = ellipse_candidates(&design, 4.0, 120)?;
            eprintln!("demo: case 1 candidates (both working-mode signs differ):");
            for (k, c) in r.candidates.iter().enumerate() {
                eprintln!(
                    "  {} ({:.4}, {:.4}) modes {:?}: aspects {:.3} and {:.3} (tol {:.3}, {:.3}), \
                     {:.2}° (tol {:.2}°), deviation/tolerance {:.2}{}",
                    if k == r.chosen { "*" } else { " " },
                    c.point[0],
                    c.point[1],
                    c.modes,
                    c.aspect_ratios[0],
                    c.aspect_ratios[1],
                    c.tolerance[0],
                    c.tolerance[1],
                    c.angle_deg,
                    c.tolerance[2],
                    c.normalised_deviation,
                    if c.within_tolerance { " (within)" } else { "" }
                );
            }
            let c = &r.candidates[r.chosen];
            let (start, goal) = (c.configs[0], c.configs[1]);
            (serde_json::to_value(&r)?, start, goal)
        }
        "case2" => {
            let c = ceiling_over_floor(&design)?;
            let best = &c.pairs[0];
            let (ce, fl) = (&c.arcs[best.ceiling], &c.arcs[best.floor]);
            eprintln!(
                "demo: case 2 ceiling arc ({}, x {:.3}..{:.3}) over floor arc ({}, x {:.3}..{:.3}): \
                 overlap {:.4}, gap floor − ceiling {:.4}..{:.4} (mean |gap| {:.4}), {} qualifying pairs",
                ce.family,
                ce.configs[0].z[0],
                ce.configs[ce.configs.len() - 1].z[0],
                fl.family,
                fl.configs[0].z[0],
                fl.configs[fl.configs.len() - 1].z[0],
                best.overlap,
                best.gap_min,
                best.gap_max,
                best.gap_mean_abs,
                c.qualifying_pairs
            );
            // The tangent-point search, for comparison.
            let tangent_points = ceiling_and_floor(&design).ok().map(|t| t.workspace_gap);
            let mut v = serde_json::to_value(&c)?;
            v["tangent_point_variant_gap"] = serde_json::json!(tangent_points);
            (v, c.start, c.goal)
        }
        other => bail!("unknown case `{other}` (cases: case1, case2)"),
    };
    let opts = a.options;
    let (r, provenance) = super::progress::load_or_build_with_bar(&design, &opts, a.cache)?;
    let roadmap = match &provenance {
        Provenance::Loaded(p) => format!("loaded {}", p.display()),
        Provenance::Built { path, reason } => format!("built ({reason}), saved {}", path.display()),
    };
    let r = Arc::new(r);
    let planner = Planner::new(&design, r.clone());
    let mut plan_errors = Vec::new();
    let (avoiding_sh, free_sh) = Shortener::for_plans(&design, r.threshold(), opts.seed)?;
    let mut run = |avoid: bool| -> Result<Option<PlanResult>> {
        let shortener = if avoid { &avoiding_sh } else { &free_sh };
        let label = if avoid {
            "demo: shortening the avoiding path"
        } else {
            "demo: shortening the other path"
        };
        let planned = super::progress::with_progress(label, |c, _| {
            planner.plan_shortened(&start, &goal, avoid, shortener, c)
        });
        Ok(match planned {
            Ok(p) => Some(p),
            Err(e) => {
                plan_errors.push(format!(
                    "{}: {e}",
                    if avoid { "avoiding" } else { "not avoiding" }
                ));
                None
            }
        })
    };
    let avoiding = run(true)?;
    let not_avoiding = run(false)?;
    // Clearance along the avoiding path.
    // With the avoiding shortener's exact solvers (same seed) when it set them up (T > 0).
    let (clearance, failures) = match (&avoiding, avoiding_sh.clearance_solver()) {
        (Some(p), Some(solver)) => clearance_along_with(solver, &p.path, 24),
        (Some(p), None) => clearance_along(&design, &p.path, 24, opts.seed)?,
        (None, _) => (Vec::new(), 0),
    };
    // Both paths timed under the default motors; the avoiding one's smoothed curve re-checked
    // against T by the avoiding shortener's exact check.
    let mut timing_errors = Vec::new();
    let mut time = |plan: Option<&PlanResult>, checker: Option<&Shortener>, label: &str| {
        let p = plan?;
        match super::time::time_plan(
            &design,
            &p.path,
            checker,
            &super::time::MotorArgs::defaults(),
        ) {
            Ok(t) => Some(t),
            Err(e) => {
                timing_errors.push(format!("{label}: {e:#}"));
                None
            }
        }
    };
    let timing_avoiding = time(avoiding.as_ref(), Some(&avoiding_sh), "avoiding");
    let timing_not_avoiding = time(not_avoiding.as_ref(), None, "not avoiding");
    let n = r.graph().nodes.len();
    let min_mode_size = min_mode_size(opts.min_mode_fraction, n);
    let modes = r.modes();
    let mut report = DemoReport {
        case: a.case.to_string(),
        design: design.name().to_string(),
        search,
        start: start.z,
        goal: goal.z,
        ambient_distance: start.distance(&goal),
        path_length_avoiding: avoiding.as_ref().map(|p| p.path_length),
        path_length_not_avoiding: not_avoiding.as_ref().map(|p| p.path_length),
        path_length_graph_avoiding: avoiding.as_ref().map(|p| p.path_length_graph),
        path_length_graph_not_avoiding: not_avoiding.as_ref().map(|p| p.path_length_graph),
        path_avoiding: avoiding
            .as_ref()
            .map(|p| p.path.clone())
            .unwrap_or_default(),
        path_not_avoiding: not_avoiding
            .as_ref()
            .map(|p| p.path.clone())
            .unwrap_or_default(),
        shortening_avoiding: avoiding.as_ref().and_then(|p| p.shortening.clone()),
        shortening_not_avoiding: not_avoiding.as_ref().and_then(|p| p.shortening.clone()),
        plan_errors,
        output_crossings_avoiding: avoiding.as_ref().map(|p| p.output_crossings.clone()),
        output_crossings_not_avoiding: not_avoiding.as_ref().map(|p| p.output_crossings.clone()),
        clearance_along_path_min: clearance.iter().copied().reduce(f64::min),
        kerf_warning: kerf_warning(&clearance, r.threshold()),
        clearance_along_path: clearance,
        clearance_path_failures: failures,
        epsilon: r.epsilon(),
        radius: r.graph().radius,
        threshold: r.threshold(),
        nodes: n,
        edges: r.keep().len(),
        edges_pruned: r.keep().iter().filter(|k| !**k).count(),
        input_modes: modes.input.count_at_least(min_mode_size),
        output_modes: modes.output.count_at_least(min_mode_size),
        io_modes: modes.io.count_at_least(min_mode_size),
        min_mode_size,
        component_sizes: serde_json::json!({
            "input": modes.input.sizes,
            "output": modes.output.sizes,
            "io": modes.io.sizes,
        }),
        roadmap,
        query_ms_avoiding: avoiding.as_ref().map(|p| p.query_ms),
        switch_time_avoiding_s: timing_avoiding.as_ref().map(|t| t.duration_s),
        switch_time_not_avoiding_s: timing_not_avoiding.as_ref().map(|t| t.duration_s),
        peak_torque_avoiding: timing_avoiding.as_ref().map(|t| t.peak_torque),
        peak_torque_not_avoiding: timing_not_avoiding.as_ref().map(|t| t.peak_torque),
        timing_avoiding,
        timing_not_avoiding,
        timing_errors,
        images: Vec::new(),
    };
    std::fs::create_dir_all(a.out).with_context(|| format!("cannot create {}", a.out.display()))?;
    // The numbers first, so a machine without a GPU adapter still gets the report.
    let path = a.out.join("report.json");
    let write = |report: &DemoReport| -> Result<()> {
        std::fs::write(&path, serde_json::to_string_pretty(report)?)
            .with_context(|| format!("cannot write {}", path.display()))
    };
    write(&report)?;
    eprintln!(
        "demo: ambient {:.4}, avoiding {:?}, not avoiding {:?}; {} / {} / {} modes; wrote {}",
        report.ambient_distance,
        report.path_length_avoiding,
        report.path_length_not_avoiding,
        report.input_modes,
        report.output_modes,
        report.io_modes,
        path.display()
    );
    if let Some(w) = &report.kerf_warning {
        eprintln!("demo: warning: {w}");
    }
    for (label, t) in [
        ("avoiding", &report.timing_avoiding),
        ("not avoiding", &report.timing_not_avoiding),
    ] {
        if let Some(t) = t {
            eprintln!(
                "demo: {label}: switch time {:.4} s, peak torques {:.3} / {:.3} N·m",
                t.duration_s, t.peak_torque[0], t.peak_torque[1]
            );
        }
    }
    for e in &report.timing_errors {
        eprintln!("demo: timing failed: {e}");
    }
    if a.images {
        report.images = images(
            &design,
            &r,
            &start,
            &goal,
            avoiding.as_ref(),
            not_avoiding.as_ref(),
            a,
        )
        .context("pictures (report.json is written; --no-images skips them)")?;
        write(&report)?;
    }
    Ok(report)
}

#[cfg(feature = "gui")]
fn images(
    design: &Design,
    r: &Roadmap,
    start: &Config,
    _goal: &Config,
    avoiding: Option<&PlanResult>,
    not_avoiding: Option<&PlanResult>,
    a: &DemoArgs,
) -> Result<Vec<String>> {
    use fivebar::render::coloring::{Coloring, scene_points};
    use fivebar::render::export::{animate, render_view, save_png};
    use fivebar::render::{Scene, ScenePath, View, palette};
    let mut renderer = super::render::renderer()?;
    let mut written = Vec::new();
    let frac = BuildOptions::default().min_mode_fraction;
    let scene_for = |coloring: Coloring| -> Result<Scene> {
        let (pts, colors, legend) = scene_points(design, Some(r), coloring, frac, 0)?;
        let mut s = Scene::new(design);
        s.splat_px = if pts.len() > 40_000 { 1.6 } else { 2.6 };
        s.set_points(pts, colors, legend);
        s.title = format!("five-bar `{}`: demo {}", design.name(), a.case);
        if let Some(p) = not_avoiding {
            s.paths.push(ScenePath {
                configs: p.path.iter().map(|z| Config { z: *z }).collect(),
                color: palette::PATH_NO_AVOID,
                label: format!("path without avoidance ({:.3})", p.path_length),
                ellipses: false,
                point_colors: Vec::new(),
            });
        }
        if let Some(p) = avoiding {
            s.paths.push(ScenePath {
                configs: p.path.iter().map(|z| Config { z: *z }).collect(),
                color: palette::PATH,
                label: format!("path with avoidance ({:.3})", p.path_length),
                ellipses: true,
                point_colors: Vec::new(),
            });
        }
        s.marker = Some(*start);
        Ok(s)
    };
    for (name, coloring, view) in [
        ("overview_io_modes.png", Coloring::IoMode, View::All),
        ("overview_output_modes.png", Coloring::OutputMode, View::All),
        (
            "manifold_input_modes.png",
            Coloring::InputMode,
            View::Manifold,
        ),
        (
            "manifold_clearance.png",
            Coloring::Clearance,
            View::Manifold,
        ),
    ] {
        let s = scene_for(coloring)?;
        let (w, h) = if view == View::All {
            (1600, 1000)
        } else {
            (1000, 800)
        };
        let img = render_view(&mut renderer, &s, view, w, h)?;
        let p = a.out.join(name);
        save_png(&img, &p)?;
        eprintln!("demo: wrote {}", p.display());
        written.push(name.to_string());
    }
    if avoiding.is_some() && a.frames >= 2 {
        let mut s = scene_for(Coloring::OutputMode)?;
        // Animate along the avoiding path (the last one pushed): put it first.
        s.paths.reverse();
        let p = a.out.join("path.gif");
        let rep = animate(
            &mut renderer,
            &s,
            View::All,
            960,
            600,
            a.frames,
            Some(&p),
            None,
            60,
            |k, n| {
                if k % 20 == 0 || k == n {
                    eprintln!("demo: animation frame {k}/{n}");
                }
                true
            },
        )?;
        eprintln!(
            "demo: wrote {} ({} frames, render {:.0} ms, encode {:.0} ms)",
            p.display(),
            rep.frames,
            rep.render_ms,
            rep.encode_ms
        );
        written.push("path.gif".into());
    }
    Ok(written)
}

#[cfg(not(feature = "gui"))]
fn images(
    _: &Design,
    _: &Roadmap,
    _: &Config,
    _: &Config,
    _: Option<&PlanResult>,
    _: Option<&PlanResult>,
    _: &DemoArgs,
) -> Result<Vec<String>> {
    bail!("images need the GUI stack: rebuild with the default `gui` feature, or pass --no-images")
}
