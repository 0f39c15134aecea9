//! Motion capture for kdcap.
//!
//! The bottom layer: it knows skeletons, poses and clips, reads and writes BVH, computes forward
//! kinematics, and turns live streams (playback, UDP, VMC) into conditioned samples. It depends
//! on `glam` and small parsing/network helpers only — never on physics, rendering or UI.
//!
//! Files: a [`Clip`] (skeleton, exact frame time, raw channel values) comes from
//! [`read_bvh_file`]/[`parse_bvh`] and goes back out through [`to_bvh_string`]/[`write_bvh_file`];
//! [`Clip::pose`] and [`Clip::sample`] give [`Pose`]s, [`UnitScale::detect`] the metres per file
//! unit.
//!
//! ```
//! use kdcap_mocap::{Joint, Pose, Skeleton};
//! use glam::Vec3;
//! let skeleton = Skeleton { joints: vec![
//!     Joint { name: "Hips".into(), parent: None, offset: Vec3::ZERO, channels: vec![], end_site: None },
//!     Joint { name: "Spine".into(), parent: Some(0), offset: Vec3::Y, channels: vec![], end_site: None },
//! ]};
//! let world = Pose::rest(&skeleton).forward_kinematics(&skeleton);
//! assert_eq!(world.positions[1], Vec3::Y);
//! ```

mod access;
mod bridge;
pub mod bvh;
mod clip;
mod clock;
mod clock_sync;
mod conditioning;
mod euler;
pub mod loop_seam;
pub mod naming;
mod net;
pub mod osc;
mod playback;
mod pose;
pub mod reference_frames;
mod sampling;
mod skeleton;
mod source;
pub mod udp;
pub mod units;
pub mod vmc;

pub use access::{AccessError, AllowedSenders, ReceiverAccess};
pub use bridge::Bridge;
pub use bvh::{BvhError, BvhFileError, parse_bvh, read_bvh_file, to_bvh_string, write_bvh_file};
pub use clip::{Clip, ClipError};
pub use clock::monotonic_now_s;
pub use clock_sync::{ClockSync, OFFSET_WINDOW};
pub use conditioning::{
    AngularSpeedPolicy, ConditionCounters, Conditioned, Conditioner, ConditioningConfig,
    FilterSignal, OneEuroConfig, OneEuroFilter, OneEuroRotation, RESTART_BEHIND, Rejection,
};
pub use playback::{ClipPlayback, WallClockPlayback};
pub use pose::{Pose, WorldPose};
pub use sampling::{MAX_RESAMPLED_FRAMES, Wrap, interpolate_pose_into};
pub use skeleton::{Channel, Joint, Skeleton};
pub use source::{LiveSource, Sample, SampleBuffer, SourceCounters};
pub use units::{LengthUnit, UnitScale};
