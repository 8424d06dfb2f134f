//! The path tracker along a straight segment t0 → t1 in the complex t plane: a predictor, a
//! Newton corrector with a convergence test, and step-size control.
//!
//! Two predictors ([`PredictorKind`]):
//! - **Padé (2,1)** (default; [`super::pade`]): the path's Taylor coefficients to order 3 at
//!   the current point from series evaluations and the factorisation the corrector made, so a
//!   step costs **one LU factorisation**: at the predicted point, for the corrector's first
//!   (full) Newton step; the further iterations are simplified Newton with the same factors,
//!   and the next predictor solves with them too (they belong to a point ‖Δx₀‖ away: the
//!   Taylor coefficients are off by a relative O(ω‖Δx₀‖), which the next corrector absorbs).
//!   Step control after Timme (2020) / HomotopyContinuation.jl: the local error is O(Δs⁴), so
//!   from the measured contraction θ = ‖Δx₁‖/‖Δx₀‖ of the corrector (∝ ‖Δx₀‖ ∝ Δs⁴) the next
//!   step is Δs·(θ*/θ)^{1/4} with θ* = `target_contraction`, at most 4× larger (1.25× after
//!   a rejection) and at most half the trust region τ (the estimated distance to the nearest
//!   singularity of the path).
//! - **RK4**: the classical Runge–Kutta predictor on the Davidenko equation
//!   ∂H/∂x · dx/dt = −∂H/∂t, four factorisations per step plus a full Newton corrector; the
//!   tracker of the first releases, kept as a reference for the benchmark.
//!
//! Acceptance (both predictors): the first Newton correction is at most a quarter of the
//! predicted move (plus the known error of the current point: the predictor was accurate and
//! the corrector did not jump to another path), the corrections contract (by half for full
//! Newton; θ ≤ 1/2 for simplified), and the point is within `tol · (1 + ‖x‖∞)` — or, where
//! Newton stalls at the rounding floor of an ill-conditioned point, within `corrector_floor`
//! = 1e-6. Each rejection halves the step; below `min_step` the path is declared failed
//! (never silently dropped). The tolerance: `corrector_tol` = 1e-8 from the checkpoint of
//! [`Tracker::track_through`] on (a path's endgame zone, t ≤ 0.1; the step that lands on the
//! checkpoint included, so the endgame starts from a point that accurate) and in
//! [`Tracker::track`]; `corrector_tol_before_endgame` = 1e-6 before it, where the predictor's
//! error, not the point's, limits the steps (Bertini tracks at 1e-5 before its endgame and
//! 1e-6 during it; end points are refined separately). On the 2000 segments of `fivebar
//! bench nag` the looser tolerance took 1.33 → 1.22 million factorisations, 6.74 → 5.89
//! million solves and 2.06 → 1.43 million value evaluations, with the same real critical
//! points and minimum distances to 2.4e-15 relative (`docs/benchmarks.md`, session 17).
//!
//! Defaults (compare HomotopyContinuation.jl's `TrackerOptions`, Bertini 1.5's `MaxStepSize`,
//! `MaxNewtonIts`): steps in units of |t|, `max_step = 0.1` (at least 10 steps from t = 1 to 0
//! for RK4; the Padé tracker is allowed 0.25 — its trust region does the limiting); at most 5
//! simplified Newton iterations per step after the first full one (Padé; the step control
//! sizes steps so that they suffice: 5 against 3 took 13.65 → 11.49 steps and 1.132 → 1.036
//! million instructions per segment path, `docs/benchmarks.md`, session 16), 3 full ones
//! for RK4.
//!
//! Why one file, past the ~600 lines a file may have: the predictor, the corrector and the step
//! control share one step's state (the LU factors the corrector made and the next predictor
//! reuses, the contraction θ that sizes the next step, the Padé trust region); split apart,
//! that state would have to be passed around or made public, and the
//! one-factorisation-per-step invariant could no longer be read in one place.

use super::C64;
use super::homotopy::{Homotopy, HomotopyWorkspace};
use super::linalg::{Lu, abs, dist_inf, norm_inf};
use super::pade::PadePredictor;

/// Largest step of the RK4 tracker, in units of |t| (module docs).
pub const RK4_MAX_STEP: f64 = 0.1;

/// Most (full) Newton iterations of the RK4 tracker's corrector (module docs).
pub const RK4_CORRECTOR_ITERS: usize = 3;

/// Which predictor the tracker uses (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PredictorKind {
    /// Padé (2,1) from Taylor coefficients: one factorisation per step.
    Pade,
    /// Fourth-order Runge–Kutta: four factorisations per step plus Newton.
    Rk4,
}

