//! Time-optimal parametrization of an input path under motor limits, by reachability analysis
//! (TOPP-RA: Pham & Pham, IEEE T-RO 2018), rest to rest.
//!
//! Conventions: s the path's parameter on a grid s₀ < … < s_N, x = ṡ², u = s̈ constant on each
//! stage, so x_{i+1} = x_i + 2Δᵢuᵢ. With q̇ = q′ṡ and q̈ = q′u + q″x, every limit is linear in
//! (u, x) at a grid point (collocation): motor speed |q′ⱼ|√x ≤ vⱼ, acceleration
//! |q′ⱼu + q″ⱼx| ≤ aⱼ, torque |aⱼu + bⱼx + cⱼ| ≤ τⱼ with a = M q′, b = M q″ + h(q, q′) and
//! c = G(q), and the end effector's speed |J_P q′|√x ≤ v_P. A limit is one [`PathConstraint`]
//! object (toppra's shape): a new limit is a new object, not a branch in the solver.
//!
//! The backward pass computes the controllable sets Kᵢ (each a small LP in (u, x), solved
//! exactly by enumerating the vertices of the polygon); the forward pass takes the largest
//! feasible u at each stage. The duration is Σ 2Δᵢ/(√xᵢ + √xᵢ₊₁), exact for constant u.
//! A grid point where no motion is possible (a torque limit that gravity alone exceeds, a
//! stage whose limits leave no x ≥ 0) is reported by its s ([`TimingError`]).

use serde::Serialize;

use super::input_path::{InputPath, PathPoint};
use super::mass_model::MotorLimits;
use super::rigid_body::{Dynamics, DynamicsError, Pose};

/// Why a path cannot be timed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TimingError {
    /// The path meets I (or starts on it): no torque moves the mechanism through there.
    #[error(
        "the path reaches the input singularity I at s = {s:.5} (of {length:.5}): {source}; \
         plan with avoidance or move the end points"
    )]
    InputSingular {
        /// Where.
        s: f64,
        /// The path's length.
        length: f64,
        /// The refusal.
        source: DynamicsError,
    },
    /// No x ≥ 0 satisfies the limits at a grid point, or none reaches the next stage's set.
    #[error(
        "the limits cannot be met at s = {s:.5} of {length:.5} (clearance to I unknown here; \
         σ = sin(θ_DF − θ_CF) = {sine:.3e}): {reason}"
    )]
    Infeasible {
        /// Where.
        s: f64,
        /// The path's length.
        length: f64,
        /// The transmission sine there (small near I).
        sine: f64,
        /// What failed.
        reason: String,
    },
    /// A grid or rate that is not usable.
    #[error("bad timing option: {0}")]
    BadOption(String),
}

/// lo ≤ a·u + b·x ≤ hi at one grid point, from the constraint `source`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Row {
    /// Coefficient of u = s̈.
    pub a: f64,
    /// Coefficient of x = ṡ².
    pub b: f64,
    /// Lower bound.
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
    /// Which constraint (index into the parametrizer's list).
    pub source: usize,
}

/// What a constraint sees at one grid point.
pub struct Stage<'a> {
    /// q, q′, q″.
    pub point: PathPoint,
    /// The pose at q.
    pub pose: &'a Pose,
    /// The dynamics.
    pub dynamics: &'a Dynamics,
}

/// The limits at one grid point: rows in (u, x) and an upper bound on x.
#[derive(Clone, Debug, Default)]
pub struct StageLimits {
    /// Two-sided rows.
    pub rows: Vec<Row>,
    /// x ≤ this (speed limits).
    pub x_max: f64,
    /// Which constraint set `x_max`.
    pub x_max_source: Option<usize>,
}

impl StageLimits {
    fn cap_x(&mut self, x: f64, source: usize) {
        if x < self.x_max {
            self.x_max = x;
            self.x_max_source = Some(source);
        }
    }
}

