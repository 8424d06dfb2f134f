//! The weak-feature-size estimate of C from its geometric 2-bottlenecks.
//!
//! A **2-bottleneck** of C ⊂ ℝⁿ is a pair z1 ≠ z2 on C with z1 − z2 normal to C at both ends:
//! F(z1) = F(z2) = 0, z1 − z2 = J_F(z1)ᵀλ = J_F(z2)ᵀμ (for the five-bar a square system of 20
//! equations in z1, z2 ∈ ℝ⁶, λ, μ ∈ ℝ⁴). It is **geometric** when no point of C is closer to
//! the midpoint m than half the length, i.e. z1 and z2 are nearest points of C to m. Then m is a
//! critical point of the distance function to C with critical value |z1 − z2|/2, so
//! wfs(C) ≤ |z1 − z2|/2 for every geometric bottleneck: **W = half the length of the shortest
//! geometric 2-bottleneck** is an upper estimate of wfs(C), exact when the smallest critical
//! value of the distance function is attained at a 2-bottleneck (not at a k-bottleneck with
//! k ≥ 3, whose midpoint is a centre of k nearest points; those are not computed, as in the
//! paper). The paper then takes an ε-sample with 2ε = W, i.e. ε = W/2; a safety factor below 1
//! shrinks ε further.
//!
//! Computation: the system is given generic complex parameters (F(z1) = a, F(z2) = b, and
//! the two normal conditions shifted by c and e; generic among the symmetric ones a = b,
//! c = −e, see the swap σ below), so that the diagonal z1 = z2 (a surface of
//! singular solutions at a = b = c = e = 0) disappears; its generic solutions are populated by
//! monodromy from one random solution, round by round, and after every round the new ones are
//! tracked by parameter homotopy to the real target (all shifts zero). That tracking runs in a
//! random projective chart of the system homogenised in its variables: at the target many
//! generic solutions go to infinity, and in affine coordinates those paths failed the endgame
//! (loop not closed) and were each tracked again through detours; in the chart they end with
//! the homogenising coordinate → 0 and are classified at infinity (Case 1: 335 failed target
//! paths → 15, target stage 140 s → 71 s on a slow day, the same W; docs/benchmarks.md). Real end points with
//! z1 ≠ z2 are bottlenecks; each is tested for being geometric by the exact distance from its
//! midpoint to C (the end-point distance solver of [`crate::nag::critical`], applied to C).
//! **Stop** ([`WfsStop`]): for five-bar designs ([`WfsStop::FIVEBAR`], the builds' default)
//! as soon as monodromy has found [`FIVEBAR_BOTTLENECK_FIBRE`] generic solutions, the size of
//! the generic fibre counted independently by a complete multihomogeneous homotopy
//! ([`crate::manifold::bottleneck_count`]): no fibre of the family has more, so the fibre is
//! then complete — a certificate, where waiting is only evidence. Without it (other
//! systems, [`WfsOptions::default`], or a special design whose fibre is smaller), when
//! monodromy saturates (eight rounds in a row whose loop over every known generic solution
//! found no new one), or after `max_rounds`; the shortest geometric bottleneck so far is the
//! estimate. Saturation is not completeness: on the two-ellipse test curve monodromy can
//! saturate with 70 of the 140 generic solutions (yet every real bottleneck;
//! docs/manifold.md). The paper's early stop (rounds without a shorter bottleneck) is
//! [`WfsStop::PAPER`], for comparison: it once stopped Case 2 after 776 of 3694 generic
//! solutions with W = 0.41956 instead of 0.23840.
//!
//! **The swap σ(z1, z2, λ, μ) = (z2, z1, −μ, −λ)** maps solutions at shifts (a, b, c, e) to
//! solutions at (b, a, −e, −c). The search starts from a σ-fixed point (z1 = z2, μ = −λ), so
//! its base parameters are symmetric and the fibre there is closed under σ: every solution
//! monodromy finds brings its swap for free, and only one of each pair is tracked to the
//! (symmetric) real target, since σ maps the straight segment between two symmetric
//! parameter points to itself and so one path to the other (same bottleneck, ends swapped).
//!
//! The equations live in [`super::bottleneck_equations`]; this file is the search. Why one
//! file, past the ~600 lines a file may have (a third of it tests): the rounds (monodromy,
//! tracking the new solutions to the target, the geometric test, the stop rule) update one
//! estimate and one set of known solutions, and the stop rule reads all of it.
//! Case 1 and Case 2: 3694 generic solutions = 1823 pairs + 48 fixed points, 1871 target paths
//! instead of 3694, 12–13 rounds instead of 18 (both with two stale rounds; 18–19 with the
//! default eight).

use serde::{Deserialize, Serialize};

