//! The eframe application: the operator window (panel + 3D viewport) and the actor projection
//! (a second OS window), reading the simulation's newest snapshot each frame.

use std::path::PathBuf;
use std::sync::{Arc, Mutex, PoisonError};
use std::time::Instant;

use egui::{Key, ViewportBuilder, ViewportCommand, ViewportId};

use super::actor::{ActorCameraMode, ActorWindow, actor_viewport_id};
use super::panel::OperatorPanel;
use super::scene_view::ViewOptions;
use super::shortcuts::{self, Shortcut};
use super::viewport3d::SceneViewport;
use crate::sim::{LatencyWindow, SimHandle, Snapshot};

/// Unattended-run settings: when to take screenshots and when to quit.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Unattended {
    /// Seconds after start to take the screenshots.
    pub screenshot_after_s: Option<f64>,
    /// Where the operator window's screenshot goes; the actor window's goes next to it with
    /// `-actor` added to the file stem.
    pub screenshot: Option<PathBuf>,
    /// Seconds after start to close the app (after pending screenshots are written).
    pub exit_after_s: Option<f64>,
}

impl Unattended {
    /// Where the actor window's screenshot goes for `operator` (`shot.png` → `shot-actor.png`).
    pub fn actor_path(operator: &std::path::Path) -> PathBuf {
        let stem = operator
            .file_stem()
            .map_or_else(|| "screenshot".into(), |s| s.to_string_lossy().into_owned());
        operator.with_file_name(format!("{stem}-actor.png"))
    }
}

/// Screenshots in flight: `None` until taken, then the outcome.
type ShotResult = Arc<Mutex<Vec<Result<PathBuf, String>>>>;

/// The kdcap GUI.
pub struct KdcapApp {
    sim: SimHandle,
    panel: OperatorPanel,
    operator_view: SceneViewport,
    actor: ActorWindow,
    view_options: ViewOptions,
    unattended: Unattended,
    started: Instant,
    shots_requested: bool,
    closing: bool,
    shots: ShotResult,
    presented: LatencyWindow,
    shown_capture: Option<f64>,
    counted_capture: Option<f64>,
}

impl KdcapApp {
    /// A GUI on the running simulation `sim`.
    pub fn new(sim: SimHandle, unattended: Unattended) -> Self {
        Self {
            actor: ActorWindow::new(sim.snapshots()),
            panel: OperatorPanel {
                plots: sim.plots(),
                ..OperatorPanel::default()
            },
            sim,
            operator_view: SceneViewport::new("operator view"),
            view_options: ViewOptions::default(),
            unattended,
            started: Instant::now(),
            shots_requested: false,
            closing: false,
            shots: Arc::default(),
            presented: LatencyWindow::new(1024),
            shown_capture: None,
            counted_capture: None,
        }
    }

    /// The operator panel's state (tests read it).
    pub fn panel(&self) -> &OperatorPanel {
        &self.panel
    }

    /// Capture → frame presented: by the start of this frame, the previous frame (which showed
    /// `shown_capture`) has been handed to the compositor.
    fn measure_presented(&mut self) {
        if let Some(capture) = self.shown_capture
            && self.counted_capture != Some(capture)
        {
            self.presented.push(self.sim.session_now_s() - capture);
            self.counted_capture = Some(capture);
        }
        self.panel.presented = self.presented.summary();
    }

    fn handle_window_shortcuts(&mut self, ctx: &egui::Context, rest: &[Shortcut]) {
        for shortcut in rest {
            match shortcut {
                Shortcut::FullScreen => self.actor.toggle_fullscreen(ctx),
                Shortcut::ToggleForces => self.view_options.forces = !self.view_options.forces,
                Shortcut::ToggleActorCamera => {
                    self.actor.set_camera_mode(match self.actor.camera_mode() {
                        ActorCameraMode::Follow => ActorCameraMode::FirstPerson,
                        ActorCameraMode::FirstPerson => ActorCameraMode::Follow,
                    });
                }
                _ => {}
            }
        }
    }

