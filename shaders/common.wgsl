// Shared by every slewsway shader: the per-frame uniforms, colour encoding
// and the lighting model. The renderer prepends this file to each shader.
//
// Colours arrive in linear RGB. The render target is `Rgba8Unorm` (what
// egui-wgpu samples as-is), so the fragment shaders encode sRGB themselves
// when `globals.flags.x` is 1; for an `*Srgb` target the hardware encodes
// and the flag is 0.

struct Globals {
    clip_from_world: mat4x4<f32>,
    // xyz: camera position (world, m); w: 1 for a perspective camera, 0 for orthographic.
    eye: vec4<f32>,
    // xyz: unit vector along the camera's line of sight (world).
    forward: vec4<f32>,
    // xyz: unit vector from the scene toward the directional light (world); w: its intensity.
    light_dir: vec4<f32>,
    // Hemisphere light: colour from above (sky) and from below (ground bounce), linear RGB.
    sky: vec4<f32>,
    ground_bounce: vec4<f32>,
    // Background, linear RGB (the sky's colour at the horizon).
    background: vec4<f32>,
    // x, y: target size in pixels; z, w: 1/x, 1/y.
    viewport: vec4<f32>,
    // x: 1 = encode sRGB in the shader; y: 1 = the ground reads the shadow map;
    // z: the distance fog's scale (m; 0: no fog).
    flags: vec4<f32>,
    // The sun's orthographic camera: world to its clip space (the shadow map's).
    light_clip_from_world: mat4x4<f32>,
    // The inverse of clip_from_world (for the sky's rays).
    world_from_clip: mat4x4<f32>,
};

@group(0) @binding(0) var<uniform> globals: Globals;

fn srgb_from_linear(c: vec3<f32>) -> vec3<f32> {
    let x = clamp(c, vec3<f32>(0.0), vec3<f32>(1.0));
    let lo = x * 12.92;
    let hi = 1.055 * pow(x, vec3<f32>(1.0 / 2.4)) - 0.055;
    return select(hi, lo, x <= vec3<f32>(0.0031308));
}

// The value to write to the target for a linear colour.
fn encode_output(c: vec4<f32>) -> vec4<f32> {
    if (globals.flags.x > 0.5) {
        return vec4<f32>(srgb_from_linear(c.rgb), c.a);
    }
    return vec4<f32>(clamp(c.rgb, vec3<f32>(0.0), vec3<f32>(1.0)), c.a);
}

// Unit vector from a world point toward the viewer.
fn to_viewer(world: vec3<f32>) -> vec3<f32> {
    if (globals.eye.w > 0.5) {
        return normalize(globals.eye.xyz - world);
    }
    return -globals.forward.xyz;
}

// Simple physically based shading of a dielectric (painted steel, plastic):
// a hemisphere ambient (sky above, the ground's bounce below) and one
// directional light, its diffuse share Lambert's less what Fresnel reflects,
// its specular a GGX (Trowbridge–Reitz) lobe with Schlick's Fresnel (F0 =
// 0.04) and the Smith–Schlick visibility, for a surface of `roughness`.
fn shade(albedo: vec3<f32>, normal: vec3<f32>, world: vec3<f32>, roughness: f32) -> vec3<f32> {
    let n = normalize(normal);
    let l = globals.light_dir.xyz;
    let v = to_viewer(world);
    let h = normalize(l + v);
    let ndl = max(dot(n, l), 0.0);
    let ndv = max(dot(n, v), 1e-3);
    let ndh = max(dot(n, h), 0.0);
    let vdh = max(dot(v, h), 0.0);
    let a = roughness * roughness;
    let a2 = a * a;
    let q = ndh * ndh * (a2 - 1.0) + 1.0;
    let d = a2 / (3.14159265 * q * q);
    let k = (roughness + 1.0) * (roughness + 1.0) / 8.0;
    let vis = 1.0 / ((ndv * (1.0 - k) + k) * (ndl * (1.0 - k) + k));
    let f = 0.04 + 0.96 * pow(1.0 - vdh, 5.0);
    let spec = d * vis * f / 4.0;
    let hemi = mix(globals.ground_bounce.rgb, globals.sky.rgb, 0.5 + 0.5 * n.z);
    let sun = globals.light_dir.w * ndl;
    return albedo * (hemi + vec3<f32>(sun * (1.0 - f))) + vec3<f32>(spec * sun);
}

// Distance fog: `rgb` at `world` drawn toward the background with distance
// from the eye (at tower-crane scale the far side of the scene pales).
fn fogged(rgb: vec3<f32>, world: vec3<f32>) -> vec3<f32> {
    let scale = globals.flags.z;
    if (scale <= 0.0 || globals.eye.w < 0.5) {
        return rgb;
    }
    let d = length(world - globals.eye.xyz);
    let fog = 1.0 - exp(-d / scale);
    return mix(rgb, globals.background.rgb, 0.35 * fog);
}
