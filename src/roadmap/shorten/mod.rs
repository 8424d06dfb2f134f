//! Path shortening on C: a planned path (a chain of graph edges projected onto C, whose
//! length depends on the graph's resolution) pulled towards the shortest path on C that keeps
//! clearance ≥ T, with an exact check of every segment of the result.
//!
//! The input is the densified graph path. Four stages (`docs/roadmap.md` has the reasoning):
//!
//! 1. **Resample** the input at spacing ≤ h ([`ShortenOptions::spacing`]), projecting the new
//!    points onto C. Segments of this graph path that already come closer to I than T (the
//!    kerf around start or goal, or a dip between edges: see [`super::plan::kerf_warning`])
//!    pin their end points: the graph path is kept there, since no shortening can keep T
//!    where the graph path itself does not.
//! 2. **Shortcuts.** From each point, the farthest later point (halving the span from the next
//!    pinned point) that a *walk on C* reaches: steps of length h towards the target, each
//!    projected onto C, each making progress, no jump longer than 2h, every step's chord
//!    keeping T by the certified lower bound of [`AccelClearance`] (as in OMPL's projected
//!    state space, whose interpolation walks the same way). A shortcut is taken only if it is
//!    shorter than the stretch it replaces.
//! 3. **Elastic relaxation.** The polyline q_0..q_n is moved towards the discrete geodesic:
//!    minimise Σ|q_{k+1} − q_k|² over the tangent planes (q_k + B_k u_k, B_k an orthonormal
//!    basis of T_{q_k}C, [`Design::tangent_basis`]): the normal equations are block
//!    tridiagonal (2 × 2 blocks 2I on the diagonal, −B_kᵀB_{k±1} beside it) and solved exactly
//!    per free run; each move is clamped to h/2 and re-projected onto C (a Gauss–Newton step
//!    on F = 0). A moved point whose lower bound of clearance falls below T + m is pushed
//!    back out along the tangent part of the distance gradient (from the nearest sample of I),
//!    and a segment whose lower bound falls below T reverts its ends: a projected
//!    Gauss–Newton method whose fixed points are discrete geodesics wrapped around the kerf.
//! 4. **Exact check.** Every segment of the result is checked with the exact clearance
//!    solver (24 paths per end point, 36 inside, [`ClearanceSolver`]); a segment whose solve
//!    lost a path counts as clearance 0 (a failed clearance is never far away). The distance
//!    to I is 1-Lipschitz and every point of a segment of length L lies within L/2 of an end,
//!    so a segment keeps at least min(D(a), D(b)) − L/2 from its end points' exact
//!    clearances: only segments whose bound is below T, or below the least exact clearance
//!    found so far, are solved inside (lowest bound first), and the reported least clearance
//!    is still exact (every segment left unsolved has a bound above it). Where a
//!    segment fails (the certified bounds of stages 2–3 rest on a heuristic δ), the graph
//!    points nearest to it are pinned and stages 2–4 run again; after
//!    [`ShortenOptions::repair_rounds`] failed rounds the graph path itself is returned.
//!
//! With T = 0 (planning without avoidance) there is no clearance constraint and no check: the
//! path is only kept on C and continuous.
//!
//! A result longer than the path it started from is never returned: that path is kept
//! instead (`fell_back_to_graph`), checked as any result is. (Seen with an end point on an
//! output singularity, where the shortcut walks and the relaxation could lengthen it:
//! `goals_on_output_singularities_are_never_lengthened`.)
//!
//! Files: this one holds the options, the report and the driver ([`Shortener::shorten`]: the
//! stages and the exact check); [`kerf`] the exits from and margins around the kerf;
//! [`walks`] resampling and shortcuts by walks on C; [`relax`] the relaxation.

mod kerf;
mod relax;
mod walks;

use std::time::Instant;

use relax::Known;

use rayon::prelude::*;
use serde::Serialize;

use crate::model::config::distance;
use crate::model::{Config, Design};
use crate::nag::critical::CriticalError;
use crate::nag::{Parallelism, SolveOptions};

