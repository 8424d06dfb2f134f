//! Configurations z = (x, y, cos φ, sin φ, cos ψ, sin ψ) and the joint positions they imply.
//!
//! A [`Config`] is stored in the **base frame**: (x, y) is the end effector P and φ, ψ are the
//! input angles of links AC and BD measured counter-clockwise from the base +x axis, radians.

use serde::Serialize;

use super::design::Design;
use super::system::FiveBarSystem;

/// A point of R^6 meant to lie on the configuration space C, base frame.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Config {
    /// z = (x, y, cos φ, sin φ, cos ψ, sin ψ), base frame.
    pub z: [f64; 6],
}

/// Why a vector was not accepted as a configuration.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConfigError {
    /// A coordinate is NaN or infinite.
    #[error("configuration coordinate z[{index}] is not finite ({value})")]
    NonFinite {
        /// Which coordinate.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// Not a configuration of this design within the tolerance.
    #[error(
        "z is not on the configuration space: relative residual {relative_residual:e} of \
         (F1, F2, F3, F4) exceeds the tolerance {tolerance:e}"
    )]
    NotOnManifold {
        /// The largest relative residual |F_i| / Σ|terms of F_i|.
        relative_residual: f64,
        /// The tolerance asked for.
        tolerance: f64,
    },
    /// A text form of z that does not parse.
    #[error("cannot read a configuration from `{text}`: {reason}")]
    Parse {
        /// The text.
        text: String,
        /// What is wrong.
        reason: String,
    },
}

impl Config {
    /// From the angles and the end effector position, base frame.
    pub fn from_angles(p_in_base: [f64; 2], phi_rad: f64, psi_rad: f64) -> Self {
        Self {
            z: [
                p_in_base[0],
                p_in_base[1],
                phi_rad.cos(),
                phi_rad.sin(),
                psi_rad.cos(),
                psi_rad.sin(),
            ],
        }
    }

    /// Parses six comma-separated numbers (base frame), checking that they are finite.
    pub fn parse(text: &str) -> Result<Self, ConfigError> {
        let parts: Vec<&str> = text.split(',').map(str::trim).collect();
        if parts.len() != 6 {
            return Err(ConfigError::Parse {
                text: text.to_owned(),
                reason: format!("expected 6 comma-separated numbers, found {}", parts.len()),
            });
        }
        let mut z = [0.0; 6];
        for (slot, part) in z.iter_mut().zip(&parts) {
            *slot = part.parse().map_err(|_| ConfigError::Parse {
                text: text.to_owned(),
                reason: format!("`{part}` is not a number"),
            })?;
        }
        Self::from_z(z)
    }

    /// From a raw vector, checking that it is finite (not that it lies on C).
    pub fn from_z(z: [f64; 6]) -> Result<Self, ConfigError> {
        if let Some((index, &value)) = z.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(ConfigError::NonFinite { index, value });
        }
        Ok(Self { z })
    }

    /// End effector P, base frame.
    pub fn p_in_base(&self) -> [f64; 2] {
        [self.z[0], self.z[1]]
    }

    /// φ in (−π, π], base frame.
    pub fn phi_rad(&self) -> f64 {
        self.z[3].atan2(self.z[2])
    }

    /// ψ in (−π, π], base frame.
    pub fn psi_rad(&self) -> f64 {
        self.z[5].atan2(self.z[4])
    }

    /// Euclidean distance in R^6 (the same in every frame, see [`super::frame`]).
    pub fn distance(&self, other: &Self) -> f64 {
        distance(&self.z, &other.z)
    }
}

/// Euclidean distance between two points of R^6.
pub fn distance(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

/// The six joint positions of a configuration.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Joints {
    /// Ground pivot A.
    pub a: [f64; 2],
    /// Ground pivot B.
    pub b: [f64; 2],
    /// Elbow C = A + l1 (cos φ, sin φ).
    pub c: [f64; 2],
    /// Elbow D = B + l3 (cos ψ, sin ψ).
    pub d: [f64; 2],
    /// Distal joint F, where links CF and DF meet.
    pub f: [f64; 2],
    /// End effector P.
    pub p: [f64; 2],
}

