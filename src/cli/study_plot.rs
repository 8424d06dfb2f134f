//! `fivebar study plot DIR --x DIM --y DIM --color MEASURE --out FILE.png`.

use std::path::PathBuf;

use anyhow::{Result, bail};
use clap::Args;
use serde::Serialize;

use fivebar::render::export::save_png;
use fivebar::render::views::{study_plot_canvas, study_plot_of};
use fivebar::render::{AdapterChoice, Gpu, Renderer};
use fivebar::study::runner::{collect, load_folder};

use crate::print_json;

/// Arguments of `fivebar study plot`.
#[derive(Args)]
pub struct PlotArgs {
    /// The study's output folder.
    pub dir: PathBuf,
    /// Dimension on the x axis (default: the study's first varying dimension).
    #[arg(long)]
    pub x: Option<String>,
    /// Dimension on the y axis (default: the second varying dimension, else the colour).
    #[arg(long)]
    pub y: Option<String>,
    /// Measure that colours the designs (a column of `study collect`'s table).
    #[arg(long, default_value = "io_modes")]
    pub color: String,
    /// The PNG to write.
    #[arg(long)]
    pub out: PathBuf,
    /// Width in pixels.
    #[arg(long, default_value_t = 900)]
    pub width: u32,
    /// Height in pixels.
    #[arg(long, default_value_t = 700)]
    pub height: u32,
}

#[derive(Serialize)]
struct PlotReport {
    out: PathBuf,
    designs: usize,
    with_value: usize,
    x: String,
    y: String,
    color: String,
}

/// Runs the command.
pub fn run(a: &PlotArgs, json: bool) -> Result<()> {
    let study = load_folder(&a.dir)?;
    let c = collect(&a.dir)?;
    if c.results.is_empty() {
        bail!(
            "{} has no results yet: run the study first",
            a.dir.display()
        );
    }
    let dims = &c.dimensions;
    let x = a.x.clone().unwrap_or_else(|| dims[0].clone());
    let y =
        a.y.clone()
            .unwrap_or_else(|| dims.get(1).cloned().unwrap_or_else(|| a.color.clone()));
    let (plot, _) = study_plot_of(&c, study.base.params(), [&x, &y, &a.color], None)?;
    let gpu = Gpu::headless(AdapterChoice::from_env())?;
    let mut renderer = Renderer::new(gpu);
    let (canvas, _) = study_plot_canvas(&plot, a.width, a.height, renderer.atlas());
    let img = renderer.render_image(&canvas)?;
    save_png(&img, &a.out)?;
    let report = PlotReport {
        out: a.out.clone(),
        designs: plot.points.len(),
        with_value: plot.points.iter().filter(|p| p.1.is_some()).count(),
        x,
        y,
        color: a.color.clone(),
    };
    if json {
        return print_json(&report);
    }
    println!(
        "wrote {} ({} designs, {} with a value of {})",
        report.out.display(),
        report.designs,
        report.with_value,
        report.color
    );
    Ok(())
}
