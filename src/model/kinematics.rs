//! Closed-form forward and inverse kinematics.
//!
//! Conventions (all results in the base frame, angles in radians):
//! - **Forward kinematics** (φ, ψ) → P has up to two solutions, the *assembly branches*,
//!   labelled by `branch = sign(cross(F − C, F − D))`, which is also the sign of g on C
//!   (g = 4(p²+q²)·cross(F − C, F − D)). `+1`: F lies to the left of the directed line C → D.
//!   At an input singularity the two coincide.
//! - **Inverse kinematics** P → (φ, ψ) has up to four solutions, the *working modes*, labelled
//!   `(left, right) = (sign of A,C,P collinearity, sign of B,D,F collinearity)` as given by
//!   [`super::singularity`]: `left = sign(cross(C − A, P − C))`, `right = sign(cross(D − B, F − D))`.
//! - Unreachable inputs are errors that say which distance is out of which range, never NaN.
//!   Circle intersections within a few ulps of tangency are snapped to tangency.

use serde::Serialize;

use super::config::{Config, cross, sub};
use super::design::Design;

/// Why a kinematics query has no solution.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum KinematicsError {
    /// IK: P is reachable, but not in the working mode asked for.
    #[error(
        "P is reachable, but not in working mode {wanted}; the modes that reach it: {}",
        available.iter().map(ToString::to_string).collect::<Vec<_>>().join(", ")
    )]
    ModeAbsent {
        /// The mode asked for.
        wanted: WorkingMode,
        /// The modes that reach P.
        available: Vec<WorkingMode>,
    },
    /// FK: the inputs assemble only in the other branch (at an input singularity the two
    /// coincide and carry branch 0).
    #[error("inputs (φ, ψ) assemble, but not on branch {wanted:+}; branches there: {available:?}")]
    BranchAbsent {
        /// The branch asked for (+1 or −1).
        wanted: i8,
        /// The branches there.
        available: Vec<i8>,
    },
    /// An input is NaN or infinite.
    #[error("kinematics input `{name}` is not finite ({value})")]
    NonFinite {
        /// Which input.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// FK: the elbows are too far apart or too close for the dyad C-F-D.
    #[error(
        "inputs (φ, ψ) cannot be assembled: |CD| = {distance_cd} is outside \
         [{min}, {max}] = [|l2 − l4|, l2 + l4]"
    )]
    FkUnreachable {
        /// |C − D|.
        distance_cd: f64,
        /// |l2 − l4|.
        min: f64,
        /// l2 + l4.
        max: f64,
    },
    /// FK: C = D with l2 = l4, where F may be anywhere on a circle.
    #[error("inputs (φ, ψ) put C on D with l2 = l4: F is undetermined (a continuum)")]
    FkDegenerate,
    /// IK: P is out of reach of the left chain A-C-P.
    #[error(
        "point P is out of reach of the left chain: |AP| = {distance_ap} is outside \
         [{min}, {max}] = [|l1 − |CP||, l1 + |CP|]"
    )]
    LeftChainUnreachable {
        /// |A − P|.
        distance_ap: f64,
        /// |l1 − ρ|.
        min: f64,
        /// l1 + ρ.
        max: f64,
    },
    /// IK: the left chain reaches P, but F is then out of reach of the right chain B-D-F.
    #[error(
        "point P is out of reach of the right chain for both left elbows: |BF| = \
         {distance_bf:?} lie outside [{min}, {max}] = [|l3 − l4|, l3 + l4]"
    )]
    RightChainUnreachable {
        /// |B − F| for each left working mode tried.
        distance_bf: Vec<f64>,
        /// |l3 − l4|.
        min: f64,
        /// l3 + l4.
        max: f64,
    },
}

/// One forward-kinematics solution.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FkSolution {
    /// `+1` or `−1`, see the module docs; `0` exactly at tangency (input singular).
    pub branch: i8,
    /// The configuration.
    pub config: Config,
}

/// One inverse-kinematics solution.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct IkSolution {
    /// Sign of the A,C,P collinearity function; `0` exactly at an output singularity.
    pub left: i8,
    /// Sign of the B,D,F collinearity function; `0` exactly at an output singularity.
    pub right: i8,
    /// The configuration.
    pub config: Config,
}

