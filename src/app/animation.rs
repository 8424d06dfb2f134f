//! Playing the planned path: the frames (resampled by arc length), the time, play/pause and
//! speed, the output-mode changes along it to step between, and real time: with the path
//! timed under the motors, the clock runs in seconds (slowed by the speed factor) and the
//! frame follows s(t) of the time-optimal switch.

use std::sync::Arc;

use crate::model::{Config, Design};
use crate::roadmap::timing::TimedPlan;

/// Animation state along the current path.
#[derive(Clone, Debug)]
pub(super) struct Animation {
    pub(super) frames: Vec<Config>,
    /// Position along the path, a fraction of its arc length.
    pub(super) t: f64,
    pub(super) playing: bool,
    /// Path fraction per second, or with `real_time` the slow-motion factor (1: real time).
    pub(super) speed: f64,
    /// Play in the switch's own time (needs `timing`).
    pub(super) real_time: bool,
    /// Seconds into the timed switch.
    pub(super) clock_s: f64,
    /// The played path's timing.
    pub(super) timing: Option<Arc<TimedPlan>>,
}

impl Animation {
    /// The configuration shown at the current time.
    pub(super) fn current(&self) -> Option<Config> {
        let k = ((self.frames.len() - 1) as f64 * self.t).round() as usize;
        self.frames.get(k).copied()
    }

    /// Advance by `dt` seconds; stops at the end.
    pub(super) fn advance(&mut self, dt: f64) {
        if let (true, Some(timing)) = (self.real_time, &self.timing) {
            self.clock_s = (self.clock_s + dt * self.speed).min(timing.duration_s);
            self.t = Self::fraction_at(timing, self.clock_s);
            if self.clock_s >= timing.duration_s {
                self.playing = false;
            }
            return;
        }
        self.t = (self.t + dt * self.speed).min(1.0);
        if self.t >= 1.0 {
            self.playing = false;
        }
    }

    /// The path fraction s(t)/s_end of a timed switch at `clock_s`.
    pub(super) fn fraction_at(timing: &TimedPlan, clock_s: f64) -> f64 {
        let (s, _, _) = timing.timed.s_at(clock_s);
        let (s0, s1) = timing.smoothed.input_path.range();
        ((s - s0) / (s1 - s0).max(f64::MIN_POSITIVE)).clamp(0.0, 1.0)
    }

    /// Seconds into the timed switch at the current path fraction (the inverse of
    /// [`Self::fraction_at`], by bisection on the monotone s(t)); `None` untimed.
    pub(super) fn clock_at_fraction(&self) -> Option<f64> {
        let timing = self.timing.as_ref()?;
        let (mut lo, mut hi) = (0.0, timing.duration_s);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if Self::fraction_at(timing, mid) < self.t {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Some(0.5 * (lo + hi))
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
