// Depth-only pass that renders opaque instances from the key light into the shadow map.
// Appended to common.wgsl. Keep the vertex layouts in sync with `gpu_data::MeshVertex` and
// `gpu_data::MeshInstance` (only the locations used here are declared).

@group(0) @binding(0) var<uniform> frame: Frame;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) stretch: f32,
};

struct InstanceIn {
    @location(4) model_0: vec4<f32>,
    @location(5) model_1: vec4<f32>,
    @location(6) model_2: vec4<f32>,
    @location(7) model_3: vec4<f32>,
    @location(12) params: vec4<f32>,
};

@vertex
fn vs_shadow(v: VertexIn, inst: InstanceIn) -> @builtin(position) vec4<f32> {
    let model = mat4x4<f32>(inst.model_0, inst.model_1, inst.model_2, inst.model_3);
    let local = v.position + vec3<f32>(0.0, v.stretch * inst.params.y, 0.0);
    return frame.light_view_proj * model * vec4<f32>(local, 1.0);
}