use super::accel::AccelClearance;
use super::clearance::ClearanceSolver;
use crate::progress::Control;

/// Default spacing h of the shortened path in ℝ⁶ (the angle coordinates are unit circles, so
/// 0.02 is about 1.15° of a joint angle): fine against the curvature of C (a chord of length
/// h of a curve of radius R ≥ W ≈ 0.25 shortens it by (h/R)²/24 < 0.03 %).
pub const DEFAULT_SPACING: f64 = 0.02;
/// Default cap on relaxation iterations.
pub const DEFAULT_MAX_RELAX_ITERATIONS: usize = 400;
/// Default number of repair rounds after a failed exact check.
pub const DEFAULT_REPAIR_ROUNDS: usize = 3;
/// The relaxation stops when four iterations have not shortened the path by this fraction.
const RELAX_TOLERANCE: f64 = 1e-7;
/// Iterations in a row without that much progress before the relaxation stops (with the
/// kerf active the length then jitters by ~10⁻⁴ relative around its floor: the constrained
/// step pulls in, the push moves out; the best iterate is returned).
const RELAX_PATIENCE: usize = 4;

/// What the shortener needs to know; [`ShortenOptions::new`] gives the defaults.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ShortenOptions {
    /// Clearance T every segment of the result must keep (0: no constraint).
    pub threshold: f64,
    /// Spacing h of the result's points, ℝ⁶.
    pub spacing: f64,
    /// Cap on relaxation iterations.
    pub max_relax_iterations: usize,
    /// Rounds of pin-and-retry after a failed exact check before falling back to the graph
    /// path.
    pub repair_rounds: usize,
    /// Check every segment of the result with the exact solver (T > 0 only).
    pub exact_check: bool,
    /// Seed of the clearance solvers.
    pub seed: u64,
    /// Threads the shortening may use ([`Parallelism::install`]); the result is the same
    /// on any number.
    pub parallelism: Parallelism,
}

impl ShortenOptions {
    /// Defaults for threshold T.
    pub fn new(threshold: f64) -> Self {
        Self {
            threshold,
            spacing: DEFAULT_SPACING,
            max_relax_iterations: DEFAULT_MAX_RELAX_ITERATIONS,
            repair_rounds: DEFAULT_REPAIR_ROUNDS,
            exact_check: true,
            seed: 1,
            parallelism: Parallelism::Rayon,
        }
    }

    /// The defaults for a plan on a roadmap pruned at `roadmap_threshold`: its T when
    /// avoiding the input singularities, no constraint (T = 0) when not.
    pub fn for_plan(avoid: bool, roadmap_threshold: f64, seed: u64) -> Self {
        Self {
            seed,
            ..Self::new(if avoid { roadmap_threshold } else { 0.0 })
        }
    }

    /// Rejects a threshold or spacing that is not a finite number in range.
    pub fn validate(&self) -> Result<(), ShortenError> {
        if !(self.threshold.is_finite() && self.threshold >= 0.0) {
            return Err(ShortenError::InvalidOption {
                name: "threshold",
                value: self.threshold,
                why: "must be a finite number ≥ 0",
            });
        }
        if !(self.spacing.is_finite() && self.spacing > 0.0 && self.spacing <= 1.0) {
            return Err(ShortenError::InvalidOption {
                name: "spacing",
                value: self.spacing,
                why: "must be in (0, 1]",
            });
        }
        if self.parallelism == Parallelism::Threads(0) {
            return Err(ShortenError::InvalidOption {
                name: "parallelism threads",
                value: 0.0,
                why: "a dedicated thread pool needs at least one thread",
            });
        }
        Ok(())
    }
}

