//! Exact Euclidean clearance of configurations and segments to the input-singularity curve
//! I = {F = 0, g = 0} ⊂ ℝ⁶, by parameter homotopies (24 paths from a point, 36 for the interior
//! of a segment, as in the paper).
//!
//! Conventions: inputs and outputs are base-frame configurations; the homotopies run in the
//! canonical frame, which is an isometry of ℝ⁶ (see [`crate::model::frame`]), so distances are
//! the same and arg-mins are mapped back. A segment c0 → c1 is parametrised by
//! t ∈ [0, 1], c(t) = (1 − t)c0 + t c1; its clearance is the least of the end-point clearances
//! and the interior critical values with 0 < t < 1.

use serde::Serialize;

use crate::model::{Config, Design};
use crate::nag::critical::{
    CriticalError, DistanceKind, DistanceSolver, TargetSpread, segment_params,
};
use crate::nag::{Parallelism, PathCounts, SolveOptions};
use crate::poly::Poly;

/// Generic solution counts expected for a non-degenerate five-bar (checked, not assumed: the
/// solvers report what monodromy found).
pub const GENERIC_ENDPOINT_PATHS: usize = 24;
/// See [`GENERIC_ENDPOINT_PATHS`].
pub const GENERIC_SEGMENT_PATHS: usize = 36;

/// Clearance solvers for one design.
#[derive(Clone, Debug)]
pub struct ClearanceSolver {
    design: Design,
    endpoint: DistanceSolver,
    line: DistanceSolver,
}

/// Clearance of one configuration.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PointClearance {
    /// Path counts.
    pub counts: PathCounts,
    /// Number of real critical points.
    pub real_critical_points: usize,
    /// Distance to I; `None` if no real critical point was found (I empty, or failures).
    pub min_distance: Option<f64>,
    /// The nearest point of I, base frame.
    pub argmin: Option<[f64; 6]>,
}

/// Clearance of a segment.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SegmentClearance {
    /// The start point.
    pub start: PointClearance,
    /// The end point.
    pub end: PointClearance,
    /// Path counts of the interior (line) system.
    pub interior: PathCounts,
    /// Smallest interior critical distance with 0 < t < 1, if any.
    pub interior_min: Option<f64>,
    /// min(start, end, interior).
    pub min_distance: Option<f64>,
    /// Where on I it is attained, base frame.
    pub argmin: Option<[f64; 6]>,
    /// The segment parameter t ∈ [0, 1] of the closest point of the segment.
    pub t_min: Option<f64>,
}

/// F1..F4 and g of a design (canonical frame): the equations of I.
pub fn input_singularity_equations(design: &Design) -> Vec<Poly> {
    let s = design.system();
    let mut e = s.f.to_vec();
    e.push(s.g);
    e
}

/// Inputs per axis of the grid [`configuration_spread`] samples.
const SPREAD_GRID: usize = 48;

/// Where the clearance targets lie: the mean and standard deviation of each canonical
/// coordinate of C over a grid of inputs (φ, ψ) ∈ [−π, π)², both assembly branches; `None`
/// if no input of the grid is reachable.
pub fn configuration_spread(design: &Design) -> Option<TargetSpread> {
    let frame = design.frame();
    let mut points: Vec<[f64; 6]> = Vec::new();
    for i in 0..SPREAD_GRID {
        for j in 0..SPREAD_GRID {
            let angle = |k: usize| std::f64::consts::TAU * (k as f64 / SPREAD_GRID as f64 - 0.5);
            if let Ok(branches) = design.forward_kinematics(angle(i), angle(j)) {
                points.extend(branches.iter().map(|b| frame.z_to_canonical(&b.config.z)));
            }
        }
    }
    if points.is_empty() {
        return None;
    }
    let count = points.len() as f64;
    let mean: Vec<f64> = (0..6)
        .map(|k| points.iter().map(|p| p[k]).sum::<f64>() / count)
        .collect();
    let spread = (0..6)
        .map(|k| (points.iter().map(|p| (p[k] - mean[k]).powi(2)).sum::<f64>() / count).sqrt())
        .collect();
    Some(TargetSpread { mean, spread })
}

/// Sample configurations [`ClearanceSolver::new`] picks the end-point hub by.
const HUB_SAMPLES: usize = 8;

