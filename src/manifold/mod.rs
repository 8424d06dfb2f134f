//! The manifold layer: ε-samples of the configuration space C (and, to come, its weak feature
//! size from geometric bottlenecks).

pub mod kdtree;
pub mod sample;
pub mod slices;
pub mod wfs;
