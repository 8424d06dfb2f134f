//! `fivebar`: the command-line front end.
//!
//! Every command takes a DESIGN: a path to a design TOML file, or the name of a built-in design
//! (`case1`, `case2`). Angles are radians, positions are base-frame. `--json` prints one JSON
//! document whose schema is in `docs/cli-json.md`.

mod cli;

use std::process::ExitCode;

use anyhow::Result;
use clap::{Parser, Subcommand};
use serde::Serialize;

use fivebar::model::{ConfigReport, Design};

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
    Info(cli::info::InfoArgs),
    /// Forward kinematics: both assembly branches at input angles (φ, ψ).
    Fk(cli::fk::FkArgs),
    /// Inverse kinematics: every working mode reaching the end-effector point (x, y).
    Ik(cli::ik::IkArgs),
    /// Distance from a configuration (or a segment) to the input singularities I, by
    /// homotopy continuation (24 paths per end point, 36 for a segment's interior).
    SolveDistance(cli::solve_distance::SolveDistanceArgs),
    /// An ε-sample of the configuration space (closed-form charts, greedy subsampling).
    Sample(cli::sample::SampleArgs),
    /// Build the roadmap: W, ε-sample, radius graph, chords that follow C, clearances, pruning,
    /// modes checked against the exact topology.
    Build(cli::build::BuildArgs),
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
        /// Which case study.
        #[arg(value_parser = ["case1", "case2"])]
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
        /// Design file (TOML) or built-in name (case1, case2).
        #[arg(default_value = "case1")]
        design: String,
    },
    /// Exact mode counts from fine grids of the (φ, ψ) torus and of the workspace, to compare
    /// with a roadmap's counts.
    Topology(cli::topology::TopologyArgs),
    /// Print the distance-to-I system at one point (end-point critical points, Lagrange form)
    /// as a Bertini input file, for comparisons with other solvers.
    ExportDistanceSystem(cli::export_distance_system::ExportDistanceSystemArgs),
    /// Benchmarks.
    Bench {
        /// What to benchmark.
        #[arg(value_parser = ["nag", "render"])]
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
    /// Which view.
    #[arg(long, default_value = "all", value_parser = ["manifold", "workspace", "input", "mechanism", "all"])]
    view: String,
    /// Frame width, pixels.
    #[arg(long, default_value_t = 1600)]
    width: u32,
    /// Frame height, pixels.
    #[arg(long, default_value_t = 1000)]
    height: u32,
    /// Point colouring: working-mode and branch need no roadmap; input, output, io and
    /// clearance build or load it.
    #[arg(long, default_value = "working-mode", value_parser = ["working-mode", "branch", "input", "output", "io", "clearance"])]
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
    Design::from_file_or_builtin(arg).map_err(Into::into)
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
        Command::Info(args) => cli::info::run(&args),
        Command::Fk(args) => cli::fk::run(&args),
        Command::Ik(args) => cli::ik::run(&args),
        Command::SolveDistance(args) => cli::solve_distance::run(&args),
        Command::Bench {
            what,
            quick,
            compare,
            json,
        } => bench(&what, quick, compare, json),
        Command::Sample(args) => cli::sample::run(&args),
        Command::Build(args) => cli::build::run(&args),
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
        Command::Topology(args) => cli::topology::run(&args),
        Command::ExportDistanceSystem(args) => cli::export_distance_system::run(&args),
    }
}

fn main() -> ExitCode {
    // `fivebar … | head` closes stdout early: println! then panics with "failed printing to
    // stdout". End quietly with the shell's status for SIGPIPE instead of a backtrace.
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let text = info
            .payload()
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| info.payload().downcast_ref::<&str>().copied())
            .unwrap_or("");
        if text.contains("failed printing to stdout") {
            std::process::exit(141);
        }
        default_hook(info);
    }));
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
