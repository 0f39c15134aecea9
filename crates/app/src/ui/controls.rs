//! Controller modes, grasps, scene objects, source transport and takes.

use egui::Ui;
use kdcap_kd::{DampingMode, ServoMode};

use kdcap_contact::{GraspMode, GraspRefusal};
use kdcap_physics::Side;

use kdcap_scene::Command;

use crate::sim::{CharacterView, GraspTargetView, SimCommand, Snapshot, TransportCommand};

/// UI-side choices of the grasp rows (what to grasp, soft or hard), per hand.
#[derive(Debug, Clone, Default)]
pub struct GraspChoice {
    /// Soft or hard.
    pub kind: GraspMode,
    /// The target's name; `None`: whatever is nearest the hand.
    pub target: Option<String>,
}

/// Kinematic forces on/off, damping mode and servo mode of one character.
pub fn modes(ui: &mut Ui, character: &CharacterView, out: &mut Vec<SimCommand>) {
    let mut on = character.kinematic_on;
    let label = format!(
        "Kinematic forces (K) — weight {:.2}",
        character.kinematic_weight
    );
    if ui.checkbox(&mut on, label).changed() {
        out.push(SimCommand::scene(&character.name, Command::Kinematic(on)));
    }
    ui.horizontal(|ui| {
        ui.label("Damping:");
        for mode in [DampingMode::Relative, DampingMode::Absolute] {
            if ui.radio(character.damping == mode, mode.name()).clicked() {
                out.push(SimCommand::scene(&character.name, Command::Damping(mode)));
            }
        }
    });
    ui.horizontal(|ui| {
        ui.label("Servo:");
        for mode in [ServoMode::Stable, ServoMode::Explicit] {
            if ui.radio(character.servo == mode, mode.name()).clicked() {
                out.push(SimCommand::scene(&character.name, Command::Servo(mode)));
            }
        }
    });
}

/// The target `choice` names for `hand` now: the chosen one, or the one nearest the hand.
pub fn chosen_target<'a>(
    character: &'a CharacterView,
    hand: Side,
    choice: &GraspChoice,
) -> Option<&'a GraspTargetView> {
    let targets = &character.grasp_targets;
    match &choice.target {
        Some(name) => targets.iter().find(|t| &t.name == name),
        None => targets
            .iter()
            .filter_map(|t| t.distance_m[hand.index()].map(|d| (d, t)))
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(_, t)| t),
    }
}

/// Why `hand` of character `character` cannot start a grasp of `choice`'s target now, or
/// `None` when it can. The reasons are the contact crate's refusals, from the distances the
/// simulation measured with the same reach check the grasp itself runs.
pub fn grasp_blocker(
    snap: &Snapshot,
    character: usize,
    hand: Side,
    choice: &GraspChoice,
) -> Option<String> {
    let Some(c) = snap.characters.get(character) else {
        return Some("the scene has no character".to_owned());
    };
    let h = &c.hands[hand.index()];
    if !h.exists {
        return Some(GraspRefusal::NoHand(hand.name()).to_string());
    }
    if let Some((held, _)) = &h.holding {
        return Some(
            GraspRefusal::Busy {
                hand: hand.name(),
                object: held.clone(),
            }
            .to_string(),
        );
    }
    let Some(target) = chosen_target(c, hand, choice) else {
        return Some(match &choice.target {
            Some(name) => format!("{name} is not in the scene"),
            None => "there is nothing to grasp in this scene".to_owned(),
        });
    };
    match target.distance_m[hand.index()] {
        None => Some(GraspRefusal::NoTarget(target.name.clone()).to_string()),
        Some(distance_m) if distance_m > c.grasp_reach_m => Some(
            GraspRefusal::OutOfReach {
                hand: hand.name(),
                object: target.name.clone(),
                distance_m,
                reach_m: c.grasp_reach_m,
            }
            .to_string(),
        ),
        Some(_) => None,
    }
}

/// The command the `hand` grasp shortcut or button issues now: release what the hand holds,
/// else start a grasp of the chosen target when nothing blocks it.
pub fn grasp_toggle(
    snap: &Snapshot,
    character: usize,
    hand: Side,
    choice: &GraspChoice,
) -> Option<SimCommand> {
    let c = snap.characters.get(character)?;
    if c.hands[hand.index()].holding.is_some() {
        return Some(SimCommand::scene(&c.name, Command::Release { hand }));
    }
    if grasp_blocker(snap, character, hand, choice).is_some() {
        return None;
    }
    let command = Command::Grasp {
        hand,
        target: chosen_target(c, hand, choice)?.name.clone(),
        mode: choice.kind,
    };
    Some(SimCommand::scene(&c.name, command))
}

