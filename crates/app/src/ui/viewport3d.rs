//! A 3D view inside an egui window: the scene drawn by kdcap-render into a texture on eframe's
//! own wgpu device (the same `Renderer::render` path the offscreen goldens use), shown as an
//! image; the operator's view orbits with the mouse.

use egui::{Sense, Ui};
use kdcap_render::{Camera, DrawList, OrbitCamera, Renderer, supported_sample_count};

use super::scene_view::{self, SkinUploads, ViewOptions};
use crate::sim::Snapshot;

/// The colour format of the view's texture (sRGB like the offscreen images).
const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

/// The GPU side, created on first use.
struct Gpu {
    renderer: Renderer,
    skins: SkinUploads,
    target: Option<Target>,
}

struct Target {
    size: [u32; 2],
    view: wgpu::TextureView,
    texture_id: egui::TextureId,
}

/// One 3D view: draw list, camera and render target.
pub struct SceneViewport {
    label: &'static str,
    /// The orbit camera of [`Self::show_orbit`].
    pub orbit: OrbitCamera,
    draw_list: DrawList,
    gpu: Option<Gpu>,
    error: Option<String>,
}

impl SceneViewport {
    /// An empty view; `label` names its GPU resources.
    pub fn new(label: &'static str) -> Self {
        Self {
            label,
            orbit: OrbitCamera::default(),
            draw_list: DrawList::default(),
            gpu: None,
            error: None,
        }
    }

    /// Shows the view filling the space left, orbiting on drag (left: rotate, right/middle:
    /// pan, wheel: zoom).
    pub fn show_orbit(
        &mut self,
        ui: &mut Ui,
        render: Option<&egui_wgpu::RenderState>,
        snap: &Snapshot,
        options: ViewOptions,
    ) {
        let size = ui.available_size();
        let (rect, response) = ui.allocate_exact_size(size, Sense::click_and_drag());
        let delta = response.drag_delta();
        if response.dragged_by(egui::PointerButton::Primary) {
            self.orbit.drag(delta.x, delta.y);
        } else if response.dragged() {
            self.orbit.pan(delta.x, delta.y, rect.height());
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                self.orbit.zoom(scroll / 50.0);
            }
        }
        let camera = self.orbit.camera();
        self.paint(ui, rect, render, snap, options, &camera);
    }

    /// Shows the view filling the space left, seen from `camera`.
    pub fn show_camera(
        &mut self,
        ui: &mut Ui,
        render: Option<&egui_wgpu::RenderState>,
        snap: &Snapshot,
        options: ViewOptions,
        camera: &Camera,
    ) {
        let size = ui.available_size();
        let (rect, _) = ui.allocate_exact_size(size, Sense::hover());
        self.paint(ui, rect, render, snap, options, camera);
    }

    fn paint(
        &mut self,
        ui: &Ui,
        rect: egui::Rect,
        render: Option<&egui_wgpu::RenderState>,
        snap: &Snapshot,
        options: ViewOptions,
        camera: &Camera,
    ) {
        let Some(render) = render else {
            ui.painter().text(
                rect.center(),
                egui::Align2::CENTER_CENTER,
                "3D view needs the wgpu renderer",
                egui::FontId::proportional(16.0),
                ui.visuals().text_color(),
            );
            return;
        };
        let ppp = ui.pixels_per_point();
        let size = [
            ((rect.width() * ppp).round() as u32).max(1),
            ((rect.height() * ppp).round() as u32).max(1),
        ];
        match self.render(render, size, snap, options, camera) {
            Ok(id) => {
                let uv = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
                ui.painter().image(id, rect, uv, egui::Color32::WHITE);
                self.error = None;
            }
            Err(e) => {
                if self.error.as_deref() != Some(e.as_str()) {
                    tracing::error!("{}: {e}", self.label);
                }
                ui.painter().text(
                    rect.center(),
                    egui::Align2::CENTER_CENTER,
                    &e,
                    egui::FontId::proportional(14.0),
                    ui.visuals().error_fg_color,
                );
                self.error = Some(e);
            }
        }
    }

    fn render(
        &mut self,
        render: &egui_wgpu::RenderState,
        size: [u32; 2],
        snap: &Snapshot,
        options: ViewOptions,
        camera: &Camera,
    ) -> Result<egui::TextureId, String> {
        let gpu = self.gpu.get_or_insert_with(|| {
            // A CPU rasterizer (lavapipe) pays for every sample: no MSAA there.
            let wanted = if render.adapter.get_info().device_type == wgpu::DeviceType::Cpu {
                1
            } else {
                4
            };
            Gpu {
                renderer: Renderer::new(
                    &render.device,
                    &render.queue,
                    FORMAT,
                    supported_sample_count(&render.adapter, FORMAT, wanted),
                ),
                skins: SkinUploads::default(),
                target: None,
            }
        });
        let meshes = gpu.skins.sync(&mut gpu.renderer, snap);
        scene_view::build(snap, options, &meshes, &mut self.draw_list);
        if gpu.target.as_ref().is_none_or(|t| t.size != size) {
            let texture = render.device.create_texture(&wgpu::TextureDescriptor {
                label: Some(self.label),
                size: wgpu::Extent3d {
                    width: size[0],
                    height: size[1],
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: FORMAT,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                    | wgpu::TextureUsages::TEXTURE_BINDING,
                view_formats: &[],
            });
            let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
            let mut egui_renderer = render.renderer.write();
            let texture_id = match gpu.target.take() {
                Some(old) => {
                    egui_renderer.update_egui_texture_from_wgpu_texture(
                        &render.device,
                        &view,
                        wgpu::FilterMode::Linear,
                        old.texture_id,
                    );
                    old.texture_id
                }
                None => egui_renderer.register_native_texture(
                    &render.device,
                    &view,
                    wgpu::FilterMode::Linear,
                ),
            };
            gpu.target = Some(Target {
                size,
                view,
                texture_id,
            });
        }
        let Some(target) = &gpu.target else {
            return Err("no render target".to_owned());
        };
        let mut encoder = render
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some(self.label),
            });
        gpu.renderer
            .render(&mut encoder, &target.view, size, &self.draw_list, camera)
            .map_err(|e| e.to_string())?;
        render.queue.submit([encoder.finish()]);
        Ok(target.texture_id)
    }
}
