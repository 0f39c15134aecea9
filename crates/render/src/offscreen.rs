//! Rendering without a window: adapter and device set-up, render to an [`RgbaImage`].

use std::sync::mpsc;

use image::RgbaImage;

use crate::camera::Camera;
use crate::draw_list::DrawList;
use crate::error::RenderError;
use crate::renderer::Renderer;

/// Colour format of offscreen renders: 8-bit sRGB, so the read-back bytes are PNG-ready.
pub const OFFSCREEN_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

/// Which adapter an [`OffscreenRenderer`] prefers when several are present.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum AdapterPreference {
    /// A CPU rasteriser (Mesa lavapipe) if present: identical pixels on every machine, which is
    /// what golden-image tests need.
    Software,
    /// A discrete, then integrated GPU, then anything.
    #[default]
    HighPerformance,
}

/// Settings of an [`OffscreenRenderer`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct OffscreenOptions {
    /// Wanted MSAA sample count (1 = none); lowered to what the adapter supports.
    pub sample_count: u32,
    /// Which adapter to use.
    pub adapter: AdapterPreference,
    /// Graphics APIs to look for adapters on. The default honours env `WGPU_BACKEND`, else
    /// Vulkan, Metal and DX12.
    pub backends: wgpu::Backends,
}

impl Default for OffscreenOptions {
    fn default() -> Self {
        Self {
            sample_count: 4,
            adapter: AdapterPreference::HighPerformance,
            backends: wgpu::Backends::from_env().unwrap_or(wgpu::Backends::PRIMARY),
        }
    }
}

/// The largest sample count ≤ `wanted` that `adapter` supports for render targets of `format`
/// (1 always works).
pub fn supported_sample_count(
    adapter: &wgpu::Adapter,
    format: wgpu::TextureFormat,
    wanted: u32,
) -> u32 {
    let flags = adapter.get_texture_format_features(format).flags;
    let depth_flags = adapter
        .get_texture_format_features(crate::pipelines::DEPTH_FORMAT)
        .flags;
    [16, 8, 4, 2]
        .into_iter()
        .find(|&n| {
            n <= wanted && flags.sample_count_supported(n) && depth_flags.sample_count_supported(n)
        })
        .unwrap_or(1)
}

/// The colour texture and read-back buffer for one image size.
struct Readback {
    size: [u32; 2],
    texture: wgpu::Texture,
    view: wgpu::TextureView,
    buffer: wgpu::Buffer,
    padded_bytes_per_row: u32,
}

/// A [`Renderer`] on a device of its own that renders to images (screenshots, golden tests).
pub struct OffscreenRenderer {
    adapter: wgpu::Adapter,
    device: wgpu::Device,
    queue: wgpu::Queue,
    renderer: Renderer,
    readback: Option<Readback>,
}