/// Tracker settings; see the module docs for the defaults.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackerOptions {
    /// The predictor.
    pub predictor: PredictorKind,
    /// Corrector contraction ‖Δx₁‖/‖Δx₀‖ the Padé step control aims for.
    pub target_contraction: f64,
    /// First step, in units of |t|.
    pub initial_step: f64,
    /// Largest step, in units of |t|.
    pub max_step: f64,
    /// Smallest step (units of |t|) before the path is declared failed.
    pub min_step: f64,
    /// Most steps (accepted + rejected) per segment.
    pub max_steps: usize,
    /// Most steps (accepted + rejected) after the checkpoint of [`Tracker::track_through`]
    /// (for a path, the start of the endgame zone): a nonsingular end point is reached in a
    /// few; a path still short of the end after this many is creeping into a singular end
    /// point or one at infinity (each step a small fraction of the |t| left), which the
    /// endgame classifies from the checkpoint instead.
    pub max_steps_past_checkpoint: usize,
    /// Newton iterations per step: simplified ones after the first full one (Padé), full
    /// ones (RK4).
    pub corrector_iters: usize,
    /// Relative Newton tolerance during tracking (Padé: from the checkpoint of
    /// [`Tracker::track_through`] on, and on the step that lands on it; everywhere in
    /// [`Tracker::track`]).
    pub corrector_tol: f64,
    /// Relative Newton tolerance of the Padé tracker before the checkpoint of
    /// [`Tracker::track_through`] (for a path, before the endgame zone): Bertini's
    /// `TrackTolBeforeEG` against its `TrackTolDuringEG`. The predictor's error, not the
    /// point's, limits the steps there; the point the endgame starts from, and every point
    /// after it, is corrected to `corrector_tol`.
    pub corrector_tol_before_endgame: f64,
    /// Relative accuracy at which a stalled corrector (rounding floor of an ill-conditioned
    /// point) is still accepted.
    pub corrector_floor: f64,
    /// ‖x‖∞ beyond which an affine path is declared diverging (to infinity).
    pub divergence_bound: f64,
}

impl TrackerOptions {
    /// The RK4 tracker of the first releases (max step 0.1), for comparison.
    pub fn rk4() -> Self {
        Self::default().as_rk4()
    }

    /// These settings with the RK4 predictor, its max step [`RK4_MAX_STEP`] and corrector
    /// iterations [`RK4_CORRECTOR_ITERS`] (or smaller ones already set).
    pub fn as_rk4(self) -> Self {
        Self {
            predictor: PredictorKind::Rk4,
            max_step: self.max_step.min(RK4_MAX_STEP),
            corrector_iters: self.corrector_iters.min(RK4_CORRECTOR_ITERS),
            ..self
        }
    }
}

impl Default for TrackerOptions {
    fn default() -> Self {
        Self {
            predictor: PredictorKind::Pade,
            target_contraction: 1.0 / 8.0,
            initial_step: 0.05,
            max_step: 0.25,
            min_step: 1e-14,
            max_steps: 20_000,
            max_steps_past_checkpoint: 200,
            corrector_iters: 5,
            corrector_tol: 1e-8,
            corrector_tol_before_endgame: 1e-6,
            corrector_floor: 1e-6,
            divergence_bound: 1e10,
        }
    }
}

/// Why tracking a segment stopped short.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum TrackFailure {
    /// Steps shrank below `min_step` (a near-singular point or a path crossing).
    #[error("step size fell below the minimum at t = {t}")]
    StepSizeTooSmall {
        /// Where.
        t: C64,
    },
    /// The step budget ran out.
    #[error("step budget exhausted at t = {t}")]
    MaxSteps {
        /// Where.
        t: C64,
    },
    /// ‖x‖ exceeded the divergence bound (the path goes to infinity).
    #[error("path diverged (‖x‖ beyond the bound) at t = {t}")]
    Diverged {
        /// Where.
        t: C64,
    },
    /// ∂H/∂x was exactly singular or not finite.
    #[error("singular Jacobian at t = {t}")]
    SingularJacobian {
        /// Where.
        t: C64,
    },
}

impl TrackFailure {
    /// Where the tracker stopped (the t of the last point reached).
    pub fn t(&self) -> C64 {
        match *self {
            TrackFailure::StepSizeTooSmall { t }
            | TrackFailure::MaxSteps { t }
            | TrackFailure::Diverged { t }
            | TrackFailure::SingularJacobian { t } => t,
        }
    }
}

/// Counts for one tracked segment.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SegmentStats {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps.
    pub rejected: usize,
}

