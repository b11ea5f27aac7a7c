// Screen-space rectangles in pixels (origin top-left): label panels, legend
// swatches and the runs of lit pixels of the built-in bitmap font. Each
// rectangle is two triangles of a plain vertex list (no instancing: software
// rasterisers pay per instance).

struct VertexIn {
    // Position, px from the top-left corner.
    @location(0) px: vec2<f32>,
    // Linear RGBA.
    @location(1) color: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec4<f32>,
};

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    out.clip = vec4<f32>(v.px.x * 2.0 * globals.viewport.z - 1.0, 1.0 - v.px.y * 2.0 * globals.viewport.w, 0.0, 1.0);
    out.color = v.color;
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    return encode_output(in.color);
}
