//! The searches the case studies share: a compass (pattern) search in the workspace plane,
//! and the side of an output bound to which regular motion near a singular configuration goes.

use crate::model::{Config, Design, FiveBarSystem};

/// A compass search in the plane from `start` (whose evaluation is `at_start`): try ±`step`
/// along each axis, move to any better point, halve the step when none is better, stop below
/// `min_step`. `eval` is `None` where the objective is undefined; `evaluated` counts calls.
pub fn pattern_search<T>(
    start: [f64; 2],
    at_start: T,
    step: f64,
    min_step: f64,
    score: impl Fn(&T) -> f64,
    mut eval: impl FnMut([f64; 2]) -> Option<T>,
    evaluated: &mut usize,
) -> ([f64; 2], T) {
    let (mut p, mut best, mut h) = (start, at_start, step);
    while h > min_step {
        let mut moved = false;
        for d in [[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]] {
            let q = [p[0] + h * d[0], p[1] + h * d[1]];
            *evaluated += 1;
            if let Some(v) = eval(q)
                && score(&v) < score(&best)
            {
                (p, best) = (q, v);
                moved = true;
            }
        }
        if !moved {
            h *= 0.5;
        }
    }
    (p, best)
}

/// The side, along the workspace direction `towards`, to which regular motion near a
/// singular `config` goes.
///
/// At an output singularity J = ∂(x, y)/∂(φ, ψ) has rank one: every input displacement δ moves
/// P along the bound's tangent to first order, and the side is second order, ½ n·P''[δ, δ].
/// That quadratic form is definite along ker J, but not on all of the input plane: moving
/// along the bound (δ off ker J) also leaves the bound's tangent line by the bound's own
/// curvature, which can outweigh the fold where the bound is strongly curved (the lower rim of
/// Case 2's central hole, x ≈ −0.68…−0.29: a circle of input displacements gave mixed signs
/// there at every radius, so that rim was no arc at all). So the displacements are taken
/// along ker J: FK at (φ, ψ) + h (cos θ v + sin θ v⊥) for θ = 0, ±4°, 180°, 180° ± 4° (v the
/// unit kernel vector), same assembly branch, nearest solution; +1 when the two along ±v
/// point clearly along `towards` (component > 10⁻³ h²) and none of the six clearly against,
/// −1 the other way, `None` otherwise (also where J is not defined, on I). `system` is the
/// design's ([`Design::system`], built once by the caller).
pub fn motion_side(
    design: &Design,
    system: &FiveBarSystem,
    config: &Config,
    h: f64,
    towards: [f64; 2],
) -> Option<i8> {
    let branch = design.singularities(config).input_cdf.signum();
    let j = design.jacobian(system, config).ok()?;
    // ker J from its larger row (rank one on the bound).
    let (r0, r1) = (j[0][0].hypot(j[0][1]), j[1][0].hypot(j[1][1]));
    let row = if r0 >= r1 { j[0] } else { j[1] };
    let norm = row[0].hypot(row[1]);
    if !(norm.is_finite() && norm > 0.0) {
        return None;
    }
    let v = [-row[1] / norm, row[0] / norm];
    let (phi, psi) = (config.phi_rad(), config.psi_rad());
    let side_of = |theta_deg: f64| -> Option<f64> {
        let (c, s) = (theta_deg.to_radians().cos(), theta_deg.to_radians().sin());
        let d = [c * v[0] - s * v[1], c * v[1] + s * v[0]];
        let sols = design
            .forward_kinematics(phi + h * d[0], psi + h * d[1])
            .ok()?;
        let s = sols
            .iter()
            .filter(|s| design.singularities(&s.config).input_cdf.signum() == branch)
            .min_by(|a, b| {
                a.config
                    .distance(config)
                    .total_cmp(&b.config.distance(config))
            })?;
        Some(
            (s.config.z[0] - config.z[0]) * towards[0] + (s.config.z[1] - config.z[1]) * towards[1],
        )
    };
    let tol = 1e-3 * h * h;
    let sign = |d: f64| {
        if d > tol {
            1
        } else if d < -tol {
            -1
        } else {
            0
        }
    };
    let (plus, minus) = (sign(side_of(0.0)?), sign(side_of(180.0)?));
    if plus == 0 || plus != minus {
        return None;
    }
    let against = [4.0, -4.0, 176.0, 184.0]
        .into_iter()
        .filter_map(side_of)
        .any(|d| sign(d) == -plus);
    (!against).then_some(plus)
}
