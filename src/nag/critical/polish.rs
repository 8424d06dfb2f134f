//! One class per solution, whatever route its path took: every finite end point that double
//! precision left singular is refined once more at the target in double-double precision and
//! classified by that refinement.
//!
//! Why: the large critical points of a segment (|x| ~ 10³–10⁴, κ ~ 10⁷–10⁹) are nonsingular,
//! but double precision's Newton updates stall near u·κ ≈ 10⁻⁹–10⁻⁷, above `accept_tol`, so
//! whether a path's end refined below it depended on where the path arrived from: between two
//! generic starts (seeds 1 and 2 of `ClearanceSolver`) 30 of 2000 bench segments had a
//! different number of nonsingular interior solutions (35 or 33 of 36), and between builds the
//! rounding moved 17–23 of them. A nonsingular root converges quadratically in double-double
//! from there and its κ, evaluated at the refined point, is the point's own: the class
//! (nonsingular if the double-double Newton converges, contracting fourfold per step, and κ is
//! below [`PRECISE_SINGULAR_CONDITION`] = 10¹⁵, where double-double still leaves 17 digits;
//! singular otherwise) no longer depends on the path, its seed or the build. Points with κ
//! between 10¹⁰ and 10¹⁵, always singular in double precision, are nonsingular by this rule.
//! A true multiple root or a point at infinity converges linearly and stays singular.

use super::super::C64;
use super::super::precise::{PRECISE_SINGULAR_CONDITION, PreciseOptions, polish_precisely};
use super::super::solve::{PathStatus, SolveResult};
use super::DistanceSolver;
use super::equations::to_chart;

impl DistanceSolver {
    /// Refines every finite singular end point of `result` at `target` in double-double
    /// ([`polish_precisely`], from its affine solution put in the system's chart) and marks it
    /// nonsingular where that converges with κ below [`PRECISE_SINGULAR_CONDITION`] (module
    /// docs).
    pub(super) fn polish_singular(&self, result: &mut SolveResult, target: &[C64]) {
        for p in result.paths.iter_mut() {
            if !matches!(p.status, PathStatus::Singular { .. }) {
                continue;
            }
            let Some(solution) = p.solution.as_ref() else {
                continue;
            };
            let x = to_chart(solution, &self.coords, &self.charts);
            let Ok(end) = polish_precisely(&self.system, target, &x, &PreciseOptions::default())
            else {
                continue;
            };
            if end.condition >= PRECISE_SINGULAR_CONDITION {
                continue;
            }
            let Some(solution) = self
                .coords
                .dehomogenize(&end.x, self.options.at_infinity_tol)
            else {
                continue;
            };
            p.status = PathStatus::Nonsingular;
            p.solution = Some(solution);
            p.condition = end.condition;
            p.residual = end.residual;
            p.endpoint = end.x;
        }
    }
}
