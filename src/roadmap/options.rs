//! What a roadmap build can be asked for and how it fails: [`BuildOptions`] (ε or its factor
//! on W, the threshold T, the sampler, the chord filter, the bottleneck search's stop rule,
//! threads) with their defaults and validation, and [`BuildError`]. Used by the build, the
//! cache keys and re-pruning ([`super::roadmap::Roadmap::with_threshold`]).

use serde::Serialize;

use crate::manifold::wfs::{WfsOptions, WfsStop};
use crate::nag::Parallelism;

/// Default factor on ε = factor · W / 2. The paper's 2ε = W (factor 1) makes r(ε) ≈ 5.24 ε ≈
/// 2.6 W, longer than the shortest bottleneck 2W, so chords can span it and T = r(ε) is a kerf
/// wide enough to cut the sheets of C ∖ I apart (Case 2: 4 input modes instead of 2). With
/// factor 1/2, r(ε) ≈ 1.31 W < 2W: no edge is long enough to span the narrowest bottleneck,
/// and at T = r(ε) both paper designs keep their exact input and output modes
/// (docs/roadmap.md has the table).
pub const DEFAULT_EPSILON_FACTOR: f64 = 0.5;
/// Components with fewer than this fraction of the nodes are fragments, not modes (1 %, the
/// same fraction the exact topology uses for its cells' areas).
pub const DEFAULT_MIN_MODE_FRACTION: f64 = 0.01;
/// Seed of every random choice of a build (monodromy, solver set-up).
pub const DEFAULT_SEED: u64 = 1;
/// Spacing of the sample of I for the accelerated clearance brackets, as a fraction of ε.
pub const DEFAULT_ACCEL_SPACING: f64 = 0.02;

/// How the threshold T follows from ε when no T is given.
///
/// The default is [`ThresholdRule::TwiceEpsilon`], a departure from the paper's T = r(ε)
/// (docs/roadmap.md, "The default T"): r(ε) ≈ 5.24 ε is a property of the sample (the edge
/// length that makes the radius graph connected), not a clearance a designer needs, and at
/// ε = W/4 it is 1.31 W (Case 1: 0.324), wider than the paper's own Case 1 goal lies from I
/// (0.168), so the paper's case cannot be planned keeping it. T = 2ε is the narrowest kerf
/// the sample resolves (two sample radii: every point of C farther than T + ε from I has a
/// node within ε that keeps T), and at it every build of both designs matches the exact
/// topology mode for mode (docs/roadmap.md's table at T ≈ 0.12–0.13).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub enum ThresholdRule {
    /// T = 2ε.
    #[default]
    TwiceEpsilon,
    /// T = r(ε), the paper's choice (`--paper-threshold`), for comparison.
    Radius,
}

impl ThresholdRule {
    /// T for a sample of resolution `epsilon`.
    pub fn threshold(self, epsilon: f64) -> f64 {
        match self {
            Self::TwiceEpsilon => 2.0 * epsilon,
            Self::Radius => super::graph::radius_for_epsilon(epsilon),
        }
    }

    /// The rule as a number in cache keys.
    pub fn key(self) -> f64 {
        match self {
            Self::TwiceEpsilon => 0.0,
            Self::Radius => 1.0,
        }
    }
}

/// Build settings.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct BuildOptions {
    /// ε; `None` derives it from the wfs estimate as `factor · W / 2`.
    pub epsilon: Option<f64>,
    /// Factor on ε = factor · W / 2 ([`DEFAULT_EPSILON_FACTOR`]).
    pub factor: f64,
    /// Pruning threshold T; `None` derives it from ε by `threshold_rule`.
    pub threshold: Option<f64>,
    /// How T follows from ε when `threshold` is `None` ([`ThresholdRule::TwiceEpsilon`] by
    /// default; [`ThresholdRule::Radius`] is the paper's T = r(ε)).
    pub threshold_rule: ThresholdRule,
    /// Components smaller than this fraction of the nodes are listed but not counted as modes.
    pub min_mode_fraction: f64,
    /// Seed.
    pub seed: u64,
    /// Spacing of the sample of I for the accelerated clearance brackets, as a fraction of ε
    /// (0 disables them: only node bounds, then exact solves).
    pub accel_spacing: f64,
    /// Sample C with the general coordinate-slice sampler (parameter homotopies) instead of
    /// the closed-form charts.
    pub general_sampler: bool,
    /// Keep only the chords that follow C (tube and sign tests, [`super::chord_filter`]). `false`
    /// is the paper's plain radius graph, for comparison: its chords can join sheets of C
    /// through ambient space and merge input modes.
    pub follow_c: bool,
    /// When the bottleneck search for W stops ([`WfsStop::FIVEBAR`] by default: when the
    /// fibre is complete; [`WfsStop::SATURATED`], the wait for saturation, and
    /// [`WfsStop::PAPER`], the paper's early stop, for comparison).
    pub wfs_stop: WfsStop,
    /// Threads the build may use ([`Parallelism::install`] around every stage). Not part of
    /// the cache key: the roadmap is the same on any number of threads (tested).
    #[serde(skip)]
    pub parallelism: Parallelism,
}

