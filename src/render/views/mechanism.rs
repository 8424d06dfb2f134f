//! The mechanism view: the five-bar at the marker (or the first path point), drawn from
//! [`crate::render::linkage`], with the workspace bounds and the path of P.

use glam::Vec3;

use super::super::camera::Ortho2d;
use super::super::canvas::{Canvas, Layer, Panel, Rect, Splat};
use super::super::font::{Align, FontAtlas};
use super::super::linkage::linkage_shapes;
use super::super::palette;
use super::axes::*;
use super::scene::*;
use super::strokes::*;

/// The mechanism view: the five-bar at the marker (or the first path point).
pub fn draw_mechanism(
    canvas: &mut Canvas,
    atlas: &FontAtlas,
    scene: &Scene,
    rect: Rect,
) -> Ortho2d {
    let ch = chrome(canvas, atlas, rect, "mechanism", true);
    let design = &scene.design;
    let config = scene
        .marker
        .or_else(|| scene.paths.first().and_then(|p| p.configs.first().copied()))
        .filter(|_| scene.draw_linkage);
    // The view holds the workspace and the pivots with room for the links.
    let (xr, yr) = scene.workspace_box();
    let p = design.params();
    let reach = p.l1.max(p.l3);
    let x0 = xr[0].min(p.a_x - reach).min(p.b_x - reach);
    let x1 = xr[1].max(p.a_x + reach).max(p.b_x + reach);
    let y0 = yr[0].min(p.a_y - reach).min(p.b_y - reach);
    let y1 = yr[1].max(p.a_y + reach).max(p.b_y + reach);
    let m = 0.05 * (x1 - x0).max(y1 - y0);
    let cam = Ortho2d::fit([x0 - m, x1 + m], [y0 - m, y1 + m], ch.plot, true);
    let s = px_scale(ch.plot);
    let mut panel = Panel::new(ch.plot, cam.clip_from_world(), false);
    let v = |q: [f64; 2]| Vec3::new(q[0] as f32, q[1] as f32, 0.0);
    // Faint workspace bounds.
    let mut bounds = Vec::new();
    for (lines, color, _) in curve_families(scene).into_iter().take(2) {
        let faint = [color[0], color[1], color[2], 70];
        for line in lines {
            let pts: Vec<Vec3> = line.iter().map(|c| v([c.z[0], c.z[1]])).collect();
            bounds.extend(polyline_segments(&pts, 1.5 * s, faint));
        }
    }
    panel.lines(bounds);
    // The path traced by P.
    for path in &scene.paths {
        let pts: Vec<Vec3> = path.configs.iter().map(|c| v([c.z[0], c.z[1]])).collect();
        panel.lines(polyline_segments(
            &pts,
            2.0 * s,
            [path.color[0], path.color[1], path.color[2], 140],
        ));
    }
    let mut labels = Vec::new();
    if let Some(c) = config {
        let extent = cam.x_range[1] - cam.x_range[0];
        let shapes = linkage_shapes(design, &c, 0.08 * extent);
        let w = 6.0 * s;
        panel.lines(
            shapes
                .bars
                .iter()
                .map(|b| seg(v(b.from), v(b.to), b.width * w, b.color))
                .collect(),
        );
        let ellipse: Vec<Vec3> = shapes.ellipse.iter().map(|&q| v(q)).collect();
        panel.lines(polyline_segments(&ellipse, 2.0 * s, palette::ELLIPSE));
        let mut js = Vec::new();
        for joint in &shapes.joints {
            js.push(Splat {
                center: v(joint.at).to_array(),
                radius_px: 6.0 * s,
                color: palette::INK,
            });
            js.push(Splat {
                center: v(joint.at).to_array(),
                radius_px: 4.0 * s,
                color: if joint.ground {
                    palette::GROUND
                } else {
                    palette::PAPER
                },
            });
        }
        js.extend(marker_splats(v(shapes.p), s));
        panel.splats(js);
        labels = shapes.joints.iter().map(|j| (j.name, j.at)).collect();
        labels.push(("P", shapes.p));
        let sg = design.singularities(&c);
        let info = format!(
            "φ = {:.3}  ψ = {:.3}  ACP {:+.3}  BDF {:+.3}  CDF {:+.3}",
            c.phi_rad(),
            c.psi_rad(),
            sg.output_acp,
            sg.output_bdf,
            sg.input_cdf
        );
        canvas.text(
            atlas,
            Layer::Over,
            &info,
            ch.plot.x + 6.0,
            ch.plot.y + 4.0,
            ch.text_px * 0.8,
            Align::Left,
            palette::MUTED,
        );
    } else if scene.draw_linkage {
        canvas.text(
            atlas,
            Layer::Over,
            "no configuration selected",
            ch.plot.x + 0.5 * ch.plot.w,
            ch.plot.y + 0.5 * ch.plot.h,
            ch.text_px,
            Align::Center,
            palette::MUTED,
        );
    }
    canvas.push_panel(panel);
    for (name, q) in labels {
        let px = cam.to_px(q);
        canvas.text(
            atlas,
            Layer::Over,
            name,
            px[0] + 8.0,
            px[1] - ch.text_px * 1.3,
            ch.text_px * 0.9,
            Align::Left,
            palette::INK,
        );
    }
    axes_2d(canvas, atlas, &cam, ch.text_px, ("x", "y"), false);
    cam
}
