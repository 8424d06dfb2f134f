//! Dragging a configuration with continuity: the end effector towards a point (IK continued
//! from the current configuration) or the inputs towards an angle pair (FK continued), in
//! small steps, each step taking the closed-form solution nearest to the previous
//! configuration. The solution is followed, not re-chosen by its sign labels: a step whose
//! nearest solution has other signs, or that has no solution, means the drag reached a
//! singularity, and the drag stops there (the boundary found by bisection to 1e-9 of a step)
//! and says which one.
//!
//! - Dragging P in a fixed working mode ends at an **output singularity** (A, C, P or
//!   B, D, F collinear): the boundary of what that working mode reaches.
//! - Dragging (φ, ψ) on a fixed assembly branch ends at an **input singularity** (g = 0,
//!   C, F, D collinear): where the two branches meet.

use super::config::{Config, distance};
use super::design::Design;
use super::kinematics::KinematicsError;

/// Why a drag stopped before its target.
#[derive(Clone, Debug, PartialEq)]
pub enum DragStop {
    /// A, C, P collinear: the left chain is stretched or folded.
    OutputAcp,
    /// B, D, F collinear: the right chain is stretched or folded.
    OutputBdf,
    /// C, F, D collinear (g = 0): the assembly branches meet.
    Input,
}

impl std::fmt::Display for DragStop {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            DragStop::OutputAcp => "output singularity (A, C, P collinear)",
            DragStop::OutputBdf => "output singularity (B, D, F collinear)",
            DragStop::Input => "input singularity (C, F, D collinear, g = 0)",
        })
    }
}

/// Where a drag got to.
#[derive(Clone, Debug, PartialEq)]
pub struct DragResult {
    /// The configuration reached: the target's, or the last one before the singularity.
    pub config: Config,
    /// Why it stopped short, if it did.
    pub stopped: Option<DragStop>,
    /// Steps taken.
    pub steps: usize,
}

/// Steps per unit of the design's length scale (P) or per radian (inputs).
const STEPS_PER_UNIT: f64 = 100.0;
/// Bisection rounds for the boundary: 2⁻³⁰ of a step.
const BISECTIONS: usize = 30;

/// One continued step: the solution nearest `from` at `at`, or why there is none with the
/// same labels.
type Step<'a> = dyn Fn(&Config, [f64; 2]) -> Result<Config, DragStop> + 'a;

impl Design {
    /// Drag the end effector from `from` towards P = `target` (base frame), following the IK
    /// solution by continuity; stops at an output singularity.
    pub fn drag_end_effector(&self, from: &Config, target: [f64; 2]) -> DragResult {
        let start = [from.z[0], from.z[1]];
        let scale = self.length_scale().max(f64::MIN_POSITIVE);
        let step = |prev: &Config, p: [f64; 2]| -> Result<Config, DragStop> {
            let sols = self.inverse_kinematics(p[0], p[1]).map_err(|e| match e {
                KinematicsError::RightChainUnreachable { .. } => DragStop::OutputBdf,
                _ => DragStop::OutputAcp,
            })?;
            let before = self.singularities(prev);
            let near = sols
                .iter()
                .min_by(|a, b| {
                    distance(&a.config.z, &prev.z).total_cmp(&distance(&b.config.z, &prev.z))
                })
                .expect("IK returns at least one solution or an error");
            let now = self.singularities(&near.config);
            if now.output_acp * before.output_acp <= 0.0 {
                Err(DragStop::OutputAcp)
            } else if now.output_bdf * before.output_bdf <= 0.0 {
                Err(DragStop::OutputBdf)
            } else {
                Ok(near.config)
            }
        };
        follow(
            from,
            start,
            target,
            (target[0] - start[0]).hypot(target[1] - start[1]) / scale,
            &step,
        )
    }

    /// Drag the inputs from `from` towards (φ, ψ) = `target` (radians, the short way round
    /// each circle), following the FK solution by continuity; stops at an input singularity.
    pub fn drag_inputs(&self, from: &Config, target: [f64; 2]) -> DragResult {
        let start = [from.phi_rad(), from.psi_rad()];
        let wrap = |a: f64| {
            let t = std::f64::consts::TAU;
            a - t * ((a + std::f64::consts::PI) / t).floor()
        };
        let end = [
            start[0] + wrap(target[0] - start[0]),
            start[1] + wrap(target[1] - start[1]),
        ];
        let step = |prev: &Config, a: [f64; 2]| -> Result<Config, DragStop> {
            let sols = self
                .forward_kinematics(a[0], a[1])
                .map_err(|_| DragStop::Input)?;
            let before = self.singularities(prev).input_cdf;
            let near = sols
                .iter()
                .min_by(|x, y| {
                    distance(&x.config.z, &prev.z).total_cmp(&distance(&y.config.z, &prev.z))
                })
                .expect("two FK solutions");
            if self.singularities(&near.config).input_cdf * before <= 0.0 {
                Err(DragStop::Input)
            } else {
                Ok(near.config)
            }
        };
        follow(
            from,
            start,
            end,
            (end[0] - start[0]).hypot(end[1] - start[1]),
            &step,
        )
    }
}

