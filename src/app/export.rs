//! Exports from the app: the picture as PNG, the path as CSV and JSON, the animation as GIF
//! (rendered on the render thread).

use std::path::PathBuf;
use std::sync::Arc;

use super::FivebarApp;
use super::worker::RenderJob;
use crate::model::Config;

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

    pub(super) fn export_path_files(&mut self) {
        let Some((a, b)) = &self.plans else { return };
        let Some(p) = a.as_ref().or(b.as_ref()).ok() else {
            return self.say("path: no successful plan to export");
        };
        // t: normalised time along the path (by arc length, as the animation plays it);
        // s: arc length in R⁶.
        let mut arc = vec![0.0];
        for w in p.path.windows(2) {
            arc.push(
                arc.last().copied().unwrap_or(0.0) + crate::model::config::distance(&w[0], &w[1]),
            );
        }
        let total = arc.last().copied().unwrap_or(0.0).max(f64::MIN_POSITIVE);
        let mut csv = String::from("t,s,phi_rad,psi_rad,x,y\n");
        let mut rows = Vec::new();
        for (z, &s) in p.path.iter().zip(&arc) {
            let c = Config { z: *z };
            let t = s / total;
            csv += &format!(
                "{t},{s},{},{},{},{}\n",
                c.phi_rad(),
                c.psi_rad(),
                z[0],
                z[1]
            );
            rows.push(serde_json::json!({"t": t, "s": s, "phi_rad": c.phi_rad(), "psi_rad": c.psi_rad(), "x": z[0], "y": z[1]}));
        }
        let stem = self.export_path.clone();
        let r1 = std::fs::write(format!("{stem}.csv"), csv);
        let r2 = std::fs::write(
            format!("{stem}.json"),
            serde_json::to_string_pretty(&rows).unwrap_or_default(),
        );
        match (r1, r2) {
            (Ok(()), Ok(())) => self.say(format!(
                "path: wrote {stem}.csv and {stem}.json (t = normalised time, s = arc length in R⁶)"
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
