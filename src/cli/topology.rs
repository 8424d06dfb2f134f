//! `fivebar topology DESIGN [--n N]`: exact mode counts from fine grids of the (φ, ψ) torus
//! and of the workspace, to compare with a roadmap's counts.

use anyhow::Result;
use clap::Args;

use crate::{load_design, print_json};

/// Arguments of `fivebar topology`.
#[derive(Args, Clone)]
pub struct TopologyArgs {
    /// Design file (TOML) or built-in name (case1, case2).
    pub design: String,
    /// Grid cells per angle / axis.
    #[arg(long, default_value_t = 400)]
    pub n: usize,
}

/// Runs the command.
pub fn run(args: &TopologyArgs, json: bool) -> Result<()> {
    let TopologyArgs { design, n } = args.clone();
    let d = load_design(&design)?;
    anyhow::ensure!((8..=4000).contains(&n), "--n must be in 8..=4000, got {n}");
    let t = fivebar::roadmap::topology::grid_topology(
        &d,
        n,
        fivebar::roadmap::build::BuildOptions::default().min_mode_fraction,
    );
    if json {
        return print_json(&t);
    }
    println!(
        "{} on a {n}×{n} grid: input modes {}, output modes {} (workspace IK grid: {}), \
         input/output modes {} (components ≥ 1 % of C's area)",
        d.name(),
        t.input.count,
        t.output.count,
        t.output_from_workspace.count,
        t.io.count
    );
    let area =
        |a: &[f64]| -> Vec<String> { a.iter().take(12).map(|v| format!("{v:.4}")).collect() };
    println!(
        "areas (fractions of C): input {:?}\n                        output {:?}\n                        io {:?}",
        area(&t.input.area_fractions),
        area(&t.output.area_fractions),
        area(&t.io.area_fractions)
    );
    println!(
        "sizes (cells): input {:?}",
        &t.input.sizes[..t.input.sizes.len().min(12)]
    );
    println!(
        "       output {:?}",
        &t.output.sizes[..t.output.sizes.len().min(12)]
    );
    println!("       io {:?}", &t.io.sizes[..t.io.sizes.len().min(12)]);
    Ok(())
}
