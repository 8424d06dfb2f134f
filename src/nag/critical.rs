//! Critical points of the Euclidean distance from a point, or from a line, to a real variety
//! V = {f_1 = … = f_k = 0} ⊂ ℝⁿ, by parameter homotopy from a generic solve.
//!
//! Systems (Lagrange form of the Fritz John conditions with λ_0 = 1, i.e. at smooth points of
//! V; the paper's slack multipliers λ_{d+2}, λ_{d+3} split the segment problem into its two end
//! points and its interior, which are solved separately here):
//! - **end point**: unknowns (w, λ) ∈ ℂⁿ × ℂᵏ, parameters c ∈ ℂⁿ:
//!   f(w) = 0, c − w − Σ_j λ_j ∇f_j(w) = 0. Square: n + k equations.
//! - **line**: unknowns (w, λ, s), parameters (c0, u) ∈ ℂⁿ × ℂⁿ, the line c(s) = c0 + s·u
//!   with |u| = 1 for real targets: f(w) = 0, c(s) − w − Σ_j λ_j ∇f_j(w) = 0,
//!   (c(s) − w)·u = 0. A segment c0 → c1 has u = (c1 − c0)/|c1 − c0| and its interior is
//!   0 < s < |c1 − c0| (arc-length s keeps the system well scaled for short edges).
//!
//! The generic solve is by monodromy from constructed solutions: each point w of a witness set
//! of V (so every component of V is represented), random λ (and s, u), and the parameters that
//! make it a solution, carried to common generic parameters. Every later target is one parameter homotopy with as many paths as
//! generic solutions, from the start parameters: the generic ones, or a hub nearer the
//! targets ([`DistanceSolver::with_hub`]); paths that end on the same solution (a jump) are
//! then re-tracked, or the missing solutions completed (conjugates of the solutions found,
//! a second solve, monodromy at the target, a double-double track), or reported missing —
//! never counted twice.
//!
//! Files: the equations (`equations`: systems, charts, the paper's Fritz John system), the
//! hub (`hub`), the separation of duplicated end points (`duplicates`), the completion by
//! complex conjugation (`conjugates`), the double-double refinement that classifies the
//! end points double precision left singular (`polish`); the solver here.

use crate::poly::Poly;

use super::C64;
use super::homotopy::ParameterHomotopy;
use super::monodromy::{MonodromyOptions, MonodromyResult, monodromy_solve};
use super::rng::Rng;
use super::solve::{
    Coordinates, Parallelism, PathCounts, PathFailure, PathStatus, SolveOptions, SolveResult,
    refine_end_point, solve_total_degree, track_parameter_paths, track_paths,
};
use super::system::PolySystem;

mod conjugates;
mod duplicates;
mod equations;
mod hub;
mod polish;
pub use duplicates::COMPLETION_LOOPS;
pub use equations::{distance_polys, paper_fritz_john_system, segment_params, variable_groups};
use equations::{distance_polys_with_params, projective_system, to_chart};
pub use hub::{HUB_DRAWS, TargetSpread};

/// Which distance problem.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum DistanceKind {
    /// From a point.
    Endpoint,
    /// From a line (the interior of a segment).
    Line,
}

/// The coordinates a distance system is tracked in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum DistanceChart {
    /// The affine unknowns (w, λ[, s]) as they are: fewer unknowns and no chart equations.
    Affine,
    /// A random 2-homogeneous projective chart (see [`DistanceSolver::with_chart`]).
    Projective,
}

/// Why a distance solver could not be set up.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CriticalError {
    /// The witness-set solve found no point of V (V is empty or of the wrong dimension).
    #[error("no point of the variety found on a random slice")]
    NoPointOnVariety,
    /// Moving the start of the target homotopies lost solutions on the way.
    #[error("moving the start parameters kept {kept} of {of} solutions")]
    StartLost {
        /// Solutions that arrived nonsingular and distinct.
        kept: usize,
        /// Solutions there were.
        of: usize,
    },
    /// The variety is not of positive dimension.
    #[error("need fewer equations ({k}) than variables ({n})")]
    NotUnderdetermined {
        /// Equations.
        k: usize,
        /// Variables.
        n: usize,
    },
}

