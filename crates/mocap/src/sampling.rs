//! Sampling a [`Clip`] between frames and resampling it to another rate.

use crate::{Clip, ClipError, Pose};

/// The most frames [`Clip::resampled`] will produce (about 23 hours at 120 Hz).
pub const MAX_RESAMPLED_FRAMES: usize = 10_000_000;

/// What sampling does outside the clip's time span.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Wrap {
    /// Times before the first frame give the first frame, after the last frame the last.
    #[default]
    Clamp,
    /// Time wraps with period [`Clip::duration_s`] (frame count × frame time); between the last
    /// frame and the first the pose is interpolated like between any two frames.
    Loop,
}

/// Interpolates `a` towards `b` by `s` in 0..=1 into `out`: translations lerp, rotations
/// slerp (shortest arc).
pub fn interpolate_pose_into(a: &Pose, b: &Pose, s: f32, out: &mut Pose) {
    out.translations.clear();
    out.translations.extend(
        a.translations
            .iter()
            .zip(&b.translations)
            .map(|(p, q)| p.lerp(*q, s)),
    );
    out.rotations.clear();
    out.rotations.extend(
        a.rotations
            .iter()
            .zip(&b.rotations)
            .map(|(p, q)| p.slerp(*q, s).normalize()),
    );
}

impl Clip {
    /// The frames around `time_s` and the blend weight of the second, per `wrap`.
    fn bracket(&self, time_s: f64, wrap: Wrap) -> (usize, usize, f64) {
        let n = self.frame_count();
        if n < 2 || !time_s.is_finite() {
            return (0, 0, 0.0);
        }
        let position = time_s / self.frame_time_s();
        match wrap {
            Wrap::Clamp => {
                let position = position.clamp(0.0, (n - 1) as f64);
                let first = (position.floor() as usize).min(n - 2);
                (first, first + 1, (position - first as f64).clamp(0.0, 1.0))
            }
            Wrap::Loop => {
                let position = position.rem_euclid(n as f64);
                let first = (position.floor() as usize).min(n - 1);
                (
                    first,
                    (first + 1) % n,
                    (position - first as f64).clamp(0.0, 1.0),
                )
            }
        }
    }

    /// The pose at `time_s` seconds from the first frame (frame `f` is at `f × frame_time`),
    /// interpolated between the two nearest frames. A non-finite time gives the first frame.
    pub fn sample(&self, time_s: f64, wrap: Wrap) -> Pose {
        let (first, second, weight) = self.bracket(time_s, wrap);
        let a = self.pose(first);
        if weight == 0.0 {
            return a;
        }
        let b = self.pose(second);
        let mut out = Pose {
            translations: Vec::new(),
            rotations: Vec::new(),
        };
        interpolate_pose_into(&a, &b, weight as f32, &mut out);
        out
    }

    /// The clip resampled to `rate_hz` frames per second over the same time span (clamped at
    /// the end: the last new frame is at or before the last old one).
    pub fn resampled(&self, rate_hz: f64) -> Result<Self, ClipError> {
        let frame_time_s = 1.0 / rate_hz;
        if !(frame_time_s.is_finite() && frame_time_s > 0.0) {
            return Err(ClipError::FrameTime { frame_time_s });
        }
        if self.frame_count() == 0 {
            return Self::from_poses(self.skeleton().clone(), frame_time_s, &[]);
        }
        let span_s = (self.frame_count() - 1) as f64 * self.frame_time_s();
        // The small epsilon keeps a frame that lands on the end despite rounding.
        let last = (span_s * rate_hz + 1e-9).floor();
        if last >= MAX_RESAMPLED_FRAMES as f64 {
            return Err(ClipError::TooManyFrames {
                rate_hz,
                max: MAX_RESAMPLED_FRAMES,
            });
        }
        let poses: Vec<Pose> = (0..=last as usize)
            .map(|k| self.sample(k as f64 * frame_time_s, Wrap::Clamp))
            .collect();
        Self::from_poses(self.skeleton().clone(), frame_time_s, &poses)
    }
}

#[cfg(test)]
mod tests {
    use glam::{Quat, Vec3};

    use super::*;
    use crate::{Channel, Joint, Skeleton};

    /// One root joint with X position and Y rotation; frame f has x = 10 f, yaw = 30° f.
    fn ramp(frames: usize) -> Clip {
        let skeleton = Skeleton {
            joints: vec![Joint {
                name: "Root".into(),
                parent: None,
                offset: Vec3::ZERO,
                channels: vec![Channel::Xposition, Channel::Yrotation],
                end_site: None,
            }],
        };
        let values = (0..frames)
            .flat_map(|f| [10.0 * f as f64, 30.0 * f as f64])
            .collect();
        Clip::new(skeleton, 0.1, values).unwrap()
    }

    fn yaw_degrees(q: Quat) -> f32 {
        let (axis, angle) = q.to_axis_angle();
        (angle * axis.y.signum()).to_degrees()
    }

    #[test]
    fn between_frames_translation_lerps_and_rotation_slerps() {
        let clip = ramp(3);
        let pose = clip.sample(0.125, Wrap::Clamp);
        assert!((pose.translations[0].x - 12.5).abs() < 1e-4);
        assert!((yaw_degrees(pose.rotations[0]) - 37.5).abs() < 1e-3);
        // On a frame, exactly that frame.
        assert_eq!(clip.sample(0.1, Wrap::Clamp), clip.pose(1));
    }

    #[test]
    fn clamp_holds_the_ends() {
        let clip = ramp(3);
        assert_eq!(clip.sample(-5.0, Wrap::Clamp), clip.pose(0));
        assert_eq!(clip.sample(0.2, Wrap::Clamp), clip.pose(2));
        assert_eq!(clip.sample(9.0, Wrap::Clamp), clip.pose(2));
        assert_eq!(clip.sample(f64::NAN, Wrap::Clamp), clip.pose(0));
    }

    #[test]
    fn loop_wraps_through_the_first_frame() {
        let clip = ramp(3);
        // 0.25 s is halfway from the last frame (x = 20) back to the first (x = 0).
        let pose = clip.sample(0.25, Wrap::Loop);
        assert!((pose.translations[0].x - 10.0).abs() < 1e-4);
        let later = clip.sample(0.25 + 3.0 * clip.duration_s(), Wrap::Loop);
        assert!(later.translations[0].distance(pose.translations[0]) < 1e-3);
        let before = clip.sample(-0.05, Wrap::Loop);
        assert!((before.translations[0].x - 10.0).abs() < 1e-3);
    }

    #[test]
    fn resampling_keeps_the_span_and_the_motion() {
        let clip = ramp(5);
        let fast = clip.resampled(40.0).unwrap();
        assert_eq!(fast.frame_count(), 17);
        assert!((fast.frame_time_s() - 0.025).abs() < 1e-15);
        for k in 0..17 {
            let t = k as f64 * 0.025;
            let expected = clip.sample(t, Wrap::Clamp);
            let got = fast.pose(k);
            assert!(got.translations[0].distance(expected.translations[0]) < 1e-3);
            assert!(got.rotations[0].dot(expected.rotations[0]).abs() > 1.0 - 1e-6);
        }
        let slow = clip.resampled(5.0).unwrap();
        assert_eq!(slow.frame_count(), 3);
        assert!(matches!(
            clip.resampled(0.0),
            Err(ClipError::FrameTime { .. })
        ));
        assert!(matches!(
            clip.resampled(1e12),
            Err(ClipError::TooManyFrames { .. })
        ));
    }
}
