//! Commands from the UI to the simulation, and their log in simulation time.

use kdcap_kd::Gains;
use kdcap_scene::{Command, GainOverrides, ObjectCommand};

/// What to do with a performance source's transport.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TransportCommand {
    /// Start advancing.
    Play,
    /// Stop advancing (the character holds the last pose).
    Pause,
    /// Loop at the end of the clip, or not.
    SetLooping(bool),
    /// Back to the source's start.
    Restart,
    /// Playback speed factor (> 0).
    SetSpeed(f64),
    /// Offset added to the source's clock, seconds.
    SetOffset(f64),
}

/// One operator action, applied by the simulation before its next step: a scene command for
/// a character, a source's transport, or the take being recorded.
#[derive(Debug, Clone, PartialEq)]
pub enum SimCommand {
    /// A scene command (gains, multipliers, modes, grasps, pushes, reactions, objects),
    /// applied through the scene's own command path (as `kdcap run --commands` does) and
    /// recorded in the take; one the scene's check refuses is refused before the take sees it.
    Scene {
        /// The character's name (empty for object commands).
        character: String,
        /// What to do.
        command: Command,
    },
    /// Drive a performance source's transport.
    Transport {
        /// Source index (scene order).
        source: usize,
        /// What to do.
        command: TransportCommand,
    },
    /// Restart the scene and record a take from its start.
    RecordStart,
    /// End the take being recorded (its report is written).
    RecordStop,
}

impl SimCommand {
    /// `command` for the character called `character`.
    pub fn scene(character: &str, command: Command) -> Self {
        Self::Scene {
            character: character.to_owned(),
            command,
        }
    }

    /// Replaces all four of the character's gains.
    pub fn gains(character: &str, gains: Gains) -> Self {
        Self::scene(character, Command::Gains(GainOverrides::all(gains)))
    }

    /// Sets one segment's kinematic multiplier (a segment kind's name, `left_foot`).
    pub fn multiplier(character: &str, segment: &str, value: f32) -> Self {
        let segment = segment.to_owned();
        Self::scene(character, Command::Multiplier { segment, value })
    }

    /// A scene object command (move, add, remove, buoyancy, drive, thrust, car).
    pub fn object(command: ObjectCommand) -> Self {
        Self::Scene {
            character: String::new(),
            command: Command::Object(command),
        }
    }
}

/// A command as it was applied: simulation time and step it took effect at.
#[derive(Debug, Clone, PartialEq)]
pub struct TimedCommand {
    /// Simulated time at which the command took effect (before that step ran), seconds.
    pub sim_time_s: f64,
    /// The step index it took effect at.
    pub step: u64,
    /// The command.
    pub command: SimCommand,
}
