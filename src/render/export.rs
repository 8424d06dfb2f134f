//! Export: PNG frames and GIF animations of a scene, deterministic frame by frame (the same
//! inputs on the same adapter give the same bytes).

use std::path::Path;

use super::RenderError;
use super::renderer::Renderer;
use super::views::{Scene, View, compose};
use crate::model::Config;

/// Render one view of `scene` to an image.
pub fn render_view(
    renderer: &mut Renderer,
    scene: &Scene,
    view: View,
    width: u32,
    height: u32,
) -> Result<image::RgbaImage, RenderError> {
    let (canvas, _) = compose(scene, view, width, height, renderer.atlas());
    renderer.render_image(&canvas)
}

/// Write an image as PNG, creating the parent folder.
pub fn save_png(img: &image::RgbaImage, path: &Path) -> Result<(), RenderError> {
    let err = |m: String| RenderError::Write {
        path: path.display().to_string(),
        message: m,
    };
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| err(e.to_string()))?;
    }
    img.save_with_format(path, image::ImageFormat::Png)
        .map_err(|e| err(e.to_string()))
}

/// `n` configurations spaced evenly by R⁶ arc length along `path` (linear between points).
pub fn resample_by_arc_length(path: &[Config], n: usize) -> Vec<Config> {
    if path.len() < 2 || n < 2 {
        return path.iter().take(n.max(1)).copied().collect();
    }
    let mut cum = vec![0.0];
    for w in path.windows(2) {
        cum.push(cum.last().copied().unwrap_or(0.0) + w[0].distance(&w[1]));
    }
    let total = *cum.last().expect("non-empty");
    let mut out = Vec::with_capacity(n);
    let mut seg = 0;
    for k in 0..n {
        let s = total * k as f64 / (n - 1) as f64;
        while seg + 2 < cum.len() && cum[seg + 1] < s {
            seg += 1;
        }
        let len = cum[seg + 1] - cum[seg];
        let t = if len > 0.0 {
            ((s - cum[seg]) / len).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let (a, b) = (path[seg].z, path[seg + 1].z);
        let mut z = [0.0; 6];
        for i in 0..6 {
            z[i] = a[i] + t * (b[i] - a[i]);
        }
        // Keep (cos, sin) pairs on the unit circle; the planner's points are already on C
        // and this only removes the chord's shrinkage between dense points.
        for pair in [2usize, 4] {
            let r = z[pair].hypot(z[pair + 1]);
            if r > 0.0 {
                z[pair] /= r;
                z[pair + 1] /= r;
            }
        }
        out.push(Config { z });
    }
    out
}

/// What an animation run did.
#[derive(Clone, Debug, serde::Serialize)]
pub struct AnimationReport {
    /// Frames rendered.
    pub frames: usize,
    /// Frame size.
    pub width: u32,
    /// Frame size.
    pub height: u32,
    /// Milliseconds rendering (GPU + readback).
    pub render_ms: f64,
    /// Milliseconds encoding the GIF.
    pub encode_ms: f64,
}

/// Animate the marker along the scene's first path: write a GIF and, if `frames_dir` is
/// given, a numbered PNG sequence. `progress(k, n)` is called after each frame; returning
/// `false` cancels (the partial GIF is removed).
#[allow(clippy::too_many_arguments)]
pub fn animate(
    renderer: &mut Renderer,
    scene: &Scene,
    view: View,
    width: u32,
    height: u32,
    n_frames: usize,
    gif_path: Option<&Path>,
    frames_dir: Option<&Path>,
    frame_delay_ms: u32,
    mut progress: impl FnMut(usize, usize) -> bool,
) -> Result<AnimationReport, RenderError> {
    let path = scene
        .paths
        .first()
        .ok_or_else(|| RenderError::Scene("an animation needs a path".into()))?;
    if n_frames < 2 {
        return Err(RenderError::Scene(format!(
            "an animation needs at least 2 frames, got {n_frames}"
        )));
    }
    let configs = resample_by_arc_length(&path.configs, n_frames);
    let mut scene = scene.clone();
    let mut render_s = 0.0;
    let mut encode_s = 0.0;
    let write_err = |p: &Path, e: &dyn std::fmt::Display| RenderError::Write {
        path: p.display().to_string(),
        message: e.to_string(),
    };
    if let Some(dir) = frames_dir {
        std::fs::create_dir_all(dir).map_err(|e| write_err(dir, &e))?;
    }
    let mut encoder = match gif_path {
        Some(p) => {
            if let Some(dir) = p.parent().filter(|d| !d.as_os_str().is_empty()) {
                std::fs::create_dir_all(dir).map_err(|e| write_err(dir, &e))?;
            }
            let file = std::fs::File::create(p).map_err(|e| write_err(p, &e))?;
            let mut enc =
                image::codecs::gif::GifEncoder::new_with_speed(std::io::BufWriter::new(file), 20);
            enc.set_repeat(image::codecs::gif::Repeat::Infinite)
                .map_err(|e| write_err(p, &e))?;
            Some(enc)
        }
        None => None,
    };
    for (k, c) in configs.iter().enumerate() {
        scene.marker = Some(*c);
        let t0 = std::time::Instant::now();
        let img = render_view(renderer, &scene, view, width, height)?;
        render_s += t0.elapsed().as_secs_f64();
        if let Some(dir) = frames_dir {
            save_png(&img, &dir.join(format!("frame_{k:04}.png")))?;
        }
        if let (Some(enc), Some(p)) = (encoder.as_mut(), gif_path) {
            let t1 = std::time::Instant::now();
            let frame = image::Frame::from_parts(
                img,
                0,
                0,
                image::Delay::from_numer_denom_ms(frame_delay_ms, 1),
            );
            enc.encode_frame(frame).map_err(|e| write_err(p, &e))?;
            encode_s += t1.elapsed().as_secs_f64();
        }
        if !progress(k + 1, configs.len()) {
            drop(encoder);
            if let Some(p) = gif_path {
                let _ = std::fs::remove_file(p);
            }
            return Err(RenderError::Scene("animation cancelled".into()));
        }
    }
    Ok(AnimationReport {
        frames: configs.len(),
        width,
        height,
        render_ms: render_s * 1e3,
        encode_ms: encode_s * 1e3,
    })
}

/// Write `frames` as a looping GIF, each shown `delay_ms` (the stages of `fivebar tour`).
pub fn save_gif(
    frames: &[image::RgbaImage],
    delay_ms: u32,
    path: &Path,
) -> Result<(), RenderError> {
    let write_err = |p: &Path, e: &dyn std::fmt::Display| RenderError::Write {
        path: p.display().to_string(),
        message: e.to_string(),
    };
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| write_err(dir, &e))?;
    }
    let file = std::fs::File::create(path).map_err(|e| write_err(path, &e))?;
    let mut enc = image::codecs::gif::GifEncoder::new_with_speed(std::io::BufWriter::new(file), 20);
    enc.set_repeat(image::codecs::gif::Repeat::Infinite)
        .map_err(|e| write_err(path, &e))?;
    for img in frames {
        let frame = image::Frame::from_parts(
            img.clone(),
            0,
            0,
            image::Delay::from_numer_denom_ms(delay_ms, 1),
        );
        enc.encode_frame(frame).map_err(|e| write_err(path, &e))?;
    }
    Ok(())
}
