//! The left-hand control panels, one file each, stacked by [`FivebarApp::controls`]:
//! [`design`], [`roadmap`], [`plan`], [`animation`], [`export`], then the probe readout.

mod animation;
mod design;
mod export;
mod plan;
mod roadmap;

use super::FivebarApp;
use crate::roadmap::graph::Control;

impl FivebarApp {
    /// The whole left panel.
    pub(super) fn controls(&mut self, ui: &mut egui::Ui) {
        ui.heading("Fivebar");
        ui.label(format!("adapter: {}", self.adapter));
        ui.separator();
        self.design_panel(ui);
        ui.separator();
        self.roadmap_panel(ui);
        ui.separator();
        self.plan_panel(ui);
        self.animation_panel(ui);
        ui.separator();
        self.export_panel(ui);
        ui.separator();
        self.probe_info(ui);
    }
}

/// A progress bar for a worker's `control` and a button that asks it to cancel.
fn progress_with_cancel(ui: &mut egui::Ui, label: String, control: &Control, cancel: &str) {
    use std::sync::atomic::Ordering;
    let done = control.done.load(Ordering::Relaxed);
    let total = control.total.load(Ordering::Relaxed).max(1);
    ui.add(egui::ProgressBar::new(done as f32 / total as f32).text(label));
    if ui.button(cancel).clicked() {
        control.cancel.store(true, Ordering::Relaxed);
    }
}
