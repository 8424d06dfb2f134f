//! `fivebar study status DIR` and `fivebar study collect DIR`.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;

use crate::print_json;

/// Arguments of `fivebar study status`.
#[derive(Args)]
pub struct StatusArgs {
    /// The study's output folder.
    pub dir: PathBuf,
}

/// Arguments of `fivebar study collect`.
#[derive(Args)]
pub struct CollectArgs {
    /// The study's output folder.
    pub dir: PathBuf,
}

/// `study status`.
pub fn status(a: &StatusArgs, json: bool) -> Result<()> {
    let s = fivebar::study::runner::status(&a.dir)?;
    if json {
        return print_json(&s);
    }
    println!(
        "{}: {} designs — {} done ({} with a failed stage), {} missing{}",
        s.study,
        s.designs,
        s.done,
        s.failed,
        s.missing,
        if s.first_missing.is_empty() {
            String::new()
        } else {
            format!(" (first: {:?})", s.first_missing)
        }
    );
    Ok(())
}

/// `study collect`: writes DIR/study.csv and DIR/summary.json.
pub fn collect(a: &CollectArgs, json: bool) -> Result<()> {
    let c = fivebar::study::runner::collect(&a.dir)?;
    let csv = a.dir.join("study.csv");
    std::fs::write(&csv, &c.csv).with_context(|| format!("cannot write {}", csv.display()))?;
    let summary = a.dir.join("summary.json");
    std::fs::write(&summary, serde_json::to_string_pretty(&c)?)
        .with_context(|| format!("cannot write {}", summary.display()))?;
    if json {
        return print_json(&c);
    }
    println!(
        "{}: {} of {} designs in {} ({} with a failed stage, {} missing); {:.1} s of design time",
        c.status.study,
        c.status.done,
        c.status.designs,
        csv.display(),
        c.status.failed,
        c.status.missing,
        c.total_time_s
    );
    for col in &c.columns {
        println!(
            "  {:<26} {:>5} designs  min {:<12.6} median {:<12.6} max {:.6}",
            col.column, col.count, col.min, col.median, col.max
        );
    }
    Ok(())
}
