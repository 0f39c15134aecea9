//! The controller's commands (multipliers, damping and servo modes) and the per-source time
//! offset, as scene commands: checked when a command list is parsed, applied to a character at
//! a step boundary by [`crate::World::try_command`], recorded in takes like every command.
//!
//! ```ron
//! [
//!     (at_s: 1.0, character: "actor", command: Multiplier(segment: "left_foot", value: 50.0)),
//!     (at_s: 1.0, character: "actor", command: ClassMultiplier(class: "lower_leg", value: 10.0)),
//!     (at_s: 2.0, character: "actor", command: PaperMultipliers),
//!     (at_s: 2.5, character: "actor", command: Damping(absolute)),
//!     (at_s: 2.5, character: "actor", command: Servo(explicit)),
//!     (at_s: 3.0, character: "actor", command: TimeOffset(0.25)),
//! ]
//! ```

use kdcap_kd::{ClassMultipliers, LimbClass, Multipliers, limb_class};
use kdcap_physics::SegmentKind;

use crate::error::FieldError;
use crate::{Command, CommandError, DrivenCharacter};

/// The largest time offset a command may set, seconds (either way).
pub const MAX_TIME_OFFSET_S: f64 = 3600.0;

/// The limb class called `name` (`foot`, `lower_leg`, `upper_leg`, `other`).
pub fn limb_class_named(name: &str) -> Option<LimbClass> {
    match name {
        "foot" => Some(LimbClass::Foot),
        "lower_leg" => Some(LimbClass::LowerLeg),
        "upper_leg" => Some(LimbClass::UpperLeg),
        "other" => Some(LimbClass::Other),
        _ => None,
    }
}

fn check_multiplier(value: f32) -> Result<(), (String, String)> {
    if value.is_finite() && (0.0..=1000.0).contains(&value) {
        Ok(())
    } else {
        Err((
            "value".to_owned(),
            format!("multiplier {value} must be in [0, 1000]"),
        ))
    }
}

/// Checks a controller or time-offset command without a world: names and values. The error
/// is `(field under command, reason)`; other commands pass.
pub(crate) fn validate(command: &Command) -> Result<(), (String, String)> {
    match command {
        Command::Multiplier { segment, value } => {
            if SegmentKind::from_name(segment).is_none() {
                return Err((
                    "segment".to_owned(),
                    format!("no segment kind `{segment}` (e.g. `left_foot`, `head`)"),
                ));
            }
            check_multiplier(*value)
        }
        Command::ClassMultiplier { class, value } => {
            if limb_class_named(class).is_none() {
                return Err((
                    "class".to_owned(),
                    format!("no limb class `{class}` (foot, lower_leg, upper_leg, other)"),
                ));
            }
            check_multiplier(*value)
        }
        Command::TimeOffset(offset) => {
            if offset.is_finite() && offset.abs() <= MAX_TIME_OFFSET_S {
                Ok(())
            } else {
                Err((
                    String::new(),
                    format!("time offset {offset} must be finite, within ±{MAX_TIME_OFFSET_S} s"),
                ))
            }
        }
        Command::Push {
            segment,
            force_n,
            seconds,
        } => {
            if SegmentKind::from_name(segment).is_none() {
                return Err((
                    "segment".to_owned(),
                    format!("no segment kind `{segment}` (e.g. `chest`, `head`)"),
                ));
            }
            crate::push::validate(*force_n, *seconds).map_err(|e| (e.field, e.reason))
        }
        _ => Ok(()),
    }
}

/// The body index of `segment` in `character`, or why there is none.
pub(crate) fn segment_body(
    character: &DrivenCharacter,
    segment: &str,
) -> Result<usize, CommandError> {
    let kind = SegmentKind::from_name(segment)
        .ok_or_else(|| CommandError::NoSegmentKind(segment.to_owned()))?;
    character
        .character
        .spec()
        .find(kind)
        .ok_or_else(|| CommandError::NoSegment {
            character: character.name.clone(),
            segment: segment.to_owned(),
        })
}

impl DrivenCharacter {
    /// Applies a controller or time-offset command now (any other command is left alone);
    /// an error says why it was refused.
    pub(crate) fn controller_command(&mut self, command: &Command) -> Result<(), CommandError> {
        validate(command)
            .map_err(|(field, reason)| CommandError::Invalid(FieldError::new(field, reason)))?;
        match command {
            Command::Multiplier { segment, value } => {
                let body = segment_body(self, segment)?;
                self.controller.multipliers.set(body, *value)?;
            }
            Command::ClassMultiplier { class, value } => {
                let class = limb_class_named(class)
                    .ok_or_else(|| CommandError::NoLimbClass(class.clone()))?;
                let kinds: Vec<SegmentKind> = self
                    .character
                    .spec()
                    .segments
                    .iter()
                    .map(|s| s.kind)
                    .collect();
                for (body, kind) in kinds.into_iter().enumerate() {
                    if limb_class(kind) == class {
                        self.controller.multipliers.set(body, *value)?;
                    }
                }
            }
            Command::PaperMultipliers => {
                let classes: Vec<LimbClass> = self
                    .character
                    .spec()
                    .segments
                    .iter()
                    .map(|s| limb_class(s.kind))
                    .collect();
                let scope = self.controller.multipliers.scope;
                self.controller.multipliers = Multipliers::from_classes(
                    &classes,
                    &ClassMultipliers {
                        scope,
                        ..ClassMultipliers::default()
                    },
                );
            }
            Command::Damping(mode) => self.controller.damping = *mode,
            Command::Servo(mode) => self.controller.servo = *mode,
            Command::TimeOffset(offset) => self.set_time_offset(*offset),
            Command::Reactions {
                impact_blend,
                support_aware,
                honest_support,
            } => {
                let r = self
                    .reactions()
                    .changed(*impact_blend, *support_aware, *honest_support);
                self.set_reactions(r);
            }
            _ => {}
        }
        Ok(())
    }
}
