//! Case 2 as the paper describes it: a *ceiling arc* of one output mode and a *floor arc* of
//! another "nearly on top" of it, searched along whole arcs of the output bounds rather than
//! at their horizontal-tangent points only ([`super::tangent_points`], kept for
//! comparison).
//!
//! - **Arcs.** Each output-singularity curve (A, C, P or B, D, F collinear), mapped to the
//!   workspace, is a fold of the workspace: regular motion near a point of it goes to one
//!   side only (FK at input steps along ker J, displacements along the curve's normal:
//!   [`super::search::motion_side`]). Maximal runs of
//!   points with the same side and monotone x are the arcs: *ceilings* (motion below) and
//!   *floors* (motion above).
//! - **Modes.** The two output modes that meet along an arc are the working modes of the
//!   regular configurations beside it: the sign of the vanishing function either way, the
//!   other sign as at the arc (a fold bounds both sheets that meet along it). A ceiling and a
//!   floor are "in different output modes" when their pairs of modes are not the same; start
//!   is taken in a mode of the ceiling's that the floor does not border, goal the other way.
//! - **How nearly on top.** Over the overlap of the two arcs' x-ranges, the vertical gap
//!   y_floor(x) − y_ceiling(x) at 64 points: its least, mean absolute and largest value, and
//!   the overlap's length.
//! - **Rule.** Among the pairs in different modes whose overlap is at least a tenth of the
//!   shorter arc's x-extent and at least [`MIN_OVERLAP`] of the length scale, the one with
//!   the least mean |gap|. Start and goal are regular configurations at the sampled x of
//!   least |gap| where both exist, just below the ceiling and just above the floor (IK in
//!   the chosen modes, nearest the singular configuration there).

use serde::Serialize;

use crate::model::{Config, Design};

use super::CaseError;
use super::search::motion_side;

/// Least overlap in x of a ceiling/floor pair, as a fraction of the design's length scale
/// (all bounds meet at the rim of the workspace, where tiny overlaps with tiny gaps are no
/// "arc on top of another").
pub const MIN_OVERLAP: f64 = 0.05;

/// One arc of an output bound. Serialised as a summary (family, side, modes, number of
/// points, x- and y-range), not its hundreds of configurations.
#[derive(Clone, Debug)]
pub struct BoundArc {
    /// "ACP" or "BDF".
    pub family: &'static str,
    /// +1 ceiling, −1 floor.
    pub side: i8,
    /// Its configurations (singular), in order of increasing x.
    pub configs: Vec<Config>,
    /// The two output modes meeting along it (signs of ACP, BDF).
    pub modes: [[i8; 2]; 2],
}

impl Serialize for BoundArc {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let ys = self.configs.iter().map(|c| c.z[1]);
        let y_range = [
            ys.clone().fold(f64::INFINITY, f64::min),
            ys.fold(f64::NEG_INFINITY, f64::max),
        ];
        let mut st = serializer.serialize_struct("BoundArc", 6)?;
        st.serialize_field("family", self.family)?;
        st.serialize_field("side", &self.side)?;
        st.serialize_field("modes", &self.modes)?;
        st.serialize_field("points", &self.configs.len())?;
        st.serialize_field("x_range", &self.x_range())?;
        st.serialize_field("y_range", &y_range)?;
        st.end()
    }
}

impl BoundArc {
    fn x_range(&self) -> [f64; 2] {
        [
            self.configs[0].z[0],
            self.configs[self.configs.len() - 1].z[0],
        ]
    }

    /// y of the arc at `x` (linear between its points), `None` outside its range.
    fn y_at(&self, x: f64) -> Option<f64> {
        let c = &self.configs;
        let k = c.partition_point(|p| p.z[0] < x);
        if k == 0 {
            return (c[0].z[0] == x).then_some(c[0].z[1]);
        }
        if k == c.len() {
            return None;
        }
        let (a, b) = (&c[k - 1].z, &c[k].z);
        let t = if b[0] > a[0] {
            (x - a[0]) / (b[0] - a[0])
        } else {
            0.0
        };
        Some(a[1] + t * (b[1] - a[1]))
    }
}

/// A ceiling/floor pair.
#[derive(Clone, Debug, Serialize)]
pub struct ArcPair {
    /// Index of the ceiling and the floor in [`BoundArcCase::arcs`].
    pub ceiling: usize,
    /// See `ceiling`.
    pub floor: usize,
    /// Length of the overlap of their x-ranges.
    pub overlap: f64,
    /// Least, mean absolute and largest of y_floor − y_ceiling over the overlap.
    pub gap_min: f64,
    /// See `gap_min`.
    pub gap_mean_abs: f64,
    /// See `gap_min`.
    pub gap_max: f64,
    /// The x of the least |gap|.
    pub x_closest: f64,
    /// The sampled x of the overlap, least |gap| first.
    #[serde(skip)]
    pub xs_by_gap: Vec<f64>,
}

