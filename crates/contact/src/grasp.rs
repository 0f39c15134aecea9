//! Grasping per hand, started and stopped by command: a `soft` PD spring between a point of
//! the hand and a point of the object, or a `hard` rapier fixed joint at the current relative
//! pose. Refused, with the reason, when the hand is out of reach of the object's surface.

use glam::{Quat, Vec3};
use kdcap_physics::{Character, PhysicsWorld, SegmentKind, Side};
use rapier3d::prelude::{
    ColliderHandle, FixedJointBuilder, ImpulseJointHandle, Pose, RigidBodyHandle,
};
use serde::{Deserialize, Serialize};

/// Default reach: the largest gap between the hand's surface and the object's surface at
/// which a grasp starts, metres.
pub const DEFAULT_REACH_M: f32 = 0.05;

/// How a grasp holds the object (`"soft"`/`"hard"` in JSON; RON also takes `Soft`/`Hard`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GraspMode {
    /// A PD spring between a hand point and an object point (the object can swing about it).
    #[default]
    #[serde(alias = "Soft")]
    Soft,
    /// A rapier fixed joint at the relative pose of the moment of grasping.
    #[serde(alias = "Hard")]
    Hard,
}

impl GraspMode {
    /// `"soft"` or `"hard"`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Soft => "soft",
            Self::Hard => "hard",
        }
    }
}

/// Settings of grasping.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GraspSettings {
    /// Reach, metres (default [`DEFAULT_REACH_M`]).
    pub reach_m: f32,
    /// Soft grasp spring stiffness, N/m (default 3000: a 2 kg object sags 6.5 mm).
    pub stiffness_n_per_m: f32,
    /// Soft grasp damping, N·s/m (default 60).
    pub damping_n_s_per_m: f32,
}

impl Default for GraspSettings {
    fn default() -> Self {
        Self {
            reach_m: DEFAULT_REACH_M,
            stiffness_n_per_m: 3000.0,
            damping_n_s_per_m: 60.0,
        }
    }
}

/// Why a grasp was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GraspRefusal {
    /// The hand's surface is farther than the reach from the object's surface.
    #[error(
        "the {hand} hand is {distance_m:.3} m from {object}, beyond the reach of {reach_m:.3} m"
    )]
    OutOfReach {
        /// `"left"` or `"right"`.
        hand: &'static str,
        /// The object's name.
        object: String,
        /// Gap between the hand's and the object's surfaces, metres.
        distance_m: f32,
        /// The reach, metres.
        reach_m: f32,
    },
    /// The character has no hand segment on that side.
    #[error("the character has no {0} hand")]
    NoHand(&'static str),
    /// The target collider is not in the world or has no rigid body.
    #[error("{0} is not a collider on a rigid body")]
    NoTarget(String),
    /// The target is the hand itself.
    #[error("the {0} hand cannot grasp itself")]
    SelfGrasp(&'static str),
    /// The hand already holds something.
    #[error("the {hand} hand already holds {object}")]
    Busy {
        /// `"left"` or `"right"`.
        hand: &'static str,
        /// What it holds.
        object: String,
    },
}

/// What to grasp: a collider and the name it goes by in reports and messages.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GraspTarget {
    /// The name (an object's name, or `character/segment`).
    pub name: String,
    /// Its collider.
    pub collider: ColliderHandle,
}

/// One grasp attempt, for the report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GraspRecord {
    /// `"left"` or `"right"`.
    pub hand: String,
    /// The target's name.
    pub object: String,
    /// The mode asked for.
    pub mode: GraspMode,
    /// When it was asked for, simulated seconds.
    pub start_s: f64,
    /// When it was released (`None`: held until the end, or refused).
    pub end_s: Option<f64>,
    /// Why it was refused (`None`: it held).
    pub refused_reason: Option<String>,
}

