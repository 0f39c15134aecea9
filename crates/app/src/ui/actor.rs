//! The actor projection: a second OS window (an egui deferred viewport, so it repaints and
//! screenshots on its own) with its own camera — third-person follow that keeps every
//! character in frame, or first person from the character's head — its own display settings
//! (no debug overlays by default), a HUD (REC tally, balance indicator, "kinematic forces off")
//! and a title that says REC while a take records; full screen on F11.

use std::sync::{Arc, Mutex, PoisonError};

use egui::{ViewportBuilder, ViewportCommand, ViewportId};
use glam::{Mat4, Vec3};
use kdcap_render::{Camera, FirstPersonCamera, FollowCamera};

use super::actor_hud;
use super::body_map::BodyRegion;
use super::scene_view::ViewOptions;
use super::viewport3d::SceneViewport;
use crate::sim::{Snapshot, SnapshotSlot};

/// Which camera the actor sees through.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ActorCameraMode {
    /// Behind and beside the character, smoothed.
    #[default]
    Follow,
    /// From the character's head (the HMD alternative).
    FirstPerson,
}

/// What the projection window's callback works on (it runs in that window's own frames).
struct ActorState {
    camera_mode: ActorCameraMode,
    follow: FollowCamera,
    first_person: FirstPersonCamera,
    fullscreen: bool,
    options: ViewOptions,
    render: Option<egui_wgpu::RenderState>,
    view: SceneViewport,
    last_time_s: Option<f64>,
    snapshots: Arc<SnapshotSlot>,
}

/// The actor projection window.
pub struct ActorWindow {
    state: Arc<Mutex<ActorState>>,
}

/// The projection window's viewport id.
pub fn actor_viewport_id() -> ViewportId {
    ViewportId::from_hash_of("kdcap actor projection")
}

