//! The body solver: from the plan at one time to a [`Pose`] of the built-in skeleton.
//!
//! Order: the feet (planned) give the support centre the pelvis follows; the action intents are
//! cross-faded (trunk posture blended linearly, hand goals resolved to world points then
//! blended); the pelvis height is the highest that keeps both legs reachable; then two-bone IK
//! places the arms and legs, and the head looks where the newest action looks.

use glam::{Quat, Vec2, Vec3};
use kdcap_mocap::{Pose, Skeleton};

use crate::actions::{Frame, HandGoal, Intent, Trunk, intent};
use crate::blend::{smoothstep, soft_min};
use crate::feet::{FootPlace, ankle_position, smoothed_support};
use crate::ik::TwoBoneLimb;
use crate::plan::{Plan, forward, left, side_sign};
use crate::skeleton::{Proportions, joint};

/// Width of the window the pelvis smooths the support centre over, seconds.
const SUPPORT_WINDOW_S: f32 = 0.6;
/// The longest the legs stretch (fraction of their length) when the pelvis height is chosen.
const LEG_EXTENSION: f32 = 0.99;
/// Softness of the pelvis-height minimum, metres.
const HEIGHT_SOFTNESS_M: f32 = 0.015;

/// The solver's fixed data: the skeleton's offsets and limbs.
#[derive(Debug, Clone, PartialEq)]
pub struct BodySolver {
    skeleton: Skeleton,
    body: Proportions,
    legs: [TwoBoneLimb; 2],
    arms: [TwoBoneLimb; 2],
}

/// The action layers active at one time: the oldest fully faded-in one (weight 1), then each
/// newer one with its cross-fade weight over what came before. Intents are computed where they
/// are blended, so solving a pose allocates nothing.
#[derive(Clone, Copy)]
struct Layers<'a> {
    plan: &'a Plan,
    body: Proportions,
    t: f32,
    oldest: usize,
    newest: usize,
}

impl<'a> Layers<'a> {
    fn at(plan: &'a Plan, body: Proportions, t: f32) -> Self {
        let newest = plan.segments.partition_point(|s| s.start_s <= t).max(1) - 1;
        let mut layers = Self {
            plan,
            body,
            t,
            oldest: newest,
            newest,
        };
        while layers.oldest > 0 && layers.weight(layers.oldest) < 1.0 {
            layers.oldest -= 1;
        }
        layers
    }

    /// Segment `i`'s cross-fade weight at `t` (the first segment's is 1).
    fn weight(&self, i: usize) -> f32 {
        let s = &self.plan.segments[i];
        if i == 0 {
            1.0
        } else {
            smoothstep((self.t - s.start_s) / s.blend_s)
        }
    }

    /// `value` of the oldest layer's intent, then of each newer one `mix`ed in by its weight.
    fn blend<T>(
        &self,
        mut value: impl FnMut(&Intent) -> T,
        mut mix: impl FnMut(T, T, f32) -> T,
    ) -> T {
        let intent_of = |i: usize| intent(&self.plan.segments[i], self.body, self.t);
        let base = value(&intent_of(self.oldest));
        (self.oldest + 1..=self.newest).fold(base, |acc, i| {
            mix(acc, value(&intent_of(i)), self.weight(i))
        })
    }
}

impl BodySolver {
    /// A solver for the built-in skeleton of `body`'s height.
    pub fn new(skeleton: Skeleton, body: Proportions) -> Self {
        let legs = [0, 1].map(|_| TwoBoneLimb {
            upper_m: body.thigh_m(),
            lower_m: body.shank_m(),
            rest_dir: Vec3::NEG_Y,
            hinge_axis: Vec3::X,
            soften_from: 1.0,
        });
        let arms = [0, 1].map(|s| TwoBoneLimb {
            upper_m: body.upper_arm_m(),
            lower_m: body.forearm_m(),
            rest_dir: Vec3::X * side_sign(s),
            hinge_axis: Vec3::NEG_Y * side_sign(s),
            soften_from: 0.85,
        });
        Self {
            skeleton,
            body,
            legs,
            arms,
        }
    }

    /// The body proportions.
    pub fn proportions(&self) -> Proportions {
        self.body
    }

    /// The skeleton poses are on.
    pub fn skeleton(&self) -> &Skeleton {
        &self.skeleton
    }

    fn offset(&self, j: usize) -> Vec3 {
        self.skeleton.joints[j].offset
    }