/// One limit on the motion along the path.
pub trait PathConstraint: Sync {
    /// Its name in reports.
    fn name(&self) -> &'static str;
    /// Adds its rows (or x bound) at a grid point; `me` is its index.
    fn add(&self, stage: &Stage<'_>, me: usize, out: &mut StageLimits);
}

/// |q̇ⱼ| ≤ vⱼ.
pub struct MotorSpeed(pub [f64; 2]);
/// |q̈ⱼ| ≤ aⱼ.
pub struct MotorAcceleration(pub [f64; 2]);
/// |τⱼ| ≤ τⱼ,max.
pub struct MotorTorque(pub [f64; 2]);
/// |Ṗ| ≤ v.
pub struct EndEffectorSpeed(pub f64);

impl PathConstraint for MotorSpeed {
    fn name(&self) -> &'static str {
        "motor speed"
    }
    fn add(&self, stage: &Stage<'_>, me: usize, out: &mut StageLimits) {
        for j in 0..2 {
            let d = stage.point.dq[j].abs();
            if d > 0.0 {
                out.cap_x((self.0[j] / d).powi(2), me);
            }
        }
    }
}

impl PathConstraint for MotorAcceleration {
    fn name(&self) -> &'static str {
        "motor acceleration"
    }
    fn add(&self, stage: &Stage<'_>, me: usize, out: &mut StageLimits) {
        for j in 0..2 {
            out.rows.push(Row {
                a: stage.point.dq[j],
                b: stage.point.ddq[j],
                lo: -self.0[j],
                hi: self.0[j],
                source: me,
            });
        }
    }
}

impl PathConstraint for MotorTorque {
    fn name(&self) -> &'static str {
        "motor torque"
    }
    fn add(&self, stage: &Stage<'_>, me: usize, out: &mut StageLimits) {
        let d = stage.dynamics;
        let a = d.inertia_times(stage.pose, stage.point.dq);
        let m_ddq = d.inertia_times(stage.pose, stage.point.ddq);
        let h = d.velocity_torques(stage.pose, stage.point.dq);
        let c = d.gravity_torques(stage.pose);
        for j in 0..2 {
            out.rows.push(Row {
                a: a[j],
                b: m_ddq[j] + h[j],
                lo: -self.0[j] - c[j],
                hi: self.0[j] - c[j],
                source: me,
            });
        }
    }
}

impl PathConstraint for EndEffectorSpeed {
    fn name(&self) -> &'static str {
        "end-effector speed"
    }
    fn add(&self, stage: &Stage<'_>, me: usize, out: &mut StageLimits) {
        let j = stage.dynamics.p_jacobian(stage.pose);
        let dq = stage.point.dq;
        let v = (j[0][0] * dq[0] + j[0][1] * dq[1]).hypot(j[1][0] * dq[0] + j[1][1] * dq[1]);
        if v > 0.0 {
            out.cap_x((self.0 / v).powi(2), me);
        }
    }
}

/// The constraints of a set of motor limits, in a fixed order (speed, acceleration, torque,
/// end-effector speed when set).
pub fn constraints_of(limits: &MotorLimits) -> Vec<Box<dyn PathConstraint>> {
    let mut out: Vec<Box<dyn PathConstraint>> = vec![
        Box::new(MotorSpeed(limits.max_speed)),
        Box::new(MotorAcceleration(limits.max_acceleration)),
        Box::new(MotorTorque(limits.max_torque)),
    ];
    if let Some(v) = limits.max_end_effector_speed {
        out.push(Box::new(EndEffectorSpeed(v)));
    }
    out
}

/// A cap on |u| and x where no limit bounds them (a stage with q′ = 0), far above anything a
/// motor reaches, so that every stage LP is bounded.
const UNBOUNDED: f64 = 1e12;

