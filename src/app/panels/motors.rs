//! The motors panel: the limits the plans are timed under (speed, acceleration, torque), the
//! payload at P and gravity, over the design's mass model (its `[dynamics]` table or the
//! documented defaults, `docs/dynamics.md`). Apply sets them and the shown plans are timed
//! again on a worker; a bad value is named and nothing changes.

use super::super::shared::Shared;
use crate::dynamics::MassModel;

/// The motors panel's own state: the fields as typed, and the last error.
#[derive(Default)]
pub struct MotorsPanel {
    /// Fields: speed, acceleration, torque limits, payload (empty: as the model has it).
    pub fields: [String; 4],
    /// Gravity along −y of the base frame (9.81 m/s²) instead of none.
    pub gravity: bool,
    /// Why the last Apply was refused.
    pub error: Option<String>,
}

const NAMES: [(&str, &str); 4] = [
    ("max speed", "rad/s"),
    ("max acceleration", "rad/s²"),
    ("max torque", "N·m"),
    ("payload", "kg"),
];

impl MotorsPanel {
    /// The fields and Apply.
    pub(in crate::app) fn ui(&mut self, ui: &mut egui::Ui, shared: &mut Shared) {
        ui.label("Motors (timing the plans)");
        let model = *shared.dynamics().model();
        let now = [
            model.limits.max_speed[0],
            model.limits.max_acceleration[0],
            model.limits.max_torque[0],
            model.payload_kg,
        ];
        if let Err(e) = MassModel::of_design(shared.design()) {
            ui.colored_label(
                egui::Color32::DARK_RED,
                format!("the design's [dynamics] table: {e}; the defaults are used"),
            );
        }
        egui::Grid::new("motors").num_columns(3).show(ui, |ui| {
            for (k, (name, unit)) in NAMES.iter().enumerate() {
                ui.label(*name);
                ui.add(
                    egui::TextEdit::singleline(&mut self.fields[k])
                        .hint_text(format!("{}", now[k]))
                        .desired_width(80.0),
                );
                ui.label(*unit);
                ui.end_row();
            }
        });
        ui.checkbox(&mut self.gravity, "gravity (−y, 9.81 m/s²)");
        if ui.button("Apply motors").clicked() {
            match self.model(model) {
                Ok(m) => {
                    self.error = None;
                    shared.set_motors(m);
                }
                Err(e) => self.error = Some(e),
            }
        }
        if let Some(e) = &self.error {
            ui.colored_label(egui::Color32::DARK_RED, e);
        }
    }

    /// `base` with the typed fields applied, validated.
    pub fn model(&self, base: MassModel) -> Result<MassModel, String> {
        let mut m = base;
        for (k, text) in self.fields.iter().enumerate() {
            let t = text.trim();
            if t.is_empty() {
                continue;
            }
            let v: f64 = t
                .parse()
                .map_err(|_| format!("{}: `{t}` is not a number", NAMES[k].0))?;
            match k {
                0 => m.limits.max_speed = [v; 2],
                1 => m.limits.max_acceleration = [v; 2],
                2 => m.limits.max_torque = [v; 2],
                _ => {
                    if !(v.is_finite() && v >= 0.0) {
                        return Err(format!("payload: must be a mass ≥ 0 kg, got {v}"));
                    }
                    m.payload_kg = v;
                }
            }
        }
        m.gravity_m_s2 = if self.gravity {
            [0.0, -9.81]
        } else {
            [0.0, 0.0]
        };
        m.limits.validate().map_err(|e| e.to_string())?;
        Ok(m)
    }
}
