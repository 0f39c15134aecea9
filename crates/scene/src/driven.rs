//! One simulated character with its source, its KD controller, its targets and its metrics.

use glam::Vec3;
use kdcap_kd::{KdController, StepOutcome, TrackingMetrics};
use kdcap_mocap::{LiveSource, Sample, SampleBuffer};
use kdcap_physics::{Character, CharacterState, PhysicsWorld, TargetVelocities, Targets};

use crate::fall::FallDetector;
use crate::grounding::Grounding;
use crate::run_statistics::RunStatistics;
use crate::source_feed::SourceFeed;
use crate::target_track::TargetTrack;
use crate::{CharacterContacts, CharacterReport, Divergence, Watchdog, WatchdogSettings};

/// How far to raise a character whose lowest point is at `lowest_point_y_m` so that it is not
/// in the floor y = 0 (placing a body, never the performance: that is [`Grounding`]'s). Only
/// lifts, by at most 10 cm.
pub(crate) fn lift_onto_floor(lowest_point_y_m: f32) -> Vec3 {
    Vec3::Y * (-lowest_point_y_m).clamp(0.0, 0.1)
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
    /// The live source and its latest poll (see [`DrivenCharacter::last_poll`]).
    feed: SourceFeed,
    track: TargetTrack,
    state: CharacterState,
    ground_y_m: f32,
    fall: FallDetector,
    statistics: RunStatistics,
    last_outcome: StepOutcome,
    /// Notices divergence and resets the character (see [`Watchdog`]).
    pub watchdog: Watchdog,
    /// Leading reference frames (T- or A-pose) its clip skipped.
    pub(crate) reference_frames_skipped: u64,
    /// Where the targets live (see [`crate::target_frame`]).
    pub(crate) frame: crate::target_frame::FrameState,
}