/// The 2D LP: max or min x over {(u, x) : rows, 0 ≤ x ≤ x_max, k_lo ≤ x + 2Δu ≤ k_hi}.
/// Returns (min x, max x) or `None` when empty.
fn stage_x_range(limits: &StageLimits, delta: f64, next: (f64, f64)) -> Option<(f64, f64)> {
    // Half-planes n·(u, x) ≤ r.
    let mut half: Vec<([f64; 2], f64)> = Vec::with_capacity(2 * limits.rows.len() + 6);
    for r in &limits.rows {
        half.push(([r.a, r.b], r.hi));
        half.push(([-r.a, -r.b], -r.lo));
    }
    half.push(([0.0, 1.0], limits.x_max.min(UNBOUNDED)));
    half.push(([0.0, -1.0], 0.0));
    half.push(([2.0 * delta, 1.0], next.1));
    half.push(([-2.0 * delta, -1.0], -next.0));
    half.push(([1.0, 0.0], UNBOUNDED));
    half.push(([-1.0, 0.0], UNBOUNDED));
    // A vertex is feasible to rounding: 10⁻⁹ of the magnitudes in each inequality.
    let feasible = |p: [f64; 2]| {
        half.iter().all(|(n, r)| {
            let v = n[0] * p[0] + n[1] * p[1];
            v <= r + 1e-9 * (r.abs() + (n[0] * p[0]).abs() + (n[1] * p[1]).abs() + 1e-12)
        })
    };
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for i in 0..half.len() {
        for j in i + 1..half.len() {
            let (n1, r1) = half[i];
            let (n2, r2) = half[j];
            let det = n1[0] * n2[1] - n1[1] * n2[0];
            if det.abs() <= 1e-14 * (n1[0].abs() + n1[1].abs()) * (n2[0].abs() + n2[1].abs()) {
                continue;
            }
            let u = (r1 * n2[1] - r2 * n1[1]) / det;
            let x = (n1[0] * r2 - n2[0] * r1) / det;
            if feasible([u, x]) {
                lo = lo.min(x);
                hi = hi.max(x);
            }
        }
    }
    (lo <= hi).then_some((lo.max(0.0), hi.max(0.0)))
}

/// The u range at a fixed x: the stage's rows and the next set.
fn stage_u_range(limits: &StageLimits, delta: f64, x: f64, next: (f64, f64)) -> (f64, f64) {
    let (mut lo, mut hi) = ((next.0 - x) / (2.0 * delta), (next.1 - x) / (2.0 * delta));
    for r in &limits.rows {
        if r.a.abs() > 0.0 {
            let (a, b) = ((r.lo - r.b * x) / r.a, (r.hi - r.b * x) / r.a);
            lo = lo.max(a.min(b));
            hi = hi.min(a.max(b));
        }
    }
    (lo.max(-UNBOUNDED), hi.min(UNBOUNDED))
}

/// Where a stage's limits are imposed (toppra's `DiscretizationType`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Discretization {
    /// At the stage's first grid point only: cheaper, and the limits are exceeded between
    /// grid points by an amount that shrinks with the grid.
    Collocation,
    /// Also at its last, with x_{i+1} = x_i + 2Δᵢuᵢ: each stage's constant s̈ keeps the
    /// limits at both of its ends (the default, as in toppra).
    #[default]
    Interpolation,
}

/// Options of the parametrization.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TimingOptions {
    /// Grid points along the path (stages = points − 1).
    pub grid_points: usize,
    /// Rate of the sampled trajectory, Hz.
    pub rate_hz: f64,
    /// Where the limits are imposed.
    pub discretization: Discretization,
}

/// Default grid points.
pub const DEFAULT_GRID_POINTS: usize = 1000;
/// Default control rate, Hz.
pub const DEFAULT_RATE_HZ: f64 = 1000.0;

impl Default for TimingOptions {
    fn default() -> Self {
        Self {
            grid_points: DEFAULT_GRID_POINTS,
            rate_hz: DEFAULT_RATE_HZ,
            discretization: Discretization::Interpolation,
        }
    }
}

impl TimingOptions {
    /// Refuses a grid under 3 points or a rate that is not a positive finite number.
    pub fn validate(&self) -> Result<(), TimingError> {
        if self.grid_points < 3 {
            return Err(TimingError::BadOption(format!(
                "the grid needs at least 3 points, got {}",
                self.grid_points
            )));
        }
        if !(self.rate_hz.is_finite() && self.rate_hz > 0.0) {
            return Err(TimingError::BadOption(format!(
                "the rate must be a positive number of Hz, got {}",
                self.rate_hz
            )));
        }
        Ok(())
    }
}

