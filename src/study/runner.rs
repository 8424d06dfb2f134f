//! Running a study into its output folder, and reading the folder back.
//!
//! The folder is the whole state (`docs/studies.md`):
//! - `study.toml`: the study file as run (written once; a folder holds one study);
//! - `results/<key>.json`: one [`DesignResult`] per design, named by its result key, written
//!   atomically, so an interrupted study resumes where it stopped and a rerun computes nothing;
//! - `times/<key>.json`: the stage times of that design (kept apart: they differ between
//!   runs, the results do not).
//!
//! The local runner and a Slurm array task are the same loop over different index ranges
//! ([`run_designs`]); the designs of a range run in parallel on rayon's pool, each build using
//! the pool too. A result depends only on the design and the settings, never on the thread
//! count or the order (a test compares files from 1 and 2 threads).

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;
use serde::Serialize;

use crate::progress::Control;

use super::StudyError;
use super::measures::{COLUMNS, DesignResult, measure_design};
use super::spec::Study;

/// The study file's name inside the output folder.
pub const STUDY_FILE: &str = "study.toml";

/// Where a design's result goes.
pub fn result_path(dir: &Path, key: u64) -> PathBuf {
    dir.join("results").join(format!("{key:016x}.json"))
}

fn times_path(dir: &Path, key: u64) -> PathBuf {
    dir.join("times").join(format!("{key:016x}.json"))
}

/// Prepares `dir` for `study`: creates it and its subfolders and writes `study.toml`, or checks
/// that the one there is the same study.
pub fn prepare_folder(study: &Study, dir: &Path) -> Result<(), StudyError> {
    let io = |e: std::io::Error, p: &Path| StudyError::Io {
        path: p.to_path_buf(),
        message: e.to_string(),
    };
    for sub in ["results", "times"] {
        let p = dir.join(sub);
        std::fs::create_dir_all(&p).map_err(|e| io(e, &p))?;
    }
    let file = dir.join(STUDY_FILE);
    match std::fs::read_to_string(&file) {
        Ok(text) if text == study.text => Ok(()),
        Ok(_) => Err(StudyError::OtherStudy(dir.to_path_buf())),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            crate::store::write_atomically(&file, study.text.as_bytes()).map_err(|e| io(e, &file))
        }
        Err(e) => Err(io(e, &file)),
    }
}

/// The study an output folder holds (its `study.toml`).
pub fn load_folder(dir: &Path) -> Result<Study, StudyError> {
    let file = dir.join(STUDY_FILE);
    if !file.is_file() {
        return Err(StudyError::NotAStudyFolder(dir.to_path_buf()));
    }
    Study::load(&file)
}

/// A design's stored result, if there is a readable one with the right key (a damaged file
/// counts as missing and is computed again).
pub fn stored_result(dir: &Path, key: u64) -> Option<DesignResult> {
    let text = std::fs::read(result_path(dir, key)).ok()?;
    let r: DesignResult = serde_json::from_slice(&text).ok()?;
    (r.key == format!("{key:016x}")).then_some(r)
}

/// Progress of a run, as reported after each design.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct RunProgress {
    /// Designs of the range finished so far (computed now or found stored).
    pub done: usize,
    /// Designs in the range.
    pub total: usize,
    /// Of `done`, those with at least one failed stage.
    pub failed: usize,
}

/// What a run did.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct RunSummary {
    /// Designs in the range.
    pub designs: usize,
    /// Found already stored (not computed again).
    pub already_done: usize,
    /// Computed now.
    pub computed: usize,
    /// Of all in the range, those whose result records a failed stage.
    pub failed: usize,
    /// Whether the run was cancelled (the designs not finished have no file).
    pub cancelled: bool,
}

/// Runs the designs `range` of `study` into `dir` (prepared by [`prepare_folder`]), skipping
/// those already stored; `on_progress` is called after each design (from worker threads).
pub fn run_designs(
    study: &Study,
    dir: &Path,
    range: std::ops::Range<usize>,
    control: &Control,
    on_progress: &(dyn Fn(RunProgress) + Sync),
) -> Result<RunSummary, StudyError> {
    let range = range.start.min(study.len())..range.end.min(study.len());
    let total = range.len();
    let done = AtomicUsize::new(0);
    let failed = AtomicUsize::new(0);
    let computed = AtomicUsize::new(0);
    let mut pending = Vec::new();
    for index in range {
        let design = study.design(index);
        let key = study.result_key(&design.params);
        match stored_result(dir, key) {
            Some(r) => {
                done.fetch_add(1, Ordering::Relaxed);
                if !r.errors.is_empty() {
                    failed.fetch_add(1, Ordering::Relaxed);
                }
            }
            None => pending.push((design, key)),
        }
    }
    let already_done = done.load(Ordering::Relaxed);
    on_progress(RunProgress {
        done: already_done,
        total,
        failed: failed.load(Ordering::Relaxed),
    });
    let write_error: std::sync::Mutex<Option<StudyError>> = std::sync::Mutex::new(None);
    pending.par_iter().for_each(|(design, key)| {
        if control.cancelled() {
            return;
        }
        let Some((result, times)) = measure_design(study, &design.params, control) else {
            return;
        };
        let write = |path: PathBuf, bytes: Vec<u8>| {
            crate::store::write_atomically(&path, &bytes).map_err(|e| StudyError::Io {
                path,
                message: e.to_string(),
            })
        };
        // Times first: a result file is the mark of a finished design.
        let written = serde_json::to_vec_pretty(&times)
            .map_err(|e| StudyError::Invalid(e.to_string()))
            .and_then(|b| write(times_path(dir, *key), b))
            .and_then(|()| {
                serde_json::to_vec_pretty(&result)
                    .map_err(|e| StudyError::Invalid(e.to_string()))
                    .and_then(|b| write(result_path(dir, *key), b))
            });
        if let Err(e) = written {
            write_error.lock().expect("lock").get_or_insert(e);
            control.cancel();
            return;
        }
        computed.fetch_add(1, Ordering::Relaxed);
        if !result.errors.is_empty() {
            failed.fetch_add(1, Ordering::Relaxed);
        }
        on_progress(RunProgress {
            done: done.fetch_add(1, Ordering::Relaxed) + 1,
            total,
            failed: failed.load(Ordering::Relaxed),
        });
    });
    if let Some(e) = write_error.into_inner().expect("lock") {
        return Err(e);
    }
    let computed = computed.load(Ordering::Relaxed);
    Ok(RunSummary {
        designs: total,
        already_done,
        computed,
        failed: failed.load(Ordering::Relaxed),
        cancelled: already_done + computed < total,
    })
}

