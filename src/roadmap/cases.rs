//! The paper's two case studies as searches, not numbers.
//!
//! - **Case 1** (perpendicular ellipses at a shared workspace point): over a grid of the
//!   workspace, every pair of IK solutions at one point is scored by how far its velocity
//!   ellipses are from being perpendicular with aspect ratio 4:1 each; the best cells are
//!   refined by a shrinking pattern search. Start and goal are the two IK solutions.
//! - **Case 2** (a ceiling and a floor): along every output-singularity curve, the points
//!   whose workspace image has a horizontal tangent are classified by the side regular
//!   motion takes locally (below: a *ceiling*, above: a *floor*, found by perturbing the
//!   inputs). The ceiling/floor pair closest in the workspace is the case; start and goal
//!   are regular configurations just inside each bound (IK at P ∓ δ·ŷ, the solution nearest
//!   the singular configuration).

use serde::Serialize;

use crate::model::{Config, Design, VelocityEllipse};

/// Why a case search found nothing.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CaseError {
    /// No workspace point has two IK solutions with finite ellipses.
    #[error("no workspace point with two IK solutions and regular velocity ellipses was found")]
    NoEllipsePair,
    /// No ceiling/floor pair.
    #[error("no ceiling/floor pair: {0}")]
    NoCeilingFloor(String),
}

/// The Case 1 result.
#[derive(Clone, Debug, Serialize)]
pub struct EllipseCase {
    /// The workspace point (base frame).
    pub point: [f64; 2],
    /// The first IK configuration (start).
    pub start: Config,
    /// The second (goal).
    pub goal: Config,
    /// Their ellipses.
    pub ellipses: [VelocityEllipse; 2],
    /// Angle between the major axes, degrees in [0, 90].
    pub angle_between_deg: f64,
    /// The score (0 for exactly perpendicular 4:1 pairs).
    pub score: f64,
    /// Workspace points evaluated.
    pub evaluated: usize,
}

/// The two aspect ratios and the angle between the major axes (degrees, in [0, 90]) of a
/// pair of velocity ellipses; `None` if either is unbounded.
pub(crate) fn pair_measure(a: &VelocityEllipse, b: &VelocityEllipse) -> Option<[f64; 3]> {
    let (ra, rb) = (a.aspect_ratio?, b.aspect_ratio?);
    if !(ra.is_finite() && rb.is_finite()) {
        return None;
    }
    let mut d = (a.major_axis_angle_rad - b.major_axis_angle_rad).abs() % std::f64::consts::PI;
    if d > std::f64::consts::FRAC_PI_2 {
        d = std::f64::consts::PI - d;
    }
    Some([ra, rb, d.to_degrees()])
}

/// How far a measured pair ([`pair_measure`]) is from two perpendicular `aspect`:1 ellipses:
/// |ln(a₁/aspect)| + |ln(a₂/aspect)| + (90° − angle)/90° (0 when exact).
pub(crate) fn pair_score(m: &[f64; 3], aspect: f64) -> f64 {
    (m[0] / aspect).ln().abs() + (m[1] / aspect).ln().abs() + (90.0 - m[2]) / 90.0
}

