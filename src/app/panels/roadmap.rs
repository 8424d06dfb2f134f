//! The roadmap panel: ε and T for builds, build with progress and cancel, the T slider (re-pruning from stored brackets), and the colouring of the points.

use super::progress_with_cancel;
use crate::render::coloring::Coloring;
use crate::render::stages::Stage;

use super::super::FivebarApp;

impl FivebarApp {
    /// ε, T, build, the T slider, colour by.
    pub(in crate::app) fn roadmap_panel(&mut self, ui: &mut egui::Ui) {
        ui.label("Roadmap");
        ui.horizontal(|ui| {
            let l = ui.label("ε");
            ui.add(
                egui::TextEdit::singleline(&mut self.eps_text)
                    .desired_width(70.0)
                    .hint_text("from W"),
            )
            .labelled_by(l.id);
            let l = ui.label("T");
            ui.add(
                egui::TextEdit::singleline(&mut self.threshold_text)
                    .desired_width(70.0)
                    .hint_text("r(ε)"),
            )
            .labelled_by(l.id);
        });
        if let Some(r) = self.roadmap.clone() {
            let max = 1.5 * r.graph.radius;
            let resp = ui.add(
                egui::Slider::new(&mut self.threshold_value, 0.0..=max)
                    .text("T")
                    .max_decimals(4),
            );
            if (resp.drag_stopped() || (resp.changed() && !resp.dragged()))
                && self.threshold_job.is_none()
                && (self.threshold_value - r.threshold).abs() > 1e-12
            {
                self.apply_threshold();
            }
            if let Some((job, control)) = &self.threshold_job {
                progress_with_cancel(ui, job.label.clone(), control, "Cancel");
            }
        }
        if let Some((job, control)) = &self.build {
            let (done, total) = (
                control.done.load(std::sync::atomic::Ordering::Relaxed),
                control.total.load(std::sync::atomic::Ordering::Relaxed),
            );
            let label = format!("{}: {done}/{}", job.label, total.max(1));
            progress_with_cancel(ui, label, control, "Cancel build");
        } else if ui.button("Build roadmap").clicked() {
            self.start_build();
        }
        if self.roadmap.is_some() {
            let label = |s: Option<Stage>| s.map_or("the picture (no stage)", Stage::name);
            let mut chosen = self.stage;
            egui::ComboBox::from_label("method stage")
                .selected_text(label(chosen))
                .show_ui(ui, |ui| {
                    ui.selectable_value(&mut chosen, None, label(None));
                    for s in Stage::ALL {
                        ui.selectable_value(&mut chosen, Some(s), s.name());
                    }
                });
            if chosen != self.stage {
                self.set_stage(chosen);
            }
        }
        ui.horizontal_wrapped(|ui| {
            ui.label("Colour by");
            for (c, name) in [
                (Coloring::WorkingMode, "working mode"),
                (Coloring::Branch, "branch"),
                (Coloring::InputMode, "input mode"),
                (Coloring::OutputMode, "output mode"),
                (Coloring::IoMode, "io mode"),
                (Coloring::Clearance, "clearance"),
            ] {
                let enabled = !c.needs_roadmap() || self.roadmap.is_some();
                if ui
                    .add_enabled(enabled, egui::RadioButton::new(self.coloring == c, name))
                    .clicked()
                {
                    self.coloring = c;
                    self.rebuild_scene();
                }
            }
        });
    }
}
