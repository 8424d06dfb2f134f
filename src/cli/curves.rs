//! `fivebar curves DESIGN [--spacing S] [--json]`: the input and output singularity curves
//! as polylines of exact configurations (closed-form tracing, consecutive points at most S
//! apart in ℝ⁶), for external tools (the OMPL comparison samples I from it) and plots. With
//! `--json` every point; without, a summary (curves and points per family).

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
pub fn run(a: &CurvesArgs, json: bool) -> Result<()> {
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
    let out = CurvesOut {
        design: design.name().to_string(),
        spacing: a.spacing,
        input: lines(&curves.input),
        output_acp: lines(&curves.output_acp),
        output_bdf: lines(&curves.output_bdf),
    };
    if json {
        return crate::print_json(&out);
    }
    println!(
        "singular curves of `{}`, points at most {} apart in R^6:",
        out.design, out.spacing
    );
    for (name, family) in [
        ("input (g = 0)", &out.input),
        ("output A, C, P collinear", &out.output_acp),
        ("output B, D, F collinear", &out.output_bdf),
    ] {
        let points: usize = family.iter().map(Vec::len).sum();
        println!("  {name}: {} curves, {points} points", family.len());
    }
    println!("(--json prints every point)");
    Ok(())
}
