//! The built-in humanoid skeleton, proportioned from a standing height.
//!
//! Segment lengths are fractions of the standing height H from the anthropometric table of
//! Drillis & Contini (1966, "Body segment parameters", Report 1166-03, New York University), as
//! reproduced in D. A. Winter, *Biomechanics and Motor Control of Human Movement* (4th ed.,
//! 2009), Fig. 4.1. The skeleton is in metres, Y up, facing +Z, the performer's left on +X, in a
//! T-pose at rest (arms along ±X, legs straight down, feet flat with the balls of the feet on
//! the floor y = 0).

use glam::Vec3;
use kdcap_mocap::{Channel, Joint, Skeleton};

/// The default standing height of the stand-in performer, metres.
pub const DEFAULT_HEIGHT_M: f32 = 1.75;

/// Heights of body landmarks above the floor and segment lengths, as fractions of the standing
/// height (Drillis & Contini 1966, via Winter 2009, Fig. 4.1).
mod fraction {
    /// Top of the head.
    pub const HEAD_TOP: f32 = 1.000;
    /// Chin.
    pub const CHIN: f32 = 0.870;
    /// Shoulder (acromion).
    pub const SHOULDER: f32 = 0.818;
    /// Chest (nipple line).
    pub const CHEST: f32 = 0.720;
    /// Hip joint (greater trochanter).
    pub const HIP: f32 = 0.530;
    /// Knee.
    pub const KNEE: f32 = 0.285;
    /// Ankle (lateral malleolus).
    pub const ANKLE: f32 = 0.039;
    /// Shoulder width (biacromial).
    pub const SHOULDER_WIDTH: f32 = 0.259;
    /// Hip width.
    pub const HIP_WIDTH: f32 = 0.191;
    /// Upper arm (shoulder to elbow).
    pub const UPPER_ARM: f32 = 0.186;
    /// Forearm (elbow to wrist).
    pub const FOREARM: f32 = 0.146;
    /// Hand (wrist to fingertip).
    pub const HAND: f32 = 0.108;
    /// Foot length (heel to toe tip).
    pub const FOOT: f32 = 0.152;
    /// Where the ball of the foot lies along the foot, heel = 0, toe tip = 1 (and where the
    /// ankle lies); the table gives only the length, these two are the usual anatomical
    /// landmarks.
    pub const BALL_ALONG_FOOT: f32 = 0.73;
    /// The ankle's place along the foot from the heel.
    pub const ANKLE_ALONG_FOOT: f32 = 0.25;
    /// Height of the lumbar spine joint (navel level), between hip and chest.
    pub const SPINE: f32 = 0.610;
    /// Height of the clavicle's inner end (sternoclavicular joint), just below the shoulder.
    pub const CLAVICLE: f32 = 0.800;
    /// Lateral offset of the clavicle's inner end from the midline.
    pub const CLAVICLE_X: f32 = 0.020;
}

/// Joint names of the built-in skeleton, in file (depth-first) order.
pub const JOINT_NAMES: [&str; joint::COUNT] = [
    "Hips",
    "Spine",
    "Chest",
    "Neck",
    "Head",
    "LeftShoulder",
    "LeftArm",
    "LeftForeArm",
    "LeftHand",
    "RightShoulder",
    "RightArm",
    "RightForeArm",
    "RightHand",
    "LeftUpLeg",
    "LeftLeg",
    "LeftFoot",
    "LeftToe",
    "RightUpLeg",
    "RightLeg",
    "RightFoot",
    "RightToe",
];

/// Index of each joint in [`humanoid_skeleton`]'s joint list.
pub mod joint {
    /// Hips (root, 6 channels).
    pub const HIPS: usize = 0;
    /// Lumbar spine.
    pub const SPINE: usize = 1;
    /// Chest (thoracic spine).
    pub const CHEST: usize = 2;
    /// Neck.
    pub const NECK: usize = 3;
    /// Head.
    pub const HEAD: usize = 4;
    /// Clavicles, left then right.
    pub const SHOULDER: [usize; 2] = [5, 9];
    /// Upper arms (shoulder joints).
    pub const ARM: [usize; 2] = [6, 10];
    /// Forearms (elbows).
    pub const FOREARM: [usize; 2] = [7, 11];
    /// Hands (wrists).
    pub const HAND: [usize; 2] = [8, 12];
    /// Thighs (hip joints).
    pub const UP_LEG: [usize; 2] = [13, 17];
    /// Shanks (knees).
    pub const LEG: [usize; 2] = [14, 18];
    /// Feet (ankles).
    pub const FOOT: [usize; 2] = [15, 19];
    /// Toes (balls of the feet).
    pub const TOE: [usize; 2] = [16, 20];
    /// Number of joints.
    pub const COUNT: usize = 21;
}

/// Segment lengths of a skeleton of a given height, metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Proportions {
    /// Standing height, metres.
    pub height_m: f32,
}

impl Proportions {
    /// Proportions for a standing height in metres.
    pub fn from_height(height_m: f32) -> Self {
        Self { height_m }
    }

    /// Hip-joint height above the floor when standing straight (the root's rest height).
    pub fn hip_height_m(self) -> f32 {
        fraction::HIP * self.height_m
    }

    /// Lateral offset of each hip joint from the pelvis centre.
    pub fn hip_half_width_m(self) -> f32 {
        0.5 * fraction::HIP_WIDTH * self.height_m
    }

    /// Thigh length (hip to knee).
    pub fn thigh_m(self) -> f32 {
        (fraction::HIP - fraction::KNEE) * self.height_m
    }

    /// Shank length (knee to ankle).
    pub fn shank_m(self) -> f32 {
        (fraction::KNEE - fraction::ANKLE) * self.height_m
    }

