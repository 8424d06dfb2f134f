//! The design panel: load a built-in design or a TOML file, the input grid of the picture's
//! sample, edit the ten dimensions, save.

use crate::model::Design;

use super::super::FivebarApp;

impl FivebarApp {
    /// Design source, dimensions, apply and save.
    pub(in crate::app) fn design_panel(&mut self, ui: &mut egui::Ui) {
        let design_label = ui.label("Design (built-in name or TOML file)");
        ui.horizontal(|ui| {
            ui.add(egui::TextEdit::singleline(&mut self.design_source).desired_width(200.0))
                .labelled_by(design_label.id);
            if ui.button("Load").clicked() {
                let src = self.design_source.clone();
                let loaded = if std::path::Path::new(&src).exists() || src.ends_with(".toml") {
                    Design::load(std::path::Path::new(&src))
                } else {
                    Design::builtin(&src)
                };
                match loaded {
                    Ok(d) => self.set_design(d),
                    Err(e) => self.say(format!("design: {e}")),
                }
            }
        });
        ui.horizontal(|ui| {
            let label = ui.label("Input grid per axis");
            let mut n = self.grid_per_axis;
            let changed = ui
                .add(egui::DragValue::new(&mut n).range(2..=super::super::MAX_GRID_PER_AXIS))
                .labelled_by(label.id)
                .on_hover_text(
                    "The picture's sample of C before a roadmap is built: an n × n grid of \
                     inputs (φ, ψ), each assemblable pair giving its two configurations",
                )
                .changed();
            if changed && let Err(e) = self.set_grid_per_axis(n) {
                self.say(format!("grid: {e}"));
            }
            ui.label(format!("{} points", self.scene.points.len()));
        });
        egui::CollapsingHeader::new("Dimensions").show(ui, |ui| {
            let p = &mut self.params_edit;
            for (name, v) in [
                ("a_x", &mut p.a_x),
                ("a_y", &mut p.a_y),
                ("b_x", &mut p.b_x),
                ("b_y", &mut p.b_y),
                ("l1", &mut p.l1),
                ("l2", &mut p.l2),
                ("l3", &mut p.l3),
                ("l4", &mut p.l4),
                ("p", &mut p.p),
                ("q", &mut p.q),
            ] {
                ui.horizontal(|ui| {
                    ui.label(name);
                    ui.add(egui::DragValue::new(v).speed(0.01));
                });
            }
            ui.horizontal(|ui| {
                if ui.button("Apply").clicked() {
                    let name = format!(
                        "{} (edited)",
                        self.design.name().trim_end_matches(" (edited)")
                    );
                    match Design::new(name, self.params_edit) {
                        Ok(d) => self.set_design(d),
                        Err(e) => self.say(format!("dimensions: {e}")),
                    }
                }
                if ui.button("Save as TOML").clicked() {
                    let path = format!("{}.toml", self.export_path);
                    match std::fs::write(&path, self.design.to_toml_string()) {
                        Ok(()) => self.say(format!("design: wrote {path}")),
                        Err(e) => self.say(format!("design: cannot write {path}: {e}")),
                    }
                }
            });
        });
    }
}
