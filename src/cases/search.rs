//! The searches the case studies share: a compass (pattern) search in the workspace plane,
//! and the side of an output bound to which regular motion near a singular configuration goes.

use crate::model::{Config, Design};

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
/// singular `config` goes: FK at inputs on a circle of radius `h` around its (φ, ψ), on the
/// same assembly branch, nearest solution; +1 when at least 8 of the 16 displacements P' − P
/// point clearly along `towards` (component > 10⁻³ h², a fold moves to one side to second
/// order) and none clearly against it, −1 the other way, `None` if mixed.
pub fn motion_side(design: &Design, config: &Config, h: f64, towards: [f64; 2]) -> Option<i8> {
    let branch = design.singularities(config).input_cdf.signum();
    let (phi, psi) = (config.phi_rad(), config.psi_rad());
    let (mut along, mut against) = (0, 0);
    for k in 0..16 {
        let t = std::f64::consts::TAU * k as f64 / 16.0;
        let Ok(sols) = design.forward_kinematics(phi + h * t.cos(), psi + h * t.sin()) else {
            continue;
        };
        let Some(s) = sols
            .iter()
            .filter(|s| design.singularities(&s.config).input_cdf.signum() == branch)
            .min_by(|a, b| {
                a.config
                    .distance(config)
                    .total_cmp(&b.config.distance(config))
            })
        else {
            continue;
        };
        let d =
            (s.config.z[0] - config.z[0]) * towards[0] + (s.config.z[1] - config.z[1]) * towards[1];
        if d > 1e-3 * h * h {
            along += 1;
        } else if d < -1e-3 * h * h {
            against += 1;
        }
    }
    match (along, against) {
        (n, 0) if n >= 8 => Some(1),
        (0, n) if n >= 8 => Some(-1),
        _ => None,
    }
}
