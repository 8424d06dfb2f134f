//! ε-samples of the configuration space C, by the closed-form charts of the five-bar.
//!
//! Construction (the "closed-form accelerator" of the manifold issue):
//! 1. A fine cover U on grids of spacing δ = ε/3: forward kinematics on a (φ, ψ) grid (both
//!    assembly branches; FK is a chart of C away from the input singularities I), inverse
//!    kinematics on an (x, y) grid (all four working modes; IK is a chart away from the output
//!    singularities, in particular across I), and points along I itself (C, D, F collinear,
//!    from φ and from ψ). Grid steps are chosen from the design's length scale so that the
//!    chart's neighbours are within δ where the chart is well conditioned; each grid cell
//!    with a point farther than the target δ_f from its corners (to first order, half the
//!    corners' spread), or that touches the chart's edge, is split into four, recursively (3
//!    levels, and the levels from δ to δ_f).
//! 2. Greedy subsampling ([`super::greedy`]) with radius ρ: a point is kept unless a kept point
//!    lies within ρ.
//!
//! Steps 1 and 2 are one stream, in grid order ([`super::chart_cover`]); it runs on every
//! thread of the current rayon pool with the sequential result.
//!
//! Two densities ([`SampleDensity`]), both with δ_f + ρ = ε: `Net` (the default) refines cells
//! down to δ_f = ε/10 and keeps points at ρ = 0.9 ε, so the sample is close to an ε-net
//! (measured coverage just under ε); a cell is not refined when each of its corners already
//! has a kept point within ρ − (half the cell's corner spread), because then, to first order,
//! every point the split would emit lies within ρ of a kept point and would be rejected — so
//! the fine cover costs little more than the coarse one. `Dense` is the first sampler
//! (δ = δ_f = ε/3, ρ = 2ε/3: measured coverage 0.74 ε, 1.6× the points).
//!
//! Guarantee and its limits: every point of U is within ρ of the sample, so if U is a
//! δ_f-sample of C the result is a (δ_f + ρ) = ε-sample. That U is a δ-sample is not proven here
//! (it needs bounds on the charts' derivatives near the points where input and output
//! singularities meet); it is **measured** against an independent, denser check set
//! ([`check_set`]): FK and IK grids offset by half a step and finer, and points along I.
//!
//! All points are base-frame configurations z = (x, y, cos φ, sin φ, cos ψ, sin ψ).

use crate::model::Design;

use super::chart_cover::{ChartGrid, Refinement, chart_cover};
use super::greedy::GreedySubsampler;
use super::kdtree::KdTree;

/// A sample and how it was made.
#[derive(Clone, Debug)]
pub struct Sample {
    /// The sample points, base frame.
    pub points: Vec<[f64; 6]>,
    /// ε it was built for.
    pub epsilon: f64,
    /// Size of the fine cover U.
    pub fine_points: usize,
    /// Points of U from FK, IK and along I.
    pub fine_by_chart: [usize; 3],
}

/// Why sampling was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SampleError {
    /// ε must be a positive finite number.
    #[error("ε must be positive and finite, got {0}")]
    BadEpsilon(f64),
    /// ε so small that the fine cover would not fit in memory.
    #[error(
        "ε = {epsilon} needs a fine cover of about {estimate:.2e} points, more than the \
         limit {limit:.0e}; use a larger ε"
    )]
    TooFine {
        /// ε asked for.
        epsilon: f64,
        /// Estimated size.
        estimate: f64,
        /// The limit.
        limit: f64,
    },
}

/// Largest fine cover attempted.
pub const MAX_FINE_POINTS: f64 = 4e7;

