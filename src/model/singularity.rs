//! Singularity functions in geometric form.
//!
//! All three are signed 2D cross products (units: length²), the same in the base and the
//! canonical frame since rotations preserve them:
//! - [`Singularities::output_acp`] = cross(C − A, P − C): zero where A, C, P are collinear, the
//!   IK singularity of the left chain (an output singularity, the paper's Type I).
//! - [`Singularities::output_bdf`] = cross(D − B, F − D): zero where B, D, F are collinear, the
//!   IK singularity of the right chain (an output singularity).
//! - [`Singularities::input_cdf`] = cross(F − C, F − D): zero where C, D, F are collinear, the
//!   FK singularity (an input singularity, the paper's Type II). On C,
//!   g(z) = 4 (p² + q²) · input_cdf exactly (see [`super::system`]).

use serde::Serialize;

use super::config::{Config, cross, sub};
use super::design::Design;

/// The three singularity functions at one configuration.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Singularities {
    /// cross(C − A, P − C), length².
    pub output_acp: f64,
    /// cross(D − B, F − D), length².
    pub output_bdf: f64,
    /// cross(F − C, F − D), length².
    pub input_cdf: f64,
}

impl Design {
    /// The singularity functions at `config`.
    pub fn singularities(&self, config: &Config) -> Singularities {
        let j = self.joints_in_canonical(config);
        Singularities {
            output_acp: cross(sub(j.c, j.a), sub(j.p, j.c)),
            output_bdf: cross(sub(j.d, j.b), sub(j.f, j.d)),
            input_cdf: cross(sub(j.f, j.c), sub(j.f, j.d)),
        }
    }

    /// g(z) = det ∂(F1,F2)/∂(x,y) at `config` from the polynomial system.
    pub fn g(&self, system: &super::system::FiveBarSystem, config: &Config) -> f64 {
        system.eval_g(&self.frame().z_to_canonical(&config.z))
    }
}
