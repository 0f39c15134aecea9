//! Targets for the servos from a mocap pose: forward kinematics on the character.

use glam::{Quat, Vec3};
use kdcap_mocap::{Pose, WorldPose};

use crate::CharacterSpec;

/// World pose of every segment's body frame (origin at the segment's joint).
#[derive(Debug, Default, PartialEq)]
pub struct SegmentPoses {
    /// Body-frame origin per segment (its joint with the parent), world, metres.
    pub origins_m: Vec<Vec3>,
    /// Body-frame rotation per segment, world.
    pub rotations: Vec<Quat>,
}

/// Servo targets for one mocap pose.
#[derive(Debug, Default, PartialEq)]
pub struct Targets {
    /// Segment poses by forward kinematics of the mocap pose on the character.
    pub poses: SegmentPoses,
    /// Target centre of mass per segment (p̂), world, metres.
    pub com_m: Vec<Vec3>,
    /// Target relative rotation per joint (q̂): segment `j`'s rotation relative to its parent,
    /// in the parent's body frame; identity at index 0 (the root has no joint).
    pub joint_rotations: Vec<Quat>,
}

// Clone by hand: `clone_from` reuses the vectors (the derived one reallocates them), so
// copying targets every physics step allocates nothing once warm.
impl Clone for SegmentPoses {
    fn clone(&self) -> Self {
        Self {
            origins_m: self.origins_m.clone(),
            rotations: self.rotations.clone(),
        }
    }

    fn clone_from(&mut self, source: &Self) {
        self.origins_m.clone_from(&source.origins_m);
        self.rotations.clone_from(&source.rotations);
    }
}

impl Clone for Targets {
    fn clone(&self) -> Self {
        Self {
            poses: self.poses.clone(),
            com_m: self.com_m.clone(),
            joint_rotations: self.joint_rotations.clone(),
        }
    }

    fn clone_from(&mut self, source: &Self) {
        self.poses.clone_from(&source.poses);
        self.com_m.clone_from(&source.com_m);
        self.joint_rotations.clone_from(&source.joint_rotations);
    }
}

/// Target velocities, by finite difference of two [`Targets`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TargetVelocities {
    /// Velocity of each target COM (ṗ̂), world, m/s.
    pub com_m_per_s: Vec<Vec3>,
    /// Relative angular velocity per joint (q̇̂), in the parent's body frame, rad/s; zero at
    /// index 0.
    pub joint_angular_velocity_rad_per_s: Vec<Vec3>,
    /// World angular velocity of each target segment, rad/s.
    pub segment_angular_velocity_rad_per_s: Vec<Vec3>,
}

/// The rotation vector (axis × angle, radians) of `q`, taking the short way round.
pub fn rotation_vector(q: Quat) -> Vec3 {
    let q = if q.w < 0.0 { -q } else { q };
    let (axis, angle) = q.to_axis_angle();
    if angle.is_finite() && axis.is_finite() {
        axis * angle
    } else {
        Vec3::ZERO
    }
}

impl Targets {
    /// Moves every target by `offset_m` (world, metres), e.g. to lift the feet onto the floor.
    pub fn translate(&mut self, offset_m: Vec3) {
        for p in self.poses.origins_m.iter_mut().chain(&mut self.com_m) {
            *p += offset_m;
        }
    }
}

impl CharacterSpec {
    /// The lowest point of any segment's shape with the segments at `poses`, world y, metres.
    pub fn lowest_point_y_m(&self, poses: &SegmentPoses) -> f32 {
        self.segments
            .iter()
            .zip(&poses.origins_m)
            .zip(&poses.rotations)
            .map(|((seg, origin), rotation)| seg.lowest_point_y_m(*origin, *rotation))
            .fold(f32::INFINITY, f32::min)
    }

    /// Forward kinematics of `pose` (skeleton units) on the character: each segment's world
    /// rotation is its frame joint's, the root sits at the pelvis joint, and every other
    /// segment at its anchor on the parent. `scratch` keeps the mocap FK between calls.
    pub fn targets_into(&self, pose: &Pose, scratch: &mut WorldPose, out: &mut Targets) {
        pose.forward_kinematics_into(&self.skeleton, scratch);
        let n = self.segments.len();
        out.poses.origins_m.resize(n, Vec3::ZERO);
        out.poses.rotations.resize(n, Quat::IDENTITY);
        out.com_m.resize(n, Vec3::ZERO);
        out.joint_rotations.resize(n, Quat::IDENTITY);
        for (s, seg) in self.segments.iter().enumerate() {
            let rotation = scratch.rotations[seg.frame_joint].normalize();
            let origin = if let Some(p) = seg.parent {
                out.joint_rotations[s] = (out.poses.rotations[p].inverse() * rotation).normalize();
                out.poses.origins_m[p] + out.poses.rotations[p] * seg.anchor_in_parent_m
            } else {
                out.joint_rotations[s] = Quat::IDENTITY;
                scratch.positions[seg.start_joint] * self.metres_per_unit
            };
            out.poses.origins_m[s] = origin;
            out.poses.rotations[s] = rotation;
            out.com_m[s] = origin + rotation * seg.com_in_body_m;
        }
    }

    /// [`CharacterSpec::targets_into`], allocating.
    pub fn targets(&self, pose: &Pose) -> Targets {
        let mut out = Targets::default();
        self.targets_into(pose, &mut WorldPose::default(), &mut out);
        out
    }
}

impl TargetVelocities {
    /// Velocities that carry `previous` to `next` in `dt_s` seconds.
    pub fn from_difference(previous: &Targets, next: &Targets, dt_s: f32) -> Self {
        let mut out = Self::default();
        out.set_from_difference(previous, next, dt_s);
        out
    }

    /// [`TargetVelocities::from_difference`] into `self` (no allocation once sized).
    pub fn set_from_difference(&mut self, previous: &Targets, next: &Targets, dt_s: f32) {
        let inv_dt = if dt_s > 0.0 { 1.0 / dt_s } else { 0.0 };
        let n = next.com_m.len().min(previous.com_m.len());
        self.com_m_per_s.clear();
        self.joint_angular_velocity_rad_per_s.clear();
        self.segment_angular_velocity_rad_per_s.clear();
        for s in 0..n {
            self.com_m_per_s
                .push((next.com_m[s] - previous.com_m[s]) * inv_dt);
            let rel = next.joint_rotations[s] * previous.joint_rotations[s].inverse();
            self.joint_angular_velocity_rad_per_s
                .push(rotation_vector(rel) * inv_dt);
            let abs = next.poses.rotations[s] * previous.poses.rotations[s].inverse();
            self.segment_angular_velocity_rad_per_s
                .push(rotation_vector(abs) * inv_dt);
        }
    }

    /// All-zero velocities for `n` segments (a held pose).
    pub fn zero(n: usize) -> Self {
        Self {
            com_m_per_s: vec![Vec3::ZERO; n],
            joint_angular_velocity_rad_per_s: vec![Vec3::ZERO; n],
            segment_angular_velocity_rad_per_s: vec![Vec3::ZERO; n],
        }
    }
}
