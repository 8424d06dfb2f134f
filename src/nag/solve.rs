//! Tracking batches of paths to their end points, classifying every end point, and the
//! total-degree start system.
//!
//! Every path ends in exactly one [`PathStatus`]: nonsingular, singular, at infinity, or failed
//! with its reason. [`SolveResult::counts`] adds them up; nothing is dropped.
//!
//! Classification (documented tolerances):
//! - a finite end point is **nonsingular** when Newton's method at t = 0 brings its update
//!   below `accept_tol` = 1e-10 relative (refinement goes on towards `refine_tol` = 1e-13
//!   until the update stalls at the rounding floor ε·κ), and the relative condition number
//!   κ∞(R ∂H/∂x D) (rows equilibrated, columns scaled by max(1, |x_j|)) is below
//!   `singular_condition` = 1e10: beyond that double precision leaves fewer than ~6 correct
//!   digits and the point is treated as singular;
//! - **at infinity**: in a projective chart, |x_h| ≤ `at_infinity_tol` · ‖x_group‖∞ for the
//!   homogenising coordinate x_h of some variable group (affine norm ≳ 1e8), or a valuation
//!   x_h ~ t^v with v > 0 measured over decades of t (see `infinity_valuation`); in affine
//!   coordinates, the path passed the tracker's divergence bound;
//! - **real**: a finite solution x with ‖Im x‖∞ ≤ `real_tol` · (1 + ‖x‖∞) (1e-8 by default,
//!   well above the ~1e-14·κ accuracy of a refined nonsingular point).
//!
//! Paths the Padé tracker fails on are tracked once more with RK4 (marked `retracked`).
//! Paths are independent, so sequential and parallel runs give identical results. A caller
//! with a cheaper way to finish a path than the endgame (the five-bar's affine distance
//! paths, refined in their projective chart) turns it off ([`SolveOptions::endgame`]) and
//! gets the path back as [`PathFailure::EndgameSkipped`], then classifies its end point with
//! [`refine_end_point`]: the direct track's rule, and a finite point whose Newton update
//! reaches only the tracking tolerance (κ below `singular_condition`) called ill-conditioned,
//! `Singular { winding: 1 }`, as the endgame would conclude.
//!
//! Why one file, past the ~600 lines a file may have: tracking a batch, re-tracking end points that
//! coincide, the endgame hand-over, detours of failed parameter paths and the classification
//! of every end point all read and write the same per-path record ([`PathResult`]) under one
//! rule — every path ends in exactly one status and nothing is dropped — which stays checkable
//! only when every place that sets a status is in view.

use rayon::prelude::*;

use crate::poly::Poly;

use super::C64;
use super::endgame::{CauchyOptions, EndgameFailure, cauchy_endgame};
use super::homotopy::{Homotopy, StartSystem, StraightLineHomotopy};
use super::linalg::norm_inf;
use super::rng::Rng;
use super::system::PolySystem;
use super::tracker::{NewtonReport, PredictorKind, TrackFailure, Tracker, TrackerOptions};

pub use super::parallelism::Parallelism;

/// Settings for tracking and classifying paths.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolveOptions {
    /// The path tracker.
    pub tracker: TrackerOptions,
    /// The Cauchy endgame.
    pub cauchy: CauchyOptions,
    /// t at which the endgame zone begins.
    pub endgame_start: f64,
    /// Newton tolerance for end points (relative): refinement stops here.
    pub refine_tol: f64,
    /// Newton accuracy an end point must reach to count as converged (relative).
    pub accept_tol: f64,
    /// Newton iterations for end points.
    pub refine_iters: usize,
    /// κ∞ at or above which an end point is singular.
    pub singular_condition: f64,
    /// Relative size of the homogenising coordinate at or below which a point is at infinity.
    pub at_infinity_tol: f64,
    /// Relative imaginary part at or below which a solution is real.
    pub real_tol: f64,
    /// Relative distance under which two end points are the same solution.
    pub same_point_tol: f64,
    /// Whether a path whose direct track does not end at a refined nonsingular point goes on
    /// to the endgame (the default). Off, such a path ends as
    /// [`PathFailure::EndgameSkipped`] with its last point, for a caller that has a cheaper
    /// way to finish it (the five-bar's affine distance paths: [`super::critical`]).
    pub endgame: bool,
}

impl Default for SolveOptions {
    fn default() -> Self {
        Self {
            tracker: TrackerOptions::default(),
            cauchy: CauchyOptions::default(),
            endgame_start: 0.1,
            refine_tol: 1e-13,
            accept_tol: 1e-10,
            refine_iters: 8,
            singular_condition: 1e10,
            at_infinity_tol: 1e-8,
            real_tol: 1e-8,
            same_point_tol: 1e-8,
            endgame: true,
        }
    }
}

/// How the homotopy's coordinates map to the solutions reported.
#[derive(Clone, Debug, PartialEq)]
pub enum Coordinates {
    /// The coordinates are the affine variables.
    Affine,
    /// Projective charts: per group, (index of the homogenising coordinate, indices of the
    /// group's affine variables). Affine variable i (an index below the number of affine
    /// variables) has the value x_i / x_h of its group.
    Projective(Vec<(usize, Vec<usize>)>),
}