    fn unattended_steps(&mut self, ctx: &egui::Context) {
        let elapsed = self.started.elapsed().as_secs_f64();
        if let (Some(after), Some(path)) = (
            self.unattended.screenshot_after_s,
            &self.unattended.screenshot,
        ) && !self.shots_requested
            && elapsed >= after
        {
            self.shots_requested = true;
            request_shot(ctx, ViewportId::ROOT, path.clone(), Arc::clone(&self.shots));
            request_shot(
                ctx,
                actor_viewport_id(),
                Unattended::actor_path(path),
                Arc::clone(&self.shots),
            );
        }
        if let Some(exit) = self.unattended.exit_after_s
            && elapsed >= exit
        {
            let pending = self.shots_requested
                && self
                    .shots
                    .lock()
                    .unwrap_or_else(PoisonError::into_inner)
                    .len()
                    < 2;
            if !pending && !self.closing {
                self.closing = true;
                for outcome in self
                    .shots
                    .lock()
                    .unwrap_or_else(PoisonError::into_inner)
                    .iter()
                {
                    match outcome {
                        Ok(path) => tracing::info!("screenshot written to {}", path.display()),
                        Err(e) => tracing::error!("screenshot failed: {e}"),
                    }
                }
                self.log_latency();
                ctx.send_viewport_cmd_to(ViewportId::ROOT, ViewportCommand::Close);
            }
        }
    }

    /// Logs the latency figures (info level: `RUST_LOG=kdcap=info`), for BENCHMARKS.md.
    fn log_latency(&mut self) {
        let stats = &self.sim.latest().stats;
        let presented = self.presented.summary();
        tracing::info!(
            "latency: capture->state p50 {:.3} ms p99 {:.3} ms; capture->frame p50 {:.3} ms \
             p99 {:.3} ms over {} frames; {} steps at {:.0} Hz, physics {:.0} us, controller \
             {:.0} us, fell behind {:.3} s",
            stats.capture_to_publish_p50_s * 1e3,
            stats.capture_to_publish_p99_s * 1e3,
            presented.p50_s * 1e3,
            presented.p99_s * 1e3,
            presented.count,
            stats.steps,
            stats.rate_hz,
            stats.physics_us,
            stats.controller_us,
            stats.slipped_s,
        );
    }

    /// The screenshots' outcomes so far.
    pub fn screenshot_outcomes(&self) -> Vec<Result<PathBuf, String>> {
        self.shots
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .clone()
    }
}

fn request_shot(ctx: &egui::Context, viewport: ViewportId, path: PathBuf, shots: ShotResult) {
    let ctx2 = ctx.clone();
    ctx.send_viewport_cmd_to(
        viewport,
        ViewportCommand::Screenshot(egui::ScreenshotCallback::new(move |image| {
            let outcome = save_png(&image, &path).map(|()| path);
            shots
                .lock()
                .unwrap_or_else(PoisonError::into_inner)
                .push(outcome);
            ctx2.request_repaint();
        })),
    );
}

fn save_png(image: &egui::ColorImage, path: &std::path::Path) -> Result<(), String> {
    let [w, h] = image.size;
    let bytes: Vec<u8> = image
        .pixels
        .iter()
        .flat_map(egui::Color32::to_array)
        .collect();
    let buffer = image::RgbaImage::from_raw(w as u32, h as u32, bytes)
        .ok_or_else(|| format!("screenshot of {w}×{h} has the wrong pixel count"))?;
    buffer
        .save(path)
        .map_err(|e| format!("{}: {e}", path.display()))
}

