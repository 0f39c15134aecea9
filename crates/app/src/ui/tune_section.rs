//! The Tune section: searches the current character's gains for a goal file in the background
//! (the live simulation keeps running), from the gains it runs with now, and offers the result
//! to apply or discard.

use std::sync::{Arc, Mutex, PoisonError};
use std::thread::JoinHandle;

use egui::Ui;
use kdcap_kd::{ClassMultipliers, LimbClass};
use kdcap_scene::tune::{Evaluator, Goal, NelderMead, TuneReport, tune};
use kdcap_scene::{GainOverrides, RunOptions, Scene};

use crate::sim::{CharacterView, SimCommand};

/// The scene and run options the GUI was opened with: what a tuning run replays.
#[derive(Debug, Clone)]
pub struct TuneContext {
    /// The scene as loaded.
    pub scene: Scene,
    /// Its run options (clip and source overrides, dt, servo form).
    pub options: RunOptions,
}

/// A search running on its own thread.
struct TuneJob {
    character: usize,
    progress: Arc<Mutex<String>>,
    handle: JoinHandle<Result<TuneReport, String>>,
}

/// The Tune section's state.
pub struct TuneSection {
    /// What a search replays; `None` (a remote view) disables the section.
    pub context: Option<Arc<TuneContext>>,
    /// The goal file typed by the operator.
    pub goal_file: String,
    /// The most candidates a search evaluates.
    pub budget: u32,
    job: Option<TuneJob>,
    result: Option<(usize, TuneReport)>,
    message: Option<String>,
}

impl Default for TuneSection {
    fn default() -> Self {
        Self {
            context: None,
            goal_file: "scenes/goals/push.ron".to_owned(),
            budget: 30,
            job: None,
            result: None,
            message: None,
        }
    }
}

impl std::fmt::Debug for TuneSection {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("TuneSection")
            .field("goal_file", &self.goal_file)
            .field("budget", &self.budget)
            .field("running", &self.job.is_some())
            .finish_non_exhaustive()
    }
}

/// The class multipliers a character runs with now: each class's first body's multiplier.
fn class_multipliers(character: &CharacterView, scope: ClassMultipliers) -> ClassMultipliers {
    let of = |class: LimbClass, fallback: f32| {
        character
            .bodies
            .iter()
            .find(|b| b.class == class)
            .map_or(fallback, |b| b.multiplier)
    };
    ClassMultipliers {
        feet: of(LimbClass::Foot, scope.feet),
        lower_legs: of(LimbClass::LowerLeg, scope.lower_legs),
        upper_legs: of(LimbClass::UpperLeg, scope.upper_legs),
        others: of(LimbClass::Other, scope.others),
        scope: scope.scope,
    }
}

impl TuneSection {
    /// Whether a search is running (the window keeps repainting to show its progress).
    pub fn running(&self) -> bool {
        self.job.is_some()
    }

    /// Shows the section for `character` (index `index`); applying a result pushes to `out`.
    pub fn show(
        &mut self,
        ui: &mut Ui,
        index: usize,
        character: &CharacterView,
        out: &mut Vec<SimCommand>,
    ) {
        self.collect();
        ui.horizontal(|ui| {
            let label = ui.label("Goal file:");
            ui.text_edit_singleline(&mut self.goal_file)
                .labelled_by(label.id);
        });
        ui.horizontal(|ui| {
            ui.add(egui::Slider::new(&mut self.budget, 3..=200).text("candidates"));
            let why_not = if self.context.is_none() {
                Some("tuning replays the scene: not on a remote view")
            } else if self.job.is_some() {
                Some("a search is running")
            } else {
                None
            };
            let button = ui.add_enabled(why_not.is_none(), egui::Button::new("Tune"));
            let button = match why_not {
                Some(why) => button.on_disabled_hover_text(why),
                None => button,
            };
            if button.clicked() {
                self.message = self.start(index, character).err();
            }
        });
        if let Some(job) = &self.job {
            let text = job
                .progress
                .lock()
                .unwrap_or_else(PoisonError::into_inner)
                .clone();
            ui.label(format!("Tuning: {text}"));
            ui.ctx()
                .request_repaint_after(std::time::Duration::from_millis(200));
        }
        if let Some(message) = &self.message {
            ui.label(message);
        }
        self.show_result(ui, index, character, out);
    }