/// Further generic solves [`DistanceSolver::new`] runs, from other seeds, when one saturates
/// below the count expected.
pub const GENERIC_RETRIES: usize = 3;

/// The chart [`DistanceSolver::new`] tracks targets in (end points and lines alike).
pub const DEFAULT_CHART: DistanceChart = DistanceChart::Affine;

/// A distance problem with its generic solutions, ready for parameter homotopies.
#[derive(Clone, Debug)]
pub struct DistanceSolver {
    kind: DistanceKind,
    n: usize,
    k: usize,
    system: PolySystem,
    coords: Coordinates,
    /// The chart equations' coefficients, per variable group ([`projective_system`]).
    charts: Vec<Vec<C64>>,
    generic: MonodromyResult,
    /// The parameters every target homotopy starts from, and their solutions (in the
    /// system's coordinates): the generic solve's, or a hub nearer the targets
    /// ([`DistanceSolver::with_hub`]).
    start_params: Vec<C64>,
    start_solutions: Vec<Vec<C64>>,
    /// The affine system and the start solutions dehomogenised, where targets are tracked in
    /// affine coordinates.
    affine: Option<AffineTracking>,
    options: SolveOptions,
}

/// The distance system in affine coordinates with the start solutions dehomogenised.
#[derive(Clone, Debug)]
struct AffineTracking {
    system: PolySystem,
    starts: Vec<Vec<C64>>,
}

impl AffineTracking {
    /// `system` with `solutions` (projective) dehomogenised; `None` if one is at infinity.
    fn new(
        system: PolySystem,
        solutions: &[Vec<C64>],
        coords: &Coordinates,
        options: &SolveOptions,
    ) -> Option<Self> {
        let starts: Option<Vec<Vec<C64>>> = solutions
            .iter()
            .map(|x| coords.dehomogenize(x, options.at_infinity_tol))
            .collect();
        starts.map(|starts| Self { system, starts })
    }
}

/// One real critical point.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct RealCritical {
    /// The point w of V.
    pub w: Vec<f64>,
    /// Arc-length parameter along the line (0 for end points).
    pub s: f64,
    /// Distance ‖c(s) − w‖.
    pub distance: f64,
}

/// The critical points for one real target.
#[derive(Clone, Debug)]
pub struct CriticalPoints {
    /// Path counts by class.
    pub counts: PathCounts,
    /// Real critical points (finite end points, nonsingular or singular).
    pub real: Vec<RealCritical>,
    /// How many of `real` are singular (ill-conditioned) end points: used, and counted.
    pub singular_real: usize,
    /// The full tracking result.
    pub result: SolveResult,
}

impl CriticalPoints {
    /// The real critical point closest to the target (for lines: with s in [s_lo, s_hi]).
    pub fn min_distance(&self, s_range: Option<(f64, f64)>) -> Option<&RealCritical> {
        self.real
            .iter()
            .filter(|r| s_range.is_none_or(|(a, b)| r.s > a && r.s < b))
            .min_by(|a, b| a.distance.total_cmp(&b.distance))
    }
}

/// A witness point set of V = {f = 0} ⊂ ℂⁿ: its intersection with n − k random real affine
/// hyperplanes, by the total-degree homotopy. It meets every component of V of dimension
/// n − k (deg V points in all), so seeds taken from it reach every component.
pub fn witness_points(eqs: &[Poly], rng: &mut Rng, options: &SolveOptions) -> Vec<Vec<C64>> {
    let n = eqs[0].n_vars();
    let mut polys = eqs.to_vec();
    for _ in eqs.len()..n {
        let mut slice = Poly::constant(n, rng.normal());
        for i in 0..n {
            slice = &slice + &Poly::var(n, i).scale(rng.normal());
        }
        polys.push(slice);
    }
    let seed = rng.next_u64();
    solve_total_degree(&polys, seed, options, Parallelism::Sequential).nonsingular_solutions()
}

