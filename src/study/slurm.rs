//! Running a study on a Slurm cluster as a job array: nothing here schedules anything.
//!
//! The unit of work is one command over an index, `fivebar study task STUDY --out DIR --index i
//! --chunk K`, which computes designs [i·K, (i+1)·K) into DIR exactly as the local runner does
//! (same files, same bytes). Any array scheduler runs it: Slurm through the script written
//! here (`$SLURM_ARRAY_TASK_ID`), HTCondor with `$(Process)`, a Kubernetes indexed job with
//! `$JOB_COMPLETION_INDEX` (`docs/studies.md`). DIR must be on a file system every node sees.

use std::path::{Path, PathBuf};

use serde::Serialize;

use super::StudyError;
use super::spec::Study;

/// The array job's settings.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SlurmOptions {
    /// Partition (`--partition`); the cluster's default when `None`.
    pub partition: Option<String>,
    /// Wall-time limit per array task (`--time`, Slurm's formats: "MM", "HH:MM:SS", "D-HH").
    pub time: String,
    /// Cores per task (`--cpus-per-task`; the task runs its designs on that many threads).
    pub cpus: usize,
    /// Memory per task (`--mem`, e.g. "4G"); the cluster's default when `None`.
    pub memory: Option<String>,
    /// Designs per array task.
    pub chunk: usize,
    /// The fivebar executable the tasks run (absolute; every node must see it).
    pub executable: PathBuf,
}

impl SlurmOptions {
    /// Rejects settings sbatch would refuse or misread.
    pub fn validate(&self) -> Result<(), StudyError> {
        let bad = |m: String| Err(StudyError::Invalid(m));
        if self.cpus == 0 || self.chunk == 0 {
            return bad("--cpus and --chunk must be ≥ 1".into());
        }
        let ok_time = !self.time.is_empty()
            && self
                .time
                .chars()
                .all(|c| c.is_ascii_digit() || c == ':' || c == '-');
        if !ok_time {
            return bad(format!(
                "--time `{}` is not a Slurm time (MM, HH:MM:SS, D-HH, …)",
                self.time
            ));
        }
        for v in [&self.partition, &self.memory].into_iter().flatten() {
            if v.is_empty()
                || !v
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || "_-.,".contains(c))
            {
                return bad(format!(
                    "`{v}` is not a partition or memory size sbatch accepts"
                ));
            }
        }
        if !self.executable.is_absolute() {
            return bad(format!(
                "the executable {} must be an absolute path",
                self.executable.display()
            ));
        }
        Ok(())
    }

    /// Array tasks needed for `study`.
    pub fn tasks(&self, study: &Study) -> usize {
        study.len().div_ceil(self.chunk)
    }
}

fn quote(p: &Path) -> String {
    format!("'{}'", p.display().to_string().replace('\'', "'\\''"))
}

/// The batch script of `study` into `dir` (absolute), one array task per chunk.
pub fn sbatch_script(study: &Study, dir: &Path, options: &SlurmOptions) -> String {
    let tasks = options.tasks(study);
    let mut s = String::from("#!/bin/bash\n");
    s.push_str(&format!("#SBATCH --job-name=fivebar-{}\n", study.name));
    s.push_str(&format!("#SBATCH --array=0-{}\n", tasks.saturating_sub(1)));
    s.push_str("#SBATCH --ntasks=1\n");
    s.push_str(&format!("#SBATCH --cpus-per-task={}\n", options.cpus));
    s.push_str(&format!("#SBATCH --time={}\n", options.time));
    if let Some(p) = &options.partition {
        s.push_str(&format!("#SBATCH --partition={p}\n"));
    }
    if let Some(m) = &options.memory {
        s.push_str(&format!("#SBATCH --mem={m}\n"));
    }
    s.push_str(&format!(
        "#SBATCH --output={}/logs/%A_%a.out\n",
        dir.display()
    ));
    s.push_str(&format!(
        "# {} designs, {} per task. Written by `fivebar study slurm`; each task is the unit of\n\
         # work of docs/studies.md and writes DIR/results/<key>.json as the local runner does.\n",
        study.len(),
        options.chunk
    ));
    s.push_str("set -euo pipefail\n");
    s.push_str(&format!(
        "exec {} --threads {} study task {} --out {} --index \"$SLURM_ARRAY_TASK_ID\" --chunk {}\n",
        quote(&options.executable),
        options.cpus,
        quote(&dir.join(super::runner::STUDY_FILE)),
        quote(dir),
        options.chunk
    ));
    s
}

