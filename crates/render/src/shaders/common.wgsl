// Types and helpers shared by every kdcap-render shader. The renderer prepends this file to
// mesh.wgsl, shadow.wgsl and overlay.wgsl before compiling them.

// Per-frame constants. Keep in sync with `gpu_data::FrameUniforms`.
struct Frame {
    view_proj: mat4x4<f32>,
    light_view_proj: mat4x4<f32>,
    // xyz: camera position in world space (metres); w: unused.
    camera_pos: vec4<f32>,
    // xyz: unit vector from the scene towards the key light; w: unused.
    light_dir: vec4<f32>,
    // rgb: key light colour times intensity (linear); a: unused.
    light_color: vec4<f32>,
    // rgb: hemisphere ambient from above / below (linear); a: unused.
    sky_color: vec4<f32>,
    ground_color: vec4<f32>,
    // x, y: target size in pixels; z, w: their reciprocals.
    viewport: vec4<f32>,
    // x: 1 when the target is not an sRGB format and the shader must encode;
    // y: shadow map texel size in uv; z: 1 when shadows are on; w: shadow normal offset (m).
    options: vec4<f32>,
};

// Converts a linear colour to sRGB when the target format does not do it in hardware.
fn encode_output(linear: vec4<f32>) -> vec4<f32> {
    if frame.options.x < 0.5 {
        return linear;
    }
    let c = clamp(linear.rgb, vec3<f32>(0.0), vec3<f32>(1.0));
    let low = c * 12.92;
    let high = 1.055 * pow(c, vec3<f32>(1.0 / 2.4)) - 0.055;
    return vec4<f32>(select(high, low, c <= vec3<f32>(0.0031308)), linear.a);
}

// Pulls a world-space point a little towards the camera along the view ray, so overlays lying on
// a surface (the support polygon on the ground, the grid) win the depth test without moving on
// screen.
fn towards_camera(p_in_world: vec3<f32>) -> vec3<f32> {
    return mix(p_in_world, frame.camera_pos.xyz, 0.002);
}
