//! One simulated character with its source, its KD controller, its targets and its metrics.

use glam::Vec3;
use kdcap_kd::{KdController, StepOutcome, TrackingMetrics};
use kdcap_mocap::{Bridge, LiveSource, Pose, Sample, SampleBuffer, WorldPose};
use kdcap_physics::{Character, CharacterState, PhysicsWorld, TargetVelocities, Targets};

use crate::binned_median::BinnedMedian;
use crate::fall::{FallDetector, Posture};
use crate::grounding::Grounding;
use crate::source_health::SourceHealth;
use crate::{CharacterContacts, CharacterReport, Divergence, Watchdog, WatchdogSettings};

/// A target pelvis faster than this between two samples means the performance jumped (a loop
/// restarting, a source reconnecting): the root is re-anchored where it stood, m/s.
const MAX_PLAUSIBLE_TARGET_SPEED_M_PER_S: f32 = 15.0;

/// Any body's target faster than this between two samples is a jump no performer makes (a
/// reference pose, a limb flipping), m/s: twice a fast hand strike, above a giant's walking
/// toe (a CMU walk at scale 1.8 reaches 14 m/s).
const MAX_PLAUSIBLE_BODY_SPEED_M_PER_S: f32 = 30.0;

/// How far to raise a character whose lowest point is at `lowest_point_y_m` so that it is not
/// in the floor y = 0 (placing a body, never the performance: that is [`Grounding`]'s). Only
/// lifts, by at most 10 cm.
pub(crate) fn lift_onto_floor(lowest_point_y_m: f32) -> Vec3 {
    Vec3::Y * (-lowest_point_y_m).clamp(0.0, 0.1)
}

/// The targets of one character: the latest sample's, its velocities, and the targets for the
/// instant being simulated (positions carried forward by the velocities since that sample).
#[derive(Debug, Clone, Default)]
struct TargetTrack {
    latest: Targets,
    previous: Targets,
    latest_time_s: f64,
    frame_interval_s: f64,
    have_latest: bool,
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
    /// or the sequence went back, the pose eased in from the last one; returns whether it was
    /// one. Speeds are judged over one usual frame however long the samples are apart: after
    /// a live stream's gap, the pose it resumes with is as much a jump as a skipped frame.
    fn take_sample(
        &mut self,
        spec: &kdcap_physics::CharacterSpec,
        sample: &Sample,
        capture_s: f64,
    ) -> bool {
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
        let mut bridged = false;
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
                bridged = true;
            }
            self.frame_interval_s = interval;
        }
        self.latest_time_s = capture_s;
        if interval > 0.0 {
            self.observe_floor(spec, lift_m);
        }
        self.fk_pose_scratch = std::mem::replace(&mut self.bridged_pose, pose);
        self.bridge();
        bridged
    }

    fn set_from_pose(&mut self, spec: &kdcap_physics::CharacterSpec, pose: &kdcap_mocap::Pose) {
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
    fn plant_feet(&mut self, spec: &kdcap_physics::CharacterSpec, capture_s: f64) {
        if let Some(g) = &mut self.grounding {
            g.plant(spec, &mut self.latest, capture_s);
        }
    }

    /// Takes the latest sample (lifted by `lift_m`) into the floor estimate.
    fn observe_floor(&mut self, spec: &kdcap_physics::CharacterSpec, lift_m: f32) {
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

/// A character driven by a live source through the KD controller.
pub struct DrivenCharacter {
    /// The name in the scene.
    pub name: String,
    /// The simulated body.
    pub character: Character,
    /// Its KD controller (gains, multipliers, blend, modes).
    pub controller: KdController,
    /// Position and angle errors against the performance.
    pub metrics: TrackingMetrics,
    /// Contacts, balance, impact softening, support-aware multipliers and grasps.
    pub contacts: CharacterContacts,
    /// The skinned glTF the views draw it with (the scene's `mesh`, resolved against the
    /// scene's folder); `None`: the generated mannequin.
    pub mesh: Option<std::path::PathBuf>,
    source: Box<dyn LiveSource>,
    /// Every sample the latest poll delivered (see [`DrivenCharacter::last_poll`]).
    samples: SampleBuffer,
    last_poll_s: f64,
    track: TargetTrack,
    state: CharacterState,
    ground_y_m: f32,
    standing_pelvis_height_m: f32,
    fall: FallDetector,
    /// The head segment's index (the top of the trunk, for the fall test).
    head_segment: usize,
    nan_events: u64,
    /// Samples that passed every check and drove the targets.
    samples_accepted: u64,
    max_body_speed_m_per_s: f32,
    pelvis_max_height_m: f32,
    last_outcome: StepOutcome,
    /// Notices divergence and resets the character (see [`Watchdog`]).
    pub watchdog: Watchdog,
    health: SourceHealth,
    /// The source's delay, seconds (a `TimeOffset` command): it is polled at `now − offset`
    /// and its samples are read `offset` later.
    pub(crate) time_offset_s: f64,
    /// The simulated soles' lowest point above the ground after every step, m.
    sole_heights_m: BinnedMedian,
    /// Leading reference frames (T- or A-pose) its clip skipped.
    pub(crate) reference_frames_skipped: u64,
    /// Where the targets live (see [`crate::target_frame`]).
    pub(crate) frame: crate::target_frame::FrameState,
}

impl std::fmt::Debug for DrivenCharacter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DrivenCharacter")
            .field("name", &self.name)
            .field("source", &self.source.name())
            .finish_non_exhaustive()
    }
}

