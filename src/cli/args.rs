//! Argument groups shared by several commands (flattened into their `Args`), and the typed
//! choices of every closed option (`clap::ValueEnum`, so `--help` lists them and a wrong
//! value is refused with the list). The library stays free of clap: each choice maps onto
//! the library's own type.

use clap::{Args, ValueEnum};

use fivebar::model::{Config, Design, WorkingMode};
use fivebar::roadmap::build::BuildOptions;

/// Which roadmap: ε, T and where it is cached.
#[derive(Args, Clone, Debug)]
pub struct RoadmapArgs {
    /// ε (default: factor · W / 2).
    #[arg(long, allow_hyphen_values = true)]
    pub eps: Option<f64>,
    /// Pruning threshold T (default: 2ε, docs/roadmap.md "The default T").
    #[arg(long, allow_hyphen_values = true)]
    pub threshold: Option<f64>,
    /// Without --threshold, the paper's T = r(ε) instead of 2ε, for comparison.
    #[arg(long, conflicts_with = "threshold")]
    pub paper_threshold: bool,
    /// Cache directory for built roadmaps.
    #[arg(long, default_value = ".fivebar-cache")]
    pub cache: std::path::PathBuf,
}

/// The rule for T without `--threshold`: 2ε, or the paper's r(ε) with `--paper-threshold`.
pub fn threshold_rule(paper_threshold: bool) -> fivebar::roadmap::build::ThresholdRule {
    if paper_threshold {
        fivebar::roadmap::build::ThresholdRule::Radius
    } else {
        fivebar::roadmap::build::ThresholdRule::TwiceEpsilon
    }
}

impl RoadmapArgs {
    /// The library's build options for these arguments (the rest at their defaults).
    pub fn build_options(&self) -> BuildOptions {
        BuildOptions {
            epsilon: self.eps,
            threshold: self.threshold,
            threshold_rule: threshold_rule(self.paper_threshold),
            ..BuildOptions::default()
        }
    }
}

/// Start and goal, each in one of three forms: six numbers on C (`--start`), an
/// end-effector point and working mode (`--start-ik X,Y,MODE`, MODE the signs of ACP and BDF:
/// `++`, `+-`, `-+`, `--`), or inputs and assembly branch (`--start-fk PHI,PSI,BRANCH`,
/// BRANCH `+` or `-`); the same for the goal.
#[derive(Args, Clone, Debug)]
#[command(group(clap::ArgGroup::new("start_form").required(true).args(["start", "start_ik", "start_fk"])))]
#[command(group(clap::ArgGroup::new("goal_form").required(true).args(["goal", "goal_ik", "goal_fk"])))]
pub struct EndpointArgs {
    /// Start configuration: six comma-separated numbers, base frame.
    #[arg(long, allow_hyphen_values = true)]
    pub start: Option<String>,
    /// Start by inverse kinematics: X,Y,MODE (MODE: ++, +-, -+ or --).
    #[arg(long, allow_hyphen_values = true, value_name = "X,Y,MODE")]
    pub start_ik: Option<String>,
    /// Start by forward kinematics: PHI,PSI,BRANCH (radians; BRANCH + or -).
    #[arg(long, allow_hyphen_values = true, value_name = "PHI,PSI,BRANCH")]
    pub start_fk: Option<String>,
    /// Goal configuration: six comma-separated numbers, base frame.
    #[arg(long, allow_hyphen_values = true)]
    pub goal: Option<String>,
    /// Goal by inverse kinematics: X,Y,MODE.
    #[arg(long, allow_hyphen_values = true, value_name = "X,Y,MODE")]
    pub goal_ik: Option<String>,
    /// Goal by forward kinematics: PHI,PSI,BRANCH.
    #[arg(long, allow_hyphen_values = true, value_name = "PHI,PSI,BRANCH")]
    pub goal_fk: Option<String>,
}

impl EndpointArgs {
    /// The start and goal configurations (IK and FK forms solved on `design`); errors name
    /// the option and say why (not a number, unreachable, no such mode or branch there).
    pub fn configs(&self, design: &Design) -> anyhow::Result<(Config, Config)> {
        let start = endpoint(
            design,
            "start",
            [&self.start, &self.start_ik, &self.start_fk],
        )?;
        let goal = endpoint(design, "goal", [&self.goal, &self.goal_ik, &self.goal_fk])?;
        Ok((start, goal))
    }
}

