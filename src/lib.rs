//! Fivebar: the configuration space of a parallel five-bar manipulator, its singularities,
//! and motion planning that switches output modes while keeping clear of input singularities.
//!
//! Layers, each importing only those above it in this list:
//! - [`poly`]: sparse real polynomials (algebra only); [`progress`]: progress counters and
//!   cancel for every long job; [`store`]: atomic file writes and the hash behind cache keys.
//! - [`model`]: the five-bar (design, frames, FK/IK, F and g, singularities and their curves,
//!   ellipses).
//! - [`nag`]: homotopy continuation (general: polynomial systems, not five-bars).
//! - [`manifold`]: weak-feature-size estimate and ε-sample of C.
//! - [`dynamics`] (beside `manifold`, above `model`): mass model and motor limits, inverse dynamics and statics in the inputs,
//!   time-optimal parametrization of an input path (TOPP-RA), forward simulation.
//! - [`roadmap`]: the [`roadmap::Roadmap`] (radius graph, clearance to I, modes), its build
//!   and cache, planning, path shortening, smoothing and timing.
//! - [`cases`]: the paper's case-study questions about one design (Case 1's ellipse pair,
//!   Case 2's ceiling over floor).
//! - [`study`]: design studies (many designs, their measures, the local runner, Slurm job
//!   arrays, the collected table).
//! - `render` (feature `gui`): wgpu offscreen rendering of the views, PNG/GIF export.
//! - `app` (feature `gui`): the eframe desktop app.
//!
//! See `docs/ARCHITECTURE.md`.
#![warn(missing_docs)]

#[cfg(feature = "gui")]
pub mod app;

pub mod cases;
pub mod dynamics;
pub mod manifold;
pub mod model;
pub mod nag;
pub mod poly;
pub mod progress;
#[cfg(feature = "gui")]
pub mod render;
pub mod roadmap;
pub mod store;
pub mod study;
