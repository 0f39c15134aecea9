//! GPU-side meshes, textures and growable buffers owned by the renderer.

use wgpu::util::DeviceExt as _;

use crate::gpu_data::{PartUniforms, SkinnedMeshVertex};
use crate::mesh::MeshData;
use crate::skin::SkinnedMesh;

/// One drawable part: geometry plus its material bind group.
pub(crate) struct GpuPart {
    pub vertices: wgpu::Buffer,
    pub indices: wgpu::Buffer,
    pub index_count: u32,
    pub material: wgpu::BindGroup,
}

/// A mesh kind: every part is drawn with the same instance run.
pub(crate) struct GpuMesh {
    pub parts: Vec<GpuPart>,
}

/// Shared state for creating part bind groups.
pub(crate) struct PartFactory<'a> {
    pub device: &'a wgpu::Device,
    pub queue: &'a wgpu::Queue,
    pub layout: &'a wgpu::BindGroupLayout,
    pub sampler: &'a wgpu::Sampler,
    /// A 1×1 white texture for parts without a base colour texture.
    pub white: &'a wgpu::TextureView,
}

impl PartFactory<'_> {
    /// Uploads `mesh` with a base colour factor and an optional sRGB texture.
    pub fn part(
        &self,
        label: &str,
        mesh: &MeshData,
        base_color: [f32; 4],
        texture: Option<&image::RgbaImage>,
    ) -> GpuPart {
        let vertices = self
            .device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents: bytemuck::cast_slice(&mesh.vertices),
                usage: wgpu::BufferUsages::VERTEX,
            });
        let indices = self
            .device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents: bytemuck::cast_slice(&mesh.indices),
                usage: wgpu::BufferUsages::INDEX,
            });
        GpuPart {
            vertices,
            indices,
            index_count: mesh.indices.len() as u32,
            material: self.material(label, base_color, texture),
        }
    }

    /// A material bind group: base colour factor and an optional sRGB texture (white without).
    pub fn material(
        &self,
        label: &str,
        base_color: [f32; 4],
        texture: Option<&image::RgbaImage>,
    ) -> wgpu::BindGroup {
        let uniforms = self
            .device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents: bytemuck::bytes_of(&PartUniforms { base_color }),
                usage: wgpu::BufferUsages::UNIFORM,
            });
        let texture_view =
            texture.map(|image| upload_srgb_texture(self.device, self.queue, label, image));
        self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(label),
            layout: self.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: uniforms.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(
                        texture_view.as_ref().unwrap_or(self.white),
                    ),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::Sampler(self.sampler),
                },
            ],
        })
    }

    /// Uploads a skinned mesh with its material.
    pub fn skinned(&self, label: &str, mesh: &SkinnedMesh) -> GpuSkinnedMesh {
        let vertices: Vec<SkinnedMeshVertex> = mesh
            .vertices()
            .iter()
            .map(|v| SkinnedMeshVertex {
                position: v.position.to_array(),
                normal: v.normal.to_array(),
                uv: v.uv,
                joints: v.joints.map(u32::from),
                weights: v.weights,
            })
            .collect();
        let buffer = |contents: &[u8], usage| {
            self.device
                .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some(label),
                    contents,
                    usage,
                })
        };
        GpuSkinnedMesh {
            vertices: buffer(bytemuck::cast_slice(&vertices), wgpu::BufferUsages::VERTEX),
            indices: buffer(
                bytemuck::cast_slice(mesh.indices()),
                wgpu::BufferUsages::INDEX,
            ),
            index_count: mesh.indices().len() as u32,
            joint_count: mesh.joint_count(),
            material: self.material(label, mesh.base_color(), mesh.base_color_texture()),
        }
    }
}

/// An uploaded skinned mesh.
pub(crate) struct GpuSkinnedMesh {
    pub vertices: wgpu::Buffer,
    pub indices: wgpu::Buffer,
    pub index_count: u32,
    pub joint_count: usize,
    pub material: wgpu::BindGroup,
}

/// Uploads an sRGB-encoded RGBA image as a sampled texture.
pub(crate) fn upload_srgb_texture(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    label: &str,
    image: &image::RgbaImage,
) -> wgpu::TextureView {
    let texture = device.create_texture_with_data(
        queue,
        &wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d {
                width: image.width().max(1),
                height: image.height().max(1),
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba8UnormSrgb,
            usage: wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        },
        wgpu::util::TextureDataOrder::LayerMajor,
        image.as_raw(),
    );
    texture.create_view(&wgpu::TextureViewDescriptor::default())
}

/// A buffer rewritten every frame that grows (doubling) when the data outgrows it.
pub(crate) struct GrowableBuffer {
    label: &'static str,
    usage: wgpu::BufferUsages,
    buffer: wgpu::Buffer,
}

impl GrowableBuffer {
    pub fn new(device: &wgpu::Device, label: &'static str, usage: wgpu::BufferUsages) -> Self {
        let usage = usage | wgpu::BufferUsages::COPY_DST;
        Self {
            label,
            usage,
            buffer: Self::create(device, label, usage, 4096),
        }
    }

    fn create(
        device: &wgpu::Device,
        label: &str,
        usage: wgpu::BufferUsages,
        size: u64,
    ) -> wgpu::Buffer {
        device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size,
            usage,
            mapped_at_creation: false,
        })
    }

    /// Queues `parts` for upload back to back from offset 0, growing the buffer first if
    /// needed; returns whether it grew (a new buffer: bind groups on it must be remade).
    pub fn write(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, parts: &[&[u8]]) -> bool {
        let needed: u64 = parts.iter().map(|p| p.len() as u64).sum();
        let grow = needed > self.buffer.size();
        if grow {
            let size = needed.next_power_of_two();
            tracing::debug!(label = self.label, size, "growing buffer");
            self.buffer = Self::create(device, self.label, self.usage, size);
        }
        let mut offset = 0;
        for part in parts.iter().filter(|p| !p.is_empty()) {
            queue.write_buffer(&self.buffer, offset, part);
            offset += part.len() as u64;
        }
        grow
    }

    pub fn buffer(&self) -> &wgpu::Buffer {
        &self.buffer
    }
}
