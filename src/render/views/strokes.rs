//! Drawing primitives shared by the views: segments and polylines, curves split at the
//! angle cuts, point splats and markers, velocity-ellipse sets, the panel pixel scale.

use glam::Vec3;

use super::super::canvas::{Rect, Rgba, Segment, Splat};
use super::super::linkage::ellipse_polyline;
use super::super::palette;
use super::scene::*;
use crate::model::{Config, Design};

pub(super) fn phi_psi(z: &[f64; 6]) -> [f64; 2] {
    [z[3].atan2(z[2]), z[5].atan2(z[4])]
}

/// Consecutive points split where the angle coordinates jump by more than π.
pub(super) fn split_at_wraps<T: Copy>(items: &[T], angles: impl Fn(&T) -> Vec<f64>) -> Vec<Vec<T>> {
    let mut out: Vec<Vec<T>> = Vec::new();
    let mut cur: Vec<T> = Vec::new();
    for it in items {
        if let Some(prev) = cur.last() {
            let jump = angles(prev)
                .iter()
                .zip(angles(it))
                .any(|(a, b)| (a - b).abs() > std::f64::consts::PI);
            if jump {
                out.push(std::mem::take(&mut cur));
            }
        }
        cur.push(*it);
    }
    out.push(cur);
    out.into_iter().filter(|v| v.len() >= 2).collect()
}

pub(super) fn seg(a: Vec3, b: Vec3, width_px: f32, color: Rgba) -> Segment {
    Segment {
        a: a.to_array(),
        width_px,
        b: b.to_array(),
        color,
    }
}

pub(super) fn polyline_segments(points: &[Vec3], width_px: f32, color: Rgba) -> Vec<Segment> {
    points
        .windows(2)
        .map(|w| seg(w[0], w[1], width_px, color))
        .collect()
}

/// The singular-curve families with their colours and legend names.
pub(super) fn curve_families(scene: &Scene) -> [(&Vec<Vec<Config>>, Rgba, &'static str); 3] {
    [
        (
            &scene.curves.output_acp,
            palette::OUTPUT_ACP,
            "output singular (A,C,P)",
        ),
        (
            &scene.curves.output_bdf,
            palette::OUTPUT_BDF,
            "output singular (B,D,F)",
        ),
        (
            &scene.curves.input,
            palette::INPUT_SINGULAR,
            "input singular (g = 0)",
        ),
    ]
}

pub(super) fn marker_splats(center: Vec3, scale: f32) -> Vec<Splat> {
    vec![
        Splat {
            center: center.to_array(),
            radius_px: 7.5 * scale,
            color: palette::INK,
        },
        Splat {
            center: center.to_array(),
            radius_px: 5.5 * scale,
            color: palette::MARKER,
        },
    ]
}

/// The scene's points as splats, placed by `world` and sized by the panel scale `s`.
pub(super) fn point_splats(scene: &Scene, s: f32, world: impl Fn(&[f64; 6]) -> Vec3) -> Vec<Splat> {
    scene
        .points
        .iter()
        .zip(&scene.point_colors)
        .map(|(z, &color)| Splat {
            center: world(z).to_array(),
            radius_px: scene.splat_px * s,
            color,
        })
        .collect()
}

/// The scene's edges as segments placed by `world`, leaving out those whose angles jump by
/// more than π (they cross a cut of the torus picture: drawn straight they would span it).
pub(super) fn edge_segments(
    scene: &Scene,
    s: f32,
    world: impl Fn(&[f64; 6]) -> Vec3,
    angles: impl Fn(&[f64; 6]) -> Vec<f64>,
) -> Vec<Segment> {
    let mut out = Vec::new();
    for set in &scene.edges {
        for (a, b) in &set.segments {
            let jumps = angles(a)
                .iter()
                .zip(angles(b))
                .any(|(u, v)| (u - v).abs() > std::f64::consts::PI);
            if !jumps {
                out.push(seg(world(a), world(b), set.width_px * s, set.color));
            }
        }
    }
    out
}

/// Pixel scale of splats and lines for a panel (1 at 600 px).
pub(super) fn px_scale(rect: Rect) -> f32 {
    (rect.w.min(rect.h) / 600.0).clamp(0.6, 2.0)
}

/// Velocity ellipses of `configs` as segments, scaled so the median major semi-axis is
/// `size` world units (each capped at 3 × size); returns the segments and the scale.
pub(super) fn ellipses(
    design: &Design,
    configs: &[Config],
    size: f64,
    width_px: f32,
    color: Rgba,
) -> (Vec<Segment>, f64) {
    let system = design.system();
    let es: Vec<(Config, crate::model::VelocityEllipse)> = configs
        .iter()
        .filter_map(|c| design.velocity_ellipse(&system, c).ok().map(|e| (*c, e)))
        .filter(|(_, e)| e.semi_major.is_finite())
        .collect();
    if es.is_empty() {
        return (Vec::new(), 0.0);
    }
    let mut majors: Vec<f64> = es.iter().map(|(_, e)| e.semi_major).collect();
    majors.sort_by(f64::total_cmp);
    let median = majors[majors.len() / 2].max(1e-12);
    let scale = size / median;
    let mut segs = Vec::new();
    for (c, e) in es {
        let shrink = (3.0 * size / (e.semi_major * scale)).min(1.0);
        let pts: Vec<Vec3> = ellipse_polyline(
            [c.z[0], c.z[1]],
            e.semi_major * scale * shrink,
            e.semi_minor * scale * shrink,
            e.major_axis_angle_rad,
            48,
        )
        .into_iter()
        .map(|q| Vec3::new(q[0] as f32, q[1] as f32, 0.0))
        .collect();
        segs.extend(polyline_segments(&pts, width_px, color));
    }
    (segs, scale)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wraps_split_curves() {
        let pts = [0.0, 3.0, -3.0, -2.5];
        let parts = split_at_wraps(&pts, |v| vec![*v]);
        assert_eq!(parts, vec![vec![0.0, 3.0], vec![-3.0, -2.5]]);
    }
}
