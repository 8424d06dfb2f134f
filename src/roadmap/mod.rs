//! The roadmap layer: one [`Roadmap`] per design, resolution and threshold
//! ([`mod@roadmap`]) and everything that makes or reads it. The radius graph on an ε-sample
//! ([`graph`]), which of its chords follow C ([`chord_filter`]), clearance to the input
//! singularities I (exact by homotopy continuation in [`clearance`], certified brackets from a
//! sample of I in [`accel`], both combined and pruned at T in [`prune`]), the whole pipeline
//! ([`build`]), cache files and the load-or-build policy ([`cache`]), input, output and
//! input/output modes ([`modes`]) checked against the exact topology ([`topology`],
//! [`mode_check`]), planning ([`plan`]; what a plan costs, [`plan_bench`]), output singularities crossed along a path
//! ([`crossings`]), joint trajectories along it ([`trajectory`]), path shortening on C
//! ([`shorten`]), smoothing and timing a path under motor limits ([`timing`], on the
//! [`crate::dynamics`] layer) and path length against resolution ([`convergence`]). The case studies that
//! use a roadmap are the layer above, [`crate::cases`].

pub mod accel;
pub mod build;
pub mod cache;
pub mod chord_filter;
pub mod clearance;
pub mod convergence;
pub mod crossings;
pub mod graph;
pub mod mode_check;
pub mod modes;
pub mod options;
pub mod plan;
pub mod plan_bench;
pub mod prune;
// The file is named for the type it holds, `roadmap::Roadmap`, as a newcomer looks for it.
#[allow(clippy::module_inception)]
pub mod roadmap;
pub mod shorten;
pub mod timing;
pub mod topology;
pub mod trajectory;

pub use prune::Brackets;
pub use roadmap::Roadmap;