impl DrivenCharacter {
    /// Wraps an inserted `character` driven by `source`; `first` is the sample the character
    /// was posed from (its targets become the first targets), `initial_poll` everything the
    /// source's poll at time 0 delivered. `grounding` puts the performance's floor on the
    /// world's.
    pub(crate) fn new(
        name: String,
        index: usize,
        character: Character,
        controller: KdController,
        source: Box<dyn LiveSource>,
        (first, initial_poll): (&Sample, SampleBuffer),
        grounding: Grounding,
    ) -> Self {
        let ground_y_m = 0.0;
        let n = character.bodies().len();
        let mut track = TargetTrack {
            grounding: Some(grounding),
            ..TargetTrack::default()
        };
        track.set_from_pose(character.spec(), &first.pose);
        track.bridged_pose.clone_from(&first.pose);
        track.last_sequence = first.sequence;
        track.previous.clone_from(&track.latest);
        track.now.clone_from(&track.latest);
        track.latest_time_s = first.capture_time_s;
        track.have_latest = true;
        track.velocities = TargetVelocities::zero(n);
        track.now_velocities = TargetVelocities::zero(n);
        track.bridge_start_m.clone_from(&track.latest.com_m);
        track.bridge_start_s = first.capture_time_s;
        track.now_time_s = first.capture_time_s;
        let standing = track.latest.com_m.first().map_or(1.0, |p| p.y - ground_y_m);
        let head_segment = character
            .spec()
            .find(kdcap_physics::SegmentKind::Head)
            .unwrap_or(n.saturating_sub(1));
        Self {
            name,
            metrics: TrackingMetrics::new(n, n.saturating_sub(1)),
            contacts: CharacterContacts::new(&character, index, &controller),
            mesh: None,
            character,
            controller,
            source,
            samples: initial_poll,
            last_poll_s: 0.0,
            track,
            state: CharacterState::default(),
            ground_y_m,
            standing_pelvis_height_m: standing.max(0.05),
            fall: FallDetector::new(standing.max(0.05)),
            head_segment,
            nan_events: 0,
            samples_accepted: 0,
            max_body_speed_m_per_s: 0.0,
            pelvis_max_height_m: f32::NEG_INFINITY,
            last_outcome: StepOutcome::default(),
            watchdog: Watchdog::new(WatchdogSettings::default()),
            health: SourceHealth::new(first.capture_time_s),
            time_offset_s: 0.0,
            // 0.1 mm bins over ±0.5 m.
            sole_heights_m: BinnedMedian::new(-0.5, 0.5, 10_000),
            reference_frames_skipped: 0,
            frame: crate::target_frame::FrameState::default(),
        }
    }

    /// The horizontal offset of the target frame added to every sample from now on, metres.
    pub(crate) fn set_frame_offset(&mut self, offset_m: Vec3) {
        self.track.frame_offset_m = offset_m.with_y(0.0);
    }

    /// The horizontal offset of the target frame that the latest targets include, metres.
    pub(crate) fn applied_frame_offset_m(&self) -> Vec3 {
        self.track.applied_frame_offset_m
    }

    /// The targets used for the step being taken (p̂ per body, q̂ per joint).
    pub fn targets(&self) -> &Targets {
        &self.track.now
    }

    /// The target velocities (ṗ̂, q̇̂) of the latest sample.
    pub fn target_velocities(&self) -> &TargetVelocities {
        &self.track.velocities
    }

    /// What the controller did in the last step (force and torque totals).
    pub fn last_outcome(&self) -> StepOutcome {
        self.last_outcome
    }

    /// The state read after the last step.
    pub fn state(&self) -> &CharacterState {
        &self.state
    }

    /// The live source's name.
    pub fn source_name(&self) -> &str {
        self.source.name()
    }

    /// Puts `source` in place of the live source and returns the old one (the GUI wraps each
    /// source in its transport this way).
    pub fn replace_source(&mut self, source: Box<dyn LiveSource>) -> Box<dyn LiveSource> {
        std::mem::replace(&mut self.source, source)
    }

