//! The scene's simulation world behind the GUI: [`SimWorld`] for `kdcap_scene::World`, with
//! each character's live source put behind a transport.

use std::sync::{Arc, Mutex, PoisonError};
use std::time::Instant;

use kdcap_kd::{ClassMultipliers, LimbClass, Multipliers, limb_class};
use kdcap_mocap::{LiveSource, Sample, Skeleton};
use kdcap_scene::{Command, TimedCommand, World};

use super::command::SimCommand;
use super::snapshot::Snapshot;
use super::thread::{SimWorld, StepTiming};
use super::transport::{TransportSource, TransportState};
use super::world_view::fill_world_view;

/// Why the record controls are off in this build.
pub const RECORD_UNAVAILABLE: &str =
    "takes are not in this build yet (they come with the scenes and takes crate)";

/// A scene world run by the GUI.
pub struct SceneSim {
    world: World,
    scene_name: String,
    transports: Vec<Arc<Mutex<TransportState>>>,
    classes: Vec<Vec<LimbClass>>,
    timing: StepTiming,
    nan_scratch: Vec<bool>,
}

impl std::fmt::Debug for SceneSim {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SceneSim")
            .field("scene", &self.scene_name)
            .finish_non_exhaustive()
    }
}

/// Stands in for a source for the instant it is being moved behind its transport.
struct Detached(Skeleton);

impl LiveSource for Detached {
    fn name(&self) -> &'static str {
        "detached"
    }
    fn skeleton(&self) -> &Skeleton {
        &self.0
    }
    fn poll(&mut self, _now_s: f64, _out: &mut Vec<Sample>) {}
}

impl SceneSim {
    /// Wraps `world` (built from the scene called `scene_name`): every character's source goes
    /// behind a transport that starts playing and looping at speed 1.
    pub fn new(mut world: World, scene_name: &str) -> Self {
        let duration = world.longest_source_s();
        let mut transports = Vec::new();
        let mut classes = Vec::new();
        for c in &mut world.characters {
            let state = Arc::new(Mutex::new(TransportState::new(c.source_name(), duration)));
            let detached = Box::new(Detached(Skeleton { joints: Vec::new() }));
            let inner = c.replace_source(detached);
            c.replace_source(Box::new(TransportSource::new(inner, Arc::clone(&state))));
            transports.push(state);
            classes.push(
                c.character
                    .spec()
                    .segments
                    .iter()
                    .map(|s| limb_class(s.kind))
                    .collect(),
            );
        }
        Self {
            world,
            scene_name: scene_name.to_owned(),
            transports,
            classes,
            timing: StepTiming::default(),
            nan_scratch: Vec::new(),
        }
    }

    /// The world (tests read the controller's settings from it).
    pub fn world(&self) -> &World {
        &self.world
    }

    fn character_mut(&mut self, index: usize) -> Result<&mut kdcap_scene::DrivenCharacter, String> {
        let count = self.world.characters.len();
        self.world
            .characters
            .get_mut(index)
            .ok_or_else(|| format!("character {index} does not exist (the scene has {count})"))
    }
}

impl SceneSim {
    /// Applies a scene command to character `index` now, through the scene's own command
    /// path (as `kdcap run --commands` does); the error says why it was refused.
    fn scene_command(&mut self, index: usize, command: Command) -> Result<(), String> {
        let character = self.character_mut(index)?.name.clone();
        let command = TimedCommand {
            at_s: self.world.time_s(),
            character,
            command,
        };
        self.world.try_command(&command)
    }
}

impl SimWorld for SceneSim {
    fn dt_s(&self) -> f64 {
        self.world.dt_s()
    }

    fn sim_time_s(&self) -> f64 {
        self.world.time_s()
    }

    fn step(&mut self, _session_now_s: f64) -> StepTiming {
        let start = Instant::now();
        let (controller_s, physics_s) = self
            .world
            .step_timed(&mut self.nan_scratch, &mut || start.elapsed().as_secs_f64());
        self.timing = StepTiming {
            controller_us: controller_s * 1e6,
            physics_us: physics_s * 1e6,
        };
        self.timing
    }

    fn apply(&mut self, command: &SimCommand) -> Result<(), String> {
        match *command {
            SimCommand::SetGains { character, gains } => {
                gains.validate().map_err(|e| e.to_string())?;
                self.character_mut(character)?.controller.gains = gains;
            }
            SimCommand::SetMultiplier {
                character,
                body,
                value,
            } => {
                self.character_mut(character)?
                    .controller
                    .multipliers
                    .set(body, value)
                    .map_err(|e| e.to_string())?;
            }
            SimCommand::ResetMultipliers { character } => {
                let classes = self.classes.get(character).cloned().unwrap_or_default();
                let controller = &mut self.character_mut(character)?.controller;
                let scope = controller.multipliers.scope;
                controller.multipliers = Multipliers::from_classes(
                    &classes,
                    &ClassMultipliers {
                        scope,
                        ..ClassMultipliers::default()
                    },
                );
            }
            SimCommand::SetKinematic { character, on } => {
                self.character_mut(character)?
                    .controller
                    .blend
                    .set_kinematic_enabled(on);
            }
            SimCommand::SetDamping { character, mode } => {
                self.character_mut(character)?.controller.damping = mode;
            }
            SimCommand::SetServo { character, mode } => {
                self.character_mut(character)?.controller.servo = mode;
            }
            SimCommand::Transport { source, command } => {
                let state = self.transports.get(source).ok_or_else(|| {
                    format!(
                        "source {source} does not exist (the scene has {})",
                        self.transports.len()
                    )
                })?;
                state
                    .lock()
                    .unwrap_or_else(PoisonError::into_inner)
                    .apply(command)?;
            }
            SimCommand::GraspStart {
                character,
                hand,
                kind,
                ref target,
            } => {
                let command = Command::Grasp {
                    hand: hand.side(),
                    target: target.clone(),
                    mode: kind.mode(),
                };
                self.scene_command(character, command)?;
            }
            SimCommand::GraspStop { character, hand } => {
                self.scene_command(character, Command::Release { hand: hand.side() })?;
            }
            SimCommand::Object(ref object) => {
                self.world.try_command(&TimedCommand {
                    at_s: self.world.time_s(),
                    character: String::new(),
                    command: Command::Object(object.clone()),
                })?;
            }
        }
        Ok(())
    }

    fn fill_snapshot(&self, out: &mut Snapshot) {
        out.scene.clone_from(&self.scene_name);
        out.record_unavailable = Some(RECORD_UNAVAILABLE.to_owned());
        fill_world_view(&self.world, out);
        out.transport.clear();
        let mut newest: Option<f64> = None;
        for state in &self.transports {
            let state = state.lock().unwrap_or_else(PoisonError::into_inner);
            out.transport.push(state.view());
            if let Some(t) = state.newest_capture_sim_s() {
                newest = Some(newest.map_or(t, |n: f64| n.max(t)));
            }
        }
        out.newest_capture_s = newest;
    }
}
