//! Cameras: a 2D box mapped onto a panel with equal or free aspect, and an orbit camera for
//! the 3D (x, y, φ) view. Both map world → clip for the shaders and world ↔ panel pixels for
//! picking and overlays (pixels: origin at the panel's top left, y down).

use glam::{Mat4, Vec3, Vec4};

use super::canvas::Rect;

/// A data box shown in a panel rectangle, y up.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ortho2d {
    /// Data x range shown.
    pub x_range: [f64; 2],
    /// Data y range shown.
    pub y_range: [f64; 2],
    /// The panel area it fills.
    pub rect: Rect,
}

impl Ortho2d {
    /// Fit `x_range × y_range` into `rect`; with `equal_aspect` one data unit has the same
    /// pixel length on both axes (the ranges grow about their centres to fill the rect).
    pub fn fit(x_range: [f64; 2], y_range: [f64; 2], rect: Rect, equal_aspect: bool) -> Self {
        let (mut xr, mut yr) = (x_range, y_range);
        if equal_aspect {
            let sx = (xr[1] - xr[0]) / rect.w as f64;
            let sy = (yr[1] - yr[0]) / rect.h as f64;
            let s = sx.max(sy);
            let grow = |r: [f64; 2], px: f32| {
                let c = 0.5 * (r[0] + r[1]);
                let half = 0.5 * s * px as f64;
                [c - half, c + half]
            };
            xr = grow(xr, rect.w);
            yr = grow(yr, rect.h);
        }
        Self {
            x_range: xr,
            y_range: yr,
            rect,
        }
    }

    /// World (data x, y, z = 0) → clip space of the panel's viewport.
    pub fn clip_from_world(&self) -> Mat4 {
        let [x0, x1] = self.x_range;
        let [y0, y1] = self.y_range;
        Mat4::orthographic_rh(x0 as f32, x1 as f32, y0 as f32, y1 as f32, -1.0, 1.0)
    }

    /// Data → frame pixels.
    pub fn to_px(&self, p: [f64; 2]) -> [f32; 2] {
        let u = (p[0] - self.x_range[0]) / (self.x_range[1] - self.x_range[0]);
        let v = (p[1] - self.y_range[0]) / (self.y_range[1] - self.y_range[0]);
        [
            self.rect.x + (u as f32) * self.rect.w,
            self.rect.y + (1.0 - v as f32) * self.rect.h,
        ]
    }

    /// Frame pixels → data.
    pub fn from_px(&self, px: [f32; 2]) -> [f64; 2] {
        let u = ((px[0] - self.rect.x) / self.rect.w) as f64;
        let v = 1.0 - ((px[1] - self.rect.y) / self.rect.h) as f64;
        [
            self.x_range[0] + u * (self.x_range[1] - self.x_range[0]),
            self.y_range[0] + v * (self.y_range[1] - self.y_range[0]),
        ]
    }
}

/// An orbit camera about a target point: yaw about +z (the φ axis, drawn up), pitch above
/// the x-y plane, perspective with a vertical field of view.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Orbit {
    /// Azimuth, radians.
    pub yaw_rad: f32,
    /// Elevation, radians (clamped to ±89°).
    pub pitch_rad: f32,
    /// Distance from the target in world units.
    pub distance: f32,
    /// Point looked at.
    pub target: Vec3,
    /// Vertical field of view, radians.
    pub fov_y_rad: f32,
}

impl Default for Orbit {
    fn default() -> Self {
        Self {
            yaw_rad: (-50.0f32).to_radians(),
            pitch_rad: 25.0f32.to_radians(),
            distance: 5.4,
            target: Vec3::ZERO,
            fov_y_rad: 35.0f32.to_radians(),
        }
    }
}

impl Orbit {
    /// The eye position.
    pub fn eye(&self) -> Vec3 {
        let pitch = self.pitch_rad.clamp(-1.55, 1.55);
        let dir = Vec3::new(
            pitch.cos() * self.yaw_rad.cos(),
            pitch.cos() * self.yaw_rad.sin(),
            pitch.sin(),
        );
        self.target + dir * self.distance
    }

    /// World → clip for a viewport of `aspect` = width / height.
    pub fn clip_from_world(&self, aspect: f32) -> Mat4 {
        let view = Mat4::look_at_rh(self.eye(), self.target, Vec3::Z);
        let proj = Mat4::perspective_rh(self.fov_y_rad, aspect, 0.05, 100.0);
        proj * view
    }

    /// World → frame pixels within `rect`, or `None` behind the eye.
    pub fn to_px(&self, rect: Rect, p: Vec3) -> Option<[f32; 2]> {
        project(self.clip_from_world(rect.w / rect.h), rect, p)
    }
}

/// World → frame pixels for any clip matrix and panel rect (`None` behind the eye).
pub fn project(clip_from_world: Mat4, rect: Rect, p: Vec3) -> Option<[f32; 2]> {
    let c: Vec4 = clip_from_world * p.extend(1.0);
    if c.w <= 1e-6 {
        return None;
    }
    let ndc = [c.x / c.w, c.y / c.w];
    Some([
        rect.x + (ndc[0] * 0.5 + 0.5) * rect.w,
        rect.y + (0.5 - ndc[1] * 0.5) * rect.h,
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ortho_round_trips_and_keeps_aspect() {
        let rect = Rect::new(10.0, 20.0, 400.0, 200.0);
        let cam = Ortho2d::fit([-1.0, 1.0], [-1.0, 1.0], rect, true);
        // 2 units over 200 px vertically → x range grows to 4 units over 400 px.
        assert!((cam.x_range[1] - cam.x_range[0] - 4.0).abs() < 1e-9);
        let px = cam.to_px([0.3, -0.7]);
        let back = cam.from_px(px);
        assert!((back[0] - 0.3).abs() < 1e-5 && (back[1] + 0.7).abs() < 1e-5);
        // The shader's map agrees with to_px.
        let via_clip = project(cam.clip_from_world(), rect, Vec3::new(0.3, -0.7, 0.0)).unwrap();
        assert!((via_clip[0] - px[0]).abs() < 1e-3 && (via_clip[1] - px[1]).abs() < 1e-3);
    }

    #[test]
    fn orbit_looks_at_its_target() {
        let cam = Orbit::default();
        let rect = Rect::new(0.0, 0.0, 300.0, 200.0);
        let c = cam.to_px(rect, cam.target).unwrap();
        assert!((c[0] - 150.0).abs() < 1e-3 && (c[1] - 100.0).abs() < 1e-3);
        // +z (φ) is drawn upward.
        let up = cam.to_px(rect, cam.target + Vec3::Z * 0.5).unwrap();
        assert!(up[1] < c[1]);
    }
}