use crate::model::Design;
use crate::nag::critical::{DistanceKind, DistanceSolver};
use crate::nag::monodromy::{MonodromyOptions, monodromy_solve};
use crate::nag::point_set::PointSet;
use crate::nag::solve::track_paths;

/// Detours tried per failed path to the real target (one finds fewer bottlenecks on Case 2:
/// 41 real instead of 48, same W).
pub const TARGET_DETOURS: usize = crate::nag::solve::MAX_DETOURS;

/// Largest winding number the Cauchy endgame tries on the paths to the real target.
pub const TARGET_MAX_WINDING: usize = 4;
/// Most endgame radii on the paths to the real target.
pub const TARGET_ENDGAME_ROUNDS: usize = 6;
/// Radii given up when no loop closes, on the paths to the real target: one, since a path to
/// an isolated bottleneck can pass a branch point of other paths inside |t| = 0.1 (Case 2,
/// 2026-12-18: 17 failed target paths after detours → 0, the target stage 3.9 s → 2.8 s
/// because fewer paths need detours, the same 84 / 16 bottlenecks and W; Case 1 16 → 4).
pub const TARGET_OPEN_LOOP_RETRIES: usize = 1;
use super::bottleneck_equations::{
    bottleneck_system, projective_bottleneck_system, swap, to_chart,
};
use crate::nag::{C64, Coordinates, Parallelism, Rng, SolveOptions};
use crate::poly::Poly;

/// When the bottleneck search stops.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WfsStop {
    /// When monodromy saturates: this many rounds in a row in which a loop over *every* known
    /// generic solution found no new one (the default). All real bottlenecks are then the
    /// real end points of a complete generic fibre, up to the paths lost on the way.
    Saturated {
        /// Rounds in a row without a new generic solution.
        stale_rounds: usize,
    },
    /// The paper's early stop: this many rounds in a row without a shorter geometric
    /// bottleneck. Kept for comparison: on Case 2 it stopped after 776 of ≥ 3666 generic
    /// solutions with W = 0.41956 where the complete search gives 0.23840 (docs/manifold.md).
    NoShorterBottleneck {
        /// Rounds in a row without a shorter geometric bottleneck.
        stale_rounds: usize,
    },
    /// As soon as monodromy has found `fibre_count` generic solutions, the certified size of
    /// the fibre (`fivebar bottleneck-count`, [`crate::manifold::bottleneck_count`]): the
    /// fibre is then complete, a certificate rather than evidence. A system with fewer (a
    /// special design) never gets there and stops like [`WfsStop::Saturated`].
    Complete {
        /// The fibre's certified size.
        fibre_count: usize,
        /// Rounds in a row without a new generic solution, if the count is never reached.
        stale_rounds: usize,
    },
}

/// The size of the generic fibre of the five-bar's bottleneck system in the symmetric family
/// (a = b, c = −e) of the W search, counted by a complete multihomogeneous homotopy:
/// `fivebar --json bottleneck-count --random-design 1` (345 600 paths, 0 failed after
/// re-tracks, no duplicate end point; 2026-12-18, docs/manifold.md). An upper bound for the
/// fibre over the search's base point of every design.
pub const FIVEBAR_BOTTLENECK_FIBRE: usize = 3694;

/// Rounds without a new generic solution after which monodromy counts as saturated, in
/// [`WfsStop::SATURATED`] and as the fallback of [`WfsStop::FIVEBAR`].
pub const SATURATION_ROUNDS: usize = 8;

impl WfsStop {
    /// Monodromy saturated over eight rounds (the default until the fibre's size was
    /// certified, and [`WfsStop::FIVEBAR`]'s fallback). Fewer are not enough: on the
    /// two-ellipse test curve monodromy stalls for several rounds on sets of 48–96 of its 140
    /// generic solutions, and with 2 (or 4) stale rounds 3 (2) of 8 seeds stopped with 6 of its
    /// 10 real bottlenecks; with 8 every seed found all 10 (docs/manifold.md).
    pub const SATURATED: Self = Self::Saturated {
        stale_rounds: SATURATION_ROUNDS,
    };
    /// The paper's early stop with the patience used before (4 rounds).
    pub const PAPER: Self = Self::NoShorterBottleneck { stale_rounds: 4 };
    /// For five-bar designs (the default of builds): stop when the fibre is complete
    /// ([`FIVEBAR_BOTTLENECK_FIBRE`]), else when saturated as [`WfsStop::SATURATED`].
    pub const FIVEBAR: Self = Self::Complete {
        fibre_count: FIVEBAR_BOTTLENECK_FIBRE,
        stale_rounds: SATURATION_ROUNDS,
    };

