//! The state every panel reads and changes: the design, the roadmap and the planner held for
//! it, start, goal and the picked configurations, the plans, the animation along them, the
//! scene the picture shows, the worker jobs, the status line. Each panel keeps its own state
//! (text fields, sliders, what the pointer grabbed) in its own struct and is handed this one;
//! no panel reads another panel's fields.

use std::path::PathBuf;
use std::sync::Arc;

use super::animation::Animation;
use super::jobs::{JobError, Jobs, PlanOutcome, PlanningKit};
use super::live::LivePlanner;
use super::timing::TimedOutcome;
use super::worker::RenderWorker;
use crate::dynamics::{Dynamics, MassModel};
use crate::model::{Config, Design};
use crate::render::coloring::{Coloring, scene_points};
use crate::render::stages::{Stage, stage_scene};
use crate::render::{Gpu, Scene, ScenePath, palette};
use crate::roadmap::Roadmap;
use crate::roadmap::build::BuildOptions;
use crate::roadmap::trajectory::Trajectory;

/// Input-grid points per axis by default (about 20k configurations for the built-in designs).
pub const DEFAULT_GRID_PER_AXIS: usize = 120;
/// Largest input grid the app accepts (about 1.5M configurations at most).
pub const MAX_GRID_PER_AXIS: usize = 1000;
/// How long a dragged end point must rest before the exact check of its live plans starts.
pub const CHECK_AFTER_REST: std::time::Duration = std::time::Duration::from_millis(300);

/// What the picture shows besides the data: the colouring of the points, the method's stage
/// (instead of the normal picture; needs a roadmap) and the input grid of the picture's
/// sample of C before a roadmap is built.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewSettings {
    /// Colouring of the points.
    pub coloring: Coloring,
    /// The method's stage shown instead of the normal picture.
    pub stage: Option<Stage>,
    /// Input-grid points per axis (each assemblable (φ, ψ) gives its two configurations).
    pub grid_per_axis: usize,
}

/// The shared state (module doc).
pub struct Shared {
    /// The design shown.
    pub(super) design: Design,
    /// Cache folder for roadmaps and W.
    pub cache_dir: PathBuf,
    /// The roadmap, once built or loaded.
    pub(super) roadmap: Option<Arc<Roadmap>>,
    /// The planner and shorteners held for `roadmap` (made when it is installed).
    pub(super) planning: Option<Arc<PlanningKit>>,
    /// The worker that re-plans while an end point is dragged (on `planning`).
    pub(super) live: Option<LivePlanner>,
    /// Bumped whenever start or goal moves: plans carry the generation they were made for.
    pub(super) endpoints_generation: u64,
    /// Whether the shown plans passed the exact clearance check for the current end points
    /// (live plans, drawn while dragging, have not).
    pub(super) plans_certified: bool,
    /// When the exact check of the live plans is due (the end point rested, or was let go).
    pub(super) check_due: Option<std::time::Instant>,
    /// Wall time of the last live plan, milliseconds.
    pub(super) live_ms: Option<f64>,
    /// The context to wake when a worker has a result (set every frame).
    pub(super) repaint: Option<egui::Context>,
    /// Start configuration.
    pub start: Option<Config>,
    /// Goal configuration.
    pub goal: Option<Config>,
    /// The configurations of the last pick (IK or FK solutions, or a manifold point).
    pub(super) picks: Vec<Config>,
    /// Last plans (avoiding, not avoiding).
    pub plans: Option<PlanOutcome>,
    /// The design's dynamics under the motors panel's limits: what plans are timed with.
    pub(super) dynamics: Arc<Dynamics>,
    /// The last plans smoothed and timed (empty when none are).
    pub(super) timed: TimedOutcome,
    pub(super) anim: Option<Animation>,
    pub(super) trajectory: Option<Trajectory>,
    /// Status line (errors and results), newest last.
    pub status: Vec<String>,
    pub(super) last_error: Option<Arc<JobError>>,
    /// "start" or "goal" when the last plan found it inside the kerf (the plan panel offers
    /// to move it out by steepest ascent).
    pub kerf_offer: Option<&'static str>,
    pub(super) view: ViewSettings,
    pub(super) scene: Arc<Scene>,
    pub(super) scene_version: u64,
    pub(super) jobs: Jobs,
    /// File stem of exports (PNG, GIF, path CSV/JSON, design TOML).
    pub export_stem: String,
    /// The device the picture is drawn on (set by the picture on its first frame): exports
    /// render on it.
    pub(super) gpu: Option<Gpu>,
    /// The export thread (made on the first PNG or GIF export).
    pub(super) exporter: Option<RenderWorker>,
    /// The size the picture was last drawn at, pixels (0 before the first frame).
    pub(super) picture_size: [u32; 2],
}

