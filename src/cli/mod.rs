//! The command-line front end's commands, one file each: its `#[derive(Args)]` struct and
//! `run` (parse, call the library, print text or JSON). Shared helpers: [`progress`].

#[cfg(feature = "gui")]
pub mod animate;
pub mod args;
pub mod bench;
pub mod bench_plan;
#[cfg(feature = "gui")]
pub mod bench_render;
pub mod bench_time;
pub mod bottleneck_count;
pub mod build;
pub mod converge;
pub mod curves;
pub mod demo;
pub mod export_distance_system;
pub mod fk;
pub mod ik;
pub mod info;
pub mod plan;
pub mod progress;
#[cfg(feature = "gui")]
pub mod render;
pub mod sample;
pub mod solve_distance;
pub mod study;
#[cfg(feature = "gui")]
pub mod study_plot;
pub mod study_slurm;
pub mod study_status;
pub mod time;
pub mod topology;
#[cfg(feature = "gui")]
pub mod tour;