/// Outcome of [`Tracker::track_through`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThroughOutcome {
    /// Whether the end was reached, or why not.
    pub result: Result<(), TrackFailure>,
    /// Whether the point at the checkpoint was recorded.
    pub reached_mid: bool,
    /// Steps over the whole way (up to the failure).
    pub stats: SegmentStats,
}

/// Outcome of Newton's method at fixed t.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NewtonReport {
    /// Whether the last update was below the tolerance.
    pub converged: bool,
    /// Smallest update seen, relative to 1 + ‖x‖∞ (the accuracy reached when convergence
    /// stalls at the rounding floor ≈ ε·κ).
    pub accuracy: f64,
    /// Iterations used.
    pub iters: usize,
    /// ‖last update‖∞.
    pub last_update: f64,
    /// ‖H(x, t)‖∞ at the result.
    pub residual: f64,
    /// κ∞(R ∂H/∂x D) at the result, with D = diag(max(1, |x_j|)) and R equilibrating the rows
    /// (∞ if singular): the relative condition, blind to the scale of the coordinates.
    pub condition: f64,
}

/// Evaluation buffers shared by the predictor and the corrector.
struct Scratch {
    ws: HomotopyWorkspace,
    lu: Lu,
    h: Vec<C64>,
    jac: Vec<C64>,
    dt: Vec<C64>,
}

impl Scratch {
    fn eval<H: Homotopy>(&mut self, homotopy: &H, x: &[C64], t: C64) {
        homotopy.evaluate(x, t, &mut self.ws, &mut self.h, &mut self.jac, &mut self.dt);
    }

    fn ws_values<H: Homotopy>(&mut self, homotopy: &H, x: &[C64], t: C64) {
        homotopy.evaluate_values(x, t, &mut self.ws, &mut self.h);
    }

    /// The Newton update −J⁻¹h with the current factors into `delta`; returns ‖delta‖∞ (NaN
    /// or ∞ when not finite).
    fn newton_update(&self, delta: &mut [C64]) -> f64 {
        for (d, h) in delta.iter_mut().zip(&self.h) {
            *d = -h;
        }
        self.lu.solve(delta);
        norm_inf(delta)
    }

    /// dx/ds = −(∂H/∂x)⁻¹ ∂H/∂t · dt/ds at (x, t), into `out`; false if ∂H/∂x is singular.
    fn velocity<H: Homotopy>(
        &mut self,
        homotopy: &H,
        x: &[C64],
        t: C64,
        dt_ds: C64,
        out: &mut [C64],
    ) -> bool {
        self.eval(homotopy, x, t);
        if !self.lu.factor(&self.jac) {
            return false;
        }
        for (o, d) in out.iter_mut().zip(&self.dt) {
            *o = -d * dt_ds;
        }
        self.lu.solve(out);
        out.iter().all(|v| v.re.is_finite() && v.im.is_finite())
    }
}

/// Copies `x` into the checkpoint's buffer and takes the checkpoint (see
/// [`Tracker::track_through`]); nothing if there is none.
fn record_checkpoint(checkpoint: &mut Option<(f64, &mut [C64])>, x: &[C64]) {
    if let Some((_, x_mid)) = checkpoint.take() {
        x_mid.copy_from_slice(x);
    }
}

/// A tracker bound to one homotopy, with its own scratch space (one per thread).
pub struct Tracker<'h, H: Homotopy> {
    homotopy: &'h H,
    /// Settings.
    pub options: TrackerOptions,
    n: usize,
    scratch: Scratch,
    k: [Vec<C64>; 4],
    x_tmp: Vec<C64>,
    x_new: Vec<C64>,
    delta: Vec<C64>,
    pade: PadePredictor,
    /// Size of the last Newton update of the last accepted point.
    point_accuracy: f64,
    /// Counts of the current (or last) Padé segment, kept for failures.
    last_stats: SegmentStats,
}

impl<'h, H: Homotopy> Tracker<'h, H> {
    /// A tracker for `homotopy`.
    pub fn new(homotopy: &'h H, options: TrackerOptions) -> Self {
        let n = homotopy.n();
        let z = || vec![C64::default(); n];
        Self {
            homotopy,
            options,
            n,
            scratch: Scratch {
                ws: homotopy.workspace(),
                lu: Lu::new(n),
                h: z(),
                jac: vec![C64::default(); n * n],
                dt: z(),
            },
            k: [z(), z(), z(), z()],
            x_tmp: z(),
            x_new: z(),
            delta: z(),
            pade: PadePredictor::new(n),
            point_accuracy: 0.0,
            last_stats: SegmentStats::default(),
        }
    }