impl Shared {
    /// The state for `design`, with nothing built or picked.
    pub(super) fn new(design: Design) -> Self {
        let mut shared = Self {
            dynamics: Arc::new(dynamics_of(&design)),
            timed: TimedOutcome::default(),
            scene: Arc::new(Scene::new(&design)),
            status: vec![format!("design `{}` loaded", design.name())],
            design,
            cache_dir: PathBuf::from(".fivebar-cache"),
            roadmap: None,
            planning: None,
            live: None,
            endpoints_generation: 0,
            plans_certified: false,
            check_due: None,
            live_ms: None,
            repaint: None,
            start: None,
            goal: None,
            picks: Vec::new(),
            plans: None,
            anim: None,
            trajectory: None,
            last_error: None,
            kerf_offer: None,
            view: ViewSettings {
                coloring: Coloring::WorkingMode,
                stage: None,
                grid_per_axis: DEFAULT_GRID_PER_AXIS,
            },
            scene_version: 0,
            jobs: Jobs::default(),
            export_stem: "fivebar-export".into(),
            gpu: None,
            exporter: None,
            picture_size: [0, 0],
        };
        shared.rebuild_scene();
        shared
    }

    /// Add a line to the status (the last 200 are kept).
    pub(super) fn say(&mut self, line: impl Into<String>) {
        self.status.push(line.into());
        if self.status.len() > 200 {
            self.status.remove(0);
        }
    }

    /// Record a failure: its message on the status line, the value in `last_error`.
    pub(super) fn fail(&mut self, e: Arc<JobError>) {
        self.say(e.to_string());
        self.last_error = Some(e);
    }

    /// The design shown.
    pub fn design(&self) -> &Design {
        &self.design
    }

    /// Replace the design: everything built, picked or planned for the old one goes.
    pub(super) fn set_design(&mut self, design: Design) {
        self.view.stage = None;
        self.dynamics = Arc::new(dynamics_of(&design));
        self.design = design;
        self.roadmap = None;
        self.planning = None;
        self.live = None;
        self.start = None;
        self.goal = None;
        self.drop_plans();
        self.picks.clear();
        if self.view.coloring.needs_roadmap() {
            self.view.coloring = Coloring::WorkingMode;
        }
        self.rebuild_scene();
        let name = self.design.name().to_string();
        self.say(format!("design `{name}` loaded"));
    }

    /// Forget the plans and everything drawn from them (the caller rebuilds the scene); a
    /// check running for them is cancelled.
    pub(super) fn drop_plans(&mut self) {
        self.plans = None;
        self.timed = TimedOutcome::default();
        self.plans_certified = false;
        self.anim = None;
        self.trajectory = None;
        self.check_due = None;
        self.cancel_check();
    }

    /// Cancel a plan job (the exact check) that is running: its result will not be shown.
    pub(super) fn cancel_check(&mut self) {
        if let Some((_, control)) = self.jobs.plan.take() {
            control.cancel();
        }
    }

    /// Whether the shown plans passed the exact check for the current end points.
    pub fn plans_certified(&self) -> bool {
        self.plans.is_some() && self.plans_certified
    }

    /// Start the exact check of the live plans now (the drag ended).
    pub(super) fn check_now(&mut self) {
        if self.check_due.is_some() {
            self.check_due = Some(std::time::Instant::now());
        }
    }

    /// Change what the picture shows; the scene is rebuilt when anything changed.
    pub(super) fn set_view(&mut self, view: ViewSettings) {
        if view != self.view {
            self.view = view;
            self.rebuild_scene();
        }
    }

