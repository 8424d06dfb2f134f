//! One design's measures: each a named field of [`DesignResult`], computed by the library's
//! own stages (the design check, the bottleneck search, the roadmap build with its exact
//! topology check, the workspace grid, the two case searches, a plan). A stage that fails
//! records its error in the result and the remaining stages that do not need it still run;
//! the study goes on with the next design.
//!
//! A result holds only what the design and the settings determine, so that the same design
//! gives the same bytes on any machine, thread count or scheduler; the wall time of each stage
//! goes into a separate [`DesignTimes`].

use std::sync::Arc;
use std::time::Instant;

use serde::{Deserialize, Serialize};

use crate::cases::ceiling_floor::ceiling_over_floor;
use crate::cases::ellipse_pair::ellipse_candidates;
use crate::dynamics::topp::TimingOptions;
use crate::dynamics::{Dynamics, MassModel};
use crate::model::{Design, DesignParams, PARAM_NAMES, WorkingMode};
use crate::progress::Control;
use crate::roadmap::build::{BuildOptions, build_roadmap_from, estimate_design_wfs};
use crate::roadmap::options::ThresholdRule;
use crate::roadmap::plan::Planner;
use crate::roadmap::shorten::Shortener;
use crate::roadmap::timing::time_path;
use crate::roadmap::topology::grid_topology;

use super::spec::{Measure, Study, TaskPoint};

/// Mode counts from the roadmap and from the exact topology.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModeCounts {
    /// Counted on the roadmap (components of at least the minimum size).
    pub roadmap: usize,
    /// Of the exact topology (grid of the torus).
    pub exact: usize,
    /// Whether the two agree mode for mode.
    pub agree: bool,
}

/// The roadmap measure.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RoadmapMeasure {
    /// ε.
    pub epsilon: f64,
    /// T.
    pub threshold: f64,
    /// Nodes.
    pub nodes: usize,
    /// Edges that follow C.
    pub edges: usize,
    /// Edges pruned at T.
    pub edges_pruned: usize,
    /// Input modes.
    pub input_modes: ModeCounts,
    /// Output modes.
    pub output_modes: ModeCounts,
    /// Input/output modes.
    pub io_modes: ModeCounts,
}

/// The workspace-area measure (a grid of the workspace square around A, the topology grid's
/// resolution; areas in squared length units).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WorkspaceMeasure {
    /// Area reachable in each working mode, in the order ++, +−, −+, −− (signs of ACP, BDF).
    pub area_per_working_mode: [f64; 4],
    /// Area of each output mode (connected region of one working mode), largest first, those
    /// of at least the minimum fraction.
    pub area_per_output_mode: Vec<f64>,
    /// Area reachable at all (the union over the modes).
    pub area_reachable: f64,
}

/// The best ceiling/floor pair.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CeilingFloorMeasure {
    /// Mean |y_floor − y_ceiling| over the overlap.
    pub gap_mean_abs: f64,
    /// Least y_floor − y_ceiling.
    pub gap_min: f64,
    /// Length of the overlap in x.
    pub overlap: f64,
    /// Families of the ceiling and the floor ("ACP"/"BDF").
    pub families: [String; 2],
    /// Pairs that qualified.
    pub qualifying_pairs: usize,
}

/// The best perpendicular-ellipse pair.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EllipsePairMeasure {
    /// The largest deviation from (4, 4, 90°) over its tolerance (≤ 1: as good as Table 1's
    /// rounding can tell).
    pub normalised_deviation: f64,
    /// Workspace point.
    pub point: [f64; 2],
    /// The two aspect ratios.
    pub aspect_ratios: [f64; 2],
    /// Angle between the major axes, degrees.
    pub angle_deg: f64,
}

