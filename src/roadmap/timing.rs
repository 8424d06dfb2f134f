//! A planned path made executable: smoothed to C² in the inputs, its clearance re-checked, and
//! timed under the motors' limits (the dynamics layer's TOPP-RA).
//!
//! The shortened path is a polyline of configurations on C with corners, where q″ is
//! unbounded. It is replaced by the natural cubic spline in the unwrapped inputs (φ, ψ)
//! through all its points, parametrized by the ℝ⁶ arc length of the polyline (so ṡ is a speed
//! on C), and mapped back to C by closed-form FK on the path's one assembly branch. A path
//! that changes branch crosses I, where no torque can drive the mechanism through
//! ([`TimePlanError::CrossesInputSingularity`]). The spline passes through every point of the
//! polyline, so its length stays within a small fraction of it (reported); between points it
//! can bend towards I, so the smoothed curve, sampled [`SAMPLES_PER_SPAN`] times per span,
//! is checked exactly again, segment by segment, by the shortener's own exact check. A
//! clearance below T is an error when the shortened path kept T (smoothing lost it); when the
//! shortened path was below T already (a coarse graph path between edges, an end point in the
//! kerf: the plan's kerf warning says so), the curve is kept and both minima are reported
//! (`keeps_threshold: false`), with the curve's largest deviation from the polyline.

use std::time::Instant;

use serde::Serialize;

use crate::dynamics::input_path::InputPathError;
use crate::dynamics::mass_model::{MassModel, MotorLimits};
use crate::dynamics::topp::{TimedPath, TimedSample, TimingError, TimingOptions, parametrize};
use crate::dynamics::{Dynamics, InputPath};
use crate::model::Config;
use crate::model::config::distance;

use super::shorten::{Shortener, polyline_length};

/// Points of the smoothed curve per span of the input polyline, for its length and its exact
/// clearance check.
pub const SAMPLES_PER_SPAN: usize = 2;

/// Why a plan cannot be timed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TimePlanError {
    /// The path changes assembly branch: it crosses I.
    #[error(
        "the path crosses the input singularity I between s = {s_before:.5} and {s_after:.5} \
         (of {length:.5}): its assembly branch changes there, and no motor torque drives the \
         five-bar through I; plan with avoidance"
    )]
    CrossesInputSingularity {
        /// Arc length of the last point on the first branch.
        s_before: f64,
        /// Arc length of the first point on the other.
        s_after: f64,
        /// The path's length.
        length: f64,
    },
    /// The spline could not be made.
    #[error("the path cannot be splined: {0}")]
    Spline(#[from] InputPathError),
    /// The parametrization failed.
    #[error(transparent)]
    Timing(#[from] TimingError),
    /// The smoothed curve came closer to I than T.
    #[error(
        "the smoothed path comes within {clearance:.5} of I, closer than T = {threshold:.5} \
         (at s ≈ {s:.4}); the shortened path keeps T, its C² spline does not"
    )]
    ClearanceLost {
        /// The least certified clearance.
        clearance: f64,
        /// T.
        threshold: f64,
        /// Arc length of the segment.
        s: f64,
    },
}

/// How the path was smoothed.
#[derive(Clone, Debug, Serialize)]
pub struct SmoothReport {
    /// Length of the shortened (input) polyline, ℝ⁶.
    pub length_shortened: f64,
    /// Length of the smoothed curve (its dense polyline), ℝ⁶.
    pub length_smoothed: f64,
    /// (smoothed − shortened) / shortened.
    pub length_change: f64,
    /// Knots of the spline (the input's points, repeated ones dropped).
    pub knots: usize,
    /// Assembly branch of the whole path (±1).
    pub branch: i8,
    /// Certified least clearance of the smoothed curve's segments (`None`: not checked).
    pub min_clearance: Option<f64>,
    /// Segments of the smoothed curve checked.
    pub segments_checked: usize,
    /// Failed homotopy paths in that check (each counted as clearance 0).
    pub failed_paths: usize,
    /// Whether the smoothed curve keeps T (`None`: not checked).
    pub keeps_threshold: Option<bool>,
    /// Where it does not: the shortened path's own certified least clearance, which was
    /// below T already (a graph path below T between edges at a coarse ε, or an end point
    /// inside the kerf: the plan's kerf warning); the smoothed curve is then kept.
    pub min_clearance_shortened: Option<f64>,
    /// Largest distance of the curve's samples from the shortened polyline, ℝ⁶ (distance to
    /// I is 1-Lipschitz: the curve's clearance is at least the polyline's less this).
    pub max_deviation: f64,
    /// Milliseconds to spline and sample the curve.
    pub smooth_ms: f64,
    /// Milliseconds of the exact check.
    pub check_ms: f64,
}

