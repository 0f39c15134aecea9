//! The simulated motion of a character as a pose on its input skeleton.
//!
//! The rule (see `FORMAT.md`): every segment's body rotation is the world rotation of its
//! frame joint ([`kdcap_physics::SegmentSpec::frame_joint`]), so each frame joint gets the
//! local rotation that gives it the body's world rotation under its (already converted)
//! parent. Every other joint — merged, zero-length, in-between and finger joints — keeps the
//! local rotation of the latest input sample, and non-root translations are the input's. The
//! root translation is set so that the pelvis segment's start joint lands on the pelvis
//! body's origin, in skeleton units (world metres ÷ the character's metres per unit, scale
//! included; the floor lift the scene applies to the performance is part of the motion).

use glam::{Quat, Vec3};
use kdcap_mocap::Pose;
use kdcap_physics::{CharacterSpec, SegmentPoses};

/// Converts a character's simulated segment poses to poses on its input skeleton.
#[derive(Debug, Clone)]
pub struct MotionConverter {
    /// Per joint, the segment whose frame joint it is.
    segment_of_joint: Vec<Option<usize>>,
    world_rotations: Vec<Quat>,
    world_positions: Vec<Vec3>,
}

impl MotionConverter {
    /// A converter for characters built as `spec`.
    pub fn new(spec: &CharacterSpec) -> Self {
        let n = spec.skeleton.joint_count();
        let mut segment_of_joint = vec![None; n];
        for (s, seg) in spec.segments.iter().enumerate() {
            if let Some(slot) = segment_of_joint.get_mut(seg.frame_joint) {
                slot.get_or_insert(s);
            }
        }
        Self {
            segment_of_joint,
            world_rotations: vec![Quat::IDENTITY; n],
            world_positions: vec![Vec3::ZERO; n],
        }
    }

    /// The pose of the simulated `bodies` on `spec`'s skeleton into `out`; `input` (the latest
    /// input pose, one entry per joint) gives the joints no segment drives.
    pub fn convert_into(
        &mut self,
        spec: &CharacterSpec,
        bodies: &SegmentPoses,
        input: &Pose,
        out: &mut Pose,
    ) {
        let skeleton = &spec.skeleton;
        out.translations.clone_from(&input.translations);
        out.rotations.clone_from(&input.rotations);
        for (j, joint) in skeleton.joints.iter().enumerate() {
            let (parent_rotation, parent_position) =
                joint.parent.map_or((Quat::IDENTITY, Vec3::ZERO), |p| {
                    (self.world_rotations[p], self.world_positions[p])
                });
            let driven = self.segment_of_joint[j].and_then(|s| bodies.rotations.get(s));
            let world = match driven {
                Some(body) => {
                    let body = body.normalize();
                    out.rotations[j] = (parent_rotation.inverse() * body).normalize();
                    body
                }
                None => parent_rotation * out.rotations[j],
            };
            self.world_rotations[j] = world;
            self.world_positions[j] = parent_position + parent_rotation * out.translations[j];
        }
        // Move the root so that the pelvis joint sits on the pelvis body's origin.
        if let (Some(pelvis), Some(origin)) = (spec.segments.first(), bodies.origins_m.first()) {
            let target = *origin / spec.metres_per_unit;
            let offset = target - self.world_positions[pelvis.start_joint];
            if let Some(root) = out.translations.first_mut() {
                *root += offset;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use kdcap_mocap::Skeleton;
    use kdcap_physics::BuildOptions;

    use super::*;

    /// The stand-in performer's skeleton, in metres.
    fn spec() -> CharacterSpec {
        let skeleton = kdcap_performer::humanoid_skeleton(kdcap_performer::DEFAULT_HEIGHT_M);
        CharacterSpec::from_skeleton(&skeleton, 1.0, &BuildOptions::default()).unwrap()
    }

    /// A pose with some rotation on every joint.
    fn bent(skeleton: &Skeleton) -> Pose {
        let mut pose = Pose::rest(skeleton);
        pose.translations[0] = Vec3::new(0.3, 0.9, -0.2);
        for (j, r) in pose.rotations.iter_mut().enumerate() {
            let a = 0.1 + 0.05 * j as f32;
            *r = Quat::from_euler(glam::EulerRot::YXZ, a, -0.5 * a, 0.3 * a);
        }
        pose
    }

    #[test]
    fn the_targets_of_a_pose_convert_back_to_that_pose() {
        let spec = spec();
        let pose = bent(&spec.skeleton);
        let targets = spec.targets(&pose);
        let mut converter = MotionConverter::new(&spec);
        let mut out = Pose::rest(&spec.skeleton);
        // The input for the joints without a segment: the pose itself.
        converter.convert_into(&spec, &targets.poses, &pose, &mut out);
        let a = pose.forward_kinematics(&spec.skeleton);
        let b = out.forward_kinematics(&spec.skeleton);
        for (p, q) in a.positions.iter().zip(&b.positions) {
            assert!(p.distance(*q) < 1e-5, "{p} vs {q}");
        }
        for (p, q) in a.rotations.iter().zip(&b.rotations) {
            assert!(p.dot(*q).abs() > 1.0 - 1e-6, "{p} vs {q}");
        }
    }

    #[test]
    fn frame_joints_follow_the_bodies_and_the_rest_keep_the_input() {
        let spec = spec();
        let input = Pose::rest(&spec.skeleton);
        // Bodies posed by another pose: frame joints must take their rotations.
        let moved = bent(&spec.skeleton);
        let bodies = spec.targets(&moved).poses;
        let mut converter = MotionConverter::new(&spec);
        let mut out = Pose::rest(&spec.skeleton);
        converter.convert_into(&spec, &bodies, &input, &mut out);
        let world = out.forward_kinematics(&spec.skeleton);
        let mut driven = vec![false; spec.skeleton.joint_count()];
        for (s, seg) in spec.segments.iter().enumerate() {
            driven[seg.frame_joint] = true;
            let r = world.rotations[seg.frame_joint];
            assert!(
                r.dot(bodies.rotations[s]).abs() > 1.0 - 1e-6,
                "{:?}",
                seg.kind
            );
        }
        let pelvis = &spec.segments[0];
        let at = world.positions[pelvis.start_joint] * spec.metres_per_unit;
        assert!(at.distance(bodies.origins_m[0]) < 1e-5);
        for (j, d) in driven.iter().enumerate() {
            if !d && j > 0 {
                assert_eq!(out.rotations[j], input.rotations[j], "joint {j}");
            }
        }
    }
}
