//! Reference frames at the start of a clip: converted mocap often opens on a T- or A-pose
//! frame (the calibration pose) before the take itself. Played, it makes the arms slam down
//! and a foot kick in one frame. Such a frame is far from the next one: some joint turns, or
//! the root moves, further in one frame than a person can.

use crate::{Clip, ClipError, Pose};

/// The most leading frames that may be reference frames.
pub const MAX_REFERENCE_FRAMES: usize = 10;
/// A joint turning faster than this between two frames is a jump no human makes, rad/s (the
/// stand-in performer keeps below 25 rad/s; a fast kick's knee stays below about 30).
const MAX_HUMAN_ANGULAR_SPEED_RAD_PER_S: f64 = 40.0;
/// …and further than this in one frame, radians (so a high frame rate's small steps never
/// count).
const MIN_JUMP_RAD: f64 = 0.5;

/// How many frames at the start of `clip` are reference frames: the frames up to the last
/// one, among the first [`MAX_REFERENCE_FRAMES`] + 1, that is farther from its next frame than
/// a person moves in one frame. 0 for a clip that opens on its performance.
pub fn leading_reference_frames(clip: &Clip) -> usize {
    let frames = clip.frame_count();
    let rate = 1.0 / clip.frame_time_s();
    let mut skipped = 0;
    let mut next = clip.pose(0);
    let mut this;
    // Leave at least two frames of performance.
    for k in 0..MAX_REFERENCE_FRAMES.min(frames.saturating_sub(3)) {
        this = next;
        next = clip.pose(k + 1);
        let jump = largest_turn_rad(&this, &next);
        if jump > MIN_JUMP_RAD && jump * rate > MAX_HUMAN_ANGULAR_SPEED_RAD_PER_S {
            skipped = k + 1;
        }
    }
    skipped
}

/// `clip` without its leading reference frames, and how many were dropped.
pub fn without_leading_reference_frames(clip: Clip) -> Result<(Clip, usize), ClipError> {
    let skip = leading_reference_frames(&clip);
    if skip == 0 {
        return Ok((clip, 0));
    }
    let values = clip.values()[skip * clip.channel_count()..].to_vec();
    let trimmed = Clip::new(clip.skeleton().clone(), clip.frame_time_s(), values)?;
    Ok((trimmed, skip))
}

/// The largest angle any joint's local rotation turns from `a` to `b`, radians.
fn largest_turn_rad(a: &Pose, b: &Pose) -> f64 {
    a.rotations
        .iter()
        .zip(&b.rotations)
        .map(|(p, q)| f64::from(p.angle_between(*q)))
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use glam::{Quat, Vec3};

    use super::*;
    use crate::{Channel, Joint, Skeleton};

    fn clip(angles_deg: &[f64]) -> Clip {
        let skeleton = Skeleton {
            joints: vec![
                Joint {
                    name: "Hips".into(),
                    parent: None,
                    offset: Vec3::ZERO,
                    channels: vec![Channel::Zrotation],
                    end_site: None,
                },
                Joint {
                    name: "Arm".into(),
                    parent: Some(0),
                    offset: Vec3::X,
                    channels: vec![Channel::Zrotation],
                    end_site: Some(Vec3::X),
                },
            ],
        };
        let values = angles_deg.iter().flat_map(|a| [0.0, *a]).collect();
        Clip::new(skeleton, 1.0 / 120.0, values).unwrap()
    }

    #[test]
    fn a_t_pose_frame_before_the_take_is_found_and_dropped() {
        // Arm out (0°) for the T-pose frame, then the take with the arm down near −80°.
        let mut angles = vec![0.0];
        angles.extend((0..50).map(|k| -80.0 + 0.2 * f64::from(k)));
        let (trimmed, skipped) = without_leading_reference_frames(clip(&angles)).unwrap();
        assert_eq!(skipped, 1);
        assert_eq!(trimmed.frame_count(), 50);
        let arm = trimmed.pose(0).rotations[1];
        assert!(arm.angle_between(Quat::from_rotation_z((-80f32).to_radians())) < 1e-4);
    }

    #[test]
    fn a_clip_that_opens_on_its_performance_keeps_every_frame() {
        // A fast but human swing: 20 rad/s at 120 Hz.
        let angles: Vec<f64> = (0..40).map(|k| f64::from(k) * 9.5).collect();
        assert_eq!(leading_reference_frames(&clip(&angles)), 0);
    }

    #[test]
    fn two_reference_frames_are_both_dropped() {
        let mut angles = vec![0.0, 0.0];
        angles.extend((0..20).map(|_| -70.0));
        assert_eq!(leading_reference_frames(&clip(&angles)), 2);
    }
}
