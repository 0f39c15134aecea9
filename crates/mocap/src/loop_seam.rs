//! Bridging a looping clip's seam: each new pass is re-anchored where the last one ended and
//! eased in from the last frame, so a loop never teleports.
//!
//! **Re-anchoring.** Pass `L` (0 = the clip as recorded) is turned about the vertical and moved
//! horizontally so that its first frame's root stands where pass `L − 1`'s last frame's root
//! stood, facing the same way: a looping walk walks on, a turn in place keeps turning. The
//! root's height and everything below the root are untouched by it.
//!
//! **Blending.** Over the first [`SEAM_BLEND_S`] of every pass after the first, the pose eases
//! (smoothstep) from the previous pass's last frame (re-anchored) to the frame due: the joints'
//! rotations by slerp, the root's position by lerp.

use glam::{Quat, Vec3};

use crate::{Clip, Pose};

/// How long a seam is blended over, seconds.
pub const SEAM_BLEND_S: f64 = 0.2;

/// The horizontal rigid motion that places one pass of the loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Anchor {
    /// Turn about the vertical, radians.
    pub(crate) yaw_rad: f32,
    /// Where the first frame's root goes, horizontal (y ignored).
    pub(crate) origin: Vec3,
}

impl Anchor {
    fn rotation(self) -> Quat {
        Quat::from_rotation_y(self.yaw_rad)
    }
}

/// The seam of one clip: its first and last frames and the anchors computed so far.
#[derive(Debug, Clone)]
pub(crate) struct LoopSeam {
    first_root: Vec3,
    /// Horizontal root displacement from the first frame to the last.
    travel: Vec3,
    /// Heading change from the first frame to the last, radians.
    turn_rad: f32,
    last: Pose,
    blend_frames: u64,
    /// The latest pass whose anchor is known, and that anchor.
    cached: (u64, Anchor),
    scratch: Pose,
}

/// The heading of a root rotation: the yaw of its forward (+Z) axis, radians.
pub(crate) fn heading_rad(rotation: Quat) -> f32 {
    let forward = rotation * Vec3::Z;
    forward.x.atan2(forward.z)
}

pub(crate) fn horizontal(v: Vec3) -> Vec3 {
    Vec3::new(v.x, 0.0, v.z)
}

impl LoopSeam {
    /// The seam of `clip` (at least one frame).
    pub fn new(clip: &Clip) -> Self {
        let frames = clip.frame_count();
        let first = clip.pose(0);
        let last = clip.pose(frames.saturating_sub(1));
        let root = |pose: &Pose| {
            (
                pose.translations.first().copied().unwrap_or(Vec3::ZERO),
                pose.rotations.first().copied().unwrap_or(Quat::IDENTITY),
            )
        };
        let ((p0, q0), (pn, qn)) = (root(&first), root(&last));
        let turn = heading_rad(qn) - heading_rad(q0);
        let blend_frames = ((SEAM_BLEND_S / clip.frame_time_s()).ceil() as u64)
            .min(frames.saturating_sub(1) as u64);
        Self {
            first_root: p0,
            travel: horizontal(pn - p0),
            turn_rad: turn.sin().atan2(turn.cos()),
            scratch: last.clone(),
            last,
            blend_frames,
            cached: (
                0,
                Anchor {
                    yaw_rad: 0.0,
                    origin: p0,
                },
            ),
        }
    }

    /// The anchor of pass `pass`.
    fn anchor(&mut self, pass: u64) -> Anchor {
        if pass < self.cached.0 {
            self.cached = (
                0,
                Anchor {
                    yaw_rad: 0.0,
                    origin: self.first_root,
                },
            );
        }
        let (mut at, mut anchor) = self.cached;
        while at < pass {
            anchor = Anchor {
                yaw_rad: anchor.yaw_rad + self.turn_rad,
                origin: anchor.origin + anchor.rotation() * self.travel,
            };
            at += 1;
        }
        self.cached = (at, anchor);
        anchor
    }

    /// Places `pose` (the clip's frame `frame_in_pass` of pass `pass`) by its pass's anchor,
    /// blended from the previous pass's last frame near the seam.
    pub fn bridge(&mut self, pass: u64, frame_in_pass: u64, pose: &mut Pose) {
        if pass == 0 {
            return;
        }
        let anchor = self.anchor(pass);
        place(self.first_root, anchor, pose);
        if frame_in_pass >= self.blend_frames {
            return;
        }
        let previous = self.anchor(pass - 1);
        let last = &mut self.scratch;
        last.clone_from(&self.last);
        place(self.first_root, previous, last);
        // The previous pass's last frame stands where this pass's first frame is anchored.
        let t = (frame_in_pass + 1) as f32 / (self.blend_frames + 1) as f32;
        ease_from(last, t, pose);
    }
}

