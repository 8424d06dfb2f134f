//! `fivebar`: the command-line front end.
//!
//! Every command takes a DESIGN: a path to a design TOML file, or the name of a built-in design
//! (`case1`, `case2`). Angles are radians, positions are base-frame. `--json` prints one JSON
//! document whose schema is in `docs/cli-json.md`.

mod cli;

use std::path::Path;
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::{Parser, Subcommand};
use serde::Serialize;

use fivebar::model::{
    BUILTIN_DESIGNS, Config, ConfigReport, Design, DesignParams, FiveBarSystem, system::VAR_NAMES,
};
use fivebar::nag::{Parallelism, PathCounts, SolveOptions};
use fivebar::roadmap::clearance::ClearanceSolver;

/// Configuration spaces and mode-switching motion planning for parallel five-bar manipulators.
#[derive(Parser)]
#[command(name = "fivebar", version, about)]
struct Cli {
    /// Without a command, the desktop app opens on Case 1 (needs a display).
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Describe a design: dimensions, frames, reach, and its polynomial system F, g.
    Info {
        /// Design file (TOML) or built-in name (case1, case2).
        design: String,
        /// Also print every polynomial in full.
        #[arg(long)]
        polys: bool,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Forward kinematics: both assembly branches at input angles (φ, ψ).
    Fk {
        /// Design file (TOML) or built-in name (case1, case2).
        design: String,
        /// φ, angle of link AC from the base +x axis, radians.
        #[arg(long, allow_hyphen_values = true)]
        phi: f64,
        /// ψ, angle of link BD from the base +x axis, radians.
        #[arg(long, allow_hyphen_values = true)]
        psi: f64,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Inverse kinematics: every working mode reaching the end-effector point (x, y).
    Ik {
        /// Design file (TOML) or built-in name (case1, case2).
        design: String,
        /// End effector x, base frame.
        #[arg(long, allow_hyphen_values = true)]
        x: f64,
        /// End effector y, base frame.
        #[arg(long, allow_hyphen_values = true)]
        y: f64,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Distance from a configuration (or a segment) to the input singularities I, by
    /// homotopy continuation (24 paths per end point, 36 for a segment's interior).
    SolveDistance {
        /// Design file (TOML) or built-in name (case1, case2).
        design: String,
        /// The point z: six comma-separated numbers, base frame.
        #[arg(long, allow_hyphen_values = true)]
        point: String,
        /// End of a segment from --point (six comma-separated numbers).
        #[arg(long, allow_hyphen_values = true)]
        to: Option<String>,
        /// Seed of the random choices of the generic solve.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// An ε-sample of the configuration space (closed-form charts, greedy subsampling).
    Sample {
        /// Design file (TOML) or built-in name (case1, case2).
        design: String,
        /// ε: every configuration is within ε of a sample point. Default: ε = factor · W / 2
        /// with W the weak-feature-size estimate from geometric 2-bottlenecks (slow: minutes).
        #[arg(long, allow_hyphen_values = true)]
        eps: Option<f64>,
        /// Factor on ε = factor · W / 2 (1 is the paper's 2ε = W; the default 0.5 keeps r(ε) below
        /// the shortest bottleneck 2W, see docs/roadmap.md).
        #[arg(long, default_value_t = fivebar::roadmap::build::DEFAULT_EPSILON_FACTOR)]
        factor: f64,
        /// Write the sample as CSV (one configuration per line: the six z coordinates, base frame).
        #[arg(long)]
        out: Option<std::path::PathBuf>,
        /// Also measure the coverage radius against an independent check set (slower).
        #[arg(long)]
        check: bool,
        /// `charts`: closed-form FK/IK charts (fast); `slices`: the general sampler, coordinate
        /// slices in rotated coordinates solved by parameter homotopies.
        #[arg(long, default_value = "charts")]
        method: String,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Build the roadmap: W, ε-sample, radius graph, chords that follow C, clearances, pruning,
    /// modes checked against the exact topology.
    Build {
        /// Design file (TOML) or built-in name (case1, case2).
        design: String,
        /// ε (default: factor · W / 2 from the wfs estimate).
        #[arg(long, allow_hyphen_values = true)]
        eps: Option<f64>,
        /// Factor on ε = factor · W / 2 (1 is the paper's 2ε = W; the default 0.5 keeps r(ε) below
        /// the shortest bottleneck 2W, see docs/roadmap.md).
        #[arg(long, default_value_t = fivebar::roadmap::build::DEFAULT_EPSILON_FACTOR)]
        factor: f64,
        /// Pruning threshold T (default: r(ε)).
        #[arg(long, allow_hyphen_values = true)]
        threshold: Option<f64>,
        /// Sample with the general coordinate-slice sampler instead of the closed-form charts.
        #[arg(long)]
        general_sampler: bool,
        /// The paper's plain radius graph: keep the chords that leave C (shortcuts through
        /// ambient space between sheets of C), for comparison (docs/roadmap.md).
        #[arg(long)]
        paper_edges: bool,
        /// Where the wfs estimate W is cached (when ε is derived from it).
        #[arg(long, default_value = ".fivebar-cache")]
        cache: std::path::PathBuf,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Plan a motion between two configurations on the (cached) roadmap.
    Plan(cli::plan::PlanArgs),
    /// Path length against ε at a fixed T: case-study and random pairs, avoiding or not,
    /// graph path and shortened path (a Markdown table).
    Converge(cli::converge::ConvergeArgs),
    /// The input and output singularity curves as polylines of exact configurations (JSON).
    Curves(cli::curves::CurvesArgs),
    /// Render a view (or all four) offscreen to a PNG.
    #[cfg(feature = "gui")]
    Render {
        /// Design file (TOML) or built-in name (case1, case2).
        design: String,
        /// Output PNG.
        #[arg(long)]
        out: std::path::PathBuf,
        /// The configuration shown by the mechanism view (default: one IK solution).
        #[arg(long, allow_hyphen_values = true)]
        config: Option<String>,
        #[command(flatten)]
        scene: SceneOpts,
    },
    /// Plan a path and animate the mechanism along it (GIF and/or PNG frames).
    #[cfg(feature = "gui")]
    Animate {
        /// Design file (TOML) or built-in name (case1, case2).
        design: String,
        /// Start configuration: six comma-separated numbers, base frame.
        #[arg(long, allow_hyphen_values = true)]
        start: String,
        /// Goal configuration: six comma-separated numbers, base frame.
        #[arg(long, allow_hyphen_values = true)]
        goal: String,
        /// Plan without input-singularity avoidance.
        #[arg(long)]
        no_avoid: bool,
        /// Number of frames.
        #[arg(long, default_value_t = 120)]
        frames: usize,
        /// Output GIF.
        #[arg(long)]
        out: Option<std::path::PathBuf>,
        /// Also write frame_0000.png … into this folder.
        #[arg(long)]
        frames_dir: Option<std::path::PathBuf>,
        #[command(flatten)]
        scene: SceneOpts,
    },
    /// A case study end to end: search its configurations, build, plan both ways, write
    /// DIR/report.json and pictures (overviews, manifold views, path.gif).
    Demo {
        /// case1 or case2.
        case: String,
        /// Output folder.
        #[arg(long)]
        out: std::path::PathBuf,
        /// ε (default: factor · W / 2).
        #[arg(long, allow_hyphen_values = true)]
        eps: Option<f64>,
        /// Pruning threshold T (default: r(ε)).
        #[arg(long, allow_hyphen_values = true)]
        threshold: Option<f64>,
        /// Cache directory for built roadmaps.
        #[arg(long, default_value = ".fivebar-cache")]
        cache: std::path::PathBuf,
        /// Only the report, no pictures.
        #[arg(long)]
        no_images: bool,
        /// Frames of path.gif (0: none).
        #[arg(long, default_value_t = 60)]
        frames: usize,
    },
    /// Open the desktop app on a built-in design (the default with no command).
    #[cfg(feature = "gui")]
    App {
        /// Built-in design (case1, case2).
        #[arg(default_value = "case1")]
        design: String,
    },
    /// Exact mode counts from fine grids of the (φ, ψ) torus and of the workspace, to compare
    /// with a roadmap's counts.
    Topology {
        /// Design file (TOML) or built-in name (case1, case2).
        design: String,
        /// Grid cells per angle / axis.
        #[arg(long, default_value_t = 400)]
        n: usize,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Print the distance-to-I system at one point (end-point critical points, Lagrange form)
    /// as a Bertini input file, for comparisons with other solvers.
    ExportDistanceSystem {
        /// Design file (TOML) or built-in name (case1, case2).
        design: String,
        /// The point z: six comma-separated numbers, base frame.
        #[arg(long, allow_hyphen_values = true)]
        point: String,
    },
    /// Benchmarks.
    Bench {
        /// What to benchmark (`nag`, `render`).
        what: String,
        /// Smaller systems, fewer targets.
        #[arg(long)]
        quick: bool,
        /// The systems of scripts/bench-vs-bertini.sh instead.
        #[arg(long)]
        compare: bool,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
}

/// Picture options shared by `render` and `animate`.
#[cfg(feature = "gui")]
#[derive(clap::Args)]
struct SceneOpts {
    /// manifold, workspace, input, mechanism or all.
    #[arg(long, default_value = "all")]
    view: String,
    /// Frame width, pixels.
    #[arg(long, default_value_t = 1600)]
    width: u32,
    /// Frame height, pixels.
    #[arg(long, default_value_t = 1000)]
    height: u32,
    /// Point colouring: working-mode, branch (no roadmap needed), input, output, io,
    /// clearance (build or load the roadmap).
    #[arg(long, default_value = "working-mode")]
    color: String,
    /// 3D camera azimuth, degrees.
    #[arg(long, default_value_t = -50.0, allow_hyphen_values = true)]
    yaw: f32,
    /// 3D camera elevation, degrees.
    #[arg(long, default_value_t = 25.0, allow_hyphen_values = true)]
    pitch: f32,
    /// 3D camera zoom (> 1 is closer).
    #[arg(long, default_value_t = 1.0)]
    zoom: f32,
    /// ε of the roadmap (default: factor · W / 2).
    #[arg(long, allow_hyphen_values = true)]
    eps: Option<f64>,
    /// Pruning threshold T (default: r(ε)).
    #[arg(long, allow_hyphen_values = true)]
    threshold: Option<f64>,
    /// Cache directory for built roadmaps.
    #[arg(long, default_value = ".fivebar-cache")]
    cache: std::path::PathBuf,
    /// FK grid size per angle when no roadmap is used.
    #[arg(long, default_value_t = 160)]
    grid: usize,
}

#[cfg(feature = "gui")]
impl SceneOpts {
    fn args(self) -> cli::render::SceneArgs {
        cli::render::SceneArgs {
            view: self.view,
            width: self.width,
            height: self.height,
            color: self.color,
            yaw_deg: self.yaw,
            pitch_deg: self.pitch,
            zoom: self.zoom,
            eps: self.eps,
            threshold: self.threshold,
            cache: self.cache,
            grid: self.grid,
        }
    }
}

/// Loads a design by path, or by built-in name when no such file exists.
fn load_design(arg: &str) -> Result<Design> {
    let path = Path::new(arg);
    if path.exists() || arg.ends_with(".toml") {
        return Design::load(path).map_err(Into::into);
    }
    if BUILTIN_DESIGNS.iter().any(|(n, _)| *n == arg) {
        return Design::builtin(arg).map_err(Into::into);
    }
    anyhow::bail!(
        "`{arg}` is neither a design file nor a built-in design (built-ins: {})",
        BUILTIN_DESIGNS
            .iter()
            .map(|(n, _)| *n)
            .collect::<Vec<_>>()
            .join(", ")
    )
}

#[derive(Serialize)]
struct PolyInfo {
    name: &'static str,
    degree: u32,
    terms: usize,
    text: String,
}

#[derive(Serialize)]
struct InfoReport<'a> {
    name: &'a str,
    params: &'a DesignParams,
    canonical_angle_rad: f64,
    ground_length: f64,
    coupler_radius: f64,
    cd_range: [f64; 2],
    dyad_range: [f64; 2],
    variables: [&'static str; 6],
    polynomials: Vec<PolyInfo>,
}

#[derive(Serialize)]
struct FkEntry {
    branch: i8,
    configuration: ConfigReport,
}

#[derive(Serialize)]
struct FkReport<'a> {
    design: &'a str,
    phi: f64,
    psi: f64,
    solutions: Vec<FkEntry>,
}

#[derive(Serialize)]
struct IkEntry {
    left: i8,
    right: i8,
    configuration: ConfigReport,
}

#[derive(Serialize)]
struct IkReport<'a> {
    design: &'a str,
    x: f64,
    y: f64,
    solutions: Vec<IkEntry>,
}

fn print_json(value: &impl Serialize) -> Result<()> {
    println!("{}", serde_json::to_string_pretty(value)?);
    Ok(())
}

fn config_text(r: &ConfigReport) -> String {
    let ellipse = match &r.ellipse {
        Some(e) => format!(
            "ellipse σ1 = {:.6}, σ2 = {:.6}, major axis {:.4} rad, aspect {}",
            e.semi_major,
            e.semi_minor,
            e.major_axis_angle_rad,
            e.aspect_ratio
                .map_or_else(|| "∞".to_owned(), |a| format!("{a:.4}"))
        ),
        None => "ellipse: unbounded (input singular)".to_owned(),
    };
    format!(
        "  P = ({:.9}, {:.9})  φ = {:.9}  ψ = {:.9}\n  g = {:.6e}  ACP = {:.6e}  BDF = {:.6e}  \
         CDF = {:.6e}  residual = {:.1e}\n  {ellipse}",
        r.x, r.y, r.phi, r.psi, r.g, r.output_acp, r.output_bdf, r.input_cdf, r.residual
    )
}

fn info(design: &Design, polys: bool, json: bool) -> Result<()> {
    let sys = FiveBarSystem::new(design);
    let names = ["F1", "F2", "F3", "F4"];
    let mut poly_infos: Vec<PolyInfo> = sys
        .f
        .iter()
        .zip(names)
        .map(|(p, name)| PolyInfo {
            name,
            degree: p.degree(),
            terms: p.n_terms(),
            text: p.display_with(&VAR_NAMES),
        })
        .collect();
    poly_infos.push(PolyInfo {
        name: "g",
        degree: sys.g.degree(),
        terms: sys.g.n_terms(),
        text: sys.g.display_with(&VAR_NAMES),
    });
    let d = design.params();
    let (cd_min, cd_max) = design.cd_range();
    let report = InfoReport {
        name: design.name(),
        params: d,
        canonical_angle_rad: design.frame().angle_rad,
        ground_length: design.ground_length(),
        coupler_radius: design.coupler_radius(),
        cd_range: [cd_min, cd_max],
        dyad_range: [(d.l2 - d.l4).abs(), d.l2 + d.l4],
        variables: VAR_NAMES,
        polynomials: poly_infos,
    };
    if json {
        return print_json(&report);
    }
    println!("design {}", report.name);
    println!(
        "  A = ({}, {})  B = ({}, {})  (base frame)",
        d.a_x, d.a_y, d.b_x, d.b_y
    );
    println!(
        "  l1 = {}  l2 = {}  l3 = {}  l4 = {}  p = {}  q = {}",
        d.l1, d.l2, d.l3, d.l4, d.p, d.q
    );
    println!(
        "  canonical frame: origin A, +x at {:.9} rad from base +x; |AB| = {:.9}",
        report.canonical_angle_rad, report.ground_length
    );
    println!("  |CP| = {:.9}", report.coupler_radius);
    println!(
        "  |CD| ranges over [{:.6}, {:.6}]; the dyad C-F-D closes for |CD| in [{:.6}, {:.6}]",
        cd_min, cd_max, report.dyad_range[0], report.dyad_range[1]
    );
    println!("  polynomial system in z = (x, y, c_phi, s_phi, c_psi, s_psi), canonical frame:");
    for p in &report.polynomials {
        println!("    {}: degree {}, {} terms", p.name, p.degree, p.terms);
        if polys {
            println!("      {}", p.text);
        }
    }
    Ok(())
}

fn fk(design: &Design, phi: f64, psi: f64, json: bool) -> Result<()> {
    let sys = FiveBarSystem::new(design);
    let sols = design.forward_kinematics(phi, psi).with_context(|| {
        format!(
            "forward kinematics of {} at φ = {phi}, ψ = {psi}",
            design.name()
        )
    })?;
    let report = FkReport {
        design: design.name(),
        phi,
        psi,
        solutions: sols
            .iter()
            .map(|s| FkEntry {
                branch: s.branch,
                configuration: ConfigReport::new(design, &sys, &s.config),
            })
            .collect(),
    };
    if json {
        return print_json(&report);
    }
    println!(
        "forward kinematics of {} at φ = {phi}, ψ = {psi}",
        design.name()
    );
    for e in &report.solutions {
        println!("branch {:+}", e.branch);
        println!("{}", config_text(&e.configuration));
    }
    Ok(())
}

fn ik(design: &Design, x: f64, y: f64, json: bool) -> Result<()> {
    let sys = FiveBarSystem::new(design);
    let sols = design
        .inverse_kinematics(x, y)
        .with_context(|| format!("inverse kinematics of {} at ({x}, {y})", design.name()))?;
    let report = IkReport {
        design: design.name(),
        x,
        y,
        solutions: sols
            .iter()
            .map(|s| IkEntry {
                left: s.left,
                right: s.right,
                configuration: ConfigReport::new(design, &sys, &s.config),
            })
            .collect(),
    };
    if json {
        return print_json(&report);
    }
    println!(
        "inverse kinematics of {} at ({x}, {y}): {} working mode(s)",
        design.name(),
        report.solutions.len()
    );
    for e in &report.solutions {
        println!("working mode (ACP {:+}, BDF {:+})", e.left, e.right);
        println!("{}", config_text(&e.configuration));
    }
    Ok(())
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
    method: &str,
    json: bool,
) -> Result<()> {
    anyhow::ensure!(
        method == "charts" || method == "slices",
        "unknown --method `{method}` (charts, slices)"
    );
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
            let est = estimate_wfs(design, &WfsOptions::default(), &mut |e| {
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
    let (s, slices) = if method == "slices" {
        let ss = fivebar::manifold::slices::slice_sample(design, eps, 1, &mut |k, n| {
            eprintln!("slices: coordinate pair {k}/{n}")
        })?;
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
        method: method.to_string(),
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

#[allow(clippy::too_many_arguments)]
fn build(
    design: &Design,
    eps: Option<f64>,
    factor: f64,
    threshold: Option<f64>,
    general_sampler: bool,
    paper_edges: bool,
    cache_dir: &Path,
    json: bool,
) -> Result<()> {
    use fivebar::roadmap::build::BuildOptions;
    let opts = BuildOptions {
        epsilon: eps,
        factor,
        threshold,
        general_sampler,
        follow_c: !paper_edges,
        ..BuildOptions::default()
    };
    let wfs = match eps {
        Some(_) => None,
        None => Some(fivebar::roadmap::cache::load_or_estimate_wfs(
            design,
            &opts,
            cache_dir,
            &mut |line| eprintln!("build: {line}"),
        )?),
    };
    let report = cli::progress::with_progress("build", |control| {
        fivebar::roadmap::build::build_roadmap_from(
            design,
            &opts,
            wfs,
            &mut |line| eprintln!("build: {line}"),
            control,
        )
    })?
    .report;
    if json {
        return print_json(&report);
    }
    println!(
        "{}: ε = {:.6}, r = {:.6}, T = {:.6}; {} nodes (spacing > {:.4}), {} edges that follow C \
         (of {} in the radius graph; mean degree {:.1}), {} pruned",
        report.design,
        report.epsilon,
        report.radius,
        report.threshold,
        report.nodes,
        report.sample_spacing,
        report.edges,
        report.radius_graph_edges,
        report.mean_degree,
        report.edges_pruned
    );
    if let Some(s) = &report.shortcut_edges_removed {
        println!(
            "chords removed: {} outside the tube (δ = {:.4}), {} failed projections; {} cross I \
             ({} with ends on opposite branches); kept edges joining branches: {}",
            s.removed_outside_tube,
            s.tube,
            s.removed_projection_failed,
            s.crossing_i_opposite_ends + s.crossing_i_along_projection,
            s.crossing_i_opposite_ends,
            report.kept_edges_joining_branches
        );
    }
    println!(
        "input modes {}, output modes {}, input/output modes {} (components of ≥ {} nodes)",
        report.input_modes, report.output_modes, report.io_modes, report.min_mode_size
    );
    println!(
        "component sizes: input {:?}",
        &report.component_sizes.input[..report.component_sizes.input.len().min(12)]
    );
    println!(
        "                 output {:?}",
        &report.component_sizes.output[..report.component_sizes.output.len().min(12)]
    );
    println!(
        "                 io {:?}",
        &report.component_sizes.io[..report.component_sizes.io.len().min(12)]
    );
    let t = &report.topology;
    for (kind, m) in [("input", &t.input), ("output", &t.output), ("io", &t.io)] {
        println!(
            "exact topology ({}² grid), {kind}: {} exact, {} on the roadmap — {}",
            t.grid,
            m.exact,
            m.roadmap,
            if m.matches {
                "every mode matched one to one".to_owned()
            } else {
                format!(
                    "missing {:?} (label, area fraction, fraction farther than T from I), extra {:?} \
                     (nodes, label)",
                    m.missing, m.extra
                )
            }
        );
    }
    if let Some(k) = &t.outside_kerf {
        println!(
            "exact topology outside the kerf D < T = {:.4}: input {} (areas {:.3?}), io {} (areas \
             {:.3?}); the roadmap's counts {}",
            k.threshold,
            k.input,
            k.input_area_fractions,
            k.io,
            k.io_area_fractions,
            if k.matches_roadmap {
                "equal these"
            } else {
                "differ"
            }
        );
    }
    println!("times: {:?}", report.times);
    Ok(())
}

fn export_distance_system(design: &Design, point: &str) -> Result<()> {
    use fivebar::nag::critical::{DistanceKind, distance_polys};
    let p = Config::parse(point).context("--point")?;
    let c = design.frame().z_to_canonical(&p.z);
    let eqs: Vec<_> = fivebar::roadmap::clearance::input_singularity_equations(design)
        .iter()
        .map(|f| f.scale(1.0 / f.max_abs_coeff()))
        .collect();
    let polys = distance_polys(&eqs, DistanceKind::Endpoint, &c);
    let names: Vec<String> = (0..6)
        .map(|i| format!("w{i}"))
        .chain((1..=5).map(|j| format!("lam{j}")))
        .collect();
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    println!(
        "% critical points of the distance from z (canonical frame) to I for {}",
        design.name()
    );
    println!("% z = {:?}", c);
    println!("CONFIG\nTRACKTYPE: 0;\nEND;\nINPUT");
    println!("variable_group {};", refs.join(","));
    let fnames: Vec<String> = (0..polys.len()).map(|i| format!("f{i}")).collect();
    println!("function {};", fnames.join(","));
    for (n, p) in fnames.iter().zip(&polys) {
        println!("{n} = {};", p.display_with(&refs));
    }
    println!("END;");
    Ok(())
}

fn bench(what: &str, quick: bool, compare: bool, json: bool) -> Result<()> {
    #[cfg(feature = "gui")]
    if what == "render" {
        return cli::render::bench_render(json);
    }
    anyhow::ensure!(
        what == "nag",
        "unknown benchmark `{what}` (available: nag, render)"
    );
    let rows = if compare {
        cli::bench::run_compare()?
    } else {
        cli::bench::run(quick)?
    };
    if json {
        return print_json(&rows);
    }
    println!(
        "{:<22} {:>7} {:>14} {:>14} {:>8} {:>10} {:>7} {:>10}",
        "system",
        "paths",
        "paths/s 1thr",
        "paths/s all",
        "threads",
        "mean steps",
        "failed",
        "min finite"
    );
    for r in &rows {
        println!(
            "{:<22} {:>7} {:>14.0} {:>14.0} {:>8} {:>10.1} {:>7} {:>10}",
            r.name,
            r.paths,
            r.paths_per_s_1thread,
            r.paths_per_s_all,
            r.threads,
            r.mean_steps,
            r.failed,
            r.min_finite
        );
    }
    Ok(())
}

fn run(cli: Cli) -> Result<()> {
    let Some(command) = cli.command else {
        #[cfg(feature = "gui")]
        return fivebar::app::run("case1").map_err(anyhow::Error::msg);
        #[cfg(not(feature = "gui"))]
        anyhow::bail!(
            "this build has no GUI (built without the `gui` feature); see `fivebar --help`"
        );
    };
    match command {
        #[cfg(feature = "gui")]
        Command::App { design } => fivebar::app::run(&design).map_err(anyhow::Error::msg),
        Command::Info {
            design,
            polys,
            json,
        } => info(&load_design(&design)?, polys, json),
        Command::Fk {
            design,
            phi,
            psi,
            json,
        } => fk(&load_design(&design)?, phi, psi, json),
        Command::Ik { design, x, y, json } => ik(&load_design(&design)?, x, y, json),
        Command::SolveDistance {
            design,
            point,
            to,
            seed,
            json,
        } => solve_distance(&load_design(&design)?, &point, to.as_deref(), seed, json),
        Command::Bench {
            what,
            quick,
            compare,
            json,
        } => bench(&what, quick, compare, json),
        Command::Sample {
            design,
            eps,
            factor,
            out,
            check,
            method,
            json,
        } => sample(
            &load_design(&design)?,
            eps,
            factor,
            out.as_deref(),
            check,
            &method,
            json,
        ),
        Command::Build {
            design,
            eps,
            factor,
            threshold,
            general_sampler,
            paper_edges,
            cache,
            json,
        } => build(
            &load_design(&design)?,
            eps,
            factor,
            threshold,
            general_sampler,
            paper_edges,
            &cache,
            json,
        ),
        Command::Plan(args) => cli::plan::run(&args),
        Command::Converge(args) => cli::converge::run(&args),
        Command::Curves(args) => cli::curves::run(&args),
        #[cfg(feature = "gui")]
        Command::Render {
            design,
            out,
            config,
            scene,
        } => cli::render::render(
            &load_design(&design)?,
            &scene.args(),
            config.as_deref(),
            &out,
        ),
        #[cfg(feature = "gui")]
        Command::Animate {
            design,
            start,
            goal,
            no_avoid,
            frames,
            out,
            frames_dir,
            scene,
        } => cli::render::animate_cmd(
            &load_design(&design)?,
            &scene.args(),
            &start,
            &goal,
            no_avoid,
            frames,
            out.as_deref(),
            frames_dir.as_deref(),
        ),
        Command::Demo {
            case,
            out,
            eps,
            threshold,
            cache,
            no_images,
            frames,
        } => cli::demo::demo(&cli::demo::DemoArgs {
            case: &case,
            out: &out,
            eps,
            threshold,
            cache: &cache,
            images: !no_images,
            frames,
        }),
        Command::Topology { design, n, json } => {
            let d = load_design(&design)?;
            anyhow::ensure!((8..=4000).contains(&n), "--n must be in 8..=4000, got {n}");
            let t = fivebar::roadmap::topology::grid_topology(
                &d,
                n,
                fivebar::roadmap::build::BuildOptions::default().min_mode_fraction,
            );
            if json {
                return print_json(&t);
            }
            println!(
                "{} on a {n}×{n} grid: input modes {}, output modes {} (workspace IK grid: {}), \
                 input/output modes {} (components ≥ 1 % of C's area)",
                d.name(),
                t.input.count,
                t.output.count,
                t.output_from_workspace.count,
                t.io.count
            );
            let area = |a: &[f64]| -> Vec<String> {
                a.iter().take(12).map(|v| format!("{v:.4}")).collect()
            };
            println!(
                "areas (fractions of C): input {:?}\n                        output {:?}\n                        io {:?}",
                area(&t.input.area_fractions),
                area(&t.output.area_fractions),
                area(&t.io.area_fractions)
            );
            println!(
                "sizes (cells): input {:?}",
                &t.input.sizes[..t.input.sizes.len().min(12)]
            );
            println!(
                "       output {:?}",
                &t.output.sizes[..t.output.sizes.len().min(12)]
            );
            println!("       io {:?}", &t.io.sizes[..t.io.sizes.len().min(12)]);
            Ok(())
        }
        Command::ExportDistanceSystem { design, point } => {
            export_distance_system(&load_design(&design)?, &point)
        }
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
