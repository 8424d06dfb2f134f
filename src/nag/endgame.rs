//! The Cauchy endgame for end points where the path meets a singular solution (or infinity in
//! a projective chart).
//!
//! Near t = 0 a path is x(t) = Σ a_k t^{k/c} with c the winding (cycle) number. Tracking it
//! once around the circle |t| = r comes back to the start after exactly c loops, and by
//! Cauchy's integral formula x(0) = (1/2πi)∮ x(t)/t dt is the mean of x over equally spaced
//! samples of the c loops (the trapezoidal rule, which converges geometrically in the number of
//! samples for this periodic analytic integrand). The radius then shrinks by `radius_ratio`
//! and the estimate is recomputed; two successive estimates that agree to `agreement_tol`
//! end the endgame (Bertini's and HomotopyContinuation.jl's Cauchy endgames work alike).
//! A radius at which no loop closes within `max_winding` turns (another path's branch point
//! inside the circle) may be given up for the next smaller one, `open_loop_retries` times
//! (0 by default; the bottleneck search's target paths use 1).

use super::C64;
use super::homotopy::Homotopy;
use super::linalg::{dist_inf, norm_inf};
use super::tracker::{TrackFailure, Tracker};

/// Cauchy endgame settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CauchyOptions {
    /// Samples (chords) per loop around the circle.
    pub samples_per_loop: usize,
    /// Largest winding number tried before giving up.
    pub max_winding: usize,
    /// Factor by which the radius shrinks between estimates.
    pub radius_ratio: f64,
    /// Most estimates (radii).
    pub max_rounds: usize,
    /// Relative agreement of two successive estimates that ends the endgame.
    pub agreement_tol: f64,
    /// Relative distance under which a loop is considered closed.
    pub loop_closed_tol: f64,
    /// Times a radius whose loops did not close within `max_winding` turns is given up for
    /// the next smaller one (from the same start point, tracked inwards) before the endgame
    /// fails: a branch point of another path inside the circle keeps the loop open at that
    /// radius only.
    pub open_loop_retries: usize,
}

impl Default for CauchyOptions {
    fn default() -> Self {
        Self {
            samples_per_loop: 8,
            max_winding: 16,
            radius_ratio: 0.25,
            max_rounds: 10,
            agreement_tol: 1e-9,
            loop_closed_tol: 1e-7,
            open_loop_retries: 0,
        }
    }
}

/// Why the endgame did not produce an estimate.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum EndgameFailure {
    /// Tracking around or towards the origin failed.
    #[error("endgame tracking failed: {0}")]
    Track(TrackFailure),
    /// No loop closed within `max_winding` turns.
    #[error("no loop closed within the maximum winding number")]
    LoopNotClosed,
    /// Successive estimates never agreed.
    #[error("Cauchy estimates did not converge (last change {last_change:e})")]
    NotConverged {
        /// Relative change between the last two estimates.
        last_change: f64,
    },
}

/// The endgame's result.
#[derive(Clone, Debug, PartialEq)]
pub struct EndgameEstimate {
    /// Estimate of x(0).
    pub x: Vec<C64>,
    /// The winding number c.
    pub winding: usize,
    /// Smallest radius used.
    pub radius: f64,
}

