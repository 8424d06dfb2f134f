//! A configuration with everything a designer reads off it, as one serialisable record.
//!
//! This is the `configuration` object of the CLI's JSON schema (`docs/cli-json.md`): base
//! frame, radians, lengths in the design's unit.

use serde::Serialize;

use super::config::Config;
use super::design::Design;
use super::system::FiveBarSystem;
use super::velocity::VelocityEllipse;

/// A configuration and its derived quantities.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ConfigReport {
    /// z = (x, y, cos φ, sin φ, cos ψ, sin ψ), base frame.
    pub z: [f64; 6],
    /// φ in (−π, π], radians.
    pub phi: f64,
    /// ψ in (−π, π], radians.
    pub psi: f64,
    /// End effector x.
    pub x: f64,
    /// End effector y.
    pub y: f64,
    /// g(z) = det ∂(F1,F2)/∂(x,y).
    pub g: f64,
    /// cross(C − A, P − C): the A,C,P output-singularity function.
    pub output_acp: f64,
    /// cross(D − B, F − D): the B,D,F output-singularity function.
    pub output_bdf: f64,
    /// cross(F − C, F − D): the C,D,F input-singularity function.
    pub input_cdf: f64,
    /// Largest relative residual of F at z.
    pub residual: f64,
    /// The velocity ellipse, `null` at an input singularity.
    pub ellipse: Option<VelocityEllipse>,
}

impl ConfigReport {
    /// Evaluates everything at `config`.
    pub fn new(design: &Design, system: &FiveBarSystem, config: &Config) -> Self {
        let s = design.singularities(config);
        Self {
            z: config.z,
            phi: config.phi_rad(),
            psi: config.psi_rad(),
            x: config.z[0],
            y: config.z[1],
            g: design.g(system, config),
            output_acp: s.output_acp,
            output_bdf: s.output_bdf,
            input_cdf: s.input_cdf,
            residual: design.relative_residual(system, config),
            ellipse: design.velocity_ellipse(system, config).ok(),
        }
    }
}
