//! Numerical algebraic geometry: homotopy continuation for polynomial systems over ℂ.
//!
//! General: it knows polynomial systems (built from [`crate::poly::Poly`]), not five-bars.
//!
//! - [`system`]: compiled systems with parameters, allocation-free evaluation.
//! - [`compiled`]: the expanded-monomial evaluator `system` uses for low-degree terms.
//! - [`series`]: truncated power series, what both evaluate on for the Taylor predictor.
//! - [`benchmark_systems`]: katsura-n, cyclic-n and dense random systems with known root
//!   counts (tests, `fivebar bench nag`).
//! - [`homotopy`]: straight-line (γ-trick) and parameter homotopies, t from 1 to 0.
//! - [`tracker`]: predictor (Padé (2,1) by default, RK4 as a reference), Newton corrector, step
//!   control.
//! - [`pade`]: the Taylor coefficients of a path from series evaluation, the Padé (2,1)
//!   approximant and its trust region.
//! - [`endgame`]: the Cauchy endgame for singular end points.
//! - [`solve`]: batches (sequential or rayon, identical results), end-point classification,
//!   total-degree start systems.
//! - [`point_set`]: near-duplicate queries on sets of points (monodromy, path clashes).
//! - [`dd`], [`precise`]: double-double numbers and a path tracker in them, the fallback for
//!   the few paths double precision cannot follow.
//! - [`parallelism`]: [`Parallelism`], the thread setting every parallel entry point of the
//!   library takes (here and in `manifold`, `roadmap`), and the pools it installs.
//!
//! Conventions: complex numbers are [`C64`]; norms are ∞-norms; tolerances are relative to
//! `1 + ‖x‖∞`. Randomness comes only from a seeded [`rng::Rng`].

// Index loops over small dense vectors and matrices read best as index loops.
#![allow(clippy::needless_range_loop)]

pub mod benchmark_systems;
pub mod compiled;
pub mod critical;
pub mod dd;
pub mod endgame;
pub mod homotopy;
pub mod linalg;
pub mod monodromy;
pub mod multihom;
pub mod pade;
pub mod parallelism;
pub mod point_set;
pub mod precise;
pub mod rng;
pub mod series;
pub mod solve;
pub mod system;
pub mod tracker;

/// Complex double.
pub type C64 = nalgebra::Complex<f64>;

pub use homotopy::{Homotopy, ParameterHomotopy, StraightLineHomotopy};
pub use rng::Rng;
pub use solve::{
    Coordinates, Parallelism, PathCounts, PathResult, PathStatus, SolveOptions, SolveResult,
    solve_total_degree, track_paths,
};
pub use system::PolySystem;
pub use tracker::{PredictorKind, Tracker, TrackerOptions};
