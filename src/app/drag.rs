//! Dragging start or goal: grab its marker in the workspace (the end effector follows the
//! pointer, IK continued in its working mode) or on the input square (the inputs follow, FK
//! continued on its assembly branch), with [`crate::model::drag`]. At a singularity the
//! configuration stays at the boundary and the status line says which singularity; the other
//! views follow live (the overlay is repainted every frame from the configuration).

use super::picture::Picture;
use super::shared::Shared;
use crate::model::DragStop;

/// Which configuration a drag moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DragTarget {
    /// The start.
    Start,
    /// The goal.
    Goal,
}

/// In which view the drag happens (what the pointer controls).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DragView {
    /// P follows the pointer.
    Workspace,
    /// (φ, ψ) follow the pointer.
    Input,
}

/// A drag in progress.
#[derive(Clone, Debug)]
pub(super) struct Drag {
    pub(super) target: DragTarget,
    pub(super) view: DragView,
    /// The last stop reported (said once per stop, not every frame).
    pub(super) stopped: Option<DragStop>,
}

/// Grab radius around a marker, pixels.
const GRAB_PX: f32 = 10.0;

impl Picture {
    /// The start or goal whose marker is within reach of `px` (picture pixels), and the view.
    pub(super) fn grab_at(&self, px: [f32; 2], shared: &Shared) -> Option<(DragTarget, DragView)> {
        let l = &self.layout;
        let near = |q: [f32; 2]| (q[0] - px[0]).hypot(q[1] - px[1]) <= GRAB_PX;
        for (target, c) in [
            (DragTarget::Start, shared.start),
            (DragTarget::Goal, shared.goal),
        ] {
            let Some(c) = c else { continue };
            if let Some(cam) = l.workspace.filter(|c| c.rect.contains(px))
                && near(cam.to_px([c.z[0], c.z[1]]))
            {
                return Some((target, DragView::Workspace));
            }
            if let Some(cam) = l.input.filter(|c| c.rect.contains(px))
                && near(cam.to_px([c.phi_rad(), c.psi_rad()]))
            {
                return Some((target, DragView::Input));
            }
        }
        None
    }

    /// Move the dragged configuration towards the pointer at `px` (picture pixels).
    pub(super) fn drag_to(&mut self, px: [f32; 2], shared: &mut Shared) {
        let Some(drag) = self.drag.clone() else {
            return;
        };
        let current = match drag.target {
            DragTarget::Start => shared.start,
            DragTarget::Goal => shared.goal,
        };
        let Some(current) = current else { return };
        let result = match drag.view {
            DragView::Workspace => {
                let Some(cam) = self.layout.workspace else {
                    return;
                };
                shared.design().drag_end_effector(&current, cam.from_px(px))
            }
            DragView::Input => {
                let Some(cam) = self.layout.input else { return };
                shared.design().drag_inputs(&current, cam.from_px(px))
            }
        };
        shared.set_endpoint(drag.target, result.config);
        if result.stopped != drag.stopped {
            if let Some(why) = &result.stopped {
                let c = result.config;
                shared.say(format!(
                    "drag: stopped at an {why}: P ({:.3}, {:.3}), φ {:.3}, ψ {:.3}",
                    c.z[0],
                    c.z[1],
                    c.phi_rad(),
                    c.psi_rad()
                ));
            }
            if let Some(d) = &mut self.drag {
                d.stopped = result.stopped;
            }
        }
    }
}
