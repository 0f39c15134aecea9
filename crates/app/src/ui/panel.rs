//! The operator panel: every control of the running simulation, in tabs of a few sections
//! each (the toolbar above it holds transport and REC).

use egui::{CollapsingHeader, Ui};

use super::controls::{self, GraspChoice};
use super::gains_section::GainsSection;
use super::objects_panel::ObjectsPanel;
use super::tune_section::TuneSection;

use super::shortcuts::{self, Shortcut};
use super::{body_map, status};
use kdcap_physics::Side;

use kdcap_scene::Command;

use crate::sim::{LatencySummary, SharedPlots, SimCommand, Snapshot};

/// The panel's tabs: each holds a few sections that fit the window, so every control is one
/// click away.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PanelTab {
    /// Gains, controller modes and the per-segment multipliers.
    #[default]
    Controller,
    /// The hands' grasps.
    Grasp,
    /// The scene's objects.
    Objects,
    /// Source transport and takes.
    Transport,
    /// Live plots.
    Plots,
    /// Pipeline health and the keyboard shortcuts.
    Status,
}

impl PanelTab {
    /// Every tab, in the tab bar's order.
    pub const ALL: [Self; 6] = [
        Self::Controller,
        Self::Grasp,
        Self::Objects,
        Self::Transport,
        Self::Plots,
        Self::Status,
    ];

    /// The tab's label.
    pub fn title(self) -> &'static str {
        match self {
            Self::Controller => "Controller",
            Self::Grasp => "Grasp",
            Self::Objects => "Objects",
            Self::Transport => "Transport + take",
            Self::Plots => "Plots",
            Self::Status => "Status + keys",
        }
    }
}

/// The operator panel's own state (what the simulation does not hold).
#[derive(Debug, Default)]
pub struct OperatorPanel {
    /// Character the controls act on.
    pub character: usize,
    /// The tab shown.
    pub tab: PanelTab,
    /// Gain set file and the last save/load message.
    pub gains: GainsSection,
    /// The background gain search and its result.
    pub tune: TuneSection,
    /// Grasp choices, left hand then right hand.
    pub grasp: [GraspChoice; 2],
    /// The reactions section and its push tool.
    pub reactions: super::reactions_section::PushTool,
    /// The objects section (selection, add).
    pub objects: ObjectsPanel,
    /// The live plots' history (the simulation's: [`crate::sim::SimHandle::plots`]).
    pub plots: SharedPlots,
    /// Capture → frame-presented latency, measured by the window around the panel.
    pub presented: LatencySummary,
}

impl OperatorPanel {
    /// Draws the panel for `snap`: the character choice and the tab bar, then the tab's
    /// sections (scrolling if the window is small); returns the commands the operator issued
    /// this frame.
    pub fn show(&mut self, ui: &mut Ui, snap: &Snapshot) -> Vec<SimCommand> {
        let mut out = Vec::new();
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
        ui.horizontal_wrapped(|ui| {
            for tab in PanelTab::ALL {
                ui.selectable_value(&mut self.tab, tab, tab.title());
            }
        });
        ui.separator();
        let index = self.character.min(snap.characters.len().saturating_sub(1));
        let character = snap.characters.get(index);
        egui::ScrollArea::vertical().show(ui, |ui| match self.tab {
            PanelTab::Controller => {
                if let Some(character) = character {
                    CollapsingHeader::new("Gains")
                        .default_open(true)
                        .show(ui, |ui| self.gains.show(ui, index, character, &mut out));
                    CollapsingHeader::new("Tune (search the gains for a goal)")
                        .default_open(false)
                        .show(ui, |ui| self.tune.show(ui, index, character, &mut out));
                    CollapsingHeader::new("Modes (kinematic forces, damping, servo)")
                        .default_open(true)
                        .show(ui, |ui| controls::modes(ui, character, &mut out));
                    CollapsingHeader::new("Multipliers (kinematic servo, per segment)")
                        .default_open(true)
                        .show(ui, |ui| body_map::show(ui, character, &mut out));
                    CollapsingHeader::new("Reactions and push")
                        .default_open(true)
                        .show(ui, |ui| self.reactions.show(ui, character, &mut out));
                }
            }
            PanelTab::Grasp => {
                if character.is_some() {
                    controls::grasps(ui, snap, index, &mut self.grasp, &mut out);
                }
            }
            PanelTab::Objects => self.objects.show(ui, snap, &mut out),
            PanelTab::Transport => {
                ui.heading("Source transport");
                controls::transport(ui, snap, &mut out);
                ui.separator();
                ui.heading("Take");
                controls::record(ui, snap, &mut out);
            }
            PanelTab::Plots => super::plots::show(ui, &self.plots),
            PanelTab::Status => {
                status::show(ui, snap, self.presented);
                ui.separator();
                ui.heading("Keyboard shortcuts (F1)");
                shortcuts::help(ui);
            }
        });
        self.objects.car_keys(ui.ctx(), snap, &mut out);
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
                        let on = Command::Kinematic(!c.kinematic_on);
                        out.push(SimCommand::scene(&c.name, on));
                    }
                }
                Shortcut::GraspLeft | Shortcut::GraspRight => {
                    let (hand, choice) = if shortcut == Shortcut::GraspLeft {
                        (Side::Left, &self.grasp[0])
                    } else {
                        (Side::Right, &self.grasp[1])
                    };
                    out.extend(controls::grasp_toggle(snap, character, hand, choice));
                }
                Shortcut::Record => out.extend(controls::record_toggle(snap)),
                Shortcut::ToggleHelp => {
                    self.tab = if self.tab == PanelTab::Status {
                        PanelTab::Controller
                    } else {
                        PanelTab::Status
                    };
                }
                other => rest.push(other),
            }
        }
        rest
    }
}
