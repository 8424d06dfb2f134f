//! The joint-trajectory window: φ(t) and ψ(t) (unwrapped), and x(t), y(t), along the planned
//! path ([`crate::roadmap::trajectory`]), with the output singularities crossed marked as
//! vertical lines (ACP blue, BDF green, the curve colours of the views) and the animation's
//! time as a cursor. Drawn with egui's painter (no plot dependency).

use egui::{Color32, Pos2, Rect, Stroke};

use super::overlay::c32;
use crate::render::palette;
use crate::roadmap::trajectory::{OutputSingularity, Trajectory};

/// The colours of the two curves of each plot.
const FIRST: Color32 = Color32::from_rgb(200, 80, 20);
const SECOND: Color32 = Color32::from_rgb(40, 90, 200);

/// The window for trajectory `tr` with the animation's time `cursor`; `open` is cleared when
/// the user closes it.
pub(super) fn trajectory_window(
    ctx: &egui::Context,
    tr: &Trajectory,
    cursor: Option<f64>,
    open: &mut bool,
) {
    egui::Window::new("Joint trajectories")
        .open(open)
        .default_size([560.0, 380.0])
        .default_pos([320.0, 420.0])
        .show(ctx, |ui| {
            ui.label(format!(
                "length {:.4} in R⁶, {} samples, {} output singularities crossed \
                 (ACP blue, BDF green)",
                tr.length(),
                tr.samples.len(),
                tr.crossings.len()
            ));
            let plot = |ui: &mut egui::Ui,
                        title: &str,
                        names: [&str; 2],
                        get: &dyn Fn(usize) -> [f64; 2]| {
                ui.label(title);
                let (rect, _) = ui.allocate_exact_size(
                    egui::vec2(ui.available_width().max(200.0), 140.0),
                    egui::Sense::hover(),
                );
                draw_plot(ui.painter_at(rect), rect, tr, names, get, cursor);
            };
            plot(ui, "inputs (rad, unwrapped)", ["φ", "ψ"], &|k| {
                [tr.samples[k].phi_rad, tr.samples[k].psi_rad]
            });
            plot(ui, "end effector (base frame)", ["x", "y"], &|k| {
                [tr.samples[k].x, tr.samples[k].y]
            });
        });
}

/// One plot: two curves against t, the crossings, the cursor, the range labels.
fn draw_plot(
    painter: egui::Painter,
    rect: Rect,
    tr: &Trajectory,
    names: [&str; 2],
    get: &dyn Fn(usize) -> [f64; 2],
    cursor: Option<f64>,
) {
    painter.rect_filled(rect, 2.0, Color32::WHITE);
    let n = tr.samples.len();
    if n < 2 {
        return;
    }
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for k in 0..n {
        for v in get(k) {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    let pad = 0.05 * (hi - lo).max(1e-9);
    let (lo, hi) = (lo - pad, hi + pad);
    let inner = rect.shrink2(egui::vec2(36.0, 8.0));
    let at = |t: f64, v: f64| {
        Pos2::new(
            inner.left() + inner.width() * t as f32,
            inner.bottom() - inner.height() * ((v - lo) / (hi - lo)) as f32,
        )
    };
    let total = tr.length().max(f64::MIN_POSITIVE);
    for c in &tr.crossings {
        let color = match c.which {
            OutputSingularity::Acp => c32(palette::OUTPUT_ACP),
            OutputSingularity::Bdf => c32(palette::OUTPUT_BDF),
        };
        let x = at(c.s / total, lo).x;
        painter.line_segment(
            [Pos2::new(x, inner.top()), Pos2::new(x, inner.bottom())],
            Stroke::new(1.5, color),
        );
    }
    for (i, color) in [FIRST, SECOND].into_iter().enumerate() {
        let pts: Vec<Pos2> = (0..n).map(|k| at(tr.samples[k].t, get(k)[i])).collect();
        painter.add(egui::Shape::line(pts, Stroke::new(1.8, color)));
        painter.text(
            inner.left_top() + egui::vec2(6.0 + 18.0 * i as f32, 2.0),
            egui::Align2::LEFT_TOP,
            names[i],
            egui::FontId::proportional(12.0),
            color,
        );
    }
    if let Some(t) = cursor {
        let x = at(t, lo).x;
        painter.line_segment(
            [Pos2::new(x, inner.top()), Pos2::new(x, inner.bottom())],
            Stroke::new(1.0, Color32::BLACK),
        );
    }
    for (v, anchor) in [
        (hi, egui::Align2::RIGHT_TOP),
        (lo, egui::Align2::RIGHT_BOTTOM),
    ] {
        painter.text(
            Pos2::new(inner.left() - 4.0, at(0.0, v).y),
            anchor,
            format!("{v:.2}"),
            egui::FontId::monospace(10.0),
            Color32::DARK_GRAY,
        );
    }
    painter.rect_stroke(
        rect,
        2.0,
        Stroke::new(1.0, Color32::GRAY),
        egui::StrokeKind::Inside,
    );
}
