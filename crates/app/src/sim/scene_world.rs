//! The scene's simulation world behind the GUI: [`SimWorld`] for `kdcap_scene::World`, with
//! each character's live source put behind a transport.

use std::path::Path;
use std::sync::{Arc, Mutex, PoisonError};
use std::time::Instant;

use kdcap_mocap::{LiveSource, SampleBuffer, Skeleton};
use kdcap_scene::{Command, CommandList, StepTiming, TimedCommand, World};

use super::command::SimCommand;
use super::skins::SkinSet;
use super::snapshot::Snapshot;
use super::take_session::{ActiveTake, TakeConfig};
use super::thread::SimWorld;
use super::transport::{TransportSource, TransportState};
use super::world_view::fill_world_view;

/// A scene world run by the GUI.
pub struct SceneSim {
    world: World,
    scene_name: String,
    transports: Vec<Arc<Mutex<TransportState>>>,
    skins: SkinSet,
    timing: StepTiming,
    takes: Option<TakeConfig>,
    take: Option<ActiveTake>,
    /// What the last take did (where it went, or why it failed).
    take_message: Option<String>,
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
    fn poll(&mut self, _now_s: f64, _out: &mut SampleBuffer) {}
}

impl SceneSim {
    /// Wraps `world` (built from the scene called `scene_name`): every character's source goes
    /// behind a transport that starts playing and looping at speed 1.
    pub fn new(mut world: World, scene_name: &str) -> Self {
        let transports = behind_transports(&mut world);
        Self {
            skins: SkinSet::for_world(&world),
            world,
            scene_name: scene_name.to_owned(),
            transports,
            timing: StepTiming::default(),
            takes: None,
            take: None,
            take_message: None,
        }
    }

    /// Lets the operator record takes of the scene (see [`TakeConfig`]).
    #[must_use]
    pub fn with_takes(mut self, takes: TakeConfig) -> Self {
        self.takes = Some(takes);
        self
    }

    /// Restarts the scene and records a take from its start.
    fn start_take(&mut self) -> Result<(), String> {
        if self.take.is_some() {
            return Err("a take is being recorded already".to_owned());
        }
        let config = self
            .takes
            .as_ref()
            .ok_or("this simulation was started without a scene file to record takes of")?;
        let (mut world, take) = config.start(&self.scene_name)?;
        self.transports = behind_transports(&mut world);
        self.skins = SkinSet::for_world(&world);
        self.world = world;
        self.take_message = Some(format!("recording to {}", take.dir().display()));
        self.take = Some(take);
        Ok(())
    }

    /// Ends the take being recorded, writing its report.
    fn stop_take(&mut self) -> Result<(), String> {
        let take = self.take.take().ok_or("no take is being recorded")?;
        let outcome = take.finish(&self.world);
        self.take_message = Some(match &outcome {
            Ok(message) => message.clone(),
            Err(why) => format!("the take failed: {why}"),
        });
        outcome.map(|_| ())
    }

    /// The world (tests read the controller's settings from it).
    pub fn world(&self) -> &World {
        &self.world
    }
}

impl SceneSim {
    /// Applies `command` to `character` now, through the scene's own command path (as `kdcap
    /// run --commands` does), and records it in the take, if one is being recorded; one the
    /// scene's check refuses is refused first, so a take holds only commands that replay.
    fn scene_command(&mut self, character: &str, command: Command) -> Result<(), String> {
        let command = TimedCommand {
            at_s: self.world.time_s(),
            character: character.to_owned(),
            command,
        };
        CommandList::new(vec![command.clone()], Path::new("operator"))
            .check(&self.world)
            .map_err(|e| e.to_string())?;
        let result = self.world.try_command(&command);
        if let Some(take) = &mut self.take {
            take.command(&self.world, &command);
        }
        result.map_err(|e| e.to_string())
    }
}

impl SimWorld for SceneSim {
    fn dt_s(&self) -> f64 {
        self.world.dt_s()
    }

    fn sim_time_s(&self) -> f64 {
        self.world.time_s()
    }

    fn step(&mut self) -> StepTiming {
        let start = Instant::now();
        self.timing = self.world.step_timed(&mut || start.elapsed().as_secs_f64());
        if let Some(take) = &mut self.take {
            take.stepped(
                &self.world,
                self.timing.controller_us,
                self.timing.physics_us,
            );
        }
        self.timing
    }

    fn apply(&mut self, command: &SimCommand) -> Result<(), String> {
        match command {
            SimCommand::Scene { character, command } => {
                self.scene_command(character, command.clone())?;
            }
            SimCommand::Transport { source, command } => {
                let state = self.transports.get(*source).ok_or_else(|| {
                    format!(
                        "source {source} does not exist (the scene has {})",
                        self.transports.len()
                    )
                })?;
                state
                    .lock()
                    .unwrap_or_else(PoisonError::into_inner)
                    .apply(*command)?;
            }
            SimCommand::RecordStart => self.start_take()?,
            SimCommand::RecordStop => self.stop_take()?,
        }
        Ok(())
    }

    fn fill_snapshot(&self, out: &mut Snapshot) {
        out.scene.clone_from(&self.scene_name);
        out.take.available = self.takes.is_some();
        out.take.recording = self.take.as_ref().map(|t| t.dir().display().to_string());
        out.take.error = self.take.as_ref().and_then(ActiveTake::error);
        out.take.message.clone_from(&self.take_message);
        fill_world_view(&self.world, out);
        self.skins.fill(out);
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

/// Puts every character's source behind a transport that starts playing and looping at speed
/// 1; returns the transports.
fn behind_transports(world: &mut World) -> Vec<Arc<Mutex<TransportState>>> {
    let duration = world.longest_source_s();
    let mut transports = Vec::new();
    for c in &mut world.characters {
        let state = Arc::new(Mutex::new(TransportState::new(c.source_name(), duration)));
        let detached = Box::new(Detached(Skeleton { joints: Vec::new() }));
        let inner = c.replace_source(detached);
        c.replace_source(Box::new(TransportSource::new(inner, Arc::clone(&state))));
        transports.push(state);
    }
    transports
}