impl Coordinates {
    /// Number of affine variables.
    fn n_affine(&self, n: usize) -> usize {
        match self {
            Coordinates::Affine => n,
            Coordinates::Projective(groups) => groups.iter().map(|(_, v)| v.len()).sum(),
        }
    }

    /// Affine solution, or `None` if at infinity.
    pub fn dehomogenize(&self, x: &[C64], at_infinity_tol: f64) -> Option<Vec<C64>> {
        match self {
            Coordinates::Affine => Some(x.to_vec()),
            Coordinates::Projective(groups) => {
                let mut out = vec![C64::default(); self.n_affine(x.len())];
                for (h, vars) in groups {
                    let scale = vars
                        .iter()
                        .map(|&i| x[i].norm())
                        .fold(x[*h].norm(), f64::max);
                    if x[*h].norm() <= at_infinity_tol * scale {
                        return None;
                    }
                    for &i in vars {
                        out[i] = x[i] / x[*h];
                    }
                }
                Some(out)
            }
        }
    }
}

/// Why a path failed.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum PathFailure {
    /// The tracker stopped before the endgame zone.
    #[error("tracking failed: {0}")]
    Track(TrackFailure),
    /// The endgame did not converge.
    #[error("endgame failed: {0}")]
    Endgame(EndgameFailure),
    /// The path reached the endgame zone but not a refined nonsingular end point, and
    /// [`SolveOptions::endgame`] was off: it stopped at `t` (0 if the track reached the end
    /// and only the refinement fell short). Not a tracking failure: it is neither re-tracked
    /// with RK4 nor detoured.
    #[error("no endgame run (SolveOptions::endgame off); the path stopped at t = {t}")]
    EndgameSkipped {
        /// Where the track stopped.
        t: C64,
    },
    /// The path ended on a solution another path of the batch also ended on, and neither
    /// re-tracking the group nor a second solve of the target supplied the solution missing:
    /// this path reports it rather than a copy ([`duplicate_groups`]; the distance solves of
    /// `super::critical`).
    #[error("the path ended on another path's solution, also when re-tracked")]
    Duplicate,
}

/// Where a path ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PathStatus {
    /// A finite, nonsingular solution.
    Nonsingular,
    /// A finite singular solution, with the endgame's winding number (1 if the direct track
    /// reached it).
    Singular {
        /// Winding number.
        winding: usize,
    },
    /// The path went to infinity.
    AtInfinity,
    /// The path failed.
    Failed(PathFailure),
}

impl PathStatus {
    /// Whether the path ended at a finite point (nonsingular or singular).
    pub fn is_finite(&self) -> bool {
        matches!(self, Self::Nonsingular | Self::Singular { .. })
    }
}

/// One tracked path.
#[derive(Clone, Debug, PartialEq)]
pub struct PathResult {
    /// Index of the start solution.
    pub index: usize,
    /// Classification.
    pub status: PathStatus,
    /// End point in the homotopy's coordinates (last point reached for failed paths).
    pub endpoint: Vec<C64>,
    /// The affine solution for finite end points.
    pub solution: Option<Vec<C64>>,
    /// κ∞(∂H/∂x) at the end point.
    pub condition: f64,
    /// ‖H(x, 0)‖∞ at the end point.
    pub residual: f64,
    /// Accepted steps, all segments.
    pub steps: usize,
    /// Rejected steps, all segments.
    pub rejected_steps: usize,
    /// Whether the path was re-tracked with tighter settings (after two paths met).
    pub retracked: bool,
}

impl PathResult {
    /// Whether this is a finite nonsingular solution.
    pub fn is_nonsingular(&self) -> bool {
        matches!(self.status, PathStatus::Nonsingular)
    }

    /// Whether the path failed on the way (tracking or endgame), the kind of failure
    /// re-tracked with RK4 and detoured; not [`PathFailure::EndgameSkipped`] or
    /// [`PathFailure::Duplicate`].
    pub fn failed_on_the_way(&self) -> bool {
        matches!(
            self.status,
            PathStatus::Failed(PathFailure::Track(_) | PathFailure::Endgame(_))
        )
    }

    /// This solution, found by another route, in the place of `slot`, the path at `index`:
    /// its index and step counts, marked `retracked`.
    pub fn in_place_of(self, index: usize, slot: &PathResult) -> PathResult {
        PathResult {
            index,
            steps: slot.steps,
            rejected_steps: slot.rejected_steps,
            retracked: true,
            ..self
        }
    }

    /// The affine solution of a finite end point (`None` for paths at infinity or failed).
    pub fn finite_solution(&self) -> Option<&Vec<C64>> {
        self.solution.as_ref().filter(|_| self.status.is_finite())
    }

    /// Whether the solution is real (finite paths only), see the module docs.
    pub fn is_real(&self, real_tol: f64) -> bool {
        self.solution.as_ref().is_some_and(|x| {
            let im = x.iter().map(|v| v.im.abs()).fold(0.0, f64::max);
            im <= real_tol * (1.0 + norm_inf(x))
        })
    }
}

/// Counts of end points by class.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct PathCounts {
    /// Paths tracked.
    pub paths: usize,
    /// Finite end points (nonsingular + singular).
    pub finite: usize,
    /// Finite nonsingular end points.
    pub nonsingular: usize,
    /// Finite singular end points.
    pub singular: usize,
    /// Real among the nonsingular ones.
    pub real: usize,
    /// Paths to infinity.
    pub at_infinity: usize,
    /// Failed paths.
    pub failed: usize,
    /// Paths re-tracked with tighter settings.
    pub retracked: usize,
}

