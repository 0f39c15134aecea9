//! The targets of one driven character: each accepted sample becomes targets (bridged over
//! discontinuities, grounded, in the target frame) with their velocities, and the targets for
//! the instant being simulated follow a continuous path between two samples.

use glam::Vec3;
use kdcap_mocap::{Bridge, Pose, Sample, WorldPose};
use kdcap_physics::{Character, CharacterSpec, TargetVelocities, Targets};

use crate::grounding::Grounding;

/// A target pelvis faster than this between two samples means the performance jumped (a loop
/// restarting, a source reconnecting): the root is re-anchored where it stood, m/s.
const MAX_PLAUSIBLE_TARGET_SPEED_M_PER_S: f32 = 15.0;

/// Any body's target faster than this between two samples is a jump no performer makes (a
/// reference pose, a limb flipping), m/s: twice a fast hand strike, above a giant's walking
/// toe (a CMU walk at scale 1.8 reaches 14 m/s).
const MAX_PLAUSIBLE_BODY_SPEED_M_PER_S: f32 = 30.0;

/// The targets of one character: the latest sample's, its velocities, and the targets for the
/// instant being simulated (positions carried forward by the velocities since that sample).
#[derive(Debug, Clone, Default)]
pub(crate) struct TargetTrack {
    latest: Targets,
    previous: Targets,
    latest_time_s: f64,
    frame_interval_s: f64,
    velocities: TargetVelocities,
    now: Targets,
    /// The velocities that go with `now`: the joints' as sampled, the COM targets' those of
    /// the continuous path `now` follows (see `TargetTrack::bridge`).
    now_velocities: TargetVelocities,
    /// Where each COM target stood when the latest sample arrived, m, and when (the time of
    /// the step that computed it), s.
    bridge_start_m: Vec<Vec3>,
    bridge_start_s: f64,
    /// The time `now` is for, s.
    now_time_s: f64,
    fk_scratch: WorldPose,
    /// Storage for the pose being bridged (kept to reuse its vectors).
    fk_pose_scratch: Pose,
    /// Re-anchors and eases in the source's discontinuities.
    bridge: Bridge,
    /// The latest sample's pose as bridged (what `latest` was computed from).
    bridged_pose: Pose,
    /// The latest accepted sample's sequence number.
    last_sequence: u64,
    /// Added to every target's height: puts the performance's floor on the world's.
    grounding: Option<Grounding>,
    /// Added to every target's horizontal position: where the target frame stands (see
    /// [`crate::target_frame`]); zero in the world frame.
    frame_offset_m: Vec3,
    /// The frame offset the latest targets were computed with (the targets between two
    /// samples still stand there, whatever the offset became since).
    applied_frame_offset_m: Vec3,
}

impl TargetTrack {
    /// The track of `character`, whose first targets are `first`'s (the sample it was posed
    /// from), still; `grounding` puts the performance's floor on the world's.
    pub(crate) fn new(character: &Character, first: &Sample, grounding: Grounding) -> Self {
        let n = character.bodies().len();
        let mut track = Self {
            grounding: Some(grounding),
            ..Self::default()
        };
        track.set_from_pose(character.spec(), &first.pose);
        track.bridged_pose.clone_from(&first.pose);
        track.last_sequence = first.sequence;
        track.previous.clone_from(&track.latest);
        track.now.clone_from(&track.latest);
        track.latest_time_s = first.capture_time_s;
        track.velocities = TargetVelocities::zero(n);
        track.now_velocities = TargetVelocities::zero(n);
        track.bridge_start_m.clone_from(&track.latest.com_m);
        track.bridge_start_s = first.capture_time_s;
        track.now_time_s = first.capture_time_s;
        track
    }

    /// The targets for the instant last advanced to (p̂ per body, q̂ per joint).
    pub(crate) fn now(&self) -> &Targets {
        &self.now
    }

    /// The velocities that go with [`TargetTrack::now`].
    pub(crate) fn now_velocities(&self) -> &TargetVelocities {
        &self.now_velocities
    }

