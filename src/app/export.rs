//! Exports from the app: the picture as PNG, the path as CSV and JSON, the animation as GIF
//! (rendered on the render thread).

use std::path::PathBuf;
use std::sync::Arc;

use super::FivebarApp;
use super::worker::RenderJob;

impl FivebarApp {
    pub(super) fn export_png(&mut self) {
        let path = format!("{}.png", self.export_path);
        let Some(img) = &self.picture else {
            return self.say("PNG: nothing rendered yet");
        };
        match crate::render::export::save_png(img, std::path::Path::new(&path)) {
            Ok(()) => self.say(format!("PNG: wrote {path}")),
            Err(e) => self.say(format!("PNG: {e}")),
        }
    }

    /// The joint trajectory of the current plan as CSV (`s,t,phi_rad,psi_rad,x,y,working_mode`,
    /// [`crate::roadmap::trajectory`]) and JSON (samples and crossings).
    pub(super) fn export_path_files(&mut self) {
        let Some(tr) = &self.trajectory else {
            return self.say("path: no successful plan to export");
        };
        let stem = self.export_path.clone();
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

    /// Ask the render thread for the GIF of the current plan.
    pub(super) fn export_gif(&mut self) {
        let mut s = (*self.scene).clone();
        s.draw_linkage = true;
        s.paths.reverse();
        let path = PathBuf::from(format!("{}.gif", self.export_path));
        if self.render.try_send(RenderJob::Gif {
            scene: Arc::new(s),
            path,
            frames: 120,
        }) {
            self.say("GIF: rendering 120 frames on the render thread…");
        }
    }
}
