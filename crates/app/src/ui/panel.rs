//! The operator panel: every control of the running simulation, in one scrollable column.

use egui::{CollapsingHeader, Ui};

use super::controls::{self, GraspChoice};
use super::gains_section::GainsSection;
use super::objects_panel::ObjectsPanel;
use super::plots::PlotHistory;
use super::shortcuts::{self, Shortcut};
use super::{body_map, status};
use crate::sim::{Hand, LatencySummary, SimCommand, Snapshot};

/// The operator panel's own state (what the simulation does not hold).
#[derive(Debug, Clone, Default)]
pub struct OperatorPanel {
    /// Character the controls act on.
    pub character: usize,
    /// Gain set file and the last save/load message.
    pub gains: GainsSection,
    /// Grasp choices, left hand then right hand.
    pub grasp: [GraspChoice; 2],
    /// The objects section (selection, add).
    pub objects: ObjectsPanel,
    /// History for the live plots.
    pub plots: PlotHistory,
    /// Whether the help panel is shown.
    pub show_help: bool,
    /// Capture → frame-presented latency, measured by the window around the panel.
    pub presented: LatencySummary,
}

impl OperatorPanel {
    /// Draws the panel for `snap`; returns the commands the operator issued this frame.
    pub fn show(&mut self, ui: &mut Ui, snap: &Snapshot) -> Vec<SimCommand> {
        let mut out = Vec::new();
        self.plots.record(snap);
        ui.heading(format!("kdcap — {}", snap.scene));
        if snap.characters.is_empty() {
            ui.label("The scene has no character.");
        }
        if snap.characters.len() > 1 {
            ui.horizontal(|ui| {
                ui.label("Character:");
                for (i, c) in snap.characters.iter().enumerate() {
                    ui.selectable_value(&mut self.character, i, &c.name);
                }
            });
        }
        let index = self.character.min(snap.characters.len().saturating_sub(1));
        if let Some(character) = snap.characters.get(index) {
            CollapsingHeader::new("Gains")
                .default_open(true)
                .show(ui, |ui| self.gains.show(ui, index, character, &mut out));
            CollapsingHeader::new("Multipliers (kinematic servo, per segment)")
                .default_open(true)
                .show(ui, |ui| body_map::show(ui, index, character, &mut out));
            CollapsingHeader::new("Controller")
                .default_open(true)
                .show(ui, |ui| controls::modes(ui, index, character, &mut out));
            CollapsingHeader::new("Grasp")
                .default_open(true)
                .show(ui, |ui| {
                    controls::grasps(ui, snap, index, &mut self.grasp, &mut out);
                });
        }
        CollapsingHeader::new("Objects")
            .default_open(true)
            .show(ui, |ui| self.objects.show(ui, snap, &mut out));
        self.objects.car_keys(ui.ctx(), snap, &mut out);
        CollapsingHeader::new("Source transport")
            .default_open(true)
            .show(ui, |ui| controls::transport(ui, snap, &mut out));
        CollapsingHeader::new("Take")
            .default_open(true)
            .show(ui, |ui| controls::record(ui, snap, &mut out));
        CollapsingHeader::new("Plots")
            .default_open(true)
            .show(ui, |ui| self.plots.show(ui));
        CollapsingHeader::new("Status")
            .default_open(true)
            .show(ui, |ui| status::show(ui, snap, self.presented));
        CollapsingHeader::new("Keyboard shortcuts (F1)")
            .open(self.show_help.then_some(true))
            .show(ui, shortcuts::help);
        out
    }

    /// Turns this frame's panel-level shortcuts into commands (space, K, G, H, R, Backspace,
    /// F1); returns the rest for the window to handle (F11, F, C).
    pub fn shortcuts(
        &mut self,
        pressed: &[Shortcut],
        snap: &Snapshot,
        out: &mut Vec<SimCommand>,
    ) -> Vec<Shortcut> {
        let mut rest = Vec::new();
        let character = self.character.min(snap.characters.len().saturating_sub(1));
        for &shortcut in pressed {
            match shortcut {
                Shortcut::PlayPause => controls::play_pause_all(snap, out),
                Shortcut::Restart => controls::restart_all(snap, out),
                Shortcut::ToggleKinematic => {
                    if let Some(c) = snap.characters.get(character) {
                        out.push(SimCommand::SetKinematic {
                            character,
                            on: !c.kinematic_on,
                        });
                    }
                }
                Shortcut::GraspLeft | Shortcut::GraspRight => {
                    let (hand, choice) = if shortcut == Shortcut::GraspLeft {
                        (Hand::Left, &self.grasp[0])
                    } else {
                        (Hand::Right, &self.grasp[1])
                    };
                    out.extend(controls::grasp_toggle(snap, character, hand, choice));
                }
                Shortcut::Record => out.extend(controls::record_toggle(snap)),
                Shortcut::ToggleHelp => self.show_help = !self.show_help,
                other => rest.push(other),
            }
        }
        rest
    }
}