/// Eases `pose` in from `from` at `t` ∈ [0, 1] of the blend (smoothstep): the joints'
/// rotations by slerp, the root's position by lerp.
pub(crate) fn ease_from(from: &Pose, t: f32, pose: &mut Pose) {
    let t = t.clamp(0.0, 1.0);
    let w = t * t * (3.0 - 2.0 * t);
    for (q, from) in pose.rotations.iter_mut().zip(&from.rotations) {
        *q = from.slerp(*q, w);
    }
    if let (Some(p), Some(from)) = (pose.translations.first_mut(), from.translations.first()) {
        *p = from.lerp(*p, w);
    }
}

/// Moves `pose`'s root by `anchor`; `first_root` is the root position that `anchor.origin`
/// stands for (the clip's first).
pub(crate) fn place(first_root: Vec3, anchor: Anchor, pose: &mut Pose) {
    let turn = anchor.rotation();
    if let Some(p) = pose.translations.first_mut() {
        let from_first = horizontal(*p - first_root);
        let placed = horizontal(anchor.origin) + turn * from_first;
        *p = Vec3::new(placed.x, p.y, placed.z);
    }
    if let Some(q) = pose.rotations.first_mut() {
        *q = turn * *q;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Channel, Joint, Skeleton};

    /// A root that walks 1 m along +Z over the clip while turning 90° left.
    fn walk_and_turn(frames: usize) -> Clip {
        let skeleton = Skeleton {
            joints: vec![Joint {
                name: "Hips".into(),
                parent: None,
                offset: Vec3::ZERO,
                channels: vec![
                    Channel::Xposition,
                    Channel::Yposition,
                    Channel::Zposition,
                    Channel::Yrotation,
                ],
                end_site: None,
            }],
        };
        let last = (frames - 1) as f64;
        let values = (0..frames)
            .flat_map(|f| [0.0, 1.0, f as f64 / last, 90.0 * f as f64 / last])
            .collect();
        Clip::new(skeleton, 0.1, values).unwrap()
    }

    #[test]
    fn each_pass_starts_where_the_last_ended_facing_its_way() {
        let clip = walk_and_turn(11);
        let mut seam = LoopSeam::new(&clip);
        let mut pose = clip.pose(0);
        // Pass 1, past the blend: the first frame stands at the end of pass 0, turned 90°.
        let frame = seam.blend_frames;
        pose.clone_from(&clip.pose(frame as usize));
        seam.bridge(1, frame, &mut pose);
        let expected_z = 1.0;
        let along = frame as f32 / 10.0;
        // Pass 0 ended at z = 1 facing +X: pass 1 walks on along +X.
        assert!((pose.translations[0] - Vec3::new(along, 1.0, expected_z)).length() < 1e-4);
        let heading = heading_rad(pose.rotations[0]).to_degrees();
        assert!((heading - (90.0 + 90.0 * along)).abs() < 0.01, "{heading}");
        // Pass 3 after pass 1 (anchors are cached and recomputed as needed).
        let mut p3 = clip.pose(0);
        seam.bridge(3, 5, &mut p3);
        let mut p2 = clip.pose(0);
        seam.bridge(2, 5, &mut p2);
        assert!(p3.translations[0].distance(p2.translations[0]) > 0.9);
    }

    #[test]
    fn the_seam_eases_in_from_the_last_frame() {
        let clip = walk_and_turn(11);
        let mut seam = LoopSeam::new(&clip);
        let mut previous = clip.pose(10);
        let mut biggest_step = 0.0_f32;
        for k in 0..6 {
            let mut pose = clip.pose(k);
            seam.bridge(1, k as u64, &mut pose);
            let step = pose.rotations[0].angle_between(previous.rotations[0]);
            biggest_step = biggest_step.max(step);
            previous = pose;
        }
        // 9° per frame as recorded; never a 90° snap at the seam.
        assert!(
            biggest_step.to_degrees() < 12.0,
            "{}",
            biggest_step.to_degrees()
        );
    }
}
