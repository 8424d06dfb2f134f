//! Playing the planned path: the frames (resampled by arc length), the time, play/pause and
//! speed, and the output-mode changes along it to step between.

use crate::model::{Config, Design};

/// Animation state along the current path.
#[derive(Clone, Debug)]
pub(super) struct Animation {
    pub(super) frames: Vec<Config>,
    pub(super) t: f64,
    pub(super) playing: bool,
    pub(super) speed: f64,
}

impl Animation {
    /// The configuration shown at the current time.
    pub(super) fn current(&self) -> Option<Config> {
        let k = ((self.frames.len() - 1) as f64 * self.t).round() as usize;
        self.frames.get(k).copied()
    }

    /// Advance by `dt` seconds; stops at the end.
    pub(super) fn advance(&mut self, dt: f64) {
        self.t = (self.t + dt * self.speed).min(1.0);
        if self.t >= 1.0 {
            self.playing = false;
        }
    }

    /// Times (in [0, 1]) at which the output mode (the signs of ACP and BDF) changes.
    pub(super) fn output_mode_changes(&self, design: &Design) -> Vec<f64> {
        let sign = |c: &Config| {
            let s = design.singularities(c);
            (s.output_acp > 0.0, s.output_bdf > 0.0)
        };
        self.frames
            .windows(2)
            .enumerate()
            .filter(|(_, w)| sign(&w[0]) != sign(&w[1]))
            .map(|(i, _)| (i + 1) as f64 / (self.frames.len() - 1) as f64)
            .collect()
    }
}