/// One grid point of the timed path.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct GridState {
    /// s.
    pub s: f64,
    /// x = ṡ².
    pub x: f64,
    /// u = s̈ on the stage from this point (0 at the last).
    pub u: f64,
    /// Time at this point, s.
    pub t: f64,
    /// The controllable set [lo, hi] of x here.
    pub controllable: (f64, f64),
    /// The constraint that limits u here (`None` where none is within 10⁻⁶ of its bound).
    pub active: Option<&'static str>,
}

/// One sample of the timed trajectory.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TimedSample {
    /// Time, s.
    pub t: f64,
    /// Path parameter.
    pub s: f64,
    /// (φ, ψ), rad.
    pub q: [f64; 2],
    /// (φ̇, ψ̇), rad/s.
    pub qd: [f64; 2],
    /// (φ̈, ψ̈), rad/s².
    pub qdd: [f64; 2],
    /// (τ_φ, τ_ψ), N·m.
    pub tau: [f64; 2],
    /// P, base frame, m.
    pub p: [f64; 2],
    /// Signs of ACP and BDF.
    pub working_mode: crate::model::WorkingMode,
}

/// A time-optimal parametrization.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TimedPath {
    /// The duration, s.
    pub duration_s: f64,
    /// The grid.
    pub grid: Vec<GridState>,
    /// Fraction of stages where some limit bounds u (bang-bang: all but the switches).
    pub active_fraction: f64,
    /// Largest |τⱼ|/τⱼ,max, |q̇ⱼ|/vⱼ, |q̈ⱼ|/aⱼ over the grid points.
    pub peak_ratio_on_grid: PeakRatios,
    /// Peak |τ_φ|, |τ_ψ| over the grid, N·m.
    pub peak_torque: [f64; 2],
}

/// Peak use of each limit, as a fraction of it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct PeakRatios {
    /// Motor speed.
    pub speed: f64,
    /// Motor acceleration.
    pub acceleration: f64,
    /// Motor torque.
    pub torque: f64,
}

/// The grid points (uniform in s), their poses and every constraint's rows there (before
/// the discretization scheme combines neighbours): what the solver sees, also exported for
/// the side-by-side run with toppra (`fivebar bench time --export`).
#[allow(clippy::type_complexity)]
pub fn grid_limits(
    dynamics: &Dynamics,
    path: &InputPath,
    constraints: &[Box<dyn PathConstraint>],
    n: usize,
) -> Result<(Vec<PathPoint>, Vec<Pose>, Vec<StageLimits>), TimingError> {
    let (s0, s1) = path.range();
    let length = s1 - s0;
    let s_of = |i: usize| s0 + length * i as f64 / (n - 1) as f64;
    let mut points = Vec::with_capacity(n);
    let mut poses = Vec::with_capacity(n);
    for i in 0..n {
        let point = path.at(s_of(i));
        let pose = dynamics.pose_at(point.q, path.branch).map_err(|source| {
            TimingError::InputSingular {
                s: point.s,
                length,
                source,
            }
        })?;
        points.push(point);
        poses.push(pose);
    }
    let limits = (0..n)
        .map(|i| {
            let stage = Stage {
                point: points[i],
                pose: &poses[i],
                dynamics,
            };
            let mut out = StageLimits {
                x_max: f64::INFINITY,
                ..Default::default()
            };
            for (k, c) in constraints.iter().enumerate() {
                c.add(&stage, k, &mut out);
            }
            out
        })
        .collect();
    Ok((points, poses, limits))
}

