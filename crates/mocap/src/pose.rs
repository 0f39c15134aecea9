//! One frame of motion on a [`Skeleton`], and forward kinematics.

use glam::{Quat, Vec3};
use serde::{Deserialize, Serialize};

use crate::Skeleton;

/// The local state of every joint for one frame.
///
/// `translations[j]` is joint j's translation from its parent in the parent's frame (its OFFSET,
/// or its position channels where it has them — the root's is the root translation in the
/// world); `rotations[j]` is joint j's local rotation relative to its parent. Both are indexed
/// like [`Skeleton::joints`] and in the same units as the skeleton.
#[derive(Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// Local translation per joint; index 0 is the root translation in the world.
    pub translations: Vec<Vec3>,
    /// Local rotation per joint (unit quaternions).
    pub rotations: Vec<Quat>,
}

impl Clone for Pose {
    fn clone(&self) -> Self {
        Self {
            translations: self.translations.clone(),
            rotations: self.rotations.clone(),
        }
    }

    /// Copies `source` into this pose's own vectors (no allocation when they are large enough).
    fn clone_from(&mut self, source: &Self) {
        self.translations.clone_from(&source.translations);
        self.rotations.clone_from(&source.rotations);
    }
}

impl Pose {
    /// The rest pose of `skeleton`: offsets, identity rotations.
    pub fn rest(skeleton: &Skeleton) -> Self {
        Self {
            translations: skeleton.joints.iter().map(|j| j.offset).collect(),
            rotations: vec![Quat::IDENTITY; skeleton.joint_count()],
        }
    }

    /// The root translation (world, skeleton units).
    pub fn root_translation(&self) -> Vec3 {
        self.translations.first().copied().unwrap_or(Vec3::ZERO)
    }

    /// Whether every value is finite.
    pub fn is_finite(&self) -> bool {
        self.translations.iter().all(|t| t.is_finite())
            && self.rotations.iter().all(|q| q.is_finite())
    }

    /// Forward kinematics into `out` (resized as needed, no allocation once sized):
    /// world position and rotation of every joint. Joints are in parent-first order, so one
    /// pass suffices.
    pub fn forward_kinematics_into(&self, skeleton: &Skeleton, out: &mut WorldPose) {
        let n = skeleton.joint_count();
        out.positions.resize(n, Vec3::ZERO);
        out.rotations.resize(n, Quat::IDENTITY);
        for (j, joint) in skeleton.joints.iter().enumerate() {
            let local_t = self.translations.get(j).copied().unwrap_or(joint.offset);
            let local_r = self.rotations.get(j).copied().unwrap_or(Quat::IDENTITY);
            if let Some(p) = joint.parent {
                let parent_r = out.rotations[p];
                out.positions[j] = out.positions[p] + parent_r * local_t;
                out.rotations[j] = parent_r * local_r;
            } else {
                out.positions[j] = local_t;
                out.rotations[j] = local_r;
            }
        }
    }

    /// Forward kinematics: world position and rotation of every joint.
    pub fn forward_kinematics(&self, skeleton: &Skeleton) -> WorldPose {
        let mut out = WorldPose::default();
        self.forward_kinematics_into(skeleton, &mut out);
        out
    }
}

/// World-space joint transforms produced by [`Pose::forward_kinematics`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct WorldPose {
    /// World position of each joint, skeleton units.
    pub positions: Vec<Vec3>,
    /// World rotation of each joint.
    pub rotations: Vec<Quat>,
}