    /// The homotopy.
    pub fn homotopy(&self) -> &'h H {
        self.homotopy
    }

    /// Tracks `x` (on the path at t0) to t1 along the straight segment. On success `x` holds
    /// the point at t1 (to the tracking tolerance; refine with [`Self::newton`]).
    pub fn track(&mut self, x: &mut [C64], t0: C64, t1: C64) -> Result<SegmentStats, TrackFailure> {
        match self.options.predictor {
            PredictorKind::Pade => self.track_pade(x, t0, t1, &mut None),
            PredictorKind::Rk4 => self.track_rk4(x, t0, t1),
        }
    }

    /// Tracks `x` from t0 to t1 like [`Self::track`], landing exactly on `t_mid` (a point of
    /// the segment) on the way and copying the point there into `x_mid`. The Padé tracker
    /// goes on from t_mid with its step size, predictor and accuracy (no second start-up:
    /// Newton at the start and a small first step), which two calls of [`Self::track`] would
    /// redo; RK4 makes the two calls. `reached_mid` says whether `x_mid` was set.
    pub fn track_through(
        &mut self,
        x: &mut [C64],
        t0: C64,
        t_mid: C64,
        t1: C64,
        x_mid: &mut [C64],
    ) -> ThroughOutcome {
        match self.options.predictor {
            PredictorKind::Pade => {
                let span = t1 - t0;
                let s_mid = ((t_mid - t0) * span.conj()).re / span.norm_sqr();
                debug_assert!(
                    (t0 + span * s_mid - t_mid).norm() <= 1e-12 * (1.0 + t_mid.norm()),
                    "t_mid must lie on the segment"
                );
                let mut checkpoint = Some((s_mid, x_mid));
                let result = self.track_pade(x, t0, t1, &mut checkpoint);
                ThroughOutcome {
                    result: result.map(|_| ()),
                    // The checkpoint is taken where its point is recorded.
                    reached_mid: checkpoint.is_none(),
                    stats: self.last_stats,
                }
            }
            PredictorKind::Rk4 => {
                let first = self.track_rk4(x, t0, t_mid);
                let Ok(a) = first else {
                    return ThroughOutcome {
                        result: first.map(|_| ()),
                        reached_mid: false,
                        stats: SegmentStats::default(),
                    };
                };
                x_mid.copy_from_slice(x);
                let second = self.track_rk4(x, t_mid, t1);
                let b = second.unwrap_or_default();
                ThroughOutcome {
                    result: second.map(|_| ()),
                    reached_mid: true,
                    stats: SegmentStats {
                        accepted: a.accepted + b.accepted,
                        rejected: a.rejected + b.rejected,
                    },
                }
            }
        }
    }

    /// The segment's span t1 − t0 and the largest and smallest steps in s ∈ [0, 1] (the
    /// options are in units of |t|); `None` for an empty segment.
    fn segment(&self, t0: C64, t1: C64) -> Option<(C64, f64, f64)> {
        let span = t1 - t0;
        let len = span.norm();
        (len > 0.0).then(|| {
            (
                span,
                (self.options.max_step / len).min(1.0),
                self.options.min_step / len,
            )
        })
    }

    /// The Padé tracker (module docs), with an optional checkpoint (s in (0, 1) and the
    /// buffer for the point there; see [`Self::track_through`]), which is taken (set to
    /// `None`) when its point is recorded. The counts so far are kept in `last_stats`, also
    /// on failure.
    fn track_pade(
        &mut self,
        x: &mut [C64],
        t0: C64,
        t1: C64,
        checkpoint: &mut Option<(f64, &mut [C64])>,
    ) -> Result<SegmentStats, TrackFailure> {
        self.last_stats = SegmentStats::default();
        let o = self.options;
        let Some((span, max_ds, min_ds)) = self.segment(t0, t1) else {
            record_checkpoint(checkpoint, x);
            return Ok(SegmentStats::default());
        };
        let len = span.norm();
        let mut stats = SegmentStats::default();
        self.point_accuracy = 0.0;
        let hom = self.homotopy;
        // Newton at the start point (up to 3 full steps): the start may be known less
        // accurately than the tracking tolerance (a constructed seed, the last point of an
        // earlier segment), and the corrector's first-step test needs its accuracy. The last
        // factorisation serves the first predictor.
        let scale = 1.0 + norm_inf(x);
        // The tolerance of the current step (module docs).
        let tol_at = |checkpoint: &Option<(f64, &mut [C64])>, lands_on_it: bool| {
            if checkpoint.is_some() && !lands_on_it {
                o.corrector_tol_before_endgame.max(o.corrector_tol)
            } else {
                o.corrector_tol
            }
        };
        let start_tol = tol_at(
            checkpoint,
            checkpoint.as_ref().is_some_and(|(s, _)| *s <= 0.0),
        );
        for _ in 0..3 {
            self.scratch.eval(hom, x, t0);
            if !self.scratch.lu.factor(&self.scratch.jac) {
                return Err(TrackFailure::SingularJacobian { t: t0 });
            }
            let size = self.scratch.newton_update(&mut self.delta);
            if !size.is_finite() {
                return Err(TrackFailure::SingularJacobian { t: t0 });
            }
            for i in 0..self.n {
                x[i] += self.delta[i];
            }
            self.point_accuracy = size;
            if size <= start_tol * scale {
                break;
            }
        }
        if !self
            .pade
            .localize(hom, &mut self.scratch.ws, &self.scratch.lu, x, t0, span)
        {
            return Err(TrackFailure::SingularJacobian { t: t0 });
        }
        // Steps taken when the checkpoint was recorded (none: no budget past it yet).
        let mut at_checkpoint: Option<usize> = None;
        if checkpoint.as_ref().is_some_and(|(s_mid, _)| *s_mid <= 0.0) {
            record_checkpoint(checkpoint, x);
            at_checkpoint = Some(0);
        }
        let mut s = 0.0f64;
        let mut ds = (0.25 * self.pade.trust_region())
            .min(o.initial_step / len)
            .min(max_ds);
        let mut last_failed = false;
        while s < 1.0 {
            self.last_stats = stats;
            let taken = stats.accepted + stats.rejected;
            if taken >= o.max_steps
                || at_checkpoint.is_some_and(|c| taken - c >= o.max_steps_past_checkpoint)
            {
                return Err(TrackFailure::MaxSteps { t: t0 + span * s });
            }
            ds = ds.min(1.0 - s);
            // Land on the checkpoint exactly (its s, not s + ds rounded).
            let to_mid = checkpoint
                .as_ref()
                .map(|(s_mid, _)| *s_mid)
                .filter(|s_mid| s + ds >= *s_mid);
            if let Some(s_mid) = to_mid {
                ds = s_mid - s;
            }
            let t_new = t0 + span * (s + ds);
            let tol = tol_at(checkpoint, to_mid.is_some());
            self.pade.predict(ds, &mut self.x_new);
            let moved = dist_inf(&self.x_new, x);
            match self.correct_simplified(t_new, moved, tol) {
                Some((first, theta)) => {
                    x.copy_from_slice(&self.x_new);
                    s += ds;
                    if let Some(s_mid) = to_mid {
                        s = s_mid;
                        record_checkpoint(checkpoint, x);
                    }
                    stats.accepted += 1;
                    if to_mid.is_some() {
                        at_checkpoint = Some(stats.accepted + stats.rejected);
                    }
                    self.last_stats = stats;
                    if norm_inf(x) > o.divergence_bound {
                        return Err(TrackFailure::Diverged { t: t0 + span * s });
                    }
                    if s >= 1.0 {
                        break;
                    }
                    // The corrector's factors (at the predicted point) serve the next
                    // predictor.
                    if !self.pade.localize(
                        hom,
                        &mut self.scratch.ws,
                        &self.scratch.lu,
                        x,
                        t0 + span * s,
                        span,
                    ) {
                        return Err(TrackFailure::SingularJacobian { t: t0 + span * s });
                    }
                    let growth: f64 = if last_failed { 1.25 } else { 4.0 };
                    // Δx₀ ∝ Δs⁴ and θ ∝ Δx₀: a step r^{1/4} times longer gives r·Δx₀ and r·θ.
                    // Take the largest r for which θ stays below the target and the corrector
                    // still reaches the tolerance within its iterations.
                    let factor = if theta > 0.0 {
                        let tol = 0.25 * tol_at(checkpoint, false) * (1.0 + norm_inf(x));
                        let m = o.corrector_iters as i32;
                        let r_budget = (tol / (first * theta.powi(m))).powf(1.0 / f64::from(m + 1));
                        let r_theta = o.target_contraction / theta;
                        r_budget.min(r_theta).powf(0.25).min(growth)
                    } else {
                        growth
                    };
                    ds = (ds * factor)
                        .min(0.5 * self.pade.trust_region())
                        .min(max_ds);
                    last_failed = false;
                }
                None => {
                    stats.rejected += 1;
                    self.last_stats = stats;
                    last_failed = true;
                    ds *= 0.5;
                    if ds < min_ds {
                        return Err(TrackFailure::StepSizeTooSmall { t: t0 + span * s });
                    }
                }
            }
        }
        Ok(stats)
    }

    /// Corrector of the Padé tracker on `x_new` at t: one full Newton step (the step's one
    /// factorisation, kept in `scratch.lu`), then simplified Newton with the same factors.
    /// `tol`: the relative tolerance of this step. Returns ‖Δx₀‖ and the contraction
    /// θ = ‖Δx₁‖/‖Δx₀‖ on acceptance (θ = 0 when Δx₀ is at the rounding floor and says
    /// nothing), `None` on rejection.
    fn correct_simplified(&mut self, t: C64, predicted_move: f64, tol: f64) -> Option<(f64, f64)> {
        let o = self.options;
        let n = self.n;
        let hom = self.homotopy;
        let sc = &mut self.scratch;
        sc.eval(hom, &self.x_new, t);
        if !sc.lu.factor(&sc.jac) {
            return None;
        }
        let first = sc.newton_update(&mut self.delta);
        let scale = 1.0 + norm_inf(&self.x_new);
        let noise = 4.0 * self.point_accuracy;
        if !first.is_finite() || first > 0.25 * predicted_move + tol * scale + noise {
            return None;
        }
        for i in 0..n {
            self.x_new[i] += self.delta[i];
        }
        let mut prev = first;
        let mut theta0 = 0.0;
        // Simplified Newton; an iteration that contracts by less than 1/4 (near a singular
        // point the Jacobian changes fast) makes the next one a full Newton step.
        let mut full = false;
        for it in 0..o.corrector_iters {
            if full {
                sc.eval(hom, &self.x_new, t);
                if !sc.lu.factor(&sc.jac) {
                    return None;
                }
            } else {
                sc.ws_values(hom, &self.x_new, t);
            }
            let size = sc.newton_update(&mut self.delta);
            if !size.is_finite() {
                return None;
            }
            let theta = size / prev;
            if it == 0 {
                // Below ~1e-12 relative the first correction is at the rounding floor and
                // θ measures noise, not the predictor.
                theta0 = if first > 1e-12 * scale { theta } else { 0.0 };
            }
            if theta > 0.5 {
                if !full && theta < 1.0 {
                    // Slow, not divergent: keep the update and refactor.
                    for i in 0..n {
                        self.x_new[i] += self.delta[i];
                    }
                    prev = size;
                    full = true;
                    continue;
                }
                // Full Newton stalled: accept only at the rounding floor of an
                // ill-conditioned point (both updates there, the last one no larger).
                if theta <= 1.0
                    && size <= o.corrector_floor * scale
                    && prev <= o.corrector_floor * scale
                {
                    self.point_accuracy = prev;
                    return Some((first, theta0));
                }
                return None;
            }
            for i in 0..n {
                self.x_new[i] += self.delta[i];
            }
            // Error left after this update ≈ θ/(1 − θ)·‖Δx‖ (linear convergence).
            let left = size * theta / (1.0 - theta);
            if size <= tol * scale || left <= tol * scale {
                self.point_accuracy = left.max(size * f64::EPSILON);
                return Some((first, theta0));
            }
            full = theta > 0.25;
            prev = size;
        }
        None
    }

    /// The RK4 tracker (module docs).
    fn track_rk4(&mut self, x: &mut [C64], t0: C64, t1: C64) -> Result<SegmentStats, TrackFailure> {
        let o = self.options;
        let n = self.n;
        let Some((span, max_ds, min_ds)) = self.segment(t0, t1) else {
            return Ok(SegmentStats::default());
        };
        let len = span.norm();
        let mut s = 0.0f64;
        let mut ds = (o.initial_step / len).min(max_ds);
        let mut stats = SegmentStats::default();
        let mut successes = 0;
        self.point_accuracy = 0.0;
        while s < 1.0 {
            if stats.accepted + stats.rejected >= o.max_steps {
                return Err(TrackFailure::MaxSteps { t: t0 + span * s });
            }
            ds = ds.min(1.0 - s);
            let t = t0 + span * s;
            let step = C64::new(ds, 0.0);
            let half = step * 0.5;
            let hom = self.homotopy;
            let [k0, k1, k2, k3] = &mut self.k;
            let sc = &mut self.scratch;
            let xt = &mut self.x_tmp;
            let t_mid = t + span * (ds * 0.5);
            let ok = sc.velocity(hom, x, t, span, k0)
                && {
                    for i in 0..n {
                        xt[i] = x[i] + half * k0[i];
                    }
                    sc.velocity(hom, xt, t_mid, span, k1)
                }
                && {
                    for i in 0..n {
                        xt[i] = x[i] + half * k1[i];
                    }
                    sc.velocity(hom, xt, t_mid, span, k2)
                }
                && {
                    for i in 0..n {
                        xt[i] = x[i] + step * k2[i];
                    }
                    sc.velocity(hom, xt, t + span * ds, span, k3)
                };
            let accepted = ok && {
                for i in 0..n {
                    self.x_new[i] = x[i]
                        + step / 6.0
                            * (self.k[0][i]
                                + 2.0 * self.k[1][i]
                                + 2.0 * self.k[2][i]
                                + self.k[3][i]);
                }
                let moved = dist_inf(&self.x_new, x);
                self.correct(t + span * ds, moved)
            };
            if accepted {
                x.copy_from_slice(&self.x_new);
                s += ds;
                stats.accepted += 1;
                successes += 1;
                if successes >= 3 {
                    ds = (2.0 * ds).min(max_ds);
                    successes = 0;
                }
                if norm_inf(x) > o.divergence_bound {
                    return Err(TrackFailure::Diverged { t: t0 + span * s });
                }
            } else {
                stats.rejected += 1;
                successes = 0;
                ds *= 0.5;
                if ds < min_ds {
                    return Err(if ok {
                        TrackFailure::StepSizeTooSmall { t }
                    } else {
                        TrackFailure::SingularJacobian { t }
                    });
                }
            }
        }
        Ok(stats)
    }

    /// Newton corrector on `x_new` at t; see the module docs for the acceptance test.
    fn correct(&mut self, t: C64, predicted_move: f64) -> bool {
        let o = self.options;
        let mut prev = f64::INFINITY;
        // The current point is known only to `point_accuracy`; a first correction of that size
        // says nothing about the predictor.
        let noise = 4.0 * self.point_accuracy;
        for it in 0..o.corrector_iters {
            self.scratch.eval(self.homotopy, &self.x_new, t);
            if !self.scratch.lu.factor(&self.scratch.jac) {
                return false;
            }
            let size = self.scratch.newton_update(&mut self.delta);
            if !size.is_finite() {
                return false;
            }
            let scale = 1.0 + norm_inf(&self.x_new);
            if it == 0 && size > 0.25 * predicted_move + o.corrector_tol * scale + noise {
                return false;
            }
            if it > 0 && size > 0.5 * prev {
                // Stalled: accept only at the rounding floor of an ill-conditioned point, and
                // only if that floor is still an accurate point for tracking.
                if size <= o.corrector_floor * scale && prev <= o.corrector_floor * scale {
                    self.point_accuracy = prev;
                    return true;
                }
                return false;
            }
            for i in 0..self.n {
                self.x_new[i] += self.delta[i];
            }
            if size <= o.corrector_tol * scale {
                self.point_accuracy = size;
                return true;
            }
            prev = size;
        }
        false
    }

    /// Newton's method at fixed t (refinement of end points): up to `max_iters` iterations,
    /// stopping when the update is below `tol · (1 + ‖x‖∞)` or stops contracting.
    pub fn newton(&mut self, x: &mut [C64], t: C64, max_iters: usize, tol: f64) -> NewtonReport {
        let mut report = NewtonReport {
            converged: false,
            accuracy: f64::INFINITY,
            iters: 0,
            last_update: f64::INFINITY,
            residual: f64::INFINITY,
            condition: f64::INFINITY,
        };
        let mut prev = f64::INFINITY;
        for it in 0..max_iters {
            self.scratch.eval(self.homotopy, x, t);
            if !self.scratch.lu.factor(&self.scratch.jac) {
                report.residual = norm_inf(&self.scratch.h);
                return report;
            }
            let size = self.scratch.newton_update(&mut self.delta);
            report.iters = it + 1;
            if !size.is_finite() || size > prev {
                break;
            }
            for i in 0..self.n {
                x[i] += self.delta[i];
            }
            report.last_update = size;
            prev = size;
            let rel = size / (1.0 + norm_inf(x));
            report.accuracy = report.accuracy.min(rel);
            if rel <= tol {
                report.converged = true;
                break;
            }
        }
        // κ from the last factorisation (of ∂H/∂x at the last iterate but one: the last
        // update is at most the tolerance, far below what changes an order of magnitude);
        // only the residual needs the final point.
        let condition = if report.iters == 0 {
            self.scratch.eval(self.homotopy, x, t);
            if self.scratch.lu.factor(&self.scratch.jac) {
                self.scaled_condition_here(x)
            } else {
                f64::INFINITY
            }
        } else {
            self.scaled_condition_here(x)
        };
        self.scratch.ws_values(self.homotopy, x, t);
        report.residual = norm_inf(&self.scratch.h);
        report.condition = condition;
        report
    }

    /// κ∞(R J D) with D = diag(max(1, |x_j|)) and R scaling each row of J D to unit
    /// ∞-norm, from the factors of J in scratch ([`Lu::scaled_condition_inf`]).
    fn scaled_condition_here(&self, x: &[C64]) -> f64 {
        let d: Vec<f64> = x.iter().map(|xj| abs(xj).max(1.0)).collect();
        self.scratch.lu.scaled_condition_inf(&self.scratch.jac, &d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nag::{ParameterHomotopy, PolySystem};
    use crate::poly::Poly;

    /// x² = t: the two roots meet at t = 0, a singular end point the Padé tracker can only
    /// creep into. Past the checkpoint it stops after `max_steps_past_checkpoint` steps (the
    /// endgame's job from there), with the checkpoint's point recorded.
    #[test]
    fn the_walk_into_a_singular_end_point_stops_at_its_budget() {
        let (x, p) = (Poly::var(2, 0), Poly::var(2, 1));
        let system = PolySystem::from_polys(&[&(&x * &x) - &p], 1, 1);
        let h = ParameterHomotopy {
            system: &system,
            p_start: vec![C64::new(1.0, 0.0)],
            p_target: vec![C64::new(0.0, 0.0)],
        };
        let one = C64::new(1.0, 0.0);
        let (mid, zero) = (C64::new(0.1, 0.0), C64::new(0.0, 0.0));
        let mut to_mid = Tracker::new(&h, TrackerOptions::default());
        let mut x_mid_alone = vec![one];
        let before = to_mid
            .track(&mut x_mid_alone, one, mid)
            .expect("to t = 0.1");
        let budget = 10;
        let mut tracker = Tracker::new(
            &h,
            TrackerOptions {
                max_steps_past_checkpoint: budget,
                ..TrackerOptions::default()
            },
        );
        let (mut x, mut x_mid) = (vec![one], vec![zero]);
        let out = tracker.track_through(&mut x, one, mid, zero, &mut x_mid);
        assert!(
            matches!(out.result, Err(TrackFailure::MaxSteps { .. })),
            "{out:?}"
        );
        assert!(out.reached_mid);
        assert!((x_mid[0] - C64::new(0.1f64.sqrt(), 0.0)).norm() < 1e-7);
        let taken = out.stats.accepted + out.stats.rejected;
        let to_checkpoint = before.accepted + before.rejected;
        assert!(taken <= to_checkpoint + budget + 1, "{taken} steps");
        // Without the budget the same walk goes on far longer.
        let mut unbounded = Tracker::new(
            &h,
            TrackerOptions {
                max_steps_past_checkpoint: usize::MAX,
                ..TrackerOptions::default()
            },
        );
        let (mut x, mut x_mid) = (vec![one], vec![zero]);
        let long = unbounded.track_through(&mut x, one, mid, zero, &mut x_mid);
        assert!(long.stats.accepted + long.stats.rejected > taken + budget);
    }

    /// Before the checkpoint the Padé tracker corrects to `corrector_tol_before_endgame`,
    /// the point it records there and the end point to `corrector_tol`: on katsura-3's
    /// total-degree paths, with the looser tolerance set to 1e-3, the points at t = 0.1 and
    /// at the end are as close to their paths as with 1e-8 throughout. "Close" is a Newton
    /// update there below 1e-7 relative: the corrector stops on its estimate θ/(1 − θ)·‖Δx‖
    /// of the error left, which the update measures; with 1e-8 everywhere it measures up to
    /// 2.9e-8 on these paths, and with the step onto the checkpoint corrected to the loose
    /// tolerance (the mistake this guards against) 1.6e-7 at t = 0.1.
    #[test]
    fn the_loose_tolerance_stops_at_the_checkpoint() {
        use crate::nag::Rng;
        use crate::nag::benchmark_systems::katsura;
        use crate::nag::solve::total_degree_homotopy;
        let mut rng = Rng::new(3);
        let (h, starts, _) = total_degree_homotopy(&katsura(3), &mut rng);
        let n = starts[0].len();
        let (one, mid, end) = (C64::new(1.0, 0.0), C64::new(0.1, 0.0), C64::new(0.01, 0.0));
        let options = |before: f64| TrackerOptions {
            corrector_tol_before_endgame: before,
            ..TrackerOptions::default()
        };
        for start in &starts {
            for before in [1e-8, 1e-3] {
                let mut tracker = Tracker::new(&h, options(before));
                let (mut x, mut x_mid) = (start.clone(), vec![C64::default(); n]);
                let out = tracker.track_through(&mut x, one, mid, end, &mut x_mid);
                assert!(out.result.is_ok() && out.reached_mid, "{out:?}");
                for (point, t) in [(&x_mid, mid), (&x, end)] {
                    let mut y = point.clone();
                    let report = tracker.newton(&mut y, t, 1, 1e-15);
                    let relative = report.last_update / (1.0 + norm_inf(point));
                    assert!(
                        relative <= 1e-7,
                        "update {relative:e} at t = {t}, tolerance before {before:e}"
                    );
                }
            }
        }
    }
}