/// Up to [`HUB_SAMPLES`] seeded samples: uniform random inputs (φ, ψ) ∈ [−π, π)², each handed
/// to `sample` (with the generator, for draws of its own) until that many give one.
fn seeded_samples(
    seed: u64,
    mut sample: impl FnMut(f64, f64, &mut crate::nag::Rng) -> Option<Vec<f64>>,
) -> Vec<Vec<f64>> {
    let mut rng = crate::nag::Rng::new(seed);
    let mut samples = Vec::new();
    let mut tries = 0;
    while samples.len() < HUB_SAMPLES && tries < 100 * HUB_SAMPLES {
        tries += 1;
        let phi = std::f64::consts::PI * (2.0 * rng.uniform() - 1.0);
        let psi = std::f64::consts::PI * (2.0 * rng.uniform() - 1.0);
        if let Some(s) = sample(phi, psi, &mut rng) {
            samples.push(s);
        }
    }
    samples
}

/// [`HUB_SAMPLES`] seeded random configurations of C (canonical frame): end-point targets to
/// choose the hub by.
fn sample_points(design: &Design, seed: u64) -> Vec<Vec<f64>> {
    let frame = design.frame();
    seeded_samples(seed ^ 0x5a3b1e, |phi, psi, _| {
        let branches = design.forward_kinematics(phi, psi).ok()?;
        Some(frame.z_to_canonical(&branches[0].config.z).to_vec())
    })
}

/// [`HUB_SAMPLES`] seeded random segments of C (canonical frame) as line parameters c0 ++ u:
/// from a random configuration towards a neighbour 0.03 rad away in a random direction of
/// the inputs (a roadmap edge's length), line targets to choose the line hub by.
fn sample_segments(design: &Design, seed: u64) -> Vec<Vec<f64>> {
    let frame = design.frame();
    seeded_samples(seed ^ 0x5e6a1e, |phi, psi, rng| {
        let direction_rad = std::f64::consts::TAU * rng.uniform();
        let a = design.forward_kinematics(phi, psi).ok()?;
        let b = design
            .forward_kinematics(
                phi + 0.03 * direction_rad.cos(),
                psi + 0.03 * direction_rad.sin(),
            )
            .ok()?;
        let c0 = frame.z_to_canonical(&a[0].config.z);
        let c1 = frame.z_to_canonical(&b[0].config.z);
        let (params, len) = segment_params(&c0, &c1);
        (len > 0.0).then_some(params)
    })
}

impl ClearanceSolver {
    /// Solves the end-point and line problems at generic parameters (monodromy until the
    /// generic counts [`GENERIC_ENDPOINT_PATHS`] and [`GENERIC_SEGMENT_PATHS`] are reached,
    /// else to saturation, from up to four seeds: the counts found are reported by the
    /// solvers, not assumed), then
    /// moves the start of both to a hub drawn for C's coordinates
    /// ([`configuration_spread`]): shorter homotopies to every target. Of the draws that keep
    /// every solution, the one that reaches a few seeded sample targets in the fewest steps
    /// ([`DistanceSolver::with_best_hub`]): configurations for end points, short segments in
    /// random input directions for lines (`docs/nag.md`: 15.1 → 13.9 steps per segment path,
    /// 36 finite paths on all 2000 benchmark segments, 84 of them with a duplicate before
    /// `DistanceSolver::solve` separated them, 116 with the first accepted draw;
    /// `docs/nag.md`). Where no hub keeps every solution
    /// the generic start stays (the same results, slower); [`DistanceSolver::starts_at_hub`]
    /// tells.
    pub fn new(design: &Design, seed: u64, options: &SolveOptions) -> Result<Self, CriticalError> {
        let eqs = input_singularity_equations(design);
        let par = Parallelism::Rayon;
        // Monodromy stops at the generic counts (no design has more: special coefficients can
        // only send solutions to infinity or merge them), else at saturation, repeated from
        // other seeds (`nag::critical::GENERIC_RETRIES`) — a degenerate design's counts are
        // lower and stay so. Up to the count the loops are the same, so the solutions are.
        let mut endpoint = DistanceSolver::new(
            &eqs,
            DistanceKind::Endpoint,
            Some(GENERIC_ENDPOINT_PATHS),
            seed,
            options,
            par,
        )?;
        let mut line = DistanceSolver::new(
            &eqs,
            DistanceKind::Line,
            Some(GENERIC_SEGMENT_PATHS),
            seed ^ 0x5eed,
            options,
            par,
        )?;
        if let Some(targets) = configuration_spread(design) {
            let points = sample_points(design, seed);
            if let Ok(moved) = endpoint.with_best_hub(&targets, &points, seed ^ 0x4b0b) {
                endpoint = moved;
            }
            let segments = sample_segments(design, seed);
            if let Ok(moved) = line.with_best_hub(&targets, &segments, seed ^ 0x4b0c) {
                line = moved;
            }
        }
        Ok(Self {
            design: design.clone(),
            endpoint,
            line,
        })
    }

