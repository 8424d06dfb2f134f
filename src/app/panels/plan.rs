//! The plan panel: the picked configurations, start and goal, and the Plan button (with progress and cancel while it runs).

use super::progress_with_cancel;

use super::super::FivebarApp;

impl FivebarApp {
    /// Picks, start and goal, plan.
    pub(in crate::app) fn plan_panel(&mut self, ui: &mut egui::Ui) {
        ui.add(
            egui::Label::new(
                "Pick: click a view. Drag the start or goal marker: in the workspace P moves \
                 (same working mode), on the input square φ, ψ (same branch).",
            )
            .wrap(),
        );
        let picks = self.picks.clone();
        for (k, c) in picks.iter().enumerate() {
            let s = self.design.singularities(c);
            ui.horizontal(|ui| {
                ui.label(format!(
                    "#{} ACP {:+.2} BDF {:+.2}",
                    k + 1,
                    s.output_acp,
                    s.output_bdf
                ));
                if ui.button(format!("start {}", k + 1)).clicked() {
                    self.start = Some(*c);
                }
                if ui.button(format!("goal {}", k + 1)).clicked() {
                    self.goal = Some(*c);
                }
            });
        }
        for (name, c) in [("start", self.start), ("goal", self.goal)] {
            ui.label(match c {
                Some(c) => format!(
                    "{name}: P ({:.3}, {:.3}), φ {:.3}, ψ {:.3}",
                    c.z[0],
                    c.z[1],
                    c.phi_rad(),
                    c.psi_rad()
                ),
                None => format!("{name}: —"),
            });
        }
        let ready = self.start.is_some() && self.goal.is_some() && self.roadmap.is_some();
        if let Some((job, control)) = &self.plan_job {
            progress_with_cancel(ui, job.label.clone(), control, "Cancel plan");
        } else if ui.add_enabled(ready, egui::Button::new("Plan")).clicked() {
            self.start_plan();
        }
    }
}
