//! The case-study layer: questions about one design, asked of its kinematics (and of its
//! roadmap where a question needs one), each answered by a typed result that lists its
//! candidates. One file per question:
//! - [`ellipse_pair`]: the paper's Case 1, two IK solutions at one workspace point with
//!   perpendicular 4:1 velocity ellipses in working modes that differ in both signs;
//! - [`ceiling_floor`]: the paper's Case 2, a ceiling arc of one output mode over a floor arc
//!   of another, nearly on top of each other;
//! - [`tangent_points`]: Case 2 at horizontal-tangent points only, the first search, kept as a
//!   comparison;
//! - [`search`]: what they share (pattern search, the side of a bound that motion takes).
//!
//! Conventions: base frame, workspace points (x, y) of P, angles in radians unless a field
//! says degrees.

pub mod ceiling_floor;
pub mod ellipse_pair;
pub mod search;
pub mod tangent_points;

/// Why a case search found nothing.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CaseError {
    /// No workspace point has two IK solutions with finite ellipses.
    #[error("no workspace point with two IK solutions and regular velocity ellipses was found")]
    NoEllipsePair,
    /// No ceiling/floor pair.
    #[error("no ceiling/floor pair: {0}")]
    NoCeilingFloor(String),
}