    /// The generic counts the solvers reached: [end point, line], against
    /// [`GENERIC_ENDPOINT_PATHS`] and [`GENERIC_SEGMENT_PATHS`] for a generic design. A lower
    /// count (monodromy saturated short after every seed, or a degenerate design) means every
    /// target homotopy has fewer paths: reported, not hidden (`BuildReport`).
    pub fn generic_counts(&self) -> [usize; 2] {
        [self.endpoint.n_paths(), self.line.n_paths()]
    }

    /// The end-point solver.
    pub fn endpoint_solver(&self) -> &DistanceSolver {
        &self.endpoint
    }

    /// The line solver.
    pub fn line_solver(&self) -> &DistanceSolver {
        &self.line
    }

    fn to_base(&self, w: &[f64]) -> [f64; 6] {
        let w6: [f64; 6] = w.try_into().expect("six coordinates");
        self.design.frame().z_to_base(&w6)
    }

    /// Clearance of a configuration (base frame).
    pub fn point(&self, config: &Config, par: Parallelism) -> PointClearance {
        let c = self.design.frame().z_to_canonical(&config.z);
        let r = self.endpoint.solve(&c, par);
        let best = r.min_distance(None);
        PointClearance {
            counts: r.counts,
            real_critical_points: r.real.len(),
            min_distance: best.map(|b| b.distance),
            argmin: best.map(|b| self.to_base(&b.w)),
        }
    }

    /// The interior part of a segment's clearance: the least critical distance with
    /// 0 < t < 1 (`None` if there is none) and the path counts of the 36-path line homotopy.
    pub fn interior(
        &self,
        c0: &Config,
        c1: &Config,
        par: Parallelism,
    ) -> (Option<f64>, PathCounts) {
        let a = self.design.frame().z_to_canonical(&c0.z);
        let b = self.design.frame().z_to_canonical(&c1.z);
        let (r, len) = self.line.solve_segment(&a, &b, par);
        (
            r.min_distance(Some((0.0, len))).map(|i| i.distance),
            r.counts,
        )
    }

    /// Clearance of the segment c0 → c1 (base frame).
    pub fn segment(&self, c0: &Config, c1: &Config, par: Parallelism) -> SegmentClearance {
        let start = self.point(c0, par);
        let end = self.point(c1, par);
        let a = self.design.frame().z_to_canonical(&c0.z);
        let b = self.design.frame().z_to_canonical(&c1.z);
        let (r, len) = self.line.solve_segment(&a, &b, par);
        let inner = r.min_distance(Some((0.0, len)));
        let mut candidates: Vec<(f64, [f64; 6], f64)> = Vec::new();
        if let (Some(d), Some(w)) = (start.min_distance, start.argmin) {
            candidates.push((d, w, 0.0));
        }
        if let (Some(d), Some(w)) = (end.min_distance, end.argmin) {
            candidates.push((d, w, 1.0));
        }
        if let Some(i) = inner {
            candidates.push((i.distance, self.to_base(&i.w), i.s / len));
        }
        let best = candidates.into_iter().min_by(|x, y| x.0.total_cmp(&y.0));
        SegmentClearance {
            interior: r.counts,
            interior_min: inner.map(|i| i.distance),
            min_distance: best.map(|b| b.0),
            argmin: best.map(|b| b.1),
            t_min: best.map(|b| b.2),
            start,
            end,
        }
    }
}