/// Writes `DIR/study.sbatch` (and prepares the folder, `logs/` included); returns its path.
pub fn write_sbatch(
    study: &Study,
    dir: &Path,
    options: &SlurmOptions,
) -> Result<PathBuf, StudyError> {
    options.validate()?;
    let dir = std::path::absolute(dir).map_err(|e| StudyError::Io {
        path: dir.to_path_buf(),
        message: e.to_string(),
    })?;
    super::runner::prepare_folder(study, &dir)?;
    let logs = dir.join("logs");
    std::fs::create_dir_all(&logs).map_err(|e| StudyError::Io {
        path: logs.clone(),
        message: e.to_string(),
    })?;
    let path = dir.join("study.sbatch");
    crate::store::write_atomically(&path, sbatch_script(study, &dir, options).as_bytes()).map_err(
        |e| StudyError::Io {
            path: path.clone(),
            message: e.to_string(),
        },
    )?;
    Ok(path)
}

/// Submits a batch script with `sbatch --parsable`; returns the job id.
pub fn submit(script: &Path) -> Result<String, StudyError> {
    let out = std::process::Command::new("sbatch")
        .arg("--parsable")
        .arg(script)
        .output()
        .map_err(|e| StudyError::Scheduler(format!("cannot run sbatch: {e}")))?;
    if !out.status.success() {
        return Err(StudyError::Scheduler(format!(
            "sbatch failed ({}): {}",
            out.status,
            String::from_utf8_lossy(&out.stderr).trim()
        )));
    }
    let text = String::from_utf8_lossy(&out.stdout);
    let id = text.trim().split(';').next().unwrap_or("").to_owned();
    if id.is_empty() || !id.chars().all(|c| c.is_ascii_digit()) {
        return Err(StudyError::Scheduler(format!(
            "sbatch printed no job id: `{}`",
            text.trim()
        )));
    }
    Ok(id)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn study() -> Study {
        Study::from_toml_str(
            r#"
[study]
name = "t"
base = "case1"
[vary]
l1 = [0.9, 1.1]
[sampling]
plan = "grid"
points = 5
[measures]
compute = ["workspace_area"]
"#,
            Path::new("."),
        )
        .unwrap()
    }

    #[test]
    fn the_script_runs_one_task_per_chunk() {
        let o = SlurmOptions {
            partition: Some("short".into()),
            time: "00:30:00".into(),
            cpus: 4,
            memory: None,
            chunk: 2,
            executable: PathBuf::from("/opt/fivebar"),
        };
        let s = sbatch_script(&study(), Path::new("/data/out"), &o);
        assert!(s.contains("#SBATCH --array=0-2\n"), "{s}");
        assert!(s.contains("#SBATCH --partition=short\n"));
        assert!(s.contains("#SBATCH --cpus-per-task=4\n"));
        assert!(s.contains(
            "exec '/opt/fivebar' --threads 4 study task '/data/out/study.toml' --out '/data/out' \
             --index \"$SLURM_ARRAY_TASK_ID\" --chunk 2"
        ));
    }

    #[test]
    fn bad_options_are_refused() {
        let ok = SlurmOptions {
            partition: None,
            time: "10".into(),
            cpus: 1,
            memory: None,
            chunk: 1,
            executable: PathBuf::from("/x"),
        };
        assert!(ok.validate().is_ok());
        for bad in [
            SlurmOptions {
                time: "ten".into(),
                ..ok.clone()
            },
            SlurmOptions {
                chunk: 0,
                ..ok.clone()
            },
            SlurmOptions {
                partition: Some("a b".into()),
                ..ok.clone()
            },
            SlurmOptions {
                executable: PathBuf::from("fivebar"),
                ..ok.clone()
            },
        ] {
            assert!(bad.validate().is_err(), "{bad:?}");
        }
    }
}
