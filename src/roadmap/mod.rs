//! The roadmap layer: radius graph, clearance to the input singularities I, modes and
//! planning. So far: exact clearance by homotopy continuation ([`clearance`]).

pub mod accel;
pub mod build;
pub mod cache;
pub mod cases;
pub mod clearance;
pub mod graph;
pub mod plan;
pub mod topology;