    /// Ankle height above the floor with the foot flat.
    pub fn ankle_height_m(self) -> f32 {
        fraction::ANKLE * self.height_m
    }

    /// Horizontal distance from the ankle forward to the ball of the foot.
    pub fn ankle_to_ball_m(self) -> f32 {
        (fraction::BALL_ALONG_FOOT - fraction::ANKLE_ALONG_FOOT) * fraction::FOOT * self.height_m
    }

    /// Horizontal distance from the ball of the foot to the toe tip.
    pub fn ball_to_toe_tip_m(self) -> f32 {
        (1.0 - fraction::BALL_ALONG_FOOT) * fraction::FOOT * self.height_m
    }

    /// Horizontal distance from the ankle back to the heel.
    pub fn ankle_to_heel_m(self) -> f32 {
        fraction::ANKLE_ALONG_FOOT * fraction::FOOT * self.height_m
    }

    /// Upper-arm length (shoulder to elbow).
    pub fn upper_arm_m(self) -> f32 {
        fraction::UPPER_ARM * self.height_m
    }

    /// Forearm length (elbow to wrist).
    pub fn forearm_m(self) -> f32 {
        fraction::FOREARM * self.height_m
    }

    /// Hand length (wrist to fingertip).
    pub fn hand_m(self) -> f32 {
        fraction::HAND * self.height_m
    }

    /// Height of the shoulder joints above the hip joints at rest.
    pub fn shoulder_above_hip_m(self) -> f32 {
        (fraction::SHOULDER - fraction::HIP) * self.height_m
    }

    /// Lateral offset of each shoulder joint from the midline.
    pub fn shoulder_half_width_m(self) -> f32 {
        0.5 * fraction::SHOULDER_WIDTH * self.height_m
    }
}

/// The built-in humanoid skeleton for a standing height in metres (see the module doc for the
/// proportion table). Root `Hips` has six channels (`Xposition Yposition Zposition Zrotation
/// Xrotation Yrotation`), every other joint three (`Zrotation Xrotation Yrotation`); End Sites
/// sit on the head top, the fingertips and the toe tips.
pub fn humanoid_skeleton(height_m: f32) -> Skeleton {
    use fraction as f;
    let h = height_m;
    let p = Proportions::from_height(h);
    let rot = || vec![Channel::Zrotation, Channel::Xrotation, Channel::Yrotation];
    let mut joints = Vec::with_capacity(joint::COUNT);
    let mut add = |name: &str, parent: Option<usize>, offset: Vec3, end_site: Option<Vec3>| {
        let channels = if parent.is_none() {
            vec![
                Channel::Xposition,
                Channel::Yposition,
                Channel::Zposition,
                Channel::Zrotation,
                Channel::Xrotation,
                Channel::Yrotation,
            ]
        } else {
            rot()
        };
        joints.push(Joint {
            name: name.to_owned(),
            parent,
            offset,
            channels,
            end_site,
        });
    };
    add("Hips", None, Vec3::new(0.0, f::HIP * h, 0.0), None);
    add(
        "Spine",
        Some(joint::HIPS),
        Vec3::Y * (f::SPINE - f::HIP) * h,
        None,
    );
    add(
        "Chest",
        Some(joint::SPINE),
        Vec3::Y * (f::CHEST - f::SPINE) * h,
        None,
    );
    add(
        "Neck",
        Some(joint::CHEST),
        Vec3::Y * (f::SHOULDER - f::CHEST) * h,
        None,
    );
    add(
        "Head",
        Some(joint::NECK),
        Vec3::Y * (f::CHIN - f::SHOULDER) * h,
        Some(Vec3::Y * (f::HEAD_TOP - f::CHIN) * h),
    );
    for (s, (side, sign)) in [("Left", 1.0_f32), ("Right", -1.0)].into_iter().enumerate() {
        let clavicle = Vec3::new(sign * f::CLAVICLE_X * h, (f::CLAVICLE - f::CHEST) * h, 0.0);
        let shoulder = Vec3::new(
            sign * (p.shoulder_half_width_m() - f::CLAVICLE_X * h),
            (f::SHOULDER - f::CLAVICLE) * h,
            0.0,
        );
        let base = joint::SHOULDER[s];
        add(
            &format!("{side}Shoulder"),
            Some(joint::CHEST),
            clavicle,
            None,
        );
        add(&format!("{side}Arm"), Some(base), shoulder, None);
        add(
            &format!("{side}ForeArm"),
            Some(base + 1),
            Vec3::X * sign * p.upper_arm_m(),
            None,
        );
        add(
            &format!("{side}Hand"),
            Some(base + 2),
            Vec3::X * sign * p.forearm_m(),
            Some(Vec3::X * sign * p.hand_m()),
        );
    }
    for (s, (side, sign)) in [("Left", 1.0_f32), ("Right", -1.0)].into_iter().enumerate() {
        let base = joint::UP_LEG[s];
        add(
            &format!("{side}UpLeg"),
            Some(joint::HIPS),
            Vec3::X * sign * p.hip_half_width_m(),
            None,
        );
        add(
            &format!("{side}Leg"),
            Some(base),
            Vec3::NEG_Y * p.thigh_m(),
            None,
        );
        add(
            &format!("{side}Foot"),
            Some(base + 1),
            Vec3::NEG_Y * p.shank_m(),
            None,
        );
        add(
            &format!("{side}Toe"),
            Some(base + 2),
            Vec3::new(0.0, -p.ankle_height_m(), p.ankle_to_ball_m()),
            Some(Vec3::Z * p.ball_to_toe_tip_m()),
        );
    }
    Skeleton { joints }
}
