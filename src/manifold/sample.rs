//! ε-samples of the configuration space C, by the closed-form charts of the five-bar.
//!
//! Construction (the "closed-form accelerator" of the manifold issue):
//! 1. A fine cover U with spacing δ = ε/3: forward kinematics on a (φ, ψ) grid (both assembly
//!    branches; FK is a chart of C away from the input singularities I), inverse kinematics on
//!    an (x, y) grid (all four working modes; IK is a chart away from the output
//!    singularities, in particular across I), and points along I itself (C, D, F collinear,
//!    from φ and from ψ). Grid steps are chosen from the design's length scale so that the
//!    chart's neighbours are within δ where the chart is well conditioned; each grid cell
//!    whose corners are farther apart than δ, or that touches the chart's edge, is split into
//!    four, recursively (up to 6 levels).
//! 2. Greedy subsampling with radius ρ = 2ε/3 (a point is kept unless a kept point lies within
//!    ρ), streamed through a hash grid on (x, y, cos φ) with cells of size ρ (a 6-D ball of
//!    radius ρ projects into the 27 neighbouring cells).
//!
//! Guarantee and its limits: every point of U is within ρ of the sample, so if U is a
//! δ-sample of C the result is a (δ + ρ) = ε-sample. That U is a δ-sample is not proven here
//! (it needs bounds on the charts' derivatives near the points where input and output
//! singularities meet); it is **measured** against an independent, denser check set
//! ([`check_set`]): FK and IK grids offset by half a step and finer, and points along I.
//!
//! All points are base-frame configurations z = (x, y, cos φ, sin φ, cos ψ, sin ψ).

use std::collections::HashMap;

use crate::model::Design;
use crate::model::config::distance as dist;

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

/// Streams points, keeping each unless a kept point lies within `radius`.
pub struct GreedySubsampler {
    radius: f64,
    cells: HashMap<[i64; 3], Vec<u32>>,
    kept: Vec<[f64; 6]>,
}

impl GreedySubsampler {
    /// An empty subsampler.
    pub fn new(radius: f64) -> Self {
        Self {
            radius,
            cells: HashMap::new(),
            kept: Vec::new(),
        }
    }

    fn cell(&self, z: &[f64; 6]) -> [i64; 3] {
        [0, 1, 2].map(|i| (z[i] / self.radius).floor() as i64)
    }

    /// Offers a point; returns whether it was kept.
    pub fn offer(&mut self, z: [f64; 6]) -> bool {
        let c = self.cell(&z);
        let r2 = self.radius * self.radius;
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dc in -1..=1 {
                    if let Some(v) = self.cells.get(&[c[0] + dx, c[1] + dy, c[2] + dc]) {
                        for &k in v {
                            let p = &self.kept[k as usize];
                            let d2: f64 = p.iter().zip(&z).map(|(a, b)| (a - b) * (a - b)).sum();
                            if d2 <= r2 {
                                return false;
                            }
                        }
                    }
                }
            }
        }
        self.cells
            .entry(c)
            .or_default()
            .push(self.kept.len() as u32);
        self.kept.push(z);
        true
    }

    /// The kept points.
    pub fn into_points(self) -> Vec<[f64; 6]> {
        self.kept
    }
}

/// Emits the points of a chart on a grid; each grid cell (of one branch) whose corners are
/// farther apart than `delta` is split into four, recursively (up to 6 levels).
/// `chart(u, v)` returns the configurations there, one per branch, or `None` per branch.
fn chart_cover<const B: usize>(
    u_range: (f64, f64),
    v_range: (f64, f64),
    steps: (usize, usize),
    delta: f64,
    chart: &dyn Fn(f64, f64) -> [Option<[f64; 6]>; B],
    emit: &mut dyn FnMut([f64; 6]),
) {
    let (nu, nv) = steps;
    let hu = (u_range.1 - u_range.0) / nu as f64;
    let hv = (v_range.1 - v_range.0) / nv as f64;
    let at = |i: usize, j: usize| chart(u_range.0 + hu * i as f64, v_range.0 + hv * j as f64);
    let emit_row = |row: &[[Option<[f64; 6]>; B]], emit: &mut dyn FnMut([f64; 6])| {
        for cell in row {
            for z in cell.iter().flatten() {
                emit(*z);
            }
        }
    };
    let mut prev_row: Vec<[Option<[f64; 6]>; B]> = (0..=nv).map(|j| at(0, j)).collect();
    emit_row(&prev_row, emit);
    for i in 1..=nu {
        let row: Vec<[Option<[f64; 6]>; B]> = (0..=nv).map(|j| at(i, j)).collect();
        emit_row(&row, emit);
        let u0 = u_range.0 + hu * (i - 1) as f64;
        for j in 1..=nv {
            let v0 = v_range.0 + hv * (j - 1) as f64;
            for b in 0..B {
                let corners = [prev_row[j - 1][b], row[j - 1][b], prev_row[j][b], row[j][b]];
                refine_cell(u0, v0, hu, hv, b, corners, 0, delta, chart, emit);
            }
        }
        prev_row = row;
    }
}

/// Refinement depth of cells with a corner outside the chart.
const PARTIAL_CELL_DEPTH: u32 = 3;
/// Refinement depth of cells inside the chart.
const FULL_CELL_DEPTH: u32 = 3;

