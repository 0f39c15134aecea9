//! A recorded motion: a [`Skeleton`] and its raw channel values at a fixed frame time.

use glam::{Quat, Vec3};

use crate::euler::{joint_local_from_values, joint_values_from_local};
use crate::{Pose, Skeleton};

/// Why a [`Clip`] could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ClipError {
    /// The frame time is not a positive finite number of seconds.
    #[error("frame time must be a positive finite number of seconds, got {frame_time_s}")]
    FrameTime {
        /// The rejected frame time, seconds.
        frame_time_s: f64,
    },
    /// The value buffer does not hold whole frames.
    #[error("{value_count} values are not a whole number of frames of {channel_count} channels")]
    ValueCount {
        /// Values given.
        value_count: usize,
        /// Channels per frame.
        channel_count: usize,
    },
    /// A channel value is NaN, infinite, or beyond `f32` range (poses are `f32`).
    #[error("channel value {index} is not a finite number within f32 range")]
    NonFinite {
        /// Index into the value buffer.
        index: usize,
    },
    /// Resampling would produce more frames than allowed.
    #[error("resampling at {rate_hz} Hz would give more than {max} frames")]
    TooManyFrames {
        /// The requested rate, frames per second.
        rate_hz: f64,
        /// The most frames allowed.
        max: usize,
    },
    /// A joint's OFFSET or End Site is not finite.
    #[error("joint `{joint}` has a non-finite offset or end site")]
    NonFiniteSkeleton {
        /// The joint's name.
        joint: String,
    },
    /// A pose does not have one translation and one rotation per joint.
    #[error(
        "pose {frame} has {translations} translations and {rotations} rotations for {joints} joints"
    )]
    PoseJointCount {
        /// Index of the pose.
        frame: usize,
        /// Translations in that pose.
        translations: usize,
        /// Rotations in that pose.
        rotations: usize,
        /// Joints in the skeleton.
        joints: usize,
    },
    /// A pose holds NaN or infinite values.
    #[error("pose {frame} is not finite")]
    NonFinitePose {
        /// Index of the pose.
        frame: usize,
    },
    /// A joint's rotation channels repeat an axis, so a rotation cannot be written in them.
    #[error(
        "joint `{joint}` repeats a rotation axis in its channels; cannot write rotations in that layout"
    )]
    UnsupportedRotationChannels {
        /// The joint's name.
        joint: String,
    },
}

/// A motion clip: a skeleton, a frame time, and the raw channel values of every frame.
///
/// Values are stored exactly as read (file units and degrees, `f64`), row-major: frame `f` is
/// `values[f * channel_count .. (f + 1) * channel_count]`, channels in the skeleton's joint order
/// and each joint's file order. Keeping the raw values (rather than quaternions) makes
/// read → write → read exact. [`Clip::pose`] turns a frame into a [`Pose`].
#[derive(Debug, Clone, PartialEq)]
pub struct Clip {
    skeleton: Skeleton,
    frame_time_s: f64,
    channel_count: usize,
    values: Vec<f64>,
}

impl Clip {
    /// A clip from raw channel values (row-major, frames × [`Skeleton::channel_count`]).
    pub fn new(skeleton: Skeleton, frame_time_s: f64, values: Vec<f64>) -> Result<Self, ClipError> {
        if !(frame_time_s.is_finite() && frame_time_s > 0.0) {
            return Err(ClipError::FrameTime { frame_time_s });
        }
        let channel_count = skeleton.channel_count();
        let whole_frames = if channel_count == 0 {
            values.is_empty()
        } else {
            values.len().is_multiple_of(channel_count)
        };
        if !whole_frames {
            return Err(ClipError::ValueCount {
                value_count: values.len(),
                channel_count,
            });
        }
        if let Some(index) = values
            .iter()
            .position(|v| v.is_nan() || v.abs() > f64::from(f32::MAX))
        {
            return Err(ClipError::NonFinite { index });
        }
        let finite_joint =
            |j: &crate::Joint| j.offset.is_finite() && j.end_site.is_none_or(Vec3::is_finite);
        if let Some(joint) = skeleton.joints.iter().find(|j| !finite_joint(j)) {
            return Err(ClipError::NonFiniteSkeleton {
                joint: joint.name.clone(),
            });
        }
        Ok(Self {
            skeleton,
            frame_time_s,
            channel_count,
            values,
        })
    }

