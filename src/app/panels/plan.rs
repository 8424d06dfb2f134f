//! The plan panel: the picked configurations, start and goal, and the Plan button (with
//! progress and cancel while it runs). It keeps no state of its own: all it shows and sets
//! is shared.

use super::progress_with_cancel;

use super::super::shared::Shared;

/// The plan panel (no state of its own).
#[derive(Default)]
pub struct PlanPanel;

impl PlanPanel {
    /// Picks, start and goal, plan.
    pub(in crate::app) fn ui(&mut self, ui: &mut egui::Ui, shared: &mut Shared) {
        ui.add(
            egui::Label::new(
                "Pick: click a view. Drag the start or goal marker: in the workspace P moves \
                 (same working mode), on the input square φ, ψ (same branch).",
            )
            .wrap(),
        );
        let picks = shared.picks.clone();
        for (k, c) in picks.iter().enumerate() {
            let s = shared.design().singularities(c);
            ui.horizontal(|ui| {
                ui.label(format!(
                    "#{} ACP {:+.2} BDF {:+.2}",
                    k + 1,
                    s.output_acp,
                    s.output_bdf
                ));
                if ui.button(format!("start {}", k + 1)).clicked() {
                    shared.start = Some(*c);
                }
                if ui.button(format!("goal {}", k + 1)).clicked() {
                    shared.goal = Some(*c);
                }
            });
        }
        for (name, c) in [("start", shared.start), ("goal", shared.goal)] {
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
        if shared.plans.is_some() && !shared.plans_certified() {
            let checking = shared.jobs.plan.is_some();
            ui.label(format!(
                "paths: uncertified (live{}){}",
                shared
                    .live_ms
                    .map_or(String::new(), |ms| format!(", planned in {ms:.0} ms")),
                if checking {
                    "; exact check running"
                } else {
                    "; exact check when the marker rests"
                }
            ));
        }
        if shared.plans.is_some() {
            let timed = shared.timed();
            for (t, name) in [(&timed.avoiding, "avoiding"), (&timed.free, "free")] {
                match t {
                    Some(Ok(t)) => {
                        ui.label(format!(
                            "switch {name}: {:.3} s, peak τ {:.2} / {:.2} N·m",
                            t.duration_s, t.peak_torque[0], t.peak_torque[1]
                        ));
                    }
                    Some(Err(e)) => {
                        ui.colored_label(egui::Color32::DARK_RED, format!("switch {name}: {e}"));
                    }
                    None => {}
                }
            }
        }
        if let Some(which) = shared.kerf_offer {
            ui.label(format!(
                "The {which} lies inside the kerf around I (closer than T): it has no input mode."
            ));
            if ui
                .button(format!("Move the {which} out of the kerf"))
                .on_hover_text(
                    "Steepest ascent of the clearance on C until it is T + ε from I, as the \
                     path shortener leaves the kerf; then plan again",
                )
                .clicked()
            {
                shared.leave_kerf();
            }
        }
        let ready = shared.start.is_some() && shared.goal.is_some() && shared.roadmap.is_some();
        if let Some((job, control)) = &shared.jobs.plan {
            progress_with_cancel(ui, job.label.clone(), control, "Cancel plan");
        } else if ui.add_enabled(ready, egui::Button::new("Plan")).clicked() {
            shared.start_plan();
        }
    }
}
