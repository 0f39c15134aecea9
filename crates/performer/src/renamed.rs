//! The stand-in's motion on another convention's skeleton: its joints renamed by
//! [`Convention::spell`], with the joints that convention adds (Mixamo's `HeadTop_End`, eyes,
//! fingers and toe ends; CMU's `lhand`/`LFingers`/`LThumb`; cgspeed's finger base and thumb)
//! and without those it lacks (`MocapBank`'s toes: its ankle ends in a site straight down). The
//! added joints keep their rest pose; every other joint moves as the stand-in's does, so the
//! same performance can be written as BVH in every naming the character must understand.

use glam::{Quat, Vec3};
use kdcap_mocap::naming::{Convention, HumanoidBone, Limb, Side};
use kdcap_mocap::{Channel, Clip, ClipError, Joint, Pose, Skeleton};

use crate::Performance;
use crate::skeleton::joint;

/// The humanoid bone each stand-in joint plays, in [`crate::JOINT_NAMES`] order.
fn standin_bone(j: usize) -> HumanoidBone {
    let limbs = [
        (joint::SHOULDER, Limb::Shoulder),
        (joint::ARM, Limb::UpperArm),
        (joint::FOREARM, Limb::LowerArm),
        (joint::HAND, Limb::Hand),
        (joint::UP_LEG, Limb::UpperLeg),
        (joint::LEG, Limb::LowerLeg),
        (joint::FOOT, Limb::Foot),
        (joint::TOE, Limb::Toes),
    ];
    for (pair, limb) in limbs {
        if let Some(s) = pair.iter().position(|&p| p == j) {
            let side = if s == 0 { Side::Left } else { Side::Right };
            return HumanoidBone::Limb(side, limb);
        }
    }
    match j {
        joint::SPINE => HumanoidBone::Spine,
        joint::CHEST => HumanoidBone::Chest,
        joint::NECK => HumanoidBone::Neck,
        joint::HEAD => HumanoidBone::Head,
        _ => HumanoidBone::Hips,
    }
}

/// A joint a convention adds below a stand-in joint (or below the extra before it).
struct Extra {
    name: String,
    below_previous: bool,
    offset: Vec3,
    end_site: Option<Vec3>,
}

impl Extra {
    fn new(name: String, below_previous: bool, offset: Vec3, end_site: Option<Vec3>) -> Self {
        Self {
            name,
            below_previous,
            offset,
            end_site,
        }
    }
}

/// The joints `convention` adds below the joint playing `bone`, whose stand-in end site is
/// `end` (head top, fingertip or toe tip direction and length).
fn extras(convention: Convention, bone: HumanoidBone, end: Vec3) -> Vec<Extra> {
    let side_of = |side: Side| (side.word(), &side.word()[..1]);
    let thumb = |name: String| Extra::new(name, false, end * 0.2 + Vec3::Z * 0.02, Some(end * 0.3));
    match (convention, bone) {
        (Convention::Mixamo, HumanoidBone::Head) => {
            let eye = |side: Side| {
                let x = if side == Side::Left { 0.032 } else { -0.032 };
                Extra::new(
                    format!("mixamorig:{}Eye", side.word()),
                    false,
                    Vec3::new(x, end.length() * 0.45, 0.08),
                    Some(Vec3::Z * 0.02),
                )
            };
            vec![
                Extra::new("mixamorig:HeadTop_End".into(), false, end, Some(end * 0.1)),
                eye(Side::Left),
                eye(Side::Right),
            ]
        }
        (Convention::Mixamo, HumanoidBone::Limb(side, Limb::Hand)) => {
            let (word, _) = side_of(side);
            vec![
                Extra::new(
                    format!("mixamorig:{word}HandIndex1"),
                    false,
                    end * 0.5,
                    None,
                ),
                Extra::new(
                    format!("mixamorig:{word}HandIndex2"),
                    true,
                    end * 0.25,
                    None,
                ),
                Extra::new(
                    format!("mixamorig:{word}HandIndex3"),
                    true,
                    end * 0.15,
                    Some(end * 0.1),
                ),
                thumb(format!("mixamorig:{word}HandThumb1")),
            ]
        }
        (Convention::Mixamo, HumanoidBone::Limb(side, Limb::Toes)) => vec![Extra::new(
            format!("mixamorig:{}Toe_End", side.word()),
            false,
            end,
            Some(end * 0.1),
        )],
        (Convention::Cmu, HumanoidBone::Limb(side, Limb::Hand)) => {
            let (_, letter) = side_of(side);
            vec![
                Extra::new(
                    format!("{}hand", letter.to_ascii_lowercase()),
                    false,
                    end * 0.3,
                    None,
                ),
                Extra::new(format!("{letter}Fingers"), true, end * 0.4, Some(end * 0.3)),
                thumb(format!("{letter}Thumb")),
            ]
        }
        (Convention::Cgspeed, HumanoidBone::Limb(side, Limb::Hand)) => {
            let (word, letter) = side_of(side);
            vec![
                Extra::new(format!("{word}FingerBase"), false, end * 0.45, None),
                Extra::new(
                    format!("{word}HandIndex1"),
                    true,
                    end * 0.35,
                    Some(end * 0.2),
                ),
                thumb(format!("{letter}Thumb")),
            ]
        }
        _ => Vec::new(),
    }
}