    /// The rule a command line asks for with its two comparison flags: the paper's early
    /// stop, saturation, or neither: [`WfsStop::FIVEBAR`] (the paper's if both are set).
    pub fn from_flags(paper: bool, saturated: bool) -> Self {
        if paper {
            Self::PAPER
        } else if saturated {
            Self::SATURATED
        } else {
            Self::FIVEBAR
        }
    }

    /// The rounds in a row it waits for (0 is taken as 1).
    pub fn stale_rounds(&self) -> usize {
        match *self {
            Self::Saturated { stale_rounds }
            | Self::NoShorterBottleneck { stale_rounds }
            | Self::Complete { stale_rounds, .. } => stale_rounds.max(1),
        }
    }

    /// A number for cache keys: distinct for every rule and patience.
    pub fn key(&self) -> f64 {
        match *self {
            Self::Saturated { stale_rounds } => stale_rounds as f64,
            Self::NoShorterBottleneck { stale_rounds } => -(stale_rounds as f64),
            Self::Complete {
                fibre_count,
                stale_rounds,
            } => 1e6 + (fibre_count * 1000 + stale_rounds) as f64,
        }
    }
}

/// Settings of the bottleneck search.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct WfsOptions {
    /// When to stop (before `max_rounds`).
    pub stop: WfsStop,
    /// Most monodromy rounds.
    pub max_rounds: usize,
    /// Seed of every random choice.
    pub seed: u64,
    /// Threads the search may use ([`Parallelism::install`]; the monodromy loops and the
    /// homotopies inside run on that pool).
    #[serde(skip)]
    pub parallelism: Parallelism,
}

impl Default for WfsOptions {
    fn default() -> Self {
        Self {
            stop: WfsStop::SATURATED,
            max_rounds: 60,
            seed: 1,
            parallelism: Parallelism::Rayon,
        }
    }
}

/// Why the bottleneck search failed.
#[derive(Debug, thiserror::Error)]
pub enum WfsError {
    /// The distance solver of C for the geometric tests could not be set up, or a homotopy
    /// of the search failed as a whole.
    #[error("the bottleneck search: {0}")]
    Critical(#[from] crate::nag::critical::CriticalError),
}

/// A real 2-bottleneck (base frame for designs; the equations' frame for
/// [`estimate_wfs_of`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Bottleneck {
    /// One end.
    pub z1: Vec<f64>,
    /// The other end.
    pub z2: Vec<f64>,
    /// |z1 − z2|.
    pub length: f64,
    /// Distance from the midpoint to C.
    pub midpoint_clearance: f64,
    /// Whether it is geometric (midpoint clearance = half the length, to 1e-9 relative).
    pub geometric: bool,
}

/// The estimate and how it was reached.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WfsEstimate {
    /// W: half the shortest geometric bottleneck; `None` if none was found.
    pub w: Option<f64>,
    /// The shortest geometric bottleneck.
    pub shortest: Option<Bottleneck>,
    /// Real bottlenecks found (each pair once), geometric or not.
    pub real_bottlenecks: usize,
    /// Of those, geometric.
    pub geometric_bottlenecks: usize,
    /// Generic (complex) solutions of the parametrised system found by monodromy.
    pub generic_solutions: usize,
    /// Monodromy rounds run.
    pub rounds: usize,
    /// Paths tracked to the real target.
    pub target_paths: usize,
    /// Generic solutions not tracked to the target because their swap σ(x) was (the same
    /// bottleneck, ends exchanged).
    #[serde(default)]
    pub target_paths_skipped_by_swap: usize,
    /// Of those, failed (after the retries).
    pub target_failures: usize,
    /// Over the failed target paths, the smallest of (the largest |Im| of a coordinate of
    /// z1, z2 at the last point reached, skipping any stopped exactly at infinity, x_h = 0);
    /// `None` when there is no such path. A diagnostic, not a bound: a failed path could still
    /// end at a real pair, but one whose last point is far from real is unlikely to (Case 1:
    /// 7 failures, all in the endgame, ≥ 0.8).
    #[serde(default)]
    pub target_failure_least_imaginary: Option<f64>,
    /// Monodromy path segments that did not end nonsingular.
    pub monodromy_lost: usize,
    /// Whether the generic fibre is known to be complete: monodromy found the certified
    /// count of [`WfsStop::Complete`].
    #[serde(default)]
    pub fibre_complete: bool,
    /// Why the search stopped.
    pub stop: String,
    /// Time in monodromy rounds, milliseconds.
    pub monodromy_ms: f64,
    /// Time tracking new solutions to the real target, milliseconds.
    pub target_ms: f64,
    /// Time in the geometric (midpoint) tests, milliseconds.
    pub geometric_test_ms: f64,
    /// Time setting up the distance solver of C for those tests, milliseconds.
    pub setup_ms: f64,
}

