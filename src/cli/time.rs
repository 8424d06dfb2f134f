//! `fivebar time DESIGN --start … --goal …`: plan as `fivebar plan` does, smooth the path to
//! C² in the inputs (clearance re-checked exactly when avoiding), time it under the motors'
//! limits (TOPP-RA, rest to rest) and print the switch time and peak torques; `--out` writes
//! the trajectory at the control rate as CSV. The motor flags shared with `plan --timed`.

use anyhow::{Context, Result};
use clap::Args;
use serde::Serialize;

use fivebar::dynamics::topp::{Discretization, TimingOptions, samples_to_csv};
use fivebar::dynamics::{Dynamics, MassModel};
use fivebar::model::Design;
use fivebar::roadmap::shorten::Shortener;
use fivebar::roadmap::timing::{TimedPlan, time_path};

/// Motor limits and the timing grid; each flag overrides the design's `[dynamics]` table
/// (or its defaults, docs/dynamics.md).
#[derive(Args, Clone, Debug, Default)]
pub struct MotorArgs {
    /// Motor speed limit, rad/s (both motors).
    #[arg(long, value_name = "RAD_PER_S", allow_hyphen_values = true)]
    pub max_speed: Option<f64>,
    /// Motor acceleration limit, rad/s² (both motors).
    #[arg(long, value_name = "RAD_PER_S2", allow_hyphen_values = true)]
    pub max_acceleration: Option<f64>,
    /// Motor torque limit, N·m (both motors).
    #[arg(long, value_name = "NM", allow_hyphen_values = true)]
    pub max_torque: Option<f64>,
    /// End-effector speed limit, m/s.
    #[arg(long, value_name = "M_PER_S", allow_hyphen_values = true)]
    pub max_ee_speed: Option<f64>,
    /// Grid points of the time parametrization.
    #[arg(long, default_value_t = fivebar::dynamics::topp::DEFAULT_GRID_POINTS)]
    pub grid: usize,
    /// Rate of the sampled trajectory, Hz.
    #[arg(long, default_value_t = fivebar::dynamics::topp::DEFAULT_RATE_HZ, allow_hyphen_values = true)]
    pub rate: f64,
    /// Impose the limits at each stage's first grid point only (toppra's collocation), for
    /// comparison; the default imposes them at both ends of every stage.
    #[arg(long)]
    pub collocation: bool,
}

impl MotorArgs {
    /// No overrides, the default grid and rate (what `demo` and the studies time with).
    pub fn defaults() -> Self {
        Self {
            grid: fivebar::dynamics::topp::DEFAULT_GRID_POINTS,
            rate: fivebar::dynamics::topp::DEFAULT_RATE_HZ,
            ..Self::default()
        }
    }

    /// The design's dynamics with these overrides, and the timing options.
    pub fn resolve(&self, design: &Design) -> Result<(Dynamics, TimingOptions)> {
        let mut model = MassModel::of_design(design)
            .with_context(|| format!("the [dynamics] table of {}", design.name()))?;
        let l = &mut model.limits;
        if let Some(v) = self.max_speed {
            l.max_speed = [v; 2];
        }
        if let Some(v) = self.max_acceleration {
            l.max_acceleration = [v; 2];
        }
        if let Some(v) = self.max_torque {
            l.max_torque = [v; 2];
        }
        if let Some(v) = self.max_ee_speed {
            l.max_end_effector_speed = Some(v);
        }
        l.validate().context("motor limits")?;
        let options = TimingOptions {
            grid_points: self.grid,
            rate_hz: self.rate,
            discretization: if self.collocation {
                Discretization::Collocation
            } else {
                Discretization::Interpolation
            },
        };
        options.validate()?;
        Ok((Dynamics::new(design, model), options))
    }
}

/// Smooths and times `path` (a planned path on C) with `checker` re-checking its clearance.
pub fn time_plan(
    design: &Design,
    path: &[[f64; 6]],
    checker: Option<&Shortener>,
    motors: &MotorArgs,
) -> Result<TimedPlan> {
    let (dynamics, options) = motors.resolve(design)?;
    let limits = dynamics.model().limits;
    Ok(time_path(&dynamics, path, &limits, &options, checker)?)
}