/// Grasp rows for both hands: soft/hard, target (nearest or a named one, with its distance),
/// start (disabled with the reason when it cannot start) and stop.
pub fn grasps(
    ui: &mut Ui,
    snap: &Snapshot,
    character: usize,
    choices: &mut [GraspChoice; 2],
    out: &mut Vec<SimCommand>,
) {
    let Some(c) = snap.characters.get(character) else {
        return;
    };
    ui.label(format!(
        "Reach: {:.0} mm between the hand's and the target's surfaces.",
        c.grasp_reach_m * 1e3
    ));
    for (hand, choice) in Side::BOTH.into_iter().zip(choices.iter_mut()) {
        let name = hand.name();
        let key = match hand {
            Side::Left => "G",
            Side::Right => "H",
        };
        let distance = |t: &GraspTargetView| {
            t.distance_m[hand.index()].map_or_else(String::new, |d| format!(" ({d:.2} m)"))
        };
        let held_kind = c.hands[hand.index()]
            .holding
            .as_ref()
            .map(|(_, kind)| *kind);
        ui.horizontal(|ui| {
            ui.label(format!("{name} hand ({key}):"));
            // While the hand holds something the radio shows how (soft or hard), fixed until
            // release; otherwise it is the choice for the next grasp.
            if let Some(kind) = held_kind {
                ui.add_enabled_ui(false, |ui| {
                    let _ = ui.radio(kind == GraspMode::Soft, "soft");
                    let _ = ui.radio(kind == GraspMode::Hard, "hard");
                });
            } else {
                ui.radio_value(&mut choice.kind, GraspMode::Soft, "soft");
                ui.radio_value(&mut choice.kind, GraspMode::Hard, "hard");
            }
            let selected = match (&choice.target, chosen_target(c, hand, choice)) {
                (None, Some(t)) => format!("nearest: {}{}", t.name, distance(t)),
                (None, None) => "nearest".to_owned(),
                (Some(_), Some(t)) => format!("{}{}", t.name, distance(t)),
                (Some(n), None) => n.clone(),
            };
            let label = ui.label("target");
            egui::ComboBox::from_id_salt(("grasp target", name))
                .selected_text(selected)
                .show_ui(ui, |ui| {
                    ui.selectable_value(&mut choice.target, None, "nearest");
                    for t in &c.grasp_targets {
                        let label = format!("{}{}", t.name, distance(t));
                        ui.selectable_value(&mut choice.target, Some(t.name.clone()), label);
                    }
                })
                .response
                .labelled_by(label.id);
        });
        let blocker = grasp_blocker(snap, character, hand, choice);
        let holding = &c.hands[hand.index()].holding;
        ui.horizontal(|ui| {
            let start = ui.add_enabled(
                blocker.is_none(),
                egui::Button::new(format!("Start grasp ({name})")),
            );
            if start.clicked()
                && let Some(command) = grasp_toggle(snap, character, hand, choice)
            {
                out.push(command);
            }
            if let Some(why) = &blocker {
                start.on_disabled_hover_text(why);
            }
            let stop = ui.add_enabled(
                holding.is_some(),
                egui::Button::new(format!("Stop grasp ({name})")),
            );
            if stop.clicked() {
                out.push(SimCommand::scene(&c.name, Command::Release { hand }));
            }
        });
        match (holding, blocker) {
            (Some((target, kind)), _) => {
                let kind = kind.name();
                ui.label(format!("The {name} hand holds {target} ({kind})."));
            }
            (None, Some(why)) => {
                ui.colored_label(ui.visuals().warn_fg_color, format!("Grasp {name}: {why}"));
            }
            (None, None) => {}
        }
    }
}

/// Pauses every source when any plays, else plays them all (space).
pub fn play_pause_all(snap: &Snapshot, out: &mut Vec<SimCommand>) {
    for (source, t) in snap.transport.iter().enumerate() {
        let command = if t.playing {
            TransportCommand::Pause
        } else {
            TransportCommand::Play
        };
        out.push(SimCommand::Transport { source, command });
    }
}

/// Restarts every source (Backspace).
pub fn restart_all(snap: &Snapshot, out: &mut Vec<SimCommand>) {
    for source in 0..snap.transport.len() {
        out.push(SimCommand::Transport {
            source,
            command: TransportCommand::Restart,
        });
    }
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

/// Record take start/stop (R), showing where it goes; the last take's outcome.
pub fn record(ui: &mut Ui, snap: &Snapshot, out: &mut Vec<SimCommand>) {
    let take = &snap.take;
    let text = if take.recording.is_some() {
        "Stop recording (R)"
    } else {
        "Record take (R)"
    };
    let button = ui.add_enabled(take.available, egui::Button::new(text));
    if button.clicked() {
        out.extend(record_toggle(snap));
    }
    if !take.available {
        let why = "this simulation was started without its scene file, so it cannot record takes";
        button.on_disabled_hover_text(why);
        ui.colored_label(ui.visuals().warn_fg_color, format!("Recording: {why}"));
        return;
    }
    match &take.recording {
        Some(dir) => {
            ui.colored_label(
                ui.visuals().error_fg_color,
                format!("REC: recording to {dir}"),
            );
        }
        None => {
            ui.label("Recording restarts the scene and records from its start.");
        }
    }
    if let Some(e) = &take.error {
        ui.colored_label(
            ui.visuals().error_fg_color,
            format!("recording stopped: {e}"),
        );
    }
    if let (None, Some(message)) = (&take.recording, &take.message) {
        ui.label(message);
    }
}

/// The command the record button or R issues now: stop while recording, else start.
pub fn record_toggle(snap: &Snapshot) -> Option<SimCommand> {
    let take = &snap.take;
    if take.recording.is_some() {
        Some(SimCommand::RecordStop)
    } else {
        take.available.then_some(SimCommand::RecordStart)
    }
}