    /// The latest poll of the source: its time (seconds on the source's clock: the simulation
    /// clock less the character's `TimeOffset`, see [`crate::Command`]) and every
    /// sample it delivered, bad ones included, as delivered. After [`crate::World::step`] it
    /// is that step's poll; right after [`crate::World::from_scene`] the poll at time 0 that
    /// posed the character. Takes record these to replay a run exactly.
    pub fn last_poll(&self) -> (f64, &[Sample]) {
        (self.last_poll_s, &self.samples)
    }

    /// Polls the source at `now_s` and updates the targets for that instant.
    pub(crate) fn update_targets(&mut self, now_s: f64) -> bool {
        self.samples.clear();
        // The source is polled (and recorded) on its own, shifted clock.
        let offset = self.time_offset_s;
        self.last_poll_s = crate::root_modifiers::shifted_time(now_s, offset);
        self.source.poll(self.last_poll_s, &mut self.samples);
        let joints = self.source.skeleton().joint_count();
        let mut bad_sample = false;
        let mut good = 0;
        let spec = self.character.spec();
        let track = &mut self.track;
        for sample in &self.samples {
            if let Err(why) = self.health.accept(sample, joints) {
                // A non-unit rotation is refused but is no non-finite value.
                bad_sample |= why != crate::source_health::Refusal::NonUnitQuaternion;
                continue;
            }
            good += 1;
            track.take_sample(spec, sample, sample.capture_time_s + offset);
        }
        self.health.note_poll(now_s, good);
        self.samples_accepted += good as u64;
        // Carry the COM targets along the bridge from where they stood when the latest sample
        // arrived (at most one frame), so they move smoothly instead of in 120 Hz steps.
        let bridge_end_s = track.latest_time_s + track.frame_interval_s;
        let ahead = (now_s.min(bridge_end_s) - track.bridge_start_s).max(0.0) as f32;
        track.now.clone_from(&track.latest);
        track.now_time_s = now_s;
        for ((p, start), v) in track
            .now
            .com_m
            .iter_mut()
            .zip(&track.bridge_start_m)
            .zip(&track.now_velocities.com_m_per_s)
        {
            *p = *start + *v * ahead;
        }
        bad_sample
    }

    /// Applies the controller for the next step; returns whether anything non-finite was met.
    pub(crate) fn control(&mut self, world: &mut PhysicsWorld) -> bool {
        self.contacts.drive(&mut self.controller, world);
        self.contacts.honest_support.before(world, &self.character);
        let outcome = self.controller.apply(
            world,
            &self.character,
            &self.track.now,
            &self.track.now_velocities,
        );
        // Before the first step nothing was read: the first pose stands on the floor.
        let supported = self.contacts.readout.dt_s == 0.0
            || self.contacts.balance.supporting_segments.contains(&true);
        self.contacts
            .honest_support
            .after(world, &self.character, supported);
        self.last_outcome = outcome;
        outcome.non_finite_outputs > 0
    }

    /// Reads the state after a step at time `now_s` and records metrics; a non-finite state
    /// is reset to the targets at rest (and counted).
    pub(crate) fn observe(&mut self, world: &mut PhysicsWorld, now_s: f64, nan_met: bool) {
        self.character.read_state(world, &mut self.state);
        if let Some(divergence) = self.watchdog.check(&self.character, world, &self.state) {
            if divergence == Divergence::NonFinite {
                self.nan_events += 1;
            }
            self.reset_to_performance(world, now_s, divergence);
            return;
        }
        if nan_met {
            self.nan_events += 1;
        }
        let positions = self.state.segments.iter().map(|s| s.com_m);
        let rotations = self.state.joints.iter().skip(1).map(|j| j.rotation);
        self.metrics.record(
            positions,
            self.track.now.com_m.iter().copied(),
            rotations,
            self.track.now.joint_rotations.iter().skip(1).copied(),
        );
        if let Some(g) = &self.track.grounding {
            let segments = &self.state.segments;
            let sole = g.lowest_sole_y(self.character.spec(), |s| {
                segments.get(s).map(|s| (s.origin_m, s.rotation))
            });
            if let Some(y) = sole {
                self.sole_heights_m.push(f64::from(y - self.ground_y_m));
            }
        }
        for s in &self.state.segments {
            self.max_body_speed_m_per_s = self
                .max_body_speed_m_per_s
                .max(s.com_velocity_m_per_s.length());
        }
        let pelvis = self.state.segments.first().map_or(Vec3::ZERO, |s| s.com_m);
        let height = pelvis.y - self.ground_y_m;
        self.pelvis_max_height_m = self.pelvis_max_height_m.max(height);
        let head = self.head_segment;
        let character = Posture {
            pelvis_m: pelvis,
            head_m: self.state.segments.get(head).map_or(pelvis, |s| s.com_m),
        };
        let target_pelvis = self.track.now.com_m.first().copied().unwrap_or(pelvis);
        let performance = Posture {
            pelvis_m: target_pelvis,
            head_m: self
                .track
                .now
                .com_m
                .get(head)
                .copied()
                .unwrap_or(target_pelvis),
        };
        self.fall.observe(now_s, character, performance);
    }

