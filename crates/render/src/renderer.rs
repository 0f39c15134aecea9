//! The forward renderer: a shadow pass, then one main pass with opaque, translucent and overlay
//! draws, recorded into a caller's command encoder.

use crate::batch::{MeshBatches, MeshDraw, builtin};
use crate::camera::Camera;
use crate::draw_list::{Color, DrawList};
use crate::error::RenderError;
use crate::frame::{SHADOW_MAP_SIZE, frame_uniforms, linear_to_srgb};
use crate::gpu_data::{FrameUniforms, SkinnedInstance};
use crate::mesh;
use crate::model::{Model, ModelId};
use crate::overlay::Overlays;
use crate::pipelines::{DEPTH_FORMAT, Layouts, Pipelines};
use crate::resources::{GpuMesh, GpuSkinnedMesh, GrowableBuffer, PartFactory, upload_srgb_texture};
use crate::skin::{SkinnedMesh, SkinnedMeshId};

/// Counts from the last [`Renderer::render`], for tests and profiling.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FrameStats {
    /// Instanced mesh colour draws in the main pass (one per mesh kind, part and pass; the
    /// ghosts' depth pre-pass is not counted).
    pub mesh_draws: u32,
    /// Mesh instances drawn in the main pass.
    pub mesh_instances: u32,
    /// Instanced mesh draws in the shadow pass.
    pub shadow_draws: u32,
    /// Overlay draws (lines, points, triangles in both depth modes).
    pub overlay_draws: u32,
    /// Skinned mesh draws in the main pass.
    pub skinned_draws: u32,
}

/// One skinned draw of the frame: which mesh, and its instance in the instance buffer.
struct SkinnedDraw {
    mesh: usize,
    instance: u32,
}

/// The frame's skinned draws and the GPU copies of their instances and joint matrices.
#[derive(Default)]
struct SkinnedFrame {
    draws: Vec<SkinnedDraw>,
    instances: Vec<SkinnedInstance>,
    joints: Vec<[f32; 16]>,
}

/// Depth (and multisampled colour) textures matching the current target size.
struct FrameTargets {
    size: [u32; 2],
    depth: wgpu::TextureView,
    msaa_color: Option<wgpu::TextureView>,
}

/// Draws [`DrawList`]s into any colour target of the format it was created for.
///
/// It owns pipelines, built-in meshes, uploaded models and per-frame buffers, but not the
/// device: pass in the app's (eframe's) device and queue, or use
/// [`crate::OffscreenRenderer`] which sets one up.
pub struct Renderer {
    device: wgpu::Device,
    queue: wgpu::Queue,
    target_format: wgpu::TextureFormat,
    sample_count: u32,
    layouts: Layouts,
    pipelines: Pipelines,
    frame_uniforms: wgpu::Buffer,
    frame_lit: wgpu::BindGroup,
    frame_plain: wgpu::BindGroup,
    shadow_map: wgpu::TextureView,
    shadow_sampler: wgpu::Sampler,
    frame_skinned_lit: wgpu::BindGroup,
    frame_skinned_plain: wgpu::BindGroup,
    part_sampler: wgpu::Sampler,
    white: wgpu::TextureView,
    meshes: Vec<GpuMesh>,
    skinned_meshes: Vec<Option<GpuSkinnedMesh>>,
    skinned: SkinnedFrame,
    skinned_instances: GrowableBuffer,
    joints: GrowableBuffer,
    batches: MeshBatches,
    overlays: Overlays,
    instances: GrowableBuffer,
    lines: GrowableBuffer,
    points: GrowableBuffer,
    triangles: GrowableBuffer,
    targets: Option<FrameTargets>,
    stats: FrameStats,
}

