// Splats: camera-facing discs with a fixed radius in pixels, three vertices per point.
// `lit != 0` shades each disc as a small sphere (3D views); otherwise a flat disc with a
// darker rim (2D views). Colours are sRGB bytes written to an Rgba8Unorm target as they are.

struct Panel {
    clip_from_world: mat4x4<f32>,
    // x, y: panel size in pixels; z: lit flag; w: unused.
    viewport: vec4<f32>,
};

@group(0) @binding(0) var<uniform> panel: Panel;

// The splats as packed words, 5 per splat: centre x, y, z and radius (f32 bits), colour
// (RGBA8). Read by vertex index and not instanced: a software rasteriser pays a fixed cost
// per instance, which dominated 100k-point frames.
@group(1) @binding(0) var<storage, read> splats: array<u32>;

struct VsOut {
    @builtin(position) position: vec4<f32>,
    @location(0) local: vec2<f32>,
    @location(1) color: vec4<f32>,
};

// One triangle per splat, circumscribing the unit disc (inradius 1, circumradius 2): half
// the vertices of a quad; fragments outside the disc are discarded.
const CORNERS = array<vec2<f32>, 3>(
    vec2<f32>(0.0, 2.0), vec2<f32>(-1.7320508, -1.0), vec2<f32>(1.7320508, -1.0),
);

@vertex
fn vs_main(@builtin(vertex_index) vi: u32) -> VsOut {
    let base = (vi / 3u) * 5u;
    let center = vec3<f32>(
        bitcast<f32>(splats[base]),
        bitcast<f32>(splats[base + 1u]),
        bitcast<f32>(splats[base + 2u]),
    );
    let radius_px = bitcast<f32>(splats[base + 3u]);
    let color = unpack4x8unorm(splats[base + 4u]);
    let corner = CORNERS[vi % 3u];
    var clip = panel.clip_from_world * vec4<f32>(center, 1.0);
    // One pixel is 2 / size in clip x, y (times w).
    let px_to_clip = vec2<f32>(2.0, 2.0) / panel.viewport.xy;
    let offset = corner * (radius_px + 0.75) * px_to_clip * clip.w;
    clip = vec4<f32>(clip.xy + offset, clip.zw);
    var out: VsOut;
    out.position = clip;
    out.local = corner * (radius_px + 0.75) / max(radius_px, 0.5);
    out.color = color;
    return out;
}

@fragment
fn fs_main(in: VsOut) -> @location(0) vec4<f32> {
    let r2 = dot(in.local, in.local);
    if (r2 > 1.0) {
        discard;
    }
    if (panel.viewport.z != 0.0) {
        let n = vec3<f32>(in.local.x, -in.local.y, sqrt(max(1.0 - r2, 0.0)));
        let light = normalize(vec3<f32>(-0.4, 0.6, 0.7));
        let diffuse = max(dot(n, light), 0.0);
        let shade = 0.45 + 0.55 * diffuse;
        return vec4<f32>(in.color.rgb * shade, in.color.a);
    }
    let rim = smoothstep(0.55, 1.0, r2);
    return vec4<f32>(in.color.rgb * (1.0 - 0.35 * rim), in.color.a);
}
