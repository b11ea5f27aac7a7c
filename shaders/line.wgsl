// Lines with a width in pixels (WebGL2 has no wide lines): every segment is a
// screen-space quad, two triangles over 4 vertices of one indexed,
// non-instanced draw (the index buffer repeats 4s + (0, 1, 2, 2, 1, 3)).
// Points are pulled from a data texture (WebGL2 has no storage buffers, and
// software rasterisers pay per instance): point i is the two texels
// (2·(i mod 1024), i / 1024) = anchor and (…+1, …) = offset.
//
// A point is anchor + displacement_scale · offset in the line's local frame,
// then world_from_local maps it to the world: that is how the sway
// exaggeration and the rotating boom frame stay on the GPU, so trails only
// ever append.
//
// Segment s of a draw joins points first + s·stride and
// min(first + (s + 1)·stride, last): a stride above 1 draws a long trail with
// fewer segments where they would be shorter than a pixel or two.

struct LineParams {
    world_from_local: mat4x4<f32>,
    // Linear RGBA at the newest end of the line.
    color: vec4<f32>,
    // x: width, px; y: displacement scale; z: brightness kept at the oldest end (1 = no fade).
    style: vec4<f32>,
    // x: first point of the draw; y: stride; z: last point of the line; w: first point of
    // the line (the fade runs from w to z).
    range: vec4<u32>,
};

@group(1) @binding(0) var<uniform> line: LineParams;
@group(2) @binding(0) var points: texture_2d<f32>;

const POINTS_PER_ROW: u32 = 1024u;

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec4<f32>,
};

fn clip_of_point(i: u32) -> vec4<f32> {
    let texel = vec2<i32>(i32(2u * (i % POINTS_PER_ROW)), i32(i / POINTS_PER_ROW));
    let anchor = textureLoad(points, texel, 0).xyz;
    let offset = textureLoad(points, texel + vec2<i32>(1, 0), 0).xyz;
    let local = anchor + line.style.y * offset;
    return globals.clip_from_world * (line.world_from_local * vec4<f32>(local, 1.0));
}

@vertex
fn vs_main(@builtin(vertex_index) vertex: u32) -> VertexOut {
    let segment = vertex / 4u;
    let corner = vertex % 4u;
    let ia = line.range.x + segment * line.range.y;
    let ib = min(ia + line.range.y, line.range.z);
    var a = clip_of_point(ia);
    var b = clip_of_point(ib);
    var out: VertexOut;

    // Clip the segment against the near plane (z = 0 in wgpu's clip space).
    if (a.z < 0.0 && b.z < 0.0) {
        out.clip = vec4<f32>(2.0, 2.0, 2.0, 1.0);
        out.color = vec4<f32>(0.0);
        return out;
    }
    if (a.z < 0.0) {
        a = mix(a, b, a.z / (a.z - b.z));
    } else if (b.z < 0.0) {
        b = mix(b, a, b.z / (b.z - a.z));
    }

    let half_size = 0.5 * globals.viewport.xy;
    let sa = a.xy / a.w * half_size;
    let sb = b.xy / b.w * half_size;
    let d = sb - sa;
    let len = length(d);
    var dir = vec2<f32>(1.0, 0.0);
    if (len > 1e-6) {
        dir = d / len;
    }
    let n = vec2<f32>(-dir.y, dir.x);
    let half_width = 0.5 * line.style.x;

    // Corners 0, 1 at a; 2, 3 at b; odd ones on the left. Square caps.
    let at_b = corner >= 2u;
    let side = select(-1.0, 1.0, (corner & 1u) == 1u);
    let along = select(-1.0, 1.0, at_b);
    let end = select(a, b, at_b);
    let s = select(sa, sb, at_b) + (n * side + dir * along) * half_width;
    out.clip = vec4<f32>(s / half_size * end.w, end.z, end.w);

    // Older points fade toward the background: the direction of time reads at a glance.
    let span = max(f32(line.range.z - line.range.w), 1.0);
    let age = 1.0 - f32(select(ia, ib, at_b) - line.range.w) / span;
    let keep = mix(1.0, line.style.z, clamp(age, 0.0, 1.0));
    out.color = vec4<f32>(mix(globals.background.rgb, line.color.rgb, keep), line.color.a);
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    return encode_output(in.color);
}

// The parts hidden behind something (a path behind the mast or inside the
// payload), drawn faintly in a second pass that passes only where the line is
// farther than what was drawn.
@fragment
fn fs_hidden(in: VertexOut) -> @location(0) vec4<f32> {
    return encode_output(vec4<f32>(in.color.rgb, in.color.a * 0.3));
}

// The older history of a long trail, as 1-px lines (one primitive per
// segment instead of two triangles): vertex k is point
// min(first + k·stride, last).
@vertex
fn vs_thin(@builtin(vertex_index) vertex: u32) -> VertexOut {
    let i = min(line.range.x + vertex * line.range.y, line.range.z);
    var out: VertexOut;
    out.clip = clip_of_point(i);
    let span = max(f32(line.range.z - line.range.w), 1.0);
    let age = 1.0 - f32(i - line.range.w) / span;
    let keep = mix(1.0, line.style.z, clamp(age, 0.0, 1.0));
    out.color = vec4<f32>(mix(globals.background.rgb, line.color.rgb, keep), line.color.a);
    return out;
}
