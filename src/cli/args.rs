//! Argument groups shared by several commands (flattened into their `Args`), and the typed
//! choices of every closed option (`clap::ValueEnum`, so `--help` lists them and a wrong
//! value is refused with the list). The library stays free of clap: each choice maps onto
//! the library's own type.

use clap::{Args, ValueEnum};

use fivebar::roadmap::build::BuildOptions;

/// Which roadmap: ε, T and where it is cached.
#[derive(Args, Clone, Debug)]
pub struct RoadmapArgs {
    /// ε (default: factor · W / 2).
    #[arg(long, allow_hyphen_values = true)]
    pub eps: Option<f64>,
    /// Pruning threshold T (default: r(ε)).
    #[arg(long, allow_hyphen_values = true)]
    pub threshold: Option<f64>,
    /// Cache directory for built roadmaps.
    #[arg(long, default_value = ".fivebar-cache")]
    pub cache: std::path::PathBuf,
}

impl RoadmapArgs {
    /// The library's build options for these arguments (the rest at their defaults).
    pub fn build_options(&self) -> BuildOptions {
        BuildOptions {
            epsilon: self.eps,
            threshold: self.threshold,
            ..BuildOptions::default()
        }
    }
}

/// Start and goal of a plan, as the user types them.
#[derive(Args, Clone, Debug)]
pub struct EndpointArgs {
    /// Start configuration: six comma-separated numbers, base frame.
    #[arg(long, allow_hyphen_values = true)]
    pub start: String,
    /// Goal configuration: six comma-separated numbers, base frame.
    #[arg(long, allow_hyphen_values = true)]
    pub goal: String,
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
