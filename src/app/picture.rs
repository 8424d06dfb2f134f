//! The central panel: the picture of the four views (drawn on eframe's own device by
//! [`super::device_views`] and shown as a native texture), the instant overlays painted by
//! egui on top of it, and turning the 3D view by dragging it. [`Picture`] owns what only
//! the picture needs (the device views, the layout of the last frame, what the pointer is
//! over or dragging); the scene it shows and the configurations it marks are shared.

use egui::{Color32, Pos2, Vec2};

use super::device_views::DeviceViews;
use super::drag::Drag;
use super::overlay::{c32, paint_linkage, paint_marker};
use super::probe::Probe;
use super::shared::Shared;
use crate::model::Config;
use crate::render::palette;
use crate::render::views::Layout;

/// Radians of yaw (and pitch) per point of pointer travel when the 3D view is turned.
const ORBIT_RAD_PER_POINT: f32 = 0.01;

/// The central panel's own state.
#[derive(Default)]
pub struct Picture {
    /// The views on eframe's device (made on the first frame with its render state).
    device_views: Option<DeviceViews>,
    /// The adapter, in one line ("" until known).
    adapter: String,
    /// Where each view was in the last frame (picture pixels).
    pub(super) layout: Layout,
    /// Screen rectangle of the picture in the last frame.
    rect: Option<egui::Rect>,
    /// What lies under the pointer.
    pub(super) probe: Option<Probe>,
    /// The start or goal being dragged.
    pub(super) drag: Option<Drag>,
}

impl Picture {
    /// Whether the picture on screen shows the current scene at the current size (it is
    /// drawn in the frame that finds it stale, so this holds after one frame).
    pub fn is_current(&self, shared: &Shared) -> bool {
        self.device_views
            .as_ref()
            .is_some_and(|d| d.shows(shared.scene_version, shared.picture_size))
    }

    /// Frames drawn on the GPU so far and what their uploads wrote (tests, benchmarks).
    pub fn gpu_stats(&self) -> Option<(u64, crate::render::gpu_canvas::UploadCounts)> {
        self.device_views.as_ref().map(|d| d.stats())
    }

    /// Screen rectangle of the picture in the last frame.
    pub fn rect(&self) -> Option<egui::Rect> {
        self.rect
    }

    /// The adapter, in one line ("" until known).
    pub fn adapter(&self) -> &str {
        &self.adapter
    }

    /// Make the device views on the first frame that has eframe's wgpu render state; the
    /// shared state gets the device for exports.
    pub(super) fn attach_device(
        &mut self,
        render_state: Option<&egui_wgpu::RenderState>,
        shared: &mut Shared,
    ) {
        if self.device_views.is_some() {
            return;
        }
        match render_state {
            Some(rs) => {
                let views = DeviceViews::new(rs);
                self.adapter = views.describe();
                shared.gpu = Some(views.gpu());
                self.device_views = Some(views);
            }
            None => {
                if self.adapter.is_empty() {
                    self.adapter =
                        "none: eframe gave no wgpu render state (the app needs its wgpu renderer)"
                            .into();
                    shared.say(format!("render: {}", self.adapter));
                }
            }
        }
    }