/// The stand-in skeleton respelled for one convention, and where each joint's motion comes
/// from.
#[derive(Debug, Clone, PartialEq)]
pub struct RenamedSkeleton {
    skeleton: Skeleton,
    /// The stand-in joint each joint moves as; `None` for an added joint (kept at rest).
    source: Vec<Option<usize>>,
}

impl RenamedSkeleton {
    /// The stand-in skeleton `standin` ([`crate::humanoid_skeleton`]) as `convention` spells it.
    pub fn new(standin: &Skeleton, convention: Convention) -> Self {
        let mut joints: Vec<Joint> = Vec::new();
        let mut source = Vec::new();
        let mut index_of: Vec<Option<usize>> = vec![None; standin.joint_count()];
        let rotations = || vec![Channel::Zrotation, Channel::Xrotation, Channel::Yrotation];
        for (j, original) in standin.joints.iter().enumerate() {
            let bone = standin_bone(j);
            if matches!(bone, HumanoidBone::Limb(_, Limb::Toes)) && !convention.has_toes() {
                // No toe joint: the ankle ends in a site straight down to the floor.
                if let Some(foot) = original.parent.and_then(|p| index_of[p]) {
                    let joint: &mut Joint = &mut joints[foot];
                    joint.end_site = Some(Vec3::NEG_Y * original.offset.y.abs());
                }
                continue;
            }
            let parent = original.parent.and_then(|p| index_of[p]);
            let end = original.end_site.unwrap_or(Vec3::ZERO);
            let added = extras(convention, bone, end);
            index_of[j] = Some(joints.len());
            joints.push(Joint {
                name: convention.spell(bone),
                parent,
                offset: original.offset,
                channels: original.channels.clone(),
                end_site: if added.is_empty() {
                    original.end_site
                } else {
                    None
                },
            });
            source.push(Some(j));
            let own = joints.len() - 1;
            for extra in added {
                let parent = if extra.below_previous {
                    joints.len() - 1
                } else {
                    own
                };
                joints.push(Joint {
                    name: extra.name,
                    parent: Some(parent),
                    offset: extra.offset,
                    channels: rotations(),
                    end_site: extra.end_site,
                });
                source.push(None);
            }
        }
        Self {
            skeleton: Skeleton { joints },
            source,
        }
    }

    /// The respelled skeleton.
    pub fn skeleton(&self) -> &Skeleton {
        &self.skeleton
    }

    /// A stand-in pose on the respelled skeleton (added joints at rest).
    pub fn pose(&self, standin: &Pose) -> Pose {
        let (translations, rotations) = self
            .source
            .iter()
            .zip(&self.skeleton.joints)
            .map(|(source, joint)| match source {
                Some(j) => (standin.translations[*j], standin.rotations[*j]),
                None => (joint.offset, Quat::IDENTITY),
            })
            .unzip();
        Pose {
            translations,
            rotations,
        }
    }
}

impl Performance {
    /// The performance sampled at `rate_hz` as a clip on `convention`'s skeleton (see
    /// [`RenamedSkeleton`]).
    pub fn clip_on(&self, convention: Convention, rate_hz: f64) -> Result<Clip, ClipError> {
        let renamed = RenamedSkeleton::new(self.skeleton(), convention);
        let poses: Vec<Pose> = self
            .sample(rate_hz)
            .iter()
            .map(|pose| renamed.pose(pose))
            .collect();
        Clip::from_poses(renamed.skeleton().clone(), 1.0 / rate_hz, &poses)
    }
}

#[cfg(test)]
mod tests {
    use kdcap_mocap::naming::HumanoidMap;

    use super::*;
    use crate::{DEFAULT_HEIGHT_M, humanoid_skeleton};

    #[test]
    fn the_naming_module_reads_the_stand_in_and_every_respelling_alike() {
        let standin = humanoid_skeleton(DEFAULT_HEIGHT_M);
        let map = HumanoidMap::for_skeleton(&standin);
        for j in 0..standin.joint_count() {
            let bone = standin_bone(j);
            if !matches!(bone, HumanoidBone::Spine | HumanoidBone::Chest) {
                assert_eq!(map.joint(bone), Some(j), "{}", standin.joints[j].name);
            }
        }
        for convention in Convention::ALL {
            let renamed = RenamedSkeleton::new(&standin, convention);
            let map = HumanoidMap::for_skeleton(renamed.skeleton());
            for (j, source) in renamed.source.iter().enumerate() {
                let Some(bone) = source.map(standin_bone) else {
                    continue;
                };
                if !matches!(bone, HumanoidBone::Spine | HumanoidBone::Chest) {
                    let name = &renamed.skeleton().joints[j].name;
                    assert_eq!(map.joint(bone), Some(j), "{}: {name}", convention.name());
                }
            }
            // The rest pose is the stand-in's: every moving joint where the stand-in's is.
            let rest = Pose::rest(&standin);
            let world = rest.forward_kinematics(&standin);
            let renamed_world = renamed.pose(&rest).forward_kinematics(renamed.skeleton());
            for (j, source) in renamed.source.iter().enumerate() {
                if let Some(s) = source {
                    assert!(renamed_world.positions[j].distance(world.positions[*s]) < 1e-6);
                }
            }
        }
    }
}
