//! The input view: (φ, ψ) on the torus cut open to (−π, π]², the input singularities
//! and paths.

use glam::Vec3;

use super::super::camera::Ortho2d;
use super::super::canvas::{Canvas, Layer, Panel, Rect};
use super::super::font::FontAtlas;
use super::axes::*;
use super::scene::*;
use super::strokes::*;
use crate::model::Config;

/// The input space (φ, ψ) view.
pub fn draw_input(canvas: &mut Canvas, atlas: &FontAtlas, scene: &Scene, rect: Rect) -> Ortho2d {
    let ch = chrome(canvas, atlas, rect, "input space (φ, ψ)", true);
    let pi = std::f64::consts::PI;
    let cam = Ortho2d::fit([-pi, pi], [-pi, pi], ch.plot, true);
    let s = px_scale(ch.plot);
    // Regions: where the dyad C-F-D cannot close, shaded (run-length merged cells).
    let n = 180usize;
    let p = *scene.design.params();
    let (dmin, dmax) = ((p.l2 - p.l4).abs(), p.l2 + p.l4);
    let cell = std::f64::consts::TAU / n as f64;
    for j in 0..n {
        let psi = -pi + (j as f64 + 0.5) * cell;
        let mut run_start: Option<usize> = None;
        for i in 0..=n {
            let infeasible = i < n && {
                let phi = -pi + (i as f64 + 0.5) * cell;
                // Canonical: C = l1 e(φ_c), D = B + l3 e(ψ_c); |CD| decides assembly.
                let fr = scene.design.frame();
                let (phc, psc) = (fr.angle_to_canonical(phi), fr.angle_to_canonical(psi));
                let cx = p.l1 * phc.cos();
                let cy = p.l1 * phc.sin();
                let dx = scene.design.ground_length() + p.l3 * psc.cos();
                let dy = p.l3 * psc.sin();
                let d = (dx - cx).hypot(dy - cy);
                d > dmax || d < dmin
            };
            match (infeasible, run_start) {
                (true, None) => run_start = Some(i),
                (false, Some(st)) => {
                    let a = cam.to_px([-pi + st as f64 * cell, psi + 0.5 * cell]);
                    let b = cam.to_px([-pi + i as f64 * cell, psi - 0.5 * cell]);
                    canvas.rect(
                        Layer::Under,
                        Rect::new(a[0], a[1], b[0] - a[0] + 0.5, b[1] - a[1] + 0.5),
                        [225, 226, 232, 255],
                    );
                    run_start = None;
                }
                _ => {}
            }
        }
    }
    let mut panel = Panel::new(ch.plot, cam.clip_from_world(), false);
    let pp = |z: &[f64; 6]| {
        let a = phi_psi(z);
        Vec3::new(a[0] as f32, a[1] as f32, 0.0)
    };
    panel.lines(edge_segments(scene, s, pp, |z| phi_psi(z).to_vec()));
    panel.splats(point_splats(scene, s, pp));
    let angles = |c: &Config| phi_psi(&c.z).to_vec();
    for (lines, color, _) in curve_families(scene) {
        let mut segs = Vec::new();
        for line in lines {
            for piece in split_at_wraps(line, angles) {
                let pts: Vec<Vec3> = piece.iter().map(|c| pp(&c.z)).collect();
                segs.extend(polyline_segments(&pts, 2.0 * s, color));
            }
        }
        panel.lines(segs);
    }
    for path in &scene.paths {
        let mut segs = Vec::new();
        for piece in split_at_wraps(&path.configs, angles) {
            let pts: Vec<Vec3> = piece.iter().map(|c| pp(&c.z)).collect();
            segs.extend(polyline_segments(&pts, 4.0 * s, path.color));
        }
        panel.lines(segs);
    }
    if let Some(m) = &scene.marker {
        panel.splats(marker_splats(pp(&m.z), s));
    }
    canvas.push_panel(panel);
    axes_2d(canvas, atlas, &cam, ch.text_px, ("φ", "ψ"), true);
    cam
}
