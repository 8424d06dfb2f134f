//! What egui paints over the rendered picture, through the same cameras ([`Layout`]): the
//! markers of a configuration in every view and the linkage with its velocity ellipse in the
//! mechanism view (the shapes come from [`crate::render::linkage`], shared with the
//! offscreen renderer), and beside it the force ellipse {f : |J_Pᵀf| ≤ 1 N·m} of the motors'
//! dynamics ([`crate::dynamics::Dynamics::force_ellipse`], orange, drawn at the velocity
//! ellipse's size: its major axis lies along the velocity ellipse's minor one; unbounded at
//! an output singularity, drawn there as a line along the direction the leg holds by itself).

use egui::{Color32, Pos2, Stroke};

use super::shared::Shared;
use crate::model::Config;
use crate::render::camera::project;
use crate::render::linkage::linkage_shapes;
use crate::render::palette;
use crate::render::views::Layout;

/// An egui colour from one of the renderer's sRGB bytes.
pub(super) fn c32(c: crate::render::Rgba) -> Color32 {
    Color32::from_rgba_unmultiplied(c[0], c[1], c[2], c[3])
}

/// The markers of `c` in every view of layout `l`.
pub(super) fn paint_marker(
    l: &Layout,
    shared: &Shared,
    painter: &egui::Painter,
    to_screen: &dyn Fn([f32; 2]) -> Pos2,
    c: &Config,
    color: Color32,
    r: f32,
) {
    let mut at = Vec::new();
    if let Some(cam) = l.workspace {
        at.push(cam.to_px([c.z[0], c.z[1]]));
    }
    if let Some(cam) = l.input {
        at.push(cam.to_px([c.phi_rad(), c.psi_rad()]));
    }
    if let Some(rect) = l.manifold {
        let clip = shared.scene.orbit.clip_from_world(rect.w / rect.h);
        if let Some(q) = project(clip, rect, shared.scene.manifold_world(&c.z)) {
            at.push(q);
        }
    }
    if let Some(cam) = l.mechanism {
        at.push(cam.to_px(shared.design().joints(c).p));
    }
    for q in at {
        painter.circle(to_screen(q), r, color, Stroke::new(1.5, Color32::BLACK));
    }
}

/// The linkage of `c` in the mechanism view of layout `l`, from the shapes the renderer
/// draws ([`linkage_shapes`]); `ghost` draws it faint (picked but not chosen).
pub(super) fn paint_linkage(
    l: &Layout,
    shared: &Shared,
    painter: &egui::Painter,
    to_screen: &dyn Fn([f32; 2]) -> Pos2,
    c: &Config,
    ghost: bool,
) {
    let Some(cam) = l.mechanism else {
        return;
    };
    let shade = |rgba: crate::render::Rgba| {
        let col = c32(rgba);
        if ghost { col.gamma_multiply(0.35) } else { col }
    };
    let p = |q: [f64; 2]| to_screen(cam.to_px(q));
    let extent = cam.x_range[1] - cam.x_range[0];
    let shapes = linkage_shapes(shared.design(), c, 0.08 * extent);
    let w = 4.0;
    for bar in &shapes.bars {
        painter.line_segment(
            [p(bar.from), p(bar.to)],
            Stroke::new(bar.width * w, shade(bar.color)),
        );
    }
    for joint in &shapes.joints {
        let fill = if joint.ground {
            palette::GROUND
        } else {
            palette::PAPER
        };
        painter.circle(
            p(joint.at),
            4.0,
            shade(fill),
            Stroke::new(1.5, shade(palette::INK)),
        );
    }
    if !shapes.ellipse.is_empty() {
        let pts: Vec<Pos2> = shapes.ellipse.iter().map(|&q| p(q)).collect();
        painter.add(egui::Shape::line(
            pts,
            Stroke::new(2.0, shade(palette::ELLIPSE)),
        ));
    }
    if let Ok(pose) = shared.dynamics().pose(c) {
        let fe = shared.dynamics().force_ellipse(&pose);
        let size = 0.08 * extent;
        let color = if ghost {
            FORCE_ELLIPSE.gamma_multiply(0.35)
        } else {
            FORCE_ELLIPSE
        };
        let stroke = Stroke::new(1.6, color);
        match fe.semi_major {
            Some(major) if major.is_finite() && major > 0.0 => {
                let pts: Vec<Pos2> = crate::render::linkage::ellipse_polyline(
                    shapes.p,
                    size,
                    size * fe.semi_minor / major,
                    fe.major_axis_angle_rad,
                    48,
                )
                .into_iter()
                .map(p)
                .collect();
                painter.add(egui::Shape::dashed_line(&pts, stroke, 5.0, 3.0));
            }
            _ => {
                let (c, s) = (fe.major_axis_angle_rad.cos(), fe.major_axis_angle_rad.sin());
                let end = |k: f64| [shapes.p[0] + k * size * c, shapes.p[1] + k * size * s];
                painter.line_segment([p(end(-1.5)), p(end(1.5))], stroke);
            }
        }
    }
}

/// The force ellipse's colour (the velocity ellipse's is the renderer's).
pub(super) const FORCE_ELLIPSE: Color32 = Color32::from_rgb(225, 120, 10);
