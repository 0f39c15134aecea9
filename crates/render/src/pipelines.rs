//! Bind group layouts and render pipelines, created once per renderer.

use crate::gpu_data::{
    LineInstance, MeshInstance, MeshVertex, OverlayVertex, PointInstance, SkinnedInstance,
    SkinnedMeshVertex,
};
use crate::shaders::{self, ShaderSource};

/// Depth format of the main pass and the shadow map.
pub(crate) const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

const MESH_VERTEX_ATTRIBUTES: [wgpu::VertexAttribute; 4] =
    wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32, 2 => Float32x3, 3 => Float32x2];
const MESH_INSTANCE_ATTRIBUTES: [wgpu::VertexAttribute; 9] = wgpu::vertex_attr_array![
    4 => Float32x4, 5 => Float32x4, 6 => Float32x4, 7 => Float32x4,
    8 => Float32x4, 9 => Float32x4, 10 => Float32x4, 11 => Float32x4, 12 => Float32x4
];
// `LineInstance` has padding after `end`, so its offsets are spelled out.
const LINE_ATTRIBUTES: [wgpu::VertexAttribute; 4] = [
    attribute(wgpu::VertexFormat::Float32x3, 0, 0),
    attribute(wgpu::VertexFormat::Float32, 12, 1),
    attribute(wgpu::VertexFormat::Float32x3, 16, 2),
    attribute(wgpu::VertexFormat::Float32x4, 32, 3),
];
const SKINNED_VERTEX_ATTRIBUTES: [wgpu::VertexAttribute; 5] = wgpu::vertex_attr_array![
    0 => Float32x3, 1 => Float32x3, 2 => Float32x2, 3 => Uint32x4, 4 => Float32x4
];
const SKINNED_INSTANCE_ATTRIBUTES: [wgpu::VertexAttribute; 3] =
    wgpu::vertex_attr_array![5 => Float32x4, 6 => Float32x4, 7 => Uint32];
const POINT_ATTRIBUTES: [wgpu::VertexAttribute; 3] =
    wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32, 2 => Float32x4];
const OVERLAY_VERTEX_ATTRIBUTES: [wgpu::VertexAttribute; 2] =
    wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x4];

const fn attribute(
    format: wgpu::VertexFormat,
    offset: u64,
    shader_location: u32,
) -> wgpu::VertexAttribute {
    wgpu::VertexAttribute {
        format,
        offset,
        shader_location,
    }
}

fn buffer_layout<T>(
    step_mode: wgpu::VertexStepMode,
    attributes: &[wgpu::VertexAttribute],
) -> wgpu::VertexBufferLayout<'_> {
    wgpu::VertexBufferLayout {
        array_stride: size_of::<T>() as u64,
        step_mode,
        attributes,
    }
}

/// The bind group layouts shared by the pipelines.
pub(crate) struct Layouts {
    /// Group 0 of the mesh pipeline: frame uniforms, shadow map, comparison sampler.
    pub frame_lit: wgpu::BindGroupLayout,
    /// Group 0 of the shadow and overlay pipelines: frame uniforms only.
    pub frame_plain: wgpu::BindGroupLayout,
    /// Group 1 of the mesh pipeline: part uniforms, base colour texture, sampler.
    pub part: wgpu::BindGroupLayout,
    /// Group 0 of the skinned pipeline: `frame_lit`'s entries plus the joint matrices.
    pub frame_skinned_lit: wgpu::BindGroupLayout,
    /// Group 0 of the skinned shadow pipeline: frame uniforms and the joint matrices.
    pub frame_skinned_plain: wgpu::BindGroupLayout,
}

fn entry(
    binding: u32,
    visibility: wgpu::ShaderStages,
    ty: wgpu::BindingType,
) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility,
        ty,
        count: None,
    }
}

fn uniform() -> wgpu::BindingType {
    wgpu::BindingType::Buffer {
        ty: wgpu::BufferBindingType::Uniform,
        has_dynamic_offset: false,
        min_binding_size: None,
    }
}