    /// The central panel: the picture, picking, dragging, turning, the overlays.
    pub(super) fn ui(&mut self, ui: &mut egui::Ui, shared: &mut Shared) {
        let avail = ui.available_size();
        let size = [(avail.x.max(200.0)) as u32, (avail.y.max(150.0)) as u32];
        let Some(views) = self.device_views.as_mut() else {
            ui.centered_and_justified(|ui| {
                ui.label(format!("no picture: adapter {}", self.adapter))
            });
            return;
        };
        let tex = match views.show(&shared.scene, shared.scene_version, size) {
            Ok((tex, layout)) => {
                if let Some(l) = layout {
                    self.layout = l;
                }
                shared.picture_size = size;
                tex
            }
            Err(e) => {
                let line = format!("render: {e}");
                if shared.status.last() != Some(&line) {
                    shared.say(line);
                }
                return;
            }
        };
        let img_size = Vec2::new(size[0] as f32, size[1] as f32);
        let response =
            ui.add(egui::Image::new((tex, img_size)).sense(egui::Sense::click_and_drag()));
        let origin = response.rect.min;
        self.rect = Some(response.rect);
        let to_screen = |px: [f32; 2]| Pos2::new(origin.x + px[0], origin.y + px[1]);
        let painter = ui.painter_at(response.rect);
        // Drag start or goal by its marker: the marker under the point where the button went
        // down (a drag starts only once the pointer has moved a few points from there).
        let px_of = |pos: Pos2| [pos.x - origin.x, pos.y - origin.y];
        if response.drag_started()
            && let Some(pos) = ui
                .input(|i| i.pointer.press_origin())
                .or(response.interact_pointer_pos())
        {
            self.drag = self.grab_at(px_of(pos), shared).map(|(target, view)| Drag {
                target,
                view,
                stopped: None,
            });
        }
        if self.drag.is_some()
            && response.dragged()
            && let Some(pos) = response.interact_pointer_pos()
        {
            self.drag_to(px_of(pos), shared);
        } else if self.drag.is_none()
            && response.dragged()
            && let Some(pos) = response.interact_pointer_pos()
            && self.layout.manifold.is_some_and(|r| r.contains(px_of(pos)))
        {
            // Dragging the 3D view (not a marker) turns it.
            let d = response.drag_delta();
            shared.turn_view(-d.x * ORBIT_RAD_PER_POINT, d.y * ORBIT_RAD_PER_POINT);
        }
        if response.drag_stopped() && self.drag.take().is_some() {
            shared.check_now();
        }
        // Hover and click.
        self.probe = response
            .hover_pos()
            .and_then(|pos| self.probe_at([pos.x - origin.x, pos.y - origin.y], shared));
        if response.clicked()
            && let Some(probe) = self.probe.clone()
        {
            match &probe {
                Probe::Workspace(_, Err(e)) => {
                    shared.say(format!("pick: outside the workspace: {e}"))
                }
                Probe::Input(_, Err(e)) => {
                    shared.say(format!("pick: these inputs cannot be assembled: {e}"))
                }
                _ => {
                    shared.picks = probe.configs();
                    let n = shared.picks.len();
                    shared.say(format!(
                        "pick: {n} configuration(s); choose start/goal in the panel"
                    ));
                }
            }
        }
        // Overlays.
        let l = &self.layout;
        let highlight: Vec<Config> = self.probe.as_ref().map(|p| p.configs()).unwrap_or_default();
        for c in &highlight {
            paint_marker(
                l,
                shared,
                &painter,
                &to_screen,
                c,
                Color32::from_rgb(230, 60, 160),
                5.0,
            );
        }
        for c in &shared.picks {
            paint_linkage(l, shared, &painter, &to_screen, c, true);
            paint_marker(
                l,
                shared,
                &painter,
                &to_screen,
                c,
                Color32::from_rgb(90, 90, 90),
                4.0,
            );
        }
        for (c, col) in [
            (shared.start, Color32::from_rgb(0, 160, 80)),
            (shared.goal, Color32::from_rgb(200, 40, 40)),
        ] {
            if let Some(c) = c {
                paint_marker(l, shared, &painter, &to_screen, &c, col, 6.0);
            }
        }
        let shown = shared.current().or(shared.start);
        if let Some(c) = shown {
            paint_linkage(l, shared, &painter, &to_screen, &c, false);
            paint_marker(
                l,
                shared,
                &painter,
                &to_screen,
                &c,
                c32(palette::MARKER),
                6.0,
            );
        }
    }
}

impl Shared {
    /// Turn the 3D view by `d_yaw_rad` and `d_pitch_rad` (pitch kept within ±80°); only the
    /// camera changes, not the scene's data.
    pub fn turn_view(&mut self, d_yaw_rad: f32, d_pitch_rad: f32) {
        let scene = std::sync::Arc::make_mut(&mut self.scene);
        scene.orbit.yaw_rad += d_yaw_rad;
        let limit = 80f32.to_radians();
        scene.orbit.pitch_rad = (scene.orbit.pitch_rad + d_pitch_rad).clamp(-limit, limit);
    }
}
