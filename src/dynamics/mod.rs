//! The dynamics layer, between `model` and `roadmap`: what a robot needs to execute a planned
//! motion. The mass model and motor limits of a design ([`mass_model`], a design file's
//! `[dynamics]` table with documented defaults), inverse dynamics τ = M(q)q̈ + C(q, q̇)q̇ + G(q),
//! statics τ = J_Pᵀf and force ellipses in the inputs q = (φ, ψ) ([`rigid_body`]), a C² path
//! in the inputs ([`input_path`]), its time-optimal parametrization under motor limits
//! ([`topp`], TOPP-RA's reachability analysis) and forward simulation for checks
//! ([`simulate`]). Conventions: SI units (the design's lengths read as metres), radians, base
//! frame. See `docs/dynamics.md`.

pub mod input_path;
pub mod mass_model;
pub mod rigid_body;
pub mod simulate;
pub mod topp;

pub use input_path::{InputPath, InputPathError, PathPoint};
pub use mass_model::{DynamicsConfigError, Link, LinkBody, MassModel, MotorLimits};
pub use rigid_body::{Dynamics, DynamicsError, ForceEllipse, Motion, Pose};
pub use topp::{TimedPath, TimedSample, TimingError, TimingOptions, parametrize};