/// Points of I (C, D, F collinear), base frame, from a grid of `n` values of φ and of ψ, for
/// the stretched and the folded dyad.
pub fn input_singularity_points(design: &Design, n: usize, offset: f64) -> Vec<[f64; 6]> {
    let p = *design.params();
    let b = [design.ground_length(), 0.0];
    let mut out = Vec::new();
    let circles = |c0: [f64; 2], r0: f64, c1: [f64; 2], r1: f64| {
        crate::model::kinematics::circle_intersections(c0, r0, c1, r1).ok()
    };
    for (len, sign) in [
        (p.l2 + p.l4, 1.0),
        ((p.l2 - p.l4).abs(), (p.l2 - p.l4).signum()),
    ] {
        if len == 0.0 {
            continue;
        }
        let mut push = |c: [f64; 2], dj: [f64; 2]| {
            let n = (dj[0] - c[0]).hypot(dj[1] - c[1]);
            let f = [
                c[0] + sign * p.l2 * (dj[0] - c[0]) / n,
                c[1] + sign * p.l2 * (dj[1] - c[1]) / n,
            ];
            out.push(design.config_from_cdf([c, dj, f]).z);
        };
        for k in 0..n {
            let a = std::f64::consts::TAU * (k as f64 + offset) / n as f64;
            let c = [p.l1 * a.cos(), p.l1 * a.sin()];
            if let Some(ds) = circles(c, len, b, p.l3) {
                for dj in ds {
                    push(c, dj);
                }
            }
            let dj = [b[0] + p.l3 * a.cos(), p.l3 * a.sin()];
            if let Some(cs) = circles([0.0, 0.0], p.l1, dj, len) {
                for c in cs {
                    push(c, dj);
                }
            }
        }
    }
    out
}

/// Bounding box of the workspace (P), base frame: the disc about A of radius l1 + |CP|.
pub(super) fn workspace_box(design: &Design) -> ((f64, f64), (f64, f64)) {
    let p = design.params();
    let r = p.l1 + design.coupler_radius();
    ((p.a_x - r, p.a_x + r), (p.a_y - r, p.a_y + r))
}

/// FK configurations (both branches) at (φ, ψ).
pub(super) fn fk_chart(design: &Design, phi: f64, psi: f64) -> [Option<[f64; 6]>; 2] {
    match design.forward_kinematics(phi, psi) {
        Ok(s) => [Some(s[0].config.z), Some(s[1].config.z)],
        Err(_) => [None, None],
    }
}

/// IK configurations by working mode (+,+), (+,−), (−,+), (−,−) at (x, y).
pub(super) fn ik_chart(design: &Design, x: f64, y: f64) -> [Option<[f64; 6]>; 4] {
    let mut out = [None; 4];
    if let Ok(sols) = design.inverse_kinematics(x, y) {
        for s in sols {
            let k = usize::from(s.left < 0) * 2 + usize::from(s.right < 0);
            out[k] = Some(s.config.z);
        }
    }
    out
}

/// Streams a cover whose grids have spacing about `delta` and whose cells are refined down to
/// `fine` ≤ `delta` where `greedy` does not already cover them into `greedy`; returns the
/// points offered from FK, IK and I.
fn fine_cover_into(
    design: &Design,
    delta: f64,
    fine: f64,
    greedy: &mut GreedySubsampler,
) -> [usize; 3] {
    let refine = Refinement {
        fine,
        extra_depth: (delta / fine).log2().ceil().max(0.0) as u32,
    };
    let l = design.length_scale();
    let pi = std::f64::consts::PI;
    // z moves by at most about √(1 + (2ℓ)²) per radian where FK is well conditioned.
    let speed = (1.0 + 4.0 * l * l).sqrt();
    let n_ang = ((2.0 * pi * speed / delta).ceil() as usize).max(8);
    let mut counts = [0usize; 3];
    let fk_grid = ChartGrid {
        u_range: (-pi, pi),
        v_range: (-pi, pi),
        steps: (n_ang, n_ang),
    };
    counts[0] = chart_cover(fk_grid, refine, &|u, v| fk_chart(design, u, v), greedy);
    let (bx, by) = workspace_box(design);
    // Where IK is well conditioned the angles move by about 1/ℓ per unit of P.
    let speed_ik = (1.0 + 2.0 / (l * l)).sqrt();
    let nx = (((bx.1 - bx.0) * speed_ik / delta).ceil() as usize).max(8);
    let ny = (((by.1 - by.0) * speed_ik / delta).ceil() as usize).max(8);
    let ik_grid = ChartGrid {
        u_range: bx,
        v_range: by,
        steps: (nx, ny),
    };
    counts[1] = chart_cover(ik_grid, refine, &|u, v| ik_chart(design, u, v), greedy);
    // Points along I, at the fine spacing (I is where the FK chart folds).
    let n_i = ((n_ang as f64) * delta / fine).ceil() as usize;
    for z in input_singularity_points(design, 4 * n_i, 0.0) {
        counts[2] += 1;
        greedy.offer(z);
    }
    counts
}