/// A working mode: the signs (left, right) of the A,C,P and B,D,F collinearity functions,
/// written `++`, `+-`, `-+`, `--`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct WorkingMode {
    /// Sign of A,C,P collinearity, ±1.
    pub left: i8,
    /// Sign of B,D,F collinearity, ±1.
    pub right: i8,
}

impl std::fmt::Display for WorkingMode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let c = |s: i8| if s > 0 { '+' } else { '-' };
        write!(f, "{}{}", c(self.left), c(self.right))
    }
}

impl std::str::FromStr for WorkingMode {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, String> {
        let sign = |c: char| match c {
            '+' => Some(1),
            '-' => Some(-1),
            _ => None,
        };
        let mut chars = text.trim().chars();
        match (
            chars.next().and_then(sign),
            chars.next().and_then(sign),
            chars.next(),
        ) {
            (Some(left), Some(right), None) => Ok(Self { left, right }),
            _ => Err(format!(
                "a working mode is two signs (of ACP and BDF): ++, +-, -+ or --; got `{text}`"
            )),
        }
    }
}

/// Intersections of the circle |X − c0| = r0 with |X − c1| = r1 (shared with the sampler,
/// which walks the input-singularity curve with it).
///
/// Returns `(points, label)` where `points[k] = c0 + a e + σ_k h e⊥` with e = (c1 − c0)/|c1 − c0|,
/// σ = (+1, −1), or the distance |c1 − c0| when there is none.
pub(crate) fn circle_intersections(
    c0: [f64; 2],
    r0: f64,
    c1: [f64; 2],
    r1: f64,
) -> Result<[[f64; 2]; 2], f64> {
    let dv = sub(c1, c0);
    let dist = dv[0].hypot(dv[1]);
    // Relative slack for rounding in the inputs: a few ulps of the lengths involved.
    let slack = 8.0 * f64::EPSILON * (r0 + r1 + dist);
    if dist > r0 + r1 + slack || dist < (r0 - r1).abs() - slack || dist == 0.0 {
        return Err(dist);
    }
    let e = [dv[0] / dist, dv[1] / dist];
    let e_perp = [-e[1], e[0]];
    let a = (r0 * r0 - r1 * r1 + dist * dist) / (2.0 * dist);
    let h = (r0 * r0 - a * a).max(0.0).sqrt();
    let point = |sigma: f64| {
        [
            c0[0] + a * e[0] + sigma * h * e_perp[0],
            c0[1] + a * e[1] + sigma * h * e_perp[1],
        ]
    };
    Ok([point(1.0), point(-1.0)])
}

fn sign(v: f64) -> i8 {
    if v > 0.0 {
        1
    } else if v < 0.0 {
        -1
    } else {
        0
    }
}

fn check_finite(name: &'static str, value: f64) -> Result<(), KinematicsError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(KinematicsError::NonFinite { name, value })
    }
}

impl Design {
    /// P from F: P = C + M (F − C)/l2, M = [[p, −q], [q, p]] (canonical or base frame alike,
    /// since M commutes with rotations).
    fn p_from_cf(&self, c: [f64; 2], f: [f64; 2]) -> [f64; 2] {
        let d = self.params();
        let u = [(f[0] - c[0]) / d.l2, (f[1] - c[1]) / d.l2];
        [
            c[0] + d.p * u[0] - d.q * u[1],
            c[1] + d.q * u[0] + d.p * u[1],
        ]
    }

    /// Forward kinematics: both assembly branches at inputs (φ, ψ), base frame, radians.
    /// Branch `+1` first. At an input singularity both entries are the same configuration.
    pub fn forward_kinematics(
        &self,
        phi_rad: f64,
        psi_rad: f64,
    ) -> Result<[FkSolution; 2], KinematicsError> {
        check_finite("phi", phi_rad)?;
        check_finite("psi", psi_rad)?;
        let d = self.params();
        let frame = self.frame();
        let phi_c = frame.angle_to_canonical(phi_rad);
        let psi_c = frame.angle_to_canonical(psi_rad);
        let c = [d.l1 * phi_c.cos(), d.l1 * phi_c.sin()];
        let dj = [
            self.ground_length() + d.l3 * psi_c.cos(),
            d.l3 * psi_c.sin(),
        ];
        let f_points = circle_intersections(c, d.l2, dj, d.l4).map_err(|distance_cd| {
            if distance_cd == 0.0 && d.l2 == d.l4 {
                KinematicsError::FkDegenerate
            } else {
                KinematicsError::FkUnreachable {
                    distance_cd,
                    min: (d.l2 - d.l4).abs(),
                    max: d.l2 + d.l4,
                }
            }
        })?;
        Ok(f_points.map(|f| {
            let p = frame.point_to_base(self.p_from_cf(c, f));
            let branch = sign(cross(sub(f, c), sub(f, dj)));
            FkSolution {
                branch,
                config: Config::from_angles(p, phi_rad, psi_rad),
            }
        }))
    }

