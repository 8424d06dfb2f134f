//! The design panel: load a built-in design or a TOML file, the input grid of the picture's
//! sample, edit the ten dimensions, save.

use crate::model::{Design, DesignParams};

use super::super::shared::{MAX_GRID_PER_AXIS, Shared};

/// The design panel's own state: the source typed and the dimensions being edited.
pub struct DesignPanel {
    /// Design file path or built-in name.
    pub source: String,
    params_edit: DesignParams,
    /// The design the edits started from (edits are reset when another design is shown).
    edits_of: String,
}

impl DesignPanel {
    /// The panel for the design `source` names, shown as `design`.
    pub(in crate::app) fn new(source: &str, design: &Design) -> Self {
        Self {
            source: source.to_string(),
            params_edit: *design.params(),
            edits_of: design.name().to_string(),
        }
    }

    /// Design source, dimensions, apply and save.
    pub(in crate::app) fn ui(&mut self, ui: &mut egui::Ui, shared: &mut Shared) {
        if shared.design().name() != self.edits_of {
            self.params_edit = *shared.design().params();
            self.edits_of = shared.design().name().to_string();
        }
        let design_label = ui.label("Design (built-in name or TOML file)");
        ui.horizontal(|ui| {
            ui.add(egui::TextEdit::singleline(&mut self.source).desired_width(200.0))
                .labelled_by(design_label.id);
            if ui.button("Load").clicked() {
                match Design::from_file_or_builtin(&self.source) {
                    Ok(d) => shared.set_design(d),
                    Err(e) => shared.say(format!("design: {e}")),
                }
            }
        });
        ui.horizontal(|ui| {
            let label = ui.label("Input grid per axis");
            let mut view = shared.view;
            let changed = ui
                .add(egui::DragValue::new(&mut view.grid_per_axis).range(2..=MAX_GRID_PER_AXIS))
                .labelled_by(label.id)
                .on_hover_text(
                    "The picture's sample of C before a roadmap is built: an n × n grid of \
                     inputs (φ, ψ), each assemblable pair giving its two configurations",
                )
                .changed();
            if changed && let Err(e) = shared.set_grid_per_axis(view.grid_per_axis) {
                shared.say(format!("grid: {e}"));
            }
            ui.label(format!("{} points", shared.scene.points.len()));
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
                        shared.design().name().trim_end_matches(" (edited)")
                    );
                    match Design::new(name, self.params_edit) {
                        Ok(d) => {
                            self.edits_of = d.name().to_string();
                            shared.set_design(d);
                        }
                        Err(e) => shared.say(format!("dimensions: {e}")),
                    }
                }
                if ui.button("Save as TOML").clicked() {
                    let path = format!("{}.toml", shared.export_stem);
                    match std::fs::write(&path, shared.design().to_toml_string()) {
                        Ok(()) => shared.say(format!("design: wrote {path}")),
                        Err(e) => shared.say(format!("design: cannot write {path}: {e}")),
                    }
                }
            });
        });
    }
}
