//! The timed-switch window: the inputs q(t), their rates q̇(t) and the motor torques τ(t) of
//! the time-optimal switch ([`crate::roadmap::timing`]) against time, with the motors' limits
//! drawn as dashed lines, the output singularities crossed as vertical lines (ACP blue, BDF
//! green) and the animation's clock as a cursor. Drawn with egui's painter.

use egui::{Color32, Pos2, Rect, Stroke};

use super::overlay::c32;
use super::trajectory_plot::{FIRST, SECOND, plot_curves, plot_frame};
use crate::dynamics::TimedSample;
use crate::render::palette;
use crate::roadmap::timing::TimedPlan;

const LIMIT: Color32 = Color32::from_rgb(150, 20, 20);

/// The window for `timed`, the cursor at `clock_s`; `open` is cleared when closed.
pub(super) fn time_window(
    ctx: &egui::Context,
    timed: &TimedPlan,
    clock_s: Option<f64>,
    open: &mut bool,
) {
    egui::Window::new("Timed switch")
        .open(open)
        .default_size([560.0, 480.0])
        .default_pos([340.0, 360.0])
        .show(ctx, |ui| {
            let l = &timed.model.limits;
            ui.label(format!(
                "switch {:.4} s rest to rest; peak torques {:.3} / {:.3} N·m of {:.2} / {:.2}; \
                 limits: speed {:.1} rad/s, acceleration {:.0} rad/s²",
                timed.duration_s,
                timed.peak_torque[0],
                timed.peak_torque[1],
                l.max_torque[0],
                l.max_torque[1],
                l.max_speed[0],
                l.max_acceleration[0],
            ));
            let s = &timed.samples;
            let crossings = mode_changes(s);
            let plot = |ui: &mut egui::Ui,
                        title: &str,
                        names: [&str; 2],
                        limit: Option<[f64; 2]>,
                        get: &dyn Fn(&TimedSample) -> [f64; 2]| {
                ui.label(title);
                let (rect, _) = ui.allocate_exact_size(
                    egui::vec2(ui.available_width().max(200.0), 110.0),
                    egui::Sense::hover(),
                );
                draw(
                    ui.painter_at(rect),
                    rect,
                    s,
                    timed.duration_s,
                    names,
                    limit,
                    get,
                    &crossings,
                    clock_s,
                );
            };
            plot(ui, "inputs (rad)", ["φ", "ψ"], None, &|p| p.q);
            plot(
                ui,
                "input rates (rad/s)",
                ["φ̇", "ψ̇"],
                Some(l.max_speed),
                &|p| p.qd,
            );
            plot(
                ui,
                "motor torques (N·m)",
                ["τφ", "τψ"],
                Some(l.max_torque),
                &|p| p.tau,
            );
        });
}

/// Times at which the working mode changes, and which sign.
fn mode_changes(s: &[TimedSample]) -> Vec<(f64, bool)> {
    s.windows(2)
        .flat_map(|w| {
            let (a, b) = (w[0].working_mode, w[1].working_mode);
            [(a.left != b.left, true), (a.right != b.right, false)]
                .into_iter()
                .filter(|(changed, _)| *changed)
                .map(move |(_, acp)| (w[1].t, acp))
        })
        .collect()
}

#[allow(clippy::too_many_arguments)]
fn draw(
    painter: egui::Painter,
    rect: Rect,
    s: &[TimedSample],
    duration: f64,
    names: [&str; 2],
    limit: Option<[f64; 2]>,
    get: &dyn Fn(&TimedSample) -> [f64; 2],
    crossings: &[(f64, bool)],
    cursor: Option<f64>,
) {
    painter.rect_filled(rect, 2.0, Color32::WHITE);
    if s.len() < 2 {
        return;
    }
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for p in s {
        for v in get(p) {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    if let Some(l) = limit {
        let m = l[0].max(l[1]);
        lo = lo.min(-m);
        hi = hi.max(m);
    }
    let pad = 0.05 * (hi - lo).max(1e-9);
    let (lo, hi) = (lo - pad, hi + pad);
    let inner = rect.shrink2(egui::vec2(38.0, 8.0));
    let at = |t: f64, v: f64| {
        Pos2::new(
            inner.left() + inner.width() * (t / duration.max(1e-12)) as f32,
            inner.bottom() - inner.height() * ((v - lo) / (hi - lo)) as f32,
        )
    };
    for &(t, acp) in crossings {
        let color = c32(if acp {
            palette::OUTPUT_ACP
        } else {
            palette::OUTPUT_BDF
        });
        let x = at(t, lo).x;
        painter.line_segment(
            [Pos2::new(x, inner.top()), Pos2::new(x, inner.bottom())],
            Stroke::new(1.5, color),
        );
    }
    if let Some(l) = limit {
        for (i, color) in [FIRST, SECOND].into_iter().enumerate() {
            for sign in [1.0, -1.0] {
                let y = at(0.0, sign * l[i]).y;
                painter.add(egui::Shape::dashed_line(
                    &[Pos2::new(inner.left(), y), Pos2::new(inner.right(), y)],
                    Stroke::new(1.0, if l[0] == l[1] { LIMIT } else { color }),
                    6.0,
                    4.0,
                ));
            }
        }
    }
    let curves = [0, 1].map(|i| s.iter().map(|p| at(p.t, get(p)[i])).collect());
    plot_curves(&painter, inner, curves, names, 1.6, 24.0);
    let cursor_x = cursor.map(|t| at(t, lo).x);
    painter.text(
        inner.right_bottom(),
        egui::Align2::RIGHT_BOTTOM,
        format!("{duration:.3} s"),
        egui::FontId::monospace(10.0),
        Color32::DARK_GRAY,
    );
    plot_frame(
        &painter,
        rect,
        inner,
        cursor_x,
        [(lo, at(0.0, lo).y), (hi, at(0.0, hi).y)],
    );
}
