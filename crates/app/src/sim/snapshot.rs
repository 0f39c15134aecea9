//! What the simulation thread publishes for the UI, and the slot it is published through.
//!
//! The slot is a mutex around an `Arc<Snapshot>`: publishing swaps a pointer, reading clones
//! one, so the lock is held for a few nanoseconds on either side and neither thread ever waits
//! on the other's work. (A triple buffer or arc-swap would remove even that; a pointer swap under
//! a mutex is enough at the rates we run — hundreds of publishes a second — and needs no extra
//! dependency.) The simulation recycles the previous snapshot's allocation when the UI no longer
//! holds it, so steady-state publishing does not allocate.

use std::sync::{Arc, Mutex, PoisonError};

use glam::{Quat, Vec3};
use kdcap_contact::GraspMode;
use kdcap_kd::stability::StabilityInputs;
use kdcap_kd::{DampingMode, Gains, LimbClass, ServoMode};
use kdcap_scene::SampleRejections;
use kdcap_scene::objects::Controls;

use super::skins::CharacterSkin;

/// One rigid body of a character, as drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyView {
    /// Segment name (`pelvis`, `l_thigh`, …).
    pub name: String,
    /// Leg class of the segment, for the multiplier body map.
    pub class: LimbClass,
    /// Centre of mass in the world, metres.
    pub position: Vec3,
    /// The body frame's origin (the segment's joint with its parent) in the world, metres.
    pub origin: Vec3,
    /// Orientation in the world.
    pub rotation: Quat,
    /// The capsule's segment (bone) end points in the world, metres.
    pub bone: [Vec3; 2],
    /// Capsule radius, metres.
    pub radius: f32,
    /// The collision box of a foot, toe or chest, centred on `position`: half extents
    /// (metres) and its rotation in the body frame (`rotation` turns that into the world);
    /// `None` for a capsule.
    pub box_shape: Option<(Vec3, Quat)>,
    /// The kinematic servo multiplier the simulation uses for this body now.
    pub multiplier: f32,
    /// Force the controller applied to this body in the last step, newtons.
    pub force: Vec3,
}

/// The shape an object is drawn with, in its body frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ObjectShape {
    /// A box centred on the body origin.
    Box {
        /// Half extents, metres.
        half_extents: Vec3,
    },
    /// A sphere centred on the body origin.
    Sphere {
        /// Radius, metres.
        radius: f32,
    },
    /// A capsule along the body's Y.
    Capsule {
        /// Radius, metres.
        radius: f32,
        /// Half the cylinder's length, metres.
        half_height: f32,
    },
    /// A mesh, drawn as its collider's bounding box.
    Bounds {
        /// Centre of the box in the body frame, metres.
        centre: Vec3,
        /// Half extents, metres.
        half_extents: Vec3,
    },
}

/// A scene object, as drawn and listed.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectView {
    /// Name in the scene file.
    pub name: String,
    /// Object kind (`box`, `sphere`, `mesh stapler`, …).
    pub kind: String,
    /// What it is drawn as (its current shape: a balloon's size scales it).
    pub shape: ObjectShape,
    /// Position of the body origin in the world, metres.
    pub position: Vec3,
    /// Orientation in the world.
    pub rotation: Quat,
    /// Whether it is fixed in the world.
    pub is_static: bool,
    /// Its live controls (buoyancy, hinge drive, thrust, car): what object commands change.
    pub controls: Controls,
    /// A rope's two ends, world metres.
    pub rope: Option<[Vec3; 2]>,
    /// Whether it is a slalom gate (a marker: drawn see-through, never a grasp target).
    pub is_gate: bool,
}

/// One contact point of a character and the force on it there.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactView {
    /// Where, world metres.
    pub point: Vec3,
    /// The normal force of the last step on the character, newtons.
    pub force: Vec3,
}

/// One hand's grasp.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct HandView {
    /// Whether the character has this hand.
    pub exists: bool,
    /// What the hand holds (the target's name) and how.
    pub holding: Option<(String, GraspMode)>,
    /// The grasp's hand point and target point, world metres.
    pub anchors: Option<[Vec3; 2]>,
}

/// Something the hands can grasp.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct GraspTargetView {
    /// Its name in grasp commands: an object's name or `character/segment`.
    pub name: String,
    /// Gap between the left, then the right, hand's surface and the target's, metres, as the
    /// contact crate's reach check measures it (`None`: no such hand).
    pub distance_m: [Option<f32>; 2],
}