#[derive(Debug, Clone)]
struct ActiveGrasp {
    mode: GraspMode,
    hand_body: RigidBodyHandle,
    target_body: RigidBodyHandle,
    hand_anchor_m: Vec3,
    target_anchor_m: Vec3,
    joint: Option<ImpulseJointHandle>,
    record: usize,
}

/// The grasps of one character's two hands.
#[derive(Debug, Clone, Default)]
pub struct Grasps {
    /// Reach and soft-spring settings.
    pub settings: GraspSettings,
    active: [Option<ActiveGrasp>; 2],
    records: Vec<GraspRecord>,
}

impl Grasps {
    /// No grasps, with `settings`.
    pub fn new(settings: GraspSettings) -> Self {
        Self {
            settings,
            ..Self::default()
        }
    }

    /// Every grasp attempt so far, in order.
    pub fn records(&self) -> &[GraspRecord] {
        &self.records
    }

    /// Whether the `side` hand holds something, and how.
    pub fn holding(&self, side: Side) -> Option<GraspMode> {
        self.active[side.index()].as_ref().map(|g| g.mode)
    }

    /// Gap between the surface of `character`'s `side` hand and the surface of `collider`,
    /// metres (0 when they overlap), by point projection of the hand's centre of mass onto
    /// the collider's shape, less the hand capsule's radius.
    pub fn reach_distance_m(
        world: &PhysicsWorld,
        character: &Character,
        side: Side,
        collider: ColliderHandle,
    ) -> Option<f32> {
        let (hand, _) = hand_segment(character, side)?;
        let seg = &character.spec().segments[hand];
        let body = world.rapier.bodies.get(character.bodies()[hand])?;
        let point = body.position().transform_point(seg.com_in_body_m);
        let co = world.rapier.colliders.get(collider)?;
        let projection = co.shape().project_point(co.position(), point, true);
        if projection.is_inside {
            return Some(0.0);
        }
        Some((projection.point.distance(point) - seg.radius_m).max(0.0))
    }

    /// Starts a grasp of `target` by `character`'s `side` hand at time `now_s`. On refusal
    /// nothing in the world changes; the attempt is recorded either way.
    pub fn start(
        &mut self,
        world: &mut PhysicsWorld,
        character: &Character,
        side: Side,
        target: &GraspTarget,
        mode: GraspMode,
        now_s: f64,
    ) -> Result<(), GraspRefusal> {
        let result = self.try_start(world, character, side, target, mode);
        let refused_reason = result.as_ref().err().map(ToString::to_string);
        self.records.push(GraspRecord {
            hand: side.name().to_owned(),
            object: target.name.clone(),
            mode,
            start_s: now_s,
            end_s: None,
            refused_reason,
        });
        let mut grasp = result?;
        grasp.record = self.records.len() - 1;
        self.active[side.index()] = Some(grasp);
        Ok(())
    }

    fn try_start(
        &self,
        world: &mut PhysicsWorld,
        character: &Character,
        side: Side,
        target: &GraspTarget,
        mode: GraspMode,
    ) -> Result<ActiveGrasp, GraspRefusal> {
        let hand_name = side.name();
        if let Some(active) = &self.active[side.index()] {
            return Err(GraspRefusal::Busy {
                hand: hand_name,
                object: self.records[active.record].object.clone(),
            });
        }
        let (hand, _) = hand_segment(character, side).ok_or(GraspRefusal::NoHand(hand_name))?;
        let hand_body = character.bodies()[hand];
        let target_body = world
            .rapier
            .colliders
            .get(target.collider)
            .and_then(rapier3d::prelude::Collider::parent)
            .ok_or_else(|| GraspRefusal::NoTarget(target.name.clone()))?;
        if target_body == hand_body {
            return Err(GraspRefusal::SelfGrasp(hand_name));
        }
        let distance_m = Self::reach_distance_m(world, character, side, target.collider)
            .ok_or_else(|| GraspRefusal::NoTarget(target.name.clone()))?;
        if distance_m > self.settings.reach_m {
            return Err(GraspRefusal::OutOfReach {
                hand: hand_name,
                object: target.name.clone(),
                distance_m,
                reach_m: self.settings.reach_m,
            });
        }
        let bodies = &world.rapier.bodies;
        let hand_pose = *bodies[hand_body].position();
        let target_pose = *bodies[target_body].position();
        let hand_anchor_m = character.spec().segments[hand].com_in_body_m;
        let hand_point = hand_pose.transform_point(hand_anchor_m);
        let target_anchor_m = target_pose.inverse_transform_point(hand_point);
        let joint = match mode {
            GraspMode::Soft => None,
            GraspMode::Hard => {
                let frame1 = Pose::from_parts(hand_anchor_m, Quat::IDENTITY);
                let frame2 = target_pose.inverse() * hand_pose * frame1;
                let joint = FixedJointBuilder::new()
                    .local_frame1(frame1)
                    .local_frame2(frame2)
                    .contacts_enabled(false);
                Some(
                    world
                        .rapier
                        .impulse_joints
                        .insert(hand_body, target_body, joint, true),
                )
            }
        };
        Ok(ActiveGrasp {
            mode,
            hand_body,
            target_body,
            hand_anchor_m,
            target_anchor_m,
            joint,
            record: 0,
        })
    }

