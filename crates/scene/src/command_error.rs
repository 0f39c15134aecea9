//! Why a command was refused at a step boundary ([`crate::World::try_command`]): errors the
//! GUI and the network can match on, with the messages the report and the operator read.

use kdcap_contact::GraspRefusal;
use kdcap_kd::KdError;

use crate::error::FieldError;
use crate::objects::ObjectError;

/// Why a grasp target name names no collider.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum TargetError {
    /// `character/segment` names no character of the scene.
    #[error("no character `{character}` for target `{target}`")]
    NoCharacter {
        /// The character part of the name.
        character: String,
        /// The whole target name.
        target: String,
    },
    /// `character/segment` names no segment kind.
    #[error("no segment kind `{segment}` in target `{target}`")]
    NoSegmentKind {
        /// The segment part of the name.
        segment: String,
        /// The whole target name.
        target: String,
    },
    /// The character has no segment of that kind.
    #[error("`{character}` has no `{segment}`")]
    NoSegment {
        /// The character.
        character: String,
        /// The segment kind it lacks.
        segment: String,
    },
    /// No registered object has that name.
    #[error("no object `{0}` in the scene")]
    NoObject(String),
    /// The object is a slalom gate: a marker in the air, not a thing to hold.
    #[error("`{0}` is a slalom gate, a marker, not a thing to hold")]
    Gate(String),
    /// The command names no target.
    #[error("no grasp target")]
    Missing,
}

/// Why a command was refused or skipped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CommandError {
    /// The command names no character of the scene.
    #[error("no character `{0}` in the scene")]
    NoCharacter(String),
    /// A grasp's target names no collider.
    #[error(transparent)]
    Target(#[from] TargetError),
    /// The grasp was refused (out of reach, hand busy, …).
    #[error(transparent)]
    Grasp(#[from] GraspRefusal),
    /// A gain or a multiplier the controller refused.
    #[error(transparent)]
    Controller(#[from] KdError),
    /// A value out of range (the message is the reason alone: the field is the command's).
    #[error("{}", .0.reason)]
    Invalid(FieldError),
    /// A multiplier names a segment kind that does not exist.
    #[error("no segment kind `{0}`")]
    NoSegmentKind(String),
    /// The character has no segment of the kind a multiplier names.
    #[error("`{character}` has no `{segment}`")]
    NoSegment {
        /// The character.
        character: String,
        /// The segment kind it lacks.
        segment: String,
    },
    /// A class multiplier names no limb class.
    #[error("no such limb class")]
    NoLimbClass(String),
    /// An object command was refused.
    #[error(transparent)]
    Object(#[from] ObjectError),
}
