//! Commands from the UI to the simulation, and their log in simulation time.

use kdcap_contact::GraspMode;
use kdcap_kd::{DampingMode, Gains, ServoMode};
use kdcap_physics::Side;
use kdcap_scene::ObjectCommand;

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

/// One operator action, applied by the simulation before its next step.
#[derive(Debug, Clone, PartialEq)]
pub enum SimCommand {
    /// Replace a character's gains.
    SetGains {
        /// Character index in scene order.
        character: usize,
        /// The new gains.
        gains: Gains,
    },
    /// Set one body's kinematic-servo multiplier.
    SetMultiplier {
        /// Character index.
        character: usize,
        /// Body index in the character's body order.
        body: usize,
        /// The multiplier (finite, ≥ 0).
        value: f32,
    },
    /// Back to the paper's multipliers (feet 125, lower legs 25, upper legs 5, others 1).
    ResetMultipliers {
        /// Character index.
        character: usize,
    },
    /// Kinematic forces on or off (ramped by the controller).
    SetKinematic {
        /// Character index.
        character: usize,
        /// On (true) or off.
        on: bool,
    },
    /// What the servos damp.
    SetDamping {
        /// Character index.
        character: usize,
        /// The mode.
        mode: DampingMode,
    },
    /// How the servos are integrated.
    SetServo {
        /// Character index.
        character: usize,
        /// The mode.
        mode: ServoMode,
    },
    /// Drive a performance source's transport.
    Transport {
        /// Source index (scene order).
        source: usize,
        /// What to do.
        command: TransportCommand,
    },
    /// Start a grasp with one hand (the scene's `Grasp` command: refused, with the reason,
    /// when out of reach).
    GraspStart {
        /// Character index.
        character: usize,
        /// Which hand.
        hand: Side,
        /// Soft or hard.
        kind: GraspMode,
        /// An object's name or `character/segment`.
        target: String,
    },
    /// Release a hand's grasp.
    GraspStop {
        /// Character index.
        character: usize,
        /// Which hand.
        hand: Side,
    },
    /// A scene object command (move, add, remove, buoyancy, drive, thrust, car), applied
    /// through the scene's own command path.
    Object(ObjectCommand),
    /// Push a segment (the scene's `Push` command, so takes record it).
    Push {
        /// Character index.
        character: usize,
        /// The segment kind's name (`chest`).
        segment: String,
        /// The force, world newtons.
        force_n: glam::Vec3,
        /// How long it acts, seconds.
        seconds: f64,
    },
    /// Switch a character's reactions (the scene's `Reactions` command).
    SetReactions {
        /// Character index.
        character: usize,
        /// The reactions it has from now on.
        reactions: kdcap_scene::Reactions,
    },
    /// Restart the scene and record a take from its start.
    RecordStart,
    /// End the take being recorded (its report is written).
    RecordStop,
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