/// Why shortening failed.
#[derive(Debug, thiserror::Error)]
pub enum ShortenError {
    /// An option out of range.
    #[error("shortening option {name} = {value}: {why}")]
    InvalidOption {
        /// The option.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The rule it breaks.
        why: &'static str,
    },
    /// Fewer than two points.
    #[error("a path to shorten needs at least two points, got {0}")]
    TooShort(usize),
    /// A point is NaN or infinite.
    #[error("path point {0} has a non-finite coordinate")]
    NonFinite(usize),
    /// The clearance solvers could not be set up.
    #[error("clearance solver: {0}")]
    Clearance(#[from] CriticalError),
    /// Cancelled through the control.
    #[error("path shortening cancelled")]
    Cancelled,
}

/// A shortened path.
#[derive(Clone, Debug, Serialize)]
pub struct ShortenedPath {
    /// The points, base frame, on C, start and goal as given.
    pub path: Vec<[f64; 6]>,
    /// How it was obtained.
    pub report: ShortenReport,
}

/// How a path was shortened.
#[derive(Clone, Debug, Serialize)]
pub struct ShortenReport {
    /// Length of the shortened path.
    pub path_length: f64,
    /// Length of the graph path it started from (the input).
    pub path_length_graph: f64,
    /// Exact smallest clearance over every segment of the shortened path (`None` when not
    /// checked: T = 0 or the check disabled; +∞ when I has no real points).
    pub min_clearance: Option<f64>,
    /// Segments checked in the last round (every segment of the result).
    pub segments_checked: usize,
    /// Of those, the segments whose interior was solved (36 paths); the others are
    /// certified by the bound from their end points' exact clearances (module doc).
    pub segments_solved: usize,
    /// Homotopy paths that failed in the exact checks (each made its segment count as
    /// clearance 0).
    pub failed_paths: usize,
    /// Segments of the graph path that already come closer to I than T (kept as they are).
    pub graph_segments_below_threshold: usize,
    /// Points of the steepest-ascent exits from a start or goal inside the kerf (held).
    pub kerf_exit_points: usize,
    /// Points held fixed (start, goal, kerf exits, graph stretches below T, repairs).
    pub pinned_points: usize,
    /// Shortcuts taken in the last round.
    pub shortcuts: usize,
    /// Relaxation iterations in the last round.
    pub relax_iterations: usize,
    /// Rounds that failed the exact check and pinned more of the graph path.
    pub repair_rounds: usize,
    /// Whether every round failed and the graph path is returned.
    pub fell_back_to_graph: bool,
    /// Wall time, milliseconds (the exact check included).
    pub elapsed_ms: f64,
    /// Of which the exact check of every segment, milliseconds.
    pub exact_check_ms: f64,
    /// Of which resampling, kerf exits and the graph's own segments below T, milliseconds.
    pub prepare_ms: f64,
    /// Of which shortcuts and resampling, milliseconds (all rounds).
    pub shortcut_ms: f64,
    /// Of which relaxation, milliseconds (all rounds).
    pub relax_ms: f64,
}

/// A shortener for one design and threshold (holds the sample of I and the exact solvers);
/// built once and kept for every path it shortens.
pub struct Shortener {
    design: Design,
    options: ShortenOptions,
    accel: AccelClearance,
    exact: Option<ClearanceSolver>,
}

/// One point of a working path: where it is and whether it is held at the graph path.
#[derive(Clone, Copy, Debug)]
struct Node {
    z: [f64; 6],
    pinned: bool,
}

fn add(a: &[f64; 6], b: &[f64; 6], t: f64) -> [f64; 6] {
    std::array::from_fn(|i| a[i] + t * b[i])
}

fn sub(a: &[f64; 6], b: &[f64; 6]) -> [f64; 6] {
    std::array::from_fn(|i| a[i] - b[i])
}

fn dot(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    (0..6).map(|i| a[i] * b[i]).sum()
}

/// The vector B u of ℝ⁶ for tangent coordinates u in the orthonormal tangent basis B.
fn from_tangent(basis: &[[f64; 6]; 2], u: [f64; 2]) -> [f64; 6] {
    std::array::from_fn(|i| u[0] * basis[0][i] + u[1] * basis[1][i])
}

/// The unit gradient n = (z − s)/d of the distance to the sample of I at `z` (s its nearest
/// sample point, d > 0 the distance) and its tangent coordinates Bᵀn.
fn distance_gradient(
    z: &[f64; 6],
    nearest: &[f64; 6],
    d: f64,
    basis: &[[f64; 6]; 2],
) -> ([f64; 6], [f64; 2]) {
    let n = sub(z, nearest).map(|x| x / d);
    (n, [dot(&n, &basis[0]), dot(&n, &basis[1])])
}

/// Length of a polyline.
pub fn polyline_length(path: &[[f64; 6]]) -> f64 {
    path.windows(2).map(|w| distance(&w[0], &w[1])).sum()
}

impl Shortener {
    /// Samples I (spacing h/16, so the certified bracket δ ≈ h/32 is narrow against h and
    /// costs the path little length around the kerf) and, for T > 0
    /// with the exact check on, sets up the exact clearance solvers (monodromy).
    pub fn new(design: &Design, options: ShortenOptions) -> Result<Self, ShortenError> {
        options.validate()?;
        let accel = AccelClearance::new(design, options.spacing / 16.0);
        let exact = if options.threshold > 0.0 && options.exact_check {
            Some(ClearanceSolver::new(
                design,
                options.seed,
                &SolveOptions::default(),
            )?)
        } else {
            None
        };
        Ok(Self {
            design: design.clone(),
            options,
            accel,
            exact,
        })
    }