/// The plan measure: the path avoiding I and the one that does not.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlanMeasure {
    /// Length of the shortened avoiding path (`None`: no avoiding path; see `error_avoiding`).
    pub length_avoiding: Option<f64>,
    /// Its exact least clearance to I.
    pub min_clearance_avoiding: Option<f64>,
    /// Output singularities it crosses.
    pub output_crossings_avoiding: Option<usize>,
    /// Homotopy paths that failed in its exact check (each counted as clearance 0).
    pub failed_paths_avoiding: Option<usize>,
    /// Why there is no avoiding path.
    pub error_avoiding: Option<String>,
    /// Length of the shortened path that may cross I.
    pub length_free: Option<f64>,
    /// Output singularities it crosses.
    pub output_crossings_free: Option<usize>,
    /// Why there is no such path.
    pub error_free: Option<String>,
    /// Switch time of the avoiding path, smoothed and timed under the base design's motors
    /// (`roadmap::timing`), s.
    #[serde(default)]
    pub switch_time_avoiding: Option<f64>,
    /// Its larger peak motor torque, N·m.
    #[serde(default)]
    pub peak_torque_avoiding: Option<f64>,
    /// Switch time of the free path (when it stays on one sheet of C ∖ I), s.
    #[serde(default)]
    pub switch_time_free: Option<f64>,
    /// Why a path could not be timed.
    #[serde(default)]
    pub timing_errors: Vec<String>,
}

/// A stage that failed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StageError {
    /// The measure (or "design").
    pub stage: String,
    /// The error, as the library words it.
    pub message: String,
}

/// One design's result: the `DIR/results/<key>.json` file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DesignResult {
    /// [`Study::result_key`] in hex (the file's name).
    pub key: String,
    /// The ten dimensions by name.
    pub params: DesignParams,
    /// Whether the dimensions make a valid design (lengths, assembly).
    pub assemblable: bool,
    /// W (the `wfs` measure, or when ε follows W).
    pub w: Option<f64>,
    /// The roadmap measure.
    pub roadmap: Option<RoadmapMeasure>,
    /// The workspace-area measure.
    pub workspace: Option<WorkspaceMeasure>,
    /// The ceiling/floor measure (`None` with an error when the design has no such pair).
    pub ceiling_floor: Option<CeilingFloorMeasure>,
    /// The ellipse-pair measure.
    pub ellipse_pair: Option<EllipsePairMeasure>,
    /// The plan measure.
    pub plan: Option<PlanMeasure>,
    /// Stages that failed, in order.
    pub errors: Vec<StageError>,
}

/// Wall time of each stage of one design, milliseconds (`DIR/times/<key>.json`).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct DesignTimes {
    /// The key of the result these times belong to.
    pub key: String,
    /// W.
    pub wfs_ms: f64,
    /// The roadmap build (W excluded).
    pub roadmap_ms: f64,
    /// The workspace grid.
    pub workspace_ms: f64,
    /// The ceiling/floor search.
    pub ceiling_floor_ms: f64,
    /// The ellipse-pair search.
    pub ellipse_pair_ms: f64,
    /// Planning (planner set-up, both plans, exact check).
    pub plan_ms: f64,
    /// The whole design.
    pub total_ms: f64,
}