    /// A clip whose frames are `poses`, written as channel values in each joint's channel order.
    ///
    /// Translations go to the position channels (joints without them keep their OFFSET);
    /// rotations become Euler angles in the joint's rotation-channel order.
    pub fn from_poses(
        skeleton: Skeleton,
        frame_time_s: f64,
        poses: &[Pose],
    ) -> Result<Self, ClipError> {
        let channel_count = skeleton.channel_count();
        let joints = skeleton.joint_count();
        let mut values = vec![0.0; channel_count * poses.len()];
        for (frame, pose) in poses.iter().enumerate() {
            if pose.translations.len() != joints || pose.rotations.len() != joints {
                return Err(ClipError::PoseJointCount {
                    frame,
                    translations: pose.translations.len(),
                    rotations: pose.rotations.len(),
                    joints,
                });
            }
            if !pose.is_finite() {
                return Err(ClipError::NonFinitePose { frame });
            }
            let mut row = &mut values[frame * channel_count..(frame + 1) * channel_count];
            for (j, joint) in skeleton.joints.iter().enumerate() {
                let (mine, rest) = row.split_at_mut(joint.channels.len());
                joint_values_from_local(joint, pose.translations[j], pose.rotations[j], mine)
                    .map_err(|_| ClipError::UnsupportedRotationChannels {
                        joint: joint.name.clone(),
                    })?;
                row = rest;
            }
        }
        Self::new(skeleton, frame_time_s, values)
    }

    /// The skeleton, in file units.
    pub fn skeleton(&self) -> &Skeleton {
        &self.skeleton
    }

    /// Seconds between frames, exactly as given (e.g. the file's `Frame Time`).
    pub fn frame_time_s(&self) -> f64 {
        self.frame_time_s
    }

    /// Frames per second.
    pub fn frame_rate_hz(&self) -> f64 {
        1.0 / self.frame_time_s
    }

    /// Number of frames.
    pub fn frame_count(&self) -> usize {
        self.values
            .len()
            .checked_div(self.channel_count)
            .unwrap_or(0)
    }

    /// Length of the clip in seconds: frame count × frame time (the loop period when replayed).
    pub fn duration_s(&self) -> f64 {
        self.frame_count() as f64 * self.frame_time_s
    }

    /// Channels per frame.
    pub fn channel_count(&self) -> usize {
        self.channel_count
    }

    /// All channel values, row-major (frames × channels).
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The channel values of `frame`, if it exists.
    pub fn frame_values(&self, frame: usize) -> Option<&[f64]> {
        let start = frame.checked_mul(self.channel_count)?;
        self.values.get(start..start + self.channel_count)
    }

    /// The pose of `frame` (clamped to the last frame; the rest pose for a clip without frames).
    pub fn pose(&self, frame: usize) -> Pose {
        let mut pose = Pose::rest(&self.skeleton);
        self.pose_into(frame, &mut pose);
        pose
    }

    /// [`Clip::pose`] into `out`, resized as needed (no allocation once sized).
    pub fn pose_into(&self, frame: usize, out: &mut Pose) {
        let joints = self.skeleton.joint_count();
        out.translations.resize(joints, Vec3::ZERO);
        out.rotations.resize(joints, Quat::IDENTITY);
        let last = self.frame_count().checked_sub(1);
        let row = last.and_then(|last| self.frame_values(frame.min(last)));
        let mut rest = row.unwrap_or(&[]);
        for (j, joint) in self.skeleton.joints.iter().enumerate() {
            let (mine, tail) = rest.split_at(joint.channels.len().min(rest.len()));
            (out.translations[j], out.rotations[j]) = joint_local_from_values(joint, mine);
            rest = tail;
        }
    }

