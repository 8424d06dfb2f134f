//! The central panel: the picture of the four views (rendered offscreen by the render thread,
//! shown as a texture), and the instant overlays painted by egui on top of it.

use std::time::Duration;

use egui::{Color32, Pos2, Vec2};

use super::FivebarApp;
use super::probe::Probe;
use super::worker::{self, RenderJob, RenderRequest};
use crate::model::Config;
use crate::render::{View, palette};

use super::overlay::c32;

impl FivebarApp {
    /// Block until the picture requested by the last frame has arrived and is taken (tests:
    /// run one frame first so the request is made, then one after to show it).
    pub fn wait_for_picture(&mut self, ctx: &egui::Context, timeout: Duration) -> bool {
        let deadline = std::time::Instant::now() + timeout;
        loop {
            let Some((v, size)) = self.requested else {
                return false;
            };
            if self.shown_version == v && self.picture_size == size {
                return true;
            }
            let left = deadline.saturating_duration_since(std::time::Instant::now());
            if left.is_zero() {
                return false;
            }
            if let Some(r) = self
                .render
                .recv_timeout(left.min(Duration::from_millis(200)))
            {
                self.take_picture(ctx, r);
            }
        }
    }

    /// Screen rectangle of the picture in the last frame, and its pixel size.
    pub fn picture_rect(&self) -> Option<egui::Rect> {
        self.picture_rect
    }

    pub(super) fn request_picture(&mut self, size: [u32; 2]) {
        let job = RenderJob::Frame(RenderRequest {
            version: self.scene_version,
            scene: self.scene.clone(),
            view: View::All,
            size,
        });
        if self.render.try_send(job) {
            self.requested = Some((self.scene_version, size));
        }
    }

    pub(super) fn take_picture(&mut self, ctx: &egui::Context, r: worker::RenderResult) {
        match r.frame {
            Ok((img, layout)) => {
                let size = [img.width() as usize, img.height() as usize];
                let color = egui::ColorImage::from_rgba_unmultiplied(size, img.as_raw());
                match &mut self.texture {
                    Some(t) => t.set(color, egui::TextureOptions::LINEAR),
                    None => {
                        self.texture =
                            Some(ctx.load_texture("views", color, egui::TextureOptions::LINEAR))
                    }
                }
                self.picture_size = [img.width(), img.height()];
                self.picture = Some(img);
                self.layout = layout;
                self.shown_version = r.version;
            }
            Err(e) => {
                self.shown_version = r.version;
                self.say(format!("render: {e}"));
            }
        }
    }

    /// Take every picture that has arrived (non-blocking), and a GIF's message.
    pub(super) fn poll_pictures(&mut self, ctx: &egui::Context) {
        while let Some(r) = self.render.try_recv() {
            self.take_picture(ctx, r);
        }
        if let Some(msg) = self.render.try_recv_gif() {
            self.say(match msg {
                Ok(m) => format!("GIF: {m}"),
                Err(e) => format!("GIF: {e}"),
            });
        }
    }

    pub(super) fn views(&mut self, ui: &mut egui::Ui) {
        let avail = ui.available_size();
        let size = [(avail.x.max(200.0)) as u32, (avail.y.max(150.0)) as u32];
        let stale = self.shown_version != self.scene_version || self.picture_size != size;
        if stale
            && self
                .requested
                .is_none_or(|(v, s)| v != self.scene_version || s != size)
        {
            self.request_picture(size);
        }
        let Some(tex) = &self.texture else {
            ui.centered_and_justified(|ui| ui.label("rendering…"));
            return;
        };
        let img_size = Vec2::new(self.picture_size[0] as f32, self.picture_size[1] as f32);
        let response =
            ui.add(egui::Image::new((tex.id(), img_size)).sense(egui::Sense::click_and_drag()));
        let origin = response.rect.min;
        self.picture_rect = Some(response.rect);
        let to_screen = |px: [f32; 2]| Pos2::new(origin.x + px[0], origin.y + px[1]);
        let painter = ui.painter_at(response.rect);
        // Drag start or goal by its marker.
        let px_of = |pos: Pos2| [pos.x - origin.x, pos.y - origin.y];
        if response.drag_started()
            && let Some(pos) = response.interact_pointer_pos()
        {
            self.drag = self
                .grab_at(px_of(pos))
                .map(|(target, view)| super::drag::Drag {
                    target,
                    view,
                    stopped: None,
                });
        }
        if self.drag.is_some()
            && response.dragged()
            && let Some(pos) = response.interact_pointer_pos()
        {
            self.drag_to(px_of(pos));
        }
        if response.drag_stopped() {
            self.drag = None;
        }
        // Hover and click.
        self.probe = response
            .hover_pos()
            .and_then(|pos| self.probe_at([pos.x - origin.x, pos.y - origin.y]));
        if response.clicked()
            && let Some(probe) = self.probe.clone()
        {
            match &probe {
                Probe::Workspace(_, Err(e)) => {
                    self.say(format!("pick: outside the workspace: {e}"))
                }
                Probe::Input(_, Err(e)) => {
                    self.say(format!("pick: these inputs cannot be assembled: {e}"))
                }
                _ => {
                    self.picks = probe.configs();
                    let n = self.picks.len();
                    self.say(format!(
                        "pick: {n} configuration(s); choose start/goal in the panel"
                    ));
                }
            }
        }
        // Overlays.
        let highlight: Vec<Config> = self.probe.as_ref().map(|p| p.configs()).unwrap_or_default();
        for c in &highlight {
            self.paint_marker(
                &painter,
                &to_screen,
                c,
                Color32::from_rgb(230, 60, 160),
                5.0,
            );
        }
        for c in self.picks.clone() {
            self.paint_linkage(&painter, &to_screen, &c, true);
            self.paint_marker(&painter, &to_screen, &c, Color32::from_rgb(90, 90, 90), 4.0);
        }
        for (c, col) in [
            (self.start, Color32::from_rgb(0, 160, 80)),
            (self.goal, Color32::from_rgb(200, 40, 40)),
        ] {
            if let Some(c) = c {
                self.paint_marker(&painter, &to_screen, &c, col, 6.0);
            }
        }
        let shown = self.current().or(self.start);
        if let Some(c) = shown {
            self.paint_linkage(&painter, &to_screen, &c, false);
            self.paint_marker(&painter, &to_screen, &c, c32(palette::MARKER), 6.0);
        }
    }
}
