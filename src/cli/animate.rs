//! `fivebar animate DESIGN --start Z --goal Z`: plan a path and animate the mechanism along it
//! (GIF and/or PNG frames), through [`super::render::animate_cmd`].

use anyhow::Result;
use clap::Args;

use super::render::SceneOpts;

/// Arguments of `fivebar animate`.
#[derive(Args, Clone)]
pub struct AnimateArgs {
    /// Design file (TOML) or built-in name (case1, case2).
    pub design: String,
    #[command(flatten)]
    pub endpoints: super::args::EndpointArgs,
    /// Plan without input-singularity avoidance.
    #[arg(long)]
    pub no_avoid: bool,
    /// Number of frames.
    #[arg(long, default_value_t = 120)]
    pub frames: usize,
    /// Output GIF.
    #[arg(long)]
    pub out: Option<std::path::PathBuf>,
    /// Also write frame_0000.png … into this folder.
    #[arg(long)]
    pub frames_dir: Option<std::path::PathBuf>,
    #[command(flatten)]
    pub scene: SceneOpts,
}

/// Runs `fivebar animate`.
pub fn run(a: &AnimateArgs, json: bool) -> Result<()> {
    let design = crate::load_design(&a.design)?;
    let (start, goal) = a.endpoints.configs(&design)?;
    let out = super::render::animate_cmd(
        &design,
        &a.scene.clone().args(),
        &start,
        &goal,
        a.no_avoid,
        a.frames,
        a.out.as_deref(),
        a.frames_dir.as_deref(),
    )?;
    if json {
        crate::print_json(&out)?;
    }
    Ok(())
}
