//! Measurements that tell plausible human motion on the built-in skeleton from broken motion,
//! and the bounds the stand-in performer keeps.

use glam::{Quat, Vec3};
use kdcap_mocap::{Pose, Skeleton, WorldPose};

use crate::skeleton::{Proportions, joint};

/// The bounds every performance keeps.
pub mod bounds {
    /// Bone lengths stay constant to this, metres.
    pub const BONE_LENGTH_M: f32 = 1.0e-4;
    /// A planted foot drifts less than this over its stance, metres.
    pub const STANCE_DRIFT_M: f32 = 0.01;
    /// No joint moves more than this from one frame to the next at 120 Hz, metres.
    pub const STEP_AT_120_HZ_M: f32 = 0.05;
    /// No joint turns faster than this relative to its parent, radians per second.
    pub const ANGULAR_SPEED_RAD_S: f32 = 25.0;
    /// No foot point goes further below the floor than this, metres.
    pub const PENETRATION_M: f32 = 0.005;
    /// The lowest foot point is never further above the floor than this (no floating), metres.
    pub const FLOAT_M: f32 = 0.01;
    /// A landing foot within [`FLOAT_M`] of the floor moves less than this horizontally before
    /// it plants (no sliding in), metres.
    pub const LANDING_SLIDE_M: f32 = 0.03;
    /// Largest knee or elbow flexion, radians (150°).
    pub const HINGE_MAX_RAD: f32 = 2.62;
}

/// The worst value of each measurement over a clip.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Report {
    /// Largest change of any bone's length from its rest length, metres.
    pub bone_length_error_m: f32,
    /// Largest joint displacement between consecutive frames, scaled to 120 Hz, metres.
    pub max_step_m: f32,
    /// Where the largest step happens: (frame, joint index).
    pub max_step_at: (usize, usize),
    /// Largest local angular speed of any joint, radians per second.
    pub max_angular_speed_rad_s: f32,
    /// Where the largest angular speed happens: (frame, joint index).
    pub max_angular_speed_at: (usize, usize),
    /// Largest drift of a planted foot (ankle and ball) over a stance, metres.
    pub max_stance_drift_m: f32,
    /// Largest horizontal distance a foot point (heel, ball, toe tip) travels while its foot
    /// is within [`bounds::FLOAT_M`] of the floor just before a stance begins, metres.
    pub max_landing_slide_m: f32,
    /// Lowest point of any foot (heel, ball, toe tip) below the floor, metres (positive: below).
    pub max_penetration_m: f32,
    /// Largest height of the lowest foot point (how far the body floats), metres.
    pub max_float_m: f32,
    /// Knee or elbow rotation off its hinge axis or bent backwards, radians (0 when fine).
    pub hinge_violation_rad: f32,
    /// Largest knee or elbow flexion, radians.
    pub max_hinge_rad: f32,
    /// How many (frame, joint) rotations left their joint's range.
    pub range_violations: usize,
    /// The first of them: (frame, joint index, radians from rest).
    pub first_range_violation: Option<(usize, usize, f32)>,
}

