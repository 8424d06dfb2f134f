//! The left-hand control panels, one file each, each a struct that owns its state and draws
//! from it with the [`Shared`] state handed down (egui's demo-app shape): [`design`],
//! [`roadmap`], [`plan`], [`animation`], [`motors`], [`export`], and the design-study entry (whose
//! window is [`super::study_window`]); [`Panels`] stacks them, then the picture's readout of
//! what lies under the pointer.

pub mod animation;
pub mod design;
pub mod export;
pub mod motors;
pub mod plan;
pub mod roadmap;

use super::shared::Shared;
use crate::progress::Control;

/// The control panels.
pub struct Panels {
    /// Design source, dimensions.
    pub design: design::DesignPanel,
    /// ε, T, build, stage, colouring.
    pub roadmap: roadmap::RoadmapPanel,
    /// Picks, start, goal, plan.
    pub plan: plan::PlanPanel,
    /// Playing the path, the trajectory window.
    pub animation: animation::AnimationPanel,
    /// The motors plans are timed under.
    pub motors: motors::MotorsPanel,
    /// Exports.
    pub export: export::ExportPanel,
    /// The design-study folder and its window.
    pub study: super::study_window::StudyWindow,
}

impl Panels {
    /// The panels for the design `source` names.
    pub(super) fn new(source: &str, shared: &Shared) -> Self {
        Self {
            design: design::DesignPanel::new(source, shared.design()),
            roadmap: roadmap::RoadmapPanel::default(),
            plan: plan::PlanPanel,
            animation: animation::AnimationPanel::default(),
            motors: motors::MotorsPanel::default(),
            export: export::ExportPanel,
            study: super::study_window::StudyWindow::default(),
        }
    }

    /// The panels, top to bottom (the pointer readout is the picture's and follows them).
    pub(super) fn ui(&mut self, ui: &mut egui::Ui, shared: &mut Shared) {
        self.design.ui(ui, shared);
        ui.separator();
        self.roadmap.ui(ui, shared);
        ui.separator();
        self.plan.ui(ui, shared);
        self.animation.ui(ui, shared);
        ui.separator();
        self.motors.ui(ui, shared);
        ui.separator();
        self.export.ui(ui, shared);
        ui.separator();
        self.study.ui(ui, shared);
        ui.separator();
    }
}

/// A progress bar for a worker's `control` and a button that asks it to cancel.
fn progress_with_cancel(ui: &mut egui::Ui, label: String, control: &Control, cancel: &str) {
    use std::sync::atomic::Ordering;
    let done = control.done.load(Ordering::Relaxed);
    let total = control.total.load(Ordering::Relaxed).max(1);
    ui.add(egui::ProgressBar::new(done as f32 / total as f32).text(label));
    if ui.button(cancel).clicked() {
        control.cancel();
    }
}