    /// The two shorteners plans on a roadmap pruned at `roadmap_threshold` need
    /// ([`ShortenOptions::for_plan`]): (keeping T, for avoiding plans; unconstrained, for the
    /// others).
    pub fn for_plans(
        design: &Design,
        roadmap_threshold: f64,
        seed: u64,
    ) -> Result<(Self, Self), ShortenError> {
        let make = |avoid| {
            Self::new(
                design,
                ShortenOptions::for_plan(avoid, roadmap_threshold, seed),
            )
        };
        Ok((make(true)?, make(false)?))
    }

    /// The exact solvers, when set up (reuse them for other clearance queries).
    pub fn clearance_solver(&self) -> Option<&ClearanceSolver> {
        self.exact.as_ref()
    }

    /// The options.
    pub fn options(&self) -> &ShortenOptions {
        &self.options
    }

    fn constrained(&self) -> bool {
        self.options.threshold > 0.0
    }

    /// Whether the chord a → b keeps T by the certified lower bound (always, for T = 0).
    fn chord_keeps_threshold(&self, a: &[f64; 6], b: &[f64; 6]) -> bool {
        !self.constrained() || self.accel.segment_keeps(a, b, self.options.threshold)
    }

    /// The clearance of every segment, certified (conservative: a lost path makes it 0):
    /// exact where the interior was solved, else the end points' bound min(D(a), D(b)) − L/2,
    /// which is then at least T and at least the least exact value (module doc). Returns
    /// them, the number of failed paths, and the number of interiors solved.
    fn exact_segment_clearances(&self, path: &[[f64; 6]]) -> Option<(Vec<f64>, usize, usize)> {
        let solver = self.exact.as_ref()?;
        let seq = Parallelism::Sequential;
        let t = self.options.threshold;
        let points: Vec<(f64, usize)> = path
            .par_iter()
            .map(|z| {
                let c = solver.point(&Config { z: *z }, seq);
                let d = if c.counts.failed > 0 {
                    0.0
                } else {
                    c.min_distance.unwrap_or(f64::INFINITY)
                };
                (d, c.counts.failed)
            })
            .collect();
        let n = path.len() - 1;
        let ends = |k: usize| points[k].0.min(points[k + 1].0);
        let bound: Vec<f64> = (0..n)
            .map(|k| ends(k) - 0.5 * distance(&path[k], &path[k + 1]))
            .collect();
        let solve = |k: usize| {
            let (inner, counts) =
                solver.interior(&Config { z: path[k] }, &Config { z: path[k + 1] }, seq);
            let inner = if counts.failed > 0 {
                0.0
            } else {
                inner.unwrap_or(f64::INFINITY)
            };
            (inner.min(ends(k)), counts.failed)
        };
        let mut value = bound.clone();
        let mut solved = vec![false; n];
        let mut failed = points.iter().map(|p| p.1).sum::<usize>();
        let mut least = f64::INFINITY;
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&a, &b| bound[a].total_cmp(&bound[b]));
        loop {
            // Every segment whose bound does not already put it above T and above the least
            // exact clearance; with none solved yet, at least the lowest bound.
            let cut = if least.is_finite() { t.max(least) } else { t };
            let mut batch: Vec<usize> = order
                .iter()
                .copied()
                .filter(|&k| !solved[k] && bound[k] < cut)
                .collect();
            if batch.is_empty() && least == f64::INFINITY {
                batch.extend(order.iter().copied().find(|&k| !solved[k]));
            }
            if batch.is_empty() {
                break;
            }
            let results: Vec<(f64, usize)> = batch.par_iter().map(|&k| solve(k)).collect();
            for (&k, (v, f)) in batch.iter().zip(results) {
                solved[k] = true;
                value[k] = v;
                failed += f;
                least = least.min(v);
            }
        }
        let interiors = solved.iter().filter(|s| **s).count();
        Some((value, failed, interiors))
    }

