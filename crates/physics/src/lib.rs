//! The articulated character of kdcap on rapier3d, and its PD servos.
//!
//! Layer: above `kdcap-mocap`, below contact, kd and scene. Depends on rapier3d, glam and
//! kdcap-mocap only — never on rendering, UI or networking.
//!
//! # Main types
//! - [`CharacterSpec::from_skeleton`] turns a mocap [`kdcap_mocap::Skeleton`] into segments
//!   ([`SegmentSpec`], one per [`SegmentKind`]): start joint, merged joints (zero-length and
//!   finger joints ride on their segment; the segment's rotation relative to its parent is the
//!   composition of its [`SegmentSpec::driving_joints`]), capsule geometry, de Leva (1996) mass
//!   and capsule inertia. Names are found for CMU, Biovision, Mixamo and the stand-in skeleton;
//!   [`SegmentMapping`] (RON) covers any other. Missing segments → [`BuildError`] naming them.
//! - [`PhysicsWorld`]: rapier's pipeline, ground y = 0, gravity, fixed dt (default 1/480 s);
//!   forces act for one [`PhysicsWorld::step`]; [`PhysicsWorld::state_hash`] for determinism.
//! - [`Character::insert`] puts the character into the world: one dynamic body and capsule per
//!   segment (body origin at the segment's joint), spherical impulse joints with contacts
//!   disabled between the jointed pair, optional limits; a ghost role (kinematic, no contacts).
//! - Read-out: [`Character::read_state`] gives per segment p, ṗ (COM, world) and rotation /
//!   angular velocity, per joint q (child in the parent's frame) and q̇ (child − parent angular
//!   velocity, in the parent's frame). The root pose is segment 0's.
//! - Targets: [`CharacterSpec::targets`] (FK of a mocap pose on the character: p̂ per segment,
//!   q̂ per joint in the parent frame) and [`TargetVelocities::from_difference`].
//! - [`Character::outboard_inertia`]: `I_j` about each joint, world frame, f64, one pass.
//! - Servos: [`Character::apply_cartesian_servo`] and [`Character::apply_joint_servo`], each
//!   [`ServoForm::Explicit`] or [`ServoForm::Stable`] (Tan, Liu & Turk 2011; for joints the
//!   implicit step also bounds the torque by the two bodies' own inertia, see
//!   [`joint_servo_acceleration`]). The pure formulas are [`servo_acceleration`] and
//!   [`joint_servo_acceleration`].
//! - Joint friction: rapier joint motors by default, or [`Character::apply_joint_damping`]
//!   (the same implicit viscous torque applied by the owner, cheaper; see
//!   [`CharacterOptions::joint_damping_in_solver`]).
//! - Placement: [`CharacterSpec::lowest_point_y_m`] and [`Targets::translate`] put the feet
//!   on the floor.
//! - Kinematic playback: [`Character::set_kinematic`], [`Character::move_kinematic`],
//!   [`Character::teleport`].
//!
//! Indexing: segment 0 is the pelvis; joint `j` is the joint between segment `j` and its
//! parent, so per-joint vectors are indexed like segments with an unused entry 0.
//!
//! # Why impulse joints
//! See ARCHITECTURE.md: rapier's impulse joints cost about 1/30 of its multibody joints for
//! the same ragdoll and keep joint separation below 0.05 mm at 1/480 s with 4 solver iterations
//! (0.22 mm at the default 2 iterations under the KD servos and a push; measured).
//!
//! ```
//! use glam::Vec3;
//! use kdcap_mocap::{Joint, Pose, Skeleton};
//! use kdcap_physics::{BuildOptions, Character, CharacterOptions, CharacterSpec, PhysicsWorld,
//!     WorldSettings, SegmentKind};
//! // A skeleton without arms or legs can't be built: the error names what is missing.
//! let skeleton = Skeleton { joints: vec![
//!     Joint { name: "Hips".into(), parent: None, offset: Vec3::ZERO, channels: vec![], end_site: None },
//!     Joint { name: "Head".into(), parent: Some(0), offset: Vec3::Y, channels: vec![], end_site: Some(Vec3::Y) },
//! ]};
//! let err = CharacterSpec::from_skeleton(&skeleton, 0.1, &BuildOptions::default()).unwrap_err();
//! assert!(err.to_string().contains("left_thigh"));
//! # let _ = (Pose::rest(&skeleton), SegmentKind::Pelvis);
//! # let _ = (Character::insert, CharacterOptions::default(), PhysicsWorld::new(&WorldSettings::default()));
//! ```

mod body_inertia;
mod builder;
mod character;
mod damping;
mod inertia;
mod mapping;
mod segment;
mod servo;
mod shapes;
mod spec;
mod targets;
mod world;

pub use character::{
    Character, CharacterOptions, CharacterRole, CharacterState, JointState, SegmentState,
};
pub use damping::implicit_damping_torque;
pub use inertia::{BodyMass, outboard_inertia_into};
pub use mapping::{MappingError, SegmentMapping, StartJoints, detect_start_joints};
pub use segment::{SegmentKind, Side, TOE_SHARE_OF_FOOT};
pub use servo::{
    PdGains, ServoForm, UnknownServoForm, joint_servo_acceleration, servo_acceleration,
};
pub use shapes::SegmentShape;
pub use spec::{BuildError, BuildOptions, CharacterSpec, SegmentSpec};
pub use targets::{SegmentPoses, TargetVelocities, Targets, rotation_vector};
pub use world::{PhysicsWorld, WorldSettings};

/// Re-exported so that users name the same rapier and glam versions.
pub use {glam, rapier3d};