    /// Inverse kinematics in one working mode: the configuration reaching P = (x, y) with
    /// those signs, or why not (P out of reach, or reachable only in other modes). A mode
    /// exactly at an output singularity (sign 0) matches neither sign.
    pub fn ik_in_mode(&self, x: f64, y: f64, mode: WorkingMode) -> Result<Config, KinematicsError> {
        let sols = self.inverse_kinematics(x, y)?;
        sols.iter()
            .find(|s| s.left == mode.left && s.right == mode.right)
            .map(|s| s.config)
            .ok_or_else(|| KinematicsError::ModeAbsent {
                wanted: mode,
                available: sols
                    .iter()
                    .filter(|s| s.left != 0 && s.right != 0)
                    .map(|s| WorkingMode {
                        left: s.left,
                        right: s.right,
                    })
                    .collect(),
            })
    }

    /// Forward kinematics on one assembly branch (`+1` or `−1`), or why not.
    pub fn fk_on_branch(
        &self,
        phi_rad: f64,
        psi_rad: f64,
        branch: i8,
    ) -> Result<Config, KinematicsError> {
        let sols = self.forward_kinematics(phi_rad, psi_rad)?;
        sols.iter()
            .find(|s| s.branch == branch)
            .map(|s| s.config)
            .ok_or_else(|| KinematicsError::BranchAbsent {
                wanted: branch,
                available: sols.iter().map(|s| s.branch).collect(),
            })
    }