impl Default for BuildOptions {
    fn default() -> Self {
        Self {
            epsilon: None,
            factor: DEFAULT_EPSILON_FACTOR,
            threshold: None,
            threshold_rule: ThresholdRule::default(),
            min_mode_fraction: DEFAULT_MIN_MODE_FRACTION,
            seed: DEFAULT_SEED,
            accel_spacing: DEFAULT_ACCEL_SPACING,
            general_sampler: false,
            follow_c: true,
            wfs_stop: WfsStop::FIVEBAR,
            parallelism: Parallelism::Rayon,
        }
    }
}

impl BuildOptions {
    /// Rejects options no build can use: ε or T that are not finite (ε must be > 0, T ≥ 0), a
    /// factor ≤ 0, a mode fraction outside [0, 1), a negative accelerator spacing, a pool of
    /// no threads.
    pub fn validate(&self) -> Result<(), BuildError> {
        let bad = |what: String| Err(BuildError::InvalidOption(what));
        if let Some(e) = self.epsilon
            && !(e.is_finite() && e > 0.0)
        {
            return bad(format!("ε must be a positive number, got {e}"));
        }
        if !(self.factor.is_finite() && self.factor > 0.0) {
            return bad(format!(
                "the ε factor must be positive, got {}",
                self.factor
            ));
        }
        if let Some(t) = self.threshold
            && !(t.is_finite() && t >= 0.0)
        {
            return bad(format!("the threshold T must be a number ≥ 0, got {t}"));
        }
        if !(self.min_mode_fraction.is_finite() && (0.0..1.0).contains(&self.min_mode_fraction)) {
            return bad(format!(
                "the least mode fraction must be in [0, 1), got {}",
                self.min_mode_fraction
            ));
        }
        if !(self.accel_spacing.is_finite() && self.accel_spacing >= 0.0) {
            return bad(format!(
                "the accelerator spacing must be ≥ 0, got {}",
                self.accel_spacing
            ));
        }
        if self.parallelism == Parallelism::Threads(0) {
            return bad("a dedicated thread pool needs at least one thread, got 0".into());
        }
        Ok(())
    }
}

/// Why a build failed.
#[derive(Debug, thiserror::Error)]
pub enum BuildError {
    /// No geometric bottleneck, so no ε.
    #[error("no geometric bottleneck was found, so W and ε are undefined; give ε explicitly")]
    NoBottleneck,
    /// The homotopy set-up of the clearance solvers failed.
    #[error(transparent)]
    Critical(#[from] crate::nag::critical::CriticalError),
    /// The bottleneck search for W failed.
    #[error(transparent)]
    Wfs(#[from] crate::manifold::wfs::WfsError),
    /// Sampling was refused.
    #[error(transparent)]
    Sample(#[from] crate::manifold::sample::SampleError),
    /// The user cancelled.
    #[error("the roadmap build was cancelled")]
    Cancelled,
    /// An option out of range ([`BuildOptions::validate`]).
    #[error("invalid roadmap option: {0}")]
    InvalidOption(String),
}

impl BuildOptions {
    /// T for a sample of resolution `epsilon`: the given threshold, else the rule's.
    pub fn threshold_for(&self, epsilon: f64) -> f64 {
        self.threshold
            .unwrap_or_else(|| self.threshold_rule.threshold(epsilon))
    }

    /// The bottleneck search these options ask for (the build's seed, stop rule and threads).
    pub fn wfs_options(&self) -> WfsOptions {
        WfsOptions {
            seed: self.seed,
            stop: self.wfs_stop,
            parallelism: self.parallelism,
            ..WfsOptions::default()
        }
    }
}
