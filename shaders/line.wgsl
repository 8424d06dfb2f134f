// Thick line segments: each instance is a segment a→b in world space, expanded in screen
// space to a quad `width_px` wide with square caps, so widths are in pixels in every view.

struct Panel {
    clip_from_world: mat4x4<f32>,
    // x, y: panel size in pixels; z, w: unused here.
    viewport: vec4<f32>,
};

@group(0) @binding(0) var<uniform> panel: Panel;

struct Instance {
    @location(0) a: vec3<f32>,
    @location(1) width_px: f32,
    @location(2) b: vec3<f32>,
    @location(3) color: vec4<f32>,
};

struct VsOut {
    @builtin(position) position: vec4<f32>,
    @location(0) color: vec4<f32>,
};

// (end 0/1, side −1/+1)
const CORNERS = array<vec2<f32>, 6>(
    vec2<f32>(0.0, -1.0), vec2<f32>(1.0, -1.0), vec2<f32>(1.0, 1.0),
    vec2<f32>(0.0, -1.0), vec2<f32>(1.0, 1.0), vec2<f32>(0.0, 1.0),
);

@vertex
fn vs_main(@builtin(vertex_index) vi: u32, inst: Instance) -> VsOut {
    let corner = CORNERS[vi % 6u];
    let ca = panel.clip_from_world * vec4<f32>(inst.a, 1.0);
    let cb = panel.clip_from_world * vec4<f32>(inst.b, 1.0);
    let half = panel.viewport.xy * 0.5;
    let sa = ca.xy / ca.w * half;
    let sb = cb.xy / cb.w * half;
    var dir = sb - sa;
    let len = length(dir);
    if (len > 1e-6) {
        dir = dir / len;
    } else {
        dir = vec2<f32>(1.0, 0.0);
    }
    let normal = vec2<f32>(-dir.y, dir.x);
    let hw = 0.5 * inst.width_px;
    let end = corner.x;
    let base = select(ca, cb, end > 0.5);
    let along = select(-hw, hw, end > 0.5);
    let offset_px = normal * corner.y * hw + dir * along;
    var out: VsOut;
    out.position = vec4<f32>(base.xy + offset_px / half * base.w, base.zw);
    out.color = inst.color;
    return out;
}

@fragment
fn fs_main(in: VsOut) -> @location(0) vec4<f32> {
    return in.color;
}
