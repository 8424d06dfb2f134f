//! `fivebar export-distance-system DESIGN --point Z`: the distance system as a Bertini input file.

use anyhow::{Context, Result};
use clap::Args;

use fivebar::model::{Config, Design};

use crate::load_design;

/// Arguments of `fivebar export-distance-system`.
#[derive(Args, Clone)]
pub struct ExportDistanceSystemArgs {
    /// Design file (TOML) or built-in name (case1, case2).
    pub design: String,
    /// The point z: six comma-separated numbers, base frame.
    #[arg(long, allow_hyphen_values = true)]
    pub point: String,
}

/// Runs the command.
pub fn run(args: &ExportDistanceSystemArgs, json: bool) -> Result<()> {
    let ExportDistanceSystemArgs { design, point } = args.clone();
    let out = export_distance_system(&load_design(&design)?, &point)?;
    if json {
        crate::print_json(&out)
    } else {
        print!("{}", out.bertini_input);
        Ok(())
    }
}

/// `export-distance-system --json`: the system and the Bertini file made from it.
#[derive(serde::Serialize)]
struct DistanceSystemOut {
    /// The design.
    design: String,
    /// The point z in the canonical frame.
    z_canonical: [f64; 6],
    /// Variable names (w0…w5, then the Lagrange multipliers).
    variables: Vec<String>,
    /// The polynomials, one string each, in those variables.
    functions: Vec<String>,
    /// The Bertini input file (what the command prints without --json).
    bertini_input: String,
}

fn export_distance_system(design: &Design, point: &str) -> Result<DistanceSystemOut> {
    use fivebar::nag::critical::{DistanceKind, distance_polys};
    use std::fmt::Write;
    let p = Config::parse(point).context("--point")?;
    let c = design.frame().z_to_canonical(&p.z);
    let eqs: Vec<_> = fivebar::roadmap::clearance::input_singularity_equations(design)
        .iter()
        .map(fivebar::poly::Poly::normalized)
        .collect();
    let polys = distance_polys(&eqs, DistanceKind::Endpoint, &c);
    let names: Vec<String> = (0..6)
        .map(|i| format!("w{i}"))
        .chain((1..=5).map(|j| format!("lam{j}")))
        .collect();
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let functions: Vec<String> = polys.iter().map(|p| p.display_with(&refs)).collect();
    let mut text = String::new();
    writeln!(
        text,
        "% critical points of the distance from z (canonical frame) to I for {}",
        design.name()
    )?;
    writeln!(text, "% z = {:?}", c)?;
    writeln!(text, "CONFIG\nTRACKTYPE: 0;\nEND;\nINPUT")?;
    writeln!(text, "variable_group {};", refs.join(","))?;
    let fnames: Vec<String> = (0..polys.len()).map(|i| format!("f{i}")).collect();
    writeln!(text, "function {};", fnames.join(","))?;
    for (n, f) in fnames.iter().zip(&functions) {
        writeln!(text, "{n} = {f};")?;
    }
    writeln!(text, "END;")?;
    Ok(DistanceSystemOut {
        design: design.name().to_string(),
        z_canonical: c,
        variables: names,
        functions,
        bertini_input: text,
    })
}
