//! Conditioning settings, rejection reasons and their counters.

use serde::{Deserialize, Serialize};

use crate::SourceCounters;
use crate::conditioning::OneEuroConfig;

/// How strict conditioning is, and how it filters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ConditioningConfig {
    /// A sample whose capture time is further than this from `now` (older, or newer — a clock
    /// error) is stale, seconds. Default 0.05.
    pub freshness_window_s: f64,
    /// A sample whose rotation of any joint changed faster than this since the last accepted
    /// sample is implausible, rad/s. Default 40.
    pub max_angular_speed_rad_per_s: f32,
    /// What an implausible angular speed costs: the whole sample (default), or only the
    /// offending joints, which keep their last good rotation.
    pub angular_speed_policy: AngularSpeedPolicy,
    /// How far a quaternion's length may be from 1. Default 1e-3.
    pub unit_quaternion_tolerance: f32,
    /// The One Euro filter on rotations and the root translation; `None` passes accepted
    /// samples through unfiltered.
    pub filter: Option<OneEuroConfig>,
    /// The capture volume: a root further than this from the origin along any axis is
    /// rejected ([`Rejection::OutsideCaptureVolume`]), metres. Default 1000 (±1 km).
    pub capture_volume_half_extent_m: f32,
    /// Metres per unit of the skeleton the samples are on, to judge the capture volume; set by
    /// whoever knows the units (the scene, the server). Default 0.001 (millimetres, the
    /// smallest unit skeletons use), so an unknown unit never shrinks the volume below ±1 km.
    #[serde(skip)]
    pub metres_per_unit: f32,
}

impl Default for ConditioningConfig {
    fn default() -> Self {
        Self {
            freshness_window_s: 0.05,
            max_angular_speed_rad_per_s: 40.0,
            angular_speed_policy: AngularSpeedPolicy::RejectSample,
            unit_quaternion_tolerance: 1e-3,
            filter: Some(OneEuroConfig::default()),
            capture_volume_half_extent_m: 1000.0,
            metres_per_unit: 0.001,
        }
    }
}

/// What conditioning does with a sample in which some joint turned implausibly fast.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum AngularSpeedPolicy {
    /// Reject the sample ([`Rejection::AngularSpeed`]).
    #[default]
    RejectSample,
    /// Accept the sample but give the offending joints their last good rotation (counted in
    /// [`ConditionCounters::held_joints`]). Real captures glitch one joint at a time — CMU
    /// `131_02`'s right thumb flips by π within a frame — and this keeps the rest of the body live.
    HoldJoint,
}

/// Why a sample was thrown out.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, thiserror::Error)]
#[non_exhaustive]
pub enum Rejection {
    /// The pose does not have one translation and one rotation per skeleton joint.
    #[error("wrong joint set")]
    WrongJointSet,
    /// A translation, rotation or the capture time is NaN or infinite.
    #[error("non-finite value")]
    NonFinite,
    /// A rotation is not a unit quaternion.
    #[error("non-unit quaternion")]
    NonUnitQuaternion,
    /// The root is outside the capture volume
    /// ([`ConditioningConfig::capture_volume_half_extent_m`]).
    #[error("root outside the capture volume")]
    OutsideCaptureVolume,
    /// The sequence number was already accepted.
    #[error("duplicate sequence number")]
    Duplicate,
    /// The sequence number is older than the newest accepted one.
    #[error("out of order")]
    OutOfOrder,
    /// The capture time is outside the freshness window.
    #[error("stale")]
    Stale,
    /// Some joint turned faster than the plausible limit.
    #[error("implausible angular speed")]
    AngularSpeed,
}

/// Counts of what conditioning saw, cumulative; readable at any time.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct ConditionCounters {
    /// Samples accepted.
    pub accepted: u64,
    /// Rejected: wrong joint set.
    pub wrong_joint_set: u64,
    /// Rejected: NaN or infinite values.
    pub non_finite: u64,
    /// Rejected: a non-unit quaternion.
    pub non_unit_quaternion: u64,
    /// Rejected: the root outside the capture volume.
    pub outside_capture_volume: u64,
    /// Rejected: a sequence number already accepted.
    pub duplicate: u64,
    /// Rejected: a sequence number older than the newest accepted.
    pub out_of_order: u64,
    /// Rejected: capture time outside the freshness window.
    pub stale: u64,
    /// Rejected: implausible angular speed.
    pub angular_speed: u64,
    /// Joint rotations replaced by their last good value ([`AngularSpeedPolicy::HoldJoint`]).
    pub held_joints: u64,
    /// Samples accepted as a new start because the sender restarted its numbering.
    pub sender_restarts: u64,
    /// Sequence numbers skipped between consecutive accepted samples (lost or rejected).
    pub sequence_gaps: u64,
    /// Polls that brought no new accepted sample, so the last good one was held.
    pub held_polls: u64,
    /// From the source: datagrams or messages received.
    pub received: u64,
    /// From the source: undecodable datagrams or messages.
    pub malformed: u64,
    /// From the source: data for another skeleton.
    pub wrong_skeleton: u64,
}

impl ConditionCounters {
    /// Adds one to the counter of `rejection`.
    pub fn count(&mut self, rejection: Rejection) {
        let counter = match rejection {
            Rejection::WrongJointSet => &mut self.wrong_joint_set,
            Rejection::NonFinite => &mut self.non_finite,
            Rejection::NonUnitQuaternion => &mut self.non_unit_quaternion,
            Rejection::OutsideCaptureVolume => &mut self.outside_capture_volume,
            Rejection::Duplicate => &mut self.duplicate,
            Rejection::OutOfOrder => &mut self.out_of_order,
            Rejection::Stale => &mut self.stale,
            Rejection::AngularSpeed => &mut self.angular_speed,
        };
        *counter += 1;
    }

    /// These counters with the source's own filled in.
    #[must_use]
    pub fn with_source(mut self, source: SourceCounters) -> Self {
        self.received = source.received;
        self.malformed = source.malformed;
        self.wrong_skeleton = source.wrong_skeleton;
        self
    }

    /// All rejections by the conditioner (not counting the source's drops).
    pub fn rejected(&self) -> u64 {
        self.wrong_joint_set
            + self.non_finite
            + self.non_unit_quaternion
            + self.outside_capture_volume
            + self.duplicate
            + self.out_of_order
            + self.stale
            + self.angular_speed
    }
}