    /// Inverse kinematics: every working mode that reaches P = (x, y), base frame.
    /// Up to four solutions, ordered by (left, right) = (+,+), (+,−), (−,+), (−,−) where
    /// present; an error when P is out of reach.
    pub fn inverse_kinematics(&self, x: f64, y: f64) -> Result<Vec<IkSolution>, KinematicsError> {
        check_finite("x", x)?;
        check_finite("y", y)?;
        let d = self.params();
        let frame = self.frame();
        let p = frame.point_to_canonical([x, y]);
        let a = [0.0, 0.0];
        let b = [self.ground_length(), 0.0];
        let rho = self.coupler_radius();
        let c_points = circle_intersections(a, d.l1, p, rho).map_err(|distance_ap| {
            KinematicsError::LeftChainUnreachable {
                distance_ap,
                min: (d.l1 - rho).abs(),
                max: d.l1 + rho,
            }
        })?;
        let mut solutions = Vec::with_capacity(4);
        let mut distance_bf = Vec::new();
        // Circle points are c0 + a e + σ h e⊥ with e along A → P; cross(C − A, P − C) = −σ h |AP|,
        // so the σ = −1 point has left = +1: visit it first.
        for c in [c_points[1], c_points[0]] {
            let pc = sub(p, c);
            let s = d.p * d.p + d.q * d.q;
            let u = [
                (d.p * pc[0] + d.q * pc[1]) / s,
                (d.p * pc[1] - d.q * pc[0]) / s,
            ];
            let f = [c[0] + d.l2 * u[0], c[1] + d.l2 * u[1]];
            match circle_intersections(b, d.l3, f, d.l4) {
                Ok(d_points) => {
                    for dj in [d_points[1], d_points[0]] {
                        let phi = frame.angle_to_base(c[1].atan2(c[0]));
                        let psi = frame.angle_to_base((dj[1] - b[1]).atan2(dj[0] - b[0]));
                        solutions.push(IkSolution {
                            left: sign(cross(sub(c, a), sub(p, c))),
                            right: sign(cross(sub(dj, b), sub(f, dj))),
                            config: Config::from_angles([x, y], phi, psi),
                        });
                    }
                }
                Err(dist) => distance_bf.push(dist),
            }
        }
        if solutions.is_empty() {
            return Err(KinematicsError::RightChainUnreachable {
                distance_bf,
                min: (d.l3 - d.l4).abs(),
                max: d.l3 + d.l4,
            });
        }
        Ok(solutions)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fk_of_case1_lies_on_c() {
        let d = Design::builtin("case1").unwrap();
        let sys = d.system();
        let mut solved = 0;
        for i in 0..40 {
            for j in 0..40 {
                let phi = -3.1 + 0.155 * f64::from(i);
                let psi = -3.1 + 0.155 * f64::from(j);
                if let Ok(sols) = d.forward_kinematics(phi, psi) {
                    for s in sols {
                        let r = d.relative_residual(&sys, &s.config);
                        assert!(r < 1e-12, "residual {r:e} at ({phi}, {psi})");
                        solved += 1;
                    }
                }
            }
        }
        assert!(solved > 100, "only {solved} FK solutions on the grid");
    }

    #[test]
    fn unreachable_inputs_say_why() {
        let d = Design::builtin("case1").unwrap();
        // Point far outside the workspace.
        match d.inverse_kinematics(10.0, 10.0) {
            Err(KinematicsError::LeftChainUnreachable {
                distance_ap, max, ..
            }) => {
                assert!(distance_ap > max)
            }
            other => panic!("expected LeftChainUnreachable, got {other:?}"),
        }
        assert!(matches!(
            d.forward_kinematics(f64::NAN, 0.0),
            Err(KinematicsError::NonFinite { name: "phi", .. })
        ));
        assert!(matches!(
            d.inverse_kinematics(0.0, f64::INFINITY),
            Err(KinematicsError::NonFinite { name: "y", .. })
        ));
    }

    #[test]
    fn circle_intersection_labels() {
        let pts = circle_intersections([0.0, 0.0], 1.0, [1.0, 0.0], 1.0).unwrap();
        // σ = +1 is to the left of c0 → c1.
        assert!(pts[0][1] > 0.0 && pts[1][1] < 0.0);
        assert!(circle_intersections([0.0, 0.0], 1.0, [3.0, 0.0], 1.0).is_err());
        // Exact tangency gives one point twice.
        let t = circle_intersections([0.0, 0.0], 1.0, [2.0, 0.0], 1.0).unwrap();
        assert_eq!(t[0], t[1]);
    }

    #[test]
    fn one_mode_and_one_branch_are_chosen_by_their_signs() {
        let d = Design::builtin("case2").unwrap();
        // A point with several working modes.
        let (x, y, sols) = (0..60)
            .flat_map(|i| (0..60).map(move |j| (i, j)))
            .find_map(|(i, j)| {
                let (x, y) = (-2.0 + 0.07 * f64::from(i), -2.0 + 0.07 * f64::from(j));
                let s = d.inverse_kinematics(x, y).ok()?;
                (s.len() >= 2 && s.len() < 4).then_some((x, y, s))
            })
            .expect("a point reached in two or three modes");
        for s in &sols {
            let mode = WorkingMode {
                left: s.left,
                right: s.right,
            };
            assert_eq!(mode.to_string().parse::<WorkingMode>(), Ok(mode));
            let c = d.ik_in_mode(x, y, mode).unwrap();
            assert_eq!(c, s.config);
            // FK on the branch of that configuration gives it back (FK ∘ IK = id).
            let branch = d.forward_kinematics(c.phi_rad(), c.psi_rad()).unwrap();
            let b = branch
                .iter()
                .find(|f| (f.config.z[0] - x).hypot(f.config.z[1] - y) < 1e-9)
                .unwrap()
                .branch;
            let back = d.fk_on_branch(c.phi_rad(), c.psi_rad(), b).unwrap();
            assert!((back.z[0] - x).hypot(back.z[1] - y) < 1e-9);
        }
        let missing = [(1, 1), (1, -1), (-1, 1), (-1, -1)]
            .into_iter()
            .map(|(left, right)| WorkingMode { left, right })
            .find(|m| !sols.iter().any(|s| s.left == m.left && s.right == m.right))
            .unwrap();
        match d.ik_in_mode(x, y, missing) {
            Err(KinematicsError::ModeAbsent { wanted, available }) => {
                assert_eq!(wanted, missing);
                assert_eq!(available.len(), sols.len());
            }
            other => panic!("{other:?}"),
        }
        assert!("+".parse::<WorkingMode>().is_err() && "+-+".parse::<WorkingMode>().is_err());
        assert!(matches!(
            d.fk_on_branch(0.0, 0.0, 2),
            Err(KinematicsError::BranchAbsent { .. }) | Err(KinematicsError::FkUnreachable { .. })
        ));
    }
}
