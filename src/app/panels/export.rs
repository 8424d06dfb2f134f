//! The export panel: the file stem and the PNG, GIF and path CSV/JSON buttons.

use super::super::FivebarApp;

impl FivebarApp {
    /// File stem and export buttons.
    pub(in crate::app) fn export_panel(&mut self, ui: &mut egui::Ui) {
        let export_label = ui.label("Export (file stem)");
        ui.text_edit_singleline(&mut self.export_path)
            .labelled_by(export_label.id);
        ui.horizontal_wrapped(|ui| {
            if ui.button("PNG").clicked() {
                self.export_png();
            }
            if ui
                .add_enabled(self.plans.is_some(), egui::Button::new("GIF"))
                .clicked()
            {
                self.export_gif();
            }
            if ui
                .add_enabled(self.plans.is_some(), egui::Button::new("path CSV/JSON"))
                .clicked()
            {
                self.export_path_files();
            }
        });
    }
}
