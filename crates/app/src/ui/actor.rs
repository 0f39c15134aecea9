//! The actor projection: a second OS window with its own camera (third-person follow or
//! first person from the character's head), full screen on F11.

use egui::{ViewportBuilder, ViewportCommand, ViewportId};
use glam::Mat4;
use kdcap_render::{Camera, FirstPersonCamera, FollowCamera};

use super::body_map::BodyRegion;
use super::scene_view::ViewOptions;
use super::viewport3d::SceneViewport;
use crate::sim::Snapshot;

/// Which camera the actor sees through.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ActorCameraMode {
    /// Behind and beside the character, smoothed.
    #[default]
    Follow,
    /// From the character's head (the HMD alternative).
    FirstPerson,
}

/// The actor window's state.
pub struct ActorWindow {
    /// The camera in use.
    pub camera_mode: ActorCameraMode,
    follow: FollowCamera,
    first_person: FirstPersonCamera,
    fullscreen: bool,
    view: SceneViewport,
    last_time_s: Option<f64>,
}

impl Default for ActorWindow {
    fn default() -> Self {
        Self {
            camera_mode: ActorCameraMode::Follow,
            follow: FollowCamera::default(),
            first_person: FirstPersonCamera::default(),
            fullscreen: false,
            view: SceneViewport::new("actor view"),
            last_time_s: None,
        }
    }
}

impl ActorWindow {
    /// The egui viewport (OS window) id of the projection.
    pub fn viewport_id(&self) -> ViewportId {
        ViewportId::from_hash_of("kdcap actor projection")
    }

    /// Whether the projection is full screen.
    pub fn is_fullscreen(&self) -> bool {
        self.fullscreen
    }

    /// Full screen on or off.
    pub fn toggle_fullscreen(&mut self, ctx: &egui::Context) {
        self.fullscreen = !self.fullscreen;
        ctx.send_viewport_cmd_to(
            self.viewport_id(),
            ViewportCommand::Fullscreen(self.fullscreen),
        );
    }

    /// The camera for `snap` now.
    pub fn camera(&mut self, snap: &Snapshot) -> Camera {
        let character = snap.characters.first();
        let body = |pred: &dyn Fn(&str) -> bool| {
            character.and_then(|c| c.bodies.iter().find(|b| pred(&b.name)))
        };
        let dt = self
            .last_time_s
            .map_or(0.0, |t| (snap.sim_time_s - t).max(0.0) as f32);
        self.last_time_s = Some(snap.sim_time_s);
        match self.camera_mode {
            ActorCameraMode::Follow => {
                if let Some(root) = body(&|_| true) {
                    self.follow
                        .update(Mat4::from_translation(root.position), dt);
                }
                self.follow.camera()
            }
            ActorCameraMode::FirstPerson => {
                let head = body(&|n| BodyRegion::of(n) == BodyRegion::Head && n.contains("head"))
                    .or_else(|| body(&|n| BodyRegion::of(n) == BodyRegion::Head));
                match head {
                    Some(h) => self
                        .first_person
                        .camera(Mat4::from_rotation_translation(h.rotation, h.position)),
                    None => self.follow.camera(),
                }
            }
        }
    }

    /// Shows the projection window (created on first call).
    pub fn show(
        &mut self,
        ctx: &egui::Context,
        render: Option<&egui_wgpu::RenderState>,
        snap: &Snapshot,
        options: ViewOptions,
    ) {
        let camera = self.camera(snap);
        let builder = ViewportBuilder::default()
            .with_title("kdcap — actor projection")
            .with_inner_size([960.0, 540.0]);
        let mut toggle = false;
        ctx.show_viewport_immediate(self.viewport_id(), builder, |ui, _class| {
            if ui.input(|i| i.key_pressed(egui::Key::F11)) {
                toggle = true;
            }
            egui::CentralPanel::default()
                .frame(egui::Frame::NONE)
                .show(ui, |ui| {
                    self.view.show_camera(ui, render, snap, options, &camera);
                });
        });
        if toggle {
            self.toggle_fullscreen(ctx);
        }
    }
}