/// Quad refinement of one cell of one branch; corners in the order (u0,v0), (u1,v0), (u0,v1),
/// (u1,v1). Missing corners (the chart's edge) count as far away.
#[allow(clippy::too_many_arguments)]
fn refine_cell<const B: usize>(
    u0: f64,
    v0: f64,
    hu: f64,
    hv: f64,
    b: usize,
    corners: [Option<[f64; 6]>; 4],
    depth: u32,
    delta: f64,
    chart: &dyn Fn(f64, f64) -> [Option<[f64; 6]>; B],
    emit: &mut dyn FnMut([f64; 6]),
) {
    let present: Vec<&[f64; 6]> = corners.iter().flatten().collect();
    // Cells at the chart's edge (a corner missing) are refined less deep: the other chart
    // covers beyond the edge.
    let max_depth = if present.len() == 4 {
        FULL_CELL_DEPTH
    } else {
        PARTIAL_CELL_DEPTH
    };
    if depth >= max_depth || present.is_empty() {
        return;
    }
    let spread = present
        .iter()
        .flat_map(|a| present.iter().map(move |c| dist(a, c)))
        .fold(0.0, f64::max);
    if present.len() == 4 && spread <= delta {
        return;
    }
    let (hu2, hv2) = (0.5 * hu, 0.5 * hv);
    let p = |du: f64, dv: f64| chart(u0 + du, v0 + dv)[b];
    let bottom = p(hu2, 0.0);
    let left = p(0.0, hv2);
    let center = p(hu2, hv2);
    let right = p(hu, hv2);
    let top = p(hu2, hv);
    for z in [bottom, left, center, right, top].into_iter().flatten() {
        emit(z);
    }
    let [c00, c10, c01, c11] = corners;
    let quarters = [
        (0.0, 0.0, [c00, bottom, left, center]),
        (hu2, 0.0, [bottom, c10, center, right]),
        (0.0, hv2, [left, center, c01, top]),
        (hu2, hv2, [center, right, top, c11]),
    ];
    for (du, dv, sub) in quarters {
        refine_cell(
            u0 + du,
            v0 + dv,
            hu2,
            hv2,
            b,
            sub,
            depth + 1,
            delta,
            chart,
            emit,
        );
    }
}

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
fn workspace_box(design: &Design) -> ((f64, f64), (f64, f64)) {
    let p = design.params();
    let r = p.l1 + design.coupler_radius();
    ((p.a_x - r, p.a_x + r), (p.a_y - r, p.a_y + r))
}

/// FK configurations (both branches) at (φ, ψ).
fn fk_chart(design: &Design, phi: f64, psi: f64) -> [Option<[f64; 6]>; 2] {
    match design.forward_kinematics(phi, psi) {
        Ok(s) => [Some(s[0].config.z), Some(s[1].config.z)],
        Err(_) => [None, None],
    }
}

/// IK configurations by working mode (+,+), (+,−), (−,+), (−,−) at (x, y).
fn ik_chart(design: &Design, x: f64, y: f64) -> [Option<[f64; 6]>; 4] {
    let mut out = [None; 4];
    if let Ok(sols) = design.inverse_kinematics(x, y) {
        for s in sols {
            let k = usize::from(s.left < 0) * 2 + usize::from(s.right < 0);
            out[k] = Some(s.config.z);
        }
    }
    out
}

/// Emits a fine cover of C with chart spacing `delta` (see the module docs); returns the
/// counts from FK, IK and I.
pub fn fine_cover(design: &Design, delta: f64, emit: &mut dyn FnMut([f64; 6])) -> [usize; 3] {
    let l = design.length_scale();
    let pi = std::f64::consts::PI;
    // z moves by at most about √(1 + (2ℓ)²) per radian where FK is well conditioned.
    let speed = (1.0 + 4.0 * l * l).sqrt();
    let n_ang = ((2.0 * pi * speed / delta).ceil() as usize).max(8);
    let mut counts = [0usize; 3];
    {
        let mut e = |z: [f64; 6]| {
            counts[0] += 1;
            emit(z);
        };
        chart_cover(
            (-pi, pi),
            (-pi, pi),
            (n_ang, n_ang),
            delta,
            &|u, v| fk_chart(design, u, v),
            &mut e,
        );
    }
    {
        let (bx, by) = workspace_box(design);
        // Where IK is well conditioned the angles move by about 1/ℓ per unit of P.
        let speed = (1.0 + 2.0 / (l * l)).sqrt();
        let nx = (((bx.1 - bx.0) * speed / delta).ceil() as usize).max(8);
        let ny = (((by.1 - by.0) * speed / delta).ceil() as usize).max(8);
        let mut e = |z: [f64; 6]| {
            counts[1] += 1;
            emit(z);
        };
        chart_cover(
            bx,
            by,
            (nx, ny),
            delta,
            &|u, v| ik_chart(design, u, v),
            &mut e,
        );
    }
    for z in input_singularity_points(design, 4 * n_ang, 0.0) {
        counts[2] += 1;
        emit(z);
    }
    counts
}

/// An ε-sample of C (see the module docs for the construction and what is guaranteed).
pub fn epsilon_sample(design: &Design, epsilon: f64) -> Result<Sample, SampleError> {
    if !(epsilon.is_finite() && epsilon > 0.0) {
        return Err(SampleError::BadEpsilon(epsilon));
    }
    let delta = epsilon / 3.0;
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
    let mut greedy = GreedySubsampler::new(epsilon - delta);
    let mut fine = 0usize;
    let counts = fine_cover(design, delta, &mut |z| {
        fine += 1;
        greedy.offer(z);
    });
    Ok(Sample {
        points: greedy.into_points(),
        epsilon,
        fine_points: fine,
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
