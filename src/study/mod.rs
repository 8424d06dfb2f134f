//! Design studies: many five-bars compared (`docs/studies.md`). A study file names a base
//! design, the dimensions that vary with their ranges, a sampling plan, the fixed settings
//! and the measures; each design's measures come from the layers below (model, manifold,
//! roadmap, cases) and go to one result file named by the design's hash.
//! - [`spec`]: the study file, validated, and the designs it describes;
//! - [`sampling`]: grid, seeded uniform, Latin hypercube and Sobol plans;
//! - [`measures`]: one design's measures ([`measures::DesignResult`]);
//! - [`runner`]: the local runner (all cores), one array task's range, status and collect;
//! - [`slurm`]: the job-array script for Slurm and its submission (the unit of work is one
//!   CLI call over an index; no scheduler of ours).

pub mod measures;
pub mod runner;
pub mod sampling;
pub mod slurm;
pub mod spec;

pub use measures::{DesignResult, DesignTimes};
pub use runner::{Collected, RunProgress, RunSummary, StudyStatus};
pub use spec::{Measure, Study, StudyDesign};

/// Version of the result files and of the measures behind them (part of every result key):
/// bump it when a measure would compute differently for the same design and settings, so
/// that a resumed study never mixes old and new results.
pub const RESULT_VERSION: u32 = 2;

/// Why a study cannot run or be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StudyError {
    /// The study file cannot be read.
    #[error("cannot read the study file {path}: {message}")]
    Read {
        /// The file.
        path: std::path::PathBuf,
        /// The system's words.
        message: String,
    },
    /// The study file is not valid TOML or has unknown or missing keys.
    #[error("the study file is not a valid study: {0}")]
    Parse(String),
    /// The study file is well formed but asks for something impossible.
    #[error("{0}")]
    Invalid(String),
    /// More designs than allowed without force.
    #[error("the study has {designs} designs, more than {limit}: pass --force to run it")]
    TooLarge {
        /// Designs in the study.
        designs: usize,
        /// The limit.
        limit: usize,
    },
    /// The output folder holds another study.
    #[error("{0} holds another study (its study.toml differs): use another folder")]
    OtherStudy(std::path::PathBuf),
    /// A folder without `study.toml`.
    #[error("{0} is not a study folder (no study.toml): run `fivebar study run` into it first")]
    NotAStudyFolder(std::path::PathBuf),
    /// A file of the output folder cannot be written or read.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: std::path::PathBuf,
        /// The system's words.
        message: String,
    },
    /// The scheduler refused or is not there.
    #[error("{0}")]
    Scheduler(String),
    /// A plot's axis or colour names no column of the study's table.
    #[error(
        "{axis} `{name}` is not a column: dimensions {}; measures {}",
        crate::model::PARAM_NAMES.join(", "),
        measures::COLUMNS.join(", ")
    )]
    UnknownColumn {
        /// `x`, `y` or `colour`.
        axis: &'static str,
        /// The name given.
        name: String,
    },
}

/// Whether `name` is a column of a study's table: a dimension or a measure.
pub fn is_column(name: &str) -> bool {
    crate::model::PARAM_NAMES.contains(&name) || measures::COLUMNS.contains(&name)
}
