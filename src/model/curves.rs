//! The singularity curves of C as polylines of configurations, in closed form.
//!
//! Each singular set is a curve on the surface C. It is traced by one angle `t` over a full
//! turn, and at each `t` the remaining joints come from one circle intersection, which has two
//! branches:
//! - input singularities (C, D, F collinear): `t = φ`, D on the circle about B (radius l3) at
//!   distance l2 + l4 or |l2 − l4| from C;
//! - output singularities A, C, P collinear: `t = φ`, P = C ± |CP| e(φ), D from F;
//! - output singularities B, D, F collinear: `t = ψ`, F = D ± l4 e(ψ), C from F.
//!
//! Where the intersection stops existing the two branches meet (the circles are tangent). The
//! boundary is found by bisection and each run of `t` becomes one closed polyline: branch 0
//! forward, branch 1 back. A run over the whole turn gives two closed polylines. All points are
//! exact configurations on C (up to rounding); the tests check F(z) ≈ 0 and the collinearity.
//!
//! Everything is in the base frame, like the rest of the public API.

use super::config::Config;
use super::design::Design;
use super::kinematics::circle_intersections;

/// One curve: configurations in order, closed when the first equals the last.
pub type Polyline = Vec<Config>;

/// All singularity curves of a design.
#[derive(Clone, Debug, Default)]
pub struct SingularCurves {
    /// Input singularities (C, D, F collinear; g = 0).
    pub input: Vec<Polyline>,
    /// Output singularities with A, C, P collinear.
    pub output_acp: Vec<Polyline>,
    /// Output singularities with B, D, F collinear.
    pub output_bdf: Vec<Polyline>,
}

impl SingularCurves {
    /// Total number of configurations on all curves.
    pub fn len(&self) -> usize {
        self.input
            .iter()
            .chain(&self.output_acp)
            .chain(&self.output_bdf)
            .map(Vec::len)
            .sum()
    }

    /// Whether there are no curves at all.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// The canonical-frame joints (C, D, F) of a family at angle `t`, both branches, or `None`
/// where the circle intersection does not exist.
type Family<'a> = Box<dyn Fn(f64) -> Option<[[[f64; 2]; 3]; 2]> + 'a>;

impl Design {
    /// The singularity curves, each family traced at `samples` angles per turn (at least 16)
    /// plus the bisected end points of every run, refined so that consecutive points are at
    /// most 1 % of the length scale apart.
    pub fn singular_curves(&self, samples: usize) -> SingularCurves {
        self.singular_curves_with_gap(samples, 0.01 * self.length_scale())
    }

