//! The export panel: the file stem and the PNG, GIF and path CSV/JSON buttons. The stem is
//! shared (the design panel saves the design TOML under it too).

use super::super::shared::Shared;

/// The export panel (no state of its own).
#[derive(Default)]
pub struct ExportPanel;

impl ExportPanel {
    /// File stem and export buttons.
    pub(in crate::app) fn ui(&mut self, ui: &mut egui::Ui, shared: &mut Shared) {
        let export_label = ui.label("Export (file stem)");
        ui.text_edit_singleline(&mut shared.export_stem)
            .labelled_by(export_label.id);
        ui.horizontal_wrapped(|ui| {
            if ui.button("PNG").clicked() {
                shared.export_png();
            }
            if ui
                .add_enabled(shared.plans.is_some(), egui::Button::new("GIF"))
                .clicked()
            {
                shared.export_gif();
            }
            if ui
                .add_enabled(shared.plans.is_some(), egui::Button::new("path CSV/JSON"))
                .clicked()
            {
                shared.export_path_files();
            }
        });
    }
}
