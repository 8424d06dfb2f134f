//! `fivebar converge DESIGN`: path length against ε at one fixed T, for the case-study pair
//! (built-in designs) and random pairs, with and without avoidance, graph and shortened
//! ([`fivebar::roadmap::convergence`]); prints a Markdown table.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;

use fivebar::manifold::wfs_cache::load_or_estimate_wfs;
use fivebar::roadmap::build::BuildOptions;
use fivebar::roadmap::convergence::{NamedPair, convergence_study, random_pairs};

/// Arguments of `fivebar converge`.
#[derive(Args)]
pub struct ConvergeArgs {
    /// Design file (TOML) or built-in name (case1, case2).
    pub design: String,
    /// The ε to compare, comma-separated (default: W/2, W/3, W/4, W/6; W/2 is the paper's).
    #[arg(long, value_delimiter = ',')]
    pub eps: Option<Vec<f64>>,
    /// The fixed threshold T (default: the default build's T at the default ε, 2ε).
    #[arg(long)]
    pub threshold: Option<f64>,
    /// Random pairs besides the case study's.
    #[arg(long, default_value_t = 3)]
    pub pairs: usize,
    /// Seed of the random pairs and the solvers.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Cache directory for built roadmaps.
    #[arg(long, default_value = ".fivebar-cache")]
    pub cache: PathBuf,
}

/// Runs `fivebar converge`.
pub fn run(a: &ConvergeArgs, json: bool) -> Result<()> {
    let design = crate::load_design(&a.design)?;
    let defaults = BuildOptions::default();
    let w = load_or_estimate_wfs(&design, &defaults.wfs_options(), &a.cache, &mut |l| {
        eprintln!("converge: {l}")
    })?
    .w
    .context("no geometric bottleneck: give --eps and --threshold")?;
    let eps = a
        .eps
        .clone()
        .unwrap_or_else(|| vec![w / 2.0, w / 3.0, w / 4.0, w / 6.0]);
    let threshold = a
        .threshold
        .unwrap_or_else(|| defaults.threshold_for(defaults.factor * w / 2.0));
    let mut pairs: Vec<NamedPair> = Vec::new();
    match design.name() {
        "case1" => {
            let r = fivebar::cases::ellipse_pair::ellipse_candidates(&design, 4.0, 120)?;
            let c = &r.candidates[r.chosen];
            pairs.push(NamedPair {
                name: "case 1".into(),
                start: c.configs[0],
                goal: c.configs[1],
            });
        }
        "case2" => {
            let c = fivebar::cases::ceiling_floor::ceiling_over_floor(&design)?;
            pairs.push(NamedPair {
                name: "case 2".into(),
                start: c.start,
                goal: c.goal,
            });
        }
        _ => {}
    }
    pairs.extend(random_pairs(&design, a.pairs, threshold, 0.5, a.seed)?);
    let study = convergence_study(
        &design,
        &pairs,
        &eps,
        threshold,
        a.seed,
        &a.cache,
        &mut |l| eprintln!("converge: {l}"),
    )?;
    if json {
        return crate::print_json(&study);
    }
    println!(
        "{}: W = {w:.4}, T = {threshold:.4} fixed; graph path / shortened path length (output singularities crossed)",
        study.design
    );
    print!("| pair | avoid |");
    for (e, c) in study.epsilons.iter().zip(&study.rows[0].cells) {
        print!(" ε = {e:.4} ({} nodes) |", c.nodes);
    }
    println!(" change, two finest (graph / shortened) |");
    println!("|---|---|{}---|", "---|".repeat(study.epsilons.len()));
    for row in &study.rows {
        print!(
            "| {} | {} |",
            row.pair,
            if row.avoid { "yes" } else { "no" }
        );
        for c in &row.cells {
            match (c.path_length_graph, c.path_length) {
                (Some(g), Some(s)) => print!(
                    " {g:.4} / {s:.4} ({}) |",
                    c.output_crossings.unwrap_or_default()
                ),
                _ => print!(" — |"),
            }
        }
        let pct = |x: Option<f64>| x.map_or("—".to_string(), |v| format!("{:.4} %", 100.0 * v));
        println!(
            " {} / {} |",
            pct(row.graph_change_finest),
            pct(row.shortened_change_finest)
        );
    }
    for row in &study.rows {
        for c in &row.cells {
            if let Some(e) = &c.error {
                println!(
                    "{} {} at ε = {:.4}: {e}",
                    row.pair,
                    if row.avoid {
                        "avoiding"
                    } else {
                        "not avoiding"
                    },
                    c.epsilon
                );
            }
        }
    }
    Ok(())
}
