//! The app's worker jobs: roadmap builds (cache or build), re-pruning at a new T, plans
//! (with and without avoidance, each shortened on C), and how their outcomes reach the UI.
//! Each job runs on a named thread ([`super::worker::Job`]) with a [`Control`] for progress
//! and cancel; the UI thread only polls. Failures arrive typed ([`JobError`]); the status line
//! shows their message and [`FivebarApp::last_error`] keeps the value.

use std::sync::Arc;
use std::time::Duration;

use super::FivebarApp;
use super::animation::Animation;
use super::worker::Job;
use crate::model::Config;
use crate::nag::critical::CriticalError;
use crate::render::coloring::Coloring;
use crate::render::export::resample_by_arc_length;
use crate::roadmap::build::{BuildError, BuildOptions, min_mode_size, node_modes};
use crate::roadmap::cache::{CachedRoadmap, Provenance, load_or_build};
use crate::roadmap::graph::Control;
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
    Threshold(#[from] CriticalError),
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

pub(super) type BuildOutcome = Result<(CachedRoadmap, Provenance), Arc<JobError>>;
pub(super) type ThresholdOutcome = Result<(CachedRoadmap, usize), Arc<JobError>>;
/// The plans with and without avoidance.
pub type PlanOutcome = (
    Result<PlanResult, Arc<JobError>>,
    Result<PlanResult, Arc<JobError>>,
);

impl FivebarApp {
    pub(super) fn start_build(&mut self) {
        let (eps, threshold) = match (
            parse_opt(&self.eps_text, "ε"),
            parse_opt(&self.threshold_text, "T"),
        ) {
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
        self.build = Some((job, control));
        self.say("roadmap: loading from the cache or building…");
    }

    pub(super) fn start_plan(&mut self) {
        let (Some(s), Some(g), Some(r)) = (self.start, self.goal, self.roadmap.clone()) else {
            return self.say("plan: pick a start, a goal and build the roadmap first");
        };
        let design = self.design.clone();
        let control = Arc::new(Control::default());
        let c = control.clone();
        let job = Job::spawn("plan", "planning and shortening", move || {
            let planner = Planner::new(&design, &r.graph, &r.node_clearance, &r.keep);
            let run = |avoid: bool| -> Result<PlanResult, Arc<JobError>> {
                let seed = BuildOptions::default().seed;
                let options = ShortenOptions::for_plan(avoid, r.threshold, seed);
                let shortener =
                    Shortener::new(&design, options).map_err(|e| Arc::new(JobError::from(e)))?;
                planner
                    .plan_shortened(&s, &g, avoid, r.threshold, &shortener, &c)
                    .map_err(|e| Arc::new(JobError::from(e)))
            };
            (run(true), run(false))
        });
        self.plan_job = Some((job, control));
    }

    /// Block until the running build or plan is done (for tests and scripted use).
    pub fn wait_for_jobs(&mut self, timeout: Duration) {
        if let Some((job, _)) = &self.build
            && let Some(r) = job.wait(timeout)
        {
            self.finish_build(r);
        }
        if let Some((job, _)) = &self.plan_job
            && let Some(r) = job.wait(timeout)
        {
            self.finish_plan(r);
        }
        if let Some((job, _)) = &self.threshold_job
            && let Some(r) = job.wait(timeout)
        {
            self.finish_threshold(r);
        }
    }

    pub(super) fn finish_build(&mut self, r: BuildOutcome) {
        self.build = None;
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
                    roadmap.graph.nodes.len(),
                    roadmap.epsilon,
                    roadmap.threshold,
                );
                self.threshold_value = roadmap.threshold;
                self.coloring = Coloring::IoMode;
                let modes = self.install_roadmap(roadmap);
                self.say(format!("{line}; {modes}"));
            }
            Err(e) => self.fail(e),
        }
    }

    pub(super) fn finish_plan(&mut self, r: PlanOutcome) {
        self.plan_job = None;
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
        let path = r.0.as_ref().or(r.1.as_ref()).ok().map(|p| p.path.clone());
        self.anim = path.map(|p| Animation {
            frames: resample_by_arc_length(
                &p.iter().map(|z| Config { z: *z }).collect::<Vec<_>>(),
                600,
            ),
            t: 0.0,
            playing: false,
            speed: 0.2,
        });
        self.trajectory = r.0.as_ref().or(r.1.as_ref()).ok().map(|p| {
            crate::roadmap::trajectory::trajectory(
                &self.design,
                &p.path,
                crate::roadmap::plan::CROSSING_SPACING,
            )
        });
        self.plans = Some(r);
        self.rebuild_scene();
    }

    /// Re-prune at the slider's T from the stored clearance brackets (solving only the edges
    /// whose bracket contains T, on a worker).
    pub fn apply_threshold(&mut self) {
        let Some(r) = self.roadmap.clone() else {
            return;
        };
        let t = self.threshold_value;
        let (_, undecided) = crate::roadmap::graph::rethreshold(&r.edge_clearance, t);
        let control = Arc::new(Control::default());
        let c = control.clone();
        let design = self.design.clone();
        let job = Job::spawn(
            "threshold",
            format!("T = {t:.4}: solving {} edges", undecided.len()),
            move || {
                r.with_threshold(&design, t, &BuildOptions::default(), &c)
                    .map_err(|e| Arc::new(JobError::from(e)))
            },
        );
        self.threshold_job = Some((job, control));
    }

    pub(super) fn finish_threshold(&mut self, r: ThresholdOutcome) {
        self.threshold_job = None;
        match r {
            Ok((roadmap, solved)) => {
                let pruned = roadmap.keep.iter().filter(|k| !**k).count();
                let line = format!(
                    "T = {:.4}: {pruned} of {} edges pruned ({solved} solved anew, the rest from \
                     stored brackets)",
                    roadmap.threshold,
                    roadmap.keep.len(),
                );
                self.plans = None;
                self.anim = None;
                self.trajectory = None;
                let modes = self.install_roadmap(roadmap);
                self.say(format!("{line}; {modes}"));
            }
            Err(e) => self.fail(e),
        }
    }

    /// Make `roadmap` the current one: its modes, the scene; returns the mode counts as text.
    fn install_roadmap(&mut self, roadmap: CachedRoadmap) -> String {
        let modes = node_modes(&roadmap.graph, &roadmap.keep, &roadmap.crosses_output);
        let n = roadmap.graph.nodes.len();
        let min = min_mode_size(BuildOptions::default().min_mode_fraction, n);
        let line = format!(
            "{} input, {} output, {} io modes",
            modes.input.count_at_least(min),
            modes.output.count_at_least(min),
            modes.io.count_at_least(min)
        );
        self.modes = Some(modes);
        self.roadmap = Some(Arc::new(roadmap));
        self.rebuild_scene();
        line
    }

    /// Poll the jobs (non-blocking).
    pub(super) fn poll_jobs(&mut self) {
        if let Some(r) = self.build.as_ref().and_then(|(j, _)| j.try_take()) {
            self.finish_build(r);
        }
        if let Some(r) = self.plan_job.as_ref().and_then(|(j, _)| j.try_take()) {
            self.finish_plan(r);
        }
        if let Some(r) = self.threshold_job.as_ref().and_then(|(j, _)| j.try_take()) {
            self.finish_threshold(r);
        }
    }

    /// Whether a job is running.
    /// Whether a build, plan or re-pruning runs on the workers.
    pub fn is_busy(&self) -> bool {
        self.busy()
    }

    pub(super) fn busy(&self) -> bool {
        self.build.is_some() || self.plan_job.is_some() || self.threshold_job.is_some()
    }

    /// Record a failure: its message on the status line, the value in `last_error`.
    pub(super) fn fail(&mut self, e: Arc<JobError>) {
        self.say(e.to_string());
        self.last_error = Some(e);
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
