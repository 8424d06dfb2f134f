//! Case 2 as first searched, kept as a comparison for [`super::ceiling_floor`]: along every
//! output-singularity curve, only the points whose workspace image has a horizontal tangent
//! are classified by the side regular motion takes locally (below: a *ceiling*, above: a
//! *floor*, [`super::search::motion_side`]); the ceiling/floor pair closest in the workspace
//! is the result, start and goal regular configurations just inside each bound (IK at
//! P ∓ δ·ŷ, the solution nearest the singular configuration). Tangent points say nothing of
//! how long two bounds run on top of each other, and the pair need not lie in different
//! output modes; `fivebar demo case2` reports this pair's gap beside the arc search's so the
//! two can be compared.

use serde::Serialize;

use crate::model::{Config, Design};

use super::CaseError;
use super::search::motion_side;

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
/// −Δy for input steps along ker J (same FK branch, [`motion_side`]), `None` if mixed.
fn bound_side(
    design: &Design,
    system: &crate::model::FiveBarSystem,
    config: &Config,
    h: f64,
) -> Option<i8> {
    motion_side(design, system, config, h, [0.0, -1.0])
}

/// Case 2: the closest ceiling/floor pair in the workspace.
pub fn ceiling_and_floor(design: &Design) -> Result<CeilingFloorCase, CaseError> {
    let curves = design.singular_curves(2880);
    let scale = design.length_scale();
    let system = design.system();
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
                if let Some(side) = bound_side(design, &system, &c, 0.02) {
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
