//! `fivebar info DESIGN`: dimensions, frames, reach and the polynomial system F, g.

use anyhow::Result;
use clap::Args;
use serde::Serialize;

use fivebar::model::{Design, DesignParams, FiveBarSystem, system::VAR_NAMES};

use crate::{load_design, print_json};

/// Arguments of `fivebar info`.
#[derive(Args, Clone)]
pub struct InfoArgs {
    /// Design file (TOML) or built-in name (case1, case2).
    pub design: String,
    /// Also print every polynomial in full.
    #[arg(long)]
    pub polys: bool,
}

/// Runs the command.
pub fn run(args: &InfoArgs, json: bool) -> Result<()> {
    let InfoArgs { design, polys } = args.clone();
    info(&load_design(&design)?, polys, json)
}

#[derive(Serialize)]
struct PolyInfo {
    name: &'static str,
    degree: u32,
    terms: usize,
    text: String,
}

#[derive(Serialize)]
struct InfoReport<'a> {
    name: &'a str,
    params: &'a DesignParams,
    canonical_angle_rad: f64,
    ground_length: f64,
    coupler_radius: f64,
    cd_range: [f64; 2],
    dyad_range: [f64; 2],
    variables: [&'static str; 6],
    polynomials: Vec<PolyInfo>,
}

fn info(design: &Design, polys: bool, json: bool) -> Result<()> {
    let sys = FiveBarSystem::new(design);
    let names = ["F1", "F2", "F3", "F4"];
    let mut poly_infos: Vec<PolyInfo> = sys
        .f
        .iter()
        .zip(names)
        .map(|(p, name)| PolyInfo {
            name,
            degree: p.degree(),
            terms: p.n_terms(),
            text: p.display_with(&VAR_NAMES),
        })
        .collect();
    poly_infos.push(PolyInfo {
        name: "g",
        degree: sys.g.degree(),
        terms: sys.g.n_terms(),
        text: sys.g.display_with(&VAR_NAMES),
    });
    let d = design.params();
    let (cd_min, cd_max) = design.cd_range();
    let report = InfoReport {
        name: design.name(),
        params: d,
        canonical_angle_rad: design.frame().angle_rad,
        ground_length: design.ground_length(),
        coupler_radius: design.coupler_radius(),
        cd_range: [cd_min, cd_max],
        dyad_range: [(d.l2 - d.l4).abs(), d.l2 + d.l4],
        variables: VAR_NAMES,
        polynomials: poly_infos,
    };
    if json {
        return print_json(&report);
    }
    println!("design {}", report.name);
    println!(
        "  A = ({}, {})  B = ({}, {})  (base frame)",
        d.a_x, d.a_y, d.b_x, d.b_y
    );
    println!(
        "  l1 = {}  l2 = {}  l3 = {}  l4 = {}  p = {}  q = {}",
        d.l1, d.l2, d.l3, d.l4, d.p, d.q
    );
    println!(
        "  canonical frame: origin A, +x at {:.9} rad from base +x; |AB| = {:.9}",
        report.canonical_angle_rad, report.ground_length
    );
    println!("  |CP| = {:.9}", report.coupler_radius);
    println!(
        "  |CD| ranges over [{:.6}, {:.6}]; the dyad C-F-D closes for |CD| in [{:.6}, {:.6}]",
        cd_min, cd_max, report.dyad_range[0], report.dyad_range[1]
    );
    println!("  polynomial system in z = (x, y, c_phi, s_phi, c_psi, s_psi), canonical frame:");
    for p in &report.polynomials {
        println!("    {}: degree {}, {} terms", p.name, p.degree, p.terms);
        if polys {
            println!("      {}", p.text);
        }
    }
    Ok(())
}
