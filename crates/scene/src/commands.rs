//! Timestamped commands for a run (`kdcap run --commands FILE`, or a scene's own `commands`):
//! grasps, kinematic forces on/off, gain changes, multipliers, damping and servo modes, the
//! source's time offset and object controls, applied at the first step boundary at or after
//! their time.
//!
//! ```ron
//! [
//!     (at_s: 0.5, character: "actor", command: Grasp(hand: Right, target: "box", mode: Soft)),
//!     (at_s: 1.5, character: "actor", command: Release(hand: Right)),
//!     (at_s: 2.0, character: "actor", command: Kinematic(false)),
//!     (at_s: 2.5, character: "actor", command: Gains("kp=300,dq=20")),
//!     (at_s: 2.6, character: "actor", command: Multiplier(segment: "left_foot", value: 50.0)),
//!     (at_s: 2.6, character: "actor", command: ClassMultiplier(class: "lower_leg", value: 10.0)),
//!     (at_s: 2.7, character: "actor", command: PaperMultipliers),
//!     (at_s: 2.8, character: "actor", command: Damping(absolute)),
//!     (at_s: 2.8, character: "actor", command: Servo(explicit)),
//!     (at_s: 2.9, character: "actor", command: TimeOffset(0.25)),
//!     (at_s: 3.0, character: "actor", command: Reactions(impact_blend: false, honest_support: true)),
//!     (at_s: 3.0, character: "actor", command: Push(segment: "chest", force_n: (0, 0, 200), seconds: 0.1)),
//!     (at_s: 3.0, command: Object(Buoyancy(object: "balloon", size: 2.0))),
//! ]
//! ```
//!
//! Object commands ([`crate::objects::ObjectCommand`]) need no `character`.
//!
//! A grasp target is a registered object's name or `character/segment` (`small/head`).
//! `Multiplier` names a segment kind (`left_foot`), `ClassMultiplier` a limb class (`foot`,
//! `lower_leg`, `upper_leg`, `other`); values are in [0, 1000]. `PaperMultipliers` restores
//! the paper's defaults (feet 125, lower legs 25, upper legs 5, others 1). `TimeOffset(s)`
//! delays the character's source by `s` seconds from then on (negative: ahead); the targets at
//! `t` are the source's at `t − s` (a source only moves forward, so after a larger delay the
//! character holds its pose until the source time catches up).

use std::path::{Path, PathBuf};

use kdcap_contact::{GraspMode, GraspTarget};
use kdcap_kd::{DampingMode, GainOverrides, ServoMode};
use kdcap_physics::{SegmentKind, Side};
use serde::{Deserialize, Serialize};

use crate::command_error::{CommandError, TargetError};
use crate::objects::{ObjectCommand, ObjectSpec};
use crate::{SceneError, TargetName, World};

/// What a command does.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Command {
    /// Start a grasp (refusals are recorded in the report, they do not stop the run).
    Grasp {
        /// Which hand.
        hand: Side,
        /// An object's name or `character/segment`.
        target: String,
        /// Soft or hard.
        mode: GraspMode,
    },
    /// Release what the hand holds.
    Release {
        /// Which hand.
        hand: Side,
    },
    /// Switch the kinematic forces on or off (ramped by the controller).
    Kinematic(bool),
    /// Gain overrides on top of the current gains, written `kp=…,dp=…,kq=…,dq=…` (any
    /// subset) in files.
    Gains(#[serde(with = "kdcap_kd::gain_text_form")] GainOverrides),
    /// A command to a scene object (its `character` is ignored and may be left out).
    Object(crate::objects::ObjectCommand),
    /// Sets one segment's kinematic multiplier (a segment kind's name, `left_foot`).
    Multiplier {
        /// The segment kind's name.
        segment: String,
        /// The multiplier, in [0, 1000].
        value: f32,
    },
    /// Sets the multiplier of every segment of a limb class (`foot`, `lower_leg`, …).
    ClassMultiplier {
        /// The limb class's name.
        class: String,
        /// The multiplier, in [0, 1000].
        value: f32,
    },
    /// Restores the paper's default multipliers (the scope is kept).
    PaperMultipliers,
    /// Sets what the servos' damping acts on.
    Damping(DampingMode),
    /// Sets how the servos are integrated.
    Servo(ServoMode),
    /// Delays the character's source by this many seconds from now on (negative: ahead).
    TimeOffset(f64),
    /// Pushes one segment (a segment kind's name, `chest`) with a force at its centre of
    /// mass, world newtons, for `seconds` (see [`crate::push`]).
    Push {
        /// The segment kind's name.
        segment: String,
        /// The force, world newtons.
        force_n: glam::Vec3,
        /// How long it acts, seconds.
        seconds: f64,
    },
    /// Switches the character's reactions (see [`crate::reactions`]); those left out stay.
    Reactions {
        /// Contact-driven blending.
        #[serde(default)]
        impact_blend: Option<bool>,
        /// Support-aware multipliers.
        #[serde(default)]
        support_aware: Option<bool>,
        /// The kinematic servos' lift bounded by the support.
        #[serde(default)]
        honest_support: Option<bool>,
    },
}