/// Times `path` under `limits` (rest to rest).
pub fn parametrize(
    dynamics: &Dynamics,
    path: &InputPath,
    limits: &MotorLimits,
    options: &TimingOptions,
) -> Result<TimedPath, TimingError> {
    options.validate()?;
    limits
        .validate()
        .map_err(|e| TimingError::BadOption(e.to_string()))?;
    let constraints = constraints_of(limits);
    let length = path.range().1 - path.range().0;
    let n = options.grid_points;
    let (points, poses, point_limits) = grid_limits(dynamics, path, &constraints, n)?;
    // Each stage's LP: its own point's limits and, with interpolation, the next point's at
    // x_{i+1} = x + 2Δu: a'u + b'(x + 2Δu) = (a' + 2Δb')u + b'x, and x + 2Δu ≤ x'_max.
    let stage_limits: Vec<StageLimits> = match options.discretization {
        Discretization::Collocation => point_limits.clone(),
        Discretization::Interpolation => (0..n)
            .map(|i| {
                let mut out = point_limits[i].clone();
                if i + 1 < n {
                    let delta = points[i + 1].s - points[i].s;
                    let next = &point_limits[i + 1];
                    for r in &next.rows {
                        out.rows.push(Row {
                            a: r.a + 2.0 * delta * r.b,
                            ..*r
                        });
                    }
                    if next.x_max.is_finite() {
                        out.rows.push(Row {
                            a: 2.0 * delta,
                            b: 1.0,
                            lo: -UNBOUNDED,
                            hi: next.x_max,
                            source: next.x_max_source.unwrap_or(0),
                        });
                    }
                }
                out
            })
            .collect(),
    };
    let infeasible = |i: usize, reason: String| TimingError::Infeasible {
        s: points[i].s,
        length,
        sine: poses[i].sine,
        reason,
    };
    // Backward: controllable sets.
    let mut sets = vec![(0.0, 0.0); n];
    for i in (0..n - 1).rev() {
        let delta = points[i + 1].s - points[i].s;
        sets[i] = stage_x_range(&stage_limits[i], delta, sets[i + 1]).ok_or_else(|| {
            let alone = stage_x_range(&stage_limits[i], delta, (0.0, UNBOUNDED));
            // Holding still (u = x = 0) needs 0 ∈ [lo, hi] of every row: name the one that
            // refuses it (gravity against a torque limit).
            let at_rest = [i, i + 1].into_iter().find_map(|k| {
                point_limits[k]
                    .rows
                    .iter()
                    .find(|r| r.lo > 0.0 || r.hi < 0.0)
                    .map(|r| (k, r))
            });
            if let Some((k, r)) = at_rest {
                return infeasible(
                    k,
                    format!(
                        "holding still here already breaks the {} limit (the load at rest \
                         needs {:.4} beyond it)",
                        constraints[r.source].name(),
                        if r.lo > 0.0 { r.lo } else { -r.hi }
                    ),
                );
            }
            infeasible(
                i,
                if alone.is_none() {
                    "no speed along the path satisfies the limits here, even at rest (a torque \
                     limit below the gravity load?)"
                        .into()
                } else {
                    "no admissible motion here reaches a state from which the rest of the path \
                     can be completed"
                        .into()
                },
            )
        })?;
    }
    if sets[0].0 > 0.0 {
        return Err(infeasible(0, "the path cannot start from rest".into()));
    }
    // Forward: greedy.
    let mut grid = Vec::with_capacity(n);
    let mut x = 0.0f64;
    let mut t = 0.0;
    let mut active_stages = 0usize;
    for i in 0..n {
        if i == n - 1 {
            grid.push(GridState {
                s: points[i].s,
                x,
                u: 0.0,
                t,
                controllable: sets[i],
                active: None,
            });
            break;
        }
        let delta = points[i + 1].s - points[i].s;
        let (lo, hi) = stage_u_range(&stage_limits[i], delta, x, sets[i + 1]);
        if lo > hi + 1e-9 * (lo.abs() + hi.abs() + 1.0) {
            return Err(infeasible(
                i,
                format!("the forward pass found no admissible s̈ (range [{lo:.4e}, {hi:.4e}])"),
            ));
        }
        let u = hi;
        let x_next = (x + 2.0 * delta * u)
            .clamp(sets[i + 1].0, sets[i + 1].1)
            .max(0.0);
        let active = active_constraint(&stage_limits[i], &constraints, u, x, delta, sets[i + 1]);
        if active.is_some() {
            active_stages += 1;
        }
        grid.push(GridState {
            s: points[i].s,
            x,
            u,
            t,
            controllable: sets[i],
            active,
        });
        let v = x.sqrt() + x_next.sqrt();
        if v <= 0.0 {
            return Err(infeasible(
                i,
                "the path stalls (ṡ = 0 on a whole stage)".into(),
            ));
        }
        t += 2.0 * delta / v;
        x = x_next;
    }
    // Peaks over the grid.
    let mut peaks = PeakRatios::default();
    let mut peak_torque = [0.0f64; 2];
    for (i, g) in grid.iter().enumerate() {
        let p = &points[i];
        let sd = g.x.sqrt();
        let qd = [p.dq[0] * sd, p.dq[1] * sd];
        let qdd = [
            p.dq[0] * g.u + p.ddq[0] * g.x,
            p.dq[1] * g.u + p.ddq[1] * g.x,
        ];
        let tau = dynamics.inverse_dynamics(&poses[i], qd, qdd);
        for j in 0..2 {
            peaks.speed = peaks.speed.max(qd[j].abs() / limits.max_speed[j]);
            peaks.acceleration = peaks
                .acceleration
                .max(qdd[j].abs() / limits.max_acceleration[j]);
            peaks.torque = peaks.torque.max(tau[j].abs() / limits.max_torque[j]);
            peak_torque[j] = peak_torque[j].max(tau[j].abs());
        }
    }
    Ok(TimedPath {
        duration_s: t,
        active_fraction: active_stages as f64 / (n - 1) as f64,
        grid,
        peak_ratio_on_grid: peaks,
        peak_torque,
    })
}

