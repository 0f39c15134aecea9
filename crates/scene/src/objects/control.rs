//! Commands to objects (`Command::Object(...)` in a command list or a scene's `commands`):
//! buoyancy, hinge drive, thrust, car throttle and steering, moving, adding and removing an
//! object. Checked before a run; applied at step boundaries; a refusal at run time (the
//! object is gone, say) is recorded and the run goes on.
//!
//! ```ron
//! [
//!     (at_s: 4.0, command: Object(Buoyancy(object: "balloon", size: 2.5))),
//!     (at_s: 6.0, command: Object(Drive(object: "stapler_top", amplitude_nm: 0.0))),
//!     (at_s: 7.0, command: Object(Car(object: "car", throttle: 1.0, steer: -0.5))),
//!     (at_s: 8.0, command: Object(Move(object: "ball", position: (0.0, 1.5, 1.0)))),
//!     (at_s: 9.0, command: Object(Remove(object: "ball"))),
//! ]
//! ```

use glam::Vec3;
use kdcap_contact::ColliderRegistry;
use kdcap_physics::PhysicsWorld;
use serde::{Deserialize, Serialize};

use super::spec::{ObjectSpec, rotation_from_yaw_pitch_roll_deg};
use super::{ObjectError, SceneObject, SceneObjects};
use crate::error::FieldError;

/// What a command does to an object. Fields left out keep their value.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum ObjectCommand {
    /// Changes buoyancy: lift per m³ and/or size (which also scales the shape).
    Buoyancy {
        /// The object.
        object: String,
        /// New lift, N/m³.
        #[serde(default)]
        lift_n_per_m3: Option<f32>,
        /// New linear size factor.
        #[serde(default)]
        size: Option<f32>,
    },
    /// Changes the hinge drive's amplitude and/or frequency.
    Drive {
        /// The object.
        object: String,
        /// New peak torque, N·m.
        #[serde(default)]
        amplitude_nm: Option<f32>,
        /// New frequency, Hz.
        #[serde(default)]
        frequency_hz: Option<f32>,
    },
    /// Sets the thrust force, N.
    Thrust {
        /// The object.
        object: String,
        /// New force along local +Y, N.
        force_n: f32,
    },
    /// Sets a car's throttle and steering, each −1 to 1.
    Car {
        /// The object.
        object: String,
        /// Throttle, −1 (reverse) to 1 (forward).
        throttle: f32,
        /// Steering, −1 (right) to 1 (left).
        steer: f32,
    },
    /// Puts the object somewhere else, at rest.
    Move {
        /// The object.
        object: String,
        /// New position of the body origin, world metres.
        position: Vec3,
        /// New rotation, yaw/pitch/roll degrees (default none).
        #[serde(default)]
        yaw_pitch_roll_deg: Vec3,
    },
    /// Adds an object (its joint may tie to an object already there).
    Add(Box<ObjectSpec>),
    /// Removes an object.
    Remove {
        /// The object.
        object: String,
    },
}

/// An object command refused while running (the report's `object_refusals`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectRefusal {
    /// When, simulated seconds.
    pub at_s: f64,
    /// The object named.
    pub object: String,
    /// Why it was refused.
    pub reason: String,
}

impl ObjectCommand {
    /// The object the command names.
    pub fn object(&self) -> &str {
        match self {
            Self::Buoyancy { object, .. }
            | Self::Drive { object, .. }
            | Self::Thrust { object, .. }
            | Self::Car { object, .. }
            | Self::Move { object, .. }
            | Self::Remove { object } => object,
            Self::Add(spec) => &spec.name,
        }
    }
}

fn refuse<T>(field: &str, reason: impl Into<String>) -> Result<T, FieldError> {
    Err(FieldError::new(field, reason.into()))
}

fn check_range(field: &str, v: Option<f32>, lo: f32, hi: f32) -> Result<(), FieldError> {
    match v {
        Some(v) if !(v.is_finite() && (lo..=hi).contains(&v)) => {
            refuse(field, format!("{v} must be in [{lo}, {hi}]"))
        }
        _ => Ok(()),
    }
}

impl SceneObjects {
    /// Checks `command` against the objects there are now; the error names the field below
    /// the command (`object`, `size`, `shape.radius_m`…) and why.
    pub fn check(&self, command: &ObjectCommand) -> Result<(), FieldError> {
        let objects: Vec<ObjectSpec> = self.iter().map(|o| o.spec.clone()).collect();
        check_command(&objects, command)
    }
}

/// What `objects` become once `command` (checked with [`check_command`]) is applied: an
/// `Add` adds its object, a `Remove` takes one away. A command list is checked in order
/// with it, so a command may name an object an earlier one added.
pub(crate) fn apply_to_specs(objects: &mut Vec<ObjectSpec>, command: &ObjectCommand) {
    match command {
        ObjectCommand::Add(spec) => objects.push(spec.as_ref().clone()),
        ObjectCommand::Remove { object } => objects.retain(|o| &o.name != object),
        _ => {}
    }
}