/// One timestamped command.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimedCommand {
    /// Simulated time, seconds.
    pub at_s: f64,
    /// The character's name in the scene (empty for object commands).
    #[serde(default)]
    pub character: String,
    /// What to do.
    pub command: Command,
}

/// A command file: commands sorted by time (stable for equal times).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CommandList {
    /// The commands in the order they apply.
    pub commands: Vec<TimedCommand>,
    path: PathBuf,
}

impl CommandList {
    /// Parses a command file's `text`; `origin` names it in errors.
    pub fn parse(text: &str, origin: &Path) -> Result<Self, SceneError> {
        crate::file_limits::check_size(text.len(), origin)?;
        let options = crate::file_limits::ron_options();
        let commands: Vec<TimedCommand> =
            options.from_str(text).map_err(|e| SceneError::Syntax {
                path: origin.to_owned(),
                line: e.position.line,
                col: e.position.col,
                message: crate::file_limits::syntax_message(&e.code),
            })?;
        validate_times(&commands, "").map_err(|(field, reason)| SceneError::Invalid {
            path: origin.to_owned(),
            field,
            reason,
        })?;
        Ok(Self::new(commands, origin))
    }

    /// `commands` (times checked) sorted by time, stable; `origin` names them in errors.
    pub fn new(mut commands: Vec<TimedCommand>, origin: &Path) -> Self {
        commands.sort_by(|a, b| a.at_s.total_cmp(&b.at_s));
        Self {
            commands,
            path: origin.to_owned(),
        }
    }

    /// Reads and parses the command file at `path`.
    pub fn load(path: &Path) -> Result<Self, SceneError> {
        let text = crate::file_limits::read_scene_text(path)?;
        Self::parse(&text, path)
    }

    /// Checks every character name, grasp target, gain value and object command against
    /// `world`, in order: a command may name an object an earlier one added. One naming an
    /// object an earlier one removed is left to the run, which records its refusal.
    pub fn check(&self, world: &World) -> Result<(), SceneError> {
        let mut objects: Vec<ObjectSpec> = world.objects.iter().map(|o| o.spec().clone()).collect();
        let mut removed: Vec<&str> = Vec::new();
        for (i, c) in self.commands.iter().enumerate() {
            let invalid = |field: &str, reason: String| SceneError::Invalid {
                path: self.path.clone(),
                field: format!("[{i}].{field}"),
                reason,
            };
            if let Command::Object(o) = &c.command {
                let name = o.object();
                let gone = !matches!(o, ObjectCommand::Add(_))
                    && removed.contains(&name)
                    && !objects.iter().any(|s| s.name == name);
                if !gone {
                    crate::objects::check_command(&objects, o)
                        .map_err(|e| invalid(&format!("command.{}", e.field), e.reason))?;
                }
                if matches!(o, ObjectCommand::Remove { .. }) {
                    removed.push(name);
                }
                crate::objects::apply_to_specs(&mut objects, o);
                continue;
            }
            let Some(character) = world.character(&c.character) else {
                return Err(invalid(
                    "character",
                    format!("no character `{}` in the scene", c.character),
                ));
            };
            match &c.command {
                Command::Grasp { target, .. } => {
                    let added = objects.iter().any(|o| &o.name == target);
                    if !added {
                        resolve_target(world, target)
                            .map_err(|e| invalid("command.target", e.to_string()))?;
                    }
                }
                Command::Gains(set) => {
                    set.validate()
                        .map_err(|e| invalid("command", e.to_string()))?;
                }
                Command::Multiplier { segment, .. } | Command::Push { segment, .. } => {
                    crate::controller_commands::segment_body(character, segment)
                        .map_err(|e| invalid("command.segment", e.to_string()))?;
                    validate_one(&c.command).map_err(|(f, r)| invalid(&f, r))?;
                }
                _ => validate_one(&c.command).map_err(|(f, r)| invalid(&f, r))?,
            }
        }
        Ok(())
    }
}