/// The outcome of tracking a batch.
#[derive(Clone, Debug, PartialEq)]
pub struct SolveResult {
    /// Every path, in start order.
    pub paths: Vec<PathResult>,
    /// The settings used.
    pub options: SolveOptions,
}

impl SolveResult {
    /// Counts by class.
    pub fn counts(&self) -> PathCounts {
        let mut c = PathCounts {
            paths: self.paths.len(),
            ..PathCounts::default()
        };
        for p in &self.paths {
            match p.status {
                PathStatus::Nonsingular => {
                    c.finite += 1;
                    c.nonsingular += 1;
                    if p.is_real(self.options.real_tol) {
                        c.real += 1;
                    }
                }
                PathStatus::Singular { .. } => {
                    c.finite += 1;
                    c.singular += 1;
                }
                PathStatus::AtInfinity => c.at_infinity += 1,
                PathStatus::Failed(_) => c.failed += 1,
            }
            if p.retracked {
                c.retracked += 1;
            }
        }
        c
    }

    /// The nonsingular end points in the homotopy's own coordinates (chart coordinates for
    /// projective homotopies), in path order: starts for a further homotopy.
    pub fn nonsingular_endpoints(&self) -> Vec<Vec<C64>> {
        self.paths
            .iter()
            .filter(|p| p.is_nonsingular())
            .map(|p| p.endpoint.clone())
            .collect()
    }

    /// The finite nonsingular solutions (affine), in path order.
    pub fn nonsingular_solutions(&self) -> Vec<Vec<C64>> {
        self.paths
            .iter()
            .filter(|p| p.is_nonsingular())
            .filter_map(|p| p.solution.clone())
            .collect()
    }

    /// Distinct finite solutions (affine; the same-point tolerance `same_point_tol`): fewer
    /// than `counts().finite` where paths ended on the same point (a multiple root, or a
    /// path jump not caught: [`duplicate_groups`]).
    pub fn distinct_finite(&self) -> usize {
        self.finite_point_set().len()
    }

    /// The distinct finite solutions (affine, the same-point tolerance `same_point_tol`).
    pub fn finite_point_set(&self) -> super::point_set::PointSet {
        let mut set = super::point_set::PointSet::new();
        for x in self.paths.iter().filter_map(PathResult::finite_solution) {
            set.insert(x.clone(), self.options.same_point_tol);
        }
        set
    }

    /// Mean accepted steps per path.
    pub fn mean_steps(&self) -> f64 {
        if self.paths.is_empty() {
            return 0.0;
        }
        self.paths.iter().map(|p| p.steps as f64).sum::<f64>() / self.paths.len() as f64
    }
}

/// Tracks one path from t = 1 to t = 0 and classifies its end point.
pub fn track_path<H: Homotopy>(
    tracker: &mut Tracker<'_, H>,
    index: usize,
    start: &[C64],
    coords: &Coordinates,
    options: &SolveOptions,
) -> PathResult {
    let mut x = start.to_vec();
    let mut steps = 0;
    let mut rejected = 0;
    let one = C64::new(1.0, 0.0);
    let zero = C64::new(0.0, 0.0);
    let te = C64::new(options.endgame_start, 0.0);
    let fail = |x: Vec<C64>, f: PathFailure, steps, rejected| PathResult {
        index,
        status: match f {
            PathFailure::Track(TrackFailure::Diverged { .. }) => PathStatus::AtInfinity,
            _ => PathStatus::Failed(f),
        },
        endpoint: x,
        solution: None,
        condition: f64::INFINITY,
        residual: f64::INFINITY,
        steps,
        rejected_steps: rejected,
        retracked: false,
    };
    // A finite end point (or one found at infinity by its chart), refined by `report`.
    let finished =
        |status, endpoint, solution, report: &NewtonReport, steps, rejected| PathResult {
            index,
            status,
            endpoint,
            solution,
            condition: report.condition,
            residual: report.residual,
            steps,
            rejected_steps: rejected,
            retracked: false,
        };
    // One pass from 1 to 0 that records the point at the start of the endgame zone on the
    // way (the endgame, if needed, starts there).
    let mut x_endgame = vec![zero; x.len()];
    let through = tracker.track_through(&mut x, one, te, zero, &mut x_endgame);
    steps += through.stats.accepted;
    rejected += through.stats.rejected;
    if !through.reached_mid {
        let e = through.result.expect_err("the end is past the checkpoint");
        return fail(x, PathFailure::Track(e), steps, rejected);
    }
    // Fast path: tracked straight to 0, refine; most end points are nonsingular.
    match through.result {
        Ok(()) => {
            let report = tracker.newton(&mut x, zero, options.refine_iters, options.refine_tol);
            if converged(&report, options) {
                let solution = coords.dehomogenize(&x, options.at_infinity_tol);
                let status = if solution.is_some() {
                    PathStatus::Nonsingular
                } else {
                    PathStatus::AtInfinity
                };
                return finished(status, x, solution, &report, steps, rejected);
            }
        }
        Err(e @ TrackFailure::Diverged { .. }) => {
            return fail(x, PathFailure::Track(e), steps, rejected);
        }
        Err(_) => {}
    }
    if !options.endgame {
        let t = through.result.err().map_or(zero, |e| e.t());
        return fail(x, PathFailure::EndgameSkipped { t }, steps, rejected);
    }
    // In a projective chart, a path to infinity has x_h(t) ~ t^v with v > 0: estimate v.
    if infinity_valuation(tracker, &x_endgame, coords, options).is_some() {
        return PathResult {
            index,
            status: PathStatus::AtInfinity,
            endpoint: x_endgame,
            solution: None,
            condition: f64::INFINITY,
            residual: f64::INFINITY,
            steps,
            rejected_steps: rejected,
            retracked: false,
        };
    }
    // Singular: Cauchy endgame from the start of the zone.
    let mut x = x_endgame;
    match cauchy_endgame(tracker, &mut x, options.endgame_start, &options.cauchy) {
        Ok(est) => {
            let mut xe = est.x;
            let report = tracker.newton(&mut xe.clone(), zero, 1, options.refine_tol);
            let solution = coords.dehomogenize(&xe, options.at_infinity_tol);
            let status = if solution.is_none() {
                PathStatus::AtInfinity
            } else if est.winding == 1 && report.condition < options.singular_condition {
                // A nonsingular point the direct track could not reach cleanly: refine it.
                let r = tracker.newton(&mut xe, zero, options.refine_iters, options.refine_tol);
                if converged(&r, options) {
                    PathStatus::Nonsingular
                } else {
                    PathStatus::Singular { winding: 1 }
                }
            } else {
                PathStatus::Singular {
                    winding: est.winding,
                }
            };
            let solution = coords.dehomogenize(&xe, options.at_infinity_tol);
            finished(status, xe, solution, &report, steps, rejected)
        }
        Err(e) => fail(x, PathFailure::Endgame(e), steps, rejected),
    }
}