impl Report {
    /// Every bound this report breaks, in words (empty: plausible).
    pub fn violations(&self) -> Vec<String> {
        let mut out = Vec::new();
        let mut check = |ok: bool, what: String| {
            if !ok {
                out.push(what);
            }
        };
        check(
            self.bone_length_error_m < bounds::BONE_LENGTH_M,
            format!("bone length changes by {} m", self.bone_length_error_m),
        );
        check(
            self.max_step_m < bounds::STEP_AT_120_HZ_M,
            format!(
                "a joint jumps {} m in one 120 Hz frame (frame, joint) {:?}",
                self.max_step_m, self.max_step_at
            ),
        );
        check(
            self.max_angular_speed_rad_s < bounds::ANGULAR_SPEED_RAD_S,
            format!(
                "a joint turns at {} rad/s (frame, joint) {:?}",
                self.max_angular_speed_rad_s, self.max_angular_speed_at
            ),
        );
        check(
            self.max_stance_drift_m < bounds::STANCE_DRIFT_M,
            format!("a planted foot drifts {} m", self.max_stance_drift_m),
        );
        check(
            self.max_landing_slide_m < bounds::LANDING_SLIDE_M,
            format!(
                "a landing foot slides {} m within 1 cm of the floor",
                self.max_landing_slide_m
            ),
        );
        check(
            self.max_penetration_m < bounds::PENETRATION_M,
            format!("a foot goes {} m into the floor", self.max_penetration_m),
        );
        check(
            self.max_float_m < bounds::FLOAT_M,
            format!("the body floats {} m above the floor", self.max_float_m),
        );
        check(
            self.hinge_violation_rad < 0.01,
            format!(
                "a knee or elbow leaves its hinge by {} rad",
                self.hinge_violation_rad
            ),
        );
        check(
            self.max_hinge_rad < bounds::HINGE_MAX_RAD,
            format!("a knee or elbow bends {} rad", self.max_hinge_rad),
        );
        check(
            self.range_violations == 0,
            format!(
                "{} joint rotations out of range, first {:?}",
                self.range_violations, self.first_range_violation
            ),
        );
        out
    }
}

/// The most each joint may turn from its rest orientation, radians (knees and elbows are
/// checked as hinges instead; shoulders from the T-pose may turn anywhere).
fn range_rad(j: usize) -> f32 {
    match j {
        joint::HIPS => std::f32::consts::TAU,
        joint::SPINE | joint::CHEST => 0.7,
        joint::NECK | joint::HEAD => 1.0,
        _ if joint::SHOULDER.contains(&j) => 0.5,
        _ if joint::UP_LEG.contains(&j) => 2.1,
        _ if joint::FOOT.contains(&j) => 0.9,
        _ if joint::HAND.contains(&j) || joint::TOE.contains(&j) => 1.0,
        _ => std::f32::consts::PI,
    }
}

/// Measures `poses` of the built-in skeleton of `body`'s height sampled at `rate_hz`;
/// `stances[side]` lists the frame ranges in which that foot is planted.
pub fn measure(
    skeleton: &Skeleton,
    body: Proportions,
    poses: &[Pose],
    rate_hz: f32,
    stances: &[Vec<(usize, usize)>; 2],
) -> Report {
    let mut report = Report::default();
    let worlds: Vec<WorldPose> = poses
        .iter()
        .map(|p| p.forward_kinematics(skeleton))
        .collect();
    let step_scale = rate_hz / 120.0;
    for (f, world) in worlds.iter().enumerate() {
        for (j, jt) in skeleton.joints.iter().enumerate() {
            if let Some(p) = jt.parent {
                let len = world.positions[j].distance(world.positions[p]);
                report.bone_length_error_m = report
                    .bone_length_error_m
                    .max((len - jt.offset.length()).abs());
            }
            let angle = range_angle(poses[f].rotations[j]);
            if angle > range_rad(j) && !is_hinge(j) {
                report.range_violations += 1;
                report.first_range_violation.get_or_insert((f, j, angle));
            }
        }
        for side in 0..2 {
            let (off_axis, flexion) = hinge_state(poses[f].rotations[joint::LEG[side]], Vec3::X);
            let elbow_axis = Vec3::NEG_Y * if side == 0 { 1.0 } else { -1.0 };
            let (off_axis_e, flexion_e) =
                hinge_state(poses[f].rotations[joint::FOREARM[side]], elbow_axis);
            report.hinge_violation_rad = report
                .hinge_violation_rad
                .max(off_axis)
                .max(off_axis_e)
                .max(-flexion.min(flexion_e).min(0.0));
            report.max_hinge_rad = report.max_hinge_rad.max(flexion).max(flexion_e);
        }
        let lowest = foot_points(world, body)
            .into_iter()
            .flatten()
            .fold(f32::INFINITY, |m, p| m.min(p.y));
        report.max_penetration_m = report.max_penetration_m.max(-lowest);
        report.max_float_m = report.max_float_m.max(lowest);
        if f > 0 {
            let prev = &worlds[f - 1];
            for j in 0..skeleton.joint_count() {
                let step = world.positions[j].distance(prev.positions[j]) / step_scale;
                if step > report.max_step_m {
                    report.max_step_m = step;
                    report.max_step_at = (f, j);
                }
                let dq = poses[f - 1].rotations[j].inverse() * poses[f].rotations[j];
                let speed = range_angle(dq) * rate_hz;
                if speed > report.max_angular_speed_rad_s {
                    report.max_angular_speed_rad_s = speed;
                    report.max_angular_speed_at = (f, j);
                }
            }
        }
    }
    let feet: Vec<[[Vec3; 3]; 2]> = worlds.iter().map(|w| foot_points(w, body)).collect();
    for (side, ranges) in stances.iter().enumerate() {
        for &(first, _) in ranges {
            report.max_landing_slide_m = report
                .max_landing_slide_m
                .max(landing_slide_m(&feet, side, first));
        }
    }
    for (side, ranges) in stances.iter().enumerate() {
        for &(first, last) in ranges {
            let anchor = [
                worlds[first].positions[joint::FOOT[side]],
                worlds[first].positions[joint::TOE[side]],
            ];
            for world in &worlds[first..=last.min(worlds.len() - 1)] {
                let now = [
                    world.positions[joint::FOOT[side]],
                    world.positions[joint::TOE[side]],
                ];
                for k in 0..2 {
                    report.max_stance_drift_m =
                        report.max_stance_drift_m.max(now[k].distance(anchor[k]));
                }
            }
        }
    }
    report
}

