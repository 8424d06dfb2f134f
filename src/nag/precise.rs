//! Path tracking in double-double precision ([`super::dd`]), for the few paths double
//! precision cannot follow: a parameter homotopy F(x; p(t)), p(t) = t·p_start + (1 − t)·p_target
//! as [`super::homotopy::ParameterHomotopy`], evaluated term by term from the
//! [`PolySystem`]'s terms in double-double, an RK4 predictor on the Davidenko equation
//! ∂H/∂x·ẋ = −∂H/∂t and a full Newton corrector, both on double-double LU factors, then
//! Newton at t = 0.
//!
//! Why: near parameters where solutions are at infinity, the solutions nearby are huge and
//! ill-conditioned (a bench segment of the five-bar's line system: four critical points at
//! |w| ≈ 3·10⁴ with κ ≈ 2–4·10¹⁰; `docs/nag.md`). Double precision (unit roundoff 1.1e-16)
//! cannot refine them — Newton's updates stall near u·κ ≈ 10⁻⁶, above the tracking
//! tolerance — and their paths jump onto other solutions, whereas 32 digits follow them.
//! Bertini's adaptive precision is the same remedy; here it is a fallback for paths that
//! still lack a solution after everything in double precision, not a mode of the tracker
//! (that segment: 0.75 G instructions for 8 paths, ~20 double-precision segment solves).
//!
//! Tolerances (from the unit roundoff u = 1.2e-32: Newton's updates stall near u·κ): the
//! corrector accepts at 1e-16·(1 + ‖x‖∞) while tracking, and the end point when its last
//! Newton update at t = 0 is below [`PreciseOptions::accept_tol`] = 1e-16 relative — below
//! anything a double-precision refinement can reach, and above the double-double floor for
//! κ up to ~10¹⁵.

use super::C64;
use super::dd::{Cdd, Dd};
use super::linalg::Lu;
use super::system::PolySystem;

/// Settings of [`track_precisely`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PreciseOptions {
    /// Relative Newton tolerance while tracking.
    pub corrector_tol: f64,
    /// Relative size of the last Newton update at t = 0 for an end point to count as
    /// converged.
    pub accept_tol: f64,
    /// Largest step in t.
    pub max_step: f64,
    /// Smallest step, relative to the t left, before the path is given up (relative: a
    /// path into a cluster of solutions needs ever smaller steps in t on its way to 0).
    pub min_step: f64,
    /// Most steps (accepted + rejected).
    pub max_steps: usize,
}

impl Default for PreciseOptions {
    fn default() -> Self {
        Self {
            corrector_tol: 1e-16,
            accept_tol: 1e-16,
            max_step: 0.05,
            min_step: 1e-10,
            max_steps: 20_000,
        }
    }
}

/// Why a precise track stopped short.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum PreciseFailure {
    /// The step fell below `min_step`.
    #[error("step size fell below the minimum at t = {t}")]
    StepSizeTooSmall {
        /// Where.
        t: f64,
    },
    /// The step budget ran out.
    #[error("step budget exhausted at t = {t}")]
    MaxSteps {
        /// Where.
        t: f64,
    },
    /// The Jacobian was exactly singular or not finite.
    #[error("singular Jacobian at t = {t}")]
    SingularJacobian {
        /// Where.
        t: f64,
    },
    /// Newton at t = 0 did not reach `accept_tol`.
    #[error("the end point did not refine (last update {update:e} relative)")]
    NotRefined {
        /// The last Newton update, relative to 1 + ‖x‖∞.
        update: f64,
    },
}

/// The end of a precise track: the point (rounded to double precision), its condition number
/// κ∞ (rows equilibrated, columns scaled by max(1, |x_j|), as the double-precision tracker
/// reports it), the residual and the steps taken.
#[derive(Clone, Debug, PartialEq)]
pub struct PreciseEnd {
    /// The end point in the system's coordinates.
    pub x: Vec<C64>,
    /// κ∞ at the end point.
    pub condition: f64,
    /// ‖F(x; p_target)‖∞ evaluated in double-double at the end point.
    pub residual: f64,
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps.
    pub rejected_steps: usize,
}

