//! Plain-old-data structs uploaded to the GPU.
//!
//! Every struct is `#[repr(C)]` and [`bytemuck::Pod`] with explicit padding fields, so its byte
//! layout is exactly what the shaders declare. Keep each in sync with the WGSL named on it.

use bytemuck::{Pod, Zeroable};

/// Per-frame constants. Keep in sync with `struct Frame` in `shaders/common.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub(crate) struct FrameUniforms {
    pub view_proj: [[f32; 4]; 4],
    pub light_view_proj: [[f32; 4]; 4],
    /// xyz: camera position in world space (m); w: unused padding.
    pub camera_pos: [f32; 4],
    /// xyz: unit vector towards the key light; w: unused padding.
    pub light_dir: [f32; 4],
    /// rgb: key light colour × intensity (linear); a: unused padding.
    pub light_color: [f32; 4],
    pub sky_color: [f32; 4],
    pub ground_color: [f32; 4],
    /// Width and height in pixels, then their reciprocals.
    pub viewport: [f32; 4],
    /// x: encode sRGB in the shader; y: shadow texel size (uv); z: shadows on; w: shadow normal
    /// offset (m).
    pub options: [f32; 4],
}

/// Per-part material constants. Keep in sync with `struct Part` in `shaders/mesh.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub(crate) struct PartUniforms {
    /// Linear RGBA base colour factor.
    pub base_color: [f32; 4],
}

/// One mesh vertex. Keep in sync with `struct VertexIn` in `shaders/mesh.wgsl` and
/// `shaders/shadow.wgsl` (locations 0..=3).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct MeshVertex {
    /// Position in mesh space.
    pub position: [f32; 3],
    /// -1, 0 or +1: capsule vertices move this many half-heights along local Y.
    pub stretch: f32,
    /// Unit normal in mesh space.
    pub normal: [f32; 3],
    /// Texture coordinate.
    pub uv: [f32; 2],
}

/// One mesh instance. Keep in sync with `struct InstanceIn` in `shaders/mesh.wgsl` and
/// `shaders/shadow.wgsl` (locations 4..=12).
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub(crate) struct MeshInstance {
    /// Column-major world-from-mesh matrix.
    pub model: [[f32; 4]; 4],
    /// Inverse-transpose of the model's 3×3 part, columns padded to vec4 (w unused).
    pub normal: [[f32; 4]; 3],
    /// Linear RGBA colour multiplied with the part's base colour.
    pub color: [f32; 4],
    /// x: roughness; y: capsule half-height in mesh units; z, w: unused padding.
    pub params: [f32; 4],
}

/// One wide line segment. Keep in sync with `struct LineIn` in `shaders/overlay.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub(crate) struct LineInstance {
    pub start: [f32; 3],
    pub width_px: f32,
    pub end: [f32; 3],
    pub _padding: f32,
    pub color: [f32; 4],
}

/// One round point marker. Keep in sync with `struct PointIn` in `shaders/overlay.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub(crate) struct PointInstance {
    pub center: [f32; 3],
    pub size_px: f32,
    pub color: [f32; 4],
}

/// One unlit overlay triangle vertex. Keep in sync with `struct TriangleIn` in
/// `shaders/overlay.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub(crate) struct OverlayVertex {
    pub position: [f32; 3],
    pub color: [f32; 4],
}

/// One skinned mesh vertex. Keep in sync with `struct SkinnedVertexIn` in
/// `shaders/skinned.wgsl` (locations 0..=4).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub(crate) struct SkinnedMeshVertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
    pub uv: [f32; 2],
    pub joints: [u32; 4],
    pub weights: [f32; 4],
}

/// One skinned draw. Keep in sync with `struct SkinnedInstanceIn` in `shaders/skinned.wgsl`
/// (locations 5..=7).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub(crate) struct SkinnedInstance {
    /// Linear RGB and opacity.
    pub color: [f32; 4],
    /// x: roughness 0..1; y, z, w: unused.
    pub params: [f32; 4],
    /// Index of the draw's first joint matrix in the frame's joint buffer.
    pub joint_base: u32,
    pub _padding: [u32; 3],
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_match_the_wgsl_layouts() {
        // Uniform structs: 2 mat4 + 7 vec4; vertex strides as the pipelines declare them.
        assert_eq!(size_of::<FrameUniforms>(), 2 * 64 + 7 * 16);
        assert_eq!(size_of::<PartUniforms>(), 16);
        assert_eq!(size_of::<MeshVertex>(), 36);
        assert_eq!(size_of::<MeshInstance>(), 64 + 48 + 16 + 16);
        assert_eq!(size_of::<LineInstance>(), 48);
        assert_eq!(size_of::<PointInstance>(), 32);
        assert_eq!(size_of::<OverlayVertex>(), 28);
        assert_eq!(size_of::<SkinnedMeshVertex>(), 64);
        assert_eq!(size_of::<SkinnedInstance>(), 48);
    }
}
