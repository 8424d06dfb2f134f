//! The study file: a base design, the dimensions that vary and their ranges, a sampling plan,
//! the fixed settings and the measures, read from TOML and validated (`docs/studies.md` has
//! the format with an example). Every design of a study is a pure function of this file: the
//! local runner, every Slurm array task and `collect` derive the same list.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::model::{Design, DesignParams, PARAM_NAMES};

use super::StudyError;
use super::sampling::SamplingPlan;

/// Studies larger than this need `force` (`--force` on the command line): at the paper's
/// resolution one design costs about a minute on two cores.
pub const MAX_DESIGNS_WITHOUT_FORCE: usize = 2000;

/// One varying dimension: a field of [`DesignParams`] by name and its closed range.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Dimension {
    /// The field's name ([`PARAM_NAMES`]).
    pub name: String,
    /// Its index in [`PARAM_NAMES`].
    pub index: usize,
    /// Least value.
    pub lo: f64,
    /// Largest value.
    pub hi: f64,
}

/// What is computed per design (besides whether it assembles).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Measure {
    /// W from the bottleneck search (always computed when ε follows from W).
    Wfs,
    /// The roadmap: ε, nodes, edges, the mode counts and the exact topology's.
    Roadmap,
    /// Workspace area of each working mode and of each output mode (workspace grid).
    WorkspaceArea,
    /// The best ceiling/floor pair of different output modes (Case 2's measure).
    CeilingFloor,
    /// The best perpendicular-ellipse pair (Case 1's measure).
    EllipsePair,
    /// A mode-switching plan between the study's task points (needs `[plan]`).
    Plan,
}

impl Measure {
    /// Every measure, in column order.
    pub const ALL: [Measure; 6] = [
        Measure::Wfs,
        Measure::Roadmap,
        Measure::WorkspaceArea,
        Measure::CeilingFloor,
        Measure::EllipsePair,
        Measure::Plan,
    ];
}

/// The settings every design of the study is computed with.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudySettings {
    /// A fixed ε for every design. Exclusive with `factor`.
    pub epsilon: Option<f64>,
    /// ε = factor · W / 2 with each design's own W (the default, 0.5, when neither is given).
    pub factor: Option<f64>,
    /// A fixed T; default: by the rule (2ε, or r(ε) with `paper_threshold`).
    pub threshold: Option<f64>,
    /// T = r(ε), the paper's rule, instead of 2ε.
    #[serde(default)]
    pub paper_threshold: bool,
    /// "charts" (closed form, the default) or "general" (coordinate slices).
    #[serde(default = "default_sampler")]
    pub sampler: String,
    /// Cells per angle of the exact-topology and workspace grids.
    #[serde(default = "default_topology_grid")]
    pub topology_grid: usize,
    /// Seed of the builds and plans.
    #[serde(default = "default_seed")]
    pub seed: u64,
}

fn default_sampler() -> String {
    "charts".to_owned()
}
fn default_topology_grid() -> usize {
    400
}
fn default_seed() -> u64 {
    1
}

impl Default for StudySettings {
    fn default() -> Self {
        Self {
            epsilon: None,
            factor: None,
            threshold: None,
            paper_threshold: false,
            sampler: default_sampler(),
            topology_grid: default_topology_grid(),
            seed: default_seed(),
        }
    }
}

/// A task point: a workspace point and a working mode ("++", "+-", "-+", "--": signs of
/// ACP and BDF).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskPoint {
    /// x of P, base frame.
    pub x: f64,
    /// y of P, base frame.
    pub y: f64,
    /// Working mode.
    pub mode: String,
}

impl TaskPoint {
    /// The working mode's signs.
    pub fn signs(&self) -> Option<[i8; 2]> {
        let s = |c: char| match c {
            '+' => Some(1),
            '-' => Some(-1),
            _ => None,
        };
        let mut chars = self.mode.chars();
        let (a, b) = (chars.next()?, chars.next()?);
        if chars.next().is_some() {
            return None;
        }
        Some([s(a)?, s(b)?])
    }
}

/// The plan measured per design.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskPlan {
    /// Start.
    pub start: TaskPoint,
    /// Goal.
    pub goal: TaskPoint,
}