/// A term: equation, coefficient, factors (input, exponent) with inputs the variables
/// followed by the parameters.
type Term = (usize, Cdd, Vec<(usize, u32)>);

/// F(x; p(t)) in double-double.
struct PreciseHomotopy {
    n: usize,
    terms: Vec<Term>,
    p_target: Vec<Cdd>,
    /// dp/dt = p_start − p_target.
    dp: Vec<Cdd>,
}

/// Values, Jacobian (row-major) and ∂H/∂t at one point.
struct Evaluation {
    values: Vec<Cdd>,
    jac: Vec<Cdd>,
    dt: Vec<Cdd>,
}

impl PreciseHomotopy {
    fn new(system: &PolySystem, p_start: &[C64], p_target: &[C64]) -> Self {
        assert_eq!(
            system.n_vars(),
            system.n_equations(),
            "a square system is tracked"
        );
        let terms = system
            .term_list()
            .into_iter()
            .map(|(eq, c, f)| (eq, Cdd::from_c64(c), f))
            .collect();
        let p_target: Vec<Cdd> = p_target.iter().map(|&v| Cdd::from_c64(v)).collect();
        let dp = p_start
            .iter()
            .zip(&p_target)
            .map(|(&a, &b)| Cdd::from_c64(a) - b)
            .collect();
        Self {
            n: system.n_vars(),
            terms,
            p_target,
            dp,
        }
    }

    fn evaluate(&self, x: &[Cdd], t: Dd, out: &mut Evaluation) {
        let n = self.n;
        let mut inputs: Vec<Cdd> = x.to_vec();
        inputs.extend(
            self.p_target
                .iter()
                .zip(&self.dp)
                .map(|(&p, &d)| p + d.scale(t)),
        );
        out.values.fill(Cdd::ZERO);
        out.jac.fill(Cdd::ZERO);
        out.dt.fill(Cdd::ZERO);
        let mut powers: Vec<Cdd> = Vec::new();
        let mut derivatives: Vec<Cdd> = Vec::new();
        for (eq, coeff, factors) in &self.terms {
            powers.clear();
            derivatives.clear();
            for &(input, exp) in factors {
                let v = inputs[input];
                let mut below = Cdd::ONE;
                for _ in 1..exp {
                    below = below * v;
                }
                powers.push(below * v);
                derivatives.push(below.scale(Dd::from_f64(f64::from(exp))));
            }
            let mut value = *coeff;
            for p in &powers {
                value = value * *p;
            }
            out.values[*eq] = out.values[*eq] + value;
            for (k, &(input, _)) in factors.iter().enumerate() {
                let mut partial = *coeff * derivatives[k];
                for (j, p) in powers.iter().enumerate() {
                    if j != k {
                        partial = partial * *p;
                    }
                }
                if input < n {
                    out.jac[eq * n + input] = out.jac[eq * n + input] + partial;
                } else {
                    out.dt[*eq] = out.dt[*eq] + partial * self.dp[input - n];
                }
            }
        }
    }
}

/// LU with partial pivoting in double-double (row-major n × n).
struct PreciseLu {
    n: usize,
    lu: Vec<Cdd>,
    piv: Vec<usize>,
}

impl PreciseLu {
    fn factor(a: &[Cdd], n: usize) -> Option<Self> {
        let mut lu = a.to_vec();
        let mut piv = vec![0; n];
        for k in 0..n {
            let p = (k..n)
                .max_by(|&i, &j| lu[i * n + k].l1_norm().total_cmp(&lu[j * n + k].l1_norm()))
                .expect("k < n");
            let pivot = lu[p * n + k].l1_norm();
            if pivot <= 0.0 || !pivot.is_finite() {
                return None;
            }
            piv[k] = p;
            if p != k {
                for j in 0..n {
                    lu.swap(k * n + j, p * n + j);
                }
            }
            let d = lu[k * n + k];
            for i in k + 1..n {
                let m = lu[i * n + k] / d;
                lu[i * n + k] = m;
                for j in k + 1..n {
                    lu[i * n + j] = lu[i * n + j] - m * lu[k * n + j];
                }
            }
        }
        Some(Self { n, lu, piv })
    }

