//! The linkage of one configuration as shapes in the base frame: bars, joints, the end
//! effector and its velocity ellipse, with their colours and relative widths. Both the
//! offscreen mechanism view ([`super::views`]) and the app's live overlay draw from this, so
//! the two pictures agree; each only maps base-frame points to its pixels.

use super::canvas::Rgba;
use super::palette;
use crate::model::{Config, Design};

/// One bar of the linkage, from one joint to another (base frame).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bar {
    /// One end.
    pub from: [f64; 2],
    /// The other end.
    pub to: [f64; 2],
    /// Its colour.
    pub color: Rgba,
    /// Its width as a multiple of a proximal link's.
    pub width: f32,
}

/// A joint: its label, position (base frame) and whether it is a ground pivot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Joint {
    /// A, B, C, D or F.
    pub name: &'static str,
    /// Position in the base frame.
    pub at: [f64; 2],
    /// A ground pivot (A, B) rather than a moving joint.
    pub ground: bool,
}

/// Everything drawn for one configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkageShapes {
    /// The base line AB, the proximal links AC and BD, the distal links CF and DF, and the
    /// end-effector triangle's sides CP and FP.
    pub bars: Vec<Bar>,
    /// The five revolute joints.
    pub joints: Vec<Joint>,
    /// The end effector P.
    pub p: [f64; 2],
    /// The velocity ellipse at P as a closed polyline (base frame), its major semi-axis
    /// scaled to the size asked for; empty where the ellipse is undefined (on I).
    pub ellipse: Vec<[f64; 2]>,
}

/// Points on the ellipse with semi-axes `a`, `b`, the first at `angle_rad` from +x, as a
/// closed polyline of `n` + 1 points.
pub fn ellipse_polyline(
    center: [f64; 2],
    a: f64,
    b: f64,
    angle_rad: f64,
    n: usize,
) -> Vec<[f64; 2]> {
    let (c, s) = (angle_rad.cos(), angle_rad.sin());
    (0..=n)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / n as f64;
            let (u, v) = (a * t.cos(), b * t.sin());
            [center[0] + c * u - s * v, center[1] + s * u + c * v]
        })
        .collect()
}

/// The shapes of `config`; the velocity ellipse's major semi-axis is drawn
/// `ellipse_semi_major` base-frame units long (its shape and axis are the computed ones).
pub fn linkage_shapes(design: &Design, config: &Config, ellipse_semi_major: f64) -> LinkageShapes {
    let j = design.joints(config);
    let bar = |from, to, color, width| Bar {
        from,
        to,
        color,
        width,
    };
    let bars = vec![
        bar(j.a, j.b, palette::GROUND, 0.5),
        bar(j.a, j.c, palette::LINK, 1.0),
        bar(j.b, j.d, palette::LINK, 1.0),
        bar(j.c, j.f, palette::END_EFFECTOR, 1.0),
        bar(j.d, j.f, palette::LINK, 1.0),
        bar(j.c, j.p, palette::END_EFFECTOR, 0.8),
        bar(j.f, j.p, palette::END_EFFECTOR, 0.8),
    ];
    let joint = |name, at, ground| Joint { name, at, ground };
    let joints = vec![
        joint("A", j.a, true),
        joint("B", j.b, true),
        joint("C", j.c, false),
        joint("D", j.d, false),
        joint("F", j.f, false),
    ];
    let ellipse = match design.velocity_ellipse(&design.system(), config) {
        Ok(e) if e.semi_major.is_finite() && e.semi_major > 0.0 => {
            let s = ellipse_semi_major / e.semi_major;
            ellipse_polyline(
                j.p,
                e.semi_major * s,
                e.semi_minor * s,
                e.major_axis_angle_rad,
                48,
            )
        }
        _ => Vec::new(),
    };
    LinkageShapes {
        bars,
        joints,
        p: j.p,
        ellipse,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bars_join_the_joints_with_the_link_lengths() {
        let d = Design::builtin("case2").unwrap();
        // The first assemblable inputs of a coarse grid.
        let c = (0..40)
            .flat_map(|i| (0..40).map(move |j| (i, j)))
            .find_map(|(i, j)| {
                let (phi, psi) = (-3.0 + 0.15 * f64::from(i), -3.0 + 0.15 * f64::from(j));
                d.forward_kinematics(phi, psi)
                    .ok()?
                    .first()
                    .map(|s| s.config)
            })
            .expect("an assemblable input");
        let s = linkage_shapes(&d, &c, 0.1);
        let p = d.params();
        let len = |b: &Bar| (b.to[0] - b.from[0]).hypot(b.to[1] - b.from[1]);
        // AC = l1, BD = l3, CF = l2, DF = l4 (closed-form lengths of the model).
        for (k, want) in [(1, p.l1), (2, p.l3), (3, p.l2), (4, p.l4)] {
            assert!((len(&s.bars[k]) - want).abs() < 1e-9, "bar {k}");
        }
        // The ellipse is closed, centred on P, its major semi-axis as asked.
        let (first, last) = (s.ellipse[0], *s.ellipse.last().unwrap());
        assert!((first[0] - last[0]).hypot(first[1] - last[1]) < 1e-12);
        assert!(((first[0] - s.p[0]).hypot(first[1] - s.p[1]) - 0.1).abs() < 1e-9);
    }
}