/// The designs array task `index` of chunks of `chunk` designs runs.
pub fn task_range(study: &Study, index: usize, chunk: usize) -> std::ops::Range<usize> {
    let n = study.len();
    let start = index.saturating_mul(chunk).min(n);
    start..start.saturating_add(chunk).min(n)
}

/// How far a study folder is.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct StudyStatus {
    /// The study's name.
    pub study: String,
    /// Designs in the study.
    pub designs: usize,
    /// With a stored result.
    pub done: usize,
    /// Of those, with a failed stage.
    pub failed: usize,
    /// Without a result yet.
    pub missing: usize,
    /// Indices of the first missing designs (at most 20).
    pub first_missing: Vec<usize>,
}

/// The status of the study in `dir`.
pub fn status(dir: &Path) -> Result<StudyStatus, StudyError> {
    let study = load_folder(dir)?;
    Ok(read_results(&study, dir).1)
}

/// The stored results of `study` in `dir` in study order, with their indices, and the status
/// they make: each result file read once, for `status` and `collect` alike.
fn read_results(study: &Study, dir: &Path) -> (Vec<(usize, DesignResult)>, StudyStatus) {
    let (mut results, mut failed, mut first_missing) = (Vec::new(), 0, Vec::new());
    for index in 0..study.len() {
        let key = study.result_key(&study.design(index).params);
        match stored_result(dir, key) {
            Some(r) => {
                failed += usize::from(!r.errors.is_empty());
                results.push((index, r));
            }
            None if first_missing.len() < 20 => first_missing.push(index),
            None => {}
        }
    }
    let status = StudyStatus {
        study: study.name.clone(),
        designs: study.len(),
        done: results.len(),
        failed,
        missing: study.len() - results.len(),
        first_missing,
    };
    (results, status)
}

/// Least, median and largest of one column over the designs that have it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ColumnSummary {
    /// The column.
    pub column: String,
    /// Designs with a value.
    pub count: usize,
    /// Least value.
    pub min: f64,
    /// Median.
    pub median: f64,
    /// Largest value.
    pub max: f64,
}

/// The merged results of a study folder.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Collected {
    /// How far the study is.
    pub status: StudyStatus,
    /// Every varying dimension's name (the plot's axes).
    pub dimensions: Vec<String>,
    /// Summary of each numeric column.
    pub columns: Vec<ColumnSummary>,
    /// Sum of the stored designs' wall times, seconds (from `times/`).
    pub total_time_s: f64,
    /// The table: one row per stored design in study order (CSV text, header first).
    #[serde(skip)]
    pub csv: String,
    /// The stored results in study order, with their indices.
    #[serde(skip)]
    pub results: Vec<(usize, DesignResult)>,
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_owned()
    }
}

/// Reads every stored result of the study in `dir` into one table.
pub fn collect(dir: &Path) -> Result<Collected, StudyError> {
    let study = load_folder(dir)?;
    let (results, status) = read_results(&study, dir);
    let total_time_s: f64 = results
        .iter()
        .filter_map(|(_, r)| {
            let key = u64::from_str_radix(&r.key, 16).ok()?;
            let bytes = std::fs::read(times_path(dir, key)).ok()?;
            serde_json::from_slice::<super::measures::DesignTimes>(&bytes).ok()
        })
        .map(|t| t.total_ms / 1e3)
        .sum();
    let mut header: Vec<String> = vec!["index".into(), "key".into()];
    header.extend(crate::model::PARAM_NAMES.iter().map(|s| (*s).to_owned()));
    header.extend(COLUMNS.iter().map(|s| (*s).to_owned()));
    header.push("first_error".into());
    let mut csv = header.join(",");
    csv.push('\n');
    for (index, r) in &results {
        let mut row = vec![index.to_string(), r.key.clone()];
        for name in crate::model::PARAM_NAMES.iter().chain(COLUMNS.iter()) {
            row.push(r.column(name).map_or_else(String::new, |v| format!("{v}")));
        }
        row.push(r.errors.first().map_or_else(String::new, |e| {
            csv_field(&format!("{}: {}", e.stage, e.message))
        }));
        csv.push_str(&row.join(","));
        csv.push('\n');
    }
    let columns = COLUMNS
        .iter()
        .filter_map(|name| {
            let mut v: Vec<f64> = results
                .iter()
                .filter_map(|(_, r)| r.column(name))
                .filter(|v| v.is_finite())
                .collect();
            if v.is_empty() {
                return None;
            }
            v.sort_by(f64::total_cmp);
            Some(ColumnSummary {
                column: (*name).to_owned(),
                count: v.len(),
                min: v[0],
                median: v[v.len() / 2],
                max: v[v.len() - 1],
            })
        })
        .collect();
    Ok(Collected {
        status,
        dimensions: study.dimensions.iter().map(|d| d.name.clone()).collect(),
        columns,
        total_time_s,
        csv,
        results,
    })
}
