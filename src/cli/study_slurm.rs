//! `fivebar study slurm STUDY --out DIR`: the job-array script, and its submission.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;
use serde::Serialize;

use fivebar::study::Study;
use fivebar::study::slurm::{SlurmOptions, submit, write_sbatch};

use crate::print_json;

/// Arguments of `fivebar study slurm`.
#[derive(Args)]
pub struct SlurmArgs {
    /// The study file.
    pub study: PathBuf,
    /// Output folder, on a file system every node sees.
    #[arg(long)]
    pub out: PathBuf,
    /// Partition (default: the cluster's).
    #[arg(long)]
    pub partition: Option<String>,
    /// Wall-time limit per array task (Slurm's format).
    #[arg(long, default_value = "01:00:00")]
    pub time: String,
    /// Cores per array task.
    #[arg(long, default_value_t = 1)]
    pub cpus: usize,
    /// Memory per array task (e.g. 4G; default: the cluster's).
    #[arg(long)]
    pub mem: Option<String>,
    /// Designs per array task.
    #[arg(long, default_value_t = 1)]
    pub chunk: usize,
    /// Submit with sbatch and print the job id.
    #[arg(long)]
    pub submit: bool,
    /// Allow a study of more than 2000 designs.
    #[arg(long)]
    pub force: bool,
}

#[derive(Serialize)]
struct SlurmReport {
    script: PathBuf,
    designs: usize,
    tasks: usize,
    job_id: Option<String>,
}

/// Runs the command.
pub fn run(a: &SlurmArgs, json: bool) -> Result<()> {
    let study = Study::load(&a.study)?;
    study.check_size(a.force)?;
    let options = SlurmOptions {
        partition: a.partition.clone(),
        time: a.time.clone(),
        cpus: a.cpus,
        memory: a.mem.clone(),
        chunk: a.chunk,
        executable: std::env::current_exe().context("the path of this fivebar executable")?,
    };
    let script = write_sbatch(&study, &a.out, &options)?;
    let job_id = if a.submit {
        Some(submit(&script)?)
    } else {
        None
    };
    let report = SlurmReport {
        script,
        designs: study.len(),
        tasks: options.tasks(&study),
        job_id,
    };
    if json {
        return print_json(&report);
    }
    println!(
        "wrote {} ({} designs in {} array tasks of {})",
        report.script.display(),
        report.designs,
        report.tasks,
        a.chunk
    );
    match &report.job_id {
        Some(id) => println!("submitted job {id}"),
        None => println!("submit it with: sbatch {}", report.script.display()),
    }
    Ok(())
}
