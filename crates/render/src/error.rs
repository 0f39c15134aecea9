//! The renderer's error type.

use std::path::PathBuf;

/// What can go wrong while setting up the GPU, loading models or rendering.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RenderError {
    /// No GPU adapter (not even a software one) is available.
    #[error(
        "no graphics adapter found ({reason}). kdcap renders with wgpu on Vulkan, Metal or DX12; \
         on a Linux machine without a GPU install Mesa's software Vulkan driver (lavapipe) with \
         `apt-get install mesa-vulkan-drivers`, and check `vulkaninfo --summary` lists llvmpipe"
    )]
    NoAdapter {
        /// What wgpu said.
        reason: String,
    },
    /// The adapter refused to create a device.
    #[error("the graphics adapter {adapter} could not create a device: {source}")]
    RequestDevice {
        /// Adapter name.
        adapter: String,
        /// What wgpu said.
        #[source]
        source: wgpu::RequestDeviceError,
    },
    /// A render target of zero or oversized extent.
    #[error("render target size {width}×{height} is invalid (each side must be 1..={max})")]
    InvalidSize {
        /// Requested width, px.
        width: u32,
        /// Requested height, px.
        height: u32,
        /// The device's largest 2D texture side, px.
        max: u32,
    },
    /// Reading the rendered image back failed.
    #[error("reading the rendered image back from the GPU failed: {reason}")]
    Readback {
        /// Why.
        reason: String,
    },
    /// The GPU reported a validation or out-of-memory error.
    #[error("the GPU rejected the frame: {reason}")]
    Gpu {
        /// What wgpu said.
        reason: String,
    },
    /// The glTF file could not be read or parsed.
    #[error("glTF file {}: {source}", path.display())]
    Gltf {
        /// The file.
        path: PathBuf,
        /// What the gltf crate said.
        #[source]
        source: gltf::Error,
    },
    /// The glTF file uses something the renderer does not draw.
    #[error("glTF file {}: unsupported feature: {feature}", path.display())]
    GltfUnsupported {
        /// The file.
        path: PathBuf,
        /// The feature.
        feature: String,
    },
    /// A draw list refers to a model this renderer never uploaded.
    #[error("draw list refers to model {id} but only {uploaded} models were uploaded")]
    UnknownModel {
        /// The model's index.
        id: u32,
        /// How many models the renderer has.
        uploaded: usize,
    },
    /// A skinned mesh whose data cannot be drawn.
    #[error("invalid skinned mesh: {reason}")]
    InvalidSkinnedMesh {
        /// What is wrong.
        reason: String,
    },
    /// A draw list refers to a skinned mesh this renderer does not hold.
    #[error("draw list refers to skinned mesh {id}, which this renderer does not hold")]
    UnknownSkinnedMesh {
        /// The mesh's index.
        id: u32,
    },
    /// A skinned draw gives a different number of joint matrices than its mesh has joints.
    #[error("skinned mesh {id} has {expected} joints but the draw gives {given} matrices")]
    JointCount {
        /// The mesh's index.
        id: u32,
        /// Joints of the mesh.
        expected: usize,
        /// Matrices given.
        given: usize,
    },
}
