//! The animation panel: play/pause, time and speed, and stepping between the output-mode changes along the path.

use super::super::FivebarApp;

impl FivebarApp {
    /// Play, scrub, speed, step between output-mode changes.
    pub(in crate::app) fn animation_panel(&mut self, ui: &mut egui::Ui) {
        if let Some(a) = &mut self.anim {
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
            let changes = a.output_mode_changes(&self.design);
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
    }
}