/// Estimates wfs(C) for a design (see the module docs); bottlenecks in the base frame.
pub fn estimate_wfs(
    design: &Design,
    options: &WfsOptions,
    progress: &mut (dyn FnMut(&WfsEstimate) + Send),
) -> Result<WfsEstimate, WfsError> {
    let sys = design.system();
    let mut est = estimate_wfs_of(&sys.f, design.length_scale(), options, progress)?;
    let frame = *design.frame();
    let to_base = |z: &[f64]| {
        frame
            .z_to_base(&z.try_into().expect("six coordinates"))
            .to_vec()
    };
    if let Some(b) = est.shortest.as_mut() {
        b.z1 = to_base(&b.z1);
        b.z2 = to_base(&b.z2);
    }
    Ok(est)
}

/// Estimates wfs of the real variety {f = 0} ⊂ ℝⁿ (a complete intersection, smooth where it
/// is real), with `length_scale` its size (bottlenecks shorter than 1e-6 of it are the
/// diagonal).
/// `progress` is called after every round.
pub fn estimate_wfs_of(
    f_in: &[Poly],
    length_scale: f64,
    options: &WfsOptions,
    progress: &mut (dyn FnMut(&WfsEstimate) + Send),
) -> Result<WfsEstimate, WfsError> {
    Ok(options
        .parallelism
        .install(|| wfs_rounds(f_in, length_scale, options, progress))?)
}

impl WfsEstimate {
    /// The progress line of one round of the search.
    pub fn round_line(&self) -> String {
        format!(
            "wfs round {}: {} generic solutions, {} geometric bottlenecks",
            self.rounds, self.generic_solutions, self.geometric_bottlenecks
        )
    }
}

