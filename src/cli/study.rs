//! `fivebar study …`: design studies (docs/studies.md). This file holds the subcommand list and
//! `run` and `task` (the local runner and one array task, the same loop over different
//! ranges); `study_status.rs`, `study_slurm.rs` and `study_plot.rs` hold the others.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use anyhow::{Context, Result};
use clap::{Args, Subcommand};

use fivebar::progress::Control;
use fivebar::study::runner::{prepare_folder, run_designs, task_range};
use fivebar::study::{RunProgress, RunSummary, Study};

use crate::print_json;

/// Arguments of `fivebar study`.
#[derive(Args)]
pub struct StudyArgs {
    /// What to do.
    #[command(subcommand)]
    pub command: StudyCommand,
}

/// The study subcommands.
#[derive(Subcommand)]
pub enum StudyCommand {
    /// Run every design of a study on this machine (all cores; resumes where it stopped).
    Run(RunArgs),
    /// Run one array task's designs (the unit of work of a cluster job array).
    Task(TaskArgs),
    /// How many designs of a study folder are done, failed, missing.
    Status(super::study_status::StatusArgs),
    /// Merge a study folder's results into DIR/study.csv and DIR/summary.json.
    Collect(super::study_status::CollectArgs),
    /// Write DIR/study.sbatch, a Slurm job array over the study (and submit it with --submit).
    Slurm(super::study_slurm::SlurmArgs),
    /// Plot two dimensions of a study folder, coloured by a measure, to a PNG.
    #[cfg(feature = "gui")]
    Plot(super::study_plot::PlotArgs),
}

/// Arguments of `fivebar study run`.
#[derive(Args)]
pub struct RunArgs {
    /// The study file (TOML; examples in assets/studies/).
    pub study: PathBuf,
    /// Output folder (created; one study per folder).
    #[arg(long)]
    pub out: PathBuf,
    /// Run a study of more than 2000 designs.
    #[arg(long)]
    pub force: bool,
}

/// Arguments of `fivebar study task`.
#[derive(Args)]
pub struct TaskArgs {
    /// The study file.
    pub study: PathBuf,
    /// Output folder (shared by all tasks).
    #[arg(long)]
    pub out: PathBuf,
    /// The task's index (Slurm: $SLURM_ARRAY_TASK_ID).
    #[arg(long)]
    pub index: usize,
    /// Designs per task: task i runs designs [i·chunk, (i+1)·chunk).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
    pub chunk: u64,
    /// Allow a study of more than 2000 designs.
    #[arg(long)]
    pub force: bool,
}

/// Runs the command.
pub fn run(args: &StudyArgs, json: bool) -> Result<()> {
    match &args.command {
        StudyCommand::Run(a) => {
            let study = load(&a.study, a.force)?;
            let range = 0..study.len();
            run_range(&study, a, range, json, "study")
        }
        StudyCommand::Task(a) => {
            let study = load(&a.study, a.force)?;
            let range = task_range(&study, a.index, a.chunk as usize);
            if range.is_empty() {
                anyhow::bail!(
                    "task {} of chunks of {} is past the study's {} designs",
                    a.index,
                    a.chunk,
                    study.len()
                );
            }
            let run = RunArgs {
                study: a.study.clone(),
                out: a.out.clone(),
                force: a.force,
            };
            run_range(&study, &run, range, json, &format!("task {}", a.index))
        }
        StudyCommand::Status(a) => super::study_status::status(a, json),
        StudyCommand::Collect(a) => super::study_status::collect(a, json),
        StudyCommand::Slurm(a) => super::study_slurm::run(a, json),
        #[cfg(feature = "gui")]
        StudyCommand::Plot(a) => super::study_plot::run(a, json),
    }
}

fn load(path: &std::path::Path, force: bool) -> Result<Study> {
    let study = Study::load(path)?;
    study.check_size(force)?;
    Ok(study)
}

fn run_range(
    study: &Study,
    a: &RunArgs,
    range: std::ops::Range<usize>,
    json: bool,
    label: &str,
) -> Result<()> {
    prepare_folder(study, &a.out)?;
    eprintln!(
        "{label}: {} — designs {}..{} of {}, measures {:?}, into {}",
        study.name,
        range.start,
        range.end,
        study.len(),
        study.measures,
        a.out.display()
    );
    let control = Control::default();
    let started = Instant::now();
    let first = AtomicBool::new(true);
    let bar = indicatif::ProgressBar::new(range.len() as u64);
    if !std::io::IsTerminal::is_terminal(&std::io::stderr()) {
        bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{msg}: [{bar:30}] {pos}/{len} designs ({elapsed}, eta {eta})",
        )
        .expect("a valid template")
        .progress_chars("#>-"),
    );
    bar.set_message(label.to_owned());
    let on_progress = |p: RunProgress| {
        if first.swap(false, Ordering::Relaxed) {
            // The stored designs: the rate (and ETA) counts only those computed now.
            bar.reset();
        }
        bar.set_position(p.done as u64);
        if bar.is_hidden() {
            eprintln!(
                "{label}: {}/{} designs ({} failed), {:.1} s",
                p.done,
                p.total,
                p.failed,
                started.elapsed().as_secs_f64()
            );
        }
    };
    let summary = run_designs(study, &a.out, range, &control, &on_progress)
        .with_context(|| format!("study {}", study.name))?;
    bar.finish_and_clear();
    print_summary(&summary, started.elapsed().as_secs_f64(), json)
}

fn print_summary(s: &RunSummary, seconds: f64, json: bool) -> Result<()> {
    if json {
        return print_json(s);
    }
    println!(
        "{} designs: {} computed now, {} already stored; {} with a failed stage{}; {:.1} s",
        s.designs,
        s.computed,
        s.already_done,
        s.failed,
        if s.cancelled { " (cancelled)" } else { "" },
        seconds
    );
    Ok(())
}