/// The Case 2 result.
#[derive(Clone, Debug, Serialize)]
pub struct BoundArcCase {
    /// Every arc found.
    pub arcs: Vec<BoundArc>,
    /// The qualifying pairs, best first (at most 12 listed).
    pub pairs: Vec<ArcPair>,
    /// Pairs that qualified (before the listing cut).
    pub qualifying_pairs: usize,
    /// The rule, in words.
    pub rule: String,
    /// Start: regular, just below the chosen ceiling.
    pub start: Config,
    /// Goal: regular, just above the chosen floor.
    pub goal: Config,
    /// The vertical offset used for start and goal.
    pub offset: f64,
}

fn modes_beside(design: &Design, c: &Config, family: &str) -> [[i8; 2]; 2] {
    let s = design.singularities(c);
    let (acp, bdf) = (s.output_acp.signum() as i8, s.output_bdf.signum() as i8);
    if family == "ACP" {
        [[1, bdf], [-1, bdf]]
    } else {
        [[acp, 1], [acp, -1]]
    }
}

/// The arcs of every output bound (module docs).
pub fn bound_arcs(design: &Design) -> Vec<BoundArc> {
    let curves = design.singular_curves(1440);
    let system = design.system();
    let mut arcs = Vec::new();
    for (family, lines) in [("ACP", &curves.output_acp), ("BDF", &curves.output_bdf)] {
        for line in lines {
            let sides: Vec<i8> = (0..line.len())
                .map(|k| fold_side(design, &system, line, k, 0.02).unwrap_or(0))
                .collect();
            let mut start = 0;
            for k in 1..=line.len() {
                if k < line.len() && sides[k] == sides[start] {
                    continue;
                }
                if sides[start] != 0 {
                    for piece in x_monotone_pieces(&line[start..k]) {
                        if piece.len() < 4 {
                            continue;
                        }
                        let mut configs = piece.to_vec();
                        if configs[0].z[0] > configs[configs.len() - 1].z[0] {
                            configs.reverse();
                        }
                        let modes = modes_beside(design, &configs[configs.len() / 2], family);
                        arcs.push(BoundArc {
                            family,
                            side: sides[start],
                            configs,
                            modes,
                        });
                    }
                }
                start = k;
            }
        }
    }
    arcs
}

/// Which side of the bound's workspace image regular motion near point `k` of `line` takes:
/// +1 below (a ceiling), −1 above (a floor), `None` if mixed or the tangent is vertical. The
/// side is that of the displacements P' − P, for inputs on a circle of radius `h` (same FK
/// branch), along the curve's normal in the workspace (the fold is second order, so they all
/// fall on one side); "below" is the side of the downward normal.
fn fold_side(
    design: &Design,
    system: &crate::model::FiveBarSystem,
    line: &[Config],
    k: usize,
    h: f64,
) -> Option<i8> {
    let (a, b) = (
        &line[k.saturating_sub(1)],
        &line[(k + 1).min(line.len() - 1)],
    );
    let tangent = [b.z[0] - a.z[0], b.z[1] - a.z[1]];
    let len = tangent[0].hypot(tangent[1]);
    if len == 0.0 || tangent[0].abs() < 1e-3 * len {
        return None;
    }
    // The normal pointing down.
    let mut normal = [-tangent[1] / len, tangent[0] / len];
    if normal[1] > 0.0 {
        normal = [-normal[0], -normal[1]];
    }
    motion_side(design, system, &line[k], h, normal)
}

/// A run of points split where x turns back (the turning point in both pieces).
fn x_monotone_pieces(run: &[Config]) -> Vec<&[Config]> {
    let mut pieces = Vec::new();
    let (mut from, mut dir) = (0, 0.0f64);
    for i in 1..run.len() {
        let d = (run[i].z[0] - run[i - 1].z[0]).signum();
        if run[i].z[0] == run[i - 1].z[0] {
            continue;
        }
        if dir != 0.0 && d != dir {
            pieces.push(&run[from..i]);
            from = i - 1;
        }
        dir = d;
    }
    pieces.push(&run[from..]);
    pieces
}