/// A smoothed path.
#[derive(Clone, Debug)]
pub struct SmoothedPath {
    /// The spline in the inputs.
    pub input_path: InputPath,
    /// The curve sampled on C, base frame.
    pub path: Vec<[f64; 6]>,
    /// How.
    pub report: SmoothReport,
}

/// Smooths `path` (configurations on C, base frame, start first) to a C² spline in the
/// inputs; with `checker`, re-checks its clearance exactly and refuses one below T.
pub fn smooth_path(
    dynamics: &Dynamics,
    path: &[[f64; 6]],
    checker: Option<&Shortener>,
) -> Result<SmoothedPath, TimePlanError> {
    let started = Instant::now();
    let length_shortened = polyline_length(path);
    // Knots: arc length, unwrapped inputs, branch of each point.
    let mut s = Vec::with_capacity(path.len());
    let mut q: Vec<[f64; 2]> = Vec::with_capacity(path.len());
    let mut branch = 0i8;
    let mut along = 0.0;
    let mut last_s = 0.0;
    for (k, z) in path.iter().enumerate() {
        if k > 0 {
            along += distance(&path[k - 1], z);
        }
        if k > 0 && along - last_s <= 1e-12 * length_shortened.max(1e-300) {
            continue;
        }
        let config = Config { z: *z };
        let pose = dynamics
            .pose(&config)
            .map_err(|source| TimingError::InputSingular {
                s: along,
                length: length_shortened,
                source,
            })?;
        let b = if pose.sine > 0.0 { 1 } else { -1 };
        if branch == 0 {
            branch = b;
        } else if b != branch {
            return Err(TimePlanError::CrossesInputSingularity {
                s_before: last_s,
                s_after: along,
                length: length_shortened,
            });
        }
        let (mut phi, mut psi) = (config.phi_rad(), config.psi_rad());
        if let Some(prev) = q.last() {
            phi = unwrap_near(phi, prev[0]);
            psi = unwrap_near(psi, prev[1]);
        }
        s.push(along);
        q.push([phi, psi]);
        last_s = along;
    }
    let knots = s.len();
    let input_path = InputPath::natural(s, q, branch)?;
    let ks = input_path.knots().to_vec();
    let mut curve = Vec::with_capacity((knots - 1) * SAMPLES_PER_SPAN + 1);
    for w in ks.windows(2) {
        for j in 0..SAMPLES_PER_SPAN {
            let u = w[0] + (w[1] - w[0]) * j as f64 / SAMPLES_PER_SPAN as f64;
            curve.push(config_at(dynamics, &input_path, u, length_shortened)?);
        }
    }
    curve.push(config_at(
        dynamics,
        &input_path,
        ks[knots - 1],
        length_shortened,
    )?);
    let length_smoothed = polyline_length(&curve);
    // Every SAMPLES_PER_SPAN-th sample is a knot (an input point); the others lie between.
    let knot_points: Vec<[f64; 6]> = curve.iter().step_by(SAMPLES_PER_SPAN).copied().collect();
    let max_deviation = curve
        .iter()
        .enumerate()
        .filter(|(k, _)| k % SAMPLES_PER_SPAN != 0)
        .map(|(k, z)| {
            let span = k / SAMPLES_PER_SPAN;
            crate::roadmap::accel::point_segment_distance(
                z,
                &knot_points[span],
                &knot_points[span + 1],
            )
        })
        .fold(0.0, f64::max);
    let smooth_ms = started.elapsed().as_secs_f64() * 1e3;
    let mut report = SmoothReport {
        length_shortened,
        length_smoothed,
        length_change: (length_smoothed - length_shortened) / length_shortened.max(1e-300),
        knots,
        branch,
        min_clearance: None,
        segments_checked: 0,
        failed_paths: 0,
        keeps_threshold: None,
        min_clearance_shortened: None,
        max_deviation,
        smooth_ms,
        check_ms: 0.0,
    };
    if let Some(sh) = checker {
        let started = Instant::now();
        if let Some((values, failed, _)) = sh.certified_segment_clearances(&curve) {
            let (k, least) =
                values
                    .iter()
                    .copied()
                    .enumerate()
                    .fold(
                        (0, f64::INFINITY),
                        |a, (k, v)| if v < a.1 { (k, v) } else { a },
                    );
            report.min_clearance = Some(least);
            report.segments_checked = values.len();
            report.failed_paths = failed;
            let threshold = sh.options().threshold;
            report.keeps_threshold = Some(least >= threshold);
            if least < threshold {
                // Below T: an error if the shortened path kept T (smoothing lost it), else the
                // curve is kept with both minima reported.
                let before = sh
                    .certified_segment_clearances(path)
                    .map(|(v, _, _)| v.into_iter().fold(f64::INFINITY, f64::min));
                report.min_clearance_shortened = before;
                if before.is_none_or(|b| b >= threshold) {
                    return Err(TimePlanError::ClearanceLost {
                        clearance: least,
                        threshold,
                        s: polyline_length(&curve[..=k]),
                    });
                }
            }
            report.check_ms = started.elapsed().as_secs_f64() * 1e3;
        }
    }
    Ok(SmoothedPath {
        input_path,
        path: curve,
        report,
    })
}