/// One solution of the distance system with the parameters that make it one: a point w of V,
/// random multipliers λ (and s, u), then c (or c0 and u) from the equations.
fn seed_pair(eqs: &[Poly], kind: DistanceKind, w: Vec<C64>, rng: &mut Rng) -> (Vec<C64>, Vec<C64>) {
    let n = eqs[0].n_vars();
    let k = eqs.len();
    let lambda: Vec<C64> = (0..k).map(|_| rng.complex_normal()).collect();
    // r = Σ λ_j ∇f_j(w)
    let sys_f = PolySystem::from_polys(eqs, n, 0);
    let mut ws = sys_f.workspace();
    let mut fv = vec![C64::default(); k];
    let mut jac = vec![C64::default(); k * n];
    let mut dummy = vec![C64::default(); k];
    sys_f.evaluate(&w, &[], None, &mut ws, &mut fv, &mut jac, &mut dummy);
    let r: Vec<C64> = (0..n)
        .map(|i| (0..k).map(|j| lambda[j] * jac[j * n + i]).sum())
        .collect();
    match kind {
        DistanceKind::Endpoint => {
            let mut x = w.clone();
            x.extend(&lambda);
            let c: Vec<C64> = w.iter().zip(&r).map(|(a, b)| a + b).collect();
            (x, c)
        }
        DistanceKind::Line => {
            // u ⊥ r in the bilinear sense, c0 = w + r − s u.
            let u0: Vec<C64> = (0..n).map(|_| rng.complex_normal()).collect();
            let rr: C64 = r.iter().map(|v| v * v).sum();
            let ur: C64 = u0.iter().zip(&r).map(|(a, b)| a * b).sum();
            let u: Vec<C64> = u0.iter().zip(&r).map(|(a, b)| a - ur / rr * b).collect();
            let s = rng.complex_normal();
            let c0: Vec<C64> = (0..n).map(|i| w[i] + r[i] - s * u[i]).collect();
            let mut x = w.clone();
            x.extend(&lambda);
            x.push(s);
            let mut p = c0;
            p.extend(&u);
            (x, p)
        }
    }
}

impl DistanceSolver {
    /// Sets up the problem for V = {eqs = 0} ⊂ ℝⁿ and solves it at generic parameters by
    /// monodromy (stopping at `expected_count` if given, else at saturation; a solve that
    /// saturates below `expected_count` is repeated from up to [`GENERIC_RETRIES`] other
    /// seeds, the one with the most solutions kept), tracking targets in [`DEFAULT_CHART`].
    pub fn new(
        eqs: &[Poly],
        kind: DistanceKind,
        expected_count: Option<usize>,
        seed: u64,
        options: &SolveOptions,
        par: Parallelism,
    ) -> Result<Self, CriticalError> {
        let mut best =
            Self::with_chart(eqs, kind, DEFAULT_CHART, expected_count, seed, options, par)?;
        // A generic solve that saturates below the count expected is repeated from other
        // seeds (other generic parameters and witness slices), the largest kept: over 16
        // random five-bar designs two saturated short with one seed (23 of 24, 34 of 36) and
        // reached the count with the next (`docs/nag.md`).
        let Some(want) = expected_count else {
            return Ok(best);
        };
        for retry in 1..=GENERIC_RETRIES as u64 {
            if best.n_paths() >= want {
                break;
            }
            let seed = seed.wrapping_add(retry.wrapping_mul(0x9e37_79b9_7f4a_7c15));
            let again =
                Self::with_chart(eqs, kind, DEFAULT_CHART, expected_count, seed, options, par)?;
            if again.n_paths() > best.n_paths() {
                best = again;
            }
        }
        Ok(best)
    }

