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
//!    lost a path counts as clearance 0 (a failed clearance is never far away). Where a
//!    segment fails (the certified bounds of stages 2–3 rest on a heuristic δ), the graph
//!    points nearest to it are pinned and stages 2–4 run again; after
//!    [`ShortenOptions::repair_rounds`] failed rounds the graph path itself is returned.
//!
//! With T = 0 (planning without avoidance) there is no clearance constraint and no check: the
//! path is only kept on C and continuous.

use std::time::Instant;

use rayon::prelude::*;
use serde::Serialize;

use crate::model::config::distance;
use crate::model::{Config, Design};
use crate::nag::critical::CriticalError;
use crate::nag::{Parallelism, SolveOptions};

use super::accel::AccelClearance;
use super::clearance::ClearanceSolver;
use super::graph::Control;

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
    /// Segments checked exactly in the last round.
    pub segments_checked: usize,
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

/// A shortener for one design and threshold (holds the sample of I and the exact solvers).
pub struct Shortener<'a> {
    design: &'a Design,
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

impl<'a> Shortener<'a> {
    /// Samples I (spacing h/16, so the certified bracket δ ≈ h/32 is narrow against h and
    /// costs the path little length around the kerf) and, for T > 0
    /// with the exact check on, sets up the exact clearance solvers (monodromy).
    pub fn new(design: &'a Design, options: ShortenOptions) -> Result<Self, ShortenError> {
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
            design,
            options,
            accel,
            exact,
        })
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
        !self.constrained() || self.accel.segment_bounds(a, b).0 >= self.options.threshold
    }

    /// Exact clearance of every segment (conservative: a lost path makes it 0), and the
    /// number of failed paths.
    fn exact_segment_clearances(&self, path: &[[f64; 6]]) -> Option<(Vec<f64>, usize)> {
        let solver = self.exact.as_ref()?;
        let seq = Parallelism::Sequential;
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
        let segments: Vec<(f64, usize)> = path
            .par_windows(2)
            .enumerate()
            .map(|(k, w)| {
                let (inner, counts) =
                    solver.interior(&Config { z: w[0] }, &Config { z: w[1] }, seq);
                let inner = if counts.failed > 0 {
                    0.0
                } else {
                    inner.unwrap_or(f64::INFINITY)
                };
                (inner.min(points[k].0).min(points[k + 1].0), counts.failed)
            })
            .collect();
        let failed =
            points.iter().map(|p| p.1).sum::<usize>() + segments.iter().map(|s| s.1).sum::<usize>();
        Some((segments.into_iter().map(|s| s.0).collect(), failed))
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
                          segments_checked: usize,
                          failed_paths: usize,
                          fell_back: bool,
                          nodes: &[Node],
                          exact_check_ms: f64| ShortenedPath {
                report: ShortenReport {
                    path_length: polyline_length(&zs),
                    path_length_graph,
                    min_clearance,
                    segments_checked,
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
            let checking = Instant::now();
            let checked = self.exact_segment_clearances(&zs);
            exact_check_ms += checking.elapsed().as_secs_f64() * 1e3;
            let Some((clearance, failed)) = checked else {
                return Ok(report(zs, None, 0, 0, false, &relaxed, exact_check_ms));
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
                    clearance.len(),
                    failed,
                    false,
                    &relaxed,
                    exact_check_ms,
                ));
            }
            if repair_rounds == self.options.repair_rounds {
                let zs: Vec<[f64; 6]> = base.iter().map(|n| n.z).collect();
                let checking = Instant::now();
                let (clearance, failed) = self
                    .exact_segment_clearances(&zs)
                    .expect("the exact solver is set up");
                exact_check_ms += checking.elapsed().as_secs_f64() * 1e3;
                let min = clearance.iter().copied().fold(f64::INFINITY, f64::min);
                return Ok(report(
                    zs,
                    Some(min),
                    clearance.len(),
                    failed,
                    true,
                    &base,
                    exact_check_ms,
                ));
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

    /// The way out of the kerf from `z` (a point of C whose certified clearance is below the
    /// kerf goal): steps of h along the tangent part of the distance gradient, each projected
    /// onto C, until the certified clearance reaches the goal (steepest ascent of the
    /// clearance on C: a curve fixed by the geometry, not by the graph). `None` if it stalls
    /// (the gradient nearly normal to C) or takes more than 8T/h steps.
    fn kerf_exit(&self, z: &[f64; 6]) -> Option<Vec<[f64; 6]>> {
        let (h, goal) = (self.options.spacing, self.kerf_goal());
        let mut out = vec![*z];
        let mut q = *z;
        let max_steps = (8.0 * self.options.threshold / h).ceil() as usize + 8;
        for _ in 0..max_steps {
            let (d, s) = self.accel.nearest_sample(&q)?;
            if d - self.accel.delta >= goal {
                return Some(out);
            }
            if d <= 0.0 {
                return None;
            }
            let b = self.design.tangent_basis(&q)?;
            let (_, a) = distance_gradient(&q, &s, d, &b);
            let len = a[0].hypot(a[1]);
            if len < 0.3 {
                return None;
            }
            let step = from_tangent(&b, [h * a[0] / len, h * a[1] / len]);
            q = self
                .design
                .project_onto_c(&add(&q, &step, 1.0))
                .ok()?
                .z_in_base;
            out.push(q);
        }
        None
    }

    /// `base` with a start or goal inside the kerf joined to the rest by its steepest-ascent
    /// exit and a walk on C from the exit to the first graph point outside the kerf (module
    /// docs); the exits are pinned. `None` (keep the graph path there) when neither end is
    /// inside, an exit or a bridge fails, or no graph point is outside the kerf.
    fn with_kerf_exits(&self, base: &[Node]) -> Option<(Vec<Node>, usize)> {
        let goal = self.kerf_goal();
        let outside = |z: &[f64; 6]| {
            self.accel
                .nearest_sample(z)
                .is_none_or(|(d, _)| d - self.accel.delta >= goal)
        };
        let n = base.len();
        let (start_in, goal_in) = (!outside(&base[0].z), !outside(&base[n - 1].z));
        if !start_in && !goal_in {
            return None;
        }
        let first_out = (0..n).find(|&k| outside(&base[k].z))?;
        let last_out = (0..n).rev().find(|&k| outside(&base[k].z))?;
        if first_out >= last_out {
            return None;
        }
        let pin = |z: &[f64; 6]| Node {
            z: *z,
            pinned: true,
        };
        let free = |z: &[f64; 6]| Node {
            z: *z,
            pinned: false,
        };
        let mut budget = 40 * n + 1000;
        let mut bridge = |exit: &[f64; 6], to: &[f64; 6]| -> Option<Vec<[f64; 6]>> {
            let reach = 4.0 * distance(exit, to) + 10.0 * self.options.spacing;
            self.walk(exit, to, reach, &mut budget)
        };
        let mut out: Vec<Node> = Vec::new();
        let mut exits = 0;
        let (from, to) = (
            if start_in { first_out } else { 0 },
            if goal_in { last_out } else { n - 1 },
        );
        if start_in {
            let exit = self.kerf_exit(&base[0].z)?;
            let walk = bridge(exit.last()?, &base[first_out].z)?;
            exits += exit.len();
            out.extend(exit.iter().map(pin));
            out.extend(walk[1..walk.len() - 1].iter().map(free));
        }
        out.extend_from_slice(&base[from..=to]);
        if goal_in {
            let exit = self.kerf_exit(&base[n - 1].z)?;
            let walk = bridge(&base[last_out].z, exit.last()?)?;
            exits += exit.len();
            out.extend(walk[1..walk.len() - 1].iter().map(free));
            out.extend(exit.iter().rev().map(pin));
        }
        Some((out, exits))
    }

    /// Whether the graph segment a → b comes closer to I than T: by the bracket where it
    /// decides, by the exact solver otherwise (a lost path counts as below).
    fn below_threshold(&self, a: &[f64; 6], b: &[f64; 6]) -> bool {
        let t = self.options.threshold;
        let (lo, hi) = self.accel.segment_bounds(a, b);
        if lo >= t {
            return false;
        }
        if hi < t {
            return true;
        }
        match &self.exact {
            Some(solver) => {
                let s = solver.segment(
                    &Config { z: *a },
                    &Config { z: *b },
                    Parallelism::Sequential,
                );
                let failed = s.start.counts.failed + s.end.counts.failed + s.interior.failed;
                failed > 0 || s.min_distance.is_some_and(|d| d < t)
            }
            None => true,
        }
    }

    /// The input at spacing ≤ h, new points projected onto C (a point whose projection fails
    /// stays a chord point and is pinned). Start and goal pinned.
    fn resample_graph_path(&self, path: &[[f64; 6]]) -> Vec<Node> {
        let h = self.options.spacing;
        let mut out = vec![Node {
            z: path[0],
            pinned: true,
        }];
        for w in path.windows(2) {
            let d = distance(&w[0], &w[1]);
            let k = (d / h).ceil().max(1.0) as usize;
            for j in 1..k {
                let chord = add(&w[0], &sub(&w[1], &w[0]), j as f64 / k as f64);
                out.push(match self.design.project_onto_c(&chord) {
                    Ok(p) => Node {
                        z: p.z_in_base,
                        pinned: false,
                    },
                    Err(_) => Node {
                        z: chord,
                        pinned: true,
                    },
                });
            }
            out.push(Node {
                z: w[1],
                pinned: false,
            });
        }
        out.last_mut().expect("non-empty").pinned = true;
        out
    }

    /// Greedy shortcuts by walks on C; returns the new path and the number taken.
    fn shortcut(
        &self,
        base: &[Node],
        control: &Control,
    ) -> Result<(Vec<Node>, usize), ShortenError> {
        let n = base.len();
        let mut prefix = vec![0.0; n];
        for k in 1..n {
            prefix[k] = prefix[k - 1] + distance(&base[k - 1].z, &base[k].z);
        }
        let mut budget = 40 * n + 1000;
        let mut out = vec![base[0]];
        let mut taken = 0;
        let mut i = 0;
        control.begin(n);
        while i + 1 < n {
            if control.cancelled() {
                return Err(ShortenError::Cancelled);
            }
            control.set_done(i);
            let next_pin = (i + 1..n).find(|&k| base[k].pinned).unwrap_or(n - 1);
            let mut span = next_pin - i;
            let mut found = None;
            while span >= 2 && budget > 0 {
                let j = i + span;
                let stretch = prefix[j] - prefix[i];
                if let Some(walk) = self.walk(&base[i].z, &base[j].z, stretch, &mut budget) {
                    found = Some((j, walk));
                    break;
                }
                span /= 2;
            }
            match found {
                Some((j, walk)) => {
                    out.extend(walk[1..walk.len() - 1].iter().map(|z| Node {
                        z: *z,
                        pinned: false,
                    }));
                    out.push(base[j]);
                    taken += 1;
                    i = j;
                }
                None => {
                    out.push(base[i + 1]);
                    i += 1;
                }
            }
        }
        Ok((out, taken))
    }

    /// A walk on C from `a` towards `b` in steps of h (each projected onto C, each making
    /// progress, none longer than 2h, every chord keeping T), shorter than `max_length`;
    /// `None` if it gets stuck, leaves, or is not shorter. Uses up `budget` steps.
    fn walk(
        &self,
        a: &[f64; 6],
        b: &[f64; 6],
        max_length: f64,
        budget: &mut usize,
    ) -> Option<Vec<[f64; 6]>> {
        let h = self.options.spacing;
        let mut x = *a;
        let mut pts = vec![x];
        let mut length = 0.0;
        loop {
            if *budget == 0 {
                return None;
            }
            *budget -= 1;
            let d = distance(&x, b);
            if d <= h {
                length += d;
                if length >= max_length * (1.0 - 1e-12) || !self.chord_keeps_threshold(&x, b) {
                    return None;
                }
                pts.push(*b);
                return Some(pts);
            }
            let towards = add(&x, &sub(b, &x), h / d);
            let y = self.design.project_onto_c(&towards).ok()?.z_in_base;
            let step = distance(&x, &y);
            if step > 2.0 * h || distance(&y, b) >= d - 0.25 * h {
                return None;
            }
            if !self.chord_keeps_threshold(&x, &y) {
                return None;
            }
            length += step;
            if length >= max_length {
                return None;
            }
            pts.push(y);
            x = y;
        }
    }

    /// Each run between consecutive pinned points resampled at uniform arc length, spacing
    /// ≤ h, points projected onto C (a run whose projection fails is kept as it is).
    fn resample_free_runs(&self, path: &[Node]) -> Vec<Node> {
        let h = self.options.spacing;
        let pins: Vec<usize> = (0..path.len()).filter(|&k| path[k].pinned).collect();
        let mut out = vec![path[0]];
        for w in pins.windows(2) {
            let run = &path[w[0]..=w[1]];
            let zs: Vec<[f64; 6]> = run.iter().map(|n| n.z).collect();
            let length = polyline_length(&zs);
            let m = (length / h).ceil().max(1.0) as usize;
            let resampled: Option<Vec<Node>> = (1..m)
                .map(|j| {
                    let target = length * j as f64 / m as f64;
                    let chord = point_at_arclength(&zs, target);
                    self.design.project_onto_c(&chord).ok().map(|p| Node {
                        z: p.z_in_base,
                        pinned: false,
                    })
                })
                .collect();
            match resampled {
                Some(points) => out.extend(points),
                None => out.extend_from_slice(&run[1..run.len() - 1]),
            }
            out.push(run[run.len() - 1]);
        }
        out
    }

    /// Projected Gauss–Newton relaxation towards the discrete geodesic (module docs, stage 3).
    fn relax(
        &self,
        mut nodes: Vec<Node>,
        control: &Control,
    ) -> Result<(Vec<Node>, usize), ShortenError> {
        let h = self.options.spacing;
        let n = nodes.len();
        let mut length = polyline_length(&nodes.iter().map(|p| p.z).collect::<Vec<_>>());
        let mut best = length;
        let mut best_nodes = nodes.clone();
        let mut stale = 0;
        let max = self.options.max_relax_iterations;
        control.begin(max);
        // Nearest-sample distances, reused while points stay within their margin.
        let mut known: Vec<Known> = nodes.par_iter().map(|p| self.known_at(&p.z)).collect();
        for it in 0..max {
            if control.cancelled() {
                return Err(ShortenError::Cancelled);
            }
            control.set_done(it);
            let bases: Vec<Option<[[f64; 6]; 2]>> = nodes
                .par_iter()
                .map(|p| {
                    if p.pinned {
                        None
                    } else {
                        self.design.tangent_basis(&p.z)
                    }
                })
                .collect();
            let moves = self.constrained_geodesic_step(&nodes, &bases, &mut known);
            // Clamp, project, push out of the kerf.
            let candidate: Vec<([f64; 6], Known)> = (0..n)
                .into_par_iter()
                .map(|k| {
                    let Some(v) = moves[k] else {
                        return (nodes[k].z, known[k]);
                    };
                    let norm = dot(&v, &v).sqrt();
                    let v = if norm > 0.5 * h {
                        v.map(|x| x * 0.5 * h / norm)
                    } else {
                        v
                    };
                    let target = add(&nodes[k].z, &v, 1.0);
                    match self.design.project_onto_c(&target) {
                        Ok(p) if p.distance <= 0.5 * h => self
                            .push_out(
                                &p.z_in_base,
                                bases[k].as_ref().expect("free point"),
                                known[k],
                            )
                            .unwrap_or((nodes[k].z, known[k])),
                        _ => (nodes[k].z, known[k]),
                    }
                })
                .collect();
            let old_known = known.clone();
            let mut next: Vec<[f64; 6]> = candidate.iter().map(|c| c.0).collect();
            for (k, c) in candidate.iter().enumerate() {
                known[k] = c.1;
            }
            // Revert the ends of segments that break T or stretch, until none does.
            loop {
                let bad: Vec<usize> = (0..n - 1)
                    .into_par_iter()
                    .filter(|&k| {
                        let moved = next[k] != nodes[k].z || next[k + 1] != nodes[k + 1].z;
                        moved
                            && (distance(&next[k], &next[k + 1]) > 3.0 * h
                                || !self.chord_keeps_threshold_known(
                                    (&next[k], &known[k]),
                                    (&next[k + 1], &known[k + 1]),
                                ))
                    })
                    .collect();
                if bad.is_empty() {
                    break;
                }
                for k in bad {
                    for j in [k, k + 1] {
                        next[j] = nodes[j].z;
                        known[j] = old_known[j];
                    }
                }
            }
            let new_length = polyline_length(&next);
            for (node, z) in nodes.iter_mut().zip(&next) {
                node.z = *z;
            }
            length = new_length;
            // Stop when four iterations in a row have not bettered the best length by the
            // tolerance (with the kerf active the length settles with a small jitter: the
            // step pulls in, the push moves out).
            if length < best {
                stale = if length < best - RELAX_TOLERANCE * best {
                    0
                } else {
                    stale + 1
                };
                best = length;
                best_nodes.clone_from(&nodes);
            } else {
                stale += 1;
            }
            if stale >= RELAX_PATIENCE {
                return Ok((best_nodes, it + 1));
            }
        }
        Ok((best_nodes, max))
    }

    /// For T > 0: a point of C whose certified clearance is below T + m moved out along the
    /// tangent part of the distance gradient; `None` if four pushes do not get it out. The
    /// margin m = δ + h²/(4T) is twice the sagitta by which a chord of length h between two
    /// points at distance T from I dips towards it (the level set {D = T} is a tube of radius
    /// T around the curve I), plus the bracket width, so that chords between pushed points
    /// keep T; the segment test after the push decides.
    fn push_out(
        &self,
        z: &[f64; 6],
        basis: &[[f64; 6]; 2],
        known: Known,
    ) -> Option<([f64; 6], Known)> {
        if !self.constrained() {
            return Some((*z, known));
        }
        let goal = self.kerf_goal();
        if known.lower(z) - self.accel.delta >= goal {
            return Some((*z, known));
        }
        let mut z = *z;
        for _ in 0..4 {
            let Some((d, nearest)) = self.accel.nearest_sample(&z) else {
                return Some((z, Known::far(&z)));
            };
            let lower = d - self.accel.delta;
            if lower >= goal {
                return Some((z, Known { d, at: z }));
            }
            if d <= 0.0 {
                return None;
            }
            // Tangent part of the gradient (basis from the unpushed point: close enough for a
            // push of a fraction of h; the projection puts the point back on C).
            let (_, a) = distance_gradient(&z, &nearest, d, basis);
            let t2 = a[0] * a[0] + a[1] * a[1];
            if t2 < 0.09 {
                return None;
            }
            let push = (goal - lower) / t2;
            let moved = add(&z, &from_tangent(basis, a), push);
            z = self.design.project_onto_c(&moved).ok()?.z_in_base;
        }
        None
    }

    /// The nearest-sample distance at `z` (+∞ when I has no real points).
    fn known_at(&self, z: &[f64; 6]) -> Known {
        match self.accel.nearest_sample(z) {
            Some((d, _)) => Known { d, at: *z },
            None => Known::far(z),
        }
    }

    /// [`Self::chord_keeps_threshold`], first from the ends' known distances: every point of
    /// the chord is within half its length of an end, and the distance is 1-Lipschitz.
    fn chord_keeps_threshold_known(&self, a: (&[f64; 6], &Known), b: (&[f64; 6], &Known)) -> bool {
        if !self.constrained() {
            return true;
        }
        let lower =
            a.1.lower(a.0).min(b.1.lower(b.0)) - self.accel.delta - 0.5 * distance(a.0, b.0);
        lower >= self.options.threshold || self.chord_keeps_threshold(a.0, b.0)
    }
}

/// The distance d from a point `at` to the nearest sample of I: since the distance to the
/// sample is 1-Lipschitz, it is at least d − |q − at| at any q (and the clearance at least that
/// minus δ).
#[derive(Clone, Copy, Debug)]
struct Known {
    d: f64,
    at: [f64; 6],
}

impl Known {
    fn far(z: &[f64; 6]) -> Self {
        Self {
            d: f64::INFINITY,
            at: *z,
        }
    }

    /// A lower bound of the distance to the sample at `q`.
    fn lower(&self, q: &[f64; 6]) -> f64 {
        self.d - distance(q, &self.at)
    }
}

/// Stiffness of the penalty that holds a point on the linearised boundary of the kerf (large
/// against the energy's Hessian, whose blocks are O(1)).
const HOLD_STIFFNESS: f64 = 1e8;

/// A point held on the linearised kerf boundary: aᵀu = τ in its tangent coordinates u, where
/// a = Bᵀn is the tangent part of the distance gradient n and τ = goal − (lower bound).
#[derive(Clone, Copy, Debug)]
struct Hold {
    a: [f64; 2],
    tau: f64,
    /// The gradient n in ℝ⁶ (for aᵀu = nᵀ(Bu)).
    n: [f64; 6],
}

impl Shortener<'_> {
    /// The geodesic step with the kerf as linearised inequality constraints D(q_k) + nᵀv_k ≥
    /// goal for the points near it, by an active set: points whose step would go inside are
    /// held on the boundary (a stiff penalty in the block solve), held points that the
    /// energy pulls outward are released; at most eight rounds.
    fn constrained_geodesic_step(
        &self,
        nodes: &[Node],
        bases: &[Option<[[f64; 6]; 2]>],
        known: &mut [Known],
    ) -> Vec<Option<[f64; 6]>> {
        let n = nodes.len();
        let none = vec![None; n];
        if !self.constrained() {
            return geodesic_step(nodes, bases, &none);
        }
        let h = self.options.spacing;
        let goal = self.kerf_goal();
        // The linearised constraint of every free point within h of the kerf boundary (the
        // known distance decides for the points clearly outside).
        let near: Vec<(Option<Hold>, Option<Known>)> = (0..n)
            .into_par_iter()
            .map(|k| {
                let Some(b) = bases[k].as_ref() else {
                    return (None, None);
                };
                let z = &nodes[k].z;
                if known[k].lower(z) - self.accel.delta > goal + h {
                    return (None, None);
                }
                let Some((d, s)) = self.accel.nearest_sample(z) else {
                    return (None, Some(Known::far(z)));
                };
                let fresh = Known { d, at: *z };
                let lower = d - self.accel.delta;
                if lower > goal + h || d <= 0.0 {
                    return (None, Some(fresh));
                }
                let (n, a) = distance_gradient(z, &s, d, b);
                let hold = Hold {
                    a,
                    tau: goal - lower,
                    n,
                };
                (Some(hold), Some(fresh))
            })
            .collect();
        for (k, (_, fresh)) in near.iter().enumerate() {
            if let Some(f) = fresh {
                known[k] = *f;
            }
        }
        let near: Vec<Option<Hold>> = near.into_iter().map(|x| x.0).collect();
        let mut holds = none.clone();
        let mut moves = geodesic_step(nodes, bases, &holds);
        for _ in 0..8 {
            let mut changed = false;
            for k in 0..n {
                let (Some(c), Some(v)) = (&near[k], &moves[k]) else {
                    continue;
                };
                let rise = dot(&c.n, v);
                if holds[k].is_none() && rise < c.tau {
                    holds[k] = Some(*c);
                    changed = true;
                } else if holds[k].is_some() && rise > c.tau {
                    holds[k] = None;
                    changed = true;
                }
            }
            if !changed {
                break;
            }
            moves = geodesic_step(nodes, bases, &holds);
        }
        moves
    }

    /// The certified clearance a point must keep: T + δ + h²/(4T) (see [`Self::push_out`]).
    fn kerf_goal(&self) -> f64 {
        let (t, h) = (self.options.threshold, self.options.spacing);
        t + self.accel.delta + h * h / (4.0 * t)
    }
}