impl OffscreenRenderer {
    /// Finds an adapter on `options.backends`, creates a device and the renderer.
    pub fn new(options: OffscreenOptions) -> Result<Self, RenderError> {
        let backends = options.backends;
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
            backends,
            ..wgpu::InstanceDescriptor::new_without_display_handle()
        });
        let adapters = pollster::block_on(instance.enumerate_adapters(backends));
        let rank = |adapter: &wgpu::Adapter| {
            use wgpu::DeviceType::{Cpu, DiscreteGpu, IntegratedGpu, VirtualGpu};
            match (options.adapter, adapter.get_info().device_type) {
                (AdapterPreference::Software, Cpu)
                | (AdapterPreference::HighPerformance, DiscreteGpu) => 0,
                (_, IntegratedGpu) => 1,
                (_, VirtualGpu) => 2,
                _ => 3,
            }
        };
        let adapter =
            adapters
                .into_iter()
                .min_by_key(rank)
                .ok_or_else(|| RenderError::NoAdapter {
                    reason: format!("wgpu found no adapter for backends {backends:?}"),
                })?;
        let info = adapter.get_info();
        tracing::info!(adapter = %info.name, backend = ?info.backend, "offscreen renderer");
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("kdcap-render offscreen"),
            required_limits: wgpu::Limits::default().using_resolution(adapter.limits()),
            ..wgpu::DeviceDescriptor::default()
        }))
        .map_err(|source| RenderError::RequestDevice {
            adapter: info.name.clone(),
            source,
        })?;
        let sample_count = supported_sample_count(&adapter, OFFSCREEN_FORMAT, options.sample_count);
        if sample_count != options.sample_count {
            tracing::warn!(
                wanted = options.sample_count,
                sample_count,
                "MSAA sample count lowered"
            );
        }
        let renderer = Renderer::new(&device, &queue, OFFSCREEN_FORMAT, sample_count);
        Ok(Self {
            adapter,
            device,
            queue,
            renderer,
            readback: None,
        })
    }

    /// The adapter in use (name, backend, device type).
    pub fn adapter_info(&self) -> wgpu::AdapterInfo {
        self.adapter.get_info()
    }

    /// The renderer, e.g. to upload models.
    pub fn renderer_mut(&mut self) -> &mut Renderer {
        &mut self.renderer
    }

    /// The renderer.
    pub fn renderer(&self) -> &Renderer {
        &self.renderer
    }

    /// The device, e.g. for benchmarks that record and submit frames themselves.
    pub fn device(&self) -> &wgpu::Device {
        &self.device
    }

    /// The queue belonging to [`Self::device`].
    pub fn queue(&self) -> &wgpu::Queue {
        &self.queue
    }

    /// Renders `draw_list` from `camera` into a `width` × `height` image (sRGB RGBA).
    #[tracing::instrument(skip_all, fields(width, height))]
    pub fn render_to_image(
        &mut self,
        draw_list: &DrawList,
        camera: &Camera,
        width: u32,
        height: u32,
    ) -> Result<RgbaImage, RenderError> {
        let scope = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let result = self.render_and_copy(draw_list, camera, width, height);
        if let Some(error) = pollster::block_on(scope.pop()) {
            return Err(RenderError::Gpu {
                reason: error.to_string(),
            });
        }
        result?;
        self.read_image()
    }

    fn render_and_copy(
        &mut self,
        draw_list: &DrawList,
        camera: &Camera,
        width: u32,
        height: u32,
    ) -> Result<(), RenderError> {
        let max = self.device.limits().max_texture_dimension_2d;
        if width == 0 || height == 0 || width > max || height > max {
            return Err(RenderError::InvalidSize { width, height, max });
        }
        if self
            .readback
            .as_ref()
            .is_none_or(|r| r.size != [width, height])
        {
            self.readback = Some(self.create_readback(width, height));
        }
        let Some(readback) = &self.readback else {
            return Ok(());
        };
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("kdcap-render offscreen frame"),
            });
        self.renderer.render(
            &mut encoder,
            &readback.view,
            [width, height],
            draw_list,
            camera,
        )?;
        encoder.copy_texture_to_buffer(
            readback.texture.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &readback.buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(readback.padded_bytes_per_row),
                    rows_per_image: Some(height),
                },
            },
            wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
        );
        self.queue.submit([encoder.finish()]);
        Ok(())
    }

    fn create_readback(&self, width: u32, height: u32) -> Readback {
        let texture = self.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("kdcap-render offscreen colour"),
            size: wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: OFFSCREEN_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        // Buffer copies need rows padded to a multiple of 256 bytes.
        let padded_bytes_per_row = (width * 4).next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
        let buffer = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("kdcap-render readback"),
            size: u64::from(padded_bytes_per_row) * u64::from(height),
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        Readback {
            size: [width, height],
            texture,
            view,
            buffer,
            padded_bytes_per_row,
        }
    }

    fn read_image(&self) -> Result<RgbaImage, RenderError> {
        let Some(readback) = &self.readback else {
            return Err(RenderError::Readback {
                reason: "nothing was rendered".to_owned(),
            });
        };
        let readback_error = |reason: String| RenderError::Readback { reason };
        let slice = readback.buffer.slice(..);
        let (sender, receiver) = mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |result| {
            // The receiver outlives the poll below; a failed send only means it gave up.
            let _ = sender.send(result);
        });
        self.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| readback_error(e.to_string()))?;
        receiver
            .recv()
            .map_err(|e| readback_error(e.to_string()))?
            .map_err(|e| readback_error(e.to_string()))?;
        let [width, height] = readback.size;
        let row_bytes = (width * 4) as usize;
        let mut pixels = Vec::with_capacity(row_bytes * height as usize);
        {
            let mapped = slice
                .get_mapped_range()
                .map_err(|e| readback_error(e.to_string()))?;
            for row in mapped.chunks_exact(readback.padded_bytes_per_row as usize) {
                pixels.extend_from_slice(&row[..row_bytes]);
            }
        }
        readback.buffer.unmap();
        RgbaImage::from_raw(width, height, pixels)
            .ok_or_else(|| readback_error("read-back size does not match the image".to_owned()))
    }
}
