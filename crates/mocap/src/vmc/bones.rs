//! Which skeleton joint a VMC (Unity humanoid) bone drives, by the naming conventions of
//! [`crate::naming`].

use std::collections::HashMap;

use crate::Skeleton;
use crate::naming::{HumanoidBone, HumanoidMap};

/// The bone ↔ joint assignment for one skeleton, built once.
///
/// Humanoid bone names resolve through [`HumanoidMap`] (CMU, Mixamo, `MocapBank`, Unity and
/// Blender names: see [`crate::naming`]); any other bone name (fingers, eyes, custom bones)
/// resolves to the joint of exactly that name, if it is not a joint already given to a
/// humanoid bone.
#[derive(Debug, Clone)]
pub struct BoneMap {
    joint_of_bone: HashMap<String, usize>,
    bone_of_joint: Vec<Option<String>>,
}

impl BoneMap {
    /// The assignment for `skeleton`.
    pub fn for_skeleton(skeleton: &Skeleton) -> Self {
        let mut bone_of_joint: Vec<Option<String>> = vec![None; skeleton.joint_count()];
        let mut joint_of_bone = HashMap::new();
        for &(bone, j) in HumanoidMap::for_skeleton(skeleton).bones() {
            let name = bone.unity_name();
            bone_of_joint[j] = Some(name.clone());
            joint_of_bone.insert(name, j);
        }
        for (j, joint) in skeleton.joints.iter().enumerate() {
            let taken = bone_of_joint[j].is_some();
            let humanoid = HumanoidBone::from_unity_name(&joint.name).is_some();
            if !taken && !humanoid && !joint_of_bone.contains_key(&joint.name) {
                bone_of_joint[j] = Some(joint.name.clone());
                joint_of_bone.insert(joint.name.clone(), j);
            }
        }
        Self {
            joint_of_bone,
            bone_of_joint,
        }
    }

    /// The joint a received bone name drives, if any.
    pub fn joint_for_bone(&self, bone: &str) -> Option<usize> {
        self.joint_of_bone.get(bone).copied()
    }

    /// The bone name to send for `joint` (its humanoid name, else its own name), if it has one.
    pub fn bone_for_joint(&self, joint: usize) -> Option<&str> {
        self.bone_of_joint.get(joint)?.as_deref()
    }

    /// Whether the humanoid `Hips` bone was found (VMC's root bone).
    pub fn hips_joint(&self) -> Option<usize> {
        self.joint_for_bone("Hips")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Joint;
    use glam::Vec3;

    fn skeleton(names: &[&str]) -> Skeleton {
        Skeleton {
            joints: names
                .iter()
                .enumerate()
                .map(|(i, n)| Joint {
                    name: (*n).into(),
                    parent: i.checked_sub(1),
                    offset: Vec3::ZERO,
                    channels: vec![],
                    end_site: None,
                })
                .collect(),
        }
    }

    #[test]
    fn cmu_names_map_with_the_collar_as_shoulder() {
        let s = skeleton(&[
            "Hips",
            "LHipJoint",
            "LeftHip",
            "LeftKnee",
            "LeftAnkle",
            "LeftToe",
            "lowerback",
            "Chest",
            "Chest2",
            "lowerneck",
            "Neck",
            "Head",
            "LeftCollar",
            "LeftShoulder",
            "LeftElbow",
            "LeftWrist",
            "lhand",
        ]);
        let m = BoneMap::for_skeleton(&s);
        let j = |bone| m.joint_for_bone(bone).map(|j| s.joints[j].name.as_str());
        assert_eq!(j("Hips"), Some("Hips"));
        assert_eq!(j("Spine"), Some("lowerback"));
        assert_eq!(j("Chest"), Some("Chest"));
        assert_eq!(j("UpperChest"), Some("Chest2"));
        assert_eq!(j("LeftUpperLeg"), Some("LeftHip"));
        assert_eq!(j("LeftLowerLeg"), Some("LeftKnee"));
        assert_eq!(j("LeftFoot"), Some("LeftAnkle"));
        assert_eq!(j("LeftToes"), Some("LeftToe"));
        assert_eq!(j("LeftShoulder"), Some("LeftCollar"));
        assert_eq!(j("LeftUpperArm"), Some("LeftShoulder"));
        assert_eq!(j("LeftLowerArm"), Some("LeftElbow"));
        assert_eq!(j("LeftHand"), Some("LeftWrist"));
        // Non-humanoid joints go by their own names; the sender uses the same assignment.
        assert_eq!(j("LHipJoint"), Some("LHipJoint"));
        assert_eq!(m.bone_for_joint(13), Some("LeftUpperArm"));
        assert_eq!(m.bone_for_joint(12), Some("LeftShoulder"));
        assert_eq!(m.bone_for_joint(16), Some("lhand"));
    }

    #[test]
    fn performer_and_mixamo_names_map() {
        let s = skeleton(&[
            "Hips",
            "Spine",
            "Chest",
            "Neck",
            "Head",
            "LeftShoulder",
            "LeftArm",
            "LeftForeArm",
            "LeftHand",
            "mixamorig:RightUpLeg",
            "RightLeg",
            "RightFoot",
            "RightToeBase",
        ]);
        let m = BoneMap::for_skeleton(&s);
        let j = |bone| m.joint_for_bone(bone).map(|j| s.joints[j].name.as_str());
        assert_eq!(j("LeftShoulder"), Some("LeftShoulder"));
        assert_eq!(j("LeftUpperArm"), Some("LeftArm"));
        assert_eq!(j("LeftLowerArm"), Some("LeftForeArm"));
        assert_eq!(j("RightUpperLeg"), Some("mixamorig:RightUpLeg"));
        assert_eq!(j("RightLowerLeg"), Some("RightLeg"));
        assert_eq!(j("RightToes"), Some("RightToeBase"));
        assert_eq!(j("UpperChest"), None);
        assert_eq!(j("NoSuchBone"), None);
        for joint in 0..s.joint_count() {
            let bone = m.bone_for_joint(joint).unwrap();
            assert_eq!(m.joint_for_bone(bone), Some(joint), "{bone}");
        }
    }
}