/// Which constraint stops u from growing at this stage.
fn active_constraint(
    limits: &StageLimits,
    constraints: &[Box<dyn PathConstraint>],
    u: f64,
    x: f64,
    delta: f64,
    next: (f64, f64),
) -> Option<&'static str> {
    let tight = |value: f64, bound: f64| (value - bound).abs() <= 1e-6 * (bound.abs() + 1e-9);
    for r in &limits.rows {
        let v = r.a * u + r.b * x;
        if r.a != 0.0 && (tight(v, r.hi) || tight(v, r.lo)) {
            return Some(constraints[r.source].name());
        }
    }
    if tight(x + 2.0 * delta * u, next.1) {
        // The next set's bound: a limit further on (or the speed cap) governs.
        return Some("reachability of the next stage");
    }
    None
}

impl TimedPath {
    /// The state at time `t` (clamped to [0, duration]): s, ṡ, s̈.
    pub fn s_at(&self, t: f64) -> (f64, f64, f64) {
        let t = t.clamp(0.0, self.duration_s);
        let k = self.grid.partition_point(|g| g.t <= t).saturating_sub(1);
        let k = k.min(self.grid.len() - 2);
        let g = &self.grid[k];
        let tau = t - g.t;
        let sd0 = g.x.sqrt();
        let s = g.s + sd0 * tau + 0.5 * g.u * tau * tau;
        let next = &self.grid[k + 1];
        (s.min(next.s), (sd0 + g.u * tau).max(0.0), g.u)
    }

    /// The trajectory sampled at `rate_hz` from t = 0 to the duration (its last sample at the
    /// duration itself).
    pub fn sample(
        &self,
        dynamics: &Dynamics,
        path: &InputPath,
        rate_hz: f64,
    ) -> Result<Vec<TimedSample>, TimingError> {
        let steps = (self.duration_s * rate_hz).ceil() as usize;
        let length = path.range().1 - path.range().0;
        let mut out = Vec::with_capacity(steps + 1);
        for k in 0..=steps {
            let t = (k as f64 / rate_hz).min(self.duration_s);
            let (s, sd, sdd) = self.s_at(t);
            let p = path.at(s);
            let qd = [p.dq[0] * sd, p.dq[1] * sd];
            let qdd = [
                p.dq[0] * sdd + p.ddq[0] * sd * sd,
                p.dq[1] * sdd + p.ddq[1] * sd * sd,
            ];
            let pose = dynamics
                .pose_at(p.q, path.branch)
                .map_err(|source| TimingError::InputSingular { s, length, source })?;
            let tau = dynamics.inverse_dynamics(&pose, qd, qdd);
            let config = crate::model::Config::from_angles(pose.joints.p, p.q[0], p.q[1]);
            let sing = dynamics.design().singularities(&config);
            let sign = |v: f64| if v > 0.0 { 1 } else { -1 };
            out.push(TimedSample {
                t,
                s,
                q: p.q,
                qd,
                qdd,
                tau,
                p: pose.joints.p,
                working_mode: crate::model::WorkingMode {
                    left: sign(sing.output_acp),
                    right: sign(sing.output_bdf),
                },
            });
            if t >= self.duration_s {
                break;
            }
        }
        Ok(out)
    }
}

