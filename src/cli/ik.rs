//! `fivebar ik DESIGN --x X --y Y`: every working mode reaching the point.

use anyhow::{Context, Result};
use clap::Args;
use serde::Serialize;

use fivebar::model::{ConfigReport, Design, FiveBarSystem};

use crate::{config_text, load_design, print_json};

/// Arguments of `fivebar ik`.
#[derive(Args, Clone)]
pub struct IkArgs {
    /// Design file (TOML) or built-in name (case1, case2).
    pub design: String,
    /// End effector x, base frame.
    #[arg(long, allow_hyphen_values = true)]
    pub x: f64,
    /// End effector y, base frame.
    #[arg(long, allow_hyphen_values = true)]
    pub y: f64,
}

/// Runs the command.
pub fn run(args: &IkArgs, json: bool) -> Result<()> {
    let IkArgs { design, x, y } = args.clone();
    ik(&load_design(&design)?, x, y, json)
}

#[derive(Serialize)]
struct IkEntry {
    left: i8,
    right: i8,
    configuration: ConfigReport,
}

#[derive(Serialize)]
struct IkReport<'a> {
    design: &'a str,
    x: f64,
    y: f64,
    solutions: Vec<IkEntry>,
}

fn ik(design: &Design, x: f64, y: f64, json: bool) -> Result<()> {
    let sys = FiveBarSystem::new(design);
    let sols = design
        .inverse_kinematics(x, y)
        .with_context(|| format!("inverse kinematics of {} at ({x}, {y})", design.name()))?;
    let report = IkReport {
        design: design.name(),
        x,
        y,
        solutions: sols
            .iter()
            .map(|s| IkEntry {
                left: s.left,
                right: s.right,
                configuration: ConfigReport::new(design, &sys, &s.config),
            })
            .collect(),
    };
    if json {
        return print_json(&report);
    }
    println!(
        "inverse kinematics of {} at ({x}, {y}): {} working mode(s)",
        design.name(),
        report.solutions.len()
    );
    for e in &report.solutions {
        println!("working mode (ACP {:+}, BDF {:+})", e.left, e.right);
        println!("{}", config_text(&e.configuration));
    }
    Ok(())
}