    /// [`Self::new`] in the given chart. The projective chart keeps paths bounded when
    /// multipliers (or s) grow large on the way to a target; the affine one saves the two
    /// homogenising unknowns and chart equations (13 → 11 unknowns for the five-bar's end
    /// points, 14 → 12 for lines), and is the default because the paths stay bounded there
    /// (measured: `fivebar bench nag` tracks 10 000 random configurations of both built-in
    /// designs, and `tests/nag_fivebar.rs` 40 of each of three random designs, with 24 finite
    /// solutions every time and no failure); a path that does not end nonsingular is
    /// finished in the projective chart (refined there, else re-tracked; marked
    /// `retracked`), and where the chart finds no finite end point, by the affine endgame
    /// (large finite solutions, |x| ~ 10³–10⁴, that the chart can call infinite; see
    /// `solve_affine`). For lines the affine chart
    /// was measured against the projective one on 2000 random Case 1 segments: the same
    /// interior minimum distance to 4e-15 on every segment, fewer segments short of 36 finite
    /// critical points (7 against 19: the projective chart's valuation test calls some very
    /// large finite solutions infinite), 1.6× the paths per second (`docs/nag.md`).
    #[allow(clippy::too_many_arguments)]
    pub fn with_chart(
        eqs: &[Poly],
        kind: DistanceKind,
        chart: DistanceChart,
        expected_count: Option<usize>,
        seed: u64,
        options: &SolveOptions,
        par: Parallelism,
    ) -> Result<Self, CriticalError> {
        let n = eqs[0].n_vars();
        let k = eqs.len();
        if k >= n {
            return Err(CriticalError::NotUnderdetermined { k, n });
        }
        // Scale each equation to unit largest coefficient: V is unchanged, the multipliers λ_j
        // rescale, and the Lagrange system is far better conditioned (the five-bar's g has
        // coefficients ~1e-2 next to F3's 1).
        let scaled: Vec<Poly> = eqs.iter().map(Poly::normalized).collect();
        let eqs = &scaled[..];
        let mut rng = Rng::new(seed);
        let (system, coords, charts) = projective_system(eqs, kind, &mut rng);
        // V may be reducible (the five-bar's I is two curves), and monodromy never leaves the
        // component it starts on: seed from several random points of V, each a solution at
        // its own parameters, carried to common parameters p0 by a parameter homotopy.
        let witness = witness_points(eqs, &mut rng, options);
        let mut points = witness.into_iter();
        let first = points.next().ok_or(CriticalError::NoPointOnVariety)?;
        let (x0, p0) = seed_pair(eqs, kind, first, &mut rng);
        let mut seeds = vec![to_chart(&x0, &coords, &charts)];
        for w in points {
            let (x, p) = seed_pair(eqs, kind, w, &mut rng);
            let h = ParameterHomotopy {
                system: &system,
                p_start: p,
                p_target: p0.clone(),
            };
            let start = to_chart(&x, &coords, &charts);
            let r = track_paths(&h, &[start], &coords, options, Parallelism::Sequential);
            seeds.extend(r.nonsingular_endpoints());
        }
        let mono = MonodromyOptions {
            target_count: expected_count,
            solve: *options,
            ..MonodromyOptions::default()
        };
        let generic = monodromy_solve(&system, &coords, p0, seeds, &mut rng, &mono, par);
        // The generic solve always runs in the projective chart (monodromy loops pass near
        // parameters where solutions go to infinity: in affine coordinates 1 of 24 was lost on
        // a random design); targets are then tracked in the chart asked for.
        let affine = match chart {
            DistanceChart::Projective => None,
            DistanceChart::Affine => {
                let (polys, n_vars, n_params) = distance_polys_with_params(eqs, kind);
                AffineTracking::new(
                    PolySystem::from_polys(&polys, n_vars, n_params),
                    &generic.solutions,
                    &coords,
                    options,
                )
            }
        };
        Ok(Self {
            kind,
            n,
            k,
            system,
            coords,
            charts,
            start_params: generic.params.clone(),
            start_solutions: generic.solutions.clone(),
            generic,
            affine,
            options: *options,
        })
    }

