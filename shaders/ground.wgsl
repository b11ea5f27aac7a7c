// The ground: a disc at height z, a grid drawn from the world position
// (minor lines every `spacing` m, major every 5th), soft blob shadows under
// the payloads, and a fade into the background at the edge.

struct Ground {
    // xy: centre (world, m); z: height z2 (m); w: half the side (m).
    square: vec4<f32>,
    // x: grid spacing (m); y: 1 = draw the grid; z: number of shadows.
    grid: vec4<f32>,
    // The ground, its grid lines (both already lit: the ground is flat, so
    // its lighting is one number) and the background, as written to the
    // target (sRGB-encoded for an Rgba8Unorm target): this shader covers most
    // of the image, so it mixes encoded colours instead of encoding each pixel.
    color: vec4<f32>,
    line_color: vec4<f32>,
    background: vec4<f32>,
    // The sky's colour at the top of the image (the background is its horizon).
    zenith: vec4<f32>,
    // Up to 4 shadows: xy centre (world, m), z radius (m), w darkness (0–1).
    shadows: array<vec4<f32>, 4>,
};

@group(0) @binding(1) var<uniform> ground: Ground;
@group(0) @binding(2) var shadow_map: texture_depth_2d;
@group(0) @binding(3) var shadow_sampler: sampler_comparison;

// How much of the sun reaches the ground point `world` (1 lit, 0 in the
// shadow of a mesh): one comparison, filtered over the 2 × 2 texels around
// it by the linear comparison sampler.
fn sunlit(world: vec3<f32>) -> f32 {
    let c = globals.light_clip_from_world * vec4<f32>(world, 1.0);
    let uv = vec2<f32>(0.5 + 0.5 * c.x, 0.5 - 0.5 * c.y);
    let lit = textureSampleCompare(shadow_map, shadow_sampler, uv, c.z - 0.002);
    let inside = all(uv >= vec2<f32>(0.0)) && all(uv <= vec2<f32>(1.0)) && c.z <= 1.0;
    return select(1.0, lit, inside);
}

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
};

// A 16-gon around the square's centre whose inscribed circle has radius
// `square.w` (the fade reaches the background there): 16 triangles from the
// centre, `vertex_index` 0..48. Cheaper to fill than the square's corners.
const SIDES: u32 = 16u;

@vertex
fn vs_main(@builtin(vertex_index) vertex: u32) -> VertexOut {
    let tri = vertex / 3u;
    let k = vertex % 3u;
    let step = 6.28318530718 / f32(SIDES);
    let a = f32(tri + select(0u, 1u, k == 2u)) * step;
    let r = select(ground.square.w / cos(0.5 * step), 0.0, k == 0u);
    let world = vec3<f32>(ground.square.xy + r * vec2<f32>(cos(a), sin(a)), ground.square.z);
    var out: VertexOut;
    out.clip = globals.clip_from_world * vec4<f32>(world, 1.0);
    out.world = world;
    return out;
}

// Kept cheap: it covers most of the image, and a software rasteriser with
// MSAA runs it for every sample.
@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    let p = in.world.xy;
    var rgb = ground.color.rgb;
    if (ground.grid.y > 0.5) {
        // Grid coordinates and their change per pixel.
        let c = p / ground.grid.x;
        let w = max(fwidth(c), vec2<f32>(1e-6));
        // Distance to the nearest minor line and to the nearest major (every 5th) line, px.
        let minor = abs(fract(c - 0.5) - 0.5) / w;
        let major = abs(fract(0.2 * c - 0.5) - 0.5) / (0.2 * w);
        let on_minor = 1.0 - clamp(min(minor.x, minor.y), 0.0, 1.0);
        let on_major = 1.0 - clamp(min(major.x, major.y) - 0.3, 0.0, 1.0);
        // Fade out lines closer than ~3 px to each other (far away, grazing angles).
        let spread = max(w.x, w.y);
        let minor_density = clamp(1.5 - 3.0 * spread, 0.0, 1.0);
        let major_density = clamp(1.5 - 0.6 * spread, 0.0, 1.0);
        let on = max(0.55 * on_minor * minor_density, on_major * major_density);
        rgb = mix(rgb, ground.line_color.rgb, on);
    }
    if (globals.flags.y > 0.5) {
        // In the shadow the sun's share of the ground's light is gone.
        rgb = rgb * mix(ground.grid.w, 1.0, sunlit(in.world));
    }
    let count = i32(ground.grid.z);
    for (var i = 0; i < count; i = i + 1) {
        let s = ground.shadows[i];
        let d = p - s.xy;
        let r2 = dot(d, d) / (s.z * s.z);
        rgb = rgb * (1.0 - s.w * (1.0 - smoothstep(0.0, 1.0, r2)));
    }
    // Fade into the background toward the edge of the square (on the squared radius: no sqrt).
    let e = (p - ground.square.xy) / ground.square.w;
    let fade = smoothstep(0.3, 1.0, dot(e, e));
    return vec4<f32>(mix(rgb, ground.background.rgb, fade), 1.0);
}

// The sky behind everything, in a perspective view: the background at and
// below the horizon (where the ground fades into it), deepening to the
// zenith colour overhead, by each pixel's ray's elevation. One triangle over
// the whole target.
struct SkyOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) ndc: vec2<f32>,
};

@vertex
fn vs_sky(@builtin(vertex_index) vertex: u32) -> SkyOut {
    let x = f32((vertex << 1u) & 2u) * 2.0 - 1.0;
    let y = f32(vertex & 2u) * 2.0 - 1.0;
    var out: SkyOut;
    out.clip = vec4<f32>(x, y, 1.0, 1.0);
    out.ndc = vec2<f32>(x, y);
    return out;
}

@fragment
fn fs_sky(in: SkyOut) -> @location(0) vec4<f32> {
    let far = globals.world_from_clip * vec4<f32>(in.ndc, 1.0, 1.0);
    let ray = normalize(far.xyz / far.w - globals.eye.xyz);
    let t = clamp(ray.z / 0.7, 0.0, 1.0);
    return vec4<f32>(mix(ground.background.rgb, ground.zenith.rgb, sqrt(t)), 1.0);
}
