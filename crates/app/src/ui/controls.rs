//! Controller modes, grasps, scene objects, source transport and takes.

use egui::Ui;
use kdcap_kd::{DampingMode, ServoMode};

use super::body_map::BodyRegion;
use crate::sim::{CharacterView, GraspKind, Hand, SimCommand, Snapshot, TransportCommand};

/// Farthest a hand may be from an object's surface for a grasp to start, metres.
pub const GRASP_REACH_M: f32 = 0.15;

/// UI-side choices of the grasp rows (which object, soft or hard), per hand.
#[derive(Debug, Clone, Default)]
pub struct GraspChoice {
    /// Soft or hard.
    pub kind: GraspKind,
    /// Target object index.
    pub object: usize,
}

/// Kinematic forces on/off, damping mode and servo mode of one character.
pub fn modes(ui: &mut Ui, index: usize, character: &CharacterView, out: &mut Vec<SimCommand>) {
    let mut on = character.kinematic_on;
    let label = format!(
        "Kinematic forces (K) — weight {:.2}",
        character.kinematic_weight
    );
    if ui.checkbox(&mut on, label).changed() {
        out.push(SimCommand::SetKinematic {
            character: index,
            on,
        });
    }
    ui.horizontal(|ui| {
        ui.label("Damping:");
        for mode in [DampingMode::Relative, DampingMode::Absolute] {
            if ui.radio(character.damping == mode, mode.name()).clicked() {
                out.push(SimCommand::SetDamping {
                    character: index,
                    mode,
                });
            }
        }
    });
    ui.horizontal(|ui| {
        ui.label("Servo:");
        for mode in [ServoMode::Stable, ServoMode::Explicit] {
            if ui.radio(character.servo == mode, mode.name()).clicked() {
                out.push(SimCommand::SetServo {
                    character: index,
                    mode,
                });
            }
        }
    });
}

/// Why `hand` of `character` cannot grasp `object` now, or `None` when it can.
pub fn grasp_blocker(
    snap: &Snapshot,
    character: usize,
    hand: Hand,
    object: usize,
) -> Option<String> {
    if let Some(why) = &snap.grasp_unavailable {
        return Some(why.clone());
    }
    let Some(target) = snap.objects.get(object) else {
        return Some("this scene has no object to grasp".to_owned());
    };
    let region = match hand {
        Hand::Left => BodyRegion::LeftArm,
        Hand::Right => BodyRegion::RightArm,
    };
    let hand_body = snap.characters.get(character)?.bodies.iter().find(|b| {
        BodyRegion::of(&b.name) == region && b.name.to_ascii_lowercase().contains("hand")
    });
    let Some(hand_body) = hand_body else {
        return Some("the character has no hand segment".to_owned());
    };
    let gap = (hand_body.position - target.position).length() - target.half_extents.max_element();
    (gap > GRASP_REACH_M).then(|| {
        format!(
            "{} is out of reach ({gap:.2} m away, reach {GRASP_REACH_M:.2} m)",
            target.name
        )
    })
}

/// Grasp rows for both hands.
pub fn grasps(
    ui: &mut Ui,
    snap: &Snapshot,
    character: usize,
    choices: &mut [GraspChoice; 2],
    out: &mut Vec<SimCommand>,
) {
    for (hand, choice) in [Hand::Left, Hand::Right]
        .into_iter()
        .zip(choices.iter_mut())
    {
        let (name, key) = match hand {
            Hand::Left => ("left", "G"),
            Hand::Right => ("right", "H"),
        };
        ui.horizontal(|ui| {
            ui.label(format!("{name} hand ({key}):"));
            ui.radio_value(&mut choice.kind, GraspKind::Soft, "soft");
            ui.radio_value(&mut choice.kind, GraspKind::Hard, "hard");
            if !snap.objects.is_empty() {
                let selected = snap
                    .objects
                    .get(choice.object)
                    .map_or("—", |o| o.name.as_str());
                egui::ComboBox::from_id_salt(("grasp target", name))
                    .selected_text(selected)
                    .show_ui(ui, |ui| {
                        for (i, object) in snap.objects.iter().enumerate() {
                            ui.selectable_value(&mut choice.object, i, &object.name);
                        }
                    });
            }
        });
        let blocker = grasp_blocker(snap, character, hand, choice.object);
        ui.horizontal(|ui| {
            let start = ui.add_enabled(
                blocker.is_none(),
                egui::Button::new(format!("Start grasp ({name})")),
            );
            if start.clicked() {
                out.push(SimCommand::GraspStart {
                    character,
                    hand,
                    kind: choice.kind,
                    object: choice.object,
                });
            }
            if let Some(why) = &blocker {
                start.on_disabled_hover_text(why);
            }
            if ui
                .add_enabled(
                    snap.grasp_unavailable.is_none(),
                    egui::Button::new(format!("Stop grasp ({name})")),
                )
                .clicked()
            {
                out.push(SimCommand::GraspStop { character, hand });
            }
        });
        if let Some(why) = blocker {
            ui.colored_label(ui.visuals().warn_fg_color, format!("Grasp {name}: {why}"));
        }
    }
}

