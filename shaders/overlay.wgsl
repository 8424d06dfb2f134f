// Overlay: triangles in pixel coordinates (origin top left, y down) for panel backgrounds,
// filled regions, axes, legends and text. Text samples a coverage atlas (R8); solid shapes
// point their uv at the atlas's white texel.

struct Frame {
    // x, y: frame size in pixels.
    size: vec4<f32>,
};

@group(0) @binding(0) var<uniform> frame: Frame;
@group(0) @binding(1) var atlas: texture_2d<f32>;
@group(0) @binding(2) var atlas_sampler: sampler;

struct Vertex {
    @location(0) pos_px: vec2<f32>,
    @location(1) uv: vec2<f32>,
    @location(2) color: vec4<f32>,
};

struct VsOut {
    @builtin(position) position: vec4<f32>,
    @location(0) uv: vec2<f32>,
    @location(1) color: vec4<f32>,
};

@vertex
fn vs_main(v: Vertex) -> VsOut {
    var out: VsOut;
    let ndc = vec2<f32>(v.pos_px.x / frame.size.x * 2.0 - 1.0, 1.0 - v.pos_px.y / frame.size.y * 2.0);
    out.position = vec4<f32>(ndc, 0.0, 1.0);
    out.uv = v.uv;
    out.color = v.color;
    return out;
}

@fragment
fn fs_main(in: VsOut) -> @location(0) vec4<f32> {
    let coverage = textureSample(atlas, atlas_sampler, in.uv).r;
    return vec4<f32>(in.color.rgb, in.color.a * coverage);
}