    /// [`Self::singular_curves`] with consecutive points at most `max_gap` apart in R⁶
    /// (bisection of the curve parameter, at most 2¹⁴ pieces per sample interval).
    pub fn singular_curves_with_gap(&self, samples: usize, max_gap: f64) -> SingularCurves {
        let samples = samples.max(16);
        let gap = if max_gap.is_finite() && max_gap > 0.0 {
            max_gap
        } else {
            0.01 * self.length_scale()
        };
        let p = *self.params();
        let b = [self.ground_length(), 0.0];
        let rho = self.coupler_radius();
        let e = |t: f64| [t.cos(), t.sin()];
        let mut curves = SingularCurves::default();

        // Input: |C − D| = l2 ± l4, F on the line CD.
        for (len, sign) in [
            (p.l2 + p.l4, 1.0),
            ((p.l2 - p.l4).abs(), (p.l2 - p.l4).signum()),
        ] {
            if len <= 0.0 {
                continue;
            }
            let fam: Family = Box::new(move |t| {
                let c = [p.l1 * t.cos(), p.l1 * t.sin()];
                let ds = circle_intersections(c, len, b, p.l3).ok()?;
                Some(ds.map(|d| {
                    let n = (d[0] - c[0]).hypot(d[1] - c[1]);
                    let f = [
                        c[0] + sign * p.l2 * (d[0] - c[0]) / n,
                        c[1] + sign * p.l2 * (d[1] - c[1]) / n,
                    ];
                    [c, d, f]
                }))
            });
            curves.input.extend(self.trace(&fam, samples, gap));
        }

        // Output A, C, P: P − C = s ρ e(φ); F from C and P; D from F.
        if rho > 0.0 {
            let s2 = p.p * p.p + p.q * p.q;
            for s in [1.0, -1.0] {
                let fam: Family = Box::new(move |t| {
                    let u_dir = e(t);
                    let c = [p.l1 * u_dir[0], p.l1 * u_dir[1]];
                    let pc = [s * rho * u_dir[0], s * rho * u_dir[1]];
                    let u = [
                        (p.p * pc[0] + p.q * pc[1]) / s2,
                        (p.p * pc[1] - p.q * pc[0]) / s2,
                    ];
                    let f = [c[0] + p.l2 * u[0], c[1] + p.l2 * u[1]];
                    let ds = circle_intersections(b, p.l3, f, p.l4).ok()?;
                    Some(ds.map(|d| [c, d, f]))
                });
                curves.output_acp.extend(self.trace(&fam, samples, gap));
            }
        }

        // Output B, D, F: F − D = s l4 e(ψ); C from F.
        for s in [1.0, -1.0] {
            let fam: Family = Box::new(move |t| {
                let u_dir = e(t);
                let d = [b[0] + p.l3 * u_dir[0], p.l3 * u_dir[1]];
                let f = [d[0] + s * p.l4 * u_dir[0], d[1] + s * p.l4 * u_dir[1]];
                let cs = circle_intersections([0.0, 0.0], p.l1, f, p.l2).ok()?;
                Some(cs.map(|c| [c, d, f]))
            });
            curves.output_bdf.extend(self.trace(&fam, samples, gap));
        }
        curves
    }

    /// The configuration (base frame) of canonical joints C, D, F (P placed from C and F).
    pub(crate) fn config_from_cdf(&self, [c, d, f]: [[f64; 2]; 3]) -> Config {
        let p = self.params();
        let b_x = self.ground_length();
        let u = [(f[0] - c[0]) / p.l2, (f[1] - c[1]) / p.l2];
        let pp = [
            c[0] + p.p * u[0] - p.q * u[1],
            c[1] + p.q * u[0] + p.p * u[1],
        ];
        let zc = [
            pp[0],
            pp[1],
            c[0] / p.l1,
            c[1] / p.l1,
            (d[0] - b_x) / p.l3,
            d[1] / p.l3,
        ];
        Config {
            z: self.frame().z_to_base(&zc),
        }
    }

