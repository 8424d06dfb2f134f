//! Live re-planning while start or goal is dragged: one named worker thread that holds the
//! planning kit of the current roadmap and plans, for the latest end points it was given,
//! both paths (with and without avoidance) shortened on C *without* the exact clearance
//! check, and times them under the motors it is given — what the user sees follow the
//! marker, drawn as uncertified. Requests and results
//! are single slots (the newest replaces an older one not yet taken), so the worker never
//! queues stale work and the UI thread never waits on it. The exact check is the ordinary plan
//! job ([`super::jobs`]), started when the drag pauses or ends. The kit's planner is prepared
//! for many queries (A*'s landmark bounds, the node tree) on a thread of its own when the
//! worker starts; plans before it is ready give the same results, more slowly.

use std::sync::{Arc, Condvar, Mutex};
use std::time::{Duration, Instant};

use super::jobs::{PlanOutcome, PlanningKit};
use crate::dynamics::Dynamics;
use crate::model::Config;

/// One live plan: for which end points (their generation) and how long it took.
pub(super) struct LiveResult {
    /// The end points' generation it was planned for.
    pub(super) generation: u64,
    /// The plans (avoiding, not avoiding), unchecked.
    pub(super) plans: PlanOutcome,
    /// Wall time of both plans, milliseconds.
    pub(super) elapsed_ms: f64,
    /// Both paths smoothed and timed (unchecked) under `dynamics`.
    pub(super) timed: super::timing::TimedOutcome,
    /// The motors it was timed with.
    pub(super) dynamics: Arc<Dynamics>,
}

#[derive(Default)]
struct Slots {
    request: Option<(Config, Config, u64, Arc<Dynamics>)>,
    result: Option<LiveResult>,
    stop: bool,
}

/// The live planner (module doc). Dropping it stops and joins its thread.
pub(super) struct LivePlanner {
    kit: Arc<PlanningKit>,
    slots: Arc<(Mutex<Slots>, Condvar)>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl LivePlanner {
    /// Starts the worker on `kit`, and beside it a thread that prepares the kit's planner for
    /// the many queries a drag makes; `repaint` is asked for a frame when a result
    /// is ready.
    pub(super) fn spawn(kit: Arc<PlanningKit>, repaint: Option<egui::Context>) -> Self {
        let preparing_kit = kit.clone();
        std::thread::Builder::new()
            .name("fivebar-prepare-queries".into())
            .spawn(move || preparing_kit.prepare_for_queries())
            .expect("spawn the query preparation");
        let slots = Arc::new((Mutex::new(Slots::default()), Condvar::new()));
        let (worker_slots, worker_kit) = (slots.clone(), kit.clone());
        let thread = std::thread::Builder::new()
            .name("fivebar-live-plan".into())
            .spawn(move || {
                let (lock, wake) = &*worker_slots;
                loop {
                    let (start, goal, generation, dynamics) = {
                        let mut s = lock.lock().expect("live slots");
                        while s.request.is_none() && !s.stop {
                            s = wake.wait(s).expect("live slots");
                        }
                        if s.stop {
                            return;
                        }
                        s.request.take().expect("a request")
                    };
                    let t = Instant::now();
                    let plans = worker_kit.plan_unchecked(&start, &goal);
                    // Re-timed with every live plan (a few ms: docs/benchmarks.md).
                    let timed = super::timing::time_plans(&plans, &dynamics, None);
                    let elapsed_ms = t.elapsed().as_secs_f64() * 1e3;
                    let mut s = lock.lock().expect("live slots");
                    s.result = Some(LiveResult {
                        generation,
                        plans,
                        elapsed_ms,
                        timed,
                        dynamics,
                    });
                    wake.notify_all();
                    drop(s);
                    if let Some(ctx) = &repaint {
                        ctx.request_repaint();
                    }
                }
            })
            .expect("spawn the live planner");
        Self {
            kit,
            slots,
            thread: Some(thread),
        }
    }

    /// Whether it plans with `kit`.
    pub(super) fn uses(&self, kit: &Arc<PlanningKit>) -> bool {
        Arc::ptr_eq(&self.kit, kit)
    }

    /// Plan from `start` to `goal` for end-point generation `generation` (replacing a request
    /// not yet started).
    pub(super) fn request(
        &self,
        start: Config,
        goal: Config,
        generation: u64,
        dynamics: Arc<Dynamics>,
    ) {
        let (lock, wake) = &*self.slots;
        lock.lock().expect("live slots").request = Some((start, goal, generation, dynamics));
        wake.notify_all();
    }

    /// The newest result, if one is ready (non-blocking).
    pub(super) fn take(&self) -> Option<LiveResult> {
        self.slots.0.lock().expect("live slots").result.take()
    }

    /// Waits up to `timeout` for a result of generation `generation` or newer (tests).
    pub(super) fn wait_for(&self, generation: u64, timeout: Duration) -> Option<LiveResult> {
        let (lock, wake) = &*self.slots;
        let deadline = Instant::now() + timeout;
        let mut s = lock.lock().expect("live slots");
        loop {
            if s.result
                .as_ref()
                .is_some_and(|r| r.generation >= generation)
            {
                return s.result.take();
            }
            let left = deadline.checked_duration_since(Instant::now())?;
            s = wake.wait_timeout(s, left).expect("live slots").0;
        }
    }
}

impl Drop for LivePlanner {
    fn drop(&mut self) {
        let (lock, wake) = &*self.slots;
        lock.lock().expect("live slots").stop = true;
        wake.notify_all();
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}
