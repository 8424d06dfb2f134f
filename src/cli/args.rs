//! Argument groups shared by several commands (flattened into their `Args`).

use clap::Args;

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