/// Newton refinement at t = 0 of `x` (in `homotopy`'s coordinates), a point where a path's
/// direct track reached t = 0 (in these or other coordinates), classified like the end of
/// [`track_path`]'s direct track: **nonsingular** if Newton's update reaches `accept_tol`
/// with κ below `singular_condition` at a finite point; a finite point whose update only
/// reaches the tracking tolerance (`tracker.corrector_tol`), κ below `singular_condition`,
/// is **ill-conditioned**: `Singular { winding: 1 }` (what the Cauchy endgame concludes for
/// it, at many times the cost); anything else `None`. The result has `index`, steps 0 and is
/// not `retracked`. For a caller that knows the track reached t = 0 (the five-bar's affine
/// distance paths, refined in their projective chart).
pub fn refine_end_point<H: Homotopy>(
    homotopy: &H,
    mut x: Vec<C64>,
    coords: &Coordinates,
    options: &SolveOptions,
    index: usize,
) -> Option<PathResult> {
    let mut tracker = Tracker::new(homotopy, options.tracker);
    let zero = C64::new(0.0, 0.0);
    let report = tracker.newton(&mut x, zero, options.refine_iters, options.refine_tol);
    let status = if converged(&report, options) {
        PathStatus::Nonsingular
    } else if report.condition < options.singular_condition
        && report.accuracy <= options.tracker.corrector_tol
    {
        PathStatus::Singular { winding: 1 }
    } else {
        return None;
    };
    let solution = coords.dehomogenize(&x, options.at_infinity_tol)?;
    Some(PathResult {
        index,
        status,
        endpoint: x,
        solution: Some(solution),
        condition: report.condition,
        residual: report.residual,
        steps: 0,
        rejected_steps: 0,
        retracked: false,
    })
}

/// A refined end point is nonsingular when κ is below `singular_condition` and Newton's
/// update reached `accept_tol`. (Accepting the floor 100 ε κ instead, for ill-conditioned
/// points, was tried and let slowly converging points at infinity of cyclic-5 pass as 20 extra
/// "solutions"; ill-conditioned finite points are reported as singular instead.)
fn converged(report: &NewtonReport, options: &SolveOptions) -> bool {
    report.condition < options.singular_condition && report.accuracy <= options.accept_tol
}

/// min over groups of |x_h| / ‖x_group‖∞ (1 in affine coordinates).
fn homogenizing_size(x: &[C64], coords: &Coordinates) -> f64 {
    match coords {
        Coordinates::Affine => 1.0,
        Coordinates::Projective(groups) => groups
            .iter()
            .map(|(h, vars)| {
                let scale = vars
                    .iter()
                    .map(|&i| x[i].norm())
                    .fold(x[*h].norm(), f64::max);
                x[*h].norm() / scale
            })
            .fold(f64::INFINITY, f64::min),
    }
}

