//! Bridging a live stream's discontinuities as they come: a restart, a source switch, a gap,
//! a jump no performer makes in one frame. The one who notices a jump (the character driving
//! a body from the stream) calls [`Bridge::begin`]; from then on every pose goes through
//! [`Bridge::apply`], which re-anchors the root where the stream stood before the jump and
//! eases the pose in from there, as [`crate::loop_seam`] does for a clip's known seams.
//!
//! **Re-anchoring** (when asked: the root itself jumped) turns the stream about the vertical
//! and moves it horizontally so that the pose after the jump stands where the pose before it
//! stood, facing the same way; it stays until the next re-anchoring (a looping stand-in walks
//! on). **Easing** goes from the last pose given out before the jump to the (re-anchored) pose
//! due, over [`SEAM_BLEND_S`] of capture time.

use glam::{Quat, Vec3};

use crate::Pose;
use crate::loop_seam::{Anchor, SEAM_BLEND_S, ease_from, heading_rad, horizontal, place};

/// The bridge of one stream: its anchor and the easing in progress.
#[derive(Debug, Clone, Default)]
pub struct Bridge {
    /// The raw root position the anchor's origin stands for, and the anchor; `None`: the
    /// stream as delivered.
    anchor: Option<(Vec3, Anchor)>,
    /// The pose being eased from and the capture time the easing starts at.
    easing: Option<(Pose, f64)>,
    bridged: u64,
}

fn root(pose: &Pose) -> (Vec3, Quat) {
    (
        pose.translations.first().copied().unwrap_or(Vec3::ZERO),
        pose.rotations.first().copied().unwrap_or(Quat::IDENTITY),
    )
}

impl Bridge {
    /// A bridge that changes nothing until [`Bridge::begin`].
    pub fn new() -> Self {
        Self::default()
    }

    /// Starts bridging from `last` (the last pose given out, already bridged) to `raw` (the
    /// first pose after the jump, as delivered), easing in from `start_s` (capture time;
    /// the easing is done [`SEAM_BLEND_S`] later). With `reanchor`, the root is re-anchored
    /// so that `raw` stands where `last` stood, facing its way.
    pub fn begin(&mut self, last: &Pose, raw: &Pose, start_s: f64, reanchor: bool) {
        if reanchor {
            let ((to, to_q), (from, from_q)) = (root(last), root(raw));
            let turn = heading_rad(to_q) - heading_rad(from_q);
            self.anchor = Some((
                horizontal(from),
                Anchor {
                    yaw_rad: turn.sin().atan2(turn.cos()),
                    origin: horizontal(to),
                },
            ));
        }
        match &mut self.easing {
            Some((from, at_s)) => {
                from.clone_from(last);
                *at_s = start_s;
            }
            None => self.easing = Some((last.clone(), start_s)),
        }
        self.bridged += 1;
    }

    /// Places `pose` (captured at `at_s`, as delivered) by the anchor and eases it in while
    /// an easing is in progress.
    pub fn apply(&mut self, at_s: f64, pose: &mut Pose) {
        if let Some((pivot, anchor)) = self.anchor {
            place(pivot, anchor, pose);
        }
        if let Some((from, start_s)) = &self.easing {
            let t = (at_s - start_s) / SEAM_BLEND_S;
            if t.is_finite() && t < 1.0 {
                ease_from(from, t as f32, pose);
            }
        }
    }

    /// Discontinuities bridged so far.
    pub fn bridged(&self) -> u64 {
        self.bridged
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pose(x: f32, yaw_deg: f32, arm_deg: f32) -> Pose {
        Pose {
            translations: vec![Vec3::new(x, 1.0, 0.0), Vec3::Y],
            rotations: vec![
                Quat::from_rotation_y(yaw_deg.to_radians()),
                Quat::from_rotation_z(arm_deg.to_radians()),
            ],
        }
    }

    #[test]
    fn a_jump_is_reanchored_and_eased_in() {
        let mut bridge = Bridge::new();
        let last = pose(3.0, 90.0, 0.0);
        // The stream restarts at x = 0 facing +Z with the arm up.
        bridge.begin(&last, &pose(0.0, 0.0, 90.0), 1.0, true);
        let mut first = pose(0.0, 0.0, 90.0);
        bridge.apply(1.0, &mut first);
        assert!(first.translations[0].distance(last.translations[0]) < 1e-5);
        assert!(
            first.rotations[1].angle_between(last.rotations[1]) < 1e-5,
            "eased from last"
        );
        // Walking on along its own +Z, now the world's +X (it faced +X before the jump).
        let mut later = pose(0.0, 0.0, 90.0);
        later.translations[0].z = 0.5;
        bridge.apply(1.0 + SEAM_BLEND_S, &mut later);
        assert!((later.translations[0] - Vec3::new(3.5, 1.0, 0.0)).length() < 1e-4);
        assert!((heading_rad(later.rotations[0]).to_degrees() - 90.0).abs() < 1e-3);
        let arm_up = Quat::from_rotation_z(90f32.to_radians());
        // (f32 acos near 1 resolves about 5e-4 rad.)
        assert!(later.rotations[1].angle_between(arm_up) < 1e-3);
        assert_eq!(bridge.bridged(), 1);
    }

    #[test]
    fn without_reanchoring_the_root_only_eases() {
        let mut bridge = Bridge::new();
        bridge.begin(&pose(0.0, 0.0, 0.0), &pose(0.4, 0.0, 0.0), 0.0, false);
        let mut halfway = pose(0.4, 0.0, 0.0);
        bridge.apply(SEAM_BLEND_S / 2.0, &mut halfway);
        assert!((halfway.translations[0].x - 0.2).abs() < 1e-5);
        let mut after = pose(0.4, 0.0, 0.0);
        bridge.apply(SEAM_BLEND_S, &mut after);
        assert_eq!(after.translations[0].x, 0.4);
    }
}
