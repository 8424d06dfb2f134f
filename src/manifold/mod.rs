//! The manifold layer: the weak-feature-size estimate W of C from geometric 2-bottlenecks
//! ([`wfs`], on the equations of [`bottleneck_equations`], cached per design in
//! [`wfs_cache`]) with an independent count of its generic fibre ([`bottleneck_count`]), ε-samples
//! of C by the closed-form charts ([`sample`]) or by coordinate slices solved with parameter
//! homotopies ([`slices`]), greedy subsampling ([`greedy`]) fed by the charts' refined grids
//! ([`chart_cover`]), and a KD-tree over ℝ⁶ ([`kdtree`]).

pub mod bottleneck_count;
pub mod bottleneck_equations;
pub mod chart_cover;
pub mod greedy;
pub mod kdtree;
pub mod sample;
pub mod slices;
pub mod wfs;
pub mod wfs_cache;