fn joints_storage() -> wgpu::BindingType {
    wgpu::BindingType::Buffer {
        ty: wgpu::BufferBindingType::Storage { read_only: true },
        has_dynamic_offset: false,
        min_binding_size: None,
    }
}

impl Layouts {
    pub fn new(device: &wgpu::Device) -> Self {
        let both = wgpu::ShaderStages::VERTEX_FRAGMENT;
        let fragment = wgpu::ShaderStages::FRAGMENT;
        let lit_entries = [
            entry(0, both, uniform()),
            entry(
                1,
                fragment,
                wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Depth,
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
            ),
            entry(
                2,
                fragment,
                wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Comparison),
            ),
        ];
        let joints = entry(3, wgpu::ShaderStages::VERTEX, joints_storage());
        let frame_skinned_lit = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("kdcap-render frame (skinned, lit)"),
            entries: &[lit_entries[0], lit_entries[1], lit_entries[2], joints],
        });
        let frame_skinned_plain =
            device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("kdcap-render frame (skinned, plain)"),
                entries: &[entry(0, both, uniform()), joints],
            });
        let frame_lit = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("kdcap-render frame (lit)"),
            entries: &lit_entries,
        });
        let frame_plain = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("kdcap-render frame (plain)"),
            entries: &[entry(0, both, uniform())],
        });
        let part = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("kdcap-render part"),
            entries: &[
                entry(0, fragment, uniform()),
                entry(
                    1,
                    fragment,
                    wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                ),
                entry(
                    2,
                    fragment,
                    wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                ),
            ],
        });
        Self {
            frame_lit,
            frame_plain,
            part,
            frame_skinned_lit,
            frame_skinned_plain,
        }
    }
}

/// Every pipeline; overlay pipelines are indexed by depth mode (0 tested, 1 on top).
pub(crate) struct Pipelines {
    pub mesh_opaque: wgpu::RenderPipeline,
    /// Writes the ghosts' depth only, so that only their nearest surface gets coloured.
    pub mesh_translucent_depth: wgpu::RenderPipeline,
    pub mesh_translucent: wgpu::RenderPipeline,
    pub shadow: wgpu::RenderPipeline,
    pub skinned: wgpu::RenderPipeline,
    pub skinned_shadow: wgpu::RenderPipeline,
    pub lines: [wgpu::RenderPipeline; 2],
    pub points: [wgpu::RenderPipeline; 2],
    pub triangles: [wgpu::RenderPipeline; 2],
}

/// What differs between the pipelines built by [`PipelineFactory::build`].
struct PipelineSpec<'a> {
    label: &'a str,
    module: &'a wgpu::ShaderModule,
    layout: &'a wgpu::PipelineLayout,
    vertex_entry: &'a str,
    /// `None` for the depth-only shadow pipeline.
    fragment_entry: Option<&'a str>,
    buffers: &'a [Option<wgpu::VertexBufferLayout<'a>>],
    cull_mode: Option<wgpu::Face>,
    blend: Option<wgpu::BlendState>,
    color_writes: wgpu::ColorWrites,
    depth_write: bool,
    depth_compare: wgpu::CompareFunction,
}

struct PipelineFactory<'a> {
    device: &'a wgpu::Device,
    target_format: wgpu::TextureFormat,
    sample_count: u32,
}

