//! `kdcap-render`: the kdcap renderer, a forward renderer on wgpu 30.
//!
//! **Layer.** Rendering stands on its own: it depends on wgpu, glam, gltf and image only, and
//! must never depend on the physics, mocap or other domain crates. The app turns a simulation
//! snapshot into a [`DrawList`] every frame; the renderer knows nothing of bodies or poses.
//!
//! **Main types.**
//! - [`DrawList`]: lit [`Primitive`]s ([`Shape::Capsule`], box, sphere, ground plane, glTF
//!   [`Shape::Model`]) with a [`Material`] (colour, roughness, opacity — translucent ones are
//!   ghosts), and unlit overlays: [`Line`]s, [`Arrow`]s, [`Polygon`]s, [`Marker`]s and a
//!   [`Grid`], each depth-tested or always on top ([`DepthMode`]).
//! - [`Camera`] and its controllers [`OrbitCamera`], [`FollowCamera`], [`FirstPersonCamera`].
//! - [`Renderer`]: pipelines and GPU resources for one target format; records a frame into a
//!   caller's command encoder, so it draws into an eframe/egui-wgpu texture as well as offscreen.
//! - [`OffscreenRenderer`]: its own adapter and device, [`OffscreenRenderer::render_to_image`].
//! - [`Model`]: a static glTF model ([`Model::load_gltf`]).
//! - [`SkinnedMesh`]: a mesh bound to joints, uploaded with [`Renderer::upload_skinned_mesh`]
//!   and drawn with [`DrawList::push_skinned`] and one world-from-bind matrix per joint: the
//!   vertex shader blends up to four joint matrices per vertex (read from a storage buffer
//!   holding the frame's joints). [`SkinnedModel::load_gltf`] reads one from a glTF skin.
//!
//! **Frame.** A shadow pass renders opaque instances from the key light into a 2048² depth map;
//! the main pass draws opaque instances (one instanced draw per mesh kind and part), then
//! translucent ones far to near without depth writes, then depth-tested overlays, then
//! always-on-top overlays. Shading is Lambert + normalised Blinn-Phong from a directional key
//! light with 3×3 PCF shadows, plus hemisphere ambient; output is sRGB (hardware-encoded for
//! `*Srgb` targets, in the shader otherwise).
//!
//! **Using it in the app (eframe).** eframe's `wgpu` render state gives a device, queue and
//! target format. Create `Renderer::new(&device, &queue, format, 1)` once, keep your own
//! texture of that format (usage `RENDER_ATTACHMENT | TEXTURE_BINDING`) sized to the viewport,
//! and each frame record [`Renderer::render`] into an encoder and submit it (for example in
//! an egui-wgpu `CallbackTrait::prepare`, which hands out an encoder), then show the texture with
//! `egui_wgpu::Renderer::register_native_texture` + `egui::Image`. The renderer needs its own
//! depth buffer, so it cannot draw inside egui's render pass directly. For MSAA pass a count from
//! [`supported_sample_count`].
//!
//! ```
//! use glam::{Mat4, Vec3};
//! use kdcap_render::{Camera, Color, DepthMode, DrawList, Grid, Material, OffscreenOptions,
//!     OffscreenRenderer, Shape};
//!
//! let mut list = DrawList { grid: Some(Grid::default()), ..DrawList::default() };
//! list.push_capsule_between(Vec3::new(0.0, 0.3, 0.0), Vec3::new(0.0, 1.5, 0.0), 0.15,
//!     Material::from_color(Color::from_srgb8(200, 120, 80)));
//! list.push_marker(Vec3::new(0.0, 0.9, 0.0), Color::linear(1.0, 0.9, 0.0), 12.0, DepthMode::OnTop);
//! let camera = Camera::look_at(Vec3::new(2.0, 1.5, 3.0), Vec3::new(0.0, 0.9, 0.0));
//!
//! // Without a GPU or lavapipe the error says how to get one.
//! match OffscreenRenderer::new(OffscreenOptions { sample_count: 1, ..Default::default() }) {
//!     Ok(mut offscreen) => {
//!         let image = offscreen.render_to_image(&list, &camera, 64, 48)?;
//!         assert_eq!(image.dimensions(), (64, 48));
//!     }
//!     Err(err) => eprintln!("{err}"),
//! }
//! # Ok::<(), kdcap_render::RenderError>(())
//! ```

#![warn(missing_docs)]

mod batch;
mod camera;
mod draw_list;
mod error;
mod frame;
mod gpu_data;
mod mesh;
mod model;
mod offscreen;
mod overlay;
mod pipelines;
mod renderer;
mod resources;
mod shaders;
mod skin;
mod skinned_model;

pub use camera::{Camera, FirstPersonCamera, FollowCamera, OrbitCamera};
pub use draw_list::{
    Arrow, Color, DepthMode, DrawList, Grid, Lighting, Line, Marker, Material, Polygon, Primitive,
    Shape, SkinnedPrimitive,
};
pub use error::RenderError;
pub use model::{Model, ModelId, ModelPart};
pub use offscreen::{
    AdapterPreference, OFFSCREEN_FORMAT, OffscreenOptions, OffscreenRenderer,
    supported_sample_count,
};
pub use renderer::{FrameStats, Renderer};
pub use skin::{SkinnedMesh, SkinnedMeshId, SkinnedVertex};
pub use skinned_model::{SkinJoint, SkinnedModel};