impl Renderer {
    /// Creates pipelines for colour targets of `target_format` with `sample_count` samples
    /// (1 = no MSAA; the caller checks the adapter supports the count, see
    /// [`crate::supported_sample_count`]).
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        target_format: wgpu::TextureFormat,
        sample_count: u32,
    ) -> Self {
        let layouts = Layouts::new(device);
        let pipelines = Pipelines::new(device, &layouts, target_format, sample_count);
        let frame_uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("kdcap-render frame uniforms"),
            size: size_of::<FrameUniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let shadow_map = device
            .create_texture(&wgpu::TextureDescriptor {
                label: Some("kdcap-render shadow map"),
                size: wgpu::Extent3d {
                    width: SHADOW_MAP_SIZE,
                    height: SHADOW_MAP_SIZE,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: DEPTH_FORMAT,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                    | wgpu::TextureUsages::TEXTURE_BINDING,
                view_formats: &[],
            })
            .create_view(&wgpu::TextureViewDescriptor::default());
        let shadow_sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("kdcap-render shadow sampler"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            compare: Some(wgpu::CompareFunction::LessEqual),
            ..wgpu::SamplerDescriptor::default()
        });
        let part_sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("kdcap-render base colour sampler"),
            address_mode_u: wgpu::AddressMode::Repeat,
            address_mode_v: wgpu::AddressMode::Repeat,
            mag_filter: wgpu::FilterMode::Nearest,
            min_filter: wgpu::FilterMode::Linear,
            ..wgpu::SamplerDescriptor::default()
        });
        let frame_lit = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("kdcap-render frame (lit)"),
            layout: &layouts.frame_lit,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: frame_uniforms.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&shadow_map),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::Sampler(&shadow_sampler),
                },
            ],
        });
        let frame_plain = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("kdcap-render frame (plain)"),
            layout: &layouts.frame_plain,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: frame_uniforms.as_entire_binding(),
            }],
        });
        let white = upload_srgb_texture(
            device,
            queue,
            "kdcap-render white",
            &image::RgbaImage::from_pixel(1, 1, image::Rgba([255; 4])),
        );
        let vertex = wgpu::BufferUsages::VERTEX;
        let joints = GrowableBuffer::new(
            device,
            "kdcap-render joint matrices",
            wgpu::BufferUsages::STORAGE,
        );
        let (frame_skinned_lit, frame_skinned_plain) = skinned_frame_groups(
            device,
            &layouts,
            &frame_uniforms,
            &shadow_map,
            &shadow_sampler,
            joints.buffer(),
        );
        let mut renderer = Self {
            device: device.clone(),
            queue: queue.clone(),
            target_format,
            sample_count,
            pipelines,
            frame_uniforms,
            frame_lit,
            frame_plain,
            shadow_map,
            shadow_sampler,
            frame_skinned_lit,
            frame_skinned_plain,
            part_sampler,
            white,
            meshes: Vec::new(),
            skinned_meshes: Vec::new(),
            skinned: SkinnedFrame::default(),
            skinned_instances: GrowableBuffer::new(
                device,
                "kdcap-render skinned instances",
                vertex,
            ),
            joints,
            batches: MeshBatches::default(),
            overlays: Overlays::default(),
            instances: GrowableBuffer::new(device, "kdcap-render mesh instances", vertex),
            lines: GrowableBuffer::new(device, "kdcap-render lines", vertex),
            points: GrowableBuffer::new(device, "kdcap-render points", vertex),
            triangles: GrowableBuffer::new(device, "kdcap-render overlay triangles", vertex),
            targets: None,
            stats: FrameStats::default(),
            layouts,
        };
        // Order matches `batch::builtin`.
        let built_ins = [
            ("capsule", mesh::capsule(24, 8)),
            ("box", mesh::cube()),
            ("sphere", mesh::sphere(24, 8)),
            ("plane", mesh::plane()),
        ];
        for (name, data) in built_ins {
            let part = renderer.part_factory().part(name, &data, [1.0; 4], None);
            renderer.meshes.push(GpuMesh { parts: vec![part] });
        }
        debug_assert_eq!(renderer.meshes.len(), builtin::COUNT);
        tracing::debug!(?target_format, sample_count, "renderer created");
        renderer
    }

    fn part_factory(&self) -> PartFactory<'_> {
        PartFactory {
            device: &self.device,
            queue: &self.queue,
            layout: &self.layouts.part,
            sampler: &self.part_sampler,
            white: &self.white,
        }
    }

    /// The colour format this renderer's pipelines write.
    pub fn target_format(&self) -> wgpu::TextureFormat {
        self.target_format
    }

    /// MSAA sample count of the pipelines.
    pub fn sample_count(&self) -> u32 {
        self.sample_count
    }

    /// Counts from the last frame.
    pub fn last_frame_stats(&self) -> FrameStats {
        self.stats
    }

    /// Uploads `model`'s parts and returns the id to draw it with [`crate::Shape::Model`].
    pub fn upload_model(&mut self, model: &Model) -> ModelId {
        let label = model.path.display().to_string();
        let factory = self.part_factory();
        let parts = model
            .parts
            .iter()
            .map(|part| {
                factory.part(
                    &label,
                    &part.mesh,
                    part.base_color,
                    part.base_color_texture.as_ref(),
                )
            })
            .collect();
        self.meshes.push(GpuMesh { parts });
        ModelId((self.meshes.len() - 1 - builtin::COUNT) as u32)
    }

    /// Uploads a skinned mesh; draw it with [`DrawList::push_skinned`].
    pub fn upload_skinned_mesh(&mut self, mesh: &SkinnedMesh) -> SkinnedMeshId {
        let gpu = self
            .part_factory()
            .skinned("kdcap-render skinned mesh", mesh);
        let free = self.skinned_meshes.iter().position(Option::is_none);
        let index = if let Some(index) = free {
            self.skinned_meshes[index] = Some(gpu);
            index
        } else {
            self.skinned_meshes.push(Some(gpu));
            self.skinned_meshes.len() - 1
        };
        SkinnedMeshId(index as u32)
    }

    /// Frees a skinned mesh's GPU buffers; its id may be given to a later upload.
    pub fn remove_skinned_mesh(&mut self, id: SkinnedMeshId) {
        if let Some(slot) = self.skinned_meshes.get_mut(id.0 as usize) {
            *slot = None;
        }
    }

    /// Loads a glTF file ([`Model::load_gltf`]) and uploads it.
    pub fn load_gltf(&mut self, path: impl AsRef<std::path::Path>) -> Result<ModelId, RenderError> {
        let model = Model::load_gltf(path)?;
        Ok(self.upload_model(&model))
    }

    /// Records the frame for `draw_list` seen by `camera` into `encoder`, drawing into `target`
    /// (a view of a `target_size` texture of [`Self::target_format`], single-sampled: with
    /// MSAA the renderer resolves into it). Buffer uploads go through the queue, so submit
    /// `encoder` on the same queue afterwards.
    #[tracing::instrument(skip_all)]
    pub fn render(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        target_size: [u32; 2],
        draw_list: &DrawList,
        camera: &Camera,
    ) -> Result<(), RenderError> {
        let [width, height] = target_size;
        let max = self.device.limits().max_texture_dimension_2d;
        if width == 0 || height == 0 || width > max || height > max {
            return Err(RenderError::InvalidSize { width, height, max });
        }
        self.batches
            .build(draw_list, camera.eye, self.meshes.len() - builtin::COUNT)?;
        self.overlays.build(draw_list);
        self.build_skinned(draw_list)?;
        self.upload(draw_list, camera, target_size);
        self.ensure_targets(target_size);
        let shadows = draw_list.lighting.shadows;
        self.stats = FrameStats::default();
        self.shadow_pass(encoder, shadows);
        self.main_pass(encoder, target, draw_list.background);
        Ok(())
    }

    /// Checks the draw list's skinned primitives and lays out their instances and joints.
    fn build_skinned(&mut self, draw_list: &DrawList) -> Result<(), RenderError> {
        let frame = &mut self.skinned;
        frame.draws.clear();
        frame.instances.clear();
        frame.joints.clear();
        for primitive in &draw_list.skinned {
            let id = primitive.mesh.0;
            let mesh = self
                .skinned_meshes
                .get(id as usize)
                .and_then(Option::as_ref)
                .ok_or(RenderError::UnknownSkinnedMesh { id })?;
            let matrices = draw_list
                .joint_matrices
                .get(primitive.joints.clone())
                .unwrap_or_default();
            if matrices.len() != mesh.joint_count || primitive.joints.len() != mesh.joint_count {
                return Err(RenderError::JointCount {
                    id,
                    expected: mesh.joint_count,
                    given: matrices.len(),
                });
            }
            let material = &primitive.material;
            let c = material.color;
            let finite = matrices.iter().all(glam::Mat4::is_finite)
                && [c.r, c.g, c.b, material.roughness]
                    .iter()
                    .all(|v| v.is_finite());
            if !finite {
                tracing::trace!("skipping a skinned primitive with non-finite joints or material");
                continue;
            }
            if material.opacity <= 0.0 {
                continue;
            }
            let joint_base = frame.joints.len() as u32;
            frame
                .joints
                .extend(matrices.iter().map(glam::Mat4::to_cols_array));
            frame.draws.push(SkinnedDraw {
                mesh: id as usize,
                instance: frame.instances.len() as u32,
            });
            frame.instances.push(SkinnedInstance {
                color: [c.r, c.g, c.b, 1.0],
                params: [material.roughness.clamp(0.0, 1.0), 0.0, 0.0, 0.0],
                joint_base,
                _padding: [0; 3],
            });
        }
        Ok(())
    }

    fn upload(&mut self, draw_list: &DrawList, camera: &Camera, [width, height]: [u32; 2]) {
        let uniforms = frame_uniforms(
            &draw_list.lighting,
            camera,
            [width, height],
            !self.target_format.is_srgb(),
        );
        self.queue
            .write_buffer(&self.frame_uniforms, 0, bytemuck::bytes_of(&uniforms));
        let (device, queue) = (&self.device, &self.queue);
        self.instances.write(
            device,
            queue,
            &[bytemuck::cast_slice(&self.batches.instances)],
        );
        self.skinned_instances.write(
            device,
            queue,
            &[bytemuck::cast_slice(&self.skinned.instances)],
        );
        if self
            .joints
            .write(device, queue, &[bytemuck::cast_slice(&self.skinned.joints)])
        {
            (self.frame_skinned_lit, self.frame_skinned_plain) = skinned_frame_groups(
                device,
                &self.layouts,
                &self.frame_uniforms,
                &self.shadow_map,
                &self.shadow_sampler,
                self.joints.buffer(),
            );
        }
        let [tested, on_top] = &self.overlays.by_depth;
        self.lines.write(
            device,
            queue,
            &[
                bytemuck::cast_slice(&tested.lines),
                bytemuck::cast_slice(&on_top.lines),
            ],
        );
        self.points.write(
            device,
            queue,
            &[
                bytemuck::cast_slice(&tested.points),
                bytemuck::cast_slice(&on_top.points),
            ],
        );
        self.triangles.write(
            device,
            queue,
            &[
                bytemuck::cast_slice(&tested.triangles),
                bytemuck::cast_slice(&on_top.triangles),
            ],
        );
    }

    fn ensure_targets(&mut self, size: [u32; 2]) {
        if self.targets.as_ref().is_some_and(|t| t.size == size) {
            return;
        }
        let texture = |label, format| {
            self.device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size: wgpu::Extent3d {
                        width: size[0],
                        height: size[1],
                        depth_or_array_layers: 1,
                    },
                    mip_level_count: 1,
                    sample_count: self.sample_count,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                    view_formats: &[],
                })
                .create_view(&wgpu::TextureViewDescriptor::default())
        };
        self.targets = Some(FrameTargets {
            size,
            depth: texture("kdcap-render depth", DEPTH_FORMAT),
            msaa_color: (self.sample_count > 1)
                .then(|| texture("kdcap-render msaa colour", self.target_format)),
        });
    }

    fn shadow_pass(&mut self, encoder: &mut wgpu::CommandEncoder, shadows: bool) {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("kdcap-render shadow pass"),
            color_attachments: &[],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &self.shadow_map,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Store,
                }),
                stencil_ops: None,
            }),
            ..wgpu::RenderPassDescriptor::default()
        });
        if !shadows {
            return;
        }
        pass.set_pipeline(&self.pipelines.shadow);
        pass.set_bind_group(0, &self.frame_plain, &[]);
        pass.set_vertex_buffer(1, self.instances.buffer().slice(..));
        for draw in &self.batches.opaque {
            for part in &self.meshes[draw.mesh].parts {
                pass.set_vertex_buffer(0, part.vertices.slice(..));
                pass.set_index_buffer(part.indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..part.index_count, 0, draw.instances.clone());
                self.stats.shadow_draws += 1;
            }
        }
        if !self.skinned.draws.is_empty() {
            pass.set_pipeline(&self.pipelines.skinned_shadow);
            pass.set_bind_group(0, &self.frame_skinned_plain, &[]);
            pass.set_vertex_buffer(1, self.skinned_instances.buffer().slice(..));
            for draw in &self.skinned.draws {
                let Some(mesh) = &self.skinned_meshes[draw.mesh] else {
                    continue;
                };
                pass.set_vertex_buffer(0, mesh.vertices.slice(..));
                pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..mesh.index_count, 0, draw.instance..draw.instance + 1);
                self.stats.shadow_draws += 1;
            }
        }
    }

    fn main_pass(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        background: Color,
    ) {
        let Some(targets) = &self.targets else {
            return;
        };
        let clear = if self.target_format.is_srgb() {
            background
        } else {
            Color::linear(
                linear_to_srgb(background.r),
                linear_to_srgb(background.g),
                linear_to_srgb(background.b),
            )
        };
        let (view, resolve_target) = match &targets.msaa_color {
            Some(msaa) => (msaa, Some(target)),
            None => (target, None),
        };
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("kdcap-render main pass"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color {
                        r: f64::from(clear.r),
                        g: f64::from(clear.g),
                        b: f64::from(clear.b),
                        a: f64::from(background.a),
                    }),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &targets.depth,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            ..wgpu::RenderPassDescriptor::default()
        });
        let mut stats = FrameStats::default();
        pass.set_bind_group(0, &self.frame_lit, &[]);
        pass.set_pipeline(&self.pipelines.mesh_opaque);
        self.draw_meshes(&mut pass, &self.batches.opaque, &mut stats);
        self.draw_skinned(&mut pass, &mut stats);
        // Depth-tested overlays come before the ghosts, so a ghost tints them but never hides
        // them.
        stats.overlay_draws += self.draw_overlays(&mut pass, 0);
        // Ghosts: depth first, then colour where equal, so the overlapping limbs of one ghost
        // blend once instead of showing their insides.
        pass.set_bind_group(0, &self.frame_lit, &[]);
        pass.set_pipeline(&self.pipelines.mesh_translucent_depth);
        self.draw_meshes(
            &mut pass,
            &self.batches.translucent,
            &mut FrameStats::default(),
        );
        pass.set_pipeline(&self.pipelines.mesh_translucent);
        self.draw_meshes(&mut pass, &self.batches.translucent, &mut stats);
        stats.overlay_draws += self.draw_overlays(&mut pass, 1);
        self.stats = FrameStats {
            shadow_draws: self.stats.shadow_draws,
            ..stats
        };
    }

    /// Draws `draws` with the bound pipeline and frame bind group, counting into `stats`.
    fn draw_meshes(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        draws: &[MeshDraw],
        stats: &mut FrameStats,
    ) {
        pass.set_vertex_buffer(1, self.instances.buffer().slice(..));
        for draw in draws {
            for part in &self.meshes[draw.mesh].parts {
                pass.set_bind_group(1, &part.material, &[]);
                pass.set_vertex_buffer(0, part.vertices.slice(..));
                pass.set_index_buffer(part.indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..part.index_count, 0, draw.instances.clone());
                stats.mesh_draws += 1;
                stats.mesh_instances += draw.instances.len() as u32;
            }
        }
    }

    /// Draws the frame's skinned meshes (opaque), counting into `stats`.
    fn draw_skinned(&self, pass: &mut wgpu::RenderPass<'_>, stats: &mut FrameStats) {
        if self.skinned.draws.is_empty() {
            return;
        }
        pass.set_pipeline(&self.pipelines.skinned);
        pass.set_bind_group(0, &self.frame_skinned_lit, &[]);
        pass.set_vertex_buffer(1, self.skinned_instances.buffer().slice(..));
        for draw in &self.skinned.draws {
            let Some(mesh) = &self.skinned_meshes[draw.mesh] else {
                continue;
            };
            pass.set_bind_group(1, &mesh.material, &[]);
            pass.set_vertex_buffer(0, mesh.vertices.slice(..));
            pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..mesh.index_count, 0, draw.instance..draw.instance + 1);
            stats.skinned_draws += 1;
        }
    }

    /// Draws the overlays of depth mode `depth` (0 tested, 1 on top); returns the draw count.
    /// Each kind's buffer holds the tested run followed by the on-top run.
    fn draw_overlays(&self, pass: &mut wgpu::RenderPass<'_>, depth: usize) -> u32 {
        let [tested, on_top] = &self.overlays.by_depth;
        let run = |n_tested: usize, n_on_top: usize| {
            let (start, len) = if depth == 0 {
                (0, n_tested)
            } else {
                (n_tested, n_on_top)
            };
            start as u32..(start + len) as u32
        };
        pass.set_bind_group(0, &self.frame_plain, &[]);
        let mut draws = 0;
        let triangles = run(tested.triangles.len(), on_top.triangles.len());
        if !triangles.is_empty() {
            pass.set_pipeline(&self.pipelines.triangles[depth]);
            pass.set_vertex_buffer(0, self.triangles.buffer().slice(..));
            pass.draw(triangles, 0..1);
            draws += 1;
        }
        let lines = run(tested.lines.len(), on_top.lines.len());
        if !lines.is_empty() {
            pass.set_pipeline(&self.pipelines.lines[depth]);
            pass.set_vertex_buffer(0, self.lines.buffer().slice(..));
            pass.draw(0..6, lines);
            draws += 1;
        }
        let points = run(tested.points.len(), on_top.points.len());
        if !points.is_empty() {
            pass.set_pipeline(&self.pipelines.points[depth]);
            pass.set_vertex_buffer(0, self.points.buffer().slice(..));
            pass.draw(0..6, points);
            draws += 1;
        }
        draws
    }
}

/// The skinned pipelines' group 0 (lit and shadow), on the current joint buffer.
fn skinned_frame_groups(
    device: &wgpu::Device,
    layouts: &Layouts,
    frame_uniforms: &wgpu::Buffer,
    shadow_map: &wgpu::TextureView,
    shadow_sampler: &wgpu::Sampler,
    joints: &wgpu::Buffer,
) -> (wgpu::BindGroup, wgpu::BindGroup) {
    let lit = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("kdcap-render frame (skinned, lit)"),
        layout: &layouts.frame_skinned_lit,
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: frame_uniforms.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: wgpu::BindingResource::TextureView(shadow_map),
            },
            wgpu::BindGroupEntry {
                binding: 2,
                resource: wgpu::BindingResource::Sampler(shadow_sampler),
            },
            wgpu::BindGroupEntry {
                binding: 3,
                resource: joints.as_entire_binding(),
            },
        ],
    });
    let plain = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("kdcap-render frame (skinned, plain)"),
        layout: &layouts.frame_skinned_plain,
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: frame_uniforms.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 3,
                resource: joints.as_entire_binding(),
            },
        ],
    });
    (lit, plain)
}
