pub mod bench;
pub mod converge;
pub mod curves;
pub mod demo;
pub mod plan;
pub mod progress;
#[cfg(feature = "gui")]
pub mod render;
