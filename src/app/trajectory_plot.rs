//! The joint-trajectory window: φ(t) and ψ(t) (unwrapped), and x(t), y(t), along the planned
//! path ([`crate::roadmap::trajectory`]), with the output singularities crossed marked as
//! vertical lines (ACP blue, BDF green, the curve colours of the views) and the animation's
//! time as a cursor. Drawn with egui's painter (no plot dependency).

use egui::{Color32, Pos2, Rect, Stroke};

use super::overlay::c32;
use crate::render::palette;
use crate::roadmap::trajectory::{OutputSingularity, Trajectory};

/// The colours of the two curves of each plot.
pub(super) const FIRST: Color32 = Color32::from_rgb(200, 80, 20);
pub(super) const SECOND: Color32 = Color32::from_rgb(40, 90, 200);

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
    let curves = [0, 1].map(|i| (0..n).map(|k| at(tr.samples[k].t, get(k)[i])).collect());
    plot_curves(&painter, inner, curves, names, 1.8, 18.0);
    let cursor_x = cursor.map(|t| at(t, lo).x);
    plot_frame(
        &painter,
        rect,
        inner,
        cursor_x,
        [(lo, at(0.0, lo).y), (hi, at(0.0, hi).y)],
    );
}

/// The two curves of a plot, in [`FIRST`] and [`SECOND`], named at the top left (shared by
/// the joint-trajectory and the timed-switch windows).
pub(super) fn plot_curves(
    painter: &egui::Painter,
    inner: Rect,
    curves: [Vec<Pos2>; 2],
    names: [&str; 2],
    width: f32,
    name_spacing: f32,
) {
    for (i, (pts, color)) in curves.into_iter().zip([FIRST, SECOND]).enumerate() {
        painter.add(egui::Shape::line(pts, Stroke::new(width, color)));
        painter.text(
            inner.left_top() + egui::vec2(6.0 + name_spacing * i as f32, 2.0),
            egui::Align2::LEFT_TOP,
            names[i],
            egui::FontId::proportional(12.0),
            color,
        );
    }
}

/// A plot's cursor (at screen x `cursor_x`), its two range labels (value, screen y) and its
/// frame.
pub(super) fn plot_frame(
    painter: &egui::Painter,
    rect: Rect,
    inner: Rect,
    cursor_x: Option<f32>,
    range: [(f64, f32); 2],
) {
    if let Some(x) = cursor_x {
        painter.line_segment(
            [Pos2::new(x, inner.top()), Pos2::new(x, inner.bottom())],
            Stroke::new(1.0, Color32::BLACK),
        );
    }
    for ((v, y), anchor) in range
        .into_iter()
        .zip([egui::Align2::RIGHT_BOTTOM, egui::Align2::RIGHT_TOP])
    {
        painter.text(
            Pos2::new(inner.left() - 4.0, y),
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
