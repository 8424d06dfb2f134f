//! Case 1 as the paper describes it: two IK solutions at one workspace point whose velocity
//! ellipses have aspect ratio 4:1, are perpendicular, *and* lie in different output modes such
//! that every path between them crosses at least two output singularities.
//!
//! - **Mode condition.** The four IK solutions at a point are the four working modes
//!   (signs of ACP and BDF). Those signs are continuous on C away from their zero sets, so a
//!   path between two configurations whose ACP signs differ crosses ACP = 0 (intermediate
//!   value theorem), and likewise for BDF: a pair whose *both* signs differ, (+,+)/(−,−) or
//!   (+,−)/(−,+), crosses at least two output singularities on any path. Only such pairs are
//!   searched. (An earlier search scored every pair and found one differing in one sign
//!   only: a pair that one output singularity can separate, not the paper's case.)
//! - **Search.** For each of the two pair classes: the score (|ln(aspect/4)| twice plus the
//!   relative deviation from 90°) on a workspace grid, every grid cell that is a local
//!   minimum among its eight neighbours refined by a shrinking pattern search; distinct
//!   minima are the candidates.
//! - **Tolerance from Table 1's rounding.** The dimensions are given to three decimals, so
//!   the true design is anywhere within ±0.0005 of each. At a candidate, each dimension is
//!   perturbed by ±0.0005 (the point and the working modes fixed) and the change of the two
//!   aspect ratios and the angle recorded; the tolerance of each quantity is the sum over
//!   dimensions of the larger change (the worst case to first order). A candidate is
//!   *within* when all three deviations are within their tolerances.
//! - **Rule.** The chosen candidate is the one with the smallest normalised deviation
//!   max(|a₁ − 4|/tol₁, |a₂ − 4|/tol₂, |θ − 90°|/tol_θ), within tolerance or not (the
//!   report says which).

use serde::Serialize;

use crate::model::design::DesignParams;
use crate::model::{Config, Design};

use crate::model::VelocityEllipse;

use super::CaseError;
use super::search::pattern_search;

/// Half the last digit of Table 1's dimensions.
pub const TABLE1_ROUNDING: f64 = 0.0005;

/// One candidate pair.
#[derive(Clone, Debug, Serialize)]
pub struct EllipseCandidate {
    /// Workspace point, base frame.
    pub point: [f64; 2],
    /// Working modes (signs of ACP, BDF) of the two configurations.
    pub modes: [[i8; 2]; 2],
    /// The two configurations (start, goal).
    pub configs: [Config; 2],
    /// Their aspect ratios.
    pub aspect_ratios: [f64; 2],
    /// Angle between the major axes, degrees in [0, 90].
    pub angle_deg: f64,
    /// Tolerances of the two aspect ratios and the angle (degrees) from the rounding.
    pub tolerance: [f64; 3],
    /// max of the three deviations over their tolerances (≤ 1: within).
    pub normalised_deviation: f64,
    /// Whether all three deviations are within tolerance.
    pub within_tolerance: bool,
}

/// The search result.
#[derive(Clone, Debug, Serialize)]
pub struct EllipseCandidates {
    /// Every distinct local minimum, best first.
    pub candidates: Vec<EllipseCandidate>,
    /// Index of the chosen one (the first: smallest normalised deviation).
    pub chosen: usize,
    /// The rule, in words.
    pub rule: String,
    /// Aspect ratio sought.
    pub aspect: f64,
    /// Workspace points evaluated.
    pub evaluated: usize,
}

