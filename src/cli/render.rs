//! `fivebar render`: offscreen pictures of a design, its roadmap and planned paths; the scene
//! options and the renderer that `animate`, `demo`, `tour` and `bench render` share.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::Args;

use super::args::{ColorChoice, ViewChoice};

use fivebar::model::{Config, Design};
use fivebar::render::coloring::{Coloring, scene_points};
use fivebar::render::export::{render_view, save_png};
use fivebar::render::{AdapterChoice, Gpu, Renderer, Scene, View};
use fivebar::roadmap::Roadmap;
use fivebar::roadmap::build::BuildOptions;

/// Scene options shared by `render` and `animate`.
#[derive(clap::Args, Clone)]
pub struct SceneOpts {
    /// Which view.
    #[arg(long, value_enum, default_value_t = ViewChoice::All)]
    pub view: ViewChoice,
    /// Frame width, pixels.
    #[arg(long, default_value_t = 1600)]
    pub width: u32,
    /// Frame height, pixels.
    #[arg(long, default_value_t = 1000)]
    pub height: u32,
    /// Point colouring: working-mode and branch need no roadmap; input, output, io and
    /// clearance build or load it.
    #[arg(long, value_enum, default_value_t = ColorChoice::WorkingMode)]
    pub color: ColorChoice,
    /// 3D camera azimuth, degrees.
    #[arg(long, default_value_t = -50.0, allow_hyphen_values = true)]
    pub yaw: f32,
    /// 3D camera elevation, degrees.
    #[arg(long, default_value_t = 25.0, allow_hyphen_values = true)]
    pub pitch: f32,
    /// 3D camera zoom (> 1 is closer).
    #[arg(long, default_value_t = 1.0)]
    pub zoom: f32,
    #[command(flatten)]
    pub roadmap: super::args::RoadmapArgs,
    /// FK grid size per angle when no roadmap is used.
    #[arg(long, default_value_t = 160)]
    pub grid: usize,
}

impl SceneOpts {
    /// The library-facing options.
    pub fn args(self) -> SceneArgs {
        SceneArgs {
            view: self.view.into(),
            width: self.width,
            height: self.height,
            color: self.color.into(),
            yaw_deg: self.yaw,
            pitch_deg: self.pitch,
            zoom: self.zoom,
            eps: self.roadmap.eps,
            threshold: self.roadmap.threshold,
            cache: self.roadmap.cache,
            grid: self.grid,
        }
    }
}

/// Options shared by render and animate.
pub struct SceneArgs {
    pub view: View,
    pub width: u32,
    pub height: u32,
    pub color: Coloring,
    pub yaw_deg: f32,
    pub pitch_deg: f32,
    pub zoom: f32,
    pub eps: Option<f64>,
    pub threshold: Option<f64>,
    pub cache: PathBuf,
    pub grid: usize,
}

pub fn renderer() -> Result<Renderer> {
    let gpu = Gpu::headless(AdapterChoice::from_env())?;
    eprintln!("render: adapter {}", gpu.describe());
    Ok(Renderer::new(gpu))
}

pub fn roadmap(design: &Design, a: &SceneArgs) -> Result<Roadmap> {
    let opts = BuildOptions {
        epsilon: a.eps,
        threshold: a.threshold,
        ..BuildOptions::default()
    };
    let (r, _) = super::progress::load_or_build_with_bar(design, &opts, &a.cache)?;
    Ok(r)
}

pub fn scene(design: &Design, a: &SceneArgs, roadmap: Option<&Roadmap>) -> Result<Scene> {
    let coloring = a.color;
    anyhow::ensure!(
        a.zoom > 0.0 && a.zoom.is_finite(),
        "--zoom must be a positive number, got {}",
        a.zoom
    );
    anyhow::ensure!(
        a.yaw_deg.is_finite() && a.pitch_deg.is_finite(),
        "--yaw and --pitch must be finite"
    );
    let (pts, colors, legend) = scene_points(
        design,
        roadmap,
        coloring,
        BuildOptions::default().min_mode_fraction,
        a.grid,
    )?;
    let mut s = Scene::new(design);
    s.splat_px = if pts.len() > 40_000 { 1.6 } else { 2.4 };
    s.set_points(pts, colors, legend);
    s.orbit.yaw_rad = a.yaw_deg.to_radians();
    s.orbit.pitch_rad = a.pitch_deg.to_radians();
    s.orbit.distance /= a.zoom;
    Ok(s)
}