impl DesignResult {
    /// The value of the column `name` of [`super::collect`]'s table (`None`: empty cell).
    /// Dimensions by their names; measures by `measure.field` (see [`COLUMNS`]).
    pub fn column(&self, name: &str) -> Option<f64> {
        if let Some(k) = PARAM_NAMES.iter().position(|n| *n == name) {
            return Some(self.params.to_array()[k]);
        }
        let b = |v: bool| f64::from(u8::from(v));
        let r = self.roadmap.as_ref();
        let ws = self.workspace.as_ref();
        let cf = self.ceiling_floor.as_ref();
        let el = self.ellipse_pair.as_ref();
        let pl = self.plan.as_ref();
        match name {
            "assemblable" => Some(b(self.assemblable)),
            "w" => self.w,
            "epsilon" => r.map(|r| r.epsilon),
            "threshold" => r.map(|r| r.threshold),
            "nodes" => r.map(|r| r.nodes as f64),
            "edges" => r.map(|r| r.edges as f64),
            "input_modes" => r.map(|r| r.input_modes.roadmap as f64),
            "input_modes_exact" => r.map(|r| r.input_modes.exact as f64),
            "output_modes" => r.map(|r| r.output_modes.roadmap as f64),
            "output_modes_exact" => r.map(|r| r.output_modes.exact as f64),
            "io_modes" => r.map(|r| r.io_modes.roadmap as f64),
            "io_modes_exact" => r.map(|r| r.io_modes.exact as f64),
            "modes_agree" => {
                r.map(|r| b(r.input_modes.agree && r.output_modes.agree && r.io_modes.agree))
            }
            "workspace_area" => ws.map(|w| w.area_reachable),
            "largest_output_mode_area" => ws.and_then(|w| w.area_per_output_mode.first().copied()),
            "output_mode_regions" => ws.map(|w| w.area_per_output_mode.len() as f64),
            "ceiling_floor_gap" => cf.map(|c| c.gap_mean_abs),
            "ceiling_floor_overlap" => cf.map(|c| c.overlap),
            "ellipse_deviation" => el.map(|e| e.normalised_deviation),
            "ellipse_angle_deg" => el.map(|e| e.angle_deg),
            "plan_length" => pl.and_then(|p| p.length_avoiding),
            "plan_clearance" => pl.and_then(|p| p.min_clearance_avoiding),
            "plan_crossings" => pl.and_then(|p| p.output_crossings_avoiding.map(|c| c as f64)),
            "plan_length_free" => pl.and_then(|p| p.length_free),
            "switch_time" => pl.and_then(|p| p.switch_time_avoiding),
            "peak_torque" => pl.and_then(|p| p.peak_torque_avoiding),
            "switch_time_free" => pl.and_then(|p| p.switch_time_free),
            "errors" => Some(self.errors.len() as f64),
            _ => None,
        }
    }
}

/// The measure columns of the collected table, after the ten dimensions.
pub const COLUMNS: [&str; 28] = [
    "assemblable",
    "w",
    "epsilon",
    "threshold",
    "nodes",
    "edges",
    "input_modes",
    "input_modes_exact",
    "output_modes",
    "output_modes_exact",
    "io_modes",
    "io_modes_exact",
    "modes_agree",
    "workspace_area",
    "largest_output_mode_area",
    "output_mode_regions",
    "ceiling_floor_gap",
    "ceiling_floor_overlap",
    "ellipse_deviation",
    "ellipse_angle_deg",
    "plan_length",
    "plan_clearance",
    "plan_crossings",
    "plan_length_free",
    "switch_time",
    "peak_torque",
    "switch_time_free",
    "errors",
];

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

/// The build options of a study's settings.
pub fn build_options(study: &Study) -> BuildOptions {
    let s = &study.settings;
    BuildOptions {
        epsilon: s.epsilon,
        factor: s
            .factor
            .unwrap_or(crate::roadmap::build::DEFAULT_EPSILON_FACTOR),
        threshold: s.threshold,
        threshold_rule: if s.paper_threshold {
            ThresholdRule::Radius
        } else {
            ThresholdRule::TwiceEpsilon
        },
        general_sampler: s.sampler == "general",
        seed: s.seed,
        ..BuildOptions::default()
    }
}

