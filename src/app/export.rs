//! Exports from the app: the picture as PNG, the path as CSV and JSON, the animation as GIF
//! (rendered on the export thread).

use std::path::PathBuf;
use std::sync::Arc;

use super::shared::Shared;
use super::worker::{RenderJob, RenderWorker};
use crate::render::Gpu;

impl Shared {
    /// An export's message, if one finished (non-blocking).
    pub(super) fn poll_exports(&mut self) {
        if let Some(msg) = self.exporter.as_ref().and_then(|w| w.try_recv()) {
            self.say(msg.unwrap_or_else(|e| e));
        }
    }

    /// Block until an export finishes (tests).
    pub fn wait_for_export(
        &mut self,
        timeout: std::time::Duration,
    ) -> Option<Result<String, String>> {
        self.exporter.as_ref()?.recv_timeout(timeout)
    }

    /// Render the four views as the picture shows them into a PNG, on the export thread.
    pub(super) fn export_png(&mut self) {
        let path = PathBuf::from(format!("{}.png", self.export_stem));
        if self.picture_size[0] == 0 {
            return self.say("PNG: nothing shown yet");
        }
        let job = RenderJob::Png {
            scene: self.scene.clone(),
            path,
            size: self.picture_size,
        };
        self.send_export(job, "PNG: rendering on the export thread…");
    }

    /// Queue an export on the export thread (started on first use, on the app's device).
    fn send_export(&mut self, job: RenderJob, started: &str) {
        if self.exporter.is_none() {
            let Some(g) = &self.gpu else {
                return self.say("export: no GPU device (see the adapter line)");
            };
            let gpu = Gpu::from_parts(g.device.clone(), g.queue.clone(), g.adapter_info.clone());
            self.exporter = Some(RenderWorker::spawn(gpu));
        }
        if self.exporter.as_ref().is_some_and(|w| w.try_send(job)) {
            self.say(started);
        } else {
            self.say("export: two exports are queued already; try again when one is done");
        }
    }

    /// The joint trajectory of the current plan as CSV (`s,t,phi_rad,psi_rad,x,y,working_mode`,
    /// [`crate::roadmap::trajectory`]) and JSON (samples and crossings).
    pub(super) fn export_path_files(&mut self) {
        let Some(tr) = &self.trajectory else {
            return self.say("path: no successful plan to export");
        };
        let stem = self.export_stem.clone();
        let r1 = std::fs::write(format!("{stem}.csv"), tr.to_csv());
        let r2 = serde_json::to_string_pretty(tr)
            .map_err(std::io::Error::other)
            .and_then(|j| std::fs::write(format!("{stem}.json"), j));
        match (r1, r2) {
            (Ok(()), Ok(())) => self.say(format!(
                "path: wrote {stem}.csv and {stem}.json ({} samples, {} output singularities \
                 crossed; s = arc length in R⁶, angles unwrapped)",
                tr.samples.len(),
                tr.crossings.len()
            )),
            (Err(e), _) | (_, Err(e)) => self.say(format!("path: cannot write: {e}")),
        }
    }

    /// Ask the export thread for the GIF of the current plan.
    pub(super) fn export_gif(&mut self) {
        let mut s = (*self.scene).clone();
        s.draw_linkage = true;
        s.paths.reverse();
        let path = PathBuf::from(format!("{}.gif", self.export_stem));
        let job = RenderJob::Gif {
            scene: Arc::new(s),
            path,
            frames: 120,
        };
        self.send_export(job, "GIF: rendering 120 frames on the export thread…");
    }
}