    fn solve(&self, b: &mut [Cdd]) {
        let n = self.n;
        for k in 0..n {
            b.swap(k, self.piv[k]);
        }
        for i in 1..n {
            let mut s = b[i];
            for j in 0..i {
                s = s - self.lu[i * n + j] * b[j];
            }
            b[i] = s;
        }
        for i in (0..n).rev() {
            let mut s = b[i];
            for j in i + 1..n {
                s = s - self.lu[i * n + j] * b[j];
            }
            b[i] = s / self.lu[i * n + i];
        }
    }
}

fn norm_inf(x: &[Cdd]) -> f64 {
    x.iter().map(|v| v.norm()).fold(0.0, f64::max)
}

/// Which right-hand side [`PreciseTracker::solve_at`] takes.
#[derive(Clone, Copy)]
enum Rhs {
    /// H: the Newton update.
    Values,
    /// ∂H/∂t: the velocity.
    Dt,
}

/// The tracker's state: the homotopy and its buffers.
struct PreciseTracker {
    h: PreciseHomotopy,
    eval: Evaluation,
}

impl PreciseTracker {
    /// The tracker of `h`, with its evaluation buffers.
    fn new(h: PreciseHomotopy) -> Self {
        let n = h.n;
        Self {
            eval: Evaluation {
                values: vec![Cdd::ZERO; n],
                jac: vec![Cdd::ZERO; n * n],
                dt: vec![Cdd::ZERO; n],
            },
            h,
        }
    }

    /// −J⁻¹·v at (x, t) into `out`, v = H (the Newton update) or ∂H/∂t (the velocity ẋ);
    /// None where J is singular or the result is not finite.
    fn solve_at(&mut self, x: &[Cdd], t: Dd, rhs: Rhs, out: &mut [Cdd]) -> Option<()> {
        self.h.evaluate(x, t, &mut self.eval);
        let lu = PreciseLu::factor(&self.eval.jac, self.h.n)?;
        let v = match rhs {
            Rhs::Values => &self.eval.values,
            Rhs::Dt => &self.eval.dt,
        };
        for (o, v) in out.iter_mut().zip(v) {
            *o = -*v;
        }
        lu.solve(out);
        out.iter().all(|d| d.is_finite()).then_some(())
    }

    /// Newton at t from x: up to `iters` full steps, each contracting by half; on convergence
    /// to `tol`·(1 + ‖x‖∞) the first update's size and the last one's relative to 1 + ‖x‖∞.
    fn correct(&mut self, x: &mut [Cdd], t: Dd, iters: usize, tol: f64) -> Option<(f64, f64)> {
        let n = self.h.n;
        let mut delta = vec![Cdd::ZERO; n];
        let mut first = f64::NAN;
        let mut prev = f64::INFINITY;
        for it in 0..iters {
            self.solve_at(x, t, Rhs::Values, &mut delta)?;
            let size = norm_inf(&delta);
            if it == 0 {
                first = size;
            } else if size > 0.5 * prev {
                return None;
            }
            for (xi, d) in x.iter_mut().zip(&delta) {
                *xi = *xi + *d;
            }
            let scale = 1.0 + norm_inf(x);
            if size <= tol * scale {
                return Some((first, size / scale));
            }
            prev = size;
        }
        None
    }
}