    /// Writes the pose at time `t` (seconds, clamped to the plan) into `pose`.
    pub fn pose_into(&self, plan: &Plan, t: f32, pose: &mut Pose) {
        let t = t.clamp(0.0, plan.duration_s);
        let n = self.skeleton.joint_count();
        pose.translations.clear();
        pose.translations
            .extend(self.skeleton.joints.iter().map(|j| j.offset));
        pose.rotations.clear();
        pose.rotations.resize(n, Quat::IDENTITY);

        let mid_foot = 0.5 * self.body.ankle_to_ball_m();
        let (centre, yaw) = smoothed_support(&plan.feet, mid_foot, t, SUPPORT_WINDOW_S);
        let now = Frame {
            origin: centre,
            yaw,
        };
        let layers = Layers::at(plan, self.body, t);
        let trunk = layers.blend(|intent| intent.trunk, Trunk::lerp);
        let feet = [0, 1].map(|s| plan.feet[s].state_at(t).place);

        // Pelvis: over the support centre, shifted by the sway, back when leaning forward.
        let pelvis_rot = Quat::from_rotation_y(yaw) * Quat::from_rotation_x(0.3 * trunk.lean_rad);
        let xz =
            centre + left(yaw) * trunk.sway_m - forward(yaw) * (0.25 * trunk.lean_rad.max(0.0));
        let root_y = self.pelvis_height(pelvis_rot, xz, &feet, trunk.crouch_m);
        let root = Vec3::new(xz.x, root_y, xz.y);
        pose.translations[joint::HIPS] = root;
        pose.rotations[joint::HIPS] = pelvis_rot;

        // Spine and chest share the lean, twist and breathing.
        let spine_local = Quat::from_rotation_y(0.5 * trunk.twist_rad)
            * Quat::from_rotation_x(0.35 * trunk.lean_rad - 0.3 * trunk.breath_rad);
        let chest_local = Quat::from_rotation_y(0.5 * trunk.twist_rad)
            * Quat::from_rotation_x(0.35 * trunk.lean_rad - trunk.breath_rad);
        pose.rotations[joint::SPINE] = spine_local;
        pose.rotations[joint::CHEST] = chest_local;
        let spine_pos = root + pelvis_rot * self.offset(joint::SPINE);
        let spine_rot = pelvis_rot * spine_local;
        let chest_pos = spine_pos + spine_rot * self.offset(joint::CHEST);
        let chest_rot = spine_rot * chest_local;

        let hands = self.hand_targets(layers, now, chest_pos, chest_rot, &feet);
        for side in 0..2 {
            self.solve_arm(side, hands[side], now, chest_pos, chest_rot, pose);
            self.solve_leg(side, root, pelvis_rot, feet[side], yaw, pose);
        }
        self.solve_head(layers, now, chest_pos, chest_rot, pose);
    }

    /// The highest pelvis height at most `standing − crouch` that keeps both ankles within
    /// reach, smoothly.
    fn pelvis_height(
        &self,
        pelvis_rot: Quat,
        xz: Vec2,
        feet: &[FootPlace; 2],
        crouch_m: f32,
    ) -> f32 {
        let mut limits = [self.body.hip_height_m() - crouch_m, 0.0, 0.0];
        for side in 0..2 {
            let hip = pelvis_rot * self.offset(joint::UP_LEG[side]);
            let ankle = ankle_position(feet[side], self.body.ankle_height_m());
            let horizontal = Vec2::new(ankle.x - xz.x - hip.x, ankle.z - xz.y - hip.z).length();
            let reach = LEG_EXTENSION * self.legs[side].length_m();
            let vertical = (reach * reach - horizontal * horizontal).max(0.0).sqrt();
            limits[side + 1] = ankle.y + vertical - hip.y;
        }
        soft_min(&limits, HEIGHT_SOFTNESS_M)
    }

    fn shoulder_world(&self, side: usize, chest_pos: Vec3, chest_rot: Quat) -> Vec3 {
        let clavicle = chest_pos + chest_rot * self.offset(joint::SHOULDER[side]);
        clavicle + chest_rot * self.offset(joint::ARM[side])
    }

    /// Every layer's hand goals resolved to world points, then cross-faded.
    fn hand_targets(
        &self,
        layers: Layers<'_>,
        now: Frame,
        chest_pos: Vec3,
        chest_rot: Quat,
        feet: &[FootPlace; 2],
    ) -> [Vec3; 2] {
        [0, 1].map(|side| {
            let shoulder = self.shoulder_world(side, chest_pos, chest_rot);
            let resolve = |goal: HandGoal| match goal {
                HandGoal::World(p) => p,
                HandGoal::Body(offset) => shoulder + now.world_from_frame(offset),
                HandGoal::Hang => {
                    // The arm swings opposite to the other leg.
                    let other = feet[1 - side];
                    let stride = now
                        .frame_from_world(Vec3::new(
                            other.xz.x - now.origin.x,
                            0.0,
                            other.xz.y - now.origin.y,
                        ))
                        .z;
                    let arm = self.arms[side].length_m();
                    shoulder
                        + now.world_from_frame(Vec3::new(
                            side_sign(side) * 0.08 * arm,
                            -0.99 * arm,
                            0.05 * arm + 0.5 * stride,
                        ))
                }
            };
            // Blend around the shoulder (direction and distance), bulging out in front when
            // the hand crosses over, so a hand never passes through the shoulder.
            let via = now
                .world_from_frame(Vec3::new(0.5 * side_sign(side), 0.0, 1.0))
                .normalize();
            let relative = layers.blend(
                |intent| resolve(intent.hands[side]) - shoulder,
                |a, b, w| blend_around(a, b, w, via),
            );
            shoulder + relative
        })
    }