impl std::fmt::Debug for DrivenCharacter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DrivenCharacter")
            .field("name", &self.name)
            .field("source", &self.source_name())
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
        let track = TargetTrack::new(&character, first, grounding);
        let fall = FallDetector::for_character(&character, track.now(), ground_y_m);
        Self {
            name,
            metrics: TrackingMetrics::new(n, n.saturating_sub(1)),
            contacts: CharacterContacts::new(&character, index, &controller),
            mesh: None,
            character,
            controller,
            feed: SourceFeed::new(source, initial_poll, first.capture_time_s),
            track,
            state: CharacterState::default(),
            ground_y_m,
            fall,
            statistics: RunStatistics::default(),
            last_outcome: StepOutcome::default(),
            watchdog: Watchdog::new(WatchdogSettings::default()),
            reference_frames_skipped: 0,
            frame: crate::target_frame::FrameState::default(),
        }
    }

    /// The horizontal offset of the target frame added to every sample from now on, metres.
    pub(crate) fn set_frame_offset(&mut self, offset_m: Vec3) {
        self.track.set_frame_offset(offset_m);
    }

    /// The horizontal offset of the target frame that the latest targets include, metres.
    pub(crate) fn applied_frame_offset_m(&self) -> Vec3 {
        self.track.applied_frame_offset_m()
    }

    /// The targets used for the step being taken (p̂ per body, q̂ per joint).
    pub fn targets(&self) -> &Targets {
        self.track.now()
    }

    /// The target velocities (ṗ̂, q̇̂) of the latest sample.
    pub fn target_velocities(&self) -> &TargetVelocities {
        self.track.sampled_velocities()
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
        self.feed.source().name()
    }

    /// Puts `source` in place of the live source and returns the old one (the GUI wraps each
    /// source in its transport this way).
    pub fn replace_source(&mut self, source: Box<dyn LiveSource>) -> Box<dyn LiveSource> {
        self.feed.replace(source)
    }

    /// The latest poll of the source: its time (seconds on the source's clock: the simulation
    /// clock less the character's `TimeOffset`, see [`crate::Command`]) and every
    /// sample it delivered, bad ones included, as delivered. After [`crate::World::step`] it
    /// is that step's poll; right after [`crate::World::from_scene`] the poll at time 0 that
    /// posed the character. Takes record these to replay a run exactly.
    pub fn last_poll(&self) -> (f64, &[Sample]) {
        self.feed.last_poll()
    }

    /// Polls the source at `now_s` and updates the targets for that instant.
    pub(crate) fn update_targets(&mut self, now_s: f64) -> bool {
        let spec = self.character.spec();
        let track = &mut self.track;
        let polled = self.feed.poll(now_s, |sample, capture_s| {
            track.accept(spec, sample, capture_s);
        });
        self.statistics.note_accepted(polled.accepted);
        self.track.advance_to(now_s);
        polled.non_finite
    }

    /// Sets the source's delay, seconds (a `TimeOffset` command): it is polled at
    /// `now − offset` and its samples are read `offset` later.
    pub(crate) fn set_time_offset(&mut self, offset_s: f64) {
        self.feed.set_time_offset(offset_s);
    }

    /// Applies the controller for the next step; returns whether anything non-finite was met.
    pub(crate) fn control(&mut self, world: &mut PhysicsWorld) -> bool {
        self.contacts.drive(&mut self.controller, world);
        self.contacts.honest_support.before(world, &self.character);
        let outcome = self.controller.apply(
            world,
            &self.character,
            self.track.now(),
            self.track.now_velocities(),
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
                self.statistics.note_non_finite();
            }
            self.reset_to_performance(world, now_s, divergence);
            return;
        }
        if nan_met {
            self.statistics.note_non_finite();
        }
        let positions = self.state.segments.iter().map(|s| s.com_m);
        let rotations = self.state.joints.iter().skip(1).map(|j| j.rotation);
        self.metrics.record(
            positions,
            self.track.now().com_m.iter().copied(),
            rotations,
            self.track.now().joint_rotations.iter().skip(1).copied(),
        );
        if let Some(g) = self.track.grounding() {
            let segments = &self.state.segments;
            let sole = g.lowest_sole_y(self.character.spec(), |s| {
                segments.get(s).map(|s| (s.origin_m, s.rotation))
            });
            if let Some(y) = sole {
                self.statistics.record_sole_height(y - self.ground_y_m);
            }
        }
        self.statistics.record_state(&self.state, self.ground_y_m);
        self.fall.observe_step(now_s, &self.state, self.track.now());
    }

    /// Puts the character at rest on the current performance pose and eases the kinematic
    /// servo back in (the watchdog's recovery).
    fn reset_to_performance(&mut self, world: &mut PhysicsWorld, now_s: f64, why: Divergence) {
        crate::watchdog::reset_at_rest(&self.character, world, &self.track.now().poses);
        self.character.read_state(world, &mut self.state);
        self.controller
            .blend
            .restart_kinematic_from(self.watchdog.settings.restart_weight);
        self.watchdog.record_reset(&self.name, now_s, why);
    }

    /// Whether the live source has given no good sample for more than
    /// [`STALE_AFTER_S`](crate::STALE_AFTER_S) (the character holds the last good pose).
    pub fn is_source_stale(&self) -> bool {
        self.feed.health().is_stale()
    }

    /// Seconds the source has been stale so far.
    pub fn stale_seconds(&self) -> f64 {
        self.feed.health().stale_seconds()
    }

    /// What is wrong with the live source, for the operator (`None` while it is fresh).
    pub fn source_status(&self) -> Option<String> {
        self.feed.health().status(&self.samples_rejected())
    }

    /// The skeleton the character was built on (its source's; a stream for another skeleton is
    /// refused, never adopted).
    pub fn source_skeleton(&self) -> &kdcap_mocap::Skeleton {
        self.feed.source().skeleton()
    }

    /// Samples rejected so far, per reason (the source's decoding and conditioning, and the
    /// character's own checks).
    pub fn samples_rejected(&self) -> crate::SampleRejections {
        self.feed.rejections()
    }

    /// The performance's pelvis height above the ground at the start, m: the fall test's
    /// measure of how far below the performance counts as fallen.
    pub fn standing_pelvis_height_m(&self) -> f32 {
        self.fall.standing_pelvis_height_m()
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
        self.track.bridged() + self.feed.source().loop_seams()
    }

    /// This character's part of the report.
    pub fn report(&self) -> CharacterReport {
        let all = self.metrics.all_bodies();
        CharacterReport {
            name: self.name.clone(),
            joints: self.feed.source().skeleton().joint_count() as u64,
            tracking_rms_m: all.rms(),
            tracking_max_m: all.max(),
            root_rms_m: self.metrics.body(0).map_or(0.0, kdcap_kd::ErrorStats::rms),
            joint_rms_rad: self.metrics.all_joints().rms(),
            fell: self.has_fallen(),
            fell_at_s: self.fell_at_s(),
            nan_events: self.statistics.nan_events(),
            max_body_speed_mps: self.statistics.max_body_speed_mps(),
            pelvis_max_height_m: self.statistics.pelvis_max_height_m(),
            support_area_m2_median: self.contacts.support_area_m2_median(),
            balance_margin_m_median: self.contacts.balance_margin_m_median(),
            com_outside_fraction: self.contacts.com_outside_fraction(),
            impacts: self.contacts.softener.impacts(),
            grasps: self.contacts.grasps.records().to_vec(),
            watchdog_resets: self.watchdog.resets(),
            stale_seconds: self.stale_seconds(),
            samples_rejected: self.samples_rejected(),
            samples_accepted: self.statistics.samples_accepted(),
            discontinuities_bridged: self.discontinuities_bridged(),
            ground_offset_m: self
                .track
                .grounding()
                .map_or(0.0, |g| f64::from(g.offset_m())),
            sole_height_median_m: self.statistics.sole_height_median_m(),
            feet_planted_fraction: self
                .track
                .grounding()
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
