//! The operator's reactions section: the character's reactions on or off (contact-driven
//! blending, support-aware multipliers, honest support) and the push tool (a segment, a
//! direction, a force and a duration; the button or P pushes), and the arrows of the pushes
//! acting, drawn in the 3D views.

use egui::{Key, Ui};
use glam::Vec3;
use kdcap_render::{Color, DepthMode, DrawList};

use kdcap_scene::Command;

use crate::sim::{CharacterView, SimCommand};

/// Length of a push arrow per newton, metres (200 N: 0.5 m).
const PUSH_ARROW_M_PER_N: f32 = 0.0025;

/// Longest push arrow, metres.
const PUSH_ARROW_MAX_M: f32 = 0.8;

/// Where a push points, in world axes (the performer starts facing +Z, its left is +X).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PushDirection {
    /// From behind, along +Z.
    #[default]
    Forward,
    /// From the front, along −Z.
    Backward,
    /// From the right, along +X (the performer's left).
    Left,
    /// From the left, along −X.
    Right,
}

impl PushDirection {
    const ALL: [Self; 4] = [Self::Forward, Self::Backward, Self::Left, Self::Right];

    fn axis(self) -> Vec3 {
        match self {
            Self::Forward => Vec3::Z,
            Self::Backward => Vec3::NEG_Z,
            Self::Left => Vec3::X,
            Self::Right => Vec3::NEG_X,
        }
    }

    fn label(self) -> &'static str {
        match self {
            Self::Forward => "forward (+Z)",
            Self::Backward => "backward (−Z)",
            Self::Left => "to its left (+X)",
            Self::Right => "to its right (−X)",
        }
    }
}

/// The push tool's settings (the operator's, not the simulation's).
#[derive(Debug, Clone, PartialEq)]
pub struct PushTool {
    /// The segment kind's name pushed.
    pub segment: String,
    /// Which way.
    pub direction: PushDirection,
    /// How hard, newtons.
    pub force_n: f32,
    /// How long, seconds.
    pub seconds: f64,
}

impl Default for PushTool {
    fn default() -> Self {
        Self {
            segment: "chest".to_owned(),
            direction: PushDirection::Forward,
            force_n: 200.0,
            seconds: 0.1,
        }
    }
}

impl PushTool {
    /// The push command these settings make for the character called `character`.
    pub fn command(&self, character: &str) -> SimCommand {
        let push = Command::Push {
            segment: self.segment.clone(),
            force_n: self.direction.axis() * self.force_n,
            seconds: self.seconds,
        };
        SimCommand::scene(character, push)
    }

    /// Draws the section for `character`; pushes commands to `out`. P pushes
    /// (unless a text field has the keyboard).
    pub fn show(&mut self, ui: &mut Ui, character: &CharacterView, out: &mut Vec<SimCommand>) {
        let mut r = character.reactions;
        ui.checkbox(&mut r.impact_blend, "Impact blending")
            .on_hover_text("a strike from an object or a push softens the struck limb's kinematic servo, which eases back");
        ui.checkbox(&mut r.support_aware, "Support-aware multipliers")
            .on_hover_text("the high kinematic multipliers follow the segments bearing support");
        ui.checkbox(&mut r.honest_support, "Honest support")
            .on_hover_text("the kinematic servos lift no more than the support could: held up by nothing, the character falls");
        if r != character.reactions {
            let reactions = Command::Reactions {
                impact_blend: Some(r.impact_blend),
                support_aware: Some(r.support_aware),
                honest_support: Some(r.honest_support),
            };
            out.push(SimCommand::scene(&character.name, reactions));
        }
        ui.separator();
        ui.horizontal(|ui| {
            let label = ui.label("Push");
            egui::ComboBox::from_id_salt("push_segment")
                .selected_text(&self.segment)
                .show_ui(ui, |ui| {
                    for body in &character.bodies {
                        ui.selectable_value(&mut self.segment, body.name.clone(), &body.name);
                    }
                })
                .response
                .labelled_by(label.id);
            let towards = ui.label("towards");
            egui::ComboBox::from_id_salt("push_direction")
                .selected_text(self.direction.label())
                .show_ui(ui, |ui| {
                    for d in PushDirection::ALL {
                        ui.selectable_value(&mut self.direction, d, d.label());
                    }
                })
                .response
                .labelled_by(towards.id);
        });
        ui.horizontal(|ui| {
            ui.add(
                egui::DragValue::new(&mut self.force_n)
                    .range(0.0..=2000.0)
                    .suffix(" N"),
            );
            ui.add(
                egui::DragValue::new(&mut self.seconds)
                    .range(0.01..=2.0)
                    .speed(0.01)
                    .suffix(" s"),
            );
            let key = !ui.ctx().egui_wants_keyboard_input() && ui.input(|i| i.key_pressed(Key::P));
            if ui.button("Push (P)").clicked() || key {
                out.push(self.command(&character.name));
            }
        });
    }
}

/// The arrows of the pushes acting on `c`: each ends at the pushed segment's centre of mass,
/// pointing the way it pushes, its length growing with the force.
pub fn push_arrows(c: &CharacterView, out: &mut DrawList) {
    for p in &c.pushes {
        let arrow = (p.force_n * PUSH_ARROW_M_PER_N).clamp_length_max(PUSH_ARROW_MAX_M);
        if arrow.length_squared() > 1e-8 {
            out.push_arrow(
                p.point - arrow,
                p.point,
                // Magenta-red: apart from the characters' orange and the contacts' cyan.
                Color::linear(0.95, 0.05, 0.35),
                6.0,
                DepthMode::OnTop,
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::PushView;

    #[test]
    fn the_default_push_is_the_papers_test_push() {
        let command = PushTool::default().command("actor");
        assert_eq!(
            command,
            SimCommand::scene(
                "actor",
                Command::Push {
                    segment: "chest".to_owned(),
                    force_n: Vec3::new(0.0, 0.0, 200.0),
                    seconds: 0.1,
                }
            )
        );
    }

    #[test]
    fn a_push_draws_an_arrow_ending_at_the_segment() {
        let mut list = DrawList::default();
        let c = CharacterView {
            pushes: vec![PushView {
                point: Vec3::new(0.0, 1.3, 0.0),
                force_n: Vec3::Z * 200.0,
            }],
            ..CharacterView::default()
        };
        push_arrows(&c, &mut list);
        assert_eq!(list.arrows.len(), 1);
        assert_eq!(list.arrows[0].end, Vec3::new(0.0, 1.3, 0.0));
    }
}