/// Computes one design's measures. `control` is checked between stages and handed to the
/// build; a cancelled design returns `None` (nothing is written for it).
pub fn measure_design(
    study: &Study,
    params: &DesignParams,
    control: &Control,
) -> Option<(DesignResult, DesignTimes)> {
    let start = Instant::now();
    let key = format!("{:016x}", study.result_key(params));
    let mut times = DesignTimes {
        key: key.clone(),
        ..DesignTimes::default()
    };
    let mut result = DesignResult {
        key,
        params: *params,
        assemblable: false,
        w: None,
        roadmap: None,
        workspace: None,
        ceiling_floor: None,
        ellipse_pair: None,
        plan: None,
        errors: Vec::new(),
    };
    let fail = |result: &mut DesignResult, stage: &str, e: &dyn std::fmt::Display| {
        result.errors.push(StageError {
            stage: stage.to_owned(),
            message: e.to_string(),
        });
    };
    let design = match Design::new(study.name.clone(), *params) {
        Ok(d) => d.with_dynamics_table(study.base.dynamics_table().cloned()),
        Err(e) => {
            fail(&mut result, "design", &e);
            times.total_ms = ms(start);
            return Some((result, times));
        }
    };
    result.assemblable = true;
    let wants = |m: Measure| study.measures.contains(&m);
    let options = build_options(study);
    let mut quiet = |_: &str| {};

    // W: needed by the build when ε follows it, or asked for.
    let needs_roadmap = wants(Measure::Roadmap) || wants(Measure::Plan);
    let mut wfs = None;
    if wants(Measure::Wfs) || (needs_roadmap && options.epsilon.is_none()) {
        let t = Instant::now();
        match estimate_design_wfs(&design, &options, &mut quiet) {
            Ok(e) => {
                result.w = e.w;
                wfs = Some(e);
            }
            Err(e) => fail(&mut result, "wfs", &e),
        }
        times.wfs_ms = ms(t);
    }
    if control.cancelled() {
        return None;
    }

    let mut roadmap = None;
    if needs_roadmap && (options.epsilon.is_some() || wfs.is_some()) {
        let t = Instant::now();
        match build_roadmap_from(&design, &options, wfs, &mut quiet, control) {
            Ok((r, report)) => {
                let t = &report.topology;
                let counts = |m: &crate::roadmap::mode_check::ModeCheck| ModeCounts {
                    roadmap: m.roadmap,
                    exact: m.exact,
                    agree: m.matches,
                };
                result.roadmap = Some(RoadmapMeasure {
                    epsilon: report.epsilon,
                    threshold: report.threshold,
                    nodes: report.nodes,
                    edges: report.edges,
                    edges_pruned: report.edges_pruned,
                    input_modes: counts(&t.input),
                    output_modes: counts(&t.output),
                    io_modes: counts(&t.io),
                });
                roadmap = Some(Arc::new(r));
            }
            Err(crate::roadmap::build::BuildError::Cancelled) => return None,
            Err(e) => fail(&mut result, "roadmap", &e),
        }
        times.roadmap_ms = ms(t);
    }
    if control.cancelled() {
        return None;
    }

    if wants(Measure::WorkspaceArea) {
        let t = Instant::now();
        result.workspace = Some(workspace_measure(
            &design,
            study.settings.topology_grid,
            options.min_mode_fraction,
        ));
        times.workspace_ms = ms(t);
    }
    if wants(Measure::CeilingFloor) {
        let t = Instant::now();
        match ceiling_over_floor(&design) {
            Ok(c) => {
                let best = &c.pairs[0];
                result.ceiling_floor = Some(CeilingFloorMeasure {
                    gap_mean_abs: best.gap_mean_abs,
                    gap_min: best.gap_min,
                    overlap: best.overlap,
                    families: [
                        c.arcs[best.ceiling].family.to_owned(),
                        c.arcs[best.floor].family.to_owned(),
                    ],
                    qualifying_pairs: c.qualifying_pairs,
                });
            }
            Err(e) => fail(&mut result, "ceiling_floor", &e),
        }
        times.ceiling_floor_ms = ms(t);
    }
    if wants(Measure::EllipsePair) {
        let t = Instant::now();
        match ellipse_candidates(&design, 4.0, 120) {
            Ok(r) => {
                let c = &r.candidates[r.chosen];
                result.ellipse_pair = Some(EllipsePairMeasure {
                    normalised_deviation: c.normalised_deviation,
                    point: c.point,
                    aspect_ratios: c.aspect_ratios,
                    angle_deg: c.angle_deg,
                });
            }
            Err(e) => fail(&mut result, "ellipse_pair", &e),
        }
        times.ellipse_pair_ms = ms(t);
    }
    if control.cancelled() {
        return None;
    }
    if let (true, Some(task), Some(r)) = (wants(Measure::Plan), &study.plan, roadmap) {
        let t = Instant::now();
        match plan_measure(&design, r, &task.start, &task.goal, options.seed, control) {
            Ok(p) => result.plan = Some(p),
            Err(e) => fail(&mut result, "plan", &e),
        }
        times.plan_ms = ms(t);
    }
    if control.cancelled() {
        return None;
    }
    times.total_ms = ms(start);
    Some((result, times))
}