impl eframe::App for KdcapApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        self.measure_presented();
        let snap: Arc<Snapshot> = self.sim.latest();
        let render = frame.wgpu_render_state().cloned();
        let pressed = shortcuts::pressed(&ctx);
        let mut commands = Vec::new();
        let rest = self.panel.shortcuts(&pressed, &snap, &mut commands);
        self.handle_window_shortcuts(&ctx, &rest);

        egui::Panel::top("toolbar").show(ui, |ui| {
            let timecode = kdcap_take::Timecode::now_utc(super::toolbar::TIMECODE_FPS).ok();
            super::toolbar::show(ui, &snap, timecode, &mut commands);
        });
        egui::Panel::left("operator panel")
            .default_size(430.0)
            .resizable(true)
            .show(ui, |ui| {
                commands.extend(self.panel.show(ui, &snap));
            });
        egui::CentralPanel::default().show(ui, |ui| {
            ui.horizontal_wrapped(|ui| {
                ui.checkbox(&mut self.view_options.ghost, "ghost");
                ui.checkbox(&mut self.view_options.forces, "contact forces (F)");
                ui.checkbox(&mut self.view_options.servo_forces, "servo pulls");
                ui.checkbox(&mut self.view_options.balance, "support polygon + COM");
                ui.checkbox(
                    &mut self.view_options.physics_view,
                    "physics view (capsules)",
                );
            });
            ui.horizontal_wrapped(|ui| {
                ui.label("actor window:");
                let mut actor = self.actor.options();
                ui.checkbox(&mut actor.ghost, "ghost");
                ui.checkbox(&mut actor.forces, "contact forces");
                ui.checkbox(&mut actor.balance, "support polygon + COM");
                ui.checkbox(&mut actor.physics_view, "physics view");
                self.actor.set_options(actor);
                ui.separator();
                ui.label("actor camera (C):");
                let mut mode = self.actor.camera_mode();
                ui.radio_value(&mut mode, ActorCameraMode::Follow, "follow");
                ui.radio_value(&mut mode, ActorCameraMode::FirstPerson, "first person");
                self.actor.set_camera_mode(mode);
                if ui.button("actor full screen (F11)").clicked() {
                    self.actor.toggle_fullscreen(&ctx);
                }
            });
            self.operator_view
                .show_orbit(ui, render.as_ref(), &snap, self.view_options);
        });
        self.actor.show(&ctx, render.as_ref());
        if ctx.input(|i| i.key_pressed(Key::Escape)) && self.actor.is_fullscreen() {
            self.actor.toggle_fullscreen(&ctx);
        }
        for command in commands {
            self.sim.send(command);
        }
        self.shown_capture = snap.newest_capture_s;
        self.unattended_steps(&ctx);
        ctx.request_repaint();
    }
}

/// Why the GUI failed.
#[derive(Debug, thiserror::Error)]
pub enum GuiError {
    /// No display to open a window on (what is missing and what to do).
    #[error("{0}")]
    NoDisplay(String),
    /// The window or its renderer could not be created or failed.
    #[error("{0}")]
    Window(#[from] eframe::Error),
    /// A requested screenshot could not be taken or written.
    #[error("screenshot: {0}")]
    Screenshot(String),
}

/// Opens the GUI on `sim` and blocks until its window closes; an unattended run fails when a
/// requested screenshot was not written.
pub fn run_gui(sim: SimHandle, title: &str, unattended: Unattended) -> Result<(), GuiError> {
    if let Some(missing) = super::display::missing_display() {
        return Err(GuiError::NoDisplay(missing));
    }
    let options = eframe::NativeOptions {
        viewport: ViewportBuilder::default()
            .with_title(title)
            .with_inner_size([1280.0, 800.0]),
        renderer: eframe::Renderer::Wgpu,
        // One frame queued, not two: the operator and the actor see the newest state sooner.
        wgpu_options: egui_wgpu::WgpuConfiguration {
            surface: egui_wgpu::SurfaceConfig::LOW_LATENCY,
            ..egui_wgpu::WgpuConfiguration::default()
        },
        ..eframe::NativeOptions::default()
    };
    let wants_shots = unattended.screenshot.is_some();
    let shots = ShotResult::default();
    let app_shots = Arc::clone(&shots);
    eframe::run_native(
        title,
        options,
        Box::new(move |_cc| {
            let mut app = KdcapApp::new(sim, unattended);
            app.shots = app_shots;
            Ok(Box::new(app))
        }),
    )
    .map_err(|e| match e {
        eframe::Error::WinitEventLoop(e) => {
            GuiError::NoDisplay(super::display::event_loop_failure(&e.to_string()))
        }
        e => GuiError::Window(e),
    })?;
    let outcomes = shots.lock().unwrap_or_else(PoisonError::into_inner).clone();
    if let Some(Err(e)) = outcomes.iter().find(|o| o.is_err()) {
        return Err(GuiError::Screenshot(e.clone()));
    }
    if wants_shots && outcomes.len() < 2 {
        return Err(GuiError::Screenshot(
            "the window closed before both screenshots were taken".to_owned(),
        ));
    }
    Ok(())
}
