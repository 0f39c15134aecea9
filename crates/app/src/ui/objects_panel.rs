//! The scene's objects, live: list and select, move (numeric), add and remove, and edit what
//! each object exposes — a balloon's lift and size, a hinge drive's amplitude and frequency, a
//! glider's thrust, a car's throttle and steering (also from the arrow keys). Every change is
//! a scene object command ([`ObjectCommand`]), applied through the scene's command path, so a
//! take records it like any other command.

use egui::{Context, Key, Ui};
use glam::{EulerRot, Quat, Vec3};
use kdcap_scene::{ObjectCommand, ObjectSpec};

use crate::sim::{ObjectView, SimCommand, Snapshot};

/// What the Add button adds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AddKind {
    /// A 20 cm box, dynamic.
    #[default]
    Box,
    /// A 12 cm ball, dynamic.
    Ball,
    /// A 30 cm balloon (a light sphere with buoyancy).
    Balloon,
}

impl AddKind {
    const ALL: [Self; 3] = [Self::Box, Self::Ball, Self::Balloon];

    fn name(self) -> &'static str {
        match self {
            Self::Box => "box",
            Self::Ball => "ball",
            Self::Balloon => "balloon",
        }
    }

    /// The spec of a new object called `name` at `position`, in the scene file's own terms
    /// (every field not written takes the scene format's default).
    fn spec(self, name: &str, position: Vec3) -> Result<ObjectSpec, String> {
        let shape = match self {
            Self::Box => "shape: Box(half_extents_m: (0.1, 0.1, 0.1))",
            Self::Ball => "shape: Sphere(radius_m: 0.06), restitution: 0.5",
            Self::Balloon => {
                "shape: Sphere(radius_m: 0.15), body: Dynamic(mass_kg: Some(0.01)), buoyancy: Some(())"
            }
        };
        let text = format!(
            "(name: {name:?}, {shape}, position: ({}, {}, {}))",
            position.x, position.y, position.z
        );
        ron::from_str(&text).map_err(|e| format!("{text}: {e}"))
    }
}

/// The car's arrow-key input: throttle from ↑/↓, steering from ←/→.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct CarInput {
    throttle: f32,
    steer: f32,
}

/// The objects section's own state.
#[derive(Debug, Clone, Default)]
pub struct ObjectsPanel {
    /// The object being edited, by name.
    pub selected: Option<String>,
    add_kind: AddKind,
    added: u32,
    /// The arrow-key input last sent, and to which car.
    car_sent: Option<(String, CarInput)>,
}

/// Yaw, pitch, roll in degrees (Y, then X, then Z) of `rotation`: what a `Move` keeps.
pub fn yaw_pitch_roll_deg(rotation: Quat) -> Vec3 {
    let (yaw, pitch, roll) = rotation.to_euler(EulerRot::YXZ);
    Vec3::new(yaw, pitch, roll) * (180.0 / std::f32::consts::PI)
}

/// A drag value for `value` labelled `label`; returns whether it changed.
fn edit(ui: &mut Ui, label: &str, value: &mut f32, range: std::ops::RangeInclusive<f32>) -> bool {
    let label = ui.label(label);
    ui.add(egui::DragValue::new(value).range(range).speed(0.01))
        .labelled_by(label.id)
        .changed()
}

impl ObjectsPanel {
    /// Draws the list, the selected object's editor and the add row; pushes commands to `out`.
    pub fn show(&mut self, ui: &mut Ui, snap: &Snapshot, out: &mut Vec<SimCommand>) {
        if snap.objects.is_empty() {
            ui.label("This scene has no objects.");
        } else {
            egui::Grid::new("objects").striped(true).show(ui, |ui| {
                ui.strong("name");
                ui.strong("kind");
                ui.strong("position (m)");
                ui.end_row();
                for object in &snap.objects {
                    let selected = self.selected.as_deref() == Some(object.name.as_str());
                    if ui.selectable_label(selected, &object.name).clicked() {
                        self.selected = (!selected).then(|| object.name.clone());
                    }
                    ui.label(&object.kind);
                    let p = object.position;
                    ui.label(format!("{:.2}, {:.2}, {:.2}", p.x, p.y, p.z));
                    ui.end_row();
                }
            });
        }
        let selected = self
            .selected
            .as_deref()
            .and_then(|name| snap.objects.iter().find(|o| o.name == name));
        if let Some(object) = selected {
            ui.separator();
            edit_object(ui, object, out);
        }
        ui.horizontal(|ui| {
            let label = ui.label("Add");
            egui::ComboBox::from_id_salt("add object kind")
                .selected_text(self.add_kind.name())
                .show_ui(ui, |ui| {
                    for kind in AddKind::ALL {
                        ui.selectable_value(&mut self.add_kind, kind, kind.name());
                    }
                })
                .response
                .labelled_by(label.id);
            if ui.button("Add object").clicked() {
                out.extend(self.add(snap));
            }
        });
        if snap.objects.iter().any(|o| o.controls.car.is_some()) {
            ui.label("Car: arrow keys up/down throttle, left/right steer (held; the selected car, else the first).");
        }
    }

    /// The command adding a new object of the chosen kind 1 m in front of the first
    /// character (or of the origin), named `<kind> <n>` with a number not yet in use.
    fn add(&mut self, snap: &Snapshot) -> Option<SimCommand> {
        let kind = self.add_kind;
        let name = loop {
            self.added += 1;
            let name = format!("{} {}", kind.name(), self.added);
            if snap.objects.iter().all(|o| o.name != name) {
                break name;
            }
        };
        let base = snap
            .characters
            .first()
            .and_then(|c| c.bodies.first())
            .map_or(Vec3::ZERO, |pelvis| {
                pelvis.position * Vec3::new(1.0, 0.0, 1.0)
            });
        let spec = kind.spec(&name, base + Vec3::new(0.0, 1.0, 1.0)).ok()?;
        self.selected = Some(name);
        Some(SimCommand::object(ObjectCommand::Add(Box::new(spec))))
    }