/// The scene's objects, or a line saying there are none.
pub fn objects(ui: &mut Ui, snap: &Snapshot) {
    if snap.objects.is_empty() {
        ui.label("This scene has no objects.");
        return;
    }
    egui::Grid::new("objects").striped(true).show(ui, |ui| {
        ui.strong("name");
        ui.strong("kind");
        ui.strong("position (m)");
        ui.end_row();
        for object in &snap.objects {
            ui.label(&object.name);
            ui.label(&object.kind);
            let p = object.position;
            ui.label(format!("{:.2}, {:.2}, {:.2}", p.x, p.y, p.z));
            ui.end_row();
        }
    });
}

/// Play/pause, loop, restart, speed and time offset of each source.
pub fn transport(ui: &mut Ui, snap: &Snapshot, out: &mut Vec<SimCommand>) {
    if snap.transport.is_empty() {
        ui.label("No performance source.");
    }
    for (source, t) in snap.transport.iter().enumerate() {
        ui.label(format!("{} - t = {:.2} s", t.source, t.source_time_s));
        ui.horizontal(|ui| {
            let (text, command) = if t.playing {
                ("Pause (space)", TransportCommand::Pause)
            } else {
                ("Play (space)", TransportCommand::Play)
            };
            if ui.button(text).clicked() {
                out.push(SimCommand::Transport { source, command });
            }
            let mut looping = t.looping;
            if ui.checkbox(&mut looping, "Loop").changed() {
                out.push(SimCommand::Transport {
                    source,
                    command: TransportCommand::SetLooping(looping),
                });
            }
            if ui.button("Restart").clicked() {
                out.push(SimCommand::Transport {
                    source,
                    command: TransportCommand::Restart,
                });
            }
        });
        ui.horizontal(|ui| {
            let label = ui.label("Speed");
            let mut speed = t.speed;
            let r = ui
                .add(
                    egui::DragValue::new(&mut speed)
                        .range(0.05..=4.0)
                        .speed(0.01)
                        .suffix("×"),
                )
                .labelled_by(label.id);
            if r.changed() {
                out.push(SimCommand::Transport {
                    source,
                    command: TransportCommand::SetSpeed(speed),
                });
            }
            let label = ui.label("Offset");
            let mut offset = t.offset_s;
            let r = ui
                .add(egui::DragValue::new(&mut offset).speed(0.01).suffix(" s"))
                .labelled_by(label.id);
            if r.changed() {
                out.push(SimCommand::Transport {
                    source,
                    command: TransportCommand::SetOffset(offset),
                });
            }
        });
    }
}

/// Record take start/stop, disabled with the reason while takes are unavailable.
pub fn record(ui: &mut Ui, snap: &Snapshot) {
    let button = ui.add_enabled(
        snap.record_unavailable.is_none(),
        egui::Button::new("Record take (R)"),
    );
    if let Some(why) = &snap.record_unavailable {
        button.on_disabled_hover_text(why);
        ui.colored_label(ui.visuals().warn_fg_color, format!("Recording: {why}"));
    }
}
