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
    /// Print one JSON document on stdout instead of text (every command; schemas in
    /// docs/cli-json.md). Progress and stage lines still go to stderr.
    #[arg(long, global = true)]
    json: bool,
    /// Threads for the parallel work (rayon's global pool, which every library entry point
    /// uses by default); default: every core.
    #[arg(long, global = true, value_parser = clap::value_parser!(u16).range(1..))]
    threads: Option<u16>,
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
    /// Plan, smooth to C² and time the motion under the motors' limits (TOPP-RA): the switch
    /// time, peak torques and the trajectory at the control rate.
    Time(cli::time::TimeArgs),
    /// Path length against ε at a fixed T: case-study and random pairs, avoiding or not,
    /// graph path and shortened path (a Markdown table).
    Converge(cli::converge::ConvergeArgs),
    /// The input and output singularity curves as polylines of exact configurations (JSON).
    Curves(cli::curves::CurvesArgs),
    /// Render a view (or all four) offscreen to a PNG.
    #[cfg(feature = "gui")]
    Render(cli::render::RenderArgs),
    /// Plan a path and animate the mechanism along it (GIF and/or PNG frames).
    #[cfg(feature = "gui")]
    Animate(cli::animate::AnimateArgs),
    /// A case study end to end: search its configurations, build, plan both ways, write
    /// DIR/report.json and pictures (overviews, manifold views, path.gif).
    Demo(cli::demo::DemoCmdArgs),
    /// Open the desktop app on a built-in design (the default with no command).
    #[cfg(feature = "gui")]
    App {
        /// Design file (TOML) or built-in name (case1, case2).
        #[arg(default_value = "case1")]
        design: String,
    },
    /// The method step by step: one picture per stage (sample, radius graph, clearance,
    /// pruned graph, input/output/io modes, path) and a GIF of them, for slides.
    #[cfg(feature = "gui")]
    Tour(cli::tour::TourArgs),
    /// Exact mode counts from fine grids of the (φ, ψ) torus and of the workspace, to compare
    /// with a roadmap's counts.
    Topology(cli::topology::TopologyArgs),
    /// Print the distance-to-I system at one point (end-point critical points, Lagrange form)
    /// as a Bertini input file, for comparisons with other solvers.
    ExportDistanceSystem(cli::export_distance_system::ExportDistanceSystemArgs),
    /// The size of the generic fibre of the bottleneck system (W's monodromy) by a complete
    /// multihomogeneous homotopy: tens of minutes.
    BottleneckCount(cli::bottleneck_count::BottleneckCountArgs),
    /// Benchmarks.
    Bench(cli::bench::BenchArgs),
    /// Design studies: many designs from one study file, their measures compared, run here
    /// on every core or on a Slurm cluster as a job array (docs/studies.md).
    Study(cli::study::StudyArgs),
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

fn run(cli: Cli) -> Result<()> {
    let Some(command) = cli.command else {
        #[cfg(feature = "gui")]
        return fivebar::app::run("case1").map_err(anyhow::Error::msg);
        #[cfg(not(feature = "gui"))]
        anyhow::bail!(
            "this build has no GUI (built without the `gui` feature); see `fivebar --help`"
        );
    };
    let json = cli.json;
    if let Some(n) = cli.threads {
        rayon::ThreadPoolBuilder::new()
            .num_threads(usize::from(n))
            .build_global()
            .map_err(|e| anyhow::anyhow!("--threads {n}: {e}"))?;
    }
    match command {
        #[cfg(feature = "gui")]
        Command::App { design } => fivebar::app::run(&design).map_err(anyhow::Error::msg),
        Command::Info(args) => cli::info::run(&args, json),
        Command::Fk(args) => cli::fk::run(&args, json),
        Command::Ik(args) => cli::ik::run(&args, json),
        Command::SolveDistance(args) => cli::solve_distance::run(&args, json),
        Command::Bench(args) => cli::bench::run_cmd(&args, json),
        Command::Sample(args) => cli::sample::run(&args, json),
        Command::Build(args) => cli::build::run(&args, json),
        Command::Plan(args) => cli::plan::run(&args, json),
        Command::Time(args) => cli::time::run(&args, json),
        Command::Converge(args) => cli::converge::run(&args, json),
        Command::Curves(args) => cli::curves::run(&args, json),
        #[cfg(feature = "gui")]
        Command::Render(args) => cli::render::run(&args, json),
        #[cfg(feature = "gui")]
        Command::Animate(args) => cli::animate::run(&args, json),
        Command::Demo(args) => cli::demo::run(&args, json),
        #[cfg(feature = "gui")]
        Command::Tour(args) => cli::tour::run(&args, json),
        Command::Topology(args) => cli::topology::run(&args, json),
        Command::BottleneckCount(args) => cli::bottleneck_count::run(&args, json),
        Command::ExportDistanceSystem(args) => cli::export_distance_system::run(&args, json),
        Command::Study(args) => cli::study::run(&args, json),
    }
}

#[cfg(not(unix))]
fn private_runtime_dir() {}

/// libwayland and Mesa print `error: XDG_RUNTIME_DIR is invalid or not set` when the GPU is
/// opened on a machine without a session (a server, CI, a container): harmless, but it reads
/// as a failure. Without a usable one, point it at a private 0700 folder of our own before
/// any thread or GPU exists.
#[cfg(unix)]
fn private_runtime_dir() {
    use std::os::unix::fs::PermissionsExt;
    let usable = std::env::var_os("XDG_RUNTIME_DIR")
        .map(std::path::PathBuf::from)
        .and_then(|p| std::fs::metadata(p).ok())
        .is_some_and(|m| m.is_dir() && m.permissions().mode() & 0o077 == 0);
    if usable {
        return;
    }
    let dir = std::env::temp_dir().join(format!("fivebar-runtime-{}", user_id()));
    let made = std::fs::create_dir_all(&dir)
        .and_then(|()| std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o700)));
    if made.is_ok() {
        // SAFETY: called at the start of main, before any other thread exists.
        unsafe { std::env::set_var("XDG_RUNTIME_DIR", &dir) };
    }
}

/// The real user id, from /proc (no libc dependency): one runtime folder per user.
#[cfg(unix)]
fn user_id() -> String {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("Uid:"))
                .and_then(|l| l.split_whitespace().nth(1).map(str::to_owned))
        })
        .unwrap_or_else(|| "user".into())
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
    private_runtime_dir();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