    /// Set the input grid of the picture's sample (points per axis, 2 to
    /// [`MAX_GRID_PER_AXIS`]); the scene is rebuilt when no roadmap replaces the grid.
    pub(super) fn set_grid_per_axis(&mut self, n: usize) -> Result<(), String> {
        if !(2..=MAX_GRID_PER_AXIS).contains(&n) {
            return Err(format!(
                "grid points per axis must be 2 to {MAX_GRID_PER_AXIS}, got {n}"
            ));
        }
        if n != self.view.grid_per_axis {
            self.view.grid_per_axis = n;
            if self.roadmap.is_none() {
                self.rebuild_scene();
            }
        }
        Ok(())
    }

    /// Moves the start or goal the last plan found inside the kerf out of it, by steepest
    /// ascent of the clearance on C (what the shortener does with an end point inside the
    /// kerf; [`super::jobs::PlanningKit::leave_kerf`]), and plans again. Says what it did,
    /// or why it could not.
    pub fn leave_kerf(&mut self) {
        let Some(which) = self.kerf_offer.take() else {
            return;
        };
        let (Some(kit), Some(c)) = (
            self.planning.clone(),
            if which == "start" {
                self.start
            } else {
                self.goal
            },
        ) else {
            self.say(format!("kerf: no planner or no {which} yet"));
            return;
        };
        match kit.leave_kerf(&c) {
            Some(moved) => {
                let target = if which == "start" {
                    super::drag::DragTarget::Start
                } else {
                    super::drag::DragTarget::Goal
                };
                self.say(format!(
                    "kerf: moved the {which} out by steepest ascent of the clearance, P \
                     ({:.3}, {:.3}) → ({:.3}, {:.3}), {:.3} along C; planning again",
                    c.z[0],
                    c.z[1],
                    moved.z[0],
                    moved.z[1],
                    c.distance(&moved)
                ));
                self.set_endpoint(target, moved);
                self.start_plan();
            }
            None => self.say(format!(
                "kerf: the steepest ascent from the {which} stalled; move it by hand, plan at a \
                 smaller T, or plan without avoidance"
            )),
        }
    }

    /// Move start or goal (a drag). With a planner held and both end points set, the live
    /// planner re-plans for the new end points (drawn uncertified; a check running for the
    /// old ones is cancelled, and the exact check is due once the end point rests for
    /// [`CHECK_AFTER_REST`]); without one, a plan for other end points is dropped.
    pub(super) fn set_endpoint(&mut self, target: super::drag::DragTarget, c: Config) {
        match target {
            super::drag::DragTarget::Start => self.start = Some(c),
            super::drag::DragTarget::Goal => self.goal = Some(c),
        }
        self.endpoints_generation += 1;
        self.cancel_check();
        if let (Some(live), Some(s), Some(g)) = (&self.live, self.start, self.goal) {
            live.request(s, g, self.endpoints_generation, self.dynamics.clone());
            self.check_due = Some(std::time::Instant::now() + CHECK_AFTER_REST);
            if self.plans_certified {
                self.plans_certified = false;
                self.rebuild_scene();
            }
        } else if self.plans.is_some() {
            self.drop_plans();
            self.rebuild_scene();
            self.say("plan dropped: its end points moved (Plan again)");
        }
    }

    /// The dynamics plans are timed with (the design's mass model, the motors panel's limits).
    pub fn dynamics(&self) -> &Arc<Dynamics> {
        &self.dynamics
    }

    /// The timings of the shown plans.
    pub fn timed(&self) -> &TimedOutcome {
        &self.timed
    }

    /// New motors (mass model and limits): the shown plans are timed again on a worker.
    pub(super) fn set_motors(&mut self, model: MassModel) {
        self.dynamics = Arc::new(Dynamics::new(&self.design, model));
        self.start_retime();
    }

    /// The configuration the animation shows now.
    pub(super) fn current(&self) -> Option<Config> {
        self.anim.as_ref()?.current()
    }