/// Tracks `start` (a solution at p_start, known to double precision) to p_target in
/// double-double precision and refines the end point there (module docs).
pub fn track_precisely(
    system: &PolySystem,
    p_start: &[C64],
    p_target: &[C64],
    start: &[C64],
    options: &PreciseOptions,
) -> Result<PreciseEnd, PreciseFailure> {
    let mut tracker = PreciseTracker::new(PreciseHomotopy::new(system, p_start, p_target));
    let n = tracker.h.n;
    let mut x: Vec<Cdd> = start.iter().map(|&v| Cdd::from_c64(v)).collect();
    // The start is known to double precision: refine it first.
    tracker
        .correct(&mut x, Dd::ONE, 8, options.corrector_tol)
        .ok_or(PreciseFailure::SingularJacobian { t: 1.0 })?;
    let mut t = 1.0f64;
    let mut step = options.max_step.min(0.01);
    let (mut accepted, mut rejected, mut streak) = (0usize, 0usize, 0usize);
    let mut k = [
        vec![Cdd::ZERO; n],
        vec![Cdd::ZERO; n],
        vec![Cdd::ZERO; n],
        vec![Cdd::ZERO; n],
    ];
    let mut stage = vec![Cdd::ZERO; n];
    while t > 0.0 {
        if accepted + rejected >= options.max_steps {
            return Err(PreciseFailure::MaxSteps { t });
        }
        step = step.min(t);
        let t_new = if step >= t { 0.0 } else { t - step };
        let dt = Dd::from_f64(t_new) - Dd::from_f64(t);
        let half = dt * Dd::from_f64(0.5);
        let td = Dd::from_f64(t);
        // RK4 on dx/dt.
        let ok = (|| {
            tracker.solve_at(&x, td, Rhs::Dt, &mut k[0])?;
            for i in 0..n {
                stage[i] = x[i] + k[0][i].scale(half);
            }
            tracker.solve_at(&stage, td + half, Rhs::Dt, &mut k[1])?;
            for i in 0..n {
                stage[i] = x[i] + k[1][i].scale(half);
            }
            tracker.solve_at(&stage, td + half, Rhs::Dt, &mut k[2])?;
            for i in 0..n {
                stage[i] = x[i] + k[2][i].scale(dt);
            }
            tracker.solve_at(&stage, td + dt, Rhs::Dt, &mut k[3])?;
            let sixth = dt / Dd::from_f64(6.0);
            for i in 0..n {
                let two = Dd::from_f64(2.0);
                let sum = k[0][i] + k[1][i].scale(two) + k[2][i].scale(two) + k[3][i];
                stage[i] = x[i] + sum.scale(sixth);
            }
            Some(())
        })();
        let moved = ok.map(|_| {
            x.iter()
                .zip(&stage)
                .map(|(a, b)| (*b - *a).norm())
                .fold(0.0, f64::max)
        });
        let mut candidate = stage.clone();
        let corrected = moved.and_then(|moved| {
            let (first, _) = tracker.correct(&mut candidate, td + dt, 4, options.corrector_tol)?;
            // The predictor was accurate: the first correction is small against the move.
            let scale = 1.0 + norm_inf(&candidate);
            (first <= 0.25 * moved + options.corrector_tol * scale).then_some(())
        });
        if corrected.is_some() {
            x = candidate;
            t = t_new;
            accepted += 1;
            streak += 1;
            if streak >= 2 {
                step = (step * 2.0).min(options.max_step);
                streak = 0;
            }
        } else {
            rejected += 1;
            streak = 0;
            step *= 0.5;
            if step < options.min_step * t {
                return Err(PreciseFailure::StepSizeTooSmall { t });
            }
        }
    }
    // Newton at t = 0 down to the double-double floor.
    tracker.refine_at_target(&mut x, 8, None, options.accept_tol)?;
    Ok(tracker.end(&x, accepted, rejected))
}

/// The largest κ at which a point refined in double-double ([`polish_precisely`]) is
/// nonsingular: its Newton update reached 1e-16 relative, and κ∞ is still estimated
/// meaningfully from the Jacobian rounded to double (u·κ ≤ 10⁻¹); double-double leaves it
/// ≥ 17 correct digits (u_dd·κ ≤ 1.2·10⁻¹⁷), more than a double-precision point at the
/// double-precision bound (`singular_condition` = 10¹⁰, ~6 digits).
pub const PRECISE_SINGULAR_CONDITION: f64 = 1e15;

/// Newton's method at the target (t = 0) in double-double from `x`, a finite solution known
/// to double precision only, for a point too ill-conditioned for double precision to refine
/// (κ ~ 10⁷–10⁹: its updates stall near u·κ ≈ 10⁻⁹–10⁻⁷, above the tolerance a nonsingular
/// end point must reach). Each update must shrink to at most a quarter of the one before, as
/// Newton's quadratic convergence at a nonsingular root does from this close (a singular root or
/// a point at infinity converges linearly, by a factor ½ or worse, and fails here), and the
/// last must be below `options.accept_tol` relative within 6 iterations: then the point,
/// rounded to double, is returned with κ and the residual evaluated in double-double.
pub fn polish_precisely(
    system: &PolySystem,
    p_target: &[C64],
    x: &[C64],
    options: &PreciseOptions,
) -> Result<PreciseEnd, PreciseFailure> {
    let mut tracker = PreciseTracker::new(PreciseHomotopy::new(system, p_target, p_target));
    assert_eq!(x.len(), tracker.h.n, "a point of the system");
    let mut xd: Vec<Cdd> = x.iter().map(|&v| Cdd::from_c64(v)).collect();
    tracker.refine_at_target(&mut xd, 6, Some(0.25), options.accept_tol)?;
    Ok(tracker.end(&xd, 0, 0))
}