fn unwrap_near(angle: f64, before: f64) -> f64 {
    let t = std::f64::consts::TAU;
    angle - t * ((angle - before + std::f64::consts::PI) / t).floor()
}

fn config_at(
    dynamics: &Dynamics,
    path: &InputPath,
    s: f64,
    length: f64,
) -> Result<[f64; 6], TimePlanError> {
    let q = path.at(s).q;
    let pose = dynamics
        .pose_at(q, path.branch)
        .map_err(|source| TimingError::InputSingular { s, length, source })?;
    Ok(Config::from_angles(pose.joints.p, q[0], q[1]).z)
}

/// A plan made executable: smoothed, timed, sampled.
#[derive(Clone, Debug, Serialize)]
pub struct TimedPlan {
    /// The mass model and limits used.
    pub model: MassModel,
    /// The grid and rate.
    pub options: TimingOptions,
    /// How the path was smoothed.
    pub smoothing: SmoothReport,
    /// The switch time, s.
    pub duration_s: f64,
    /// Peak |τ_φ|, |τ_ψ| over the grid, N·m.
    pub peak_torque: [f64; 2],
    /// Peak use of each limit on the grid (fractions of it).
    pub peak_ratio_on_grid: crate::dynamics::topp::PeakRatios,
    /// Peak |τ|/τ_max over the sampled trajectory (between grid points the collocated limits
    /// are not enforced; this says by how much they are exceeded there, if at all).
    pub peak_torque_ratio_sampled: f64,
    /// Fraction of stages where some limit is active.
    pub active_fraction: f64,
    /// Milliseconds of the parametrization and the sampling.
    pub timing_ms: f64,
    /// The parametrization (grid).
    #[serde(skip)]
    pub timed: TimedPath,
    /// The smoothed path.
    #[serde(skip)]
    pub smoothed: SmoothedPath,
    /// The trajectory at the control rate.
    #[serde(skip)]
    pub samples: Vec<TimedSample>,
}

/// Smooths, checks (with `checker`) and times `path` under `limits`.
pub fn time_path(
    dynamics: &Dynamics,
    path: &[[f64; 6]],
    limits: &MotorLimits,
    options: &TimingOptions,
    checker: Option<&Shortener>,
) -> Result<TimedPlan, TimePlanError> {
    options.validate()?;
    let smoothed = smooth_path(dynamics, path, checker)?;
    let started = Instant::now();
    let timed = parametrize(dynamics, &smoothed.input_path, limits, options)?;
    let samples = timed.sample(dynamics, &smoothed.input_path, options.rate_hz)?;
    let timing_ms = started.elapsed().as_secs_f64() * 1e3;
    let peak_torque_ratio_sampled = samples
        .iter()
        .flat_map(|p| (0..2).map(move |j| p.tau[j].abs() / limits.max_torque[j]))
        .fold(0.0, f64::max);
    let mut model = *dynamics.model();
    model.limits = *limits;
    Ok(TimedPlan {
        model,
        options: *options,
        smoothing: smoothed.report.clone(),
        duration_s: timed.duration_s,
        peak_torque: timed.peak_torque,
        peak_ratio_on_grid: timed.peak_ratio_on_grid,
        peak_torque_ratio_sampled,
        active_fraction: timed.active_fraction,
        timing_ms,
        timed,
        smoothed,
        samples,
    })
}