    /// The arrow keys drive a car (the selected one if it is a car, else the first car):
    /// ↑/↓ throttle ±1, ←/→ steer left/right, while held. Sends a command only when the input
    /// changes, and zero throttle and steering when the keys are released.
    pub fn car_keys(&mut self, ctx: &Context, snap: &Snapshot, out: &mut Vec<SimCommand>) {
        let cars = || snap.objects.iter().filter(|o| o.controls.car.is_some());
        let selected = self
            .selected
            .as_deref()
            .and_then(|name| cars().find(|o| o.name == name));
        let Some(car) = selected.or_else(|| cars().next()) else {
            self.car_sent = None;
            return;
        };
        let input = if ctx.egui_wants_keyboard_input() {
            CarInput::default()
        } else {
            ctx.input(|i| {
                let axis = |plus: Key, minus: Key| {
                    f32::from(u8::from(i.key_down(plus))) - f32::from(u8::from(i.key_down(minus)))
                };
                CarInput {
                    throttle: axis(Key::ArrowUp, Key::ArrowDown),
                    steer: axis(Key::ArrowLeft, Key::ArrowRight),
                }
            })
        };
        let unchanged = self
            .car_sent
            .as_ref()
            .is_some_and(|(name, sent)| name == &car.name && *sent == input);
        let idle = self.car_sent.is_none() && input == CarInput::default();
        if unchanged || idle {
            return;
        }
        self.car_sent = Some((car.name.clone(), input));
        out.push(SimCommand::object(ObjectCommand::Car {
            object: car.name.clone(),
            throttle: input.throttle,
            steer: input.steer,
        }));
    }
}

/// The editor of one object: position, its controls, remove.
fn edit_object(ui: &mut Ui, object: &ObjectView, out: &mut Vec<SimCommand>) {
    let name = &object.name;
    ui.strong(format!("{name} ({})", object.kind));
    let mut position = object.position;
    let moved = ui
        .horizontal(|ui| {
            let x = edit(ui, "x", &mut position.x, -100.0..=100.0);
            let y = edit(ui, "y", &mut position.y, -10.0..=100.0);
            let z = edit(ui, "z", &mut position.z, -100.0..=100.0);
            x | y | z
        })
        .inner;
    if moved {
        out.push(SimCommand::object(ObjectCommand::Move {
            object: name.clone(),
            position,
            yaw_pitch_roll_deg: yaw_pitch_roll_deg(object.rotation),
        }));
    }
    let c = &object.controls;
    if let Some(b) = &c.buoyancy {
        let (mut lift, mut size) = (b.settings.lift_n_per_m3, b.settings.size);
        ui.horizontal(|ui| {
            let changed = edit(ui, "lift (N/m³)", &mut lift, 0.0..=1000.0)
                | edit(ui, "size (×)", &mut size, 0.05..=10.0);
            if changed {
                out.push(SimCommand::object(ObjectCommand::Buoyancy {
                    object: name.clone(),
                    lift_n_per_m3: Some(lift),
                    size: Some(size),
                }));
            }
        });
    }
    if let Some(d) = &c.drive {
        let (mut amplitude, mut frequency) = (d.settings.amplitude_nm, d.settings.frequency_hz);
        ui.horizontal(|ui| {
            let changed = edit(ui, "drive (N·m)", &mut amplitude, 0.0..=100.0)
                | edit(ui, "frequency (Hz)", &mut frequency, 0.0..=20.0);
            if changed {
                out.push(SimCommand::object(ObjectCommand::Drive {
                    object: name.clone(),
                    amplitude_nm: Some(amplitude),
                    frequency_hz: Some(frequency),
                }));
            }
        });
    }
    if let Some(t) = &c.thrust {
        let mut force = t.force_n;
        ui.horizontal(|ui| {
            if edit(ui, "thrust (N)", &mut force, -5000.0..=5000.0) {
                out.push(SimCommand::object(ObjectCommand::Thrust {
                    object: name.clone(),
                    force_n: force,
                }));
            }
        });
    }
    if let Some(car) = &c.car {
        let (mut throttle, mut steer) = (car.throttle, car.steer);
        ui.horizontal(|ui| {
            let changed = edit(ui, "throttle", &mut throttle, -1.0..=1.0)
                | edit(ui, "steer", &mut steer, -1.0..=1.0);
            if changed {
                out.push(SimCommand::object(ObjectCommand::Car {
                    object: name.clone(),
                    throttle,
                    steer,
                }));
            }
        });
    }
    if ui.button(format!("Remove {name}")).clicked() {
        out.push(SimCommand::object(ObjectCommand::Remove {
            object: name.clone(),
        }));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kind_added_is_a_valid_scene_object() {
        for kind in AddKind::ALL {
            let spec = kind.spec("new", Vec3::new(0.5, 1.0, -2.0)).unwrap();
            assert_eq!(spec.name, "new");
            assert_eq!(spec.position, Vec3::new(0.5, 1.0, -2.0));
            assert_eq!(spec.buoyancy.is_some(), kind == AddKind::Balloon);
        }
    }

    #[test]
    fn yaw_pitch_roll_round_trips_through_the_scene_convention() {
        let ypr = Vec3::new(30.0, -20.0, 10.0);
        let q = kdcap_scene::objects::rotation_from_yaw_pitch_roll_deg(ypr);
        assert!((yaw_pitch_roll_deg(q) - ypr).length() < 1e-3);
    }
}