    /// The target velocities (ṗ̂, q̇̂) of the latest sample.
    pub(crate) fn sampled_velocities(&self) -> &TargetVelocities {
        &self.velocities
    }

    /// The floor estimate the targets are raised or lowered by.
    pub(crate) fn grounding(&self) -> Option<&Grounding> {
        self.grounding.as_ref()
    }

    /// Discontinuities bridged so far (restarts, gaps, jumps).
    pub(crate) fn bridged(&self) -> u64 {
        self.bridge.bridged()
    }

    /// The horizontal offset of the target frame added to every sample from now on, metres.
    pub(crate) fn set_frame_offset(&mut self, offset_m: Vec3) {
        self.frame_offset_m = offset_m.with_y(0.0);
    }

    /// The horizontal offset of the target frame that the latest targets include, metres.
    pub(crate) fn applied_frame_offset_m(&self) -> Vec3 {
        self.applied_frame_offset_m
    }

    /// Carries the targets to `now_s`: the latest sample's, with the COM targets moved along
    /// the bridge from where they stood when that sample arrived (at most one frame), so they
    /// move smoothly instead of in 120 Hz steps.
    pub(crate) fn advance_to(&mut self, now_s: f64) {
        let bridge_end_s = self.latest_time_s + self.frame_interval_s;
        let ahead = (now_s.min(bridge_end_s) - self.bridge_start_s).max(0.0) as f32;
        self.now.clone_from(&self.latest);
        self.now_time_s = now_s;
        for ((p, start), v) in self
            .now
            .com_m
            .iter_mut()
            .zip(&self.bridge_start_m)
            .zip(&self.now_velocities.com_m_per_s)
        {
            *p = *start + *v * ahead;
        }
    }

    /// Starts the path from where the COM targets are now to the latest sample's trajectory
    /// one frame ahead (`latest + v·T`), so the targets never jump when a sample arrives and
    /// their velocity is the path's own. Jumps matter: the feet's servo is heavily damped
    /// (125 × dp against 125 × kp), so a target velocity that disagrees with the target's
    /// motion leaves a position error of about dp/kp times the disagreement — 3 cm at a
    /// swing foot's heel strike when the targets stepped at every 120 Hz sample.
    fn bridge(&mut self) {
        self.bridge_start_m.clone_from(&self.now.com_m);
        self.bridge_start_s = self.now_time_s.min(self.latest_time_s);
        let frame = self.frame_interval_s as f32;
        let t = (self.latest_time_s + self.frame_interval_s - self.bridge_start_s) as f32;
        self.now_velocities
            .com_m_per_s
            .clone_from(&self.velocities.com_m_per_s);
        self.now_velocities
            .joint_angular_velocity_rad_per_s
            .clone_from(&self.velocities.joint_angular_velocity_rad_per_s);
        self.now_velocities
            .segment_angular_velocity_rad_per_s
            .clone_from(&self.velocities.segment_angular_velocity_rad_per_s);
        if t <= 0.0 || self.bridge_start_m.len() != self.latest.com_m.len() {
            self.bridge_start_m.clone_from(&self.latest.com_m);
            return;
        }
        for ((v, start), (latest, sampled_v)) in self
            .now_velocities
            .com_m_per_s
            .iter_mut()
            .zip(&self.bridge_start_m)
            .zip(self.latest.com_m.iter().zip(&self.velocities.com_m_per_s))
        {
            *v = (*latest + *sampled_v * frame - *start) / t;
        }
    }

