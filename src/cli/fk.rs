//! `fivebar fk DESIGN --phi RAD --psi RAD`: both assembly branches at the inputs.

use anyhow::{Context, Result};
use clap::Args;
use serde::Serialize;

use fivebar::model::{ConfigReport, Design, FiveBarSystem};

use crate::{config_text, load_design, print_json};

/// Arguments of `fivebar fk`.
#[derive(Args, Clone)]
pub struct FkArgs {
    /// Design file (TOML) or built-in name (case1, case2).
    pub design: String,
    /// φ, angle of link AC from the base +x axis, radians.
    #[arg(long, allow_hyphen_values = true)]
    pub phi: f64,
    /// ψ, angle of link BD from the base +x axis, radians.
    #[arg(long, allow_hyphen_values = true)]
    pub psi: f64,
}

/// Runs the command.
pub fn run(args: &FkArgs, json: bool) -> Result<()> {
    let FkArgs { design, phi, psi } = args.clone();
    fk(&load_design(&design)?, phi, psi, json)
}

#[derive(Serialize)]
struct FkEntry {
    branch: i8,
    configuration: ConfigReport,
}

#[derive(Serialize)]
struct FkReport<'a> {
    design: &'a str,
    phi: f64,
    psi: f64,
    solutions: Vec<FkEntry>,
}

fn fk(design: &Design, phi: f64, psi: f64, json: bool) -> Result<()> {
    let sys = FiveBarSystem::new(design);
    let sols = design.forward_kinematics(phi, psi).with_context(|| {
        format!(
            "forward kinematics of {} at φ = {phi}, ψ = {psi}",
            design.name()
        )
    })?;
    let report = FkReport {
        design: design.name(),
        phi,
        psi,
        solutions: sols
            .iter()
            .map(|s| FkEntry {
                branch: s.branch,
                configuration: ConfigReport::new(design, &sys, &s.config),
            })
            .collect(),
    };
    if json {
        return print_json(&report);
    }
    println!(
        "forward kinematics of {} at φ = {phi}, ψ = {psi}",
        design.name()
    );
    for e in &report.solutions {
        println!("branch {:+}", e.branch);
        println!("{}", config_text(&e.configuration));
    }
    Ok(())
}