impl PipelineFactory<'_> {
    fn module(&self, source: &ShaderSource) -> wgpu::ShaderModule {
        self.device
            .create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(source.name),
                source: wgpu::ShaderSource::Wgsl(source.source.as_str().into()),
            })
    }

    fn build(&self, spec: &PipelineSpec<'_>) -> wgpu::RenderPipeline {
        let shadow = spec.fragment_entry.is_none();
        let targets = [Some(wgpu::ColorTargetState {
            format: self.target_format,
            blend: spec.blend,
            write_mask: spec.color_writes,
        })];
        self.device
            .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(spec.label),
                layout: Some(spec.layout),
                vertex: wgpu::VertexState {
                    module: spec.module,
                    entry_point: Some(spec.vertex_entry),
                    compilation_options: wgpu::PipelineCompilationOptions::default(),
                    buffers: spec.buffers,
                },
                primitive: wgpu::PrimitiveState {
                    topology: wgpu::PrimitiveTopology::TriangleList,
                    front_face: wgpu::FrontFace::Ccw,
                    cull_mode: spec.cull_mode,
                    ..wgpu::PrimitiveState::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(spec.depth_write),
                    depth_compare: Some(spec.depth_compare),
                    stencil: wgpu::StencilState::default(),
                    // Slope-scaled bias keeps lit surfaces from shadowing themselves (acne).
                    bias: if shadow {
                        wgpu::DepthBiasState {
                            constant: 2,
                            slope_scale: 2.0,
                            clamp: 0.0,
                        }
                    } else {
                        wgpu::DepthBiasState::default()
                    },
                }),
                multisample: wgpu::MultisampleState {
                    count: if shadow { 1 } else { self.sample_count },
                    ..wgpu::MultisampleState::default()
                },
                fragment: spec.fragment_entry.map(|entry_point| wgpu::FragmentState {
                    module: spec.module,
                    entry_point: Some(entry_point),
                    compilation_options: wgpu::PipelineCompilationOptions::default(),
                    targets: &targets,
                }),
                multiview_mask: None,
                cache: None,
            })
    }
}