    /// Releases what the `side` hand holds at `now_s` (removing a hard grasp's joint);
    /// returns whether it held something.
    pub fn stop(&mut self, world: &mut PhysicsWorld, side: Side, now_s: f64) -> bool {
        let Some(grasp) = self.active[side.index()].take() else {
            return false;
        };
        if let Some(joint) = grasp.joint {
            world.rapier.impulse_joints.remove(joint, true);
        }
        if let Some(record) = self.records.get_mut(grasp.record) {
            record.end_s = Some(now_s);
        }
        true
    }

    /// World positions of the hand point and the object point of the `side` grasp.
    pub fn anchor_points_m(&self, world: &PhysicsWorld, side: Side) -> Option<(Vec3, Vec3)> {
        let g = self.active[side.index()].as_ref()?;
        let bodies = &world.rapier.bodies;
        let hand = bodies
            .get(g.hand_body)?
            .position()
            .transform_point(g.hand_anchor_m);
        let target = bodies
            .get(g.target_body)?
            .position()
            .transform_point(g.target_anchor_m);
        Some((hand, target))
    }

    /// Distance between the hand point and the object point of the `side` grasp, metres.
    pub fn error_m(&self, world: &PhysicsWorld, side: Side) -> Option<f32> {
        self.anchor_points_m(world, side)
            .map(|(a, b)| a.distance(b))
    }

    /// Adds the soft grasps' spring forces for the next step (hard grasps are joints and
    /// need nothing here).
    pub fn apply(&self, world: &mut PhysicsWorld) {
        let (k, d) = (
            self.settings.stiffness_n_per_m,
            self.settings.damping_n_s_per_m,
        );
        for g in self.active.iter().flatten() {
            if g.mode != GraspMode::Soft {
                continue;
            }
            let bodies = &world.rapier.bodies;
            let (Some(hand), Some(target)) = (bodies.get(g.hand_body), bodies.get(g.target_body))
            else {
                continue;
            };
            let hand_point = hand.position().transform_point(g.hand_anchor_m);
            let target_point = target.position().transform_point(g.target_anchor_m);
            let relative_velocity =
                target.velocity_at_point(target_point) - hand.velocity_at_point(hand_point);
            let force = (target_point - hand_point) * k + relative_velocity * d;
            if !force.is_finite() {
                continue;
            }
            let bodies = &mut world.rapier.bodies;
            bodies[g.hand_body].add_force_at_point(force, hand_point, true);
            bodies[g.target_body].add_force_at_point(-force, target_point, true);
        }
    }
}

/// The hand segment of `side` and its kind.
fn hand_segment(character: &Character, side: Side) -> Option<(usize, SegmentKind)> {
    let kind = side.hand();
    character.spec().find(kind).map(|s| (s, kind))
}
