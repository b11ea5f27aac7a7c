// Lit, instanced meshes: the unit sphere and the unit cylinder, placed by a
// per-instance model matrix (world_from_mesh) and its normal matrix.

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) model_0: vec4<f32>,
    @location(3) model_1: vec4<f32>,
    @location(4) model_2: vec4<f32>,
    @location(5) model_3: vec4<f32>,
    @location(6) normal_0: vec3<f32>,
    @location(7) normal_1: vec3<f32>,
    @location(8) normal_2: vec3<f32>,
    @location(9) color: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
};

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    let world_from_mesh = mat4x4<f32>(v.model_0, v.model_1, v.model_2, v.model_3);
    let normal_from_mesh = mat3x3<f32>(v.normal_0, v.normal_1, v.normal_2);
    let world = world_from_mesh * vec4<f32>(v.position, 1.0);
    var out: VertexOut;
    out.clip = globals.clip_from_world * world;
    out.world = world.xyz;
    out.normal = normal_from_mesh * v.normal;
    out.color = v.color;
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    let rgb = fogged(shade(in.color.rgb, in.normal, in.world, 0.6), in.world);
    return encode_output(vec4<f32>(rgb, in.color.a));
}

// The sun's shadow map: the same instances from the directional light
// (globals.light_clip_from_world), depth only; the ground shader compares
// its points with it (ground.wgsl).
@vertex
fn vs_shadow(v: VertexIn) -> @builtin(position) vec4<f32> {
    let world_from_mesh = mat4x4<f32>(v.model_0, v.model_1, v.model_2, v.model_3);
    return globals.light_clip_from_world * (world_from_mesh * vec4<f32>(v.position, 1.0));
}
