//! The per-segment multiplier table, laid out on a body map: head on top, arms either side of
//! the torso, legs below.

use egui::Ui;

use kdcap_scene::Command;

use crate::sim::{BodyView, CharacterView, SimCommand};

/// A region of the body map.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BodyRegion {
    /// Head and neck.
    Head,
    /// Pelvis, abdomen, chest.
    Torso,
    /// The character's right arm.
    RightArm,
    /// The character's left arm.
    LeftArm,
    /// The character's right leg.
    RightLeg,
    /// The character's left leg.
    LeftLeg,
}

impl BodyRegion {
    /// The region a segment belongs to, from its name (`l_thigh`, `RightForeArm`, `head`, …).
    pub fn of(name: &str) -> Self {
        let n = name.to_ascii_lowercase();
        let left = n.starts_with('l') && !n.starts_with("low")
            || n.contains("left")
            || n.starts_with("l_");
        let has = |parts: &[&str]| parts.iter().any(|p| n.contains(p));
        if has(&["head", "neck"]) {
            Self::Head
        } else if has(&[
            "arm", "hand", "shoulder", "clavicle", "wrist", "elbow", "finger", "humerus", "radius",
        ]) {
            if left { Self::LeftArm } else { Self::RightArm }
        } else if has(&[
            "thigh", "shin", "foot", "toe", "leg", "knee", "ankle", "femur", "tibia",
        ]) {
            if left { Self::LeftLeg } else { Self::RightLeg }
        } else {
            Self::Torso
        }
    }

    /// Heading shown above the region's cell.
    pub fn title(self) -> &'static str {
        match self {
            Self::Head => "Head",
            Self::Torso => "Torso",
            Self::RightArm => "Right arm",
            Self::LeftArm => "Left arm",
            Self::RightLeg => "Right leg",
            Self::LeftLeg => "Left leg",
        }
    }
}

/// The body map's rows: each a list of regions side by side (as seen facing the character).
const LAYOUT: [&[BodyRegion]; 3] = [
    &[BodyRegion::Head],
    &[BodyRegion::RightArm, BodyRegion::Torso, BodyRegion::LeftArm],
    &[BodyRegion::RightLeg, BodyRegion::LeftLeg],
];

/// Shows the multiplier of every segment of `character`, grouped on the body map; edits are
/// pushed to `out`. Each entry is labelled with the segment's name.
pub fn show(ui: &mut Ui, character: &CharacterView, out: &mut Vec<SimCommand>) {
    if ui
        .button("Paper defaults (feet 125, lower legs 25, upper legs 5, others 1)")
        .clicked()
    {
        out.push(SimCommand::scene(
            &character.name,
            Command::PaperMultipliers,
        ));
    }
    for row in LAYOUT {
        ui.horizontal_top(|ui| {
            for &region in row {
                ui.group(|ui| {
                    ui.vertical(|ui| {
                        ui.strong(region.title());
                        region_entries(ui, &character.name, region, &character.bodies, out);
                    });
                });
            }
        });
    }
}

fn region_entries(
    ui: &mut Ui,
    character: &str,
    region: BodyRegion,
    bodies: &[BodyView],
    out: &mut Vec<SimCommand>,
) {
    for view in bodies {
        if BodyRegion::of(&view.name) != region {
            continue;
        }
        ui.horizontal(|ui| {
            let label = ui.label(&view.name);
            let mut value = view.multiplier;
            let response = ui
                .add(
                    egui::DragValue::new(&mut value)
                        .range(0.0..=1000.0)
                        .speed(0.5)
                        .suffix("×"),
                )
                .labelled_by(label.id);
            if response.changed() && value.is_finite() {
                out.push(SimCommand::multiplier(character, &view.name, value));
            }
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segments_land_in_their_region() {
        let cases = [
            ("head", BodyRegion::Head),
            ("neck", BodyRegion::Head),
            ("pelvis", BodyRegion::Torso),
            ("lower_back", BodyRegion::Torso),
            ("chest", BodyRegion::Torso),
            ("l_thigh", BodyRegion::LeftLeg),
            ("r_shin", BodyRegion::RightLeg),
            ("LeftFoot", BodyRegion::LeftLeg),
            ("rfoot", BodyRegion::RightLeg),
            ("lhumerus", BodyRegion::LeftArm),
            ("l_upper_arm", BodyRegion::LeftArm),
            ("RightHand", BodyRegion::RightArm),
            ("r_forearm", BodyRegion::RightArm),
        ];
        for (name, region) in cases {
            assert_eq!(BodyRegion::of(name), region, "{name}");
        }
    }
}