/// Areas of the working modes and output modes on the workspace grid of `grid_topology`.
fn workspace_measure(design: &Design, n: usize, min_fraction: f64) -> WorkspaceMeasure {
    let topology = grid_topology(design, n, min_fraction);
    let n = topology.n;
    let p = design.params();
    let reach = p.l1 + design.coupler_radius();
    let h = 2.0 * reach / n as f64;
    let cell_area = h * h;
    let ws = &topology.output_from_workspace;
    let mut per_mode = [0.0; 4];
    let mut reachable = vec![false; n * n];
    for (k, label) in ws.labels.iter().enumerate() {
        if *label != u32::MAX {
            per_mode[k / (n * n)] += cell_area;
            reachable[k % (n * n)] = true;
        }
    }
    WorkspaceMeasure {
        area_per_working_mode: per_mode,
        area_per_output_mode: ws.sizes[..ws.count]
            .iter()
            .map(|s| *s as f64 * cell_area)
            .collect(),
        area_reachable: reachable.iter().filter(|r| **r).count() as f64 * cell_area,
    }
}

fn plan_measure(
    design: &Design,
    roadmap: Arc<crate::roadmap::Roadmap>,
    start: &TaskPoint,
    goal: &TaskPoint,
    seed: u64,
    control: &Control,
) -> Result<PlanMeasure, String> {
    let config = |p: &TaskPoint| {
        let [left, right] = p.signs().expect("validated mode");
        design
            .ik_in_mode(p.x, p.y, WorkingMode { left, right })
            .map_err(|e| format!("task point ({}, {}) {}: {e}", p.x, p.y, p.mode))
    };
    let (start, goal) = (config(start)?, config(goal)?);
    let threshold = roadmap.threshold();
    let planner = Planner::new(design, roadmap);
    let (avoiding, free) =
        Shortener::for_plans(design, threshold, seed).map_err(|e| e.to_string())?;
    let mut m = PlanMeasure {
        length_avoiding: None,
        min_clearance_avoiding: None,
        output_crossings_avoiding: None,
        failed_paths_avoiding: None,
        error_avoiding: None,
        length_free: None,
        output_crossings_free: None,
        error_free: None,
        switch_time_avoiding: None,
        peak_torque_avoiding: None,
        switch_time_free: None,
        timing_errors: Vec::new(),
    };
    // Timed under the design's motors ([dynamics] of the base design, else the defaults).
    let dynamics = MassModel::of_design(design)
        .map(|m| Dynamics::new(design, m))
        .map_err(|e| e.to_string())?;
    let limits = dynamics.model().limits;
    let time = |path: &[[f64; 6]], checker: Option<&Shortener>| {
        time_path(&dynamics, path, &limits, &TimingOptions::default(), checker)
    };
    match planner.plan_shortened(&start, &goal, true, &avoiding, control) {
        Ok(p) => {
            m.length_avoiding = Some(p.path_length);
            m.output_crossings_avoiding = Some(p.output_crossings.total);
            if let Some(s) = &p.shortening {
                m.min_clearance_avoiding = s.min_clearance;
                m.failed_paths_avoiding = Some(s.failed_paths);
            }
            match time(&p.path, Some(&avoiding)) {
                Ok(t) => {
                    m.switch_time_avoiding = Some(t.duration_s);
                    m.peak_torque_avoiding = Some(t.peak_torque[0].max(t.peak_torque[1]));
                }
                Err(e) => m.timing_errors.push(format!("avoiding: {e}")),
            }
        }
        Err(e) => m.error_avoiding = Some(e.to_string()),
    }
    match planner.plan_shortened(&start, &goal, false, &free, control) {
        Ok(p) => {
            m.length_free = Some(p.path_length);
            m.output_crossings_free = Some(p.output_crossings.total);
            match time(&p.path, None) {
                Ok(t) => m.switch_time_free = Some(t.duration_s),
                Err(e) => m.timing_errors.push(format!("free: {e}")),
            }
        }
        Err(e) => m.error_free = Some(e.to_string()),
    }
    Ok(m)
}