/// How densely [`epsilon_sample_with`] samples, for the same guarantee ρ + δ_f = ε.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub enum SampleDensity {
    /// Close to an ε-net: cover refined to δ_f = ε/10 where not yet covered, greedy radius
    /// ρ = 0.9 ε. Measured coverage just under ε, about 0.6× the points of `Dense`.
    #[default]
    Net,
    /// The first sampler's settings: cover at δ = ε/3, greedy radius ρ = 2ε/3 (measured
    /// coverage 0.74 ε, about 1.6× the points; where a chart is well conditioned its grid
    /// neighbours are within δ, a cell reaches at most δ/√2 < δ_f and is not split).
    Dense,
}

impl SampleDensity {
    /// (grid spacing δ, refinement target δ_f, greedy radius ρ) for `epsilon`.
    pub fn spacings(self, epsilon: f64) -> (f64, f64, f64) {
        match self {
            SampleDensity::Net => (epsilon / 3.0, epsilon / 10.0, 0.9 * epsilon),
            SampleDensity::Dense => (epsilon / 3.0, epsilon / 3.0, 2.0 * epsilon / 3.0),
        }
    }
}

/// An ε-sample of C with the default density (see the module docs for the construction and
/// what is guaranteed).
pub fn epsilon_sample(design: &Design, epsilon: f64) -> Result<Sample, SampleError> {
    epsilon_sample_with(design, epsilon, SampleDensity::default())
}

/// An ε-sample of C at the given density.
pub fn epsilon_sample_with(
    design: &Design,
    epsilon: f64,
    density: SampleDensity,
) -> Result<Sample, SampleError> {
    if !(epsilon.is_finite() && epsilon > 0.0) {
        return Err(SampleError::BadEpsilon(epsilon));
    }
    let (delta, fine, rho) = density.spacings(epsilon);
    let l = design.length_scale();
    let speed = (1.0 + 4.0 * l * l).sqrt();
    let n_ang = 2.0 * std::f64::consts::PI * speed / delta;
    let estimate = 2.0 * n_ang * n_ang * 3.0;
    if estimate > MAX_FINE_POINTS {
        return Err(SampleError::TooFine {
            epsilon,
            estimate,
            limit: MAX_FINE_POINTS,
        });
    }
    let ((x0, x1), (y0, y1)) = workspace_box(design);
    let mut greedy = GreedySubsampler::new(rho, [x0, y0, -1.0], [x1, y1, 1.0]);
    let counts = fine_cover_into(design, delta, fine, &mut greedy);
    Ok(Sample {
        points: greedy.into_points(),
        epsilon,
        fine_points: counts.iter().sum(),
        fine_by_chart: counts,
    })
}

/// An independent check set: FK and IK grids at `spacing`, offset by half a step from any
/// sampling grid, and points along I offset likewise.
pub fn check_set(design: &Design, spacing: f64) -> Vec<[f64; 6]> {
    let pi = std::f64::consts::PI;
    let n = ((2.0 * pi / spacing).ceil() as usize).max(8);
    let h = 2.0 * pi / n as f64;
    let mut out = Vec::new();
    for i in 0..n {
        for j in 0..n {
            let phi = -pi + h * (i as f64 + 0.5);
            let psi = -pi + h * (j as f64 + 0.37);
            out.extend(fk_chart(design, phi, psi).into_iter().flatten());
        }
    }
    let (bx, by) = workspace_box(design);
    let l = design.length_scale();
    let m = (((bx.1 - bx.0) / (spacing * l)).ceil() as usize).max(8);
    for i in 0..m {
        for j in 0..m {
            let x = bx.0 + (bx.1 - bx.0) * (i as f64 + 0.41) / m as f64;
            let y = by.0 + (by.1 - by.0) * (j as f64 + 0.59) / m as f64;
            out.extend(ik_chart(design, x, y).into_iter().flatten());
        }
    }
    out.extend(input_singularity_points(design, 8 * n, 0.5));
    out
}

/// The largest distance from a point of `check` to the nearest point of `sample`.
pub fn coverage_radius(sample: &[[f64; 6]], check: &[[f64; 6]]) -> f64 {
    let tree = KdTree::new(sample);
    check
        .iter()
        .map(|q| tree.nearest(q).map_or(f64::INFINITY, |(_, d)| d))
        .fold(0.0, f64::max)
}
