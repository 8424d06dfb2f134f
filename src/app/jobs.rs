//! The app's worker jobs: roadmap builds (cache or build), re-pruning at a new T, plans
//! (with and without avoidance, each shortened on C), and how their outcomes reach the
//! shared state. Each job runs on a named thread ([`super::worker::Job`]) with a [`Control`]
//! for progress and cancel; the UI thread only polls. Failures arrive typed ([`JobError`]);
//! the status line shows their message and `last_error` keeps the value.
//!
//! The planner and the shorteners are built once per roadmap ([`PlanningKit`]), on a worker
//! as soon as the roadmap is installed (or by the first plan if that comes first); every plan
//! on the same roadmap reuses them, and so does the live planner that follows a dragged end
//! point ([`super::live`]); a new roadmap (a build, a new T, a new design) drops them.
//!
//! Plans carry the generation of the end points they were made for: a result for end points
//! that have moved since is dropped, so a stale path is never shown as certified.

use std::sync::Arc;
use std::time::Duration;

use super::animation::Animation;
use super::shared::Shared;
use super::worker::Job;
use crate::dynamics::Dynamics;
use crate::model::{Config, Design};
use crate::progress::Control;
use crate::render::coloring::Coloring;
use crate::render::export::resample_by_arc_length;
use crate::roadmap::Roadmap;
use crate::roadmap::build::{BuildError, BuildOptions};
use crate::roadmap::cache::{Provenance, load_or_build};
use crate::roadmap::modes::min_mode_size;
use crate::roadmap::plan::{PlanError, PlanResult, Planner};
use crate::roadmap::shorten::{ShortenError, ShortenOptions, Shortener};

