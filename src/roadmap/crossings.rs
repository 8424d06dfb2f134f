//! Output singularities crossed along a path on C: sign changes of ACP and BDF (the signed
//! areas of triangles A, C, P and B, D, F, [`Design::singularities`]) counted along the path
//! densified so that no step is longer than a given spacing, the new points projected onto C.
//!
//! Counting at the path's own points only (or, for a graph edge, at its ends only) misses two
//! crossings between the same pair of points; densifying to a spacing that is small against
//! the distance between neighbouring crossings (they are separated along C by the curvature
//! of the output-singularity curves, ≳ W) makes that a tangency case only.

use serde::Serialize;

use crate::model::config::distance;
use crate::model::{Config, Design};

/// What a path crosses.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize)]
pub struct OutputCrossings {
    /// Sign changes of ACP (C on the line AP: leg A–C–P folded flat).
    pub acp: usize,
    /// Sign changes of BDF.
    pub bdf: usize,
    /// acp + bdf: the output singularities crossed.
    pub total: usize,
    /// The working modes passed through in order ("ACP+ BDF−", …, repeats merged).
    pub modes_visited: Vec<String>,
    /// Densified points whose projection onto C failed (their signs were taken at the chord
    /// point, off C).
    pub projection_failures: usize,
}

fn mode_name(s: (bool, bool)) -> String {
    format!(
        "ACP{} BDF{}",
        if s.0 { '+' } else { '−' },
        if s.1 { '+' } else { '−' }
    )
}

/// `path` with points added so that no step is longer than `spacing`, each new point the
/// projection onto C of its chord point (the chord point itself where the projection fails,
/// counted). The path's own points are kept.
pub fn densify_on_c(design: &Design, path: &[[f64; 6]], spacing: f64) -> (Vec<[f64; 6]>, usize) {
    let mut points = Vec::with_capacity(path.len());
    let mut failures = 0;
    if let Some(first) = path.first() {
        points.push(*first);
    }
    for w in path.windows(2) {
        let d = distance(&w[0], &w[1]);
        let k = if spacing > 0.0 && d.is_finite() {
            (d / spacing).ceil().max(1.0) as usize
        } else {
            1
        };
        for j in 1..k {
            let t = j as f64 / k as f64;
            let chord: [f64; 6] = std::array::from_fn(|i| w[0][i] + t * (w[1][i] - w[0][i]));
            points.push(match design.project_onto_c(&chord) {
                Ok(p) => p.z_in_base,
                Err(_) => {
                    failures += 1;
                    chord
                }
            });
        }
        points.push(w[1]);
    }
    (points, failures)
}

/// Counts the output-singularity crossings along `path` at spacing ≤ `spacing`.
pub fn output_crossings(design: &Design, path: &[[f64; 6]], spacing: f64) -> OutputCrossings {
    let signs = |z: &[f64; 6]| {
        let s = design.singularities(&Config { z: *z });
        (s.output_acp > 0.0, s.output_bdf > 0.0)
    };
    let mut out = OutputCrossings::default();
    let Some(first) = path.first() else {
        return out;
    };
    let mut last = signs(first);
    out.modes_visited.push(mode_name(last));
    let mut visit = |s: (bool, bool), out: &mut OutputCrossings| {
        out.acp += usize::from(s.0 != last.0);
        out.bdf += usize::from(s.1 != last.1);
        if s != last {
            out.modes_visited.push(mode_name(s));
        }
        last = s;
    };
    let (points, failures) = densify_on_c(design, path, spacing);
    out.projection_failures = failures;
    for z in &points[1..] {
        visit(signs(z), &mut out);
    }
    out.total = out.acp + out.bdf;
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A loop of C traced in closed form: one assembly branch of the forward kinematics at
    /// fixed ψ as φ turns, as far as it exists.
    fn fk_arc(d: &Design, psi: f64, steps: usize) -> Vec<[f64; 6]> {
        let mut out: Vec<[f64; 6]> = Vec::new();
        for i in 0..=steps {
            let phi = -std::f64::consts::PI + 2.0 * std::f64::consts::PI * i as f64 / steps as f64;
            let Ok(sols) = d.forward_kinematics(phi, psi) else {
                break;
            };
            // Continue the branch nearest the previous point.
            let z = sols
                .iter()
                .map(|s| s.config.z)
                .min_by(|a, b| {
                    let p = out.last().copied().unwrap_or(*a);
                    distance(a, &p).total_cmp(&distance(b, &p))
                })
                .expect("a solution");
            out.push(z);
        }
        out
    }

    #[test]
    fn coarse_counts_agree_with_a_fine_closed_form_trace() {
        let d = Design::builtin("case1").unwrap();
        let mut crossings_seen = 0;
        for psi in [0.4, 1.3, 2.2, -1.0] {
            let fine = fk_arc(&d, psi, 20_000);
            if fine.len() < 100 {
                continue;
            }
            // Ground truth: sign changes at 20 000 closed-form points.
            let truth = output_crossings(&d, &fine, 0.0);
            // The same arc through every 400th point, densified at 0.02 and projected.
            let coarse: Vec<[f64; 6]> = fine.iter().step_by(400).copied().collect();
            let mut coarse = coarse;
            coarse.push(*fine.last().unwrap());
            let counted = output_crossings(&d, &coarse, 0.02);
            assert_eq!(counted.acp, truth.acp, "ψ = {psi}");
            assert_eq!(counted.bdf, truth.bdf, "ψ = {psi}");
            // At its own points only it can miss crossings, never invent them.
            let ends_only = output_crossings(&d, &coarse, 0.0);
            assert!(ends_only.total <= truth.total);
            assert_eq!(counted.projection_failures, 0);
            crossings_seen += truth.total;
        }
        assert!(crossings_seen >= 2, "the arcs cross no output singularity");
    }

    #[test]
    fn an_empty_or_single_point_path_crosses_nothing() {
        let d = Design::builtin("case1").unwrap();
        assert_eq!(output_crossings(&d, &[], 0.02).total, 0);
        let z = d.forward_kinematics(1.0, 2.0).unwrap()[0].config.z;
        let c = output_crossings(&d, &[z], 0.02);
        assert_eq!((c.total, c.modes_visited.len()), (0, 1));
    }
}
