//! The gains section: kp/dp/kq/dq sliders with numeric entry, presets, save/load of gain sets.

use std::path::PathBuf;

use egui::Ui;
use kdcap_kd::GainPreset;

use super::gain_file::GainSet;
use crate::sim::{CharacterView, SimCommand};

/// Upper ends of the sliders (numeric entry goes beyond them).
const SLIDER_MAX: [f32; 4] = [1200.0, 150.0, 1500.0, 30.0];

/// State of the gains section that lives in the UI (the gains themselves live in the simulation).
#[derive(Debug, Clone)]
pub struct GainsSection {
    /// The gain-set file typed by the operator.
    pub file: String,
    /// The outcome of the last save/load.
    pub message: Option<String>,
}

impl Default for GainsSection {
    fn default() -> Self {
        Self {
            file: "gains.ron".to_owned(),
            message: None,
        }
    }
}

impl GainsSection {
    /// Shows the section for `character` (index `index`), pushing edits to `out`.
    pub fn show(
        &mut self,
        ui: &mut Ui,
        index: usize,
        character: &CharacterView,
        out: &mut Vec<SimCommand>,
    ) {
        let mut gains = character.gains;
        let mut changed = false;
        ui.spacing_mut().slider_width = 280.0;
        {
            let fields: [(&str, &mut f32); 4] = [
                ("kp", &mut gains.kp),
                ("dp", &mut gains.dp),
                ("kq", &mut gains.kq),
                ("dq", &mut gains.dq),
            ];
            for ((name, value), max) in fields.into_iter().zip(SLIDER_MAX) {
                let slider = egui::Slider::new(value, 0.0..=max)
                    .text(name)
                    .clamping(egui::SliderClamping::Never);
                changed |= ui.add(slider).changed();
            }
        }
        if changed && gains.validate().is_ok() {
            out.push(SimCommand::SetGains {
                character: index,
                gains,
            });
        }
        ui.horizontal_wrapped(|ui| {
            ui.label("Preset:");
            for preset in GainPreset::ALL {
                let active = preset.gains() == character.gains;
                if ui.selectable_label(active, preset.name()).clicked() {
                    out.push(SimCommand::SetGains {
                        character: index,
                        gains: preset.gains(),
                    });
                }
            }
        });
        ui.horizontal(|ui| {
            let label = ui.label("Gain set file:");
            ui.text_edit_singleline(&mut self.file)
                .labelled_by(label.id);
            if ui.button("Save").clicked() {
                let path = PathBuf::from(&self.file);
                self.message = Some(match GainSet::of(character).save(&path) {
                    Ok(()) => format!("saved {}", path.display()),
                    Err(e) => e.to_string(),
                });
            }
            if ui.button("Load").clicked() {
                self.message = Some(self.load(index, character, out));
            }
        });
        if let Some(message) = &self.message {
            ui.label(message);
        }
    }

    fn load(&self, index: usize, character: &CharacterView, out: &mut Vec<SimCommand>) -> String {
        let path = PathBuf::from(&self.file);
        match GainSet::load(&path) {
            Ok(set) => {
                out.push(SimCommand::SetGains {
                    character: index,
                    gains: set.gains,
                });
                let mut matched = 0;
                for (name, value) in &set.multipliers {
                    if let Some(body) = character.bodies.iter().position(|b| &b.name == name) {
                        out.push(SimCommand::SetMultiplier {
                            character: index,
                            body,
                            value: *value,
                        });
                        matched += 1;
                    }
                }
                format!(
                    "loaded {} ({matched} of {} multipliers matched a segment)",
                    path.display(),
                    set.multipliers.len()
                )
            }
            Err(e) => e.to_string(),
        }
    }
}