/// Why a job of the app failed, as the library said it.
#[derive(Debug, thiserror::Error)]
pub enum JobError {
    /// Loading or building the roadmap.
    #[error("roadmap: {0}")]
    Build(#[from] BuildError),
    /// Re-pruning at a new threshold (the exact clearance solvers).
    #[error("threshold: {0}")]
    Threshold(BuildError),
    /// Planning.
    #[error("plan: {0}")]
    Plan(#[from] PlanError),
    /// Setting up the shortener.
    #[error("plan: {0}")]
    Shorten(#[from] ShortenError),
    /// A number typed into a field.
    #[error("{field}: {why}")]
    Field {
        /// The field (ε, T).
        field: &'static str,
        /// What is wrong with it.
        why: String,
    },
}

pub(super) type BuildOutcome = Result<(Roadmap, Provenance), Arc<JobError>>;
pub(super) type ThresholdOutcome = Result<(Roadmap, usize), Arc<JobError>>;
/// The plans with and without avoidance.
pub type PlanOutcome = (
    Result<PlanResult, Arc<JobError>>,
    Result<PlanResult, Arc<JobError>>,
);
/// A plan job's result: the plans, the planning kit they used (kept for the next plan), and
/// the generation of the end points they were planned for.
pub(super) type PlanJobOutcome = (
    PlanOutcome,
    Option<Arc<PlanningKit>>,
    u64,
    super::timing::TimedOutcome,
);
pub(super) type PrepareOutcome = Result<Arc<PlanningKit>, Arc<JobError>>;

/// The planner and the shorteners of one roadmap (keeping T when avoiding, with and without
/// the exact check, and 0 when not), built once and kept while that roadmap is the app's.
pub struct PlanningKit {
    planner: Planner,
    avoiding: Shortener,
    avoiding_unchecked: Shortener,
    free: Shortener,
}

impl PlanningKit {
    /// Builds the planner and both shorteners for `roadmap` (the shorteners' set-up solves
    /// the clearance homotopies' generic systems: a fraction of a second).
    pub fn new(design: &Design, roadmap: Arc<Roadmap>) -> Result<Self, ShortenError> {
        let seed = BuildOptions::default().seed;
        let threshold = roadmap.threshold();
        let (avoiding, free) = Shortener::for_plans(design, threshold, seed)?;
        let unchecked = ShortenOptions {
            exact_check: false,
            ..*avoiding.options()
        };
        Ok(Self {
            avoiding_unchecked: Shortener::new(design, unchecked)?,
            avoiding,
            free,
            planner: Planner::new(design, roadmap),
        })
    }

    /// `config` moved out of the kerf by steepest ascent of the clearance on C, far enough
    /// (the kerf goal plus ε) that its nearest roadmap node has an input mode, as the
    /// shortener leaves the kerf from a start or goal inside it; `None` if the ascent stalls.
    pub fn leave_kerf(&self, config: &Config) -> Option<Config> {
        let margin = self.planner.roadmap().epsilon();
        self.avoiding
            .leave_kerf(&config.z, margin)
            .map(|z| Config { z })
    }

    /// Prepares the planner for many queries (A*'s landmark bounds, the node tree for
    /// snapping: about a second at paper scale; queries before it ends scan and use the
    /// Euclidean bound alone, with the same results). Returns the milliseconds spent.
    pub fn prepare_for_queries(&self) -> f64 {
        self.planner.prepare_for_queries()
    }

    /// Whether it was built for `roadmap` (the same value, not an equal one).
    pub fn serves(&self, roadmap: &Arc<Roadmap>) -> bool {
        Arc::ptr_eq(self.planner.roadmap(), roadmap)
    }

    /// The shortener that keeps T with the exact check (what re-checks a smoothed path).
    pub fn avoiding_shortener(&self) -> &Shortener {
        &self.avoiding
    }

    /// Both plans from `start` to `goal`, each shortened on C.
    pub fn plan_both(&self, start: &Config, goal: &Config, control: &Control) -> PlanOutcome {
        let run = |avoid: bool| {
            let shortener = if avoid { &self.avoiding } else { &self.free };
            self.planner
                .plan_shortened(start, goal, avoid, shortener, control)
                .map_err(|e| Arc::new(JobError::from(e)))
        };
        (run(true), run(false))
    }

    /// Both plans shortened on C without the exact check (live re-planning: the avoiding
    /// path keeps T by the accelerated brackets only until it is checked).
    pub fn plan_unchecked(&self, start: &Config, goal: &Config) -> PlanOutcome {
        let control = Control::default();
        let run = |avoid: bool| {
            let shortener = if avoid {
                &self.avoiding_unchecked
            } else {
                &self.free
            };
            self.planner
                .plan_shortened(start, goal, avoid, shortener, &control)
                .map_err(|e| Arc::new(JobError::from(e)))
        };
        (run(true), run(false))
    }
}

/// The jobs running on workers, each with its progress and cancel.
#[derive(Default)]
pub(super) struct Jobs {
    pub(super) build: Option<(Job<BuildOutcome>, Arc<Control>)>,
    pub(super) plan: Option<(Job<PlanJobOutcome>, Arc<Control>)>,
    pub(super) threshold: Option<(Job<ThresholdOutcome>, Arc<Control>)>,
    pub(super) prepare: Option<Job<PrepareOutcome>>,
    /// Timing the shown plans again under new motors (the dynamics they were asked with).
    pub(super) retime: Option<Job<(super::timing::TimedOutcome, Arc<Dynamics>, u64)>>,
}

impl Jobs {
    /// Whether a build, plan or re-pruning runs.
    pub(super) fn busy(&self) -> bool {
        self.build.is_some()
            || self.plan.is_some()
            || self.threshold.is_some()
            || self.prepare.is_some()
            || self.retime.is_some()
    }
}

impl Shared {
    /// Load or build the roadmap with ε and T from the fields (empty: the defaults).
    pub(super) fn start_build(&mut self, eps_text: &str, threshold_text: &str) {
        let (eps, threshold) = match (parse_opt(eps_text, "ε"), parse_opt(threshold_text, "T")) {
            (Ok(e), Ok(t)) => (e, t),
            (Err(e), _) | (_, Err(e)) => return self.fail(Arc::new(e)),
        };
        let opts = BuildOptions {
            epsilon: eps,
            threshold,
            ..BuildOptions::default()
        };
        let control = Arc::new(Control::default());
        let c = control.clone();
        let design = self.design.clone();
        let cache = self.cache_dir.clone();
        let job = Job::spawn("build", "building the roadmap", move || {
            load_or_build(&design, &opts, &cache, &mut |_| {}, &c)
                .map_err(|e| Arc::new(JobError::from(e)))
        });
        self.jobs.build = Some((job, control));
        self.say("roadmap: loading from the cache or building…");
    }

    /// Plan with and without avoidance on a worker, with the held planning kit (or one made
    /// there, for a new roadmap), each path shortened and checked exactly: the certified
    /// plans of the current end points.
    pub(super) fn start_plan(&mut self) {
        let (Some(s), Some(g), Some(r)) = (self.start, self.goal, self.roadmap.clone()) else {
            return self.say("plan: pick a start, a goal and build the roadmap first");
        };
        self.cancel_check();
        self.check_due = None;
        let generation = self.endpoints_generation;
        let held = self.planning.clone().filter(|k| k.serves(&r));
        let design = self.design.clone();
        let dynamics = self.dynamics.clone();
        let control = Arc::new(Control::default());
        let c = control.clone();
        let label = if held.is_some() {
            "planning and shortening"
        } else {
            "preparing the planner, planning and shortening"
        };
        let job = Job::spawn("plan", label, move || {
            let kit = match held {
                Some(k) => k,
                None => match PlanningKit::new(&design, r) {
                    Ok(k) => Arc::new(k),
                    Err(e) => {
                        let e = Arc::new(JobError::from(e));
                        return (
                            (Err(e.clone()), Err(e)),
                            None,
                            generation,
                            Default::default(),
                        );
                    }
                },
            };
            let plans = kit.plan_both(&s, &g, &c);
            // Smoothed and timed here, the avoiding curve re-checked by the exact check.
            let timed =
                super::timing::time_plans(&plans, &dynamics, Some(kit.avoiding_shortener()));
            (plans, Some(kit), generation, timed)
        });
        self.jobs.plan = Some((job, control));
    }

    /// Time the shown plans again under the current motors, on a worker (the avoiding path's
    /// smoothed curve re-checked when the plans are certified).
    pub(super) fn start_retime(&mut self) {
        let Some(plans) = self.plans.clone() else {
            return;
        };
        let dynamics = self.dynamics.clone();
        let checker = self.planning.clone().filter(|_| self.plans_certified);
        let generation = self.endpoints_generation;
        self.jobs.retime = Some(Job::spawn("retime", "timing the plans", move || {
            let timed = super::timing::time_plans(
                &plans,
                &dynamics,
                checker.as_ref().map(|k| k.avoiding_shortener()),
            );
            (timed, dynamics, generation)
        }));
    }

    fn finish_retime(
        &mut self,
        (timed, dynamics, generation): (super::timing::TimedOutcome, Arc<Dynamics>, u64),
    ) {
        self.jobs.retime = None;
        if generation != self.endpoints_generation || !Arc::ptr_eq(&dynamics, &self.dynamics) {
            return;
        }
        if let Some(t) = timed.shown() {
            self.say(format!(
                "re-timed under the new motors: {:.4} s, peak torques {:.3} / {:.3} N·m",
                t.duration_s, t.peak_torque[0], t.peak_torque[1]
            ));
        }
        if let Some(a) = &mut self.anim {
            a.timing = timed.shown().cloned();
            a.clock_s = a.clock_at_fraction().unwrap_or(0.0);
        }
        self.timed = timed;
        self.rebuild_scene();
    }

    /// Block until the running build or plan is done (for tests and scripted use).
    pub fn wait_for_jobs(&mut self, timeout: Duration) {
        if let Some((job, _)) = &self.jobs.build
            && let Some(r) = job.wait(timeout)
        {
            self.finish_build(r);
        }
        if let Some((job, _)) = &self.jobs.plan
            && let Some(r) = job.wait(timeout)
        {
            self.finish_plan(r);
        }
        if let Some((job, _)) = &self.jobs.threshold
            && let Some(r) = job.wait(timeout)
        {
            self.finish_threshold(r);
        }
        if let Some(job) = &self.jobs.prepare
            && let Some(r) = job.wait(timeout)
        {
            self.finish_prepare(r);
        }
        if let Some(job) = &self.jobs.retime
            && let Some(r) = job.wait(timeout)
        {
            self.finish_retime(r);
        }
    }

    /// Block until the live planner has planned the current end points, and show its plans
    /// (tests; `false` when there is no live planner or it timed out).
    pub fn wait_for_live_plan(&mut self, timeout: Duration) -> bool {
        let Some(r) = self
            .live
            .as_ref()
            .and_then(|l| l.wait_for(self.endpoints_generation, timeout))
        else {
            return false;
        };
        self.show_live(r);
        true
    }

    /// Build the planning kit of the current roadmap on a worker (and the live planner with
    /// it when done).
    fn start_prepare(&mut self) {
        let Some(r) = self.roadmap.clone() else {
            return;
        };
        let design = self.design.clone();
        self.jobs.prepare = Some(Job::spawn("prepare", "preparing the planner", move || {
            PlanningKit::new(&design, r)
                .map(Arc::new)
                .map_err(|e| Arc::new(JobError::from(e)))
        }));
    }

    fn finish_prepare(&mut self, r: PrepareOutcome) {
        self.jobs.prepare = None;
        match r {
            Ok(kit) => self.hold_kit(kit),
            Err(e) => self.fail(e),
        }
    }

    /// Keep `kit` if it serves the current roadmap, and the live planner on it.
    fn hold_kit(&mut self, kit: Arc<PlanningKit>) {
        let Some(roadmap) = &self.roadmap else {
            return;
        };
        if !kit.serves(roadmap) {
            return;
        }
        if !self.live.as_ref().is_some_and(|l| l.uses(&kit)) {
            self.live = Some(super::live::LivePlanner::spawn(
                kit.clone(),
                self.repaint.clone(),
            ));
        }
        self.planning = Some(kit);
    }

    /// Show a live (unchecked) plan if it is for the current end points.
    pub(super) fn show_live(&mut self, r: super::live::LiveResult) {
        // Stale, or the certified plans of these end points are shown already (the check can
        // finish before the last live plan).
        if r.generation != self.endpoints_generation || self.plans_certified {
            return;
        }
        self.live_ms = Some(r.elapsed_ms);
        // Timed on the live worker for the motors it was asked with; older motors' times are
        // not shown.
        let timed = if Arc::ptr_eq(&r.dynamics, &self.dynamics) {
            r.timed
        } else {
            Default::default()
        };
        self.install_plans(r.plans, false, timed);
    }

    fn finish_build(&mut self, r: BuildOutcome) {
        self.jobs.build = None;
        match r {
            Ok((roadmap, prov)) => {
                let how = match prov {
                    Provenance::Loaded(p) => format!("loaded {}", p.display()),
                    Provenance::Built { path, reason } => {
                        format!("built ({reason}); saved {}", path.display())
                    }
                };
                let line = format!(
                    "roadmap {how}: {} nodes, ε = {:.4}, T = {:.4}",
                    roadmap.graph().nodes.len(),
                    roadmap.epsilon(),
                    roadmap.threshold(),
                );
                self.view.coloring = Coloring::IoMode;
                let modes = self.install_roadmap(roadmap);
                self.say(format!("{line}; {modes}"));
            }
            Err(e) => self.fail(e),
        }
    }

    fn finish_plan(&mut self, (r, kit, generation, timed): PlanJobOutcome) {
        self.jobs.plan = None;
        if let Some(kit) = kit {
            self.hold_kit(kit);
        }
        if generation != self.endpoints_generation {
            // The end points moved while it ran: a plan for where they were is not shown.
            return;
        }
        for (res, name) in [(&r.0, "with avoidance"), (&r.1, "without avoidance")] {
            let line = match res {
                Ok(p) => format!(
                    "plan {name}: length {:.4} shortened from {:.4} (ambient {:.4}), {} output \
                     singularities crossed, A* {:.2} ms{}",
                    p.path_length,
                    p.path_length_graph,
                    p.ambient_distance,
                    p.output_crossings.total,
                    p.query_ms,
                    match p.shortening.as_ref().and_then(|s| s.min_clearance) {
                        Some(c) => format!(", clearance ≥ {c:.4} (exact, every segment)"),
                        None => String::new(),
                    }
                ),
                Err(e) => {
                    self.last_error = Some(e.clone());
                    format!("{name}: {e}")
                }
            };
            self.say(line);
        }
        for (t, name) in [(&timed.avoiding, "with"), (&timed.free, "without")] {
            match t {
                Some(Ok(t)) => self.say(format!(
                    "switch {name} avoidance: {:.4} s, peak torques {:.3} / {:.3} N·m",
                    t.duration_s, t.peak_torque[0], t.peak_torque[1]
                )),
                Some(Err(e)) => self.say(format!("timing {name} avoidance: {e}")),
                None => {}
            }
        }
        // A start or goal inside the kerf: the plan panel offers to move it out.
        self.kerf_offer = match r.0.as_ref().err().map(|e| &**e) {
            Some(JobError::Plan(PlanError::InsideKerf { which, .. })) => Some(which),
            _ => None,
        };
        self.install_plans(r, true, timed);
    }

    /// Make `r` the shown plans (`certified`: from the checked plan job), with the animation
    /// and the trajectory along the first that succeeded.
    pub(super) fn install_plans(
        &mut self,
        r: PlanOutcome,
        certified: bool,
        timed: super::timing::TimedOutcome,
    ) {
        let path = r.0.as_ref().or(r.1.as_ref()).ok().map(|p| p.path.clone());
        let (real_time, speed) = self
            .anim
            .as_ref()
            .map_or((false, 0.2), |a| (a.real_time, a.speed));
        self.anim = path.map(|p| Animation {
            frames: resample_by_arc_length(
                &p.iter().map(|z| Config { z: *z }).collect::<Vec<_>>(),
                600,
            ),
            t: 0.0,
            playing: false,
            speed,
            real_time,
            clock_s: 0.0,
            timing: timed.shown().cloned(),
        });
        self.timed = timed;
        self.trajectory = r.0.as_ref().or(r.1.as_ref()).ok().map(|p| {
            crate::roadmap::trajectory::trajectory(
                &self.design,
                &p.path,
                crate::roadmap::plan::CROSSING_SPACING,
            )
        });
        self.plans = Some(r);
        self.plans_certified = certified;
        self.rebuild_scene();
    }

    /// Re-prune at `threshold` from the stored clearance brackets (solving only the edges
    /// whose bracket contains it, on a worker).
    pub(super) fn apply_threshold(&mut self, threshold: f64) {
        let Some(r) = self.roadmap.clone() else {
            return;
        };
        let (_, undecided) = crate::roadmap::prune::rethreshold(r.edge_clearance(), threshold);
        let control = Arc::new(Control::default());
        let c = control.clone();
        let design = self.design.clone();
        let job = Job::spawn(
            "threshold",
            format!("T = {threshold:.4}: solving {} edges", undecided.len()),
            move || {
                r.with_threshold(&design, threshold, &BuildOptions::default(), &c)
                    .map_err(|e| Arc::new(JobError::Threshold(e)))
            },
        );
        self.jobs.threshold = Some((job, control));
    }

    fn finish_threshold(&mut self, r: ThresholdOutcome) {
        self.jobs.threshold = None;
        match r {
            Ok((roadmap, solved)) => {
                let pruned = roadmap.keep().iter().filter(|k| !**k).count();
                let line = format!(
                    "T = {:.4}: {pruned} of {} edges pruned ({solved} solved anew, the rest from \
                     stored brackets)",
                    roadmap.threshold(),
                    roadmap.keep().len(),
                );
                self.drop_plans();
                let modes = self.install_roadmap(roadmap);
                self.say(format!("{line}; {modes}"));
            }
            Err(e) => self.fail(e),
        }
    }

    /// Make `roadmap` the current one (the planning kit of the old one goes): its modes, the
    /// scene; returns the mode counts as text.
    fn install_roadmap(&mut self, roadmap: Roadmap) -> String {
        let modes = roadmap.modes();
        let n = roadmap.graph().nodes.len();
        let min = min_mode_size(BuildOptions::default().min_mode_fraction, n);
        let line = format!(
            "{} input, {} output, {} io modes",
            modes.input.count_at_least(min),
            modes.output.count_at_least(min),
            modes.io.count_at_least(min)
        );
        self.roadmap = Some(Arc::new(roadmap));
        self.planning = None;
        self.live = None;
        self.start_prepare();
        self.rebuild_scene();
        line
    }

    /// Poll the jobs (non-blocking).
    pub(super) fn poll_jobs(&mut self) {
        if let Some(r) = self.jobs.build.as_ref().and_then(|(j, _)| j.try_take()) {
            self.finish_build(r);
        }
        if let Some(r) = self.jobs.plan.as_ref().and_then(|(j, _)| j.try_take()) {
            self.finish_plan(r);
        }
        if let Some(r) = self.jobs.threshold.as_ref().and_then(|(j, _)| j.try_take()) {
            self.finish_threshold(r);
        }
        if let Some(r) = self.jobs.prepare.as_ref().and_then(|j| j.try_take()) {
            self.finish_prepare(r);
        }
        if let Some(r) = self.jobs.retime.as_ref().and_then(|j| j.try_take()) {
            self.finish_retime(r);
        }
        if let Some(r) = self.live.as_ref().and_then(|l| l.take()) {
            self.show_live(r);
        }
        // The exact check of live plans, once the end points have rested long enough.
        if self
            .check_due
            .is_some_and(|t| std::time::Instant::now() >= t)
            && self.jobs.plan.is_none()
        {
            self.start_plan();
        }
    }

    /// Whether a build, plan or re-pruning runs on the workers.
    pub fn is_busy(&self) -> bool {
        self.jobs.busy()
    }
}

/// A field that may be empty (the library's default), else a finite number ≥ 0.
fn parse_opt(text: &str, field: &'static str) -> Result<Option<f64>, JobError> {
    let t = text.trim();
    if t.is_empty() {
        return Ok(None);
    }
    let why = match t.parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => return Ok(Some(v)),
        Ok(v) => format!("must be a finite number ≥ 0, got {v}"),
        Err(_) => format!("`{t}` is not a number"),
    };
    Err(JobError::Field { field, why })
}