/// Walks the path radially from t_e towards 0 by decades and estimates the valuation v of the
/// homogenising coordinate, x_h ~ t^v. Returns `Some(v)` when the last two estimates agree to
/// 0.05 and v > 0.02: the path goes to infinity. (A finite end point has v → 0 like t.)
///
/// When the tracker cannot follow the path further (a path to infinity becomes ever worse
/// conditioned in the chart) after the homogenising coordinate has shrunk below
/// [`NEAR_INFINITY`] relative (affine norm ≳ 1e4) with a positive valuation estimate, or when
/// the estimate from the part of the decade it did follow agrees with the previous one, the
/// path is at infinity too: a finite end point keeps x_h of order one in the random chart.
/// Without these rules 16 (RK4) or 51 (Padé) of cyclic-7's 5040 paths ended as endgame
/// failures.
fn infinity_valuation<H: Homotopy>(
    tracker: &mut Tracker<'_, H>,
    x_endgame: &[C64],
    coords: &Coordinates,
    options: &SolveOptions,
) -> Option<f64> {
    if matches!(coords, Coordinates::Affine) {
        return None;
    }
    let mut x = x_endgame.to_vec();
    let mut t = options.endgame_start;
    let mut prev_log_h = homogenizing_size(&x, coords).ln();
    let mut vals: Vec<f64> = Vec::new();
    for _ in 0..8 {
        let t_next = t * 0.1;
        let tracked = tracker.track(&mut x, C64::new(t, 0.0), C64::new(t_next, 0.0));
        // `x` is at t_next, or where the tracker stopped: then a partial decade.
        let t_reached = match &tracked {
            Ok(_) => t_next,
            Err(e) => e.t().norm(),
        };
        if t_reached < 0.5 * t {
            let log_h = homogenizing_size(&x, coords).ln();
            vals.push((log_h - prev_log_h) / (t_reached / t).ln());
            prev_log_h = log_h;
            if let [.., a, b] = vals[..]
                && (a - b).abs() < 0.05
                && b > 0.02
            {
                return Some(b);
            }
        }
        if tracked.is_err() {
            let v_max = vals.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            return (prev_log_h <= NEAR_INFINITY.ln() && v_max > 0.02).then_some(v_max);
        }
        t = t_next;
    }
    None
}

/// Relative size of the homogenising coordinate below which a path the tracker cannot follow
/// further is taken to be at infinity (see [`infinity_valuation`]).
pub const NEAR_INFINITY: f64 = 1e-4;

/// Tracks every start solution and classifies every end point. Two nonsingular end points that
/// coincide mean that a path jumped: both are re-tracked once with a quarter of the step size
/// and a tighter corrector, and marked `retracked`.
pub fn track_paths<H: Homotopy>(
    homotopy: &H,
    starts: &[Vec<C64>],
    coords: &Coordinates,
    options: &SolveOptions,
    par: Parallelism,
) -> SolveResult {
    let track_all = |opts: SolveOptions, idx: &[usize]| -> Vec<PathResult> {
        let one = |tr: &mut Tracker<'_, H>, i: usize| track_path(tr, i, &starts[i], coords, &opts);
        match par {
            Parallelism::Sequential => {
                let mut tr = Tracker::new(homotopy, opts.tracker);
                idx.iter().map(|&i| one(&mut tr, i)).collect()
            }
            _ => par.install(|| {
                idx.par_iter()
                    .map_init(|| Tracker::new(homotopy, opts.tracker), |tr, &i| one(tr, i))
                    .collect()
            }),
        }
    };
    let all: Vec<usize> = (0..starts.len()).collect();
    let mut paths = track_all(*options, &all);

    // A path the Padé tracker could not follow (rare: near-singular starts, where its
    // simplified corrector and series step control are at a disadvantage) is tracked once
    // more with the RK4 predictor and full Newton; it is marked `retracked` either way.
    if options.tracker.predictor == PredictorKind::Pade {
        let failed: Vec<usize> = all
            .iter()
            .copied()
            .filter(|&i| paths[i].failed_on_the_way())
            .collect();
        if !failed.is_empty() {
            let rk4 = SolveOptions {
                tracker: options.tracker.as_rk4(),
                ..*options
            };
            for mut p in track_all(rk4, &failed) {
                p.retracked = true;
                let i = p.index;
                paths[i] = p;
            }
        }
    }

    let clashes = clashing_paths(&paths, options.same_point_tol);
    if !clashes.is_empty() {
        let mut strict = *options;
        strict.tracker.max_step *= 0.25;
        strict.tracker.initial_step *= 0.25;
        strict.tracker.corrector_tol = strict.tracker.corrector_tol.min(1e-12);
        strict.tracker.corrector_tol_before_endgame =
            strict.tracker.corrector_tol_before_endgame.min(1e-12);
        for mut p in track_all(strict, &clashes) {
            p.retracked = true;
            let i = p.index;
            paths[i] = p;
        }
    }
    SolveResult {
        paths,
        options: *options,
    }
}

/// Indices of nonsingular end points that coincide with another one.
fn clashing_paths(paths: &[PathResult], tol: f64) -> Vec<usize> {
    // The pairs (i, j), j < i, with ‖x_i − x_j‖∞ ≤ tol · (1 + ‖x_i‖∞), found through the
    // window search of a PointSet instead of a scan over every earlier end point.
    let mut out = Vec::new();
    let mut earlier = super::point_set::PointSet::new();
    let mut index_of: Vec<usize> = Vec::new();
    for (i, a) in paths.iter().enumerate() {
        if !a.is_nonsingular() {
            continue;
        }
        let mut hit = false;
        for j in earlier.near(&a.endpoint, tol) {
            out.push(index_of[j]);
            hit = true;
        }
        if hit {
            out.push(i);
        }
        earlier.push(a.endpoint.clone());
        index_of.push(a.index);
    }
    out.sort_unstable();
    out.dedup();
    out
}