/// How far (horizontally) side `side`'s foot points travel from the first of the frames just
/// before `plant` in which the foot is within [`bounds::FLOAT_M`] of the floor, to `plant`.
fn landing_slide_m(feet: &[[[Vec3; 3]; 2]], side: usize, plant: usize) -> f32 {
    let Some(planted) = feet.get(plant) else {
        return 0.0;
    };
    let near_floor =
        |f: usize| feet[f][side].iter().fold(f32::INFINITY, |m, p| m.min(p.y)) <= bounds::FLOAT_M;
    let mut start = plant;
    while start > 0 && near_floor(start - 1) {
        start -= 1;
    }
    feet[start][side]
        .iter()
        .zip(&planted[side])
        .map(|(a, b)| Vec3::new(a.x - b.x, 0.0, a.z - b.z).length())
        .fold(0.0, f32::max)
}

fn is_hinge(j: usize) -> bool {
    joint::LEG.contains(&j) || joint::FOREARM.contains(&j)
}

/// The rotation angle of `q`, radians in [0, π].
fn range_angle(q: Quat) -> f32 {
    2.0 * q.w.abs().min(1.0).acos()
}

/// How far a hinge joint's rotation leaves its axis (radians) and its signed flexion.
fn hinge_state(q: Quat, axis: Vec3) -> (f32, f32) {
    let v = q.to_scaled_axis();
    let flexion = v.dot(axis);
    ((v - axis * flexion).length(), flexion)
}

/// Heel, ball and toe tip of both feet, world metres.
fn foot_points(world: &WorldPose, body: Proportions) -> [[Vec3; 3]; 2] {
    [0, 1].map(|side| {
        let ankle = world.positions[joint::FOOT[side]];
        let heel = ankle
            + world.rotations[joint::FOOT[side]]
                * Vec3::new(0.0, -body.ankle_height_m(), -body.ankle_to_heel_m());
        let ball = world.positions[joint::TOE[side]];
        let tip = ball + world.rotations[joint::TOE[side]] * Vec3::Z * body.ball_to_toe_tip_m();
        [heel, ball, tip]
    })
}
