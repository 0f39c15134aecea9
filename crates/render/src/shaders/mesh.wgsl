// Lit, shadowed, instanced meshes (built-in primitives and glTF parts).
// Appended to common.wgsl. Keep the vertex layouts in sync with `gpu_data::MeshVertex` and
// `gpu_data::MeshInstance`, and `Part` with `gpu_data::PartUniforms`.

@group(0) @binding(0) var<uniform> frame: Frame;
@group(0) @binding(1) var shadow_map: texture_depth_2d;
@group(0) @binding(2) var shadow_sampler: sampler_comparison;

struct Part {
    base_color: vec4<f32>,
};
@group(1) @binding(0) var<uniform> part: Part;
@group(1) @binding(1) var base_texture: texture_2d<f32>;
@group(1) @binding(2) var base_sampler: sampler;

struct VertexIn {
    @location(0) position: vec3<f32>,
    // -1, 0 or +1: how far along local Y the capsule's half-height moves this vertex.
    @location(1) stretch: f32,
    @location(2) normal: vec3<f32>,
    @location(3) uv: vec2<f32>,
};

struct InstanceIn {
    @location(4) model_0: vec4<f32>,
    @location(5) model_1: vec4<f32>,
    @location(6) model_2: vec4<f32>,
    @location(7) model_3: vec4<f32>,
    @location(8) normal_0: vec4<f32>,
    @location(9) normal_1: vec4<f32>,
    @location(10) normal_2: vec4<f32>,
    @location(11) color: vec4<f32>,
    // x: roughness 0..1; y: capsule half-height in mesh units; z, w: unused.
    @location(12) params: vec4<f32>,
};

struct VsOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world_pos: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
    @location(3) color: vec4<f32>,
    @location(4) roughness: f32,
};

@vertex
fn vs_main(v: VertexIn, inst: InstanceIn) -> VsOut {
    let model = mat4x4<f32>(inst.model_0, inst.model_1, inst.model_2, inst.model_3);
    let normal_matrix = mat3x3<f32>(inst.normal_0.xyz, inst.normal_1.xyz, inst.normal_2.xyz);
    let local = v.position + vec3<f32>(0.0, v.stretch * inst.params.y, 0.0);
    let world = model * vec4<f32>(local, 1.0);
    var out: VsOut;
    out.clip = frame.view_proj * world;
    out.world_pos = world.xyz;
    out.normal = normal_matrix * v.normal;
    out.uv = v.uv;
    out.color = inst.color;
    out.roughness = inst.params.x;
    return out;
}

// Fraction of key light reaching `p_in_world` (1 = fully lit), 3x3 PCF.
fn key_light_visibility(p_in_world: vec3<f32>, n: vec3<f32>) -> f32 {
    if frame.options.z < 0.5 {
        return 1.0;
    }
    let texel = frame.options.y;
    // Normal offset against acne on surfaces at grazing angles to the light.
    let offset_p = p_in_world + n * frame.options.w;
    let light_clip = frame.light_view_proj * vec4<f32>(offset_p, 1.0);
    let ndc = light_clip.xyz / light_clip.w;
    let uv = vec2<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5);
    if any(uv < vec2<f32>(0.0)) || any(uv > vec2<f32>(1.0)) || ndc.z > 1.0 {
        return 1.0;
    }
    var lit = 0.0;
    for (var y = -1; y <= 1; y += 1) {
        for (var x = -1; x <= 1; x += 1) {
            let offset = vec2<f32>(f32(x), f32(y)) * texel;
            lit += textureSampleCompareLevel(shadow_map, shadow_sampler, uv + offset, ndc.z - 0.0005);
        }
    }
    return lit / 9.0;
}

@fragment
fn fs_main(in: VsOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    let texel = textureSample(base_texture, base_sampler, in.uv);
    var n = normalize(in.normal);
    if !front {
        n = -n;
    }
    let albedo = in.color.rgb * part.base_color.rgb * texel.rgb;
    let alpha = in.color.a * part.base_color.a * texel.a;

    let l = frame.light_dir.xyz;
    let v = normalize(frame.camera_pos.xyz - in.world_pos);
    let h = normalize(l + v);
    let n_dot_l = max(dot(n, l), 0.0);
    let roughness = clamp(in.roughness, 0.04, 1.0);
    let shininess = exp2(mix(10.0, 1.0, roughness));
    // Normalised Blinn-Phong, damped for rough surfaces.
    let specular = pow(max(dot(n, h), 0.0), shininess) * (shininess + 8.0) / 25.1327
        * 0.04 * (1.0 - roughness * 0.7);
    let ambient = mix(frame.ground_color.rgb, frame.sky_color.rgb, n.y * 0.5 + 0.5);
    let visibility = key_light_visibility(in.world_pos, n);
    let direct = frame.light_color.rgb * n_dot_l * visibility;
    let rgb = albedo * (ambient + direct) + direct * specular;
    return encode_output(vec4<f32>(rgb, alpha));
}
