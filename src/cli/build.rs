//! `fivebar build DESIGN`: the roadmap pipeline, cached, with its report.

use anyhow::Result;
use clap::Args;
use std::path::Path;

use fivebar::model::Design;

use crate::{load_design, print_json};

/// Arguments of `fivebar build`.
#[derive(Args, Clone)]
pub struct BuildArgs {
    /// Design file (TOML) or built-in name (case1, case2).
    pub design: String,
    /// ε (default: factor · W / 2 from the wfs estimate).
    #[arg(long, allow_hyphen_values = true)]
    pub eps: Option<f64>,
    /// Factor on ε = factor · W / 2 (1 is the paper's 2ε = W; the default 0.5 keeps r(ε) below
    /// the shortest bottleneck 2W, see docs/roadmap.md).
    #[arg(long, default_value_t = fivebar::roadmap::build::DEFAULT_EPSILON_FACTOR)]
    pub factor: f64,
    /// Pruning threshold T (default: 2ε, docs/roadmap.md "The default T").
    #[arg(long, allow_hyphen_values = true)]
    pub threshold: Option<f64>,
    /// Without --threshold, the paper's T = r(ε) instead of 2ε, for comparison.
    #[arg(long, conflicts_with = "threshold")]
    pub paper_threshold: bool,
    /// Sample with the general coordinate-slice sampler instead of the closed-form charts.
    #[arg(long)]
    pub general_sampler: bool,
    /// The paper's plain radius graph: keep the chords that leave C (off-C chords through
    /// ambient space between sheets of C), for comparison (docs/roadmap.md).
    #[arg(long)]
    pub paper_edges: bool,
    /// The paper's early stop of the bottleneck search for W (4 rounds without a shorter
    /// geometric bottleneck) instead of waiting for monodromy to saturate, for comparison
    /// (docs/manifold.md: on Case 2 it once stopped at W = 0.41956 instead of 0.23840).
    #[arg(long, conflicts_with = "saturated_wfs_stop")]
    pub paper_wfs_stop: bool,
    /// Wait for monodromy to saturate (eight rounds without a new generic solution) instead of
    /// stopping when the bottleneck fibre has its certified size, for comparison.
    #[arg(long)]
    pub saturated_wfs_stop: bool,
    /// Cache directory: the wfs estimate W (when ε is derived from it) and the roadmap, which
    /// `plan`, `render` and `demo` then load.
    #[arg(long, default_value = ".fivebar-cache")]
    pub cache: std::path::PathBuf,
}

/// Runs the command.
pub fn run(args: &BuildArgs, json: bool) -> Result<()> {
    let BuildArgs {
        design,
        eps,
        factor,
        threshold,
        paper_threshold,
        general_sampler,
        paper_edges,
        paper_wfs_stop,
        saturated_wfs_stop,
        cache,
    } = args.clone();
    let wfs_stop = fivebar::manifold::wfs::WfsStop::from_flags(paper_wfs_stop, saturated_wfs_stop);
    let opts = fivebar::roadmap::build::BuildOptions {
        epsilon: eps,
        factor,
        threshold,
        threshold_rule: super::args::threshold_rule(paper_threshold),
        general_sampler,
        follow_c: !paper_edges,
        wfs_stop,
        ..fivebar::roadmap::build::BuildOptions::default()
    };
    build(&load_design(&design)?, opts, &cache, json)
}

fn build(
    design: &Design,
    opts: fivebar::roadmap::build::BuildOptions,
    cache_dir: &Path,
    json: bool,
) -> Result<()> {
    let wfs = match opts.epsilon {
        Some(_) => None,
        None => Some(fivebar::manifold::wfs_cache::load_or_estimate_wfs(
            design,
            &opts.wfs_options(),
            cache_dir,
            &mut |line| eprintln!("build: {line}"),
        )?),
    };
    let (roadmap, report) = super::progress::with_progress("build", |control, say| {
        fivebar::roadmap::build::build_roadmap_from(
            design,
            &opts,
            wfs,
            &mut |line| say.line(&format!("build: {line}")),
            control,
        )
    })?;
    // Saved where `plan`, `render` and `demo` look for it.
    match fivebar::roadmap::cache::save_built(design, &opts, cache_dir, &roadmap) {
        Ok(path) => eprintln!("build: saved the roadmap to {}", path.display()),
        Err(e) => eprintln!("build: could not save the roadmap: {e}"),
    }
    if json {
        return print_json(&report);
    }
    println!(
        "{}: ε = {:.6}, r = {:.6}, T = {:.6}; {} nodes (spacing > {:.4}), {} edges that follow C \
         (of {} in the radius graph; mean degree {:.1}), {} pruned",
        report.design,
        report.epsilon,
        report.radius,
        report.threshold,
        report.nodes,
        report.sample_spacing,
        report.edges,
        report.radius_graph_edges,
        report.mean_degree,
        report.edges_pruned
    );
    if let Some(s) = &report.off_c_chords_removed {
        println!(
            "chords removed: {} outside the tube (δ = {:.4}), {} failed projections; {} cross I \
             ({} with ends on opposite branches); kept edges joining branches: {}",
            s.removed_outside_tube,
            s.tube,
            s.removed_projection_failed,
            s.crossing_i_opposite_ends + s.crossing_i_along_projection,
            s.crossing_i_opposite_ends,
            report.kept_edges_joining_branches
        );
    }
    println!(
        "input modes {}, output modes {}, input/output modes {} (components of ≥ {} nodes)",
        report.input_modes, report.output_modes, report.io_modes, report.min_mode_size
    );
    println!(
        "component sizes: input {:?}",
        &report.component_sizes.input[..report.component_sizes.input.len().min(12)]
    );
    println!(
        "                 output {:?}",
        &report.component_sizes.output[..report.component_sizes.output.len().min(12)]
    );
    println!(
        "                 io {:?}",
        &report.component_sizes.io[..report.component_sizes.io.len().min(12)]
    );
    let [ep, ln] = report.generic_critical_points;
    let [ep_want, ln_want] = report.generic_critical_points_expected;
    println!(
        "clearance homotopies: {ep} end-point and {ln} line paths{}",
        if [ep, ln] == [ep_want, ln_want] {
            " (the generic counts)".to_owned()
        } else {
            format!(
                " — WARNING: a generic design has {ep_want} and {ln_want}; every clearance \
                 homotopy had fewer paths (a degenerate design, or a generic solve that \
                 saturated short; docs/nag.md)"
            )
        }
    );
    let t = &report.topology;
    for (kind, m) in [("input", &t.input), ("output", &t.output), ("io", &t.io)] {
        println!(
            "exact topology ({}² grid), {kind}: {} exact, {} on the roadmap — {}",
            t.grid,
            m.exact,
            m.roadmap,
            if m.matches {
                "every mode matched one to one".to_owned()
            } else {
                format!(
                    "missing {:?} (label, area fraction, fraction farther than T from I), extra {:?} \
                     (nodes, label)",
                    m.missing, m.extra
                )
            }
        );
    }
    if let Some(k) = &t.outside_kerf {
        println!(
            "exact topology outside the kerf D < T = {:.4}: input {} (areas {:.3?}), io {} (areas \
             {:.3?}); the roadmap's counts {}",
            k.threshold,
            k.input,
            k.input_area_fractions,
            k.io,
            k.io_area_fractions,
            if k.matches_roadmap {
                "equal these"
            } else {
                "differ"
            }
        );
    }
    println!("times: {:?}", report.times);
    Ok(())
}