/// A compass search in the plane from `start` (whose evaluation is `at_start`): try ±`step`
/// along each axis, move to any better point, halve the step when none is better, stop below
/// `min_step`. `eval` is `None` where the objective is undefined; `evaluated` counts calls.
pub(crate) fn pattern_search<T>(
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

type Best = (f64, f64, [f64; 2], usize, usize);

fn best_pair_at(
    design: &Design,
    sys: &crate::model::FiveBarSystem,
    p: [f64; 2],
    aspect: f64,
) -> Option<Best> {
    let sols = design.inverse_kinematics(p[0], p[1]).ok()?;
    let es: Vec<Option<VelocityEllipse>> = sols
        .iter()
        .map(|s| design.velocity_ellipse(sys, &s.config).ok())
        .collect();
    let mut best: Option<Best> = None;
    for i in 0..sols.len() {
        for j in i + 1..sols.len() {
            let (Some(a), Some(b)) = (&es[i], &es[j]) else {
                continue;
            };
            if let Some(m) = pair_measure(a, b) {
                let s = pair_score(&m, aspect);
                if best.is_none_or(|bb| s < bb.0) {
                    best = Some((s, m[2], p, i, j));
                }
            }
        }
    }
    best
}

/// Case 1: the workspace point where two IK solutions have the most nearly perpendicular
/// ellipses of aspect ratio `aspect` (the paper's is 4).
pub fn perpendicular_ellipses(
    design: &Design,
    aspect: f64,
    grid: usize,
) -> Result<EllipseCase, CaseError> {
    let sys = design.system();
    let p = design.params();
    let reach = p.l1 + design.coupler_radius();
    let (x0, y0) = (p.a_x - reach, p.a_y - reach);
    let step = 2.0 * reach / grid as f64;
    let mut evaluated = 0;
    let mut cells: Vec<Best> = Vec::new();
    for i in 0..grid {
        for j in 0..grid {
            let q = [x0 + (i as f64 + 0.5) * step, y0 + (j as f64 + 0.5) * step];
            evaluated += 1;
            if let Some(b) = best_pair_at(design, &sys, q, aspect) {
                cells.push(b);
            }
        }
    }
    cells.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut best: Option<Best> = None;
    // Refine the 8 best cells by pattern search (the score is continuous away from the
    // workspace bounds and the IK-solution count changes).
    for seed in cells.iter().take(8) {
        let (_, cur) = pattern_search(
            seed.2,
            *seed,
            step,
            1e-9 * reach,
            |b: &Best| b.0,
            |q| best_pair_at(design, &sys, q, aspect),
            &mut evaluated,
        );
        if best.is_none_or(|b| cur.0 < b.0) {
            best = Some(cur);
        }
    }
    let (score, angle, q, i, j) = best.ok_or(CaseError::NoEllipsePair)?;
    let sols = design
        .inverse_kinematics(q[0], q[1])
        .map_err(|_| CaseError::NoEllipsePair)?;
    let (a, b) = (sols[i].config, sols[j].config);
    let ea = design
        .velocity_ellipse(&sys, &a)
        .map_err(|_| CaseError::NoEllipsePair)?;
    let eb = design
        .velocity_ellipse(&sys, &b)
        .map_err(|_| CaseError::NoEllipsePair)?;
    Ok(EllipseCase {
        point: q,
        start: a,
        goal: b,
        ellipses: [ea, eb],
        angle_between_deg: angle,
        score,
        evaluated,
    })
}

/// One point of an output bound.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct BoundPoint {
    /// The singular configuration.
    pub config: Config,
    /// Which family: "ACP" or "BDF".
    pub family: &'static str,
    /// Index of the polyline in its family.
    pub curve: usize,
    /// +1 ceiling (motion below), −1 floor (motion above).
    pub side: i8,
}

/// The Case 2 result.
#[derive(Clone, Debug, Serialize)]
pub struct CeilingFloorCase {
    /// The ceiling point.
    pub ceiling: BoundPoint,
    /// The floor point.
    pub floor: BoundPoint,
    /// Their distance in the workspace.
    pub workspace_gap: f64,
    /// Start: regular, just below the ceiling.
    pub start: Config,
    /// Goal: regular, just above the floor.
    pub goal: Config,
    /// The offset δ used.
    pub offset: f64,
    /// Candidate bound points found (ceilings, floors).
    pub candidates: [usize; 2],
}

/// Which side of its bound the regular motion near a singular `config` takes: the sign of
/// −Δy over inputs perturbed on a small circle (same FK branch), `None` if mixed.
fn bound_side(design: &Design, config: &Config, h: f64) -> Option<i8> {
    motion_side(design, config, h, [0.0, -1.0])
}

