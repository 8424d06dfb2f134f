//! The (x, y, φ) view of C: the sample as splats, the singular curves and paths in 3D,
//! under the orbit camera.

use glam::Vec3;

use super::super::camera::project;
use super::super::canvas::{Canvas, Layer, Panel, Rect};
use super::super::font::{Align, FontAtlas};
use super::super::palette;
use super::axes::*;
use super::scene::*;
use super::strokes::*;

/// The (x, y, φ) view.
pub fn draw_manifold(canvas: &mut Canvas, atlas: &FontAtlas, scene: &Scene, rect: Rect) -> Rect {
    let ch = chrome(
        canvas,
        atlas,
        rect,
        "configuration space C in (x, y, φ)",
        false,
    );
    let plot = ch.plot;
    let s = px_scale(plot);
    let cam = scene.orbit;
    let clip = cam.clip_from_world(plot.w / plot.h);
    let mut panel = Panel::new(plot, clip, true);
    // Box edges.
    let corners: Vec<Vec3> = (0..8)
        .map(|i| {
            Vec3::new(
                if i & 1 == 0 { -1.0 } else { 1.0 },
                if i & 2 == 0 { -1.0 } else { 1.0 },
                if i & 4 == 0 { -1.0 } else { 1.0 },
            )
        })
        .collect();
    let mut box_edges = Vec::new();
    for i in 0..8usize {
        for bit in [1usize, 2, 4] {
            let j = i | bit;
            if j != i {
                box_edges.push(seg(corners[i], corners[j], 1.0, [170, 170, 175, 255]));
            }
        }
    }
    panel.lines(box_edges);
    panel.lines(edge_segments(
        scene,
        s,
        |z| scene.manifold_world(z),
        |z| vec![phi_psi(z)[0]],
    ));
    panel.splats(point_splats(scene, s, |z| scene.manifold_world(z)));
    for (lines, color, _) in curve_families(scene) {
        let mut segs = Vec::new();
        for line in lines {
            for piece in split_at_wraps(line, |c| vec![phi_psi(&c.z)[0]]) {
                let pts: Vec<Vec3> = piece.iter().map(|c| scene.manifold_world(&c.z)).collect();
                segs.extend(polyline_segments(&pts, 2.0 * s, color));
            }
        }
        panel.lines(segs);
    }
    for path in &scene.paths {
        let mut segs = Vec::new();
        for piece in split_at_wraps(&path.configs, |c| vec![phi_psi(&c.z)[0]]) {
            let pts: Vec<Vec3> = piece.iter().map(|c| scene.manifold_world(&c.z)).collect();
            segs.extend(polyline_segments(&pts, 4.0 * s, path.color));
        }
        panel.lines(segs);
    }
    if let Some(m) = &scene.marker {
        panel.splats(marker_splats(scene.manifold_world(&m.z), s));
    }
    canvas.push_panel(panel);
    // Axis labels at the ends of three box edges.
    let (xr, yr) = scene.workspace_box();
    let label = |canvas: &mut Canvas, p: Vec3, text: &str| {
        if let Some(px) = project(clip, plot, p).filter(|px| plot.contains(*px)) {
            canvas.text(
                atlas,
                Layer::Over,
                text,
                px[0],
                px[1] - 0.5 * ch.text_px,
                ch.text_px * 0.85,
                Align::Center,
                palette::INK,
            );
        }
    };
    // Labels on the box edges nearest the eye.
    let eye = cam.eye() - cam.target;
    let x_edge_y = if eye.y < 0.0 { -1.0 } else { 1.0 };
    let y_edge_x = if eye.x > 0.0 { 1.0 } else { -1.0 };
    label(
        canvas,
        Vec3::new(0.0, 1.3 * x_edge_y, -1.0),
        &format!("x ∈ [{}, {}]", fmt_tick(xr[0], 2), fmt_tick(xr[1], 2)),
    );
    label(
        canvas,
        Vec3::new(1.3 * y_edge_x, 0.0, -1.0),
        &format!("y ∈ [{}, {}]", fmt_tick(yr[0], 2), fmt_tick(yr[1], 2)),
    );
    // φ on the leftmost vertical edge, above its top.
    let top_left = [(-1.0, -1.0), (-1.0, 1.0), (1.0, -1.0), (1.0, 1.0)]
        .into_iter()
        .map(|(x, y)| Vec3::new(x, y, 1.0))
        .min_by(|p, q| {
            let px = project(clip, plot, *p).map_or(f32::INFINITY, |v| v[0]);
            let qx = project(clip, plot, *q).map_or(f32::INFINITY, |v| v[0]);
            px.total_cmp(&qx)
        })
        .expect("four corners");
    label(canvas, top_left + Vec3::new(0.0, 0.0, 0.12), "φ ∈ [−π, π]");
    plot
}