impl Joints {
    /// Same joints in the other frame, by the map `to`.
    pub fn map(&self, to: impl Fn([f64; 2]) -> [f64; 2]) -> Self {
        Self {
            a: to(self.a),
            b: to(self.b),
            c: to(self.c),
            d: to(self.d),
            f: to(self.f),
            p: to(self.p),
        }
    }
}

/// 2D cross product a × b = a_x b_y − a_y b_x.
pub(crate) fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

pub(crate) fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

impl Design {
    /// The polynomial system of this design (built on each call; keep it if you need it often).
    pub fn system(&self) -> FiveBarSystem {
        FiveBarSystem::new(self)
    }

    /// Joint positions of `config`, canonical frame. F is placed from C and P, so this is
    /// meaningful for any z; on C it also satisfies |F − D| = l4.
    pub fn joints_in_canonical(&self, config: &Config) -> Joints {
        let zc = self.frame().z_to_canonical(&config.z);
        let d = self.params();
        let a = [0.0, 0.0];
        let b = [self.ground_length(), 0.0];
        let c = [d.l1 * zc[2], d.l1 * zc[3]];
        let dj = [b[0] + d.l3 * zc[4], d.l3 * zc[5]];
        let pc = [zc[0] - c[0], zc[1] - c[1]];
        let s = d.p * d.p + d.q * d.q;
        // u = Mᵀ (P − C) / (p² + q²), M = [[p, −q], [q, p]]
        let u = [
            (d.p * pc[0] + d.q * pc[1]) / s,
            (d.p * pc[1] - d.q * pc[0]) / s,
        ];
        let f = [c[0] + d.l2 * u[0], c[1] + d.l2 * u[1]];
        Joints {
            a,
            b,
            c,
            d: dj,
            f,
            p: [zc[0], zc[1]],
        }
    }

    /// Joint positions of `config`, base frame.
    pub fn joints(&self, config: &Config) -> Joints {
        let frame = *self.frame();
        self.joints_in_canonical(config)
            .map(|p| frame.point_to_base(p))
    }

    /// The largest relative residual of F at `config` (see
    /// [`FiveBarSystem::relative_residual`]).
    pub fn relative_residual(&self, system: &FiveBarSystem, config: &Config) -> f64 {
        system.relative_residual(&self.frame().z_to_canonical(&config.z))
    }

    /// Checks that `config` lies on C to within `tolerance` (relative residual).
    pub fn check_on_manifold(
        &self,
        system: &FiveBarSystem,
        config: &Config,
        tolerance: f64,
    ) -> Result<(), ConfigError> {
        let relative_residual = self.relative_residual(system, config);
        if relative_residual.is_nan() || relative_residual > tolerance {
            return Err(ConfigError::NotOnManifold {
                relative_residual,
                tolerance,
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_accepts_six_numbers_and_rejects_the_rest() {
        let c = Config::parse("1, 2, 1, 0, 0, 1").unwrap();
        assert_eq!(c.z, [1.0, 2.0, 1.0, 0.0, 0.0, 1.0]);
        assert!((c.psi_rad() - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert!(matches!(
            Config::parse("1,2,3"),
            Err(ConfigError::Parse { .. })
        ));
        assert!(matches!(
            Config::parse("1,2,3,4,5,x"),
            Err(ConfigError::Parse { .. })
        ));
        assert!(matches!(
            Config::parse("1,2,NaN,4,5,6"),
            Err(ConfigError::NonFinite { index: 2, .. })
        ));
    }

    #[test]
    fn off_manifold_points_are_rejected() {
        let d = Design::builtin("case1").unwrap();
        let sys = d.system();
        let far = Config::from_angles([5.0, 5.0], 0.1, 0.2);
        assert!(matches!(
            d.check_on_manifold(&sys, &far, 1e-9),
            Err(ConfigError::NotOnManifold { .. })
        ));
    }
}
