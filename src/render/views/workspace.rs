//! The workspace view: P = (x, y) in the base frame, its bounds, paths and velocity
//! ellipses.

use glam::Vec3;

use super::super::camera::Ortho2d;
use super::super::canvas::{Canvas, Panel, Rect};
use super::super::font::FontAtlas;
use super::super::palette;
use super::axes::*;
use super::scene::*;
use super::strokes::*;
use crate::model::Config;

pub(super) fn workspace_camera(scene: &Scene, plot: Rect) -> Ortho2d {
    let (xr, yr) = scene.workspace_box();
    let mx = 0.06 * (xr[1] - xr[0]).max(yr[1] - yr[0]);
    Ortho2d::fit(
        [xr[0] - mx, xr[1] + mx],
        [yr[0] - mx, yr[1] + mx],
        plot,
        true,
    )
}

/// The workspace (x, y) view.
pub fn draw_workspace(
    canvas: &mut Canvas,
    atlas: &FontAtlas,
    scene: &Scene,
    rect: Rect,
) -> Ortho2d {
    let ch = chrome(canvas, atlas, rect, "workspace: end effector P", true);
    let cam = workspace_camera(scene, ch.plot);
    let s = px_scale(ch.plot);
    let mut panel = Panel::new(ch.plot, cam.clip_from_world(), false);
    let xy = |z: &[f64; 6]| Vec3::new(z[0] as f32, z[1] as f32, 0.0);
    panel.lines(edge_segments(scene, s, xy, |_| Vec::new()));
    panel.splats(point_splats(scene, s, xy));
    for (lines, color, _) in curve_families(scene) {
        let mut segs = Vec::new();
        for line in lines {
            let pts: Vec<Vec3> = line.iter().map(|c| xy(&c.z)).collect();
            segs.extend(polyline_segments(&pts, 2.0 * s, color));
        }
        panel.lines(segs);
    }
    let extent = cam.x_range[1] - cam.x_range[0];
    for path in &scene.paths {
        let pts: Vec<Vec3> = path.configs.iter().map(|c| xy(&c.z)).collect();
        let mut segs = polyline_segments(&pts, 4.0 * s, path.color);
        if path.point_colors.len() == path.configs.len() {
            for (seg, color) in segs.iter_mut().zip(&path.point_colors) {
                seg.color = *color;
            }
        }
        panel.lines(segs);
        if path.ellipses && path.configs.len() >= 2 {
            let every = (path.configs.len() / 8).max(1);
            let picked: Vec<Config> = path.configs.iter().step_by(every).copied().collect();
            let (segs, _) = ellipses(
                &scene.design,
                &picked,
                0.035 * extent,
                1.5 * s,
                [120, 60, 160, 255],
            );
            panel.lines(segs);
        }
    }
    if let Some(m) = &scene.marker {
        let (segs, _) = ellipses(
            &scene.design,
            &[*m],
            0.06 * extent,
            2.0 * s,
            palette::ELLIPSE,
        );
        panel.lines(segs);
        panel.splats(marker_splats(xy(&m.z), s));
    }
    canvas.push_panel(panel);
    axes_2d(canvas, atlas, &cam, ch.text_px, ("x", "y"), false);
    cam
}