impl ActorWindow {
    /// A projection of the snapshots published through `snapshots`.
    pub fn new(snapshots: Arc<SnapshotSlot>) -> Self {
        Self {
            state: Arc::new(Mutex::new(ActorState {
                camera_mode: ActorCameraMode::Follow,
                follow: FollowCamera::default(),
                first_person: FirstPersonCamera::default(),
                fullscreen: false,
                options: ViewOptions::ACTOR,
                render: None,
                view: SceneViewport::new("actor view"),
                last_time_s: None,
                snapshots,
            })),
        }
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, ActorState> {
        self.state.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// The camera in use.
    pub fn camera_mode(&self) -> ActorCameraMode {
        self.lock().camera_mode
    }

    /// Chooses the camera.
    pub fn set_camera_mode(&self, mode: ActorCameraMode) {
        self.lock().camera_mode = mode;
    }

    /// Whether the projection is full screen.
    pub fn is_fullscreen(&self) -> bool {
        self.lock().fullscreen
    }

    /// Full screen on or off.
    pub fn toggle_fullscreen(&self, ctx: &egui::Context) {
        toggle_fullscreen(&mut self.lock(), ctx);
    }

    /// What the projection shows (its own settings, apart from the operator's view).
    pub fn options(&self) -> ViewOptions {
        self.lock().options
    }

    /// Changes what the projection shows.
    pub fn set_options(&self, options: ViewOptions) {
        self.lock().options = options;
    }

    /// Keeps the projection window open (call every frame of the operator window).
    pub fn show(&self, ctx: &egui::Context, render: Option<&egui_wgpu::RenderState>) {
        let title = {
            let mut state = self.lock();
            if state.render.is_none() {
                state.render = render.cloned();
            }
            window_title(&state.snapshots.latest())
        };
        let builder = ViewportBuilder::default()
            .with_title(title)
            .with_inner_size([960.0, 540.0]);
        let state = Arc::clone(&self.state);
        ctx.show_viewport_deferred(actor_viewport_id(), builder, move |ui, _class| {
            let mut state = state.lock().unwrap_or_else(PoisonError::into_inner);
            let ctx = ui.ctx().clone();
            if ui.input(|i| i.key_pressed(egui::Key::F11)) {
                toggle_fullscreen(&mut state, &ctx);
            }
            let snap = state.snapshots.latest();
            let camera = camera(&mut state, &snap);
            let ActorState {
                view,
                render,
                options,
                ..
            } = &mut *state;
            egui::CentralPanel::default()
                .frame(egui::Frame::NONE)
                .show(ui, |ui| {
                    let rect = ui.available_rect_before_wrap();
                    view.show_camera(ui, render.as_ref(), &snap, *options, &camera);
                    actor_hud::paint(ui.painter(), rect, &snap, &camera);
                });
            ctx.request_repaint();
        });
    }
}

fn toggle_fullscreen(state: &mut ActorState, ctx: &egui::Context) {
    state.fullscreen = !state.fullscreen;
    ctx.send_viewport_cmd_to(
        actor_viewport_id(),
        ViewportCommand::Fullscreen(state.fullscreen),
    );
}

/// The projection window's title: it says REC while a take records.
pub fn window_title(snap: &Snapshot) -> String {
    match super::toolbar::recording(snap) {
        Some((name, _)) => format!("REC {name} - kdcap - actor projection"),
        None => "kdcap - actor projection".to_owned(),
    }
}

/// The sphere around every character's bodies (centre, radius in metres), `None` without
/// bodies.
pub fn characters_bounds(snap: &Snapshot) -> Option<(Vec3, f32)> {
    let mut lo = Vec3::splat(f32::INFINITY);
    let mut hi = Vec3::splat(f32::NEG_INFINITY);
    for body in snap.characters.iter().flat_map(|c| &c.bodies) {
        for p in body.bone {
            if p.is_finite() {
                lo = lo.min(p - Vec3::splat(body.radius));
                hi = hi.max(p + Vec3::splat(body.radius));
            }
        }
    }
    (lo.x <= hi.x).then(|| ((lo + hi) * 0.5, ((hi - lo) * 0.5).length()))
}

/// Aims `follow` at the characters' bounds so they all fit the view: its offset keeps its
/// direction and grows with the bounds (never nearer than `default_offset`).
pub fn frame_characters(
    follow: &mut FollowCamera,
    default_offset: Vec3,
    bounds: (Vec3, f32),
    dt: f32,
) {
    let (centre, radius) = bounds;
    // The sphere fits the vertical field of view with a tenth to spare (16:9 windows are
    // wider than tall, so the vertical angle is the one that limits).
    let distance = radius * 1.1 / (follow.fov_y_rad * 0.5).sin();
    follow.offset_m = default_offset.normalize_or(Vec3::Z) * distance.max(default_offset.length());
    follow.look_offset_m = Vec3::ZERO;
    follow.update(Mat4::from_translation(centre), dt);
}

/// The actor's camera for `snap` now.
fn camera(state: &mut ActorState, snap: &Snapshot) -> Camera {
    let character = snap.characters.first();
    let body = |pred: &dyn Fn(&str) -> bool| {
        character.and_then(|c| c.bodies.iter().find(|b| pred(&b.name)))
    };
    let dt = state
        .last_time_s
        .map_or(0.0, |t| (snap.sim_time_s - t).max(0.0) as f32);
    state.last_time_s = Some(snap.sim_time_s);
    if let Some(bounds) = characters_bounds(snap) {
        frame_characters(
            &mut state.follow,
            FollowCamera::default().offset_m,
            bounds,
            dt,
        );
    }
    match state.camera_mode {
        ActorCameraMode::Follow => state.follow.camera(),
        ActorCameraMode::FirstPerson => match body(&|n| BodyRegion::of(n) == BodyRegion::Head) {
            Some(h) => state
                .first_person
                .camera(Mat4::from_rotation_translation(h.rotation, h.position)),
            None => state.follow.camera(),
        },
    }
}