    /// The parameters the target homotopies start from (see [`Self::with_hub`]).
    pub fn start_params(&self) -> &[C64] {
        &self.start_params
    }

    /// Whether the target homotopies start from a hub rather than the generic parameters.
    pub fn starts_at_hub(&self) -> bool {
        self.start_params != self.generic.params
    }

    /// The problem kind.
    pub fn kind(&self) -> DistanceKind {
        self.kind
    }

    /// Number of paths of each parameter homotopy (the generic count found).
    pub fn n_paths(&self) -> usize {
        self.start_solutions.len()
    }

    /// The monodromy bookkeeping of the generic solve.
    pub fn generic(&self) -> &MonodromyResult {
        &self.generic
    }

    /// The compiled system.
    pub fn system(&self) -> &PolySystem {
        &self.system
    }

    /// The target homotopy in the projective chart from `starts` (start solutions, chart
    /// coordinates).
    fn track_in_chart(&self, target: &[C64], starts: &[Vec<C64>], par: Parallelism) -> SolveResult {
        track_parameter_paths(
            &self.system,
            &self.coords,
            &self.start_params,
            target,
            starts,
            &self.options,
            par,
        )
    }

    /// The target homotopy in affine coordinates, every path that does not end finite there
    /// finished in the projective chart (all marked `retracked`, so the fallbacks are
    /// counted). The affine paths run without the endgame ([`SolveOptions::endgame`] off): a
    /// path that reaches t = 0 but does not refine there — typically a large finite solution,
    /// |x| ~ 10³–10⁴ with κ ~ 10⁷–10⁹, whose Newton update stalls above `accept_tol` relative
    /// in affine coordinates — is refined in the chart from where it ended
    /// ([`refine_end_point`]: nonsingular, or ill-conditioned `Singular { winding: 1 }` when
    /// the update reaches only the tracking tolerance), which settles most; the rest are
    /// re-tracked in the chart, and where the chart finds no finite end point, tracked once
    /// more in affine coordinates with the endgame, whose finite end point is kept if it has
    /// one (the chart's valuation test can take a very large finite solution for one at
    /// infinity; docs/nag.md). Measured on the 2000 segments of `fivebar bench nag`: the same
    /// finite counts and interior minimum distances as the affine endgame first, with 13 %
    /// fewer factorisations per path (docs/benchmarks.md). A fallback path can land on another
    /// path's solution (84 of those 2000 segments): [`Self::solve`] separates such paths
    /// afterwards (`separate_duplicates`).
    fn solve_affine(
        &self,
        affine: &AffineTracking,
        target: &[C64],
        par: Parallelism,
    ) -> SolveResult {
        let without_endgame = SolveOptions {
            endgame: false,
            ..self.options
        };
        let mut result = track_parameter_paths(
            &affine.system,
            &Coordinates::Affine,
            &self.start_params,
            target,
            &affine.starts,
            &without_endgame,
            par,
        );
        // Every path is finished below under the caller's settings.
        result.options = self.options;
        let chart = ParameterHomotopy {
            system: &self.system,
            p_start: self.start_params.clone(),
            p_target: target.to_vec(),
        };
        for p in result.paths.iter_mut() {
            let PathStatus::Failed(PathFailure::EndgameSkipped { t }) = p.status else {
                continue;
            };
            if t != C64::new(0.0, 0.0) {
                continue;
            }
            let x = to_chart(&p.endpoint, &self.coords, &self.charts);
            if let Some(mut refined) =
                refine_end_point(&chart, x, &self.coords, &self.options, p.index)
            {
                refined.steps = p.steps;
                refined.rejected_steps = p.rejected_steps;
                refined.retracked = true;
                *p = refined;
            }
        }
        let redo: Vec<usize> = (0..result.paths.len())
            .filter(|&i| !result.paths[i].status.is_finite())
            .collect();
        if redo.is_empty() {
            return result;
        }
        let starts = |idx: &[usize], from: &[Vec<C64>]| -> Vec<Vec<C64>> {
            idx.iter().map(|&i| from[i].clone()).collect()
        };
        let in_chart = self.track_in_chart(target, &starts(&redo, &self.start_solutions), par);
        let mut not_finite = Vec::new();
        for (&i, mut p) in redo.iter().zip(in_chart.paths) {
            if !p.status.is_finite() {
                not_finite.push(i);
            }
            p.index = i;
            p.retracked = true;
            result.paths[i] = p;
        }
        if not_finite.is_empty() {
            return result;
        }
        // The chart found no finite end point: the affine track with the endgame (a converged
        // winding-1 estimate at |x| ~ 10³–10⁴ is kept over the chart's "at infinity" or
        // failure; docs/nag.md).
        let with_endgame = track_parameter_paths(
            &affine.system,
            &Coordinates::Affine,
            &self.start_params,
            target,
            &starts(&not_finite, &affine.starts),
            &self.options,
            par,
        );
        for (&i, mut p) in not_finite.iter().zip(with_endgame.paths) {
            if p.status.is_finite() {
                p.index = i;
                p.retracked = true;
                result.paths[i] = p;
            }
        }
        result
    }

