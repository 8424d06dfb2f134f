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
pub fn run(args: &ExportDistanceSystemArgs) -> Result<()> {
    let ExportDistanceSystemArgs { design, point } = args.clone();
    export_distance_system(&load_design(&design)?, &point)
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