    /// Puts the character at rest on the current performance pose and eases the kinematic
    /// servo back in (the watchdog's recovery).
    fn reset_to_performance(&mut self, world: &mut PhysicsWorld, now_s: f64, why: Divergence) {
        crate::watchdog::reset_at_rest(&self.character, world, &self.track.now.poses);
        self.character.read_state(world, &mut self.state);
        self.controller
            .blend
            .restart_kinematic_from(self.watchdog.settings.restart_weight);
        self.watchdog.record_reset(&self.name, now_s, why);
    }

    /// Whether the live source has given no good sample for more than
    /// [`STALE_AFTER_S`](crate::STALE_AFTER_S) (the character holds the last good pose).
    pub fn is_source_stale(&self) -> bool {
        self.health.is_stale()
    }

    /// Seconds the source has been stale so far.
    pub fn stale_seconds(&self) -> f64 {
        self.health.stale_seconds()
    }

    /// What is wrong with the live source, for the operator (`None` while it is fresh).
    pub fn source_status(&self) -> Option<String> {
        self.health.status(&self.samples_rejected())
    }

    /// The skeleton the character was built on (its source's; a stream for another skeleton is
    /// refused, never adopted).
    pub fn source_skeleton(&self) -> &kdcap_mocap::Skeleton {
        self.source.skeleton()
    }

    /// Samples rejected so far, per reason (the source's decoding and conditioning, and the
    /// character's own checks).
    pub fn samples_rejected(&self) -> crate::SampleRejections {
        self.health.rejections(self.source.as_ref())
    }

    /// The performance's pelvis height above the ground at the start, m: the fall test's
    /// measure of how far below the performance counts as fallen.
    pub fn standing_pelvis_height_m(&self) -> f32 {
        self.standing_pelvis_height_m
    }

    /// Whether the character has fallen so far: gone down while its performance did not (see
    /// the fall module).
    pub fn has_fallen(&self) -> bool {
        self.fall.fell_at_s().is_some()
    }

    /// When the character's first fall began, seconds of simulation time.
    pub fn fell_at_s(&self) -> Option<f64> {
        self.fall.fell_at_s()
    }

    /// Source discontinuities bridged so far: the character's own (restarts, gaps, jumps)
    /// and the loop seams its source bridged itself.
    pub fn discontinuities_bridged(&self) -> u64 {
        self.track.bridge.bridged() + self.source.loop_seams()
    }

    /// This character's part of the report.
    pub fn report(&self) -> CharacterReport {
        let all = self.metrics.all_bodies();
        CharacterReport {
            name: self.name.clone(),
            joints: self.source.skeleton().joint_count() as u64,
            tracking_rms_m: all.rms(),
            tracking_max_m: all.max(),
            root_rms_m: self.metrics.body(0).map_or(0.0, kdcap_kd::ErrorStats::rms),
            joint_rms_rad: self.metrics.all_joints().rms(),
            fell: self.has_fallen(),
            fell_at_s: self.fell_at_s(),
            nan_events: self.nan_events,
            max_body_speed_mps: f64::from(self.max_body_speed_m_per_s),
            pelvis_max_height_m: if self.pelvis_max_height_m.is_finite() {
                f64::from(self.pelvis_max_height_m)
            } else {
                0.0
            },
            support_area_m2_median: self.contacts.support_area_m2_median(),
            balance_margin_m_median: self.contacts.balance_margin_m_median(),
            com_outside_fraction: self.contacts.com_outside_fraction(),
            impacts: self.contacts.softener.impacts(),
            grasps: self.contacts.grasps.records().to_vec(),
            watchdog_resets: self.watchdog.resets(),
            stale_seconds: self.stale_seconds(),
            samples_rejected: self.samples_rejected(),
            samples_accepted: self.samples_accepted,
            discontinuities_bridged: self.discontinuities_bridged(),
            ground_offset_m: self
                .track
                .grounding
                .as_ref()
                .map_or(0.0, |g| f64::from(g.offset_m())),
            sole_height_median_m: self.sole_heights_m.median(),
            feet_planted_fraction: self
                .track
                .grounding
                .as_ref()
                .map_or(0.0, Grounding::feet_planted_fraction),
            reference_frames_skipped: self.reference_frames_skipped,
        }
    }

    /// Reads contacts and balance after a step (`registry` names the colliders).
    pub(crate) fn observe_contacts(
        &mut self,
        world: &PhysicsWorld,
        registry: &kdcap_contact::ColliderRegistry,
    ) {
        self.contacts
            .observe(world, registry, &self.character, &self.state);
    }
}
