//! The five-bar: dimensions, frames, configurations, kinematics, the polynomial system F and
//! g, singularity functions, the Jacobian and velocity ellipses, and dragging a configuration
//! with continuity ([`drag`]).
//!
//! Conventions for the whole layer:
//! - Everything a user sees is in the **base frame** (the frame of the design file). The
//!   polynomials are written in the **canonical frame** (A at the origin, B on +x), as in the
//!   paper; [`frame::CanonicalFrame`] converts, and is an isometry of R^6.
//! - Angles are radians, counter-clockwise from +x; φ drives link AC, ψ drives link BD.
//! - Lengths are in the design's unit; cross products (singularity functions) are length².
//! - Joints: A, B ground pivots; C = A + l1 e(φ); D = B + l3 e(ψ); F joins CF (l2) and DF
//!   (l4); P is at (p, q) in the frame of link CF.
//!
//! No GPU, window or thread code lives here.

pub mod config;
pub mod curves;
pub mod design;
pub mod drag;
pub mod frame;
pub mod kinematics;
pub mod projection;
pub mod report;
pub mod singularity;
pub mod system;
pub mod velocity;

pub use config::{Config, ConfigError, Joints};
pub use curves::{Polyline, SingularCurves};
pub use design::{BUILTIN_DESIGNS, Design, DesignError, DesignParams, PARAM_NAMES};
pub use drag::{DragResult, DragStop};
pub use frame::CanonicalFrame;
pub use kinematics::{FkSolution, IkSolution, KinematicsError, WorkingMode};
pub use projection::{Projection, ProjectionError};
pub use report::ConfigReport;
pub use singularity::Singularities;
pub use system::FiveBarSystem;
pub use velocity::{Mat2, VelocityEllipse, VelocityError};
