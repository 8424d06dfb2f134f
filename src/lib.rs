//! Fivebar: the configuration space of a parallel five-bar manipulator, its singularities,
//! and motion planning that switches output modes while keeping clear of input singularities.
//!
//! Layers, each importing only those above it in this list:
//! - [`poly`]: sparse real polynomials (algebra only).
//! - [`model`]: the five-bar (design, frames, FK/IK, F and g, singularities, ellipses).
//! - [`nag`]: homotopy continuation (general: polynomial systems, not five-bars).
//! - [`roadmap`]: clearance to the input singularities (so far).
//!
//! Feature size and sampling (`manifold`), the rest of the roadmap, GPU rendering (`render`)
//! and the app (`app`) come on top; see `docs/ARCHITECTURE.md`.
#![warn(missing_docs)]

pub mod manifold;
pub mod model;
pub mod nag;
pub mod poly;
#[cfg(feature = "gui")]
pub mod render;
pub mod roadmap;
