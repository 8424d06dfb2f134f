//! Colours: a categorical palette for modes, a sequential map for clearance, and the fixed
//! colours of the singular curves and paths (sRGB bytes).

use super::canvas::Rgba;

/// Categorical colours for mode labels (ColorBrewer Set2 then Dark2, light enough that the
/// saturated curve colours stay readable on top).
pub const MODES: [Rgba; 12] = [
    [102, 194, 165, 255],
    [252, 141, 98, 255],
    [141, 160, 203, 255],
    [231, 138, 195, 255],
    [166, 216, 84, 255],
    [255, 217, 47, 255],
    [229, 196, 148, 255],
    [27, 158, 119, 255],
    [217, 95, 2, 255],
    [117, 112, 179, 255],
    [102, 166, 30, 255],
    [166, 118, 29, 255],
];

/// Colour of components too small to count (fragments): grey.
pub const FRAGMENT: Rgba = [190, 190, 190, 255];
/// Input-singularity curves.
pub const INPUT_SINGULAR: Rgba = [214, 39, 40, 255];
/// Output singularities A, C, P collinear.
pub const OUTPUT_ACP: Rgba = [31, 80, 180, 255];
/// Output singularities B, D, F collinear.
pub const OUTPUT_BDF: Rgba = [20, 130, 70, 255];
/// The planned path (with avoidance).
pub const PATH: Rgba = [15, 15, 15, 255];
/// The path without avoidance, for comparison.
pub const PATH_NO_AVOID: Rgba = [140, 140, 140, 255];
/// Current-configuration marker.
pub const MARKER: Rgba = [255, 200, 0, 255];
/// The base line AB of the linkage.
pub const GROUND: Rgba = [150, 150, 150, 255];
/// The proximal links AC, BD and the distal link DF.
pub const LINK: Rgba = [60, 70, 90, 255];
/// The end-effector body: link CF and the triangle C, F, P.
pub const END_EFFECTOR: Rgba = [90, 100, 130, 255];
/// Velocity ellipses.
pub const ELLIPSE: Rgba = [200, 120, 0, 255];
/// Text and axes.
pub const INK: Rgba = [30, 30, 30, 255];
/// Secondary text, grid.
pub const MUTED: Rgba = [120, 120, 120, 255];
/// Panel background.
pub const PAPER: Rgba = [255, 255, 255, 255];
/// Frame background.
pub const BACKDROP: Rgba = [236, 238, 242, 255];

/// The colour of mode label `k` (labels ordered by component size, largest first).
pub fn mode_color(k: usize) -> Rgba {
    MODES[k % MODES.len()]
}

/// Viridis, sampled at 6 stops and interpolated linearly; `t` in [0, 1].
pub fn viridis(t: f64) -> Rgba {
    const STOPS: [[f64; 3]; 6] = [
        [68.0, 1.0, 84.0],
        [65.0, 68.0, 135.0],
        [42.0, 120.0, 142.0],
        [34.0, 168.0, 132.0],
        [122.0, 209.0, 81.0],
        [253.0, 231.0, 37.0],
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * (STOPS.len() - 1) as f64;
    let i = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - i as f64;
    let c = |k: usize| (STOPS[i][k] * (1.0 - f) + STOPS[i + 1][k] * f).round() as u8;
    [c(0), c(1), c(2), 255]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn viridis_ends_and_clamps() {
        assert_eq!(viridis(0.0), [68, 1, 84, 255]);
        assert_eq!(viridis(1.0), [253, 231, 37, 255]);
        assert_eq!(viridis(7.0), viridis(1.0));
        assert_eq!(viridis(f64::NAN), viridis(0.0));
    }
}