impl PreciseTracker {
    /// Newton at t = 0 from `x`: at most `iters` updates, stopping at the double-double floor
    /// (1e-28 relative); with `contraction`, each update at most that fraction of the one
    /// before. Fails unless the last update is at most `accept_tol` relative.
    fn refine_at_target(
        &mut self,
        x: &mut [Cdd],
        iters: usize,
        contraction: Option<f64>,
        accept_tol: f64,
    ) -> Result<(), PreciseFailure> {
        let mut delta = vec![Cdd::ZERO; self.h.n];
        let mut update = f64::INFINITY;
        for _ in 0..iters {
            self.solve_at(x, Dd::ZERO, Rhs::Values, &mut delta)
                .ok_or(PreciseFailure::SingularJacobian { t: 0.0 })?;
            let size = norm_inf(&delta) / (1.0 + norm_inf(x));
            // Quadratic convergence is asked for on the way down, not at the floor u·κ,
            // where the updates stall (a point that has reached `accept_tol` is refined).
            if contraction.is_some_and(|c| update > accept_tol && size > c * update) {
                return Err(PreciseFailure::NotRefined { update: size });
            }
            for (xi, d) in x.iter_mut().zip(&delta) {
                *xi = *xi + *d;
            }
            update = size;
            if size <= 1e-28 || (contraction.is_some() && size <= accept_tol) {
                break;
            }
        }
        if update > accept_tol {
            return Err(PreciseFailure::NotRefined { update });
        }
        Ok(())
    }

