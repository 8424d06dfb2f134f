//! The roadmap panel: ε and T for builds, build with progress and cancel, the T slider
//! (re-pruning from stored brackets), the method stage shown, and the colouring of the points.

use super::progress_with_cancel;
use crate::render::coloring::Coloring;
use crate::render::stages::Stage;

use super::super::shared::Shared;

/// The roadmap panel's own state: the fields for the next build and the T slider.
#[derive(Default)]
pub struct RoadmapPanel {
    /// ε for builds ("" = from W).
    pub eps_text: String,
    /// T for builds ("" = r(ε)).
    pub threshold_text: String,
    /// The T slider's value.
    pub threshold_value: f64,
    /// The roadmap threshold the slider was last set from (a new roadmap resets it).
    slider_of: Option<f64>,
}

impl RoadmapPanel {
    /// ε, T, build, the T slider, stage, colour by.
    pub(in crate::app) fn ui(&mut self, ui: &mut egui::Ui, shared: &mut Shared) {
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
        if let Some(r) = shared.roadmap.clone() {
            if self.slider_of != Some(r.threshold()) {
                self.threshold_value = r.threshold();
                self.slider_of = Some(r.threshold());
            }
            let max = 1.5 * r.graph().radius;
            let resp = ui.add(
                egui::Slider::new(&mut self.threshold_value, 0.0..=max)
                    .text("T")
                    .max_decimals(4),
            );
            if (resp.drag_stopped() || (resp.changed() && !resp.dragged()))
                && shared.jobs.threshold.is_none()
                && (self.threshold_value - r.threshold()).abs() > 1e-12
            {
                shared.apply_threshold(self.threshold_value);
            }
            if let Some((job, control)) = &shared.jobs.threshold {
                progress_with_cancel(ui, job.label.clone(), control, "Cancel");
            }
        }
        if let Some((job, control)) = &shared.jobs.build {
            let (done, total) = (
                control.done.load(std::sync::atomic::Ordering::Relaxed),
                control.total.load(std::sync::atomic::Ordering::Relaxed),
            );
            let label = format!("{}: {done}/{}", job.label, total.max(1));
            progress_with_cancel(ui, label, control, "Cancel build");
        } else if ui.button("Build roadmap").clicked() {
            shared.start_build(&self.eps_text, &self.threshold_text);
        }
        let mut view = shared.view;
        if shared.roadmap.is_some() {
            let label = |s: Option<Stage>| s.map_or("the picture (no stage)", Stage::name);
            egui::ComboBox::from_label("method stage")
                .selected_text(label(view.stage))
                .show_ui(ui, |ui| {
                    ui.selectable_value(&mut view.stage, None, label(None));
                    for s in Stage::ALL {
                        ui.selectable_value(&mut view.stage, Some(s), s.name());
                    }
                });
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
                let enabled = !c.needs_roadmap() || shared.roadmap.is_some();
                if ui
                    .add_enabled(enabled, egui::RadioButton::new(view.coloring == c, name))
                    .clicked()
                {
                    view.coloring = c;
                }
            }
        });
        shared.set_view(view);
    }
}