    /// Critical points for real parameters: `c` (end point) or `c0 ++ u` (line). Paths that
    /// ended on the same solution are separated, or the missing solutions completed, or
    /// reported as [`PathFailure::Duplicate`] (`separate_duplicates`): every finite end point
    /// of the result is a distinct solution, singular multiple roots aside. Paths that still
    /// did not end finite take the conjugates the solutions lack (`complete_conjugates`: the
    /// system and the target are real).
    pub fn solve(&self, params: &[f64], par: Parallelism) -> CriticalPoints {
        let target: Vec<C64> = params.iter().map(|&v| C64::new(v, 0.0)).collect();
        let mut result = match &self.affine {
            None => self.track_in_chart(&target, &self.start_solutions, par),
            Some(affine) => self.solve_affine(affine, &target, par),
        };
        self.separate_duplicates(&mut result, &target, par);
        self.complete_conjugates(&mut result, &target);
        self.polish_singular(&mut result, &target);
        let n = self.n;
        let mut real = Vec::new();
        let mut singular_real = 0;
        for p in &result.paths {
            // Finite end points, singular (ill-conditioned) ones included: a real one is still
            // a point of V, so its distance bounds the minimum from above and may be it.
            if !p.status.is_finite() || !p.is_real(self.options.real_tol) {
                continue;
            }
            let Some(x) = p.solution.as_ref() else {
                continue;
            };
            singular_real += usize::from(!p.is_nonsingular());
            let w: Vec<f64> = x[..n].iter().map(|v| v.re).collect();
            let s = match self.kind {
                DistanceKind::Endpoint => 0.0,
                DistanceKind::Line => x[n + self.k].re,
            };
            let distance = (0..n)
                .map(|i| {
                    let ci = match self.kind {
                        DistanceKind::Endpoint => params[i],
                        DistanceKind::Line => params[i] + s * params[n + i],
                    };
                    (ci - w[i]).powi(2)
                })
                .sum::<f64>()
                .sqrt();
            real.push(RealCritical { w, s, distance });
        }
        CriticalPoints {
            counts: result.counts(),
            real,
            singular_real,
            result,
        }
    }

    /// Critical points of the distance from the segment c0 → c1: the line solve with
    /// u = (c1 − c0)/|c1 − c0|; interior critical points have 0 < s < |c1 − c0|.
    pub fn solve_segment(&self, c0: &[f64], c1: &[f64], par: Parallelism) -> (CriticalPoints, f64) {
        assert_eq!(
            self.kind,
            DistanceKind::Line,
            "segment solve needs the line system"
        );
        let (params, len) = segment_params(c0, c1);
        (self.solve(&params, par), len)
    }
}
