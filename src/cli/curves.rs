//! `fivebar curves DESIGN [--spacing S] --json`: the input and output singularity curves as
//! polylines of exact configurations (closed-form tracing, consecutive points at most S
//! apart in ℝ⁶), for external tools (the OMPL comparison samples I from it) and plots.

use anyhow::{Result, ensure};
use clap::Args;
use serde::Serialize;

/// Arguments of `fivebar curves`.
#[derive(Args)]
pub struct CurvesArgs {
    /// Design file (TOML) or built-in name (case1, case2).
    pub design: String,
    /// Largest distance between consecutive points, ℝ⁶.
    #[arg(long, default_value_t = 0.005)]
    pub spacing: f64,
    /// Print JSON (the only output; the flag is accepted for symmetry with other commands).
    #[arg(long)]
    pub json: bool,
}

#[derive(Serialize)]
struct CurvesOut {
    design: String,
    spacing: f64,
    /// Input singularities (g = 0): each a list of 6-vectors, base frame.
    input: Vec<Vec<[f64; 6]>>,
    /// Output singularities, A, C, P collinear.
    output_acp: Vec<Vec<[f64; 6]>>,
    /// Output singularities, B, D, F collinear.
    output_bdf: Vec<Vec<[f64; 6]>>,
}

/// Runs `fivebar curves`.
pub fn run(a: &CurvesArgs) -> Result<()> {
    ensure!(
        a.spacing.is_finite() && a.spacing > 1e-5 && a.spacing <= 1.0,
        "--spacing must be in (1e-5, 1], got {}",
        a.spacing
    );
    let design = crate::load_design(&a.design)?;
    let curves = design.singular_curves_with_gap(720, a.spacing);
    let lines = |ls: &[fivebar::model::curves::Polyline]| -> Vec<Vec<[f64; 6]>> {
        ls.iter().map(|l| l.iter().map(|c| c.z).collect()).collect()
    };
    crate::print_json(&CurvesOut {
        design: design.name().to_string(),
        spacing: a.spacing,
        input: lines(&curves.input),
        output_acp: lines(&curves.output_acp),
        output_bdf: lines(&curves.output_bdf),
    })
}