    /// Starts a search for character `index` from the gains it runs with now.
    fn start(&mut self, index: usize, character: &CharacterView) -> Result<(), String> {
        let Some(context) = self.context.clone() else {
            return Err("no scene to tune on".to_owned());
        };
        if context.options.has_live_source(&context.scene) {
            return Err("tuning replays the performance: not on a live source".to_owned());
        }
        let goal = Goal::load(std::path::Path::new(&self.goal_file)).map_err(|e| e.to_string())?;
        let mut scene = context.scene.clone();
        let Some(spec) = scene.characters.get_mut(index) else {
            return Err(format!("the scene has no character {index}"));
        };
        let g = character.gains;
        spec.gains = GainOverrides {
            kp: Some(g.kp),
            dp: Some(g.dp),
            kq: Some(g.kq),
            dq: Some(g.dq),
        };
        spec.multipliers = class_multipliers(character, spec.multipliers);
        let options = RunOptions {
            preset: None,
            set: None,
            ..context.options.clone()
        };
        let name = character.name.clone();
        let progress = Arc::new(Mutex::new("starting".to_owned()));
        let shared = Arc::clone(&progress);
        let search = NelderMead {
            budget: self.budget as usize,
            ..NelderMead::default()
        };
        // One thread: the live simulation keeps the other core.
        let handle = std::thread::Builder::new()
            .name("kdcap-tune".to_owned())
            .spawn(move || {
                let evaluator = Evaluator::new(&scene, &options, Some(&name), &goal, 1)
                    .map_err(|e| e.to_string())?;
                tune(&evaluator, &goal, &search, |p| {
                    let best = p.best;
                    let state = if best.feasible() {
                        "meets the goal"
                    } else {
                        "breaks the goal"
                    };
                    *shared.lock().unwrap_or_else(PoisonError::into_inner) = format!(
                        "{}/{}: best tracking {:.2} cm, {state}",
                        p.evaluated,
                        p.budget,
                        100.0 * best.measures.tracking_rms_m
                    );
                })
                .map_err(|e| e.to_string())
            })
            .map_err(|e| format!("starting the search: {e}"))?;
        self.result = None;
        self.job = Some(TuneJob {
            character: index,
            progress,
            handle,
        });
        Ok(())
    }

    /// Takes a finished search's result.
    fn collect(&mut self) {
        if !self.job.as_ref().is_some_and(|j| j.handle.is_finished()) {
            return;
        }
        let Some(job) = self.job.take() else { return };
        match job.handle.join() {
            Ok(Ok(report)) => self.result = Some((job.character, report)),
            Ok(Err(e)) => self.message = Some(e),
            Err(_) => self.message = Some("the search failed (its thread panicked)".to_owned()),
        }
    }

    /// The finished search's result for character `shown` (the one on screen), with Apply
    /// and Discard.
    fn show_result(
        &mut self,
        ui: &mut Ui,
        shown: usize,
        character: &CharacterView,
        out: &mut Vec<SimCommand>,
    ) {
        let Some((index, report)) = &self.result else {
            return;
        };
        if *index != shown {
            ui.label("A result for another character waits: choose it to apply or discard.");
            return;
        }
        let best = &report.best;
        let (g, m) = (best.candidate.gains, best.candidate.multipliers);
        ui.label(format!(
            "Result ({} candidates, {:.0} s): tracking {:.2} cm (from {:.2} cm); kp {:.1} dp {:.2} kq {:.1} dq {:.2}, multipliers {:.1}/{:.2}/{:.2}/{:.3}",
            report.candidates.len(),
            report.wall_seconds,
            100.0 * best.measures.tracking_rms_m,
            100.0 * report.start.measures.tracking_rms_m,
            g.kp, g.dp, g.kq, g.dq, m.feet, m.lower_legs, m.upper_legs, m.others,
        ));
        if !best.feasible() {
            ui.label(format!(
                "It breaks the goal: {}",
                best.violations.join("; ")
            ));
        }
        let mut done = false;
        ui.horizontal(|ui| {
            if ui.button("Apply").clicked() {
                out.push(SimCommand::gains(&character.name, g));
                for view in &character.bodies {
                    out.push(SimCommand::multiplier(
                        &character.name,
                        &view.name,
                        m.of(view.class),
                    ));
                }
                done = true;
            }
            if ui.button("Discard").clicked() {
                done = true;
            }
        });
        if done {
            self.result = None;
        }
    }
}
