//! The gains section: kp/dp/kq/dq sliders with numeric entry, presets, save/load of gain sets,
//! and the stability advisor beside them: a change that would put a servo past its limit
//! (diverge or go dead) is held and named until the operator applies it anyway.

use std::path::PathBuf;

use egui::Ui;
use kdcap_kd::stability::{ServoMargin, violations};
use kdcap_kd::{GainPreset, Gains};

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
    /// A gain change held back because it would put more servos past their stability limit.
    pub held: Option<(usize, Gains)>,
}

impl Default for GainsSection {
    fn default() -> Self {
        Self {
            file: "gains.ron".to_owned(),
            message: None,
            held: None,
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
            self.propose(index, character, gains, out);
        }
        ui.horizontal_wrapped(|ui| {
            ui.label("Preset:");
            for preset in GainPreset::ALL {
                let active = preset.gains() == character.gains;
                if ui.selectable_label(active, preset.name()).clicked() {
                    self.propose(index, character, preset.gains(), out);
                }
            }
        });
        self.show_advisor(ui, index, character, out);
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
                self.message = Some(self.load(character, out));
            }
        });
        if let Some(message) = &self.message {
            ui.label(message);
        }
    }

    /// Sends `gains` unless they put more servos past their stability limit than the
    /// current gains do; then they are held for the operator to apply or drop.
    fn propose(
        &mut self,
        index: usize,
        character: &CharacterView,
        gains: Gains,
        out: &mut Vec<SimCommand>,
    ) {
        let past = |g: &Gains| violations(&character.stability.margins(g)).count();
        if past(&gains) > past(&character.gains) {
            self.held = Some((index, gains));
        } else {
            self.held = None;
            out.push(SimCommand::gains(&character.name, gains));
        }
    }

    /// The advisor's lines: the held change and what it would break, else the servos past
    /// their limit now, else the closest servo's margin.
    fn show_advisor(
        &mut self,
        ui: &mut Ui,
        index: usize,
        character: &CharacterView,
        out: &mut Vec<SimCommand>,
    ) {
        let name = |m: &ServoMargin| {
            character
                .bodies
                .get(m.segment)
                .map_or("?", |b| b.name.as_str())
                .to_owned()
        };
        let warn = egui::Color32::from_rgb(230, 120, 60);
        let held = self.held.filter(|(i, _)| *i == index);
        let gains = held.map_or(character.gains, |(_, g)| g);
        let margins = character.stability.margins(&gains);
        let past: Vec<&ServoMargin> = violations(&margins).collect();
        if held.is_some() {
            ui.colored_label(
                warn,
                format!(
                    "Held: kp {} dp {} kq {} dq {} would put {} servos past their stability limit:",
                    gains.kp,
                    gains.dp,
                    gains.kq,
                    gains.dq,
                    past.len()
                ),
            );
        }
        for m in past.iter().take(6) {
            ui.colored_label(warn, format!("{}: {m}", name(m)));
        }
        if past.len() > 6 {
            ui.colored_label(warn, format!("and {} more", past.len() - 6));
        }
        if held.is_some() {
            ui.horizontal(|ui| {
                if ui.button("Apply anyway").clicked() {
                    out.push(SimCommand::gains(&character.name, gains));
                    self.held = None;
                }
                if ui.button("Keep the current gains").clicked() {
                    self.held = None;
                }
            });
        } else if past.is_empty() {
            let closest = margins
                .iter()
                .min_by(|a, b| a.margin().total_cmp(&b.margin()));
            let text = closest.map_or_else(
                || "Stability: every servo is off".to_owned(),
                |m| {
                    format!(
                        "Stability ({} form): every servo within its limit; closest {} {} at {:.0} % margin",
                        m.limit.form(),
                        name(m),
                        m.servo.name(),
                        100.0 * m.margin()
                    )
                },
            );
            ui.weak(text);
        }
    }

    fn load(&self, character: &CharacterView, out: &mut Vec<SimCommand>) -> String {
        let path = PathBuf::from(&self.file);
        match GainSet::load(&path) {
            Ok(set) => {
                out.push(SimCommand::gains(&character.name, set.gains));
                let mut matched = 0;
                for (name, value) in &set.multipliers {
                    if character.bodies.iter().any(|b| &b.name == name) {
                        out.push(SimCommand::multiplier(&character.name, name, *value));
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
