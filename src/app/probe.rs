//! Pointer interaction: what lies under the pointer in each view (IK in the workspace, FK
//! on the input square, the nearest drawn point of the manifold), and the readout of it.

use super::picture::Picture;
use super::shared::Shared;
use crate::model::Config;
use crate::render::camera::project;

/// Where a pointer is, in data terms.
#[derive(Clone, Debug)]
pub(super) enum Probe {
    /// Over the workspace at P = (x, y): its IK solutions or why none.
    Workspace([f64; 2], Result<Vec<Config>, String>),
    /// Over the input square at (φ, ψ): its FK solutions or why none.
    Input([f64; 2], Result<Vec<Config>, String>),
    /// Over the manifold view: the nearest drawn point.
    Manifold(Config),
}

impl Probe {
    pub(super) fn configs(&self) -> Vec<Config> {
        match self {
            Probe::Workspace(_, Ok(c)) | Probe::Input(_, Ok(c)) => c.clone(),
            Probe::Manifold(c) => vec![*c],
            _ => Vec::new(),
        }
    }
}

impl Picture {
    pub(super) fn probe_at(&self, px: [f32; 2], shared: &Shared) -> Option<Probe> {
        let l = &self.layout;
        if let Some(cam) = l.workspace.filter(|c| c.rect.contains(px)) {
            let p = cam.from_px(px);
            let r = shared
                .design()
                .inverse_kinematics(p[0], p[1])
                .map(|v| v.into_iter().map(|s| s.config).collect())
                .map_err(|e| e.to_string());
            return Some(Probe::Workspace(p, r));
        }
        if let Some(cam) = l.input.filter(|c| c.rect.contains(px)) {
            let a = cam.from_px(px);
            if a[0].abs() > std::f64::consts::PI || a[1].abs() > std::f64::consts::PI {
                return None;
            }
            let r = shared
                .design()
                .forward_kinematics(a[0], a[1])
                .map(|v| v.into_iter().map(|s| s.config).collect())
                .map_err(|e| e.to_string());
            return Some(Probe::Input(a, r));
        }
        if let Some(rect) = l.manifold.filter(|r| r.contains(px)) {
            let clip = shared.scene.orbit.clip_from_world(rect.w / rect.h);
            let best = shared
                .scene
                .points
                .iter()
                .filter_map(|z| {
                    let q = project(clip, rect, shared.scene.manifold_world(z))?;
                    Some((z, (q[0] - px[0]).hypot(q[1] - px[1])))
                })
                .min_by(|a, b| a.1.total_cmp(&b.1))?;
            return (best.1 < 8.0).then_some(Probe::Manifold(Config { z: *best.0 }));
        }
        None
    }

    /// The readout of what lies under the pointer (below the panels).
    pub(super) fn readout_ui(&self, ui: &mut egui::Ui, shared: &Shared) {
        let Some(probe) = &self.probe else {
            ui.label("Hover a view to read a configuration.");
            return;
        };
        match probe {
            Probe::Workspace(p, Err(e)) => {
                ui.label(format!(
                    "P = ({:.3}, {:.3}): outside the workspace: {e}",
                    p[0], p[1]
                ));
            }
            Probe::Input(a, Err(e)) => {
                ui.label(format!(
                    "(φ, ψ) = ({:.3}, {:.3}): cannot assemble: {e}",
                    a[0], a[1]
                ));
            }
            _ => {}
        }
        let design = shared.design();
        let system = design.system();
        for c in probe.configs().iter().take(4) {
            let s = design.singularities(c);
            let g = design.g(&system, c);
            let e = design.velocity_ellipse(&system, c);
            let mut text = format!(
                "x {:.4}  y {:.4}  φ {:.4}  ψ {:.4}\ng {:.3e}  ACP {:+.4}  BDF {:+.4}",
                c.z[0],
                c.z[1],
                c.phi_rad(),
                c.psi_rad(),
                g,
                s.output_acp,
                s.output_bdf
            );
            if let Ok(e) = e {
                text += &format!(
                    "\nellipse σ1 {:.3} σ2 {:.3} axis {:.1}°",
                    e.semi_major,
                    e.semi_minor,
                    e.major_axis_angle_rad.to_degrees()
                );
            }
            if let Ok(pose) = shared.dynamics().pose(c) {
                let f = shared.dynamics().force_ellipse(&pose);
                text += &format!(
                    "\nforce per N·m: {} along {:.1}°, {:.2} N across",
                    f.semi_major
                        .map_or("unbounded".to_string(), |m| format!("{m:.2} N")),
                    f.major_axis_angle_rad.to_degrees(),
                    f.semi_minor
                );
            }
            if let Some(r) = &shared.roadmap {
                let m = r.modes();
                let (k, d) = r
                    .graph()
                    .nodes
                    .iter()
                    .enumerate()
                    .map(|(i, z)| (i, crate::model::config::distance(z, &c.z)))
                    .min_by(|a, b| a.1.total_cmp(&b.1))
                    .expect("nodes");
                let lab = |x: Option<u32>| x.map_or("—".to_string(), |v| (v + 1).to_string());
                text += &format!(
                    "\nnearest node at {d:.3}: clearance {:.4}, modes in {} / out {} / io {}",
                    r.node_clearance().hi[k],
                    lab(m.input.labels[k]),
                    lab(m.output.labels[k]),
                    lab(m.io.labels[k])
                );
            }
            ui.label(egui::RichText::new(text).monospace().size(11.0));
        }
    }
}