/// Checks that every command's time is finite and ≥ 0; errors name `{list}[i].at_s`.
pub(crate) fn validate_times(
    commands: &[TimedCommand],
    list: &str,
) -> Result<(), (String, String)> {
    for (i, c) in commands.iter().enumerate() {
        crate::limits::COMMAND_TIME_S
            .check(c.at_s)
            .map_err(|e| (format!("{list}[{i}].at_s"), e.to_string()))?;
        validate_one(&c.command)
            .map_err(|(field, reason)| (format!("{list}[{i}].{field}"), reason))?;
    }
    Ok(())
}

/// [`crate::controller_commands::validate`] with its field under `command`.
fn validate_one(command: &Command) -> Result<(), (String, String)> {
    crate::controller_commands::validate(command).map_err(|(field, reason)| {
        let dot = if field.is_empty() { "" } else { "." };
        (format!("command{dot}{field}"), reason)
    })
}

/// The collider called `name`: a registered object, or `character/segment`.
pub(crate) fn resolve_target(world: &World, name: &str) -> Result<GraspTarget, TargetError> {
    let collider = if let TargetName::Segment { character, segment } = TargetName::parse(name) {
        let c = world
            .character(character)
            .ok_or_else(|| TargetError::NoCharacter {
                character: character.to_owned(),
                target: name.to_owned(),
            })?;
        let kind = SegmentKind::from_name(segment).ok_or_else(|| TargetError::NoSegmentKind {
            segment: segment.to_owned(),
            target: name.to_owned(),
        })?;
        let s = c
            .character
            .spec()
            .find(kind)
            .ok_or_else(|| TargetError::NoSegment {
                character: character.to_owned(),
                segment: segment.to_owned(),
            })?;
        c.character.colliders()[s]
    } else {
        if world
            .objects
            .get(name)
            .is_some_and(|o| o.spec().gate.is_some())
        {
            return Err(TargetError::Gate(name.to_owned()));
        }
        world
            .registry
            .object_collider(name)
            .ok_or_else(|| TargetError::NoObject(name.to_owned()))?
    };
    Ok(GraspTarget {
        name: name.to_owned(),
        collider,
    })
}

impl World {
    /// Applies `command` to its character now (at a step boundary). Grasp refusals are
    /// recorded in the character's grasp records; unknown names are skipped (see
    /// [`CommandList::check`]).
    pub fn apply_command(&mut self, command: &TimedCommand) {
        // A refusal is kept in the records (and so in the report); the run goes on.
        let _ = self.try_command(command);
    }

    /// The grasp target called `name`: a registered object, or `character/segment`.
    pub fn grasp_target(&self, name: &str) -> Result<GraspTarget, TargetError> {
        resolve_target(self, name)
    }

    /// [`World::apply_command`], saying why the command was refused or skipped (the GUI
    /// shows it): an unknown name, a grasp refusal, a bad gain value.
    pub fn try_command(&mut self, command: &TimedCommand) -> Result<(), CommandError> {
        if let Command::Object(o) = &command.command {
            return Ok(self.object_command(o)?);
        }
        if let Command::Push {
            segment,
            force_n,
            seconds,
        } = &command.command
        {
            return self.start_push(&command.character, segment, *force_n, *seconds);
        }
        let now = self.time_s();
        let target = match &command.command {
            Command::Grasp { target, .. } => Some(resolve_target(self, target)),
            _ => None,
        };
        let Some(c) = self
            .characters
            .iter_mut()
            .find(|c| c.name == command.character)
        else {
            return Err(CommandError::NoCharacter(command.character.clone()));
        };
        match &command.command {
            Command::Grasp { hand, mode, .. } => {
                let target = target.unwrap_or(Err(TargetError::Missing))?;
                c.contacts.grasps.start(
                    &mut self.physics,
                    &c.character,
                    *hand,
                    &target,
                    *mode,
                    now,
                )?;
            }
            Command::Release { hand } => {
                c.contacts.grasps.stop(&mut self.physics, *hand, now);
            }
            Command::Kinematic(on) => c.controller.blend.set_kinematic_enabled(*on),
            Command::Object(_) => {}
            Command::Gains(set) => {
                c.controller.gains = set.apply_checked(c.controller.gains)?;
            }
            other => {
                c.controller_command(other)?;
            }
        }
        Ok(())
    }
}