/// The side, along the workspace direction `towards`, to which regular motion near a
/// singular `config` goes: FK at inputs on a circle of radius `h` around its (φ, ψ), on the
/// same assembly branch, nearest solution; +1 when at least 8 of the 16 displacements P' − P
/// point clearly along `towards` (component > 10⁻³ h², a fold moves to one side to second
/// order) and none clearly against it, −1 the other way, `None` if mixed.
pub(crate) fn motion_side(
    design: &Design,
    config: &Config,
    h: f64,
    towards: [f64; 2],
) -> Option<i8> {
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

/// Case 2: the closest ceiling/floor pair in the workspace.
pub fn ceiling_and_floor(design: &Design) -> Result<CeilingFloorCase, CaseError> {
    let curves = design.singular_curves(2880);
    let scale = design.length_scale();
    let mut ceilings = Vec::new();
    let mut floors = Vec::new();
    for (family, lines) in [("ACP", &curves.output_acp), ("BDF", &curves.output_bdf)] {
        for (ci, line) in lines.iter().enumerate() {
            for w in line.windows(3) {
                // Horizontal tangent of the workspace image: y has a local extremum.
                let (ya, yb, yc) = (w[0].z[1], w[1].z[1], w[2].z[1]);
                let extremum =
                    (yb - ya) * (yc - yb) <= 0.0 && (ya - yb).abs() + (yc - yb).abs() > 0.0;
                if !extremum {
                    continue;
                }
                let c = w[1];
                if let Some(side) = bound_side(design, &c, 0.02) {
                    let bp = BoundPoint {
                        config: c,
                        family,
                        curve: ci,
                        side,
                    };
                    // A ceiling is a local maximum of y along the bound with motion below.
                    if side == 1 && yb >= ya && yb >= yc {
                        ceilings.push(bp);
                    } else if side == -1 && yb <= ya && yb <= yc {
                        floors.push(bp);
                    }
                }
            }
        }
    }
    if ceilings.is_empty() || floors.is_empty() {
        return Err(CaseError::NoCeilingFloor(format!(
            "{} ceilings and {} floors on the output bounds",
            ceilings.len(),
            floors.len()
        )));
    }
    let mut best: Option<(f64, BoundPoint, BoundPoint)> = None;
    for c in &ceilings {
        for f in &floors {
            let gap = (c.config.z[0] - f.config.z[0]).hypot(c.config.z[1] - f.config.z[1]);
            if best.as_ref().is_none_or(|b| gap < b.0) {
                best = Some((gap, *c, *f));
            }
        }
    }
    let (gap, ceiling, floor) = best.expect("non-empty");
    let offset = 0.02 * scale;
    let inside = |b: &BoundPoint, dy: f64| -> Result<Config, CaseError> {
        let p = [b.config.z[0], b.config.z[1] + dy];
        let sols = design
            .inverse_kinematics(p[0], p[1])
            .map_err(|e| CaseError::NoCeilingFloor(format!("no IK just inside the bound: {e}")))?;
        sols.iter()
            .map(|s| s.config)
            .min_by(|a, c| a.distance(&b.config).total_cmp(&c.distance(&b.config)))
            .ok_or_else(|| CaseError::NoCeilingFloor("no IK just inside the bound".into()))
    };
    Ok(CeilingFloorCase {
        start: inside(&ceiling, -offset)?,
        goal: inside(&floor, offset)?,
        ceiling,
        floor,
        workspace_gap: gap,
        offset,
        candidates: [ceilings.len(), floors.len()],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn case1_has_a_perpendicular_four_to_one_pair() {
        let d = Design::builtin("case1").unwrap();
        let c = perpendicular_ellipses(&d, 4.0, 60).unwrap();
        // Independent check of what the search claims, from the ellipses themselves.
        let [a, b] = c.ellipses;
        let (ra, rb) = (a.aspect_ratio.unwrap(), b.aspect_ratio.unwrap());
        assert!(
            (ra - 4.0).abs() < 0.1 && (rb - 4.0).abs() < 0.1,
            "aspects {ra} {rb}"
        );
        assert!(
            (c.angle_between_deg - 90.0).abs() < 2.0,
            "angle {}",
            c.angle_between_deg
        );
        // Same workspace point, different configurations, both on C.
        assert!(
            (c.start.z[0] - c.goal.z[0]).abs() < 1e-9 && (c.start.z[1] - c.goal.z[1]).abs() < 1e-9
        );
        assert!(c.start.distance(&c.goal) > 0.1);
        let sys = d.system();
        assert!(d.relative_residual(&sys, &c.start) < 1e-10);
        // Different output modes: the working-mode signs differ.
        let (s, g) = (d.singularities(&c.start), d.singularities(&c.goal));
        assert!(
            s.output_acp.signum() != g.output_acp.signum()
                || s.output_bdf.signum() != g.output_bdf.signum()
        );
    }

    #[test]
    fn case2_ceiling_and_floor_bound_y_from_opposite_sides() {
        let d = Design::builtin("case2").unwrap();
        let c = ceiling_and_floor(&d).unwrap();
        assert_eq!(c.ceiling.side, 1);
        assert_eq!(c.floor.side, -1);
        // Start below the ceiling and goal above the floor, by the offset.
        assert!((c.ceiling.config.z[1] - c.start.z[1] - c.offset).abs() < 1e-9);
        assert!((c.goal.z[1] - c.floor.config.z[1] - c.offset).abs() < 1e-9);
        // The bounds are output-singular; start and goal are regular.
        let s = d.singularities(&c.ceiling.config);
        assert!(s.output_acp.abs().min(s.output_bdf.abs()) < 1e-9);
        let sys = d.system();
        for cfg in [c.start, c.goal] {
            assert!(d.relative_residual(&sys, &cfg) < 1e-10);
            assert!(d.velocity_ellipse(&sys, &cfg).unwrap().semi_minor > 0.0);
        }
    }
}
