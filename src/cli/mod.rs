pub mod bench;
pub mod demo;
#[cfg(feature = "gui")]
pub mod render;