    /// The certified clearance of every segment of `path` (any polyline, a smoothed one for
    /// instance) by the same exact check the shortener applies to its own results, on the
    /// shortener's pool: (per-segment clearances, failed paths, interiors solved). `None`
    /// when this shortener has no exact solvers (T = 0 or the check disabled).
    pub fn certified_segment_clearances(
        &self,
        path: &[[f64; 6]],
    ) -> Option<(Vec<f64>, usize, usize)> {
        if path.len() < 2 {
            return None;
        }
        self.options
            .parallelism
            .install(|| self.exact_segment_clearances(path))
    }

    /// Shortens `path` (a densified graph path on C, start first), reporting progress per
    /// stage through `control` and stopping with [`ShortenError::Cancelled`] when asked.
    pub fn shorten(
        &self,
        path: &[[f64; 6]],
        control: &Control,
    ) -> Result<ShortenedPath, ShortenError> {
        self.options
            .parallelism
            .install(|| self.shorten_stages(path, control))
    }

    /// The work of [`Shortener::shorten`], on the pool it installed.
    fn shorten_stages(
        &self,
        path: &[[f64; 6]],
        control: &Control,
    ) -> Result<ShortenedPath, ShortenError> {
        let started = Instant::now();
        if path.len() < 2 {
            return Err(ShortenError::TooShort(path.len()));
        }
        if let Some(i) = path.iter().position(|z| z.iter().any(|v| !v.is_finite())) {
            return Err(ShortenError::NonFinite(i));
        }
        let t = self.options.threshold;
        let mut base = self.resample_graph_path(path);
        let path_length_graph = polyline_length(path);
        let mut kerf_exit_points = 0;
        let (mut shortcut_ms, mut relax_ms) = (0.0, 0.0);
        if self.constrained()
            && let Some((with_exits, exits)) = self.with_kerf_exits(&base)
        {
            base = with_exits;
            kerf_exit_points = exits;
        }
        // The graph path's own segments below T pin their ends (the kerf exits are pinned
        // already).
        let mut graph_below = 0;
        if self.constrained() {
            let below: Vec<bool> = base
                .par_windows(2)
                .map(|w| self.below_threshold(&w[0].z, &w[1].z))
                .collect();
            for (k, b) in below.iter().enumerate() {
                if *b && !(base[k].pinned && base[k + 1].pinned) {
                    graph_below += 1;
                    base[k].pinned = true;
                    base[k + 1].pinned = true;
                }
            }
        }
        let prepare_ms = started.elapsed().as_secs_f64() * 1e3;
        let mut repair_rounds = 0;
        let mut exact_check_ms = 0.0;
        loop {
            if control.cancelled() {
                return Err(ShortenError::Cancelled);
            }
            let stage = Instant::now();
            let (cut, shortcuts) = self.shortcut(&base, control)?;
            let uniform = self.resample_free_runs(&cut);
            shortcut_ms += stage.elapsed().as_secs_f64() * 1e3;
            let stage = Instant::now();
            let (relaxed, relax_iterations) = self.relax(uniform, control)?;
            relax_ms += stage.elapsed().as_secs_f64() * 1e3;
            let zs: Vec<[f64; 6]> = relaxed.iter().map(|n| n.z).collect();
            let report = |zs: Vec<[f64; 6]>,
                          min_clearance: Option<f64>,
                          (segments_checked, segments_solved): (usize, usize),
                          failed_paths: usize,
                          fell_back: bool,
                          nodes: &[Node],
                          exact_check_ms: f64| ShortenedPath {
                report: ShortenReport {
                    path_length: polyline_length(&zs),
                    path_length_graph,
                    min_clearance,
                    segments_checked,
                    segments_solved,
                    failed_paths,
                    graph_segments_below_threshold: graph_below,
                    kerf_exit_points,
                    pinned_points: nodes.iter().filter(|n| n.pinned).count(),
                    shortcuts,
                    relax_iterations,
                    repair_rounds,
                    fell_back_to_graph: fell_back,
                    elapsed_ms: started.elapsed().as_secs_f64() * 1e3,
                    exact_check_ms,
                    prepare_ms,
                    shortcut_ms,
                    relax_ms,
                },
                path: zs,
            };
            // Never longer than the path it started from (seen with an end point on an output
            // singularity, where the walks and the relaxation can wander): keep that path,
            // checked as the fallback below is. With T > 0 the start is the resampled graph
            // path with its kerf exits, else the graph path itself.
            let base_zs: Vec<[f64; 6]> = base.iter().map(|n| n.z).collect();
            let reference = if self.constrained() {
                polyline_length(&base_zs)
            } else {
                path_length_graph
            };
            // The path kept instead of a result (the guard here, or the repairs running out
            // below), checked exactly when T > 0, reported as a fallback.
            let fall_back = |kept: Vec<[f64; 6]>, mut exact_check_ms: f64| {
                let checking = Instant::now();
                let checked = self.exact_segment_clearances(&kept);
                exact_check_ms += checking.elapsed().as_secs_f64() * 1e3;
                match checked {
                    Some((clearance, failed, solved)) => {
                        let min = clearance.iter().copied().fold(f64::INFINITY, f64::min);
                        let counts = (clearance.len(), solved);
                        report(kept, Some(min), counts, failed, true, &base, exact_check_ms)
                    }
                    None => report(kept, None, (0, 0), 0, true, &base, exact_check_ms),
                }
            };
            if polyline_length(&zs) > reference {
                let kept = if self.constrained() {
                    base_zs
                } else {
                    path.to_vec()
                };
                return Ok(fall_back(kept, exact_check_ms));
            }
            let checking = Instant::now();
            let checked = self.exact_segment_clearances(&zs);
            exact_check_ms += checking.elapsed().as_secs_f64() * 1e3;
            let Some((clearance, failed, solved)) = checked else {
                return Ok(report(zs, None, (0, 0), 0, false, &relaxed, exact_check_ms));
            };
            // A segment between two consecutive pinned points is the graph path's own.
            let failing: Vec<usize> = (0..clearance.len())
                .filter(|&k| clearance[k] < t && !(relaxed[k].pinned && relaxed[k + 1].pinned))
                .collect();
            let min = clearance.iter().copied().fold(f64::INFINITY, f64::min);
            if failing.is_empty() {
                return Ok(report(
                    zs,
                    Some(min),
                    (clearance.len(), solved),
                    failed,
                    false,
                    &relaxed,
                    exact_check_ms,
                ));
            }
            if repair_rounds == self.options.repair_rounds {
                return Ok(fall_back(base_zs, exact_check_ms));
            }
            repair_rounds += 1;
            for k in failing {
                let mid = add(&zs[k], &sub(&zs[k + 1], &zs[k]), 0.5);
                let nearest = (0..base.len())
                    .min_by(|&a, &b| {
                        distance(&base[a].z, &mid).total_cmp(&distance(&base[b].z, &mid))
                    })
                    .expect("at least two points");
                let lo = nearest.saturating_sub(2);
                let hi = (nearest + 2).min(base.len() - 1);
                for n in &mut base[lo..=hi] {
                    n.pinned = true;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_options_and_paths_are_refused() {
        let d = Design::builtin("case1").unwrap();
        for (t, h) in [
            (f64::NAN, 0.02),
            (-1.0, 0.02),
            (0.1, 0.0),
            (0.1, f64::INFINITY),
        ] {
            let o = ShortenOptions {
                spacing: h,
                ..ShortenOptions::new(t)
            };
            assert!(matches!(
                Shortener::new(&d, o),
                Err(ShortenError::InvalidOption { .. })
            ));
        }
        let s = Shortener::new(&d, ShortenOptions::new(0.0)).unwrap();
        let c = Control::default();
        let z = d.forward_kinematics(1.0, 2.0).unwrap()[0].config.z;
        assert!(matches!(
            s.shorten(&[z], &c),
            Err(ShortenError::TooShort(1))
        ));
        let mut bad = z;
        bad[3] = f64::NAN;
        assert!(matches!(
            s.shorten(&[z, bad], &c),
            Err(ShortenError::NonFinite(1))
        ));
        c.cancel();
        assert!(matches!(
            s.shorten(&[z, z], &c),
            Err(ShortenError::Cancelled)
        ));
    }

    /// A detour on one FK branch: φ from 0.6 to 1.6 with ψ bulging out and back.
    fn detour(d: &Design) -> Vec<[f64; 6]> {
        let z0 = d.forward_kinematics(0.6, 1.9).unwrap()[0].config.z;
        let mut out = vec![z0];
        for i in 1..=60 {
            let s = f64::from(i) / 60.0;
            let (phi, psi) = (0.6 + s, 1.9 + 0.5 * (std::f64::consts::PI * s).sin());
            let sols = d.forward_kinematics(phi, psi).unwrap();
            let prev = *out.last().unwrap();
            let z = sols
                .iter()
                .map(|s| s.config.z)
                .min_by(|a, b| distance(a, &prev).total_cmp(&distance(b, &prev)))
                .unwrap();
            out.push(z);
        }
        out
    }

    #[test]
    fn unconstrained_relaxation_reaches_a_discrete_geodesic() {
        let d = Design::builtin("case1").unwrap();
        let path = detour(&d);
        let s = Shortener::new(&d, ShortenOptions::new(0.0)).unwrap();
        let r = s.shorten(&path, &Control::default()).unwrap();
        assert!(r.report.path_length < r.report.path_length_graph);
        // Stationary: at every interior point the tangent part of the discrete Laplacian
        // q_{k−1} + q_{k+1} − 2q_k (the gradient of Σ|q_{k+1} − q_k|²) is small against h².
        let h = s.options().spacing;
        let q = &r.path;
        let mut worst: f64 = 0.0;
        for k in 1..q.len() - 1 {
            let b = d.tangent_basis(&q[k]).unwrap();
            let lap: [f64; 6] = std::array::from_fn(|c| q[k - 1][c] + q[k + 1][c] - 2.0 * q[k][c]);
            let t = (dot(&lap, &b[0]).powi(2) + dot(&lap, &b[1]).powi(2)).sqrt();
            worst = worst.max(t);
        }
        assert!(
            worst < 1e-3 * h * h,
            "tangent residual {worst:e}, h² = {:e}",
            h * h
        );
        // The endpoints are kept, every point is on C.
        assert_eq!(q[0], path[0]);
        assert_eq!(q[q.len() - 1], path[path.len() - 1]);
        let sys = d.system();
        for z in q {
            assert!(d.relative_residual(&sys, &Config { z: *z }) < 1e-10);
        }
    }
}