/// Runs the Cauchy endgame from `x` on the path at real t = `r0` > 0.
pub fn cauchy_endgame<H: Homotopy>(
    tracker: &mut Tracker<'_, H>,
    x: &mut [C64],
    r0: f64,
    options: &CauchyOptions,
) -> Result<EndgameEstimate, EndgameFailure> {
    let n = x.len();
    let m = options.samples_per_loop.max(3);
    let mut r = r0;
    let mut previous: Option<Vec<C64>> = None;
    let mut last_change = f64::INFINITY;
    let mut retries = 0;
    'rounds: for _round in 0..options.max_rounds {
        let start = x.to_vec();
        let mut sum = vec![C64::default(); n];
        let mut count = 0usize;
        let mut winding = 0;
        loop {
            for k in 0..m {
                let a = C64::from_polar(r, std::f64::consts::TAU * k as f64 / m as f64);
                let b = C64::from_polar(r, std::f64::consts::TAU * (k + 1) as f64 / m as f64);
                tracker.track(x, a, b).map_err(EndgameFailure::Track)?;
                for (s, v) in sum.iter_mut().zip(x.iter()) {
                    *s += v;
                }
                count += 1;
            }
            winding += 1;
            let scale = 1.0 + norm_inf(x);
            if dist_inf(x, &start) <= options.loop_closed_tol * scale {
                break;
            }
            if winding >= options.max_winding {
                if retries >= options.open_loop_retries {
                    return Err(EndgameFailure::LoopNotClosed);
                }
                retries += 1;
                // Back to the start of this radius, then inwards to the next one.
                x.copy_from_slice(&start);
                previous = None;
                let r_next = r * options.radius_ratio;
                tracker
                    .track(x, C64::new(r, 0.0), C64::new(r_next, 0.0))
                    .map_err(EndgameFailure::Track)?;
                r = r_next;
                continue 'rounds;
            }
        }
        let estimate: Vec<C64> = sum.iter().map(|s| s / count as f64).collect();
        if let Some(prev) = &previous {
            last_change = dist_inf(prev, &estimate) / (1.0 + norm_inf(&estimate));
            if last_change <= options.agreement_tol {
                return Ok(EndgameEstimate {
                    x: estimate,
                    winding,
                    radius: r,
                });
            }
        }
        previous = Some(estimate);
        let r_next = r * options.radius_ratio;
        tracker
            .track(x, C64::new(r, 0.0), C64::new(r_next, 0.0))
            .map_err(EndgameFailure::Track)?;
        r = r_next;
    }
    Err(EndgameFailure::NotConverged { last_change })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nag::{ParameterHomotopy, PolySystem, TrackerOptions};
    use crate::poly::Poly;

    /// x³ = p with p(t) = t − b, b = 0.05·e^{0.7i}: three nonsingular roots at t = 0, and a
    /// branch point at t = b (off the real axis the endgame walks in on) where all three meet.
    /// A loop around |t| = 0.1 permutes them cyclically, so with at most two turns it never
    /// closes there; one radius further in (0.025) it closes after one turn and the endgame
    /// finds the nonsingular root.
    #[test]
    fn an_open_loop_is_retried_at_the_next_radius() {
        let b = C64::from_polar(0.05, 0.7);
        let x = Poly::var(2, 0);
        let p = Poly::var(2, 1);
        let system = PolySystem::from_polys(&[&(&(&x * &x) * &x) - &p], 1, 1);
        let h = ParameterHomotopy {
            system: &system,
            p_start: vec![C64::new(1.0, 0.0) - b],
            p_target: vec![-b],
        };
        let mut tracker = Tracker::new(&h, TrackerOptions::default());
        let mut x0 = vec![(C64::new(1.0, 0.0) - b).powf(1.0 / 3.0)];
        tracker
            .track(&mut x0, C64::new(1.0, 0.0), C64::new(0.1, 0.0))
            .expect("tracked to the endgame zone");
        let strict = CauchyOptions {
            max_winding: 2,
            ..CauchyOptions::default()
        };
        let mut x = x0.clone();
        assert_eq!(
            cauchy_endgame(&mut tracker, &mut x, 0.1, &strict),
            Err(EndgameFailure::LoopNotClosed)
        );
        let retrying = CauchyOptions {
            open_loop_retries: 1,
            ..strict
        };
        let mut x = x0.clone();
        let est = cauchy_endgame(&mut tracker, &mut x, 0.1, &retrying).expect("closes inside");
        assert_eq!(est.winding, 1);
        assert!(est.radius < 0.05, "radius {}", est.radius);
        let cube = est.x[0] * est.x[0] * est.x[0];
        assert!((cube + b).norm() < 1e-9, "x = {}, x³ = {cube}", est.x[0]);
    }
}