/// One character's state and controller settings.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CharacterView {
    /// Name in the scene file.
    pub name: String,
    /// Simulated bodies, in body order.
    pub bodies: Vec<BodyView>,
    /// The raw performance on the character's segments (the ghost): each segment's bone end
    /// points as the performance places them, world metres.
    pub ghost_bones: Vec<[Vec3; 2]>,
    /// Whole-body centre of mass, world metres (the contact crate's balance estimate).
    pub com: Option<Vec3>,
    /// Support polygon on the ground (convex, counter-clockwise, at the supporting contacts'
    /// mean height); fewer than 3 corners when the support is a line, a point or nothing.
    pub support_polygon: Vec<Vec3>,
    /// Signed distance from the COM's ground projection to the support polygon's edge,
    /// metres (positive inside); `None` without support.
    pub balance_margin_m: Option<f32>,
    /// Whether the COM projection lies inside the support polygon (`false` without one).
    pub com_inside: bool,
    /// Contact points of the last step and the normal force on the character there.
    pub contacts: Vec<ContactView>,
    /// The left hand's grasp, then the right hand's.
    pub hands: [HandView; 2],
    /// Largest gap between a hand's and a target's surfaces at which a grasp starts, metres.
    pub grasp_reach_m: f32,
    /// What the hands can grasp (the scene's objects, other characters' segments) and how far
    /// each is from each hand.
    pub grasp_targets: Vec<GraspTargetView>,
    /// The controller's gains now.
    pub gains: Gains,
    /// Whether kinematic forces are switched on (the ramp's goal).
    pub kinematic_on: bool,
    /// The kinematic forces' ramp weight now, 0‥1.
    pub kinematic_weight: f32,
    /// Damping mode in use.
    pub damping: DampingMode,
    /// Servo integration in use.
    pub servo: ServoMode,
    /// RMS position error of the bodies against the performance now, metres.
    pub tracking_error_m: f32,
    /// Samples of this character's source rejected so far, per reason.
    pub samples_rejected: SampleRejections,
    /// Whether the source has given no good sample for a while (the pose is held).
    pub source_stale: bool,
    /// The pushes acting on the character now.
    pub pushes: Vec<PushView>,
    /// Its reactions (impact blending, support-aware multipliers, honest support).
    pub reactions: kdcap_scene::Reactions,
    /// The skinned mesh the views draw it with (`None`: capsules only).
    pub skin: Option<Arc<CharacterSkin>>,
    /// What the stability advisor needs to judge a gain change before it is made: the
    /// multipliers, the joints' load ratios of the last step, the servo form and the step.
    pub stability: StabilityInputs,
}

/// A push acting on a segment: where and how hard.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PushView {
    /// The pushed segment's centre of mass, world metres.
    pub point: Vec3,
    /// The force, world newtons.
    pub force_n: Vec3,
}

/// The performance source's transport, as the simulation runs it.
#[derive(Debug, Clone, PartialEq)]
pub struct TransportView {
    /// Source name.
    pub source: String,
    /// Whether the source advances.
    pub playing: bool,
    /// Whether a clip source loops at its end.
    pub looping: bool,
    /// Playback speed factor.
    pub speed: f64,
    /// Offset added to the source's clock, seconds.
    pub offset_s: f64,
    /// The source's own time now, seconds.
    pub source_time_s: f64,
}

/// The take recorder, as the panel shows it.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TakeView {
    /// Whether this simulation can record takes (it knows its scene file).
    pub available: bool,
    /// The folder being recorded to, while recording.
    pub recording: Option<String>,
    /// The write error that stopped the recording (the simulation goes on).
    pub error: Option<String>,
    /// What the last take did: where it went, or why it failed.
    pub message: Option<String>,
}

/// Per-step timings and the pipeline's health figures.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SimStats {
    /// Steps run.
    pub steps: u64,
    /// Physics step, seconds of simulated time.
    pub dt_s: f64,
    /// Steps per wall-clock second over the last second.
    pub rate_hz: f64,
    /// Controller time of the last step, microseconds.
    pub controller_us: f64,
    /// Physics time of the last step, microseconds.
    pub physics_us: f64,
    /// Wall-clock seconds the simulation could not keep up with, in total.
    pub slipped_s: f64,
    /// Sample capture → state published, median, seconds.
    pub capture_to_publish_p50_s: f64,
    /// Sample capture → state published, 99th percentile, seconds.
    pub capture_to_publish_p99_s: f64,
    /// Commands applied since the start.
    pub commands_applied: u64,
    /// The last command the simulation refused, and why.
    pub last_command_error: Option<String>,
    /// The simulation thread's scheduling priority (see `SimOptions::raise_priority`).
    pub sim_priority: String,
}

/// Everything the UI shows about one instant of the simulation.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Snapshot {
    /// Scene name.
    pub scene: String,
    /// Simulated time, seconds.
    pub sim_time_s: f64,
    /// Session clock (seconds since the simulation thread started) at publishing.
    pub published_at_s: f64,
    /// Capture time (session clock) of the newest performance sample the state includes:
    /// when the performance reached that sample, on the simulation's real-time schedule.
    pub newest_capture_s: Option<f64>,
    /// Characters, in scene order.
    pub characters: Vec<CharacterView>,
    /// Scene objects.
    pub objects: Vec<ObjectView>,
    /// Performance sources' transport.
    pub transport: Vec<TransportView>,
    /// Takes: whether they can be recorded, the one being recorded, the last outcome.
    pub take: TakeView,
    /// Timings and counters.
    pub stats: SimStats,
}

/// The newest snapshot, shared between the simulation (writer) and the UI (readers).
#[derive(Debug, Default)]
pub struct SnapshotSlot {
    current: Mutex<Arc<Snapshot>>,
}

impl SnapshotSlot {
    /// A slot holding `first`.
    pub fn new(first: Snapshot) -> Self {
        Self {
            current: Mutex::new(Arc::new(first)),
        }
    }

    /// The newest snapshot (a pointer clone).
    pub fn latest(&self) -> Arc<Snapshot> {
        Arc::clone(&self.current.lock().unwrap_or_else(PoisonError::into_inner))
    }

    /// Publishes `next`, returning the snapshot it replaces (for reuse).
    pub fn publish(&self, next: Arc<Snapshot>) -> Arc<Snapshot> {
        let mut guard = self.current.lock().unwrap_or_else(PoisonError::into_inner);
        std::mem::replace(&mut *guard, next)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn readers_see_the_newest_and_writers_get_the_old_back() {
        let slot = SnapshotSlot::new(Snapshot::default());
        let first = slot.latest();
        let next = Snapshot {
            sim_time_s: 1.5,
            ..Snapshot::default()
        };
        let old = slot.publish(Arc::new(next));
        assert!(Arc::ptr_eq(&old, &first));
        assert_eq!(slot.latest().sim_time_s, 1.5);
    }
}
