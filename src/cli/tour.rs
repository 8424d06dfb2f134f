//! `fivebar tour DESIGN --out DIR`: the method step by step for slides — one picture per
//! stage (sample, radius graph, clearance, pruned graph, input/output/io modes, path) and a GIF
//! of them, from the (cached) roadmap. The path joins the two nodes farthest apart (in ℝ⁶)
//! of the largest input mode, planned with avoidance and shortened on C.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;
use serde::Serialize;

use fivebar::model::config::distance;
use fivebar::render::View;
use fivebar::render::export::{render_view, save_gif, save_png};
use fivebar::render::stages::{Stage, stage_scene};
use fivebar::roadmap::build::BuildOptions;
use fivebar::roadmap::plan::Planner;
use fivebar::roadmap::shorten::{ShortenOptions, Shortener};

/// Arguments of `fivebar tour`.
#[derive(Args)]
pub struct TourArgs {
    /// Design file (TOML) or built-in name (case1, case2).
    pub design: String,
    /// Output folder (created).
    #[arg(long)]
    pub out: PathBuf,
    /// Picture width, pixels.
    #[arg(long, default_value_t = 1280)]
    pub width: u32,
    /// Picture height, pixels.
    #[arg(long, default_value_t = 800)]
    pub height: u32,
    /// Seconds each stage shows in the GIF.
    #[arg(long, default_value_t = 2.0)]
    pub seconds: f64,
    #[command(flatten)]
    pub roadmap: super::args::RoadmapArgs,
}

/// `tour --json`: what was written.
#[derive(Serialize)]
struct TourOut {
    stages: Vec<StageOut>,
    gif: String,
}

#[derive(Serialize)]
struct StageOut {
    stage: &'static str,
    caption: String,
    png: String,
}

/// Runs `fivebar tour`.
pub fn run(a: &TourArgs, json: bool) -> Result<()> {
    anyhow::ensure!(
        a.seconds.is_finite() && a.seconds > 0.0 && a.seconds <= 60.0,
        "--seconds must be in (0, 60], got {}",
        a.seconds
    );
    let design = crate::load_design(&a.design)?;
    let opts = a.roadmap.build_options();
    let (r, _) = super::progress::load_or_build_with_bar(&design, &opts, &a.roadmap.cache)?;
    // The path: the two nodes farthest apart of the largest input mode (every node of a
    // mode is reachable from every other with avoidance).
    let r = std::sync::Arc::new(r);
    let modes = r.modes();
    let members: Vec<usize> = (0..r.graph().nodes.len())
        .filter(|&i| modes.input.labels[i] == Some(0))
        .collect();
    let step = (members.len() / 300).max(1);
    let picks: Vec<usize> = members.iter().copied().step_by(step).collect();
    let mut best = (0.0, 0, 0);
    for (k, &i) in picks.iter().enumerate() {
        for &j in &picks[k + 1..] {
            let d = distance(&r.graph().nodes[i], &r.graph().nodes[j]);
            if d > best.0 {
                best = (d, i, j);
            }
        }
    }
    let path = if best.0 > 0.0 {
        let planner = Planner::new(&design, r.clone());
        let shortener = Shortener::new(
            &design,
            ShortenOptions::for_plan(true, r.threshold(), opts.seed),
        )?;
        let (s, g) = (
            fivebar::model::Config {
                z: r.graph().nodes[best.1],
            },
            fivebar::model::Config {
                z: r.graph().nodes[best.2],
            },
        );
        let plan = super::progress::with_progress("tour: planning the path", |c, _| {
            planner.plan_shortened(&s, &g, true, &shortener, c)
        })?;
        Some(plan.path)
    } else {
        None
    };
    std::fs::create_dir_all(&a.out)
        .with_context(|| format!("cannot create {}", a.out.display()))?;
    let mut renderer = super::render::renderer()?;
    let mut frames = Vec::new();
    let mut out = TourOut {
        stages: Vec::new(),
        gif: a.out.join("tour.gif").display().to_string(),
    };
    for (k, stage) in Stage::ALL.into_iter().enumerate() {
        let scene = stage_scene(
            &design,
            &r,
            path.as_deref(),
            stage,
            BuildOptions::default().min_mode_fraction,
        )?;
        let img = render_view(&mut renderer, &scene, View::All, a.width, a.height)?;
        let png = a.out.join(format!("stage-{}-{}.png", k + 1, stage.name()));
        save_png(&img, &png)?;
        eprintln!("tour: {}", scene.title);
        out.stages.push(StageOut {
            stage: stage.name(),
            caption: scene.title.clone(),
            png: png.display().to_string(),
        });
        frames.push(img);
    }
    save_gif(
        &frames,
        (a.seconds * 1e3).round() as u32,
        &a.out.join("tour.gif"),
    )?;
    eprintln!("tour: wrote {} PNGs and {}", frames.len(), out.gif);
    if json {
        crate::print_json(&out)?;
    }
    Ok(())
}
