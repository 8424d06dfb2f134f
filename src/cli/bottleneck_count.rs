//! `fivebar bottleneck-count [DESIGN | --random-design SEED]`: the size of the generic fibre
//! of the bottleneck system by a complete multihomogeneous homotopy (345 600 paths, tens of
//! minutes), the independent check of what the W search's monodromy finds.

use anyhow::{Context, Result};
use clap::Args;
use serde::Serialize;

use fivebar::manifold::bottleneck_count::{FibreCount, FibreCountOptions, count_generic_fibre};
use fivebar::model::{Design, DesignParams};
use fivebar::nag::Rng;

use crate::{load_design, print_json};

/// Arguments of `fivebar bottleneck-count`.
#[derive(Args, Clone)]
#[command(group(clap::ArgGroup::new("which").required(true).args(["design", "random_design"])))]
pub struct BottleneckCountArgs {
    /// Design file (TOML) or built-in name (case1, case2).
    pub design: Option<String>,
    /// A random design from this seed instead (dimensions uniform in the ranges of the tests:
    /// pivots in [−1, 1]², links in [0.2, 1.5], offsets in [−1, 1]; redrawn until valid).
    #[arg(long)]
    pub random_design: Option<u64>,
    /// Write the design counted as TOML here (to run `fivebar sample` on the same design).
    #[arg(long)]
    pub write_design: Option<std::path::PathBuf>,
    /// Seed of the parameters, the start system and γ.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Parameters in general position instead of symmetric ones (a = b, c = −e).
    #[arg(long)]
    pub general_parameters: bool,
    /// Track only the first N of the paths (a timing probe or a quick check of the command):
    /// the count is partial and reported as not certified.
    #[arg(long)]
    pub paths: Option<usize>,
}

#[derive(Serialize)]
struct Report<'a> {
    design: &'a str,
    dimensions: [f64; 10],
    options: FibreCountOptions,
    count: FibreCount,
}

/// A valid random design from `seed`.
fn random_design(seed: u64) -> Design {
    let mut rng = Rng::new(seed);
    loop {
        let mut u = |lo: f64, hi: f64| lo + (hi - lo) * rng.uniform();
        let values = [
            u(-1.0, 1.0),
            u(-1.0, 1.0),
            u(-1.0, 1.0),
            u(-1.0, 1.0),
            u(0.2, 1.5),
            u(0.2, 1.5),
            u(0.2, 1.5),
            u(0.2, 1.5),
            u(-1.0, 1.0),
            u(-1.0, 1.0),
        ];
        if let Ok(d) = Design::new(format!("random-{seed}"), DesignParams::from_array(values)) {
            return d;
        }
    }
}

/// Runs the command.
pub fn run(args: &BottleneckCountArgs, json: bool) -> Result<()> {
    let design = match (&args.design, args.random_design) {
        (Some(d), None) => load_design(d)?,
        (None, Some(seed)) => random_design(seed),
        _ => anyhow::bail!("give a design or --random-design SEED, not both"),
    };
    if let Some(path) = &args.write_design {
        std::fs::write(path, design.to_toml_string())
            .with_context(|| format!("writing {}", path.display()))?;
    }
    let options = FibreCountOptions {
        seed: args.seed,
        symmetric: !args.general_parameters,
        max_paths: args.paths,
        ..FibreCountOptions::default()
    };
    let clock = std::time::Instant::now();
    let mut last = 0.0;
    let count = count_generic_fibre(&design.system().f, &options, &mut |done, total| {
        let s = clock.elapsed().as_secs_f64();
        if s - last >= 30.0 || done == total {
            last = s;
            eprintln!("bottleneck-count: {done}/{total} paths, {s:.0} s");
        }
        true
    })?;
    if json {
        return print_json(&Report {
            design: design.name(),
            dimensions: design.params().to_array(),
            options,
            count,
        });
    }
    println!(
        "{}: {} distinct finite nonsingular solutions of the bottleneck system at random \
         parameters ({}), {} of {} paths (multihomogeneous Bézout number) tracked: {} at \
         infinity, {} singular, {} failed ({} before {} re-tracks with new γ), {} duplicate end points; {:.0} s",
        design.name(),
        count.nonsingular,
        if count.certified {
            "certified: no failed path, no duplicate"
        } else {
            "NOT certified"
        },
        count.tracked,
        count.bezout,
        count.at_infinity,
        count.singular,
        count.failed,
        count.failed_first,
        options.retracks,
        count.duplicate_endpoints,
        count.seconds
    );
    Ok(())
}