    fn solve_arm(
        &self,
        side: usize,
        hand: Vec3,
        now: Frame,
        chest_pos: Vec3,
        chest_rot: Quat,
        pose: &mut Pose,
    ) {
        let limb = &self.arms[side];
        let rest_shoulder = self.shoulder_world(side, chest_pos, chest_rot);
        // Raise the clavicle as the hand rises above the shoulder.
        let raise = smoothstep((hand.y - rest_shoulder.y) / limb.length_m());
        let clavicle_local = Quat::from_rotation_z(side_sign(side) * 0.35 * raise);
        let clavicle_pos = chest_pos + chest_rot * self.offset(joint::SHOULDER[side]);
        let clavicle_rot = chest_rot * clavicle_local;
        let shoulder = clavicle_pos + clavicle_rot * self.offset(joint::ARM[side]);
        // The elbow points down and back, out and forward once the hand is overhead.
        let outward = now.world_from_frame(Vec3::X * side_sign(side));
        let fwd = now.world_from_frame(Vec3::Z);
        let pole = (outward * 0.15 - Vec3::Y * 0.6 - fwd * 0.6) * (1.0 - raise)
            + (outward * 0.7 + fwd * 0.3) * raise;
        let solution = limb.solve(shoulder, hand, pole);
        pose.rotations[joint::SHOULDER[side]] = clavicle_local;
        pose.rotations[joint::ARM[side]] = clavicle_rot.inverse() * solution.upper_world;
        pose.rotations[joint::FOREARM[side]] = solution.hinge_local(limb);
    }

    fn solve_leg(
        &self,
        side: usize,
        root: Vec3,
        pelvis_rot: Quat,
        foot: FootPlace,
        yaw: f32,
        pose: &mut Pose,
    ) {
        let limb = &self.legs[side];
        let hip = root + pelvis_rot * self.offset(joint::UP_LEG[side]);
        let ankle = ankle_position(foot, self.body.ankle_height_m());
        let knee_dir =
            (forward(yaw) + forward(foot.yaw)) * 0.5 + left(yaw) * (0.15 * side_sign(side));
        let solution = limb.solve(hip, ankle, Vec3::new(knee_dir.x, 0.0, knee_dir.y));
        let leg_world = solution.upper_world * solution.hinge_local(limb);
        pose.rotations[joint::UP_LEG[side]] = pelvis_rot.inverse() * solution.upper_world;
        pose.rotations[joint::LEG[side]] = solution.hinge_local(limb);
        pose.rotations[joint::FOOT[side]] = leg_world.inverse() * Quat::from_rotation_y(foot.yaw);
    }

    fn solve_head(
        &self,
        layers: Layers<'_>,
        now: Frame,
        chest_pos: Vec3,
        chest_rot: Quat,
        pose: &mut Pose,
    ) {
        let neck_pos = chest_pos + chest_rot * self.offset(joint::NECK);
        let head_pos = neck_pos + chest_rot * self.offset(joint::HEAD);
        // Look angles (yaw left, pitch down) per layer, blended.
        let angles = |look: Option<Vec3>| {
            look.map_or(Vec2::new(0.0, 0.1), |p| {
                let d = now.frame_from_world(p - head_pos);
                let yaw = d.x.atan2(d.z.max(0.05)).clamp(-1.0, 1.0);
                let pitch = (-d.y)
                    .atan2(Vec2::new(d.x, d.z).length().max(0.05))
                    .clamp(-0.6, 0.7);
                Vec2::new(0.8 * yaw, 0.8 * pitch)
            })
        };
        let look = layers.blend(|intent| angles(intent.look), Vec2::lerp);
        let desired = Quat::from_rotation_y(now.yaw + look.x) * Quat::from_rotation_x(look.y);
        let needed = chest_rot.inverse() * desired;
        let neck_local = Quat::IDENTITY.slerp(needed, 0.5);
        pose.rotations[joint::NECK] = neck_local;
        pose.rotations[joint::HEAD] = neck_local.inverse() * needed;
    }
}

/// Blends two offsets from a centre by direction and distance; where the directions differ by
/// more than about 120° the path bulges toward `via` (unit) instead of through the centre.
fn blend_around(a: Vec3, b: Vec3, s: f32, via: Vec3) -> Vec3 {
    let (la, lb) = (a.length(), b.length());
    let (da, db) = (a / la.max(1.0e-6), b / lb.max(1.0e-6));
    let bulge = (0.5 - da.dot(db)).max(0.0) * 4.0 * s * (1.0 - s);
    let dir = (da.lerp(db, s) + via * bulge).normalize_or(via);
    dir * (la + (lb - la) * s)
}
