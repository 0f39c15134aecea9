//! The joint hierarchy of a motion-capture skeleton.

use glam::Vec3;
use serde::{Deserialize, Serialize};

/// One animated degree of freedom of a joint, as named in a BVH `CHANNELS` line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Channel {
    /// Translation along the parent's X axis, file units.
    Xposition,
    /// Translation along the parent's Y axis, file units.
    Yposition,
    /// Translation along the parent's Z axis, file units.
    Zposition,
    /// Rotation about the local X axis, degrees in files, radians in code.
    Xrotation,
    /// Rotation about the local Y axis.
    Yrotation,
    /// Rotation about the local Z axis.
    Zrotation,
}

impl Channel {
    /// Whether this channel is a translation.
    pub fn is_position(self) -> bool {
        matches!(self, Self::Xposition | Self::Yposition | Self::Zposition)
    }

    /// The axis index (0 = X, 1 = Y, 2 = Z).
    pub fn axis(self) -> usize {
        match self {
            Self::Xposition | Self::Xrotation => 0,
            Self::Yposition | Self::Yrotation => 1,
            Self::Zposition | Self::Zrotation => 2,
        }
    }

    /// The BVH spelling of the channel.
    pub fn bvh_name(self) -> &'static str {
        match self {
            Self::Xposition => "Xposition",
            Self::Yposition => "Yposition",
            Self::Zposition => "Zposition",
            Self::Xrotation => "Xrotation",
            Self::Yrotation => "Yrotation",
            Self::Zrotation => "Zrotation",
        }
    }
}

/// One joint of a [`Skeleton`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Joint {
    /// The joint's name as written in the file (`LeftKnee`, `Hips`, …).
    pub name: String,
    /// Index of the parent joint; `None` for the root (always index 0).
    pub parent: Option<usize>,
    /// Rest translation from the parent joint, in the parent's frame, file units.
    pub offset: Vec3,
    /// The animated channels of this joint, in file order.
    pub channels: Vec<Channel>,
    /// The `End Site` offset below this joint, if the file declares one, file units.
    pub end_site: Option<Vec3>,
}

/// A joint hierarchy: joints in depth-first file order, so every parent precedes its children
/// and joint 0 is the root.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Skeleton {
    /// The joints, parents first.
    pub joints: Vec<Joint>,
}

impl Skeleton {
    /// Number of joints (end sites are not joints).
    pub fn joint_count(&self) -> usize {
        self.joints.len()
    }

    /// Index of the joint called `name`, if any.
    pub fn find(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// Indices of the direct children of `joint`.
    pub fn children(&self, joint: usize) -> impl Iterator<Item = usize> + '_ {
        self.joints
            .iter()
            .enumerate()
            .filter(move |(_, j)| j.parent == Some(joint))
            .map(|(i, _)| i)
    }

    /// Total number of channels over all joints (values per frame).
    pub fn channel_count(&self) -> usize {
        self.joints.iter().map(|j| j.channels.len()).sum()
    }

    /// The same skeleton with every offset and end site multiplied by `scale`
    /// (for converting file units to metres).
    #[must_use]
    pub fn scaled(&self, scale: f32) -> Self {
        let mut out = self.clone();
        for joint in &mut out.joints {
            joint.offset *= scale;
            joint.end_site = joint.end_site.map(|e| e * scale);
        }
        out
    }
}