    /// The end point `x` at t = 0: rounded to double, with its residual (double-double) and
    /// κ∞ (rows equilibrated, columns scaled by max(1, |x_j|)).
    fn end(&mut self, x: &[Cdd], steps: usize, rejected_steps: usize) -> PreciseEnd {
        let n = self.h.n;
        self.h.evaluate(x, Dd::ZERO, &mut self.eval);
        let residual = norm_inf(&self.eval.values);
        let x64: Vec<C64> = x.iter().map(|v| v.to_c64()).collect();
        let jac64: Vec<C64> = self.eval.jac.iter().map(|v| v.to_c64()).collect();
        let mut lu = Lu::new(n);
        let col_scale: Vec<f64> = x64.iter().map(|v| v.norm().max(1.0)).collect();
        let condition = if lu.factor(&jac64) {
            lu.scaled_condition_inf(&jac64, &col_scale)
        } else {
            f64::INFINITY
        };
        PreciseEnd {
            x: x64,
            condition,
            residual,
            steps,
            rejected_steps,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nag::{Coordinates, Parallelism, ParameterHomotopy, SolveOptions, track_paths};
    use crate::poly::Poly;

    /// x² − p = 0 from p = 4 (x = 2) to p = 2: x = √2 to double-double accuracy, and the
    /// Jacobian's condition number as the double-precision tracker reports it.
    #[test]
    fn tracks_a_square_root_to_the_double_double_floor() {
        let x = Poly::var(2, 0);
        let p = Poly::var(2, 1);
        let f = &(&x * &x) - &p;
        let system = PolySystem::from_polys(&[f], 1, 1);
        let end = track_precisely(
            &system,
            &[C64::new(4.0, 0.0)],
            &[C64::new(2.0, 0.0)],
            &[C64::new(2.0, 0.0)],
            &PreciseOptions::default(),
        )
        .expect("tracks");
        assert!((end.x[0] - C64::new(2f64.sqrt(), 0.0)).norm() <= 2.0 * f64::EPSILON);
        assert!(end.residual < 1e-30, "{end:?}");
        assert!(end.steps > 0);
    }

    /// The polish tells a nonsingular but ill-conditioned root from a double one. (x − 1)² = δ²
    /// with δ = 1e-6 has the simple root 1 + δ, 2δ from the other (in double its Newton
    /// update stalls near u/δ ≈ 1e-10 relative): from 1 + δ(1 + 1e-3) the double-double Newton
    /// reaches it quadratically, to the last bit of double. At δ = 0 the root 1 is double: Newton halves the error each step, and
    /// the polish refuses it.
    #[test]
    fn the_polish_refines_an_ill_conditioned_root_and_refuses_a_double_one() {
        let x = Poly::var(2, 0);
        let p = Poly::var(2, 1);
        let one = Poly::constant(2, 1.0);
        let xm1 = &x - &one;
        let f = &(&xm1 * &xm1) - &p;
        let system = PolySystem::from_polys(&[f], 1, 1);
        let delta = 1e-6;
        let end = polish_precisely(
            &system,
            &[C64::new(delta * delta, 0.0)],
            &[C64::new(1.0 + delta * (1.0 + 1e-3), 0.0)],
            &PreciseOptions::default(),
        )
        .expect("a simple root refines");
        assert!(
            (end.x[0].re - (1.0 + delta)).abs() <= 2.0 * f64::EPSILON,
            "{end:?}"
        );
        assert!(end.condition < PRECISE_SINGULAR_CONDITION, "{end:?}");
        let double = polish_precisely(
            &system,
            &[C64::new(0.0, 0.0)],
            &[C64::new(1.0 + 1e-7, 0.0)],
            &PreciseOptions::default(),
        );
        assert!(
            matches!(double, Err(PreciseFailure::NotRefined { .. })),
            "{double:?}"
        );
    }

    /// Two roots 2e-9 apart at the target, (x − 1)² = δ² with δ = 1e-9: in double precision
    /// a root of such a near-double pair is computed only to ~√u ≈ 1e-8, more than the
    /// separation; the precise track from each of the start's roots ends on its own, to the
    /// last bit of double precision.
    #[test]
    fn holds_apart_roots_that_double_precision_merges() {
        // (x − 1)² − p = 0, p from 1 (roots 0 and 2) to δ² = 1e-18 (roots 1 ± 1e-9).
        let x = Poly::var(2, 0);
        let p = Poly::var(2, 1);
        let one = Poly::constant(2, 1.0);
        let xm1 = &x - &one;
        let f = &(&xm1 * &xm1) - &p;
        let system = PolySystem::from_polys(&[f], 1, 1);
        let target = [C64::new(1e-18, 0.0)];
        let ends: Vec<f64> = [0.0, 2.0]
            .iter()
            .map(|&x0| {
                track_precisely(
                    &system,
                    &[C64::new(1.0, 0.0)],
                    &target,
                    &[C64::new(x0, 0.0)],
                    &PreciseOptions::default(),
                )
                .expect("tracks")
                .x[0]
                    .re
            })
            .collect();
        assert!((ends[0] - (1.0 - 1e-9)).abs() <= f64::EPSILON, "{ends:?}");
        assert!((ends[1] - (1.0 + 1e-9)).abs() <= f64::EPSILON, "{ends:?}");
        // The premise: the double-precision tracker does not hold them apart (measured: one
        // path ends singular at 1 + 2e-16, the other at 1 + 7.4e-9).
        let homotopy = ParameterHomotopy {
            system: &system,
            p_start: vec![C64::new(1.0, 0.0)],
            p_target: target.to_vec(),
        };
        let starts = [vec![C64::new(0.0, 0.0)], vec![C64::new(2.0, 0.0)]];
        let double = track_paths(
            &homotopy,
            &starts,
            &Coordinates::Affine,
            &SolveOptions::default(),
            Parallelism::Sequential,
        );
        let both_right = double
            .paths
            .iter()
            .zip([1.0 - 1e-9, 1.0 + 1e-9])
            .all(|(p, want)| {
                p.finite_solution()
                    .is_some_and(|x| (x[0].re - want).abs() < 1e-12)
            });
        assert!(!both_right, "{:?}", double.paths);
    }
}