/// The groups (positions in `paths`, ascending; groups in order of their first member) of
/// finite paths whose affine solutions coincide (‖x_i − x_j‖∞ ≤ `tol` · (1 + ‖x_i‖∞), linked
/// transitively), each with at least one nonsingular member. A nonsingular solution is simple,
/// so only one path of a generic homotopy ends there: two that do mean one jumped, and a
/// solution is missing. Unlike the batch's clash check this looks at every finite end point,
/// also those finished by a fallback (re-tracked, refined in another chart, endgame). Groups
/// of singular points only are left out: several paths legitimately end at a multiple root.
pub fn duplicate_groups(paths: &[PathResult], tol: f64) -> Vec<Vec<usize>> {
    let mut set = super::point_set::PointSet::new();
    let mut owner: Vec<usize> = Vec::new();
    // Union-find over positions, each root the group's smallest position.
    let mut root: Vec<usize> = (0..paths.len()).collect();
    fn find(root: &mut [usize], mut i: usize) -> usize {
        while root[i] != i {
            root[i] = root[root[i]];
            i = root[i];
        }
        i
    }
    for (i, p) in paths.iter().enumerate() {
        let Some(x) = p.finite_solution() else {
            continue;
        };
        let near: Vec<usize> = set.near(x, tol).map(|j| owner[j]).collect();
        for j in near {
            let (a, b) = (find(&mut root, i), find(&mut root, j));
            root[a.max(b)] = a.min(b);
        }
        set.push(x.clone());
        owner.push(i);
    }
    let mut groups: Vec<Vec<usize>> = Vec::new();
    let mut group_of = vec![usize::MAX; paths.len()];
    for i in 0..paths.len() {
        let r = find(&mut root, i);
        if r != i {
            if group_of[r] == usize::MAX {
                group_of[r] = groups.len();
                groups.push(vec![r]);
            }
            groups[group_of[r]].push(i);
        }
    }
    groups.retain(|g| g.iter().any(|&i| paths[i].is_nonsingular()));
    groups.sort_unstable_by_key(|g| g[0]);
    groups
}

/// A total-degree homotopy for a square system of real polynomials in n variables (no
/// parameters), in a random projective chart: the system is homogenised with x_n, the chart is
/// a·(x_0..x_n) = 1 with random complex a, the start system is x_i^{d_i} − x_n^{d_i}, and γ is
/// random. Returns the homotopy, its Π d_i start solutions and the coordinates.
pub fn total_degree_homotopy(
    polys: &[Poly],
    rng: &mut Rng,
) -> (StraightLineHomotopy, Vec<Vec<C64>>, Coordinates) {
    let n = polys.len();
    assert!(
        polys.iter().all(|p| p.n_vars() == n),
        "total-degree homotopy needs a square system"
    );
    let degrees: Vec<u32> = polys.iter().map(Poly::degree).collect();
    let chart: Vec<C64> = (0..=n).map(|_| rng.complex_normal()).collect();
    let mut target = PolySystem::new(n + 1, 0);
    for p in polys {
        target.push_poly(&homogenize(p, n));
    }
    target.push_linear(&chart, C64::new(-1.0, 0.0));
    let mut start = PolySystem::new(n + 1, 0);
    for (i, &d) in degrees.iter().enumerate() {
        let mut ei = vec![0; n + 1];
        ei[i] = d;
        let mut eh = vec![0; n + 1];
        eh[n] = d;
        start.push_terms(&[(C64::new(1.0, 0.0), ei), (C64::new(-1.0, 0.0), eh)]);
    }
    start.push_linear(&chart, C64::new(-1.0, 0.0));
    let total: usize = degrees.iter().map(|&d| d as usize).product();
    let mut starts = Vec::with_capacity(total);
    let mut digits = vec![0u32; n];
    for _ in 0..total {
        let mut x: Vec<C64> = digits
            .iter()
            .zip(&degrees)
            .map(|(&k, &d)| {
                C64::from_polar(1.0, std::f64::consts::TAU * f64::from(k) / f64::from(d))
            })
            .collect();
        x.push(C64::new(1.0, 0.0));
        let s: C64 = chart.iter().zip(&x).map(|(a, v)| a * v).sum();
        for v in &mut x {
            *v /= s;
        }
        starts.push(x);
        for (dig, &d) in digits.iter_mut().zip(&degrees) {
            *dig += 1;
            if *dig < d {
                break;
            }
            *dig = 0;
        }
    }
    let homotopy = StraightLineHomotopy {
        start: StartSystem::Poly(start),
        target,
        gamma: rng.unit_complex(),
    };
    (
        homotopy,
        starts,
        Coordinates::Projective(vec![(n, (0..n).collect())]),
    )
}

/// Homogenises `p` (in n variables) with a new last variable to its total degree.
pub fn homogenize(p: &Poly, n: usize) -> Poly {
    let d = p.degree();
    let mut out = Poly::zero(n + 1);
    for (e, c) in p.terms() {
        let mut e2 = e.clone();
        e2.push(d - e.iter().sum::<u32>());
        out.add_term(e2, c);
    }
    out
}