    /// The same motion with every length (offsets, end sites, position channels) multiplied by
    /// `scale` — e.g. a file's metres-per-unit to get a clip in metres. Fails when the
    /// scaled lengths leave `f32` range.
    pub fn scaled(&self, scale: f64) -> Result<Self, ClipError> {
        let mut values = self.values.clone();
        if self.channel_count > 0 {
            for row in values.chunks_exact_mut(self.channel_count) {
                let channels = self.skeleton.joints.iter().flat_map(|j| &j.channels);
                for (value, channel) in row.iter_mut().zip(channels) {
                    if channel.is_position() {
                        *value *= scale;
                    }
                }
            }
        }
        Self::new(
            self.skeleton.scaled(scale as f32),
            self.frame_time_s,
            values,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Channel, Joint};

    fn two_joint_skeleton() -> Skeleton {
        use Channel::{Xposition, Xrotation, Yposition, Yrotation, Zposition, Zrotation};
        Skeleton {
            joints: vec![
                Joint {
                    name: "Hips".into(),
                    parent: None,
                    offset: Vec3::ZERO,
                    channels: vec![
                        Xposition, Yposition, Zposition, Zrotation, Yrotation, Xrotation,
                    ],
                    end_site: None,
                },
                Joint {
                    name: "Head".into(),
                    parent: Some(0),
                    offset: Vec3::new(0.0, 12.0, 0.0),
                    channels: vec![Zrotation, Yrotation, Xrotation],
                    end_site: Some(Vec3::new(0.0, 3.0, 0.0)),
                },
            ],
        }
    }

    #[test]
    fn frames_and_duration_follow_the_values() {
        let clip = Clip::new(two_joint_skeleton(), 0.041_708_375_041_7, vec![0.0; 27]).unwrap();
        assert_eq!(clip.frame_count(), 3);
        assert_eq!(clip.frame_time_s(), 0.041_708_375_041_7);
        assert!((clip.duration_s() - 3.0 * 0.041_708_375_041_7).abs() < 1e-15);
        assert_eq!(clip.frame_values(2).unwrap().len(), 9);
        assert!(clip.frame_values(3).is_none());
    }

    #[test]
    fn bad_buffers_are_rejected() {
        assert!(matches!(
            Clip::new(two_joint_skeleton(), 0.01, vec![0.0; 10]),
            Err(ClipError::ValueCount {
                value_count: 10,
                channel_count: 9
            })
        ));
        assert!(matches!(
            Clip::new(two_joint_skeleton(), 0.0, vec![]),
            Err(ClipError::FrameTime { .. })
        ));
        let mut values = vec![0.0; 9];
        values[4] = f64::NAN;
        assert!(matches!(
            Clip::new(two_joint_skeleton(), 0.01, values),
            Err(ClipError::NonFinite { index: 4 })
        ));
    }

    #[test]
    fn pose_uses_position_channels_and_euler_order() {
        let values = vec![1.0, 91.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0];
        let clip = Clip::new(two_joint_skeleton(), 0.01, values).unwrap();
        let pose = clip.pose(0);
        assert_eq!(pose.translations[0], Vec3::new(1.0, 91.0, 1.0));
        assert_eq!(pose.translations[1], Vec3::new(0.0, 12.0, 0.0));
        let expected = Quat::from_rotation_z(5_f32.to_radians())
            * Quat::from_rotation_y(6_f32.to_radians())
            * Quat::from_rotation_x(7_f32.to_radians());
        assert!(pose.rotations[1].dot(expected).abs() > 1.0 - 1e-6);
        // Out-of-range frames clamp to the last one.
        assert_eq!(clip.pose(99), pose);
    }

    #[test]
    fn from_poses_inverts_pose() {
        let values = vec![
            1.0, 91.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, //
            -3.0, 85.0, 2.0, 120.0, -60.0, 170.0, -15.0, 30.0, -45.0,
        ];
        let clip = Clip::new(two_joint_skeleton(), 0.01, values).unwrap();
        let poses: Vec<Pose> = (0..2).map(|f| clip.pose(f)).collect();
        let rebuilt = Clip::from_poses(clip.skeleton().clone(), 0.01, &poses).unwrap();
        for f in 0..2 {
            let a = clip.pose(f).forward_kinematics(clip.skeleton());
            let b = rebuilt.pose(f).forward_kinematics(clip.skeleton());
            for (p, q) in a.positions.iter().zip(&b.positions) {
                assert!(p.distance(*q) < 1e-4, "{p} vs {q}");
            }
        }
        let wrong = Pose::rest(&Skeleton { joints: vec![] });
        assert!(matches!(
            Clip::from_poses(clip.skeleton().clone(), 0.01, &[wrong]),
            Err(ClipError::PoseJointCount { frame: 0, .. })
        ));
    }

    #[test]
    fn scaling_scales_lengths_not_angles() {
        let values = vec![1.0, 91.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0];
        let clip = Clip::new(two_joint_skeleton(), 0.01, values).unwrap();
        let scaled = clip.scaled(0.5).unwrap();
        assert_eq!(&scaled.values()[..6], &[0.5, 45.5, 0.5, 2.0, 3.0, 4.0]);
        assert_eq!(scaled.skeleton().joints[1].offset, Vec3::new(0.0, 6.0, 0.0));
        assert_eq!(
            scaled.skeleton().joints[1].end_site,
            Some(Vec3::new(0.0, 1.5, 0.0))
        );
        assert!(matches!(
            clip.scaled(1e300),
            Err(ClipError::NonFinite { index: 0 })
        ));
    }
}