/// Walk from `start` to `end` (the parameters `step` takes) in steps of at most
/// 1 / [`STEPS_PER_UNIT`] of `length` units; at the first failing step, bisect for the last
/// parameter that still succeeds.
fn follow(
    from: &Config,
    start: [f64; 2],
    end: [f64; 2],
    length: f64,
    step: &Step<'_>,
) -> DragResult {
    let n = ((length * STEPS_PER_UNIT).ceil() as usize).max(1);
    let at = |t: f64| {
        [
            start[0] + t * (end[0] - start[0]),
            start[1] + t * (end[1] - start[1]),
        ]
    };
    let mut current = *from;
    for k in 1..=n {
        let t = k as f64 / n as f64;
        match step(&current, at(t)) {
            Ok(c) => current = c,
            Err(why) => {
                // The boundary lies in ((k − 1)/n, k/n]: keep the last parameter that works.
                let (mut lo, mut hi) = ((k - 1) as f64 / n as f64, t);
                let mut reason = why;
                for _ in 0..BISECTIONS {
                    let mid = 0.5 * (lo + hi);
                    match step(&current, at(mid)) {
                        Ok(c) => {
                            current = c;
                            lo = mid;
                        }
                        Err(w) => {
                            reason = w;
                            hi = mid;
                        }
                    }
                }
                return DragResult {
                    config: current,
                    stopped: Some(reason),
                    steps: k,
                };
            }
        }
    }
    DragResult {
        config: current,
        stopped: None,
        steps: n,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn some_config(d: &Design) -> Config {
        let s = d.inverse_kinematics(0.9, -0.2).unwrap();
        s.iter()
            .find(|s| s.left == -1 && s.right == 1)
            .unwrap()
            .config
    }

    #[test]
    fn a_short_drag_reaches_its_target_in_the_same_working_mode() {
        let d = Design::builtin("case2").unwrap();
        let c = some_config(&d);
        let r = d.drag_end_effector(&c, [0.95, -0.25]);
        assert_eq!(r.stopped, None);
        assert!((r.config.z[0] - 0.95).abs() < 1e-12 && (r.config.z[1] + 0.25).abs() < 1e-12);
        let (a, b) = (d.singularities(&c), d.singularities(&r.config));
        assert!(a.output_acp * b.output_acp > 0.0 && a.output_bdf * b.output_bdf > 0.0);
        assert!(d.relative_residual(&d.system(), &r.config) < 1e-12);
    }

    #[test]
    fn dragging_past_the_reach_stops_at_the_output_singularity() {
        let d = Design::builtin("case2").unwrap();
        let c = some_config(&d);
        // Away from A, far beyond reach: the left chain stretches (A, C, P collinear) first
        // unless the right chain gives out before it.
        let a = [d.params().a_x, d.params().a_y];
        let dir = [c.z[0] - a[0], c.z[1] - a[1]];
        let len = dir[0].hypot(dir[1]);
        let far = [a[0] + 10.0 * dir[0] / len, a[1] + 10.0 * dir[1] / len];
        let r = d.drag_end_effector(&c, far);
        let why = r.stopped.clone().expect("stopped");
        let s = d.singularities(&r.config);
        let scale = d.length_scale().powi(2);
        let at_boundary = match why {
            DragStop::OutputAcp => s.output_acp.abs(),
            DragStop::OutputBdf => s.output_bdf.abs(),
            DragStop::Input => panic!("an IK drag stops at an output singularity"),
        };
        // On the singular curve: the bisection leaves P within δ = 2⁻³⁰ · L/100 of it (L
        // the length scale), and at a fold the collinearity function grows like √δ, so
        // |f| ≲ L² · √(δ/L) ≈ 1e-6 L²; and still in the start's working mode.
        assert!(at_boundary < 1e-5 * scale, "{why}: {at_boundary}");
        let s0 = d.singularities(&c);
        assert!(s.output_acp * s0.output_acp > 0.0 && s.output_bdf * s0.output_bdf > 0.0);
        assert!(d.relative_residual(&d.system(), &r.config) < 1e-12);
    }

    #[test]
    fn dragging_the_inputs_stops_where_the_branches_meet() {
        let d = Design::builtin("case2").unwrap();
        let c = some_config(&d);
        // Turn ψ a full turn: somewhere the dyad C-F-D cannot close (or folds), an input
        // singularity, before ψ comes round.
        let r = d.drag_inputs(&c, [c.phi_rad(), c.psi_rad() + 3.0]);
        let r = if r.stopped.is_none() {
            d.drag_inputs(&r.config, [c.phi_rad(), c.psi_rad() + 6.0])
        } else {
            r
        };
        assert_eq!(r.stopped, Some(DragStop::Input));
        let g = d.singularities(&r.config).input_cdf;
        let g0 = d.singularities(&c).input_cdf;
        assert!(g * g0 > 0.0, "same branch");
        // As above: within 2⁻³⁰ of a step of 0.01 rad, g ~ √δ.
        assert!(g.abs() < 1e-5 * d.length_scale().powi(2), "g = {g}");
        assert!((r.config.phi_rad() - c.phi_rad()).abs() < 1e-12);
    }
}
