//! `fivebar bench render`: frame time with 100k splats at 1280×800 (manifold view, lit), the
//! composite at the same size, and a 120-frame GIF at 960×600; `--quick`: 10k splats at
//! 640×400 and a 6-frame GIF at 480×300 (a check that the command works, not a figure).

use anyhow::Result;

use fivebar::model::{Config, Design};
use fivebar::render::export::animate;
use fivebar::render::{Renderer, Scene, ScenePath, View, palette};

use super::render::renderer;

/// What one run of the bench draws.
struct Sizes {
    splats: usize,
    /// FK grid per input angle, fine enough for `splats` points.
    grid: usize,
    frame: (u32, u32),
    gif: (u32, u32),
    gif_frames: usize,
}

/// The figures' sizes, and `--quick`'s.
const FULL: Sizes = Sizes {
    splats: 100_000,
    grid: 300,
    frame: (1280, 800),
    gif: (960, 600),
    gif_frames: 120,
};
const QUICK: Sizes = Sizes {
    splats: 10_000,
    grid: 100,
    frame: (640, 400),
    gif: (480, 300),
    gif_frames: 6,
};

/// `fivebar bench render [--quick]`: frame time with 100k splats at 1280×800 (manifold view,
/// lit), the composite at the same size, and a 120-frame GIF at 960×600 (`--quick`: the
/// smaller [`QUICK`] sizes).
pub fn bench_render(quick: bool, json: bool) -> Result<()> {
    let size = if quick { QUICK } else { FULL };
    let design = Design::builtin("case2")?;
    let mut renderer = renderer()?;
    let adapter = renderer.gpu().describe();
    let mut pts = Scene::fk_grid_points(&design, size.grid);
    anyhow::ensure!(
        pts.len() >= size.splats,
        "grid too coarse: {} points",
        pts.len()
    );
    pts.truncate(size.splats);
    let (colors, legend) = fivebar::render::coloring::by_working_mode(&design, &pts);
    let mut s = Scene::new(&design);
    s.splat_px = 1.6;
    s.set_points(pts, colors, legend);
    let time = |r: &mut Renderer, s: &Scene, view: View, n: usize| -> Result<f64> {
        let (w, h) = size.frame;
        let (canvas, _) = fivebar::render::views::compose(s, view, w, h, r.atlas());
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
        point_colors: Vec::new(),
    });
    let gif = std::env::temp_dir().join(format!("fivebar-bench-{}.gif", std::process::id()));
    let t = std::time::Instant::now();
    let rep = animate(
        &mut renderer,
        &s,
        View::All,
        size.gif.0,
        size.gif.1,
        size.gif_frames,
        Some(&gif),
        None,
        50,
        |_, _| true,
    )?;
    let gif_s = t.elapsed().as_secs_f64();
    let _ = std::fs::remove_file(&gif);
    let ((w, h), (gw, gh), frames) = (size.frame, size.gif, size.gif_frames);
    let out = serde_json::json!({
        "adapter": adapter,
        "quick": quick,
        "splats": size.splats,
        "width": w,
        "height": h,
        "manifold_ms_per_frame": manifold_ms,
        "composite_ms_per_frame": all_ms,
        "gif_frames": frames,
        "gif_width": gw,
        "gif_height": gh,
        "gif_s": gif_s,
        "gif_render_ms": rep.render_ms,
        "gif_encode_ms": rep.encode_ms,
    });
    if json {
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        let k = size.splats / 1000;
        println!("adapter: {adapter}");
        println!("manifold view, {k}k splats, {w}×{h}: {manifold_ms:.1} ms/frame (incl. readback)");
        println!("composite (3 views × {k}k splats), {w}×{h}: {all_ms:.1} ms/frame");
        println!(
            "GIF {frames} frames {gw}×{gh}: {gif_s:.1} s (render {:.1} s, encode {:.1} s)",
            rep.render_ms / 1e3,
            rep.encode_ms / 1e3
        );
    }
    Ok(())
}
