//! The stand-in performer: procedural motion on a built-in skeleton, and clip previews.
//!
//! kdcap must run its main job with no capture hardware and no downloaded data, so it brings
//! its own performer. A [`Script`] (RON: a list of `(at: seconds, action: …)`) of timed,
//! parametric actions — idle, walk, turn, crouch, reach, swing, punch, pull, hold up, lift a
//! foot, step — is planned into a [`Performance`] on the [`humanoid_skeleton`]; the
//! [`Performer`] replays it as a [`kdcap_mocap::LiveSource`]. Feet are placed ahead of time
//! (planted feet never slide), the pelvis follows the support, two-bone IK places arms and
//! legs, and consecutive actions are cross-faded with smoothstep weights. [`preview`] draws
//! stick-figure filmstrips of any clip on the CPU. The scripts of `assets/performances/` are
//! built in: [`Performance::builtin`] by name, [`builtin_names`] lists them.
//!
//! Layer 1: depends on `kdcap-mocap` (skeleton, pose, live-source trait), `glam`, `ron`/`serde`
//! and `image`; never on physics, rendering or UI.
//!
//! ```
//! use kdcap_performer::Performance;
//! let script = "[(at: 0.0, action: Idle()), (at: 2.0, action: End)]";
//! let performance = Performance::from_ron(script, 1.75).unwrap();
//! let pose = performance.pose_at(1.0);
//! let world = pose.forward_kinematics(performance.skeleton());
//! let head = performance.skeleton().find("Head").unwrap();
//! assert!(world.positions[head].y > 1.4);
//! ```

mod actions;
mod blend;
mod body;
mod builtin;
mod error;
mod feet;
mod ik;
mod performance;
mod performer;
mod plan;
pub mod plausibility;
pub mod preview;
mod renamed;
mod script;
mod skeleton;
mod strike;

pub use builtin::{builtin_names, builtin_script};
pub use error::ScriptError;
pub use performance::Performance;
pub use performer::{DEFAULT_RATE_HZ, Performer};
pub use renamed::RenamedSkeleton;
pub use script::{
    Action, DEFAULT_BLEND_S, Foot, Hands, MAX_HAND_SPEED_M_S, MAX_WALK_SPEED_M_S, Script,
    ScriptEntry,
};
pub use skeleton::{DEFAULT_HEIGHT_M, JOINT_NAMES, Proportions, humanoid_skeleton, joint};
