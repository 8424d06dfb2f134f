//! Joint trajectories along a path on C: arc length s, the inputs φ(s), ψ(s), the end effector
//! x(s), y(s) and the working mode, at the path densified to a spacing (new points projected
//! onto C, as [`super::crossings`] counts), with the output singularities crossed located
//! along s. What a designer plots and what a controller is fed (CSV).
//!
//! Angles are **unwrapped**: continuous along the path (a motor does not jump by 2π), equal to
//! the configuration's angle modulo 2π. s is the arc length in ℝ⁶ of the densified path; t =
//! s / s_end.

use serde::Serialize;

use crate::model::config::distance;
use crate::model::{Config, Design, WorkingMode};

/// One sample of the trajectory.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TrajectorySample {
    /// Arc length from the start, ℝ⁶.
    pub s: f64,
    /// s over the total length, in [0, 1].
    pub t: f64,
    /// φ, unwrapped, radians.
    pub phi_rad: f64,
    /// ψ, unwrapped, radians.
    pub psi_rad: f64,
    /// End effector, base frame.
    pub x: f64,
    /// End effector, base frame.
    pub y: f64,
    /// Signs of ACP and BDF here.
    pub working_mode: WorkingMode,
}

/// Which output singularity a crossing is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum OutputSingularity {
    /// A, C, P collinear.
    Acp,
    /// B, D, F collinear.
    Bdf,
}

/// An output singularity crossed at arc length `s` (linear interpolation of the singularity
/// function between the two samples around it).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Crossing {
    /// Arc length of the crossing.
    pub s: f64,
    /// Which one.
    pub which: OutputSingularity,
}

/// The trajectory of a path.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Trajectory {
    /// Samples, start first.
    pub samples: Vec<TrajectorySample>,
    /// Output singularities crossed, in order.
    pub crossings: Vec<Crossing>,
    /// Densified points whose projection onto C failed (taken at the chord point).
    pub projection_failures: usize,
}

/// The trajectory along `path` (base-frame configurations on C) densified to `spacing`.
pub fn trajectory(design: &Design, path: &[[f64; 6]], spacing: f64) -> Trajectory {
    let mut out = Trajectory::default();
    let (points, failures) = super::crossings::densify_on_c(design, path, spacing);
    out.projection_failures = failures;
    let mut s = 0.0;
    let mut prev: Option<(TrajectorySample, f64, f64, [f64; 6])> = None;
    let sign = |v: f64| if v > 0.0 { 1 } else { -1 };
    for z in &points {
        let c = Config { z: *z };
        let sing = design.singularities(&c);
        let (mut phi, mut psi) = (c.phi_rad(), c.psi_rad());
        if let Some((p, acp0, bdf0, z0)) = &prev {
            s += distance(z0, z);
            let unwrap = |a: f64, before: f64| {
                let t = std::f64::consts::TAU;
                before + (a - before) - t * ((a - before + std::f64::consts::PI) / t).floor()
            };
            phi = unwrap(phi, p.phi_rad);
            psi = unwrap(psi, p.psi_rad);
            for (which, f0, f1) in [
                (OutputSingularity::Acp, *acp0, sing.output_acp),
                (OutputSingularity::Bdf, *bdf0, sing.output_bdf),
            ] {
                if sign(f0) != sign(f1) {
                    let u = if f0 != f1 { f0 / (f0 - f1) } else { 0.5 };
                    out.crossings.push(Crossing {
                        s: p.s + u.clamp(0.0, 1.0) * (s - p.s),
                        which,
                    });
                }
            }
        }
        let sample = TrajectorySample {
            s,
            t: 0.0,
            phi_rad: phi,
            psi_rad: psi,
            x: z[0],
            y: z[1],
            working_mode: WorkingMode {
                left: sign(sing.output_acp),
                right: sign(sing.output_bdf),
            },
        };
        out.samples.push(sample);
        prev = Some((sample, sing.output_acp, sing.output_bdf, *z));
    }
    let total = s.max(f64::MIN_POSITIVE);
    for p in &mut out.samples {
        p.t = p.s / total;
    }
    out
}

impl Trajectory {
    /// The samples as CSV: `s,t,phi_rad,psi_rad,x,y,working_mode` (mode as `++`, `+-`, …),
    /// full precision.
    pub fn to_csv(&self) -> String {
        let mut out = String::from("s,t,phi_rad,psi_rad,x,y,working_mode\n");
        for p in &self.samples {
            out += &format!(
                "{},{},{},{},{},{},{}\n",
                p.s, p.t, p.phi_rad, p.psi_rad, p.x, p.y, p.working_mode
            );
        }
        out
    }

    /// Total arc length.
    pub fn length(&self) -> f64 {
        self.samples.last().map_or(0.0, |p| p.s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_closed_form_arc_has_the_right_angles_modes_and_crossings() {
        // A branch of the FK at fixed ψ as φ turns (closed form): ψ stays put, φ is
        // continuous (no 2π jump at the cut), and the crossings agree with the counter.
        let d = Design::builtin("case1").unwrap();
        let psi = 1.3;
        let mut path: Vec<[f64; 6]> = Vec::new();
        for i in 0..=4000 {
            let phi = -3.0 + 6.0 * f64::from(i) / 4000.0;
            let Ok(sols) = d.forward_kinematics(phi, psi) else {
                if path.len() > 10 {
                    break;
                }
                path.clear();
                continue;
            };
            let z = sols
                .iter()
                .map(|s| s.config.z)
                .min_by(|a, b| {
                    let p = path.last().copied().unwrap_or(*a);
                    distance(a, &p).total_cmp(&distance(b, &p))
                })
                .unwrap();
            path.push(z);
        }
        assert!(path.len() > 100);
        let tr = trajectory(&d, &path, 0.02);
        assert_eq!(
            tr.samples.len(),
            path.len(),
            "already finer than the spacing"
        );
        for (p, z) in tr.samples.iter().zip(&path) {
            assert!((p.psi_rad - psi).abs() < 1e-9);
            let c = Config { z: *z };
            let wrapped = (p.phi_rad - c.phi_rad()) / std::f64::consts::TAU;
            assert!((wrapped - wrapped.round()).abs() < 1e-9);
            assert_eq!((p.x, p.y), (z[0], z[1]));
        }
        for w in tr.samples.windows(2) {
            assert!((w[1].phi_rad - w[0].phi_rad).abs() < 0.01, "continuous");
            assert!(w[1].s > w[0].s);
        }
        let counted = super::super::crossings::output_crossings(&d, &path, 0.02);
        assert!(
            !tr.crossings.is_empty(),
            "this arc crosses output singularities"
        );
        assert_eq!(tr.crossings.len(), counted.total);
        let modes_changed = tr
            .samples
            .windows(2)
            .filter(|w| w[0].working_mode != w[1].working_mode)
            .count();
        assert!(
            modes_changed <= tr.crossings.len() && (counted.total == 0) == (modes_changed == 0)
        );
        let csv = tr.to_csv();
        assert_eq!(csv.lines().count(), tr.samples.len() + 1);
        assert!((tr.samples.last().unwrap().t - 1.0).abs() < 1e-15);
    }
}