/// The point at arc length `s` along a polyline.
fn point_at_arclength(zs: &[[f64; 6]], s: f64) -> [f64; 6] {
    let mut acc = 0.0;
    for w in zs.windows(2) {
        let d = distance(&w[0], &w[1]);
        if acc + d >= s && d > 0.0 {
            return add(&w[0], &sub(&w[1], &w[0]), (s - acc) / d);
        }
        acc += d;
    }
    zs[zs.len() - 1]
}

/// The minimiser of Σ|q_{k+1} − q_k|² over displacements B_k u_k of the free points (those
/// with a basis) in their tangent planes: block-tridiagonal normal equations solved by block
/// Thomas elimination per run of free points. Returns each free point's displacement.
fn geodesic_step(
    nodes: &[Node],
    bases: &[Option<[[f64; 6]; 2]>],
    holds: &[Option<Hold>],
) -> Vec<Option<[f64; 6]>> {
    type M2 = nalgebra::Matrix2<f64>;
    type V2 = nalgebra::Vector2<f64>;
    let n = nodes.len();
    let mut out = vec![None; n];
    let cross = |a: &[[f64; 6]; 2], b: &[[f64; 6]; 2]| {
        M2::new(
            dot(&a[0], &b[0]),
            dot(&a[0], &b[1]),
            dot(&a[1], &b[0]),
            dot(&a[1], &b[1]),
        )
    };
    let mut k = 1;
    while k + 1 < n {
        if bases[k].is_none() {
            k += 1;
            continue;
        }
        let start = k;
        while k + 1 < n && bases[k].is_some() {
            k += 1;
        }
        let run = start..k; // free points start..k-1; neighbours start-1 and k are fixed
        let m = run.len();
        let b = |i: usize| bases[start + i].as_ref().expect("free");
        // Diagonal 2I, sub-diagonal L_i = −B_iᵀB_{i−1}, super-diagonal U_i = −B_iᵀB_{i+1}.
        let mut rhs: Vec<V2> = (0..m)
            .map(|i| {
                let q = &nodes[start + i].z;
                let lap: [f64; 6] = std::array::from_fn(|c| {
                    nodes[start + i - 1].z[c] + nodes[start + i + 1].z[c] - 2.0 * q[c]
                });
                V2::new(dot(&b(i)[0], &lap), dot(&b(i)[1], &lap))
            })
            .collect();
        let upper: Vec<M2> = (0..m)
            .map(|i| {
                if i + 1 < m {
                    -cross(b(i), b(i + 1))
                } else {
                    M2::zeros()
                }
            })
            .collect();
        // Forward elimination: D'_i = 2I − L_i D'_{i−1}⁻¹ U_{i−1}.
        let mut diag: Vec<M2> = Vec::with_capacity(m);
        let mut ok = true;
        for i in 0..m {
            let mut d = M2::identity() * 2.0;
            if let Some(hold) = &holds[start + i] {
                let a = V2::new(hold.a[0], hold.a[1]);
                d += a * a.transpose() * HOLD_STIFFNESS;
                rhs[i] += a * (HOLD_STIFFNESS * hold.tau);
            }
            if i > 0 {
                let l = -cross(b(i), b(i - 1));
                let Some(inv) = diag[i - 1].try_inverse() else {
                    ok = false;
                    break;
                };
                d -= l * inv * upper[i - 1];
                rhs[i] = rhs[i] - l * inv * rhs[i - 1];
            }
            diag.push(d);
        }
        if !ok {
            continue;
        }
        let mut u = vec![V2::zeros(); m];
        for i in (0..m).rev() {
            let r = if i + 1 < m {
                rhs[i] - upper[i] * u[i + 1]
            } else {
                rhs[i]
            };
            match diag[i].try_inverse() {
                Some(inv) => u[i] = inv * r,
                None => {
                    ok = false;
                    break;
                }
            }
        }
        if !ok {
            continue;
        }
        for i in 0..m {
            let bi = b(i);
            out[start + i] = Some(from_tangent(bi, [u[i][0], u[i][1]]));
        }
    }
    out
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
        c.cancel.store(true, std::sync::atomic::Ordering::Relaxed);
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