/// Checks `command` against `objects` (the specs of the objects there will be when it
/// applies); the error names the field below the command and why.
pub(crate) fn check_command(
    objects: &[ObjectSpec],
    command: &ObjectCommand,
) -> Result<(), FieldError> {
    if let ObjectCommand::Add(spec) = command {
        return spec.validate(objects);
    }
    let name = command.object();
    let Some(c) = objects.iter().find(|o| o.name == name) else {
        return refuse("object", format!("no object `{name}` in the scene"));
    };
    let missing = |what: &str| refuse("object", format!("`{name}` has no {what}"));
    match command {
        ObjectCommand::Buoyancy {
            lift_n_per_m3,
            size,
            ..
        } => {
            if c.buoyancy.is_none() {
                return missing("buoyancy");
            }
            check_range("lift_n_per_m3", *lift_n_per_m3, 0.0, f32::MAX)?;
            if let Some(size) = size {
                crate::limits::SHAPE_SCALE
                    .check(*size)
                    .map_err(|e| FieldError::new("size", e))?;
            }
        }
        ObjectCommand::Drive {
            amplitude_nm,
            frequency_hz,
            ..
        } => {
            if c.drive.is_none() {
                return missing("hinge drive");
            }
            check_range("amplitude_nm", *amplitude_nm, 0.0, f32::MAX)?;
            check_range("frequency_hz", *frequency_hz, 0.0, 1e3)?;
        }
        ObjectCommand::Thrust { force_n, .. } => {
            if c.thrust.is_none() {
                return missing("thrust");
            }
            check_range("force_n", Some(*force_n), f32::MIN, f32::MAX)?;
        }
        ObjectCommand::Car {
            throttle, steer, ..
        } => {
            if c.car.is_none() {
                return missing("car");
            }
            check_range("throttle", Some(*throttle), -1.0, 1.0)?;
            check_range("steer", Some(*steer), -1.0, 1.0)?;
        }
        ObjectCommand::Move {
            position,
            yaw_pitch_roll_deg,
            ..
        } => {
            super::spec::check_position("position", *position)?;
            if !yaw_pitch_roll_deg.is_finite() {
                return refuse("yaw_pitch_roll_deg", "must be finite");
            }
        }
        ObjectCommand::Remove { .. } | ObjectCommand::Add(_) => {}
    }
    Ok(())
}

impl SceneObjects {
    /// Checks and applies `command` now (at a step boundary); a refusal says why.
    pub fn apply(
        &mut self,
        command: &ObjectCommand,
        physics: &mut PhysicsWorld,
        registry: &mut ColliderRegistry,
    ) -> Result<(), ObjectError> {
        self.check(command)?;
        let name = command.object();
        match command {
            ObjectCommand::Add(spec) => {
                return Ok(self.add(spec, physics, registry)?);
            }
            ObjectCommand::Remove { object } => return self.remove(object, physics, registry),
            ObjectCommand::Move {
                object,
                position,
                yaw_pitch_roll_deg,
            } => {
                let rotation = rotation_from_yaw_pitch_roll_deg(*yaw_pitch_roll_deg);
                return self.teleport(object, *position, rotation, physics);
            }
            _ => {}
        }
        let Some(object) = self.get_mut(name) else {
            return Err(ObjectError::NoObject(name.to_owned()));
        };
        object.control(command, physics)
    }
}

impl SceneObject {
    /// Applies a checked control command to this object.
    fn control(
        &mut self,
        command: &ObjectCommand,
        physics: &mut PhysicsWorld,
    ) -> Result<(), ObjectError> {
        let c = &mut self.controls;
        match command {
            ObjectCommand::Buoyancy {
                lift_n_per_m3,
                size,
                ..
            } => {
                let Some(b) = c.buoyancy.as_mut() else {
                    return Err(ObjectError::NoBuoyancy(self.spec.name.clone()));
                };
                if let Some(l) = lift_n_per_m3 {
                    b.settings.lift_n_per_m3 = *l;
                }
                if let Some(s) = size {
                    b.settings.size = *s;
                    self.rescale(*s, physics)?;
                }
            }
            ObjectCommand::Drive {
                amplitude_nm,
                frequency_hz,
                ..
            } => {
                if let Some(d) = c.drive.as_mut() {
                    if let Some(a) = amplitude_nm {
                        d.settings.amplitude_nm = *a;
                    }
                    if let Some(f) = frequency_hz {
                        d.settings.frequency_hz = *f;
                    }
                }
            }
            ObjectCommand::Thrust { force_n, .. } => {
                if let Some(t) = c.thrust.as_mut() {
                    t.force_n = *force_n;
                }
            }
            ObjectCommand::Car {
                throttle, steer, ..
            } => {
                if let Some(car) = c.car.as_mut() {
                    car.throttle = *throttle;
                    car.steer = *steer;
                }
            }
            ObjectCommand::Move { .. } | ObjectCommand::Add(_) | ObjectCommand::Remove { .. } => {}
        }
        Ok(())
    }
}
