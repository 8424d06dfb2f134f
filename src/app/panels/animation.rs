//! The animation panel: play/pause, time and speed, stepping between the output-mode changes
//! along the path, and the joint-trajectory window it opens ([`super::super::trajectory_plot`]).

use super::super::shared::Shared;

/// The animation panel's own state: whether its joint-trajectory window is open.
#[derive(Default)]
pub struct AnimationPanel {
    /// Whether the joint-trajectory window is open.
    pub show_trajectory: bool,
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
        ui.checkbox(&mut self.show_trajectory, "joint trajectories");
        ui.add(
            egui::Slider::new(&mut a.speed, 0.02..=1.0)
                .logarithmic(true)
                .text("speed"),
        );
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

    /// The joint-trajectory window, while open and there is a trajectory.
    pub(in crate::app) fn window(&mut self, ctx: &egui::Context, shared: &Shared) {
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
