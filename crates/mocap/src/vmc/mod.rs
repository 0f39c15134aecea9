//! The VMC protocol (Virtual Motion Capture, <https://protocol.vmc.info>): OSC 1.0 over UDP,
//! `/VMC/Ext/Root/Pos` and `/VMC/Ext/Bone/Pos` messages (name, position x y z, quaternion
//! x y z w) in Unity's coordinates, a frame closed by `/VMC/Ext/OK` or by the end of its bundle.
//!
//! [`VmcReceiver`] is a [`LiveSource`](crate::LiveSource); [`VmcSender`] streams poses the same
//! way. Both map VMC's humanoid bone names onto a skeleton's joints with a [`BoneMap`].
//!
//! # Coordinates
//! Unity is left-handed (X right, Y up, Z forward); kdcap is right-handed, Y up. [`VmcAxes`]
//! says how to convert, and the same (self-inverse) conversion is applied by the sender:
//! - [`VmcAxes::MirrorX`] (default): positions `(x, y, z) → (−x, y, z)`, quaternions
//!   `(x, y, z, w) → (x, −y, −z, w)`. A performer facing Unity's +Z still faces +Z, the way
//!   BVH characters face.
//! - [`VmcAxes::MirrorZ`]: `(x, y, z) → (x, y, −z)`, `(x, y, z, w) → (−x, −y, z, w)`.
//! - [`VmcAxes::AsIs`]: no change, for senders that already use kdcap's frame.
//!
//! Rotations are applied as each joint's local rotation as they are: this is exact when the
//! skeleton's rest pose is the sender's (e.g. a stream from `kdcap mocap stream --format vmc`);
//! retargeting between different rest poses is not done here. Positions are metres and are
//! converted with [`VmcConfig::skeleton_units_per_metre`]; only the root's (Root/Pos composed
//! with the Hips bone) is used, other joints keep their skeleton offsets.

mod bones;
mod receiver;
mod sender;

use glam::{Quat, Vec3};
use serde::{Deserialize, Serialize};

pub use bones::BoneMap;
pub use receiver::VmcReceiver;
pub use sender::{MAX_DATAGRAM_BYTES, VmcSender};

/// The OSC address of the avatar root transform.
pub const ROOT_ADDRESS: &str = "/VMC/Ext/Root/Pos";
/// The OSC address of one bone's local transform.
pub const BONE_ADDRESS: &str = "/VMC/Ext/Bone/Pos";
/// The OSC address that closes a frame.
pub const OK_ADDRESS: &str = "/VMC/Ext/OK";
/// The OSC address of the sender's time (seconds).
pub const TIME_ADDRESS: &str = "/VMC/Ext/T";

/// How VMC's (Unity's left-handed) coordinates map onto kdcap's right-handed, Y-up frame.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum VmcAxes {
    /// No conversion: the sender already uses kdcap's frame.
    AsIs,
    /// Mirror the X axis (the default; keeps the performer facing +Z).
    #[default]
    MirrorX,
    /// Mirror the Z axis.
    MirrorZ,
}

impl VmcAxes {
    /// Converts a position (the conversion is its own inverse).
    pub fn position(self, p: Vec3) -> Vec3 {
        match self {
            Self::AsIs => p,
            Self::MirrorX => Vec3::new(-p.x, p.y, p.z),
            Self::MirrorZ => Vec3::new(p.x, p.y, -p.z),
        }
    }

    /// Converts a rotation (the conversion is its own inverse): a rotation about axis `a` by
    /// angle θ becomes a rotation about the mirrored axis by −θ, i.e. the reflected rotation
    /// M R M.
    pub fn rotation(self, q: Quat) -> Quat {
        match self {
            Self::AsIs => q,
            Self::MirrorX => Quat::from_xyzw(q.x, -q.y, -q.z, q.w),
            Self::MirrorZ => Quat::from_xyzw(-q.x, -q.y, q.z, q.w),
        }
    }
}

/// Settings shared by [`VmcReceiver`] and [`VmcSender`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct VmcConfig {
    /// The coordinate conversion from VMC's frame.
    pub axes: VmcAxes,
    /// Skeleton units per metre (1 for skeletons in metres; about 17.7 for CMU's unscaled
    /// files at 0.0565 m per unit). VMC positions are metres.
    pub skeleton_units_per_metre: f32,
}

impl VmcConfig {
    /// Checks that the unit scale is a positive finite number.
    pub fn validate(&self) -> std::io::Result<()> {
        let units = self.skeleton_units_per_metre;
        if units.is_finite() && units > 0.0 {
            Ok(())
        } else {
            Err(std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                format!("skeleton units per metre must be positive and finite, got {units}"),
            ))
        }
    }
}

impl Default for VmcConfig {
    fn default() -> Self {
        Self {
            axes: VmcAxes::default(),
            skeleton_units_per_metre: 1.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mirroring_is_a_reflection_of_the_rotation() {
        let q = Quat::from_axis_angle(Vec3::new(0.3, -0.5, 0.8).normalize(), 1.1);
        let v = Vec3::new(0.2, 0.7, -1.3);
        for (axes, mirror) in [
            (VmcAxes::MirrorX, Vec3::new(-1.0, 1.0, 1.0)),
            (VmcAxes::MirrorZ, Vec3::new(1.0, 1.0, -1.0)),
        ] {
            // Rotating a mirrored vector with the converted rotation = mirroring the rotated one.
            let converted = axes.rotation(q) * (v * mirror);
            let expected = (q * v) * mirror;
            assert!(
                converted.distance(expected) < 1e-5,
                "{axes:?}: {converted} vs {expected}"
            );
            assert_eq!(axes.rotation(axes.rotation(q)), q);
            assert_eq!(axes.position(axes.position(v)), v);
            assert_eq!(axes.position(v), v * mirror);
        }
        assert_eq!(VmcAxes::AsIs.rotation(q), q);
    }

    #[test]
    fn unit_scales_must_be_positive() {
        assert!(VmcConfig::default().validate().is_ok());
        for bad in [0.0, -1.0, f32::NAN, f32::INFINITY] {
            let config = VmcConfig {
                skeleton_units_per_metre: bad,
                ..VmcConfig::default()
            };
            assert!(config.validate().is_err(), "{bad}");
            assert!(
                VmcReceiver::bind("127.0.0.1:0", crate::Skeleton { joints: vec![] }, config)
                    .is_err()
            );
        }
    }
}
