//! Letting go when the performance does: a grasp outlives the performer's intent once the
//! performed hand has left the grasped point. The rule: since the grasp began, the performed
//! hand (relative to the performed pelvis) has moved away from where the held point went
//! (relative to the simulated pelvis) by more than [`LET_GO_DISTANCE_M`] × the character's
//! scale, for [`LET_GO_AFTER_S`] — then the hand releases. Motions since the grasp, because a
//! grasped object often stops the hand short of the performed one (the stapler's hands hold
//! 30 cm from the performance's); relative to the pelvis, so a character carried off bodily
//! (the balloon) keeps its hold; a hand that carries the object along (a pull, a lift) keeps
//! it too. The rule holds only while the kinematic servo places the body (kp > 0 and the
//! kinematic forces at least half on): with them off (the balloon's gains in the air, kp 0),
//! the pose is no longer the performance's and says nothing about the hand's intent.

use glam::Vec3;
use kdcap_physics::{PhysicsWorld, SegmentKind, Side};

use crate::DrivenCharacter;

/// How far the performed hand must have moved away from the held point to let go, metres at
/// scale 1. Measured on the shipped scenes: the stapler stand-in dropping its arms reaches
/// 0.49 m; a tug-of-war pull against the other team 0.28 m; the giant lifting the small
/// character 0.54 m at scale 1.8 (0.30 m at scale 1).
pub const LET_GO_DISTANCE_M: f32 = 0.35;

/// How long the hand must stay that far away, seconds (a quick jerk does not let go).
pub const LET_GO_AFTER_S: f64 = 0.3;

/// Per hand: where the performed hand and the held point stood (relative to their pelvises)
/// when the grasp began, and since when the hand has been away.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct LetGo {
    at_grasp: [Option<(Vec3, Vec3)>; 2],
    away_since_s: [Option<f64>; 2],
}

impl DrivenCharacter {
    /// After a step at `now_s`: releases every grasp the performance has let go of (the
    /// module's rule).
    pub(crate) fn let_go_as_performed(&mut self, world: &mut PhysicsWorld, now_s: f64) {
        let limit = LET_GO_DISTANCE_M * self.character.spec().scale;
        let placed = self.controller.gains.kp > 0.0 && self.controller.blend.kinematic() >= 0.5;
        for (i, (side, kind)) in [
            (Side::Left, SegmentKind::LeftHand),
            (Side::Right, SegmentKind::RightHand),
        ]
        .into_iter()
        .enumerate()
        {
            let Some((performed, held)) = self.hand_and_held(world, side, kind) else {
                self.contacts.let_go.at_grasp[i] = None;
                self.contacts.let_go.away_since_s[i] = None;
                continue;
            };
            let state = &mut self.contacts.let_go;
            let (performed0, held0) = *state.at_grasp[i].get_or_insert((performed, held));
            let away = ((performed - performed0) - (held - held0)).length();
            if !(placed && away > limit) {
                state.away_since_s[i] = None;
                continue;
            }
            let start = *state.away_since_s[i].get_or_insert(now_s);
            if now_s - start >= LET_GO_AFTER_S - 1e-9 {
                state.at_grasp[i] = None;
                state.away_since_s[i] = None;
                self.contacts.grasps.stop(world, side, now_s);
            }
        }
    }

    /// The performed `kind` hand relative to the performed pelvis, and the point its `side`
    /// grasp holds relative to the simulated pelvis; `None` when it holds nothing.
    fn hand_and_held(
        &self,
        world: &PhysicsWorld,
        side: Side,
        kind: SegmentKind,
    ) -> Option<(Vec3, Vec3)> {
        let (_, object_point) = self.contacts.grasps.anchor_points_m(world, side)?;
        let hand = self.character.spec().find(kind)?;
        let targets = &self.targets().com_m;
        let pelvis = self.state().segments.first()?.com_m;
        let performed = *targets.get(hand)? - *targets.first()?;
        let held = object_point - pelvis;
        (performed.is_finite() && held.is_finite()).then_some((performed, held))
    }
}