/// The file as written (before validation).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StudyFile {
    study: StudyHeader,
    vary: toml::Table,
    sampling: SamplingPlan,
    #[serde(default)]
    settings: StudySettings,
    measures: MeasureList,
    plan: Option<TaskPlan>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StudyHeader {
    name: String,
    base: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MeasureList {
    compute: Vec<Measure>,
}

/// A validated study.
#[derive(Clone, Debug)]
pub struct Study {
    /// Its name (file names, job names).
    pub name: String,
    /// The base design (its dimensions that do not vary are every design's).
    pub base: Design,
    /// How `base` was given (a built-in name or a path as written).
    pub base_source: String,
    /// The varying dimensions, in the file's order.
    pub dimensions: Vec<Dimension>,
    /// The sampling plan.
    pub sampling: SamplingPlan,
    /// The fixed settings.
    pub settings: StudySettings,
    /// The measures, in [`Measure::ALL`] order, without repeats.
    pub measures: Vec<Measure>,
    /// The task points of the plan measure.
    pub plan: Option<TaskPlan>,
    /// The study file's text (copied into the output folder, so that `collect` and `status`
    /// see the study that was run).
    pub text: String,
}

/// One design of a study: its index in the study's order and its dimensions.
#[derive(Clone, Debug, PartialEq)]
pub struct StudyDesign {
    /// Index in the study's order (0-based).
    pub index: usize,
    /// Every dimension.
    pub params: DesignParams,
}

impl Study {
    /// Reads and validates a study file. A relative `base` path is taken relative to the
    /// study file's folder.
    pub fn load(path: &Path) -> Result<Self, StudyError> {
        let text = std::fs::read_to_string(path).map_err(|e| StudyError::Read {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        Self::from_toml_str(&text, path.parent().unwrap_or(Path::new(".")))
    }

    /// Parses and validates a study; `folder` resolves a relative base design path.
    pub fn from_toml_str(text: &str, folder: &Path) -> Result<Self, StudyError> {
        let file: StudyFile =
            toml::from_str(text).map_err(|e| StudyError::Parse(e.message().to_owned()))?;
        let name = file.study.name.trim().to_owned();
        if name.is_empty() || name.contains(['/', '\\']) {
            return Err(StudyError::Invalid(format!(
                "study name `{}` must be non-empty and without path separators",
                file.study.name
            )));
        }
        let base = load_base(&file.study.base, folder)?;
        let mut dimensions = Vec::new();
        for (key, value) in &file.vary {
            let index = PARAM_NAMES.iter().position(|n| n == key).ok_or_else(|| {
                StudyError::Invalid(format!(
                    "unknown dimension `{key}` in [vary] (the dimensions are {})",
                    PARAM_NAMES.join(", ")
                ))
            })?;
            let range = value
                .as_array()
                .filter(|a| a.len() == 2)
                .and_then(|a| Some([number(&a[0])?, number(&a[1])?]))
                .ok_or_else(|| {
                    StudyError::Invalid(format!(
                        "[vary] {key} must be a range [lo, hi] of two numbers, not {value}"
                    ))
                })?;
            let [lo, hi] = range;
            if !(lo.is_finite() && hi.is_finite()) || lo >= hi {
                return Err(StudyError::Invalid(format!(
                    "[vary] {key} = [{lo}, {hi}] is empty: the range needs finite lo < hi"
                )));
            }
            // A link length must be positive for every design of the range: a range that
            // reaches 0 makes part of the study impossible, which is an error of the file.
            if key.starts_with('l') && lo <= 0.0 {
                return Err(StudyError::Invalid(format!(
                    "[vary] {key} = [{lo}, {hi}]: the lower bound {lo} is not a length; link \
                     lengths must be positive over the whole range"
                )));
            }
            dimensions.push(Dimension {
                name: key.clone(),
                index,
                lo,
                hi,
            });
        }
        if dimensions.is_empty() {
            return Err(StudyError::Invalid(
                "[vary] names no dimension: a study varies at least one".to_owned(),
            ));
        }
        file.sampling.validate(dimensions.len())?;
        let settings = file.settings;
        validate_settings(&settings)?;
        let mut measures = file.measures.compute;
        measures.sort();
        measures.dedup();
        if measures.is_empty() {
            return Err(StudyError::Invalid(
                "[measures] compute is empty: name at least one measure".to_owned(),
            ));
        }
        if let Some(plan) = &file.plan {
            for (which, p) in [("start", &plan.start), ("goal", &plan.goal)] {
                if !(p.x.is_finite() && p.y.is_finite()) {
                    return Err(StudyError::Invalid(format!(
                        "[plan] {which} = ({}, {}) is not a finite point",
                        p.x, p.y
                    )));
                }
                if p.signs().is_none() {
                    return Err(StudyError::Invalid(format!(
                        "[plan] {which} mode `{}` is not one of ++, +-, -+, --",
                        p.mode
                    )));
                }
            }
        }
        if measures.contains(&Measure::Plan) && file.plan.is_none() {
            return Err(StudyError::Invalid(
                "the plan measure needs a [plan] table with start and goal task points".to_owned(),
            ));
        }
        Ok(Self {
            name,
            base,
            base_source: file.study.base,
            dimensions,
            sampling: file.sampling,
            settings,
            measures,
            plan: file.plan,
            text: text.to_owned(),
        })
    }

    /// How many designs the study has.
    pub fn len(&self) -> usize {
        self.sampling.count(self.dimensions.len())
    }

    /// Whether the study has no design (never, once validated).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Refuses a study of more than [`MAX_DESIGNS_WITHOUT_FORCE`] designs unless `force`.
    pub fn check_size(&self, force: bool) -> Result<(), StudyError> {
        let n = self.len();
        if n > MAX_DESIGNS_WITHOUT_FORCE && !force {
            return Err(StudyError::TooLarge {
                designs: n,
                limit: MAX_DESIGNS_WITHOUT_FORCE,
            });
        }
        Ok(())
    }

    /// The design at `index`.
    pub fn design(&self, index: usize) -> StudyDesign {
        let unit = self.sampling.point(index, self.dimensions.len());
        let mut values = self.base.params().to_array();
        for (d, u) in self.dimensions.iter().zip(unit) {
            values[d.index] = d.lo + (d.hi - d.lo) * u;
        }
        StudyDesign {
            index,
            params: DesignParams::from_array(values),
        }
    }

    /// Every design, in order.
    pub fn designs(&self) -> Vec<StudyDesign> {
        (0..self.len()).map(|i| self.design(i)).collect()
    }

    /// The key of a design's result: a hash of its dimensions, the settings, the measures and
    /// the task points (not the study's name or the design's index: the same design computed
    /// the same way has one result). Its hex form names the result file.
    pub fn result_key(&self, params: &DesignParams) -> u64 {
        let s = &self.settings;
        let opt = |v: Option<f64>| v.unwrap_or(f64::NAN);
        let mut numbers: Vec<f64> = params.to_array().to_vec();
        numbers.extend([
            opt(s.epsilon),
            opt(s.factor),
            opt(s.threshold),
            f64::from(u8::from(s.paper_threshold)),
            f64::from(u8::from(s.sampler == "general")),
            s.topology_grid as f64,
            s.seed as f64,
        ]);
        numbers.extend(self.measures.iter().map(|m| *m as u8 as f64));
        if let (Some(plan), true) = (&self.plan, self.measures.contains(&Measure::Plan)) {
            for p in [&plan.start, &plan.goal] {
                let [a, b] = p.signs().unwrap_or([0, 0]);
                numbers.extend([p.x, p.y, f64::from(a), f64::from(b)]);
            }
        }
        // The mass model and motor limits time the plan: a base design's [dynamics] table
        // is part of the key (its text's hash), absent tables add nothing.
        if let Some(t) = self.base.dynamics_table() {
            let text = t.to_string();
            let h = crate::store::key_of(
                &text.bytes().map(f64::from).collect::<Vec<_>>(),
                super::RESULT_VERSION,
            );
            numbers.push((h >> 11) as f64);
        }
        crate::store::key_of(&numbers, super::RESULT_VERSION)
    }
}

fn number(v: &toml::Value) -> Option<f64> {
    v.as_float().or_else(|| v.as_integer().map(|i| i as f64))
}

fn load_base(base: &str, folder: &Path) -> Result<Design, StudyError> {
    let path: PathBuf = folder.join(base);
    let design = if path.is_file() {
        Design::load(&path)
    } else {
        Design::from_file_or_builtin(base)
    };
    design.map_err(|e| StudyError::Invalid(format!("base design `{base}`: {e}")))
}

fn validate_settings(s: &StudySettings) -> Result<(), StudyError> {
    let bad = |m: String| Err(StudyError::Invalid(m));
    match (s.epsilon, s.factor) {
        (Some(_), Some(_)) => {
            return bad(
                "[settings] gives both epsilon and factor: ε is fixed or follows W, not both"
                    .into(),
            );
        }
        (Some(e), None) if !(e.is_finite() && e > 0.0) => {
            return bad(format!("[settings] epsilon = {e} must be finite and > 0"));
        }
        (None, Some(f)) if !(f.is_finite() && f > 0.0) => {
            return bad(format!("[settings] factor = {f} must be finite and > 0"));
        }
        _ => {}
    }
    if let Some(t) = s.threshold {
        if !(t.is_finite() && t >= 0.0) {
            return bad(format!("[settings] threshold = {t} must be finite and ≥ 0"));
        }
        if s.paper_threshold {
            return bad("[settings] gives both threshold and paper_threshold".into());
        }
    }
    if s.sampler != "charts" && s.sampler != "general" {
        return bad(format!(
            "[settings] sampler = `{}`: the samplers are `charts` and `general`",
            s.sampler
        ));
    }
    if !(16..=4000).contains(&s.topology_grid) {
        return bad(format!(
            "[settings] topology_grid = {} must lie in 16..=4000",
            s.topology_grid
        ));
    }
    Ok(())
}