    /// The scene from the design, the roadmap, the plans and the view settings.
    pub(super) fn rebuild_scene(&mut self) {
        // The camera the user turned the 3D view to survives new scenes.
        let orbit = self.scene.orbit;
        let min_mode_fraction = BuildOptions::default().min_mode_fraction;
        if let (Some(stage), Some(r)) = (self.view.stage, self.roadmap.clone()) {
            let path = self
                .plans
                .as_ref()
                .and_then(|(a, b)| a.as_ref().or(b.as_ref()).ok())
                .map(|p| p.path.clone());
            match stage_scene(&self.design, &r, path.as_deref(), stage, min_mode_fraction) {
                Ok(mut s) => {
                    s.draw_linkage = false;
                    s.orbit = orbit;
                    self.scene = Arc::new(s);
                    self.scene_version += 1;
                    return;
                }
                Err(e) => self.say(format!("stage: {e}")),
            }
        }
        let mut s = Scene::new(&self.design);
        s.draw_linkage = false;
        s.orbit = orbit;
        match scene_points(
            &self.design,
            self.roadmap.as_deref(),
            self.view.coloring,
            min_mode_fraction,
            self.view.grid_per_axis,
        ) {
            Ok((p, c, l)) => s.set_points(p, c, l),
            Err(e) => self.say(format!("colouring: {e}")),
        }
        s.splat_px = if s.points.len() > 20_000 { 1.5 } else { 2.4 };
        if let Some((a, b)) = &self.plans {
            // Uncertified (live) paths are drawn grey until the exact check has run.
            let grey = |c: crate::render::Rgba| {
                let y = (u16::from(c[0]) + u16::from(c[1]) + u16::from(c[2])) / 3;
                let y = ((y + 2 * 170) / 3) as u8;
                [y, y, y, c[3]]
            };
            let certified = self.plans_certified;
            for (r, color, label) in [
                (b, palette::PATH_NO_AVOID, "without"),
                (a, palette::PATH, "with"),
            ] {
                if let Ok(p) = r {
                    let timed = if label == "with" {
                        &self.timed.avoiding
                    } else {
                        &self.timed.free
                    };
                    let speed = match timed {
                        Some(Ok(t)) => speed_colors(&p.path, t),
                        _ => None,
                    };
                    s.paths.push(ScenePath {
                        configs: p.path.iter().map(|z| Config { z: *z }).collect(),
                        color: if certified { color } else { grey(color) },
                        label: format!(
                            "path {label} avoidance ({:.3}){}{}",
                            p.path_length,
                            if certified { "" } else { ", uncertified" },
                            speed.as_ref().map_or(String::new(), |(_, max)| format!(
                                "; in the workspace coloured by the speed of P, 0–{max:.2} m/s"
                            ))
                        ),
                        ellipses: label == "with",
                        point_colors: speed.map(|(c, _)| c).unwrap_or_default(),
                    });
                }
            }
        }
        self.scene = Arc::new(s);
        self.scene_version += 1;
    }
}

/// A colour per point of `path` by the end-effector speed |Ṗ| of its timed switch there
/// (viridis from 0 to the 95th percentile, so that a short burst does not flatten the
/// rest), and that speed, m/s.
fn speed_colors(
    path: &[[f64; 6]],
    timed: &crate::roadmap::timing::TimedPlan,
) -> Option<(Vec<crate::render::Rgba>, f64)> {
    let samples = &timed.samples;
    if samples.len() < 2 {
        return None;
    }
    // |Ṗ| between consecutive samples at the control rate.
    let speeds: Vec<f64> = samples
        .windows(2)
        .map(|w| {
            let dt = (w[1].t - w[0].t).max(f64::MIN_POSITIVE);
            (w[1].p[0] - w[0].p[0]).hypot(w[1].p[1] - w[0].p[1]) / dt
        })
        .collect();
    let mut sorted = speeds.clone();
    sorted.sort_by(f64::total_cmp);
    let max = sorted[(sorted.len() - 1) * 95 / 100];
    let mut s = 0.0;
    let mut out = Vec::with_capacity(path.len());
    for (k, z) in path.iter().enumerate() {
        if k > 0 {
            s += crate::model::config::distance(&path[k - 1], z);
        }
        let i = samples.partition_point(|p| p.s < s).min(speeds.len() - 1);
        out.push(palette::viridis(
            (speeds[i] / max.max(f64::MIN_POSITIVE)).min(1.0),
        ));
    }
    Some((out, max))
}

/// The design's mass model ([dynamics] of its file, else the defaults; a bad table falls back
/// to the defaults, and the motors panel says why).
fn dynamics_of(design: &Design) -> Dynamics {
    Dynamics::new(
        design,
        MassModel::of_design(design).unwrap_or_else(|_| MassModel::defaults(design)),
    )
}