/// The samples as CSV: `t,phi_rad,psi_rad,phi_dot,psi_dot,phi_ddot,psi_ddot,tau_phi,tau_psi,
/// x,y,working_mode`.
pub fn samples_to_csv(samples: &[TimedSample]) -> String {
    let mut s = String::from(
        "t,phi_rad,psi_rad,phi_dot,psi_dot,phi_ddot,psi_ddot,tau_phi,tau_psi,x,y,working_mode\n",
    );
    for p in samples {
        s.push_str(&format!(
            "{:.6},{:.9},{:.9},{:.9},{:.9},{:.9},{:.9},{:.9},{:.9},{:.9},{:.9},{}\n",
            p.t,
            p.q[0],
            p.q[1],
            p.qd[0],
            p.qd[1],
            p.qdd[0],
            p.qdd[1],
            p.tau[0],
            p.tau[1],
            p.p[0],
            p.p[1],
            p.working_mode
        ));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A double integrator's answer: a straight input path q = (s, 0) under only an
    /// acceleration and a speed limit is bang-bang with the closed-form time.
    #[test]
    fn a_straight_path_under_acceleration_and_speed_limits_takes_the_closed_form_time() {
        let limits = StageLimits {
            rows: vec![Row {
                a: 1.0,
                b: 0.0,
                lo: -2.0,
                hi: 2.0,
                source: 0,
            }],
            x_max: 1.0,
            x_max_source: Some(1),
        };
        // Distance 3 with a = 2, v = 1: accelerate 0.5 s (0.25), cruise 2.5 (2.5 s), brake.
        let n = 3001;
        let delta = 3.0 / (n - 1) as f64;
        let mut sets = vec![(0.0, 0.0); n];
        for i in (0..n - 1).rev() {
            sets[i] = stage_x_range(&limits, delta, sets[i + 1]).unwrap();
        }
        let mut x = 0.0f64;
        let mut t = 0.0;
        for i in 0..n - 1 {
            let (_, hi) = stage_u_range(&limits, delta, x, sets[i + 1]);
            let xn = (x + 2.0 * delta * hi).clamp(sets[i + 1].0, sets[i + 1].1);
            t += 2.0 * delta / (x.sqrt() + xn.sqrt());
            x = xn;
        }
        let exact = 0.5 + 2.5 + 0.5;
        assert!((t - exact).abs() < 2e-3, "t = {t}, exact {exact}");
    }

    #[test]
    fn the_stage_lp_finds_the_polygon_s_x_extent() {
        // u ≤ 1, u ≥ −1, x ≤ 4, next set [0, 1] with Δ = 0.1: x ∈ [0, 1.2].
        let limits = StageLimits {
            rows: vec![Row {
                a: 1.0,
                b: 0.0,
                lo: -1.0,
                hi: 1.0,
                source: 0,
            }],
            x_max: 4.0,
            x_max_source: None,
        };
        let (lo, hi) = stage_x_range(&limits, 0.1, (0.0, 1.0)).unwrap();
        assert!(lo.abs() < 1e-12 && (hi - 1.2).abs() < 1e-12, "{lo} {hi}");
        // An empty one: x ≥ 2 needed by the next set, x ≤ 1 here, |u| ≤ 1, Δ = 0.1.
        let limits = StageLimits {
            x_max: 1.0,
            ..limits
        };
        assert_eq!(stage_x_range(&limits, 0.1, (2.0, 3.0)), None);
    }
}
