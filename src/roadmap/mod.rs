//! The roadmap layer: the radius graph on an ε-sample ([`graph`]), which of its chords follow
//! C ([`shortcut`]), clearance to the input singularities I (exact by homotopy continuation in
//! [`clearance`], certified brackets from a sample of I in [`accel`], both combined and pruned
//! at T in [`prune`]), the whole pipeline ([`build`]), cache files ([`cache`]), modes checked
//! against the exact topology ([`topology`], [`mode_check`]), planning ([`plan`]), output
//! singularities crossed along a path ([`crossings`]), joint trajectories along it
//! ([`trajectory`]), path shortening on C ([`shorten`]), path
//! length against resolution ([`convergence`]) and the case studies ([`ellipse_candidates`],
//! [`bound_arcs`]; the earlier searches in [`cases`], kept for comparison).

pub mod accel;
pub mod bound_arcs;
pub mod build;
pub mod cache;
pub mod cases;
pub mod clearance;
pub mod convergence;
pub mod crossings;
pub mod ellipse_candidates;
pub mod graph;
pub mod mode_check;
pub mod plan;
pub mod prune;
pub mod shortcut;
pub mod shorten;
pub mod topology;
pub mod trajectory;