/// One endpoint from whichever of its three forms was given.
fn endpoint(design: &Design, which: &str, forms: [&Option<String>; 3]) -> anyhow::Result<Config> {
    use anyhow::Context;
    match forms {
        [Some(z), _, _] => Config::parse(z).with_context(|| format!("--{which}")),
        [_, Some(ik), _] => {
            let (x, y, mode) = three(ik).with_context(|| format!("--{which}-ik {ik}"))?;
            let mode: WorkingMode = mode
                .parse()
                .map_err(anyhow::Error::msg)
                .with_context(|| format!("--{which}-ik {ik}"))?;
            design
                .ik_in_mode(x, y, mode)
                .with_context(|| format!("--{which}-ik {ik}"))
        }
        [_, _, Some(fk)] => {
            let (phi, psi, branch) = three(fk).with_context(|| format!("--{which}-fk {fk}"))?;
            let branch = match branch.trim() {
                "+" | "+1" | "1" => 1,
                "-" | "-1" => -1,
                other => anyhow::bail!(
                    "--{which}-fk {fk}: the branch is + or - (the sign of g), got `{other}`"
                ),
            };
            design
                .fk_on_branch(phi, psi, branch)
                .with_context(|| format!("--{which}-fk {fk}"))
        }
        _ => anyhow::bail!("give one of --{which}, --{which}-ik or --{which}-fk"),
    }
}

/// "A,B,C" as two finite numbers and a word.
fn three(text: &str) -> anyhow::Result<(f64, f64, &str)> {
    let parts: Vec<&str> = text.split(',').collect();
    anyhow::ensure!(
        parts.len() == 3,
        "expected three comma-separated fields, got {}",
        parts.len()
    );
    let num = |s: &str| -> anyhow::Result<f64> {
        let v: f64 = s
            .trim()
            .parse()
            .map_err(|_| anyhow::anyhow!("`{}` is not a number", s.trim()))?;
        anyhow::ensure!(v.is_finite(), "`{}` is not finite", s.trim());
        Ok(v)
    };
    Ok((num(parts[0])?, num(parts[1])?, parts[2]))
}

/// `--view`: which picture.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(not(feature = "gui"), allow(dead_code))]
pub enum ViewChoice {
    /// The (x, y, φ) view of C.
    Manifold,
    /// The workspace (x, y).
    Workspace,
    /// The input torus (φ, ψ).
    Input,
    /// The linkage.
    Mechanism,
    /// All four with a legend.
    All,
}

#[cfg(feature = "gui")]
impl From<ViewChoice> for fivebar::render::View {
    fn from(v: ViewChoice) -> Self {
        use fivebar::render::View;
        match v {
            ViewChoice::Manifold => View::Manifold,
            ViewChoice::Workspace => View::Workspace,
            ViewChoice::Input => View::Input,
            ViewChoice::Mechanism => View::Mechanism,
            ViewChoice::All => View::All,
        }
    }
}

/// `--color`: how the points are coloured.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(not(feature = "gui"), allow(dead_code))]
pub enum ColorChoice {
    /// Signs of ACP and BDF (no roadmap).
    WorkingMode,
    /// Assembly branch, the sign of CDF (no roadmap).
    Branch,
    /// Input modes of the roadmap.
    Input,
    /// Output modes of the roadmap.
    Output,
    /// Input/output modes of the roadmap.
    Io,
    /// Node clearance (distance to I).
    Clearance,
}

#[cfg(feature = "gui")]
impl From<ColorChoice> for fivebar::render::coloring::Coloring {
    fn from(c: ColorChoice) -> Self {
        use fivebar::render::coloring::Coloring;
        match c {
            ColorChoice::WorkingMode => Coloring::WorkingMode,
            ColorChoice::Branch => Coloring::Branch,
            ColorChoice::Input => Coloring::InputMode,
            ColorChoice::Output => Coloring::OutputMode,
            ColorChoice::Io => Coloring::IoMode,
            ColorChoice::Clearance => Coloring::Clearance,
        }
    }
}

/// A built-in case study.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum CaseChoice {
    /// Case 1: the 4:1 velocity-ellipse pair.
    Case1,
    /// Case 2: the ceiling/floor pair.
    Case2,
}

impl CaseChoice {
    /// The built-in design's name.
    pub fn name(self) -> &'static str {
        match self {
            CaseChoice::Case1 => "case1",
            CaseChoice::Case2 => "case2",
        }
    }
}