/// Solves a square real system by the total-degree homotopy.
pub fn solve_total_degree(
    polys: &[Poly],
    seed: u64,
    options: &SolveOptions,
    par: Parallelism,
) -> SolveResult {
    let mut rng = Rng::new(seed);
    let (h, starts, coords) = total_degree_homotopy(polys, &mut rng);
    track_paths(&h, &starts, &coords, options, par)
}

/// Detours tried for a parameter-homotopy path that failed on the straight segment.
pub const MAX_DETOURS: usize = 3;

/// Tracks `starts` from parameters `p_start` to `p_target` along the straight segment; each
/// path that fails is re-tracked along a detour p_start → p_mid → p_target through a random
/// complex p_mid (seeded by the path index, so results stay deterministic), up to
/// [`MAX_DETOURS`] times. The segment can pass close to parameters where solutions meet at
/// infinity (for the five-bar, near isotropic directions); a different route avoids them with
/// probability one. Re-tracked paths are marked `retracked`; paths that fail every route stay
/// failed and are counted.
pub fn track_parameter_paths(
    system: &PolySystem,
    coords: &Coordinates,
    p_start: &[C64],
    p_target: &[C64],
    starts: &[Vec<C64>],
    options: &SolveOptions,
    par: Parallelism,
) -> SolveResult {
    track_parameter_paths_with_detours(
        system,
        coords,
        p_start,
        p_target,
        starts,
        options,
        par,
        MAX_DETOURS,
    )
}

/// [`track_parameter_paths`] with at most `detours` detours per failed path.
#[allow(clippy::too_many_arguments)]
pub fn track_parameter_paths_with_detours(
    system: &PolySystem,
    coords: &Coordinates,
    p_start: &[C64],
    p_target: &[C64],
    starts: &[Vec<C64>],
    options: &SolveOptions,
    par: Parallelism,
    detours: usize,
) -> SolveResult {
    use super::homotopy::ParameterHomotopy;
    let direct = ParameterHomotopy {
        system,
        p_start: p_start.to_vec(),
        p_target: p_target.to_vec(),
    };
    let mut result = track_paths(&direct, starts, coords, options, par);
    reroute_failed_paths(
        system,
        coords,
        p_start,
        p_target,
        starts,
        &mut result,
        options,
        par,
        detours,
    );
    result
}

/// The detours of [`track_parameter_paths_with_detours`] for the paths of `result` (tracked
/// from `starts`, in order, along the straight segment) that failed: each is replaced by its
/// first detour that does not fail (marked `retracked`), or stays failed. For a caller that
/// has tracked the straight segment itself: the direct track is deterministic, so repeating
/// it would only fail again.
#[allow(clippy::too_many_arguments)]
pub fn reroute_failed_paths(
    system: &PolySystem,
    coords: &Coordinates,
    p_start: &[C64],
    p_target: &[C64],
    starts: &[Vec<C64>],
    result: &mut SolveResult,
    options: &SolveOptions,
    par: Parallelism,
    detours: usize,
) {
    let failed: Vec<usize> = (0..result.paths.len())
        .filter(|&i| result.paths[i].failed_on_the_way())
        .collect();
    // Each failed path's detours depend only on its index, so they can run in parallel
    // (same results as one after another).
    let detour = |i: usize| -> Option<PathResult> {
        (0..detours).find_map(|attempt| {
            let seed = (i as u64) << 8 | attempt as u64;
            let homotopy = (system, coords, p_start, p_target);
            detour_path(homotopy, &starts[i], options, seed)
                .filter(|p| !matches!(p.status, PathStatus::Failed(_)))
                .map(|mut p| {
                    p.index = i;
                    p
                })
        })
    };
    let rerouted: Vec<(usize, Option<PathResult>)> = match par {
        Parallelism::Sequential => failed.iter().map(|&i| (i, detour(i))).collect(),
        _ => failed.par_iter().map(|&i| (i, detour(i))).collect(),
    };
    for (i, p) in rerouted {
        if let Some(p) = p {
            result.paths[i] = p;
        }
    }
}