/// The two aspect ratios and the angle between the major axes (degrees, in [0, 90]) of a
/// pair of velocity ellipses; `None` if either is unbounded.
pub fn pair_measure(a: &VelocityEllipse, b: &VelocityEllipse) -> Option<[f64; 3]> {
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
pub fn pair_score(m: &[f64; 3], aspect: f64) -> f64 {
    (m[0] / aspect).ln().abs() + (m[1] / aspect).ln().abs() + (90.0 - m[2]) / 90.0
}

/// (aspect₁, aspect₂, angle°) of the IK solutions with working modes `modes` at `p`.
fn measure(design: &Design, p: [f64; 2], modes: [[i8; 2]; 2]) -> Option<([f64; 3], [Config; 2])> {
    let sols = design.inverse_kinematics(p[0], p[1]).ok()?;
    let sys = design.system();
    let pick = |m: [i8; 2]| sols.iter().find(|s| [s.left, s.right] == m);
    let (a, b) = (pick(modes[0])?, pick(modes[1])?);
    let ea = design.velocity_ellipse(&sys, &a.config).ok()?;
    let eb = design.velocity_ellipse(&sys, &b.config).ok()?;
    Some((pair_measure(&ea, &eb)?, [a.config, b.config]))
}

fn perturbed(p: &DesignParams, i: usize, delta: f64) -> DesignParams {
    let mut values = p.to_array();
    values[i] += delta;
    DesignParams::from_array(values)
}

/// Tolerances of (aspect₁, aspect₂, angle°) at `p` from perturbing each dimension by
/// ±[`TABLE1_ROUNDING`]; `None` if a perturbed design loses the pair.
fn tolerance(design: &Design, p: [f64; 2], modes: [[i8; 2]; 2], at: &[f64; 3]) -> Option<[f64; 3]> {
    let mut tol = [0.0; 3];
    for i in 0..10 {
        let mut worst = [0.0f64; 3];
        for s in [-1.0, 1.0] {
            let d = Design::new(
                "perturbed",
                perturbed(design.params(), i, s * TABLE1_ROUNDING),
            )
            .ok()?;
            let (m, _) = measure(&d, p, modes)?;
            for k in 0..3 {
                worst[k] = worst[k].max((m[k] - at[k]).abs());
            }
        }
        for k in 0..3 {
            tol[k] += worst[k];
        }
    }
    Some(tol)
}

/// The Case 1 candidates (module docs) on a `grid` × `grid` workspace grid.
pub fn ellipse_candidates(
    design: &Design,
    aspect: f64,
    grid: usize,
) -> Result<EllipseCandidates, CaseError> {
    let prm = design.params();
    let reach = prm.l1 + design.coupler_radius();
    let (x0, y0) = (prm.a_x - reach, prm.a_y - reach);
    let step = 2.0 * reach / grid as f64;
    let mut evaluated = 0;
    let mut minima: Vec<([f64; 2], [[i8; 2]; 2], f64)> = Vec::new();
    for modes in [[[1, 1], [-1, -1]], [[1, -1], [-1, 1]]] {
        let at = |i: usize, j: usize| [x0 + (i as f64 + 0.5) * step, y0 + (j as f64 + 0.5) * step];
        let cells: Vec<Vec<Option<f64>>> = (0..grid)
            .map(|i| {
                (0..grid)
                    .map(|j| measure(design, at(i, j), modes).map(|(m, _)| pair_score(&m, aspect)))
                    .collect()
            })
            .collect();
        evaluated += grid * grid;
        for i in 0..grid {
            for j in 0..grid {
                let Some(v) = cells[i][j] else { continue };
                let is_min = (-1i64..=1).all(|di| {
                    (-1i64..=1).all(|dj| {
                        let (a, b) = (i as i64 + di, j as i64 + dj);
                        if (di, dj) == (0, 0)
                            || a < 0
                            || b < 0
                            || a >= grid as i64
                            || b >= grid as i64
                        {
                            return true;
                        }
                        cells[a as usize][b as usize].is_none_or(|w| w >= v)
                    })
                });
                if !is_min {
                    continue;
                }
                let (p, best) = pattern_search(
                    at(i, j),
                    v,
                    step,
                    1e-10 * reach,
                    |s: &f64| *s,
                    |q| measure(design, q, modes).map(|(m, _)| pair_score(&m, aspect)),
                    &mut evaluated,
                );
                if !minima
                    .iter()
                    .any(|(q, m, _)| *m == modes && (q[0] - p[0]).hypot(q[1] - p[1]) < 1e-6 * reach)
                {
                    minima.push((p, modes, best));
                }
            }
        }
    }
    let mut candidates: Vec<EllipseCandidate> = minima
        .into_iter()
        .filter_map(|(p, modes, _)| {
            let (m, configs) = measure(design, p, modes)?;
            let tol = tolerance(design, p, modes, &m)?;
            let dev = [(m[0] - aspect).abs(), (m[1] - aspect).abs(), 90.0 - m[2]];
            let normalised = (0..3)
                .map(|k| {
                    if tol[k] > 0.0 {
                        dev[k] / tol[k]
                    } else {
                        f64::INFINITY
                    }
                })
                .fold(0.0, f64::max);
            Some(EllipseCandidate {
                point: p,
                modes,
                configs,
                aspect_ratios: [m[0], m[1]],
                angle_deg: m[2],
                tolerance: tol,
                normalised_deviation: normalised,
                within_tolerance: normalised <= 1.0,
            })
        })
        .collect();
    if candidates.is_empty() {
        return Err(CaseError::NoEllipsePair);
    }
    candidates.sort_by(|a, b| a.normalised_deviation.total_cmp(&b.normalised_deviation));
    Ok(EllipseCandidates {
        candidates,
        chosen: 0,
        rule: "among the pairs whose working modes differ in both signs (so every path between \
               them crosses ACP = 0 and BDF = 0), the local minimum with the smallest \
               max(|a₁ − 4|/tol₁, |a₂ − 4|/tol₂, |θ − 90°|/tol_θ), tolerances from perturbing \
               each Table 1 dimension by ±0.0005"
            .into(),
        aspect,
        evaluated,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// d(x, y)/d(φ, ψ) by central differences of closed-form FK on `branch` (not the
    /// implicit-function Jacobian the search uses).
    fn fd_jacobian(d: &Design, c: &Config, branch: i8) -> [[f64; 2]; 2] {
        let h = 1e-6;
        let p = |phi: f64, psi: f64| d.fk_on_branch(phi, psi, branch).unwrap().z;
        let (phi, psi) = (c.phi_rad(), c.psi_rad());
        let (a, b) = (p(phi + h, psi), p(phi - h, psi));
        let (e, f) = (p(phi, psi + h), p(phi, psi - h));
        [
            [(a[0] - b[0]) / (2.0 * h), (e[0] - f[0]) / (2.0 * h)],
            [(a[1] - b[1]) / (2.0 * h), (e[1] - f[1]) / (2.0 * h)],
        ]
    }

    /// The paper's Table 1 facts for Case 1, from an independent route: at the chosen
    /// workspace point the two configurations differ in both working-mode signs (read from
    /// the joints: ACP = cross(C − A, P − C), BDF = cross(D − B, F − D)), and their velocity
    /// ellipses, from a finite-difference Jacobian of closed-form FK, have aspect 4:1 and
    /// perpendicular major axes within the tolerances Table 1's rounding allows.
    #[test]
    fn case1_pair_has_table1_s_ellipses_by_finite_differences() {
        let d = Design::builtin("case1").unwrap();
        let r = ellipse_candidates(&d, 4.0, 60).unwrap();
        let c = &r.candidates[r.chosen];
        assert!(c.within_tolerance, "{c:?}");
        let cross = |a: [f64; 2], b: [f64; 2]| a[0] * b[1] - a[1] * b[0];
        let sub = |a: [f64; 2], b: [f64; 2]| [a[0] - b[0], a[1] - b[1]];
        let mut signs = Vec::new();
        let mut axes = Vec::new();
        for cfg in &c.configs {
            assert!((cfg.z[0] - c.point[0]).abs() < 1e-12 && (cfg.z[1] - c.point[1]).abs() < 1e-12);
            let j = d.joints(cfg);
            let acp = cross(sub(j.c, j.a), sub(j.p, j.c)).signum();
            let bdf = cross(sub(j.d, j.b), sub(j.f, j.d)).signum();
            let branch = cross(sub(j.f, j.c), sub(j.f, j.d)).signum() as i8;
            signs.push((acp, bdf));
            let e = VelocityEllipse::from_jacobian(&fd_jacobian(&d, cfg, branch));
            axes.push((e.semi_major / e.semi_minor, e.major_axis_angle_rad));
        }
        assert!(
            signs[0].0 != signs[1].0 && signs[0].1 != signs[1].1,
            "{signs:?}"
        );
        // 4:1 both. (Table 1's rounding leaves the first aspect loose: its tolerance is about
        // 3.8, so 4.000 is an equation the search solves, not a sharp fact of the table.)
        // The search solves the two aspect equations at one point, so the
        // finite-difference ellipses must show 4.000 (differences at h = 1e-6: ~1e-9 relative,
        // amplified by the conditioning of σ₂ near a bound; 1e-5 is ample).
        for (aspect, _) in &axes {
            assert!((aspect - 4.0).abs() < 1e-5, "aspect {aspect}");
        }
        // The axes are perpendicular to within the rounding of Table 1's dimensions (the
        // search's tolerance), and the search's own angle is the one the differences give.
        let mut between = (axes[0].1 - axes[1].1).abs().to_degrees() % 180.0;
        if between > 90.0 {
            between = 180.0 - between;
        }
        assert!(
            (between - c.angle_deg).abs() < 1e-4,
            "{between} vs {}",
            c.angle_deg
        );
        assert!(
            (between - 90.0).abs() <= c.tolerance[2],
            "axes {between}° apart (tolerance {}°)",
            c.tolerance[2]
        );
        // Best first.
        for w in r.candidates.windows(2) {
            assert!(w[0].normalised_deviation <= w[1].normalised_deviation);
        }
    }
}
