//! `fivebar render` and `fivebar animate`: offscreen pictures of a design, its roadmap and
//! planned paths.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use clap::Args;

use super::args::{ColorChoice, ViewChoice};

use fivebar::model::{Config, Design};
use fivebar::render::coloring::{Coloring, scene_points};
use fivebar::render::export::{animate, render_view, save_png};
use fivebar::render::{AdapterChoice, Gpu, Renderer, Scene, ScenePath, View, palette};
use fivebar::roadmap::build::BuildOptions;
use fivebar::roadmap::cache::CachedRoadmap;
use fivebar::roadmap::plan::Planner;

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

fn roadmap(design: &Design, a: &SceneArgs) -> Result<CachedRoadmap> {
    let opts = BuildOptions {
        epsilon: a.eps,
        threshold: a.threshold,
        ..BuildOptions::default()
    };
    let (r, _) = super::progress::load_or_build_with_bar(design, &opts, &a.cache)?;
    Ok(r)
}

fn scene(design: &Design, a: &SceneArgs, roadmap: Option<&CachedRoadmap>) -> Result<Scene> {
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
    let r = roadmap(design, a)?;
    let planner = Planner::new(design, &r.graph, &r.node_clearance, &r.keep);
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

/// `fivebar bench render`: frame time with 100k splats at 1280×800 (manifold view, lit),
/// the composite at the same size, and a 120-frame GIF at 960×600.
pub fn bench_render(json: bool) -> Result<()> {
    let design = Design::builtin("case2")?;
    let mut renderer = renderer()?;
    let adapter = renderer.gpu().describe();
    let mut pts = Scene::fk_grid_points(&design, 300);
    anyhow::ensure!(
        pts.len() >= 100_000,
        "grid too coarse: {} points",
        pts.len()
    );
    pts.truncate(100_000);
    let (colors, legend) = fivebar::render::coloring::by_working_mode(&design, &pts);
    let mut s = Scene::new(&design);
    s.splat_px = 1.6;
    s.set_points(pts, colors, legend);
    let time = |r: &mut Renderer, s: &Scene, view: View, n: usize| -> Result<f64> {
        let (canvas, _) = fivebar::render::views::compose(s, view, 1280, 800, r.atlas());
        r.render_image(&canvas)?; // warm-up (pipelines, targets)
        let t = std::time::Instant::now();
        for _ in 0..n {
            r.render_image(&canvas)?;
        }
        Ok(t.elapsed().as_secs_f64() * 1e3 / n as f64)
    };
    let manifold_ms = time(&mut renderer, &s, View::Manifold, 5)?;
    let all_ms = time(&mut renderer, &s, View::All, 3)?;
    // GIF: the composite with a path (an IK chord) and the 100k points.
    let path: Vec<Config> = (0..=40)
        .filter_map(|k| {
            let t = k as f64 / 40.0;
            design
                .inverse_kinematics(-1.0 + 1.8 * t, -0.7)
                .ok()
                .map(|v| v[0].config)
        })
        .collect();
    s.paths.push(ScenePath {
        configs: path,
        color: palette::PATH,
        label: "chord".into(),
        ellipses: true,
    });
    let gif = std::env::temp_dir().join(format!("fivebar-bench-{}.gif", std::process::id()));
    let t = std::time::Instant::now();
    let rep = animate(
        &mut renderer,
        &s,
        View::All,
        960,
        600,
        120,
        Some(&gif),
        None,
        50,
        |_, _| true,
    )?;
    let gif_s = t.elapsed().as_secs_f64();
    let _ = std::fs::remove_file(&gif);
    let out = serde_json::json!({
        "adapter": adapter,
        "splats": 100_000,
        "manifold_1280x800_ms_per_frame": manifold_ms,
        "composite_1280x800_ms_per_frame": all_ms,
        "gif_120_frames_960x600_s": gif_s,
        "gif_render_ms": rep.render_ms,
        "gif_encode_ms": rep.encode_ms,
    });
    if json {
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        println!("adapter: {adapter}");
        println!(
            "manifold view, 100k splats, 1280×800: {manifold_ms:.1} ms/frame (incl. readback)"
        );
        println!("composite (3 views × 100k splats), 1280×800: {all_ms:.1} ms/frame");
        println!(
            "GIF 120 frames 960×600: {gif_s:.1} s (render {:.1} s, encode {:.1} s)",
            rep.render_ms / 1e3,
            rep.encode_ms / 1e3
        );
    }
    Ok(())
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