/// `fivebar render`.
pub fn render(
    design: &Design,
    a: &SceneArgs,
    config: Option<&str>,
    out: &Path,
) -> Result<RenderOut> {
    let view = a.view;
    let coloring = a.color;
    let r = if coloring.needs_roadmap() {
        Some(roadmap(design, a)?)
    } else {
        None
    };
    let mut s = scene(design, a, r.as_ref())?;
    if let Some(text) = config {
        let c = Config::parse(text).context("--config")?;
        design
            .check_on_manifold(&design.system(), &c, 1e-6)
            .context("--config")?;
        s.marker = Some(c);
    } else if view == View::Mechanism || view == View::All {
        s.marker = default_config(design);
    }
    let mut renderer = renderer()?;
    let t = std::time::Instant::now();
    let img = render_view(&mut renderer, &s, view, a.width, a.height)?;
    let render_ms = t.elapsed().as_secs_f64() * 1e3;
    save_png(&img, out)?;
    eprintln!(
        "render: wrote {} ({}×{}, {} points, {render_ms:.0} ms)",
        out.display(),
        a.width,
        a.height,
        s.points.len(),
    );
    Ok(RenderOut {
        out: out.display().to_string(),
        view: format!("{:?}", a.view).to_lowercase(),
        width: a.width,
        height: a.height,
        points: s.points.len(),
        adapter: renderer.gpu().describe(),
        render_ms,
    })
}

/// A configuration to show when none is given: an IK solution at the workspace point nearest
/// the middle of the pivots' perpendicular bisector that is reachable.
pub fn default_config(design: &Design) -> Option<Config> {
    let p = design.params();
    let mid = [0.5 * (p.a_x + p.b_x), 0.5 * (p.a_y + p.b_y)];
    let ab = [p.b_x - p.a_x, p.b_y - p.a_y];
    let n = [-ab[1], ab[0]];
    let len = n[0].hypot(n[1]);
    for k in 1..200 {
        let t = k as f64 * 0.01 * design.length_scale();
        let q = [mid[0] + n[0] / len * t, mid[1] + n[1] / len * t];
        if let Ok(sols) = design.inverse_kinematics(q[0], q[1])
            && let Some(s) = sols.first()
        {
            return Some(s.config);
        }
    }
    None
}

/// Arguments of `fivebar render`.
#[derive(Args, Clone)]
pub struct RenderArgs {
    /// Design file (TOML) or built-in name (case1, case2).
    pub design: String,
    /// Output PNG.
    #[arg(long)]
    pub out: std::path::PathBuf,
    /// The configuration shown by the mechanism view (default: one IK solution).
    #[arg(long, allow_hyphen_values = true)]
    pub config: Option<String>,
    #[command(flatten)]
    pub scene: SceneOpts,
}

/// Runs `fivebar render`.
pub fn run(a: &RenderArgs, json: bool) -> Result<()> {
    let out = render(
        &crate::load_design(&a.design)?,
        &a.scene.clone().args(),
        a.config.as_deref(),
        &a.out,
    )?;
    if json {
        crate::print_json(&out)?;
    }
    Ok(())
}

/// `render --json`: what was written.
#[derive(serde::Serialize)]
pub struct RenderOut {
    /// The PNG written.
    pub out: String,
    /// The view drawn.
    pub view: String,
    /// Picture size in pixels.
    pub width: u32,
    /// Picture size in pixels.
    pub height: u32,
    /// Points of the manifold sample drawn.
    pub points: usize,
    /// The GPU adapter used.
    pub adapter: String,
    /// Milliseconds to render and read back.
    pub render_ms: f64,
}
