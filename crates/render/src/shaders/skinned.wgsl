// Linear blend skinning: every vertex moves with up to four joint matrices (world from bind)
// read from a storage buffer holding the frame's joints back to back. Appended to common.wgsl
// and mesh.wgsl (it shares their frame bindings, `VsOut` and `fs_main`). Keep the layouts in
// sync with `gpu_data::SkinnedMeshVertex` and `gpu_data::SkinnedInstance`.

@group(0) @binding(3) var<storage, read> joints: array<mat4x4<f32>>;

struct SkinnedVertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
    @location(3) joint_index: vec4<u32>,
    @location(4) weight: vec4<f32>,
};

struct SkinnedInstanceIn {
    @location(5) color: vec4<f32>,
    // x: roughness 0..1; y, z, w: unused.
    @location(6) params: vec4<f32>,
    @location(7) joint_base: u32,
};

// The weighted sum of the vertex's joint matrices.
fn skin_matrix(v: SkinnedVertexIn, base: u32) -> mat4x4<f32> {
    return joints[base + v.joint_index.x] * v.weight.x
        + joints[base + v.joint_index.y] * v.weight.y
        + joints[base + v.joint_index.z] * v.weight.z
        + joints[base + v.joint_index.w] * v.weight.w;
}

@vertex
fn vs_skinned(v: SkinnedVertexIn, inst: SkinnedInstanceIn) -> VsOut {
    let skin = skin_matrix(v, inst.joint_base);
    let world = skin * vec4<f32>(v.position, 1.0);
    // Joint matrices are rigid or uniformly scaled, so their 3x3 part turns normals correctly
    // up to length; the fragment shader normalises.
    let normal_matrix = mat3x3<f32>(skin[0].xyz, skin[1].xyz, skin[2].xyz);
    var out: VsOut;
    out.clip = frame.view_proj * world;
    out.world_pos = world.xyz;
    out.normal = normal_matrix * v.normal;
    out.uv = v.uv;
    out.color = inst.color;
    out.roughness = inst.params.x;
    return out;
}

@vertex
fn vs_skinned_shadow(v: SkinnedVertexIn, inst: SkinnedInstanceIn) -> @builtin(position) vec4<f32> {
    let skin = skin_matrix(v, inst.joint_base);
    return frame.light_view_proj * skin * vec4<f32>(v.position, 1.0);
}