    /// Takes `sample` (captured at `capture_s` on the simulation clock) as the latest: bridged,
    /// then its targets and their velocities since the previous one. A discontinuity — the
    /// sequence going back (a restart, a switched source), a target moving faster than any
    /// performer — is bridged: the root re-anchored where it stood if the root itself jumped
    /// or the sequence went back, the pose eased in from the last one (counted in
    /// [`TargetTrack::bridged`]). Speeds are judged over one usual frame however long the samples are apart: after
    /// a live stream's gap, the pose it resumes with is as much a jump as a skipped frame.
    pub(crate) fn accept(&mut self, spec: &CharacterSpec, sample: &Sample, capture_s: f64) {
        let interval = capture_s - self.latest_time_s;
        let usual_interval = if self.frame_interval_s > 0.0 {
            self.frame_interval_s
        } else {
            interval.max(0.0)
        };
        std::mem::swap(&mut self.previous, &mut self.latest);
        let lift_m = self.grounding.as_ref().map_or(0.0, Grounding::offset_m);
        let mut pose = std::mem::take(&mut self.fk_pose_scratch);
        pose.clone_from(&sample.pose);
        self.bridge.apply(capture_s, &mut pose);
        self.set_from_pose(spec, &pose);
        self.plant_feet(spec, capture_s);
        let restarted = sample.sequence < self.last_sequence;
        self.last_sequence = sample.sequence;
        if interval > 0.0 {
            self.velocities
                .set_from_difference(&self.previous, &self.latest, interval as f32);
            let frames = if usual_interval > 0.0 {
                (interval / usual_interval).max(1.0) as f32
            } else {
                1.0
            };
            let too_fast = |v: &Vec3, limit: f32| !v.is_finite() || v.length() * frames > limit;
            let root_jumped = self
                .velocities
                .com_m_per_s
                .first()
                .is_some_and(|v| too_fast(v, MAX_PLAUSIBLE_TARGET_SPEED_M_PER_S));
            let limb_jumped = self
                .velocities
                .com_m_per_s
                .iter()
                .any(|v| too_fast(v, MAX_PLAUSIBLE_BODY_SPEED_M_PER_S));
            if restarted || root_jumped || limb_jumped {
                // Ease in from the last pose as if the jump had come one usual frame after it.
                let start_s = capture_s - usual_interval;
                let reanchor = restarted || root_jumped;
                self.bridge
                    .begin(&self.bridged_pose, &sample.pose, start_s, reanchor);
                pose.clone_from(&sample.pose);
                self.bridge.apply(capture_s, &mut pose);
                self.set_from_pose(spec, &pose);
                self.plant_feet(spec, capture_s);
                self.velocities
                    .set_from_difference(&self.previous, &self.latest, interval as f32);
            }
            self.frame_interval_s = interval;
        }
        self.latest_time_s = capture_s;
        if interval > 0.0 {
            self.observe_floor(spec, lift_m);
        }
        self.fk_pose_scratch = std::mem::replace(&mut self.bridged_pose, pose);
        self.bridge();
    }

    fn set_from_pose(&mut self, spec: &CharacterSpec, pose: &Pose) {
        spec.targets_into(pose, &mut self.fk_scratch, &mut self.latest);
        self.applied_frame_offset_m = self.frame_offset_m;
        let lift = Vec3::Y * self.grounding.as_ref().map_or(0.0, Grounding::offset_m)
            + self.frame_offset_m;
        if lift != Vec3::ZERO {
            for p in self
                .latest
                .com_m
                .iter_mut()
                .chain(self.latest.poses.origins_m.iter_mut())
            {
                *p += lift;
            }
        }
    }

    /// Plants the still feet of the latest targets, those of the sample at `capture_s`.
    fn plant_feet(&mut self, spec: &CharacterSpec, capture_s: f64) {
        if let Some(g) = &mut self.grounding {
            g.plant(spec, &mut self.latest, capture_s);
        }
    }

    /// Takes the latest sample (lifted by `lift_m`) into the floor estimate.
    fn observe_floor(&mut self, spec: &CharacterSpec, lift_m: f32) {
        if let Some(g) = &mut self.grounding {
            g.observe(
                spec,
                &self.latest,
                &self.velocities.com_m_per_s,
                lift_m,
                self.latest_time_s,
            );
        }
    }
}