/// The work of [`estimate_wfs_of`], on the pool it installed.
fn wfs_rounds(
    f_in: &[Poly],
    length_scale: f64,
    options: &WfsOptions,
    progress: &mut (dyn FnMut(&WfsEstimate) + Send),
) -> Result<WfsEstimate, crate::nag::critical::CriticalError> {
    let f: Vec<Poly> = f_in.iter().map(Poly::normalized).collect();
    let n = f[0].n_vars();
    let system = bottleneck_system(&f);
    let (nv, np) = (system.n_vars(), system.n_params());
    let solve = SolveOptions::default();
    let mut rng = Rng::new(options.seed);
    // One random solution: parameters are what the equations leave over at a random x. It is
    // a fixed point of the swap σ (z1 = z2, μ = −λ), so its parameters are symmetric
    // (a = b, c = −e) and the whole fibre is closed under σ (see `swap`).
    let k = f.len();
    let x0: Vec<C64> = {
        let z: Vec<C64> = (0..n).map(|_| rng.complex_normal()).collect();
        let lambda: Vec<C64> = (0..k).map(|_| rng.complex_normal()).collect();
        let mut x = z.clone();
        x.extend_from_slice(&z);
        x.extend_from_slice(&lambda);
        x.extend(lambda.iter().map(|l| -l));
        x
    };
    let mut ws = system.workspace();
    let mut v = vec![C64::default(); nv];
    system.evaluate_values(&x0, &vec![C64::default(); np], &mut ws, &mut v);
    // Equation i carries parameter i with coefficient −1, so p_i = value at p = 0.
    let p0 = v.clone();
    // The distance solver of C itself, for the midpoint test.
    let clock = std::time::Instant::now();
    let to_c = DistanceSolver::new(
        &f,
        DistanceKind::Endpoint,
        None,
        options.seed ^ 0xC,
        &solve,
        Parallelism::Rayon,
    )?;

    let target = vec![C64::default(); np];
    // The target paths run in a random projective chart (see projective_bottleneck_system).
    let chart: Vec<C64> = (0..=nv).map(|_| rng.complex_normal()).collect();
    let projective = projective_bottleneck_system(&f, &chart);
    let projective_coords = Coordinates::Projective(vec![(nv, (0..nv).collect())]);
    // The default Padé tracker for the target paths too: RK4 with full Newton had been faster
    // for them (sessions 7–8: 28.4 s against 37.8 s in affine coordinates, about the same in
    // the projective chart), but after the tracker work of issue 13 Padé takes Case 2's
    // target stage from 5.4–7.7 s to 3.5–3.6 s and Case 1's from 8.8–9.2 s to 9.2–9.6 s (the
    // same bottlenecks and W; two alternated runs each on a slow hour, 2026-12-18). Where
    // the paths end (Case 2, 3693 paths, session 8): 2113 nonsingular (complex and real
    // bottlenecks), 1495 at infinity, 57 singular (the diagonal and other singular points),
    // 28 failed; ~20 steps each.
    let target_solve = SolveOptions {
        tracker: solve.tracker,
        cauchy: crate::nag::endgame::CauchyOptions {
            max_winding: TARGET_MAX_WINDING,
            max_rounds: TARGET_ENDGAME_ROUNDS,
            open_loop_retries: TARGET_OPEN_LOOP_RETRIES,
            ..solve.cauchy
        },
        ..solve
    };
    let mut known: Vec<Vec<C64>> = vec![x0];
    let mut tracked = 0usize; // known[..tracked] already tracked to the target, or their swaps
    let mut to_target = PointSet::new(); // the ones that were
    let mut est = WfsEstimate {
        w: None,
        shortest: None,
        real_bottlenecks: 0,
        geometric_bottlenecks: 0,
        generic_solutions: 1,
        rounds: 0,
        target_paths: 0,
        target_paths_skipped_by_swap: 0,
        target_failures: 0,
        target_failure_least_imaginary: None,
        monodromy_lost: 0,
        fibre_complete: false,
        stop: "max_rounds".into(),
        monodromy_ms: 0.0,
        target_ms: 0.0,
        geometric_test_ms: 0.0,
        setup_ms: clock.elapsed().as_secs_f64() * 1e3,
    };
    let ms = |t: std::time::Instant| t.elapsed().as_secs_f64() * 1e3;
    let mut pairs: Vec<(Vec<f64>, Vec<f64>)> = Vec::new();
    // Rounds in a row without a shorter geometric bottleneck, and without a new generic
    // solution.
    let (mut stale, mut unchanged) = (0, 0);
    let mono = MonodromyOptions {
        max_loops: 1,
        max_stale_loops: 1,
        solve,
        ..MonodromyOptions::default()
    };
    while est.rounds < options.max_rounds {
        est.rounds += 1;
        let clock = std::time::Instant::now();
        let r = monodromy_solve(
            &system,
            &Coordinates::Affine,
            p0.clone(),
            known.clone(),
            &mut rng,
            &mono,
            Parallelism::Rayon,
        );
        est.monodromy_lost += r.paths_lost;
        est.monodromy_ms += ms(clock);
        let clock = std::time::Instant::now();
        // The fibre is closed under σ: every new solution's swap is one too, for free.
        // (monodromy's solutions are distinct already: its own new-solution test used the
        // same tolerance, so they go in without a second test.)
        let mut all = PointSet::new();
        for x in r.solutions {
            all.push(x);
        }
        for i in known.len().min(all.len())..all.len() {
            let partner = swap(&all.points()[i], n, k);
            all.insert(partner, solve.same_point_tol);
        }
        let grew = all.len() > known.len();
        known = all.into_points();
        est.generic_solutions = known.len();
        // New solutions to the real target, one of each σ pair: the segment from p0 to the
        // target (both symmetric) is mapped to itself by σ, so σ(x)'s path is σ of x's path
        // and ends at the same bottleneck with its ends swapped.
        let fresh: Vec<Vec<C64>> = known[tracked..]
            .iter()
            .filter(|x| {
                let new_pair = to_target.is_new(&swap(x, n, k), solve.same_point_tol);
                if new_pair {
                    to_target.push(x.to_vec());
                } else {
                    est.target_paths_skipped_by_swap += 1;
                }
                new_pair
            })
            .cloned()
            .collect();
        // Some of these paths end on the diagonal z1 = z2, a surface of singular solutions at
        // the target, where the Cauchy endgame cannot close a loop around a
        // positive-dimensional set. Bottlenecks are isolated (nonsingular) solutions, reached
        // without a long endgame, so the target tracking uses a short one; what still fails
        // after the detours is counted in `target_failures`.
        let fresh_in_chart: Vec<Vec<C64>> = fresh.iter().map(|x| to_chart(x, &chart)).collect();
        let direct = crate::nag::ParameterHomotopy {
            system: &projective,
            p_start: p0.clone(),
            p_target: target.clone(),
        };
        let mut res = track_paths(
            &direct,
            &fresh_in_chart,
            &projective_coords,
            &target_solve,
            Parallelism::Rayon,
        );
        // Failed paths get the detours (through random complex parameters), still with the
        // short endgame; the straight segment is not tracked again (it would fail the same
        // way: Case 1 re-tracked ~170 failed paths for nothing, ~1 s).
        crate::nag::solve::reroute_failed_paths(
            &projective,
            &projective_coords,
            &p0,
            &target,
            &fresh_in_chart,
            &mut res,
            &target_solve,
            Parallelism::Rayon,
            TARGET_DETOURS,
        );
        tracked = known.len();
        // How far from real each failed path was where it stopped (the affine z1, z2 of its
        // last point): a real bottleneck is the limit of a path that ends real.
        for p in &res.paths {
            if matches!(p.status, crate::nag::PathStatus::Failed(_))
                && let Some(x) = projective_coords.dehomogenize(&p.endpoint, 0.0)
            {
                let imag = x[..2 * n].iter().map(|v| v.im.abs()).fold(0.0, f64::max);
                est.target_failure_least_imaginary = Some(
                    est.target_failure_least_imaginary
                        .map_or(imag, |m: f64| m.min(imag)),
                );
            }
        }
        let counts = res.counts();
        est.target_paths += counts.paths;
        est.target_failures += counts.failed;
        est.target_ms += ms(clock);
        let clock = std::time::Instant::now();
        // New real pairs off the diagonal, each once.
        let mut fresh_pairs: Vec<(Vec<f64>, Vec<f64>, f64)> = Vec::new();
        for p in &res.paths {
            if !p.status.is_finite() || !p.is_real(solve.real_tol) {
                continue;
            }
            let x = p.solution.as_ref().expect("finite");
            let z1: Vec<f64> = x[..n].iter().map(|v| v.re).collect();
            let z2: Vec<f64> = x[n..2 * n].iter().map(|v| v.re).collect();
            let length = z1
                .iter()
                .zip(&z2)
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>()
                .sqrt();
            if length <= 1e-6 * length_scale {
                continue; // the diagonal
            }
            let same = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(p, q)| (p - q).abs() <= 1e-7);
            let seen = |(a, b): (&[f64], &[f64])| {
                (same(a, &z1) && same(b, &z2)) || (same(a, &z2) && same(b, &z1))
            };
            if pairs.iter().any(|(a, b)| seen((a, b)))
                || fresh_pairs.iter().any(|(a, b, _)| seen((a, b)))
            {
                continue;
            }
            fresh_pairs.push((z1, z2, length));
        }
        // The midpoint tests, in parallel, and each solve's paths in parallel too: a few
        // midpoints are ~70× dearer than the rest (Case 1: six of 54 take 0.16–0.71 s, most of
        // their 52 critical points singular, a degenerate distance function there), and one
        // thread per midpoint left the other thread idle behind them.
        use rayon::prelude::*;
        let tested: Vec<Bottleneck> = fresh_pairs
            .into_par_iter()
            .map(|(z1, z2, length)| {
                let mid: Vec<f64> = z1.iter().zip(&z2).map(|(a, b)| 0.5 * (a + b)).collect();
                let crit = to_c.solve(&mid, Parallelism::Rayon);
                let clearance = crit
                    .min_distance(None)
                    .map_or(f64::INFINITY, |c| c.distance);
                let geometric = clearance >= 0.5 * length * (1.0 - 1e-9);
                Bottleneck {
                    z1,
                    z2,
                    length,
                    midpoint_clearance: clearance,
                    geometric,
                }
            })
            .collect();
        let mut improved = false;
        for b in tested {
            pairs.push((b.z1.clone(), b.z2.clone()));
            est.real_bottlenecks += 1;
            if b.geometric {
                est.geometric_bottlenecks += 1;
                if est.shortest.as_ref().is_none_or(|s| b.length < s.length) {
                    est.shortest = Some(b);
                    improved = true;
                }
            }
        }
        est.geometric_test_ms += ms(clock);
        stale = if improved { 0 } else { stale + 1 };
        unchanged = if grew { 0 } else { unchanged + 1 };
        progress(&est);
        let patience = options.stop.stale_rounds();
        if let WfsStop::Complete { fibre_count, .. } = options.stop
            && known.len() == fibre_count
        {
            est.fibre_complete = true;
            est.stop = "fibre_complete".into();
            break;
        }
        if unchanged >= patience {
            est.stop = "monodromy_saturated".into();
            break;
        }
        if matches!(options.stop, WfsStop::NoShorterBottleneck { .. })
            && stale >= patience
            && est.shortest.is_some()
        {
            est.stop = "no_shorter_bottleneck".into();
            break;
        }
    }
    est.w = est.shortest.as_ref().map(|s| 0.5 * s.length);
    Ok(est)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::manifold::bottleneck_equations::bottleneck_polys;

    /// The projective system vanishes at the chart image of every solution of the affine one
    /// (same parameters), and its homogenising coordinate is what makes the point finite.
    #[test]
    fn the_projective_system_has_the_affine_solutions_in_its_chart() {
        let design = Design::builtin("case1").unwrap();
        let f: Vec<Poly> = design.system().f.to_vec();
        let affine = bottleneck_system(&f);
        let (nv, np) = (affine.n_vars(), affine.n_params());
        let mut rng = Rng::new(7);
        let x0: Vec<C64> = (0..nv).map(|_| rng.complex_normal()).collect();
        let mut ws = affine.workspace();
        let mut p0 = vec![C64::default(); nv];
        affine.evaluate_values(&x0, &vec![C64::default(); np], &mut ws, &mut p0);
        let chart: Vec<C64> = (0..=nv).map(|_| rng.complex_normal()).collect();
        let proj = projective_bottleneck_system(&f, &chart);
        assert_eq!((proj.n_vars(), proj.n_params()), (nv + 1, np));
        let y = to_chart(&x0, &chart);
        let mut v = vec![C64::default(); nv + 1];
        let mut wsp = proj.workspace();
        proj.evaluate_values(&y, &p0, &mut wsp, &mut v);
        let scale = x0.iter().map(|c| c.norm()).fold(1.0, f64::max);
        let worst = v.iter().map(|c| c.norm()).fold(0.0, f64::max);
        assert!(worst < 1e-10 * scale.powi(3), "residual {worst}");
        let back = Coordinates::Projective(vec![(nv, (0..nv).collect())])
            .dehomogenize(&y, 1e-8)
            .expect("finite");
        let err = back
            .iter()
            .zip(&x0)
            .map(|(a, b)| (a - b).norm())
            .fold(0.0, f64::max);
        assert!(err < 1e-12 * scale, "dehomogenised {err}");
    }

    /// C = {x² + y²/4 = 1, z² = (h + c x)²} ⊂ ℝ³ with h = 0.1, c = 0.05: an elliptic cylinder
    /// cut by the planes z = ±(h + c x), two ellipses whose vertical gap 2(h + c x) is smallest
    /// at x = −1. There the tangents are (0, 1, 0) on both, so the vertical segment from
    /// (−1, 0, −(h − c)) to (−1, 0, h − c) is a geometric bottleneck (its midpoint is at
    /// distance h − c from both curves and farther from every other point), the shortest one:
    /// W = h − c by construction. (No continuous symmetry, so bottlenecks are isolated.)
    /// Returns the equations and h − c.
    pub(crate) fn two_ellipses() -> (Vec<Poly>, f64) {
        let (h, c) = (0.1, 0.05);
        let x = Poly::var(3, 0);
        let y = Poly::var(3, 1);
        let z = Poly::var(3, 2);
        let plane = &Poly::constant(3, h) + &x.scale(c);
        let f = vec![
            &(&(&x * &x) + &(&y * &y).scale(0.25)) - &Poly::constant(3, 1.0),
            &(&z * &z) - &(&plane * &plane),
        ];
        (f, h - c)
    }

    #[test]
    fn two_nearly_touching_curves_have_the_gap_as_bottleneck() {
        let (f, gap) = two_ellipses();
        let est = estimate_wfs_of(&f, 2.0, &WfsOptions::default(), &mut |_| {}).unwrap();
        let w = est
            .w
            .unwrap_or_else(|| panic!("no geometric bottleneck: {est:?}"));
        assert!((w - gap).abs() < 1e-8, "W = {w}, expected {gap}: {est:?}");
        let b = est.shortest.unwrap();
        assert!((b.z1[0] + 1.0).abs() < 1e-8 && b.z1[1].abs() < 1e-8);
    }

    /// The paper's early stop ends the search on the same curve in fewer rounds than the wait
    /// for saturation (here with as many generic solutions and the same W); the rules have
    /// distinct cache keys.
    #[test]
    fn the_paper_stop_ends_before_saturation() {
        let (f, gap) = two_ellipses();
        let run = |stop| {
            let options = WfsOptions {
                stop,
                ..WfsOptions::default()
            };
            estimate_wfs_of(&f, 2.0, &options, &mut |_| {}).unwrap()
        };
        let (paper, saturated) = (run(WfsStop::PAPER), run(WfsStop::SATURATED));
        assert_eq!(paper.stop, "no_shorter_bottleneck", "{paper:?}");
        assert_eq!(saturated.stop, "monodromy_saturated", "{saturated:?}");
        assert!(paper.generic_solutions <= saturated.generic_solutions);
        assert!(paper.rounds < saturated.rounds);
        assert_eq!(paper.w, saturated.w);
        assert!((paper.w.expect("a bottleneck") - gap).abs() < 1e-8);
        assert_ne!(WfsStop::PAPER.key(), WfsStop::SATURATED.key());
        assert_ne!(
            WfsStop::Saturated { stale_rounds: 4 }.key(),
            WfsStop::PAPER.key()
        );
    }

    /// With the fibre's certified size (140 on the test curve,
    /// `bottleneck_count::tests`), a seed whose monodromy finds all of it stops there, rounds
    /// before saturation, with the same bottlenecks and W; a seed that stalls below it (seed 1
    /// at 70) is not called complete and stops by saturation.
    #[test]
    fn the_complete_stop_ends_when_the_certified_count_is_reached() {
        let (f, gap) = two_ellipses();
        let run = |seed, stop| {
            let options = WfsOptions {
                seed,
                stop,
                ..WfsOptions::default()
            };
            estimate_wfs_of(&f, 2.0, &options, &mut |_| {}).unwrap()
        };
        let complete = WfsStop::Complete {
            fibre_count: 140,
            stale_rounds: 8,
        };
        let (early, saturated) = (run(3, complete), run(3, WfsStop::SATURATED));
        assert_eq!(saturated.generic_solutions, 140, "{saturated:?}");
        assert_eq!(early.stop, "fibre_complete", "{early:?}");
        assert!(early.fibre_complete && !saturated.fibre_complete);
        assert!(
            early.rounds + 8 <= saturated.rounds,
            "{early:?} {saturated:?}"
        );
        assert_eq!(early.real_bottlenecks, saturated.real_bottlenecks);
        assert_eq!(early.w, saturated.w);
        assert!((early.w.expect("a bottleneck") - gap).abs() < 1e-8);
        let stalled = run(1, complete);
        assert!(stalled.generic_solutions < 140, "{stalled:?}");
        assert_eq!(stalled.stop, "monodromy_saturated", "{stalled:?}");
        assert!(!stalled.fibre_complete);
        assert_ne!(complete.key(), WfsStop::SATURATED.key());
        assert_ne!(WfsStop::FIVEBAR.key(), complete.key());
    }

    /// With the default patience every seed finds all 10 real bottlenecks of the test curve,
    /// including the seeds that stopped with 6 of them after 2 or 4 stale rounds.
    #[test]
    fn the_default_patience_finds_every_real_bottleneck_for_several_seeds() {
        let (f, gap) = two_ellipses();
        for seed in [3, 6, 8] {
            let options = WfsOptions {
                seed,
                ..WfsOptions::default()
            };
            let est = estimate_wfs_of(&f, 2.0, &options, &mut |_| {}).unwrap();
            assert_eq!(est.stop, "monodromy_saturated", "seed {seed}: {est:?}");
            assert_eq!(est.real_bottlenecks, 10, "seed {seed}: {est:?}");
            assert!((est.w.expect("a bottleneck") - gap).abs() < 1e-8);
            let impatient = WfsOptions {
                stop: WfsStop::Saturated { stale_rounds: 2 },
                ..options
            };
            let early = estimate_wfs_of(&f, 2.0, &impatient, &mut |_| {}).unwrap();
            assert!(early.real_bottlenecks < 10, "seed {seed}: {early:?}");
        }
    }

    /// Every real bottleneck of the two-ellipse curve above is found by the saturated search:
    /// as many pairs as a total-degree homotopy of the real bottleneck system itself (all
    /// shifts zero; 2¹⁰ = 1024 paths, which reach every isolated solution). Its failed paths
    /// are endgames on the diagonal z1 = z2, a surface of singular solutions where the loop
    /// cannot close; a bottleneck is nonsingular, so it is not among them.
    ///
    /// Saturation is not completeness: here monodromy saturates with 70 generic solutions
    /// where a total-degree homotopy at random real shifts finds 140 (docs/manifold.md); the
    /// ones it misses do not end at real bottlenecks on this curve.
    #[test]
    fn the_saturated_search_finds_every_real_bottleneck() {
        let (f, gap) = two_ellipses();
        let est = estimate_wfs_of(&f, 2.0, &WfsOptions::default(), &mut |_| {}).unwrap();
        assert_eq!(est.stop, "monodromy_saturated", "{est:?}");
        assert!((est.w.expect("a bottleneck") - gap).abs() < 1e-8, "{est:?}");
        let f_scaled: Vec<Poly> = f.iter().map(Poly::normalized).collect();
        let (polys, _nv, np) = bottleneck_polys(&f_scaled);
        let target: Vec<Poly> = polys
            .iter()
            .map(|p| p.specialize_tail(&vec![0.0; np]))
            .collect();
        let td = crate::nag::solve_total_degree(
            &target,
            5,
            &SolveOptions::default(),
            Parallelism::Rayon,
        );
        let counts = td.counts();
        let solve = SolveOptions::default();
        let off_diagonal = td
            .paths
            .iter()
            .filter(|p| p.is_nonsingular() && p.is_real(solve.real_tol))
            .filter(|p| {
                let x = p.solution.as_ref().expect("finite");
                (0..3)
                    .map(|i| (x[i] - x[3 + i]).norm_sqr())
                    .sum::<f64>()
                    .sqrt()
                    > 2e-6
            })
            .count();
        assert!(off_diagonal > 0, "{counts:?}");
        // Each unordered pair is two ordered solutions (z1, z2) and (z2, z1).
        assert_eq!(2 * est.real_bottlenecks, off_diagonal, "{counts:?}");
    }
}
