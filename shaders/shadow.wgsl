// The sun's shadow map: the instanced meshes drawn from the directional
// light (globals.light_clip_from_world), depth only. The ground shader
// compares its points with it (ground.wgsl).

struct ShadowIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) model_0: vec4<f32>,
    @location(3) model_1: vec4<f32>,
    @location(4) model_2: vec4<f32>,
    @location(5) model_3: vec4<f32>,
};

@vertex
fn vs_shadow(v: ShadowIn) -> @builtin(position) vec4<f32> {
    let world_from_mesh = mat4x4<f32>(v.model_0, v.model_1, v.model_2, v.model_3);
    return globals.light_clip_from_world * (world_from_mesh * vec4<f32>(v.position, 1.0));
}
