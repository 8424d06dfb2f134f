//! The animation panel: play/pause, time and speed (or real time along the timed switch,
//! slowed by a factor), stepping between the output-mode changes along the path, and the
//! windows it opens: the joint trajectories ([`super::super::trajectory_plot`]) and the timed
//! switch ([`super::super::time_plot`]).

use super::super::shared::Shared;

/// The animation panel's own state: whether its windows are open.
#[derive(Default)]
pub struct AnimationPanel {
    /// Whether the joint-trajectory window is open.
    pub show_trajectory: bool,
    /// Whether the timed-switch window (q, q̇, τ against time) is open.
    pub show_timing: bool,
}

impl AnimationPanel {
    /// Play, scrub, speed, step between output-mode changes.
    pub(in crate::app) fn ui(&mut self, ui: &mut egui::Ui, shared: &mut Shared) {
        let design = shared.design().clone();
        let Some(a) = &mut shared.anim else {
            return;
        };
        ui.separator();
        ui.label("Animation");
        ui.horizontal(|ui| {
            if ui
                .button(if a.playing { "Pause" } else { "Play" })
                .clicked()
            {
                if a.t >= 1.0 {
                    a.t = 0.0;
                }
                a.playing = !a.playing;
            }
            ui.add(egui::Slider::new(&mut a.t, 0.0..=1.0).text("t"));
        });
        ui.horizontal(|ui| {
            ui.checkbox(&mut self.show_trajectory, "joint trajectories");
            ui.add_enabled(
                a.timing.is_some(),
                egui::Checkbox::new(&mut self.show_timing, "timed switch"),
            );
        });
        let timed = a.timing.clone();
        ui.add_enabled_ui(timed.is_some(), |ui| {
            if ui
                .checkbox(&mut a.real_time, "real time (the timed switch)")
                .changed()
            {
                a.clock_s = a.clock_at_fraction().unwrap_or(0.0);
            }
        });
        let real = a.real_time && timed.is_some();
        ui.add(
            egui::Slider::new(&mut a.speed, 0.02..=1.0)
                .logarithmic(true)
                .text(if real { "× real time" } else { "speed" }),
        );
        if let (true, Some(t)) = (real, &timed) {
            ui.label(format!("t = {:.3} of {:.3} s", a.clock_s, t.duration_s));
        }
        let changes = a.output_mode_changes(&design);
        ui.horizontal(|ui| {
            ui.label(format!("{} output-mode changes", changes.len()));
            if ui.button("◀").clicked()
                && let Some(t) = changes.iter().rev().find(|&&t| t < a.t - 1e-9)
            {
                a.t = *t;
            }
            if ui.button("▶").clicked()
                && let Some(t) = changes.iter().find(|&&t| t > a.t + 1e-9)
            {
                a.t = *t;
            }
        });
    }

    /// The joint-trajectory and timed-switch windows, while open and there is something.
    pub(in crate::app) fn window(&mut self, ctx: &egui::Context, shared: &Shared) {
        if self.show_timing
            && let Some(a) = &shared.anim
            && let Some(t) = &a.timing
        {
            let clock = a.clock_at_fraction();
            super::super::time_plot::time_window(ctx, t, clock, &mut self.show_timing);
        }
        if self.show_trajectory
            && let Some(tr) = &shared.trajectory
        {
            let cursor = shared.anim.as_ref().map(|a| a.t);
            super::super::trajectory_plot::trajectory_window(
                ctx,
                tr,
                cursor,
                &mut self.show_trajectory,
            );
        }
    }
}
