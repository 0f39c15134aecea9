//! Commands from the UI to the simulation, and their log in simulation time.

use kdcap_contact::GraspMode;
use kdcap_kd::{DampingMode, Gains, ServoMode};
use kdcap_physics::Side;
use kdcap_scene::ObjectCommand;

/// A hand, for grasps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Hand {
    /// The left hand.
    Left,
    /// The right hand.
    Right,
}

impl Hand {
    /// Both hands, left first (the order of `CharacterView::hands`).
    pub const BOTH: [Self; 2] = [Self::Left, Self::Right];

    /// 0 for the left hand, 1 for the right.
    pub fn index(self) -> usize {
        match self {
            Self::Left => 0,
            Self::Right => 1,
        }
    }

    /// `"left"` or `"right"`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Left => "left",
            Self::Right => "right",
        }
    }

    /// The side of the body, as the physics and contact crates name it.
    pub fn side(self) -> Side {
        match self {
            Self::Left => Side::Left,
            Self::Right => Side::Right,
        }
    }
}

/// A grasp's strength: soft (a spring) or hard (a fixed joint).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum GraspKind {
    /// A spring between hand and object.
    #[default]
    Soft,
    /// A rigid joint between hand and object.
    Hard,
}

impl GraspKind {
    /// The contact crate's grasp mode.
    pub fn mode(self) -> GraspMode {
        match self {
            Self::Soft => GraspMode::Soft,
            Self::Hard => GraspMode::Hard,
        }
    }

    /// The kind of a contact crate grasp mode.
    pub fn of(mode: GraspMode) -> Self {
        match mode {
            GraspMode::Soft => Self::Soft,
            GraspMode::Hard => Self::Hard,
        }
    }
}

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
        hand: Hand,
        /// Soft or hard.
        kind: GraspKind,
        /// An object's name or `character/segment`.
        target: String,
    },
    /// Release a hand's grasp.
    GraspStop {
        /// Character index.
        character: usize,
        /// Which hand.
        hand: Hand,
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