    fn trace(&self, fam: &Family, samples: usize, gap: f64) -> Vec<Polyline> {
        let step = std::f64::consts::TAU / samples as f64;
        let t_at = |k: usize| k as f64 * step;
        let ok: Vec<bool> = (0..samples).map(|k| fam(t_at(k)).is_some()).collect();
        let to_config = |cdf| self.config_from_cdf(cdf);
        if ok.iter().all(|&v| v) {
            // Two closed loops over the whole turn (t = 2π closes them).
            let ts: Vec<f64> = (0..=samples).map(t_at).collect();
            let pts = self.refine(fam, &ts, gap);
            return (0..2)
                .map(|branch| pts.iter().map(|b| to_config(b[branch])).collect())
                .collect();
        }
        let Some(start) = ok.iter().position(|&v| !v) else {
            return Vec::new();
        };
        // Walk once round from an infeasible sample; each feasible run is bracketed.
        let mut lines = Vec::new();
        let mut k = 0;
        while k < samples {
            let idx = (start + k) % samples;
            if ok[idx] {
                k += 1;
                continue;
            }
            // Infeasible at k; find the next run.
            let mut run = Vec::new();
            let mut j = k + 1;
            while j < samples && ok[(start + j) % samples] {
                run.push(start + j);
                j += 1;
            }
            if !run.is_empty() {
                let t_first = t_at(run[0]);
                let t_last = t_at(*run.last().expect("non-empty"));
                let t_begin = bisect(fam, t_first - step, t_first);
                let t_end = bisect(fam, t_last + step, t_last);
                let ts: Vec<f64> = std::iter::once(t_begin)
                    .chain(run.iter().map(|&r| t_at(r)))
                    .chain(std::iter::once(t_end))
                    .collect();
                let pts = self.refine(fam, &ts, gap);
                let mut line: Polyline = pts.iter().map(|b| to_config(b[0])).collect();
                line.extend(pts.iter().rev().map(|b| to_config(b[1])));
                line.push(line[0]);
                lines.push(line);
            }
            k = j;
        }
        lines
    }
}

impl Design {
    /// The family at each `t`, with points inserted by bisection of `t` wherever consecutive
    /// configurations are more than `gap` apart (near the turning points a branch moves like
    /// √(t − t*), so uniform `t` leaves gaps there).
    fn refine(&self, fam: &Family, ts: &[f64], gap: f64) -> Vec<[[[f64; 2]; 3]; 2]> {
        let far = |a: &[[[f64; 2]; 3]; 2], b: &[[[f64; 2]; 3]; 2]| {
            (0..2).any(|k| {
                self.config_from_cdf(a[k])
                    .distance(&self.config_from_cdf(b[k]))
                    > gap
            })
        };
        let mut out = Vec::with_capacity(ts.len());
        let mut prev: Option<(f64, [[[f64; 2]; 3]; 2])> = None;
        for &t in ts {
            let Some(cur) = fam(t) else { continue };
            if let Some((t0, p0)) = prev {
                // Depth-first subdivision of (t0, t], at most 2^12 pieces.
                let mut stack = vec![(t, cur, 0u32)];
                let mut left = (t0, p0);
                while let Some((t1, p1, depth)) = stack.pop() {
                    let mid = 0.5 * (left.0 + t1);
                    match fam(mid) {
                        Some(pm) if depth < 14 && far(&left.1, &p1) => {
                            stack.push((t1, p1, depth + 1));
                            stack.push((mid, pm, depth + 1));
                        }
                        _ => {
                            out.push(p1);
                            left = (t1, p1);
                        }
                    }
                }
            } else {
                out.push(cur);
            }
            prev = Some((t, cur));
        }
        out
    }
}

/// The feasible end of [infeasible, feasible] to rounding, by bisection on t.
fn bisect(fam: &Family, mut t_out: f64, mut t_in: f64) -> f64 {
    for _ in 0..60 {
        let mid = 0.5 * (t_out + t_in);
        if mid == t_out || mid == t_in {
            break;
        }
        if fam(mid).is_some() {
            t_in = mid;
        } else {
            t_out = mid;
        }
    }
    t_in
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(design: &Design) {
        let curves = design.singular_curves(720);
        let system = design.system();
        let scale = design.length_scale();
        assert!(
            !curves.input.is_empty(),
            "{}: no input curves",
            design.name()
        );
        assert!(!curves.output_acp.is_empty() && !curves.output_bdf.is_empty());
        // Each point is on C and on its own singular set; tolerance: rounding of length² terms.
        let tol = 1e-9 * scale * scale;
        for (lines, pick) in [
            (&curves.input, 0usize),
            (&curves.output_acp, 1),
            (&curves.output_bdf, 2),
        ] {
            for line in lines.iter() {
                assert!(line.len() >= 3);
                for c in line {
                    assert!(design.relative_residual(&system, c) < 1e-10);
                    let s = design.singularities(c);
                    let v = [s.input_cdf, s.output_acp, s.output_bdf][pick];
                    assert!(v.abs() < tol, "{}: family {pick} value {v}", design.name());
                }
                // Consecutive points are close: no jumps across the surface.
                for w in line.windows(2) {
                    assert!(w[0].distance(&w[1]) < 0.2 * scale, "jump in family {pick}");
                }
            }
        }
    }

    #[test]
    fn curves_lie_on_c_and_on_their_singular_sets() {
        for name in ["case1", "case2"] {
            check(&Design::builtin(name).expect("builtin"));
        }
    }

    #[test]
    fn g_vanishes_on_the_input_curves() {
        let design = Design::builtin("case2").expect("builtin");
        let system = design.system();
        let curves = design.singular_curves(360);
        let scale = design.length_scale();
        for c in curves.input.iter().flatten() {
            let g = design.g(&system, c);
            assert!(g.abs() < 1e-8 * scale.powi(4), "g = {g}");
        }
    }
}