/// One path from `start` along the detour p_start → p_mid → p_target, p_mid the midpoint plus
/// a random complex offset of the target's size (seeded by `seed`), both legs under
/// `options`; the end of the second leg, marked `retracked` (steps of both legs), or `None`
/// if the first leg does not end nonsingular. The homotopy is (system, coordinates, p_start,
/// p_target).
fn detour_path(
    (system, coords, p_start, p_target): (&PolySystem, &Coordinates, &[C64], &[C64]),
    start: &[C64],
    options: &SolveOptions,
    seed: u64,
) -> Option<PathResult> {
    use super::homotopy::ParameterHomotopy;
    let mut rng = Rng::new(seed);
    let scale = 1.0 + norm_inf(p_target);
    let p_mid: Vec<C64> = p_start
        .iter()
        .zip(p_target)
        .map(|(a, b)| (a + b) * 0.5 + rng.complex_normal() * scale)
        .collect();
    let leg1 = ParameterHomotopy {
        system,
        p_start: p_start.to_vec(),
        p_target: p_mid.clone(),
    };
    let start = [start.to_vec()];
    let r1 = track_paths(&leg1, &start, coords, options, Parallelism::Sequential);
    let mid = r1.nonsingular_endpoints().pop()?;
    let leg2 = ParameterHomotopy {
        system,
        p_start: p_mid,
        p_target: p_target.to_vec(),
    };
    let r2 = track_paths(&leg2, &[mid], coords, options, Parallelism::Sequential);
    let mut p = r2.paths.into_iter().next().expect("one path");
    p.retracked = true;
    p.steps += r1.paths[0].steps;
    p.rejected_steps += r1.paths[0].rejected_steps;
    Some(p)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nag::homotopy::ParameterHomotopy;

    /// x² = p for one parameter p.
    fn square_root_system() -> PolySystem {
        let x = Poly::var(2, 0);
        let p = Poly::var(2, 1);
        PolySystem::from_polys(&[&(&x * &x) - &p], 1, 1)
    }

    /// x² = p from p = 1 to p = 0: both paths run into the double root x = 0. With the
    /// endgame they end singular; with it off they stop at the end of their track as
    /// `EndgameSkipped`, which is not a failure on the way: neither re-tracked with RK4 nor
    /// detoured.
    #[test]
    fn without_the_endgame_a_singular_end_is_handed_back() {
        let system = square_root_system();
        let starts = vec![vec![C64::new(1.0, 0.0)], vec![C64::new(-1.0, 0.0)]];
        let track = |options: &SolveOptions| {
            track_parameter_paths(
                &system,
                &Coordinates::Affine,
                &[C64::new(1.0, 0.0)],
                &[C64::new(0.0, 0.0)],
                &starts,
                options,
                Parallelism::Sequential,
            )
        };
        for p in &track(&SolveOptions::default()).paths {
            assert!(
                matches!(p.status, PathStatus::Singular { .. }),
                "{:?}",
                p.status
            );
        }
        let off = SolveOptions {
            endgame: false,
            ..SolveOptions::default()
        };
        for p in &track(&off).paths {
            assert!(
                matches!(
                    p.status,
                    PathStatus::Failed(PathFailure::EndgameSkipped { .. })
                ),
                "{:?}",
                p.status
            );
            assert!(!p.failed_on_the_way() && !p.retracked);
            assert!(p.endpoint[0].norm() < 1e-3, "{:?}", p.endpoint);
        }
    }

    /// `duplicate_groups` links finite end points within the same-point tolerance
    /// (transitively, singular and re-tracked ones included), keeps only groups with a
    /// nonsingular member, and ignores paths that are not finite.
    #[test]
    fn duplicate_groups_cover_every_finite_end_point() {
        let path = |index: usize, status: PathStatus, x: f64| PathResult {
            index,
            status,
            endpoint: vec![C64::new(x, 0.0)],
            solution: status.is_finite().then(|| vec![C64::new(x, 0.5)]),
            condition: 1.0,
            residual: 0.0,
            steps: 1,
            rejected_steps: 0,
            retracked: index % 2 == 1,
        };
        let singular = PathStatus::Singular { winding: 1 };
        let skipped = PathStatus::Failed(PathFailure::EndgameSkipped {
            t: C64::new(0.0, 0.0),
        });
        let paths = vec![
            path(0, PathStatus::Nonsingular, 1.0),
            path(1, PathStatus::Nonsingular, 2.0),
            path(2, singular, 1.0 + 5e-9),
            path(3, PathStatus::Nonsingular, 2.0 + 4e-8),
            path(4, singular, 3.0),
            path(5, singular, 3.0),
            path(6, skipped, 1.0),
            path(7, PathStatus::AtInfinity, 1.0),
            path(8, PathStatus::Nonsingular, 1.0 + 2.5e-8),
        ];
        // Solutions x + 0.5i, tolerance 1e-8 · (1 + |x + 0.5i|): 0, 2 and 8 are one group
        // through 2 (8 is 2.5e-8 from 0, over 1e-8 · 2.118, but 2e-8 from 2); 1 and 3 are
        // 4e-8 apart, over 1e-8 · 3.06 but within 1e-7 · 3.06; 4 and 5 are singular only; 6
        // and 7 are not finite.
        assert_eq!(duplicate_groups(&paths, 1e-8), vec![vec![0, 2, 8]]);
        assert_eq!(
            duplicate_groups(&paths, 1e-7),
            vec![vec![0, 2, 8], vec![1, 3]]
        );
    }

    /// `refine_end_point` on x² = p: next to the simple root 2 of x² = 4 it refines to it,
    /// nonsingular; next to the double root of x² = 0 Newton only halves its distance each
    /// step (κ unbounded), so it is not classified.
    #[test]
    fn refine_end_point_classifies_like_the_direct_track() {
        let system = square_root_system();
        let h = |target: f64| ParameterHomotopy {
            system: &system,
            p_start: vec![C64::new(1.0, 0.0)],
            p_target: vec![C64::new(target, 0.0)],
        };
        let options = SolveOptions::default();
        let simple = refine_end_point(
            &h(4.0),
            vec![C64::new(2.001, 0.0)],
            &Coordinates::Affine,
            &options,
            7,
        )
        .expect("a simple root");
        assert_eq!(simple.status, PathStatus::Nonsingular);
        assert_eq!(simple.index, 7);
        let x = simple.solution.expect("finite")[0];
        assert!((x - C64::new(2.0, 0.0)).norm() < 1e-14, "{x}");
        let double = refine_end_point(
            &h(0.0),
            vec![C64::new(1e-3, 0.0)],
            &Coordinates::Affine,
            &options,
            0,
        );
        assert!(double.is_none(), "{double:?}");
    }
}
