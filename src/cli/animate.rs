//! `fivebar animate DESIGN --start Z --goal Z`: plan a path and animate the mechanism along it
//! (GIF and/or PNG frames).

use std::path::Path;

use anyhow::{Result, bail};
use clap::Args;

use fivebar::model::{Config, Design};
use fivebar::render::export::animate;
use fivebar::render::{ScenePath, palette};
use fivebar::roadmap::plan::Planner;

use super::render::{SceneArgs, SceneOpts, renderer, roadmap, scene};

/// Arguments of `fivebar animate`.
#[derive(Args, Clone)]
pub struct AnimateArgs {
    /// Design file (TOML) or built-in name (case1, case2).
    pub design: String,
    #[command(flatten)]
    pub endpoints: super::args::EndpointArgs,
    /// Plan without input-singularity avoidance.
    #[arg(long)]
    pub no_avoid: bool,
    /// Number of frames.
    #[arg(long, default_value_t = 120)]
    pub frames: usize,
    /// Output GIF.
    #[arg(long)]
    pub out: Option<std::path::PathBuf>,
    /// Also write frame_0000.png … into this folder.
    #[arg(long)]
    pub frames_dir: Option<std::path::PathBuf>,
    #[command(flatten)]
    pub scene: SceneOpts,
}

/// Runs `fivebar animate`.
pub fn run(a: &AnimateArgs, json: bool) -> Result<()> {
    let design = crate::load_design(&a.design)?;
    let (start, goal) = a.endpoints.configs(&design)?;
    let out = animate_cmd(
        &design,
        &a.scene.clone().args(),
        &start,
        &goal,
        a.no_avoid,
        a.frames,
        a.out.as_deref(),
        a.frames_dir.as_deref(),
    )?;
    if json {
        crate::print_json(&out)?;
    }
    Ok(())
}

/// `fivebar animate`.
#[allow(clippy::too_many_arguments)]
pub fn animate_cmd(
    design: &Design,
    a: &SceneArgs,
    s0: &Config,
    g0: &Config,
    no_avoid: bool,
    frames: usize,
    out: Option<&Path>,
    frames_dir: Option<&Path>,
) -> Result<AnimateOut> {
    if out.is_none() && frames_dir.is_none() {
        bail!("nothing to write: give --out FILE.gif and/or --frames-dir DIR");
    }
    let view = a.view;
    let r = std::sync::Arc::new(roadmap(design, a)?);
    let planner = Planner::new(design, r.clone());
    let plan = planner.plan(s0, g0, !no_avoid)?;
    let mut s = scene(design, a, Some(&r))?;
    s.paths.push(ScenePath {
        configs: plan.path.iter().map(|z| Config { z: *z }).collect(),
        color: if no_avoid {
            palette::PATH_NO_AVOID
        } else {
            palette::PATH
        },
        label: format!(
            "path {} avoidance (length {:.3})",
            if no_avoid { "without" } else { "with" },
            plan.path_length
        ),
        ellipses: true,
        point_colors: Vec::new(),
    });
    let mut renderer = renderer()?;
    let report = animate(
        &mut renderer,
        &s,
        view,
        a.width,
        a.height,
        frames,
        out,
        frames_dir,
        50,
        |k, n| {
            if k % 10 == 0 || k == n {
                eprintln!("animate: frame {k}/{n}");
            }
            true
        },
    )?;
    eprintln!(
        "animate: {} frames {}×{}, render {:.0} ms, GIF encode {:.0} ms{}",
        report.frames,
        report.width,
        report.height,
        report.render_ms,
        report.encode_ms,
        out.map(|p| format!(", wrote {}", p.display()))
            .unwrap_or_default()
    );
    Ok(AnimateOut {
        gif: out.map(|p| p.display().to_string()),
        frames_dir: frames_dir.map(|p| p.display().to_string()),
        avoid: !no_avoid,
        path_length: plan.path_length,
        report,
    })
}

/// `animate --json`: what was written and how long it took.
#[derive(serde::Serialize)]
pub struct AnimateOut {
    /// The GIF written, if any.
    pub gif: Option<String>,
    /// The folder of PNG frames, if any.
    pub frames_dir: Option<String>,
    /// Whether the path avoids the input singularities.
    pub avoid: bool,
    /// Length of the animated path in R⁶.
    pub path_length: f64,
    /// Frames, size and timings.
    #[serde(flatten)]
    pub report: fivebar::render::export::AnimationReport,
}