impl Pipelines {
    pub fn new(
        device: &wgpu::Device,
        layouts: &Layouts,
        target_format: wgpu::TextureFormat,
        sample_count: u32,
    ) -> Self {
        let factory = PipelineFactory {
            device,
            target_format,
            sample_count,
        };
        let mesh_module = factory.module(&shaders::mesh());
        let shadow_module = factory.module(&shaders::shadow());
        let overlay_module = factory.module(&shaders::overlay());
        let skinned_module = factory.module(&shaders::skinned());
        let skinned_lit_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("kdcap-render skinned lit"),
            bind_group_layouts: &[Some(&layouts.frame_skinned_lit), Some(&layouts.part)],
            immediate_size: 0,
        });
        let skinned_plain_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("kdcap-render skinned plain"),
            bind_group_layouts: &[Some(&layouts.frame_skinned_plain)],
            immediate_size: 0,
        });
        let skinned_buffers = [
            Some(buffer_layout::<SkinnedMeshVertex>(
                wgpu::VertexStepMode::Vertex,
                &SKINNED_VERTEX_ATTRIBUTES,
            )),
            Some(buffer_layout::<SkinnedInstance>(
                wgpu::VertexStepMode::Instance,
                &SKINNED_INSTANCE_ATTRIBUTES,
            )),
        ];
        let lit_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("kdcap-render lit"),
            bind_group_layouts: &[Some(&layouts.frame_lit), Some(&layouts.part)],
            immediate_size: 0,
        });
        let plain_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("kdcap-render plain"),
            bind_group_layouts: &[Some(&layouts.frame_plain)],
            immediate_size: 0,
        });
        let mesh_buffers = [
            Some(buffer_layout::<MeshVertex>(
                wgpu::VertexStepMode::Vertex,
                &MESH_VERTEX_ATTRIBUTES,
            )),
            Some(buffer_layout::<MeshInstance>(
                wgpu::VertexStepMode::Instance,
                &MESH_INSTANCE_ATTRIBUTES,
            )),
        ];
        let mesh = |label, blend, color_writes, depth_write, depth_compare| PipelineSpec {
            label,
            module: &mesh_module,
            layout: &lit_layout,
            vertex_entry: "vs_main",
            fragment_entry: Some("fs_main"),
            buffers: &mesh_buffers,
            cull_mode: Some(wgpu::Face::Back),
            blend,
            color_writes,
            depth_write,
            depth_compare,
        };
        let line_buffers = [Some(buffer_layout::<LineInstance>(
            wgpu::VertexStepMode::Instance,
            &LINE_ATTRIBUTES,
        ))];
        let point_buffers = [Some(buffer_layout::<PointInstance>(
            wgpu::VertexStepMode::Instance,
            &POINT_ATTRIBUTES,
        ))];
        let triangle_buffers = [Some(buffer_layout::<OverlayVertex>(
            wgpu::VertexStepMode::Vertex,
            &OVERLAY_VERTEX_ATTRIBUTES,
        ))];
        let overlay = |label: &'static str, vertex_entry, fragment_entry, buffers, on_top: bool| {
            PipelineSpec {
                label,
                module: &overlay_module,
                layout: &plain_layout,
                vertex_entry,
                fragment_entry: Some(fragment_entry),
                buffers,
                cull_mode: None,
                blend: Some(wgpu::BlendState::ALPHA_BLENDING),
                color_writes: wgpu::ColorWrites::ALL,
                depth_write: false,
                depth_compare: if on_top {
                    wgpu::CompareFunction::Always
                } else {
                    wgpu::CompareFunction::LessEqual
                },
            }
        };
        let overlay_pair = |labels: [&'static str; 2], vertex_entry, fragment_entry, buffers| {
            [false, true].map(|on_top| {
                let label = labels[usize::from(on_top)];
                factory.build(&overlay(
                    label,
                    vertex_entry,
                    fragment_entry,
                    buffers,
                    on_top,
                ))
            })
        };
        Self {
            mesh_opaque: factory.build(&mesh(
                "kdcap-render mesh (opaque)",
                None,
                wgpu::ColorWrites::ALL,
                true,
                wgpu::CompareFunction::Less,
            )),
            mesh_translucent_depth: factory.build(&mesh(
                "kdcap-render mesh (translucent depth)",
                None,
                wgpu::ColorWrites::empty(),
                true,
                wgpu::CompareFunction::Less,
            )),
            mesh_translucent: factory.build(&mesh(
                "kdcap-render mesh (translucent)",
                Some(wgpu::BlendState::ALPHA_BLENDING),
                wgpu::ColorWrites::ALL,
                false,
                wgpu::CompareFunction::LessEqual,
            )),
            shadow: factory.build(&PipelineSpec {
                label: "kdcap-render shadow",
                module: &shadow_module,
                layout: &plain_layout,
                vertex_entry: "vs_shadow",
                fragment_entry: None,
                buffers: &mesh_buffers,
                cull_mode: None,
                blend: None,
                color_writes: wgpu::ColorWrites::ALL,
                depth_write: true,
                depth_compare: wgpu::CompareFunction::LessEqual,
            }),
            skinned: factory.build(&PipelineSpec {
                label: "kdcap-render skinned",
                module: &skinned_module,
                layout: &skinned_lit_layout,
                vertex_entry: "vs_skinned",
                fragment_entry: Some("fs_main"),
                buffers: &skinned_buffers,
                cull_mode: Some(wgpu::Face::Back),
                blend: None,
                color_writes: wgpu::ColorWrites::ALL,
                depth_write: true,
                depth_compare: wgpu::CompareFunction::Less,
            }),
            skinned_shadow: factory.build(&PipelineSpec {
                label: "kdcap-render skinned shadow",
                module: &skinned_module,
                layout: &skinned_plain_layout,
                vertex_entry: "vs_skinned_shadow",
                fragment_entry: None,
                buffers: &skinned_buffers,
                cull_mode: None,
                blend: None,
                color_writes: wgpu::ColorWrites::ALL,
                depth_write: true,
                depth_compare: wgpu::CompareFunction::LessEqual,
            }),
            lines: overlay_pair(
                [
                    "kdcap-render lines (depth-tested)",
                    "kdcap-render lines (on top)",
                ],
                "vs_line",
                "fs_color",
                &line_buffers,
            ),
            points: overlay_pair(
                [
                    "kdcap-render points (depth-tested)",
                    "kdcap-render points (on top)",
                ],
                "vs_point",
                "fs_point",
                &point_buffers,
            ),
            triangles: overlay_pair(
                [
                    "kdcap-render triangles (depth-tested)",
                    "kdcap-render triangles (on top)",
                ],
                "vs_triangle",
                "fs_color",
                &triangle_buffers,
            ),
        }
    }
}
