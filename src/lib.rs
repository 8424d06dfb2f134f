//! Fivebar: the configuration space of a parallel five-bar manipulator, its singularities,
//! and motion planning that switches output modes while keeping clear of input singularities.
//!
//! Layers, each importing only those above it in this list:
//! - [`poly`]: sparse real polynomials (algebra only).
//! - [`model`]: the five-bar (design, frames, FK/IK, F and g, singularities and their curves,
//!   ellipses).
//! - [`nag`]: homotopy continuation (general: polynomial systems, not five-bars).
//! - [`manifold`]: weak-feature-size estimate and ε-sample of C.
//! - [`roadmap`]: radius graph, clearance to I, modes, planning, cache, case studies.
//! - `render` (feature `gui`): wgpu offscreen rendering of the views, PNG/GIF export.
//! - `app` (feature `gui`): the eframe desktop app.
//!
//! See `docs/ARCHITECTURE.md`.
#![warn(missing_docs)]

#[cfg(feature = "gui")]
pub mod app;

pub mod manifold;
pub mod model;
pub mod nag;
pub mod poly;
#[cfg(feature = "gui")]
pub mod render;
pub mod roadmap;