/// Case 2: the ceiling/floor pair of different output modes most nearly on top of each
/// other (module docs).
pub fn ceiling_over_floor(design: &Design) -> Result<BoundArcCase, CaseError> {
    let arcs = bound_arcs(design);
    let min_overlap = MIN_OVERLAP * design.length_scale();
    let mut pairs = Vec::new();
    for (ci, c) in arcs.iter().enumerate().filter(|(_, a)| a.side == 1) {
        for (fi, f) in arcs.iter().enumerate().filter(|(_, a)| a.side == -1) {
            if c.modes.iter().all(|m| f.modes.contains(m)) {
                continue;
            }
            let (rc, rf) = (c.x_range(), f.x_range());
            let (lo, hi) = (rc[0].max(rf[0]), rc[1].min(rf[1]));
            let shorter = (rc[1] - rc[0]).min(rf[1] - rf[0]);
            if hi - lo < (0.1 * shorter).max(min_overlap) {
                continue;
            }
            let gaps: Vec<(f64, f64)> = (0..64)
                .filter_map(|k| {
                    let x = lo + (hi - lo) * (k as f64 + 0.5) / 64.0;
                    Some((x, f.y_at(x)? - c.y_at(x)?))
                })
                .collect();
            if gaps.is_empty() {
                continue;
            }
            let mut by_gap = gaps.clone();
            by_gap.sort_by(|a, b| a.1.abs().total_cmp(&b.1.abs()));
            pairs.push(ArcPair {
                ceiling: ci,
                floor: fi,
                overlap: hi - lo,
                gap_min: gaps.iter().map(|g| g.1).fold(f64::INFINITY, f64::min),
                gap_mean_abs: gaps.iter().map(|g| g.1.abs()).sum::<f64>() / gaps.len() as f64,
                gap_max: gaps.iter().map(|g| g.1).fold(f64::NEG_INFINITY, f64::max),
                x_closest: by_gap[0].0,
                xs_by_gap: by_gap.iter().map(|g| g.0).collect(),
            });
        }
    }
    pairs.sort_by(|a, b| a.gap_mean_abs.total_cmp(&b.gap_mean_abs));
    let Some(best) = pairs.first().cloned() else {
        return Err(CaseError::NoCeilingFloor(format!(
            "{} arcs, no ceiling and floor of different output modes overlapping in x",
            arcs.len()
        )));
    };
    let offset = 0.02 * design.length_scale();
    let (ceiling, floor) = (&arcs[best.ceiling], &arcs[best.floor]);
    // Start in a mode of the ceiling's that the floor does not border, goal the other way.
    let start_modes: Vec<[i8; 2]> = ceiling
        .modes
        .iter()
        .filter(|m| !floor.modes.contains(m))
        .copied()
        .collect();
    let goal_modes: Vec<[i8; 2]> = floor
        .modes
        .iter()
        .filter(|m| !ceiling.modes.contains(m))
        .copied()
        .collect();
    let beside = |arc: &BoundArc, x: f64, dy: f64, modes: &[[i8; 2]]| -> Option<Config> {
        let y = arc.y_at(x)?;
        let on = arc
            .configs
            .iter()
            .min_by(|a, b| (a.z[0] - x).abs().total_cmp(&(b.z[0] - x).abs()))?;
        let sols = design.inverse_kinematics(x, y + dy).ok()?;
        sols.iter()
            .map(|s| s.config)
            .filter(|s| {
                let g = design.singularities(s);
                modes.contains(&[g.output_acp.signum() as i8, g.output_bdf.signum() as i8])
            })
            .min_by(|a, b| a.distance(on).total_cmp(&b.distance(on)))
    };
    let Some((start, goal)) = best.xs_by_gap.iter().find_map(|&x| {
        Some((
            beside(ceiling, x, -offset, &start_modes)?,
            beside(floor, x, offset, &goal_modes)?,
        ))
    }) else {
        return Err(CaseError::NoCeilingFloor(
            "no regular configurations just beside the chosen arcs in their own modes".into(),
        ));
    };
    let qualifying_pairs = pairs.len();
    pairs.truncate(12);
    Ok(BoundArcCase {
        arcs,
        pairs,
        qualifying_pairs,
        rule: "among ceiling/floor arc pairs whose output modes are disjoint and whose x-ranges \
               overlap by at least a tenth of the shorter arc, the least mean |y_floor − \
               y_ceiling| over the overlap; start and goal at the x of the least |gap|"
            .into(),
        start,
        goal,
        offset,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn case2_arcs_are_monotone_folds_and_the_pair_is_in_different_modes() {
        let d = Design::builtin("case2").unwrap();
        let r = ceiling_over_floor(&d).unwrap();
        for a in &r.arcs {
            for w in a.configs.windows(2) {
                assert!(w[1].z[0] >= w[0].z[0], "an arc is not x-monotone");
            }
            for c in &a.configs {
                let s = d.singularities(c);
                assert!(
                    s.output_acp.abs().min(s.output_bdf.abs()) < 1e-6,
                    "not on a bound"
                );
            }
        }
        let p = &r.pairs[0];
        let (c, f) = (&r.arcs[p.ceiling], &r.arcs[p.floor]);
        assert_eq!((c.side, f.side), (1, -1));
        assert!(!c.modes.iter().all(|m| f.modes.contains(m)));
        assert!(p.gap_min <= p.gap_max && p.gap_mean_abs >= 0.0 && p.overlap > 0.0);
        // Start below the ceiling and goal above the floor, regular, in the arcs' modes.
        let sys = d.system();
        let mode = |cfg: &Config| {
            let s = d.singularities(cfg);
            [s.output_acp.signum() as i8, s.output_bdf.signum() as i8]
        };
        for (cfg, arc, other) in [(&r.start, c, f), (&r.goal, f, c)] {
            assert!(d.relative_residual(&sys, cfg) < 1e-10);
            assert!(arc.modes.contains(&mode(cfg)) && !other.modes.contains(&mode(cfg)));
        }
        assert_ne!(mode(&r.start), mode(&r.goal));
        assert!(r.start.z[1] < c.y_at(r.start.z[0]).unwrap());
        assert!(r.goal.z[1] > f.y_at(r.goal.z[0]).unwrap());
    }

    /// Every arc's side against closed-form IK: just beside a ceiling (below it) each of its
    /// two modes reaches P, just above it neither does, and the other way round for a floor —
    /// at the arcs' interior points where the neighbourhood is clear of other bounds of the
    /// same modes (IK is unique per working mode, so "reaches" is a yes/no question).
    #[test]
    fn arc_sides_agree_with_ik_beside_them() {
        let d = Design::builtin("case2").unwrap();
        let arcs = bound_arcs(&d);
        let h = 2e-3 * d.length_scale();
        let (mut checked, mut wrong) = (0, Vec::new());
        for (i, a) in arcs
            .iter()
            .enumerate()
            .filter(|(_, a)| a.configs.len() >= 20)
        {
            for c in a
                .configs
                .iter()
                .skip(5)
                .step_by(7)
                .take(a.configs.len() / 7 - 1)
            {
                let reaches = |dy: f64| {
                    a.modes.map(|[left, right]| {
                        d.ik_in_mode(
                            c.z[0],
                            c.z[1] + dy,
                            crate::model::WorkingMode { left, right },
                        )
                        .is_ok()
                    })
                };
                let (below, above) = (reaches(-h), reaches(h));
                // Both modes on the motion side, neither on the other; skip points where
                // another bound of these modes lies within h (the answers are then mixed).
                let expect = |v: [bool; 2], yes: bool| v == [yes, yes];
                let clear = (expect(below, true) && expect(above, false))
                    || (expect(below, false) && expect(above, true));
                if !clear {
                    continue;
                }
                checked += 1;
                let motion_below = expect(below, true);
                if motion_below != (a.side == 1) {
                    wrong.push((i, a.family, a.side, c.z[0], c.z[1]));
                }
            }
        }
        assert!(checked > 100, "only {checked} points checked");
        assert!(wrong.is_empty(), "sides against IK: {wrong:?}");
    }

    /// The paper's Case 2: "nearly on top of". The bound: the offset at which start and goal
    /// are placed beside their arcs (2 % of the length scale, 0.027 here); arcs nearer each
    /// other than that on average are nearer than either end point is to its own arc, which
    /// is what "on top of" asks at the resolution the demo works at. The pair found is also
    /// within the 0.02 an independent search found (the lower rim of the hole in the ACP−
    /// region over the floor of the ACP+ teardrop, x ≈ −0.59…0.11), and it is that pair.
    #[test]
    fn case2_ceiling_is_nearly_on_top_of_its_floor() {
        let d = Design::builtin("case2").unwrap();
        let r = ceiling_over_floor(&d).unwrap();
        let p = &r.pairs[0];
        let (c, f) = (&r.arcs[p.ceiling], &r.arcs[p.floor]);
        assert!(
            p.gap_mean_abs < r.offset.min(0.02),
            "mean |gap| {} (offset {})",
            p.gap_mean_abs,
            r.offset
        );
        assert!(p.overlap > 0.5, "overlap {}", p.overlap);
        assert!(c.modes.iter().all(|m| m[0] == -1) && f.modes.iter().all(|m| m[0] == 1));
        assert!(p.x_closest > -0.6 && p.x_closest < 0.12, "{}", p.x_closest);
    }
}