/// The timing lines of `plan --timed` and `time`.
pub fn print_timing(t: &TimedPlan) {
    let s = &t.smoothing;
    println!(
        "switch time {:.4} s (rest to rest, {} grid points, {:?}); peak torques {:.3} / {:.3} N·m \
         (limit {:.3} / {:.3}); peak use of the limits on the grid: speed {:.0} %, acceleration \
         {:.0} %, torque {:.0} %; between grid points torque reaches {:.1} % of its limit; a limit \
         active on {:.0} % of the stages",
        t.duration_s,
        t.options.grid_points,
        t.options.discretization,
        t.peak_torque[0],
        t.peak_torque[1],
        t.model.limits.max_torque[0],
        t.model.limits.max_torque[1],
        100.0 * t.peak_ratio_on_grid.speed,
        100.0 * t.peak_ratio_on_grid.acceleration,
        100.0 * t.peak_ratio_on_grid.torque,
        100.0 * t.peak_torque_ratio_sampled,
        100.0 * t.active_fraction
    );
    println!(
        "smoothed to C² in the inputs: length {:.6} → {:.6} ({:+.4} %), {} knots, branch {:+}; \
         clearance of the smoothed curve {} ({} segments, {} failed paths); smoothing {:.2} ms, \
         timing {:.2} ms, check {:.0} ms",
        s.length_shortened,
        s.length_smoothed,
        100.0 * s.length_change,
        s.knots,
        s.branch,
        // a lower bound, rounded down
        s.min_clearance
            .map_or("not checked (no threshold)".to_string(), |m| {
                format!("≥ {:.4} (exact)", (m * 1e4).floor() / 1e4)
            }),
        s.segments_checked,
        s.failed_paths,
        s.smooth_ms,
        t.timing_ms,
        s.check_ms
    );
}

/// Arguments of `fivebar time`.
#[derive(Args)]
pub struct TimeArgs {
    /// Design file (TOML) or built-in name (case1, case2).
    pub design: String,
    #[command(flatten)]
    pub endpoints: super::args::EndpointArgs,
    /// Plan on the whole radius graph, without input-singularity avoidance.
    #[arg(long)]
    pub no_avoid: bool,
    /// Write the timed trajectory at the control rate as CSV (t, φ, ψ, φ̇, ψ̇, φ̈, ψ̈, τ_φ,
    /// τ_ψ, x, y, working mode).
    #[arg(long, value_name = "FILE.csv")]
    pub out: Option<std::path::PathBuf>,
    #[command(flatten)]
    pub motors: MotorArgs,
    #[command(flatten)]
    pub roadmap: super::args::RoadmapArgs,
}

/// `time --json`.
#[derive(Serialize)]
struct TimeOut<'a> {
    avoid: bool,
    path_length: f64,
    path_length_graph: f64,
    output_crossings: &'a fivebar::roadmap::crossings::OutputCrossings,
    #[serde(flatten)]
    timing: &'a TimedPlan,
    samples: usize,
    csv: Option<String>,
}

/// Runs `fivebar time`.
pub fn run(a: &TimeArgs, json: bool) -> Result<()> {
    let plan_args = super::plan::PlanArgs {
        design: a.design.clone(),
        endpoints: a.endpoints.clone(),
        no_avoid: a.no_avoid,
        no_shorten: false,
        trajectory: None,
        timed: true,
        motors: a.motors.clone(),
        roadmap: a.roadmap.clone(),
    };
    let planned = super::plan::compute(&plan_args)?;
    let timing = planned.timing.as_ref().context("the plan was not timed")?;
    if let Some(file) = &a.out {
        std::fs::write(file, samples_to_csv(&timing.samples))
            .with_context(|| format!("cannot write {}", file.display()))?;
        eprintln!(
            "time: wrote {} ({} samples at {} Hz)",
            file.display(),
            timing.samples.len(),
            timing.options.rate_hz
        );
    }
    let r = &planned.result;
    if json {
        return crate::print_json(&TimeOut {
            avoid: r.avoid,
            path_length: r.path_length,
            path_length_graph: r.path_length_graph,
            output_crossings: &r.output_crossings,
            timing,
            samples: timing.samples.len(),
            csv: a.out.as_ref().map(|p| p.display().to_string()),
        });
    }
    println!(
        "{} path of length {:.6} on C ({} output singularities crossed: {})",
        if r.avoid { "avoiding" } else { "not avoiding" },
        r.path_length,
        r.output_crossings.total,
        r.output_crossings.modes_visited.join(" → ")
    );
    print_timing(timing);
    Ok(())
}
