//! The plans made executable in the app: both paths smoothed and timed under the motors of the
//! motors panel ([`crate::roadmap::timing`]), on the worker that planned them (the plan job,
//! with the avoiding path's smoothed curve re-checked exactly; the live planner, unchecked),
//! or on a one-shot job when the motors change. The UI thread only shows the result: switch
//! times in the plan panel, the timed plots, the animation in real time, force ellipses.

use std::sync::Arc;

use super::jobs::PlanOutcome;
use crate::dynamics::Dynamics;
use crate::roadmap::shorten::Shortener;
use crate::roadmap::timing::{TimedPlan, time_path};

/// One path's timing: the timed plan, or why it could not be timed.
pub type Timing = Result<Arc<TimedPlan>, String>;

/// The timings of the plans (avoiding, not avoiding); `None` where that plan failed.
#[derive(Clone, Default)]
pub struct TimedOutcome {
    /// The avoiding path's.
    pub avoiding: Option<Timing>,
    /// The free path's.
    pub free: Option<Timing>,
}

impl TimedOutcome {
    /// The timing of the path the animation plays (the avoiding one when it exists).
    pub fn shown(&self) -> Option<&Arc<TimedPlan>> {
        match (&self.avoiding, &self.free) {
            (Some(Ok(t)), _) => Some(t),
            (None | Some(Err(_)), Some(Ok(t))) => Some(t),
            _ => None,
        }
    }
}

/// Times both plans of `plans` under `dynamics` (its model's limits); `checker` re-checks
/// the avoiding path's smoothed curve exactly (the plan job's), `None` leaves it unchecked
/// (live plans: drawn uncertified anyway).
pub(super) fn time_plans(
    plans: &PlanOutcome,
    dynamics: &Dynamics,
    checker: Option<&Shortener>,
) -> TimedOutcome {
    let limits = dynamics.model().limits;
    let options = crate::dynamics::TimingOptions::default();
    let time = |path: &[[f64; 6]], checker: Option<&Shortener>| -> Timing {
        time_path(dynamics, path, &limits, &options, checker)
            .map(Arc::new)
            .map_err(|e| e.to_string())
    };
    TimedOutcome {
        avoiding: plans.0.as_ref().ok().map(|p| time(&p.path, checker)),
        free: plans.1.as_ref().ok().map(|p| time(&p.path, None)),
    }
}
