//! What each action asks of the upper body at a given time: trunk posture, hand goals and
//! where to look. Intents of consecutive actions are cross-faded by the body solver.

use glam::{Vec2, Vec3};

use crate::blend::smoothstep;
use crate::plan::{Segment, forward, left, side_sign};
use crate::script::{Action, Hands};
use crate::skeleton::Proportions;
use crate::strike::Strike;

/// Wait after the cross-fade before a pull starts drawing, seconds.
pub const PULL_DELAY_S: f32 = 0.2;

/// Trunk posture parameters; blended linearly between actions.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Trunk {
    /// How far the pelvis drops below standing, metres.
    pub crouch_m: f32,
    /// Forward lean of the trunk, radians (negative: back).
    pub lean_rad: f32,
    /// Twist of the chest toward the performer's left, radians.
    pub twist_rad: f32,
    /// Sideways shift of the pelvis toward the performer's left, metres.
    pub sway_m: f32,
    /// Breathing: extra chest extension, radians.
    pub breath_rad: f32,
}

impl Trunk {
    /// Linear blend from `self` to `to`.
    pub fn lerp(self, to: Self, s: f32) -> Self {
        let l = |a: f32, b: f32| a + (b - a) * s;
        Self {
            crouch_m: l(self.crouch_m, to.crouch_m),
            lean_rad: l(self.lean_rad, to.lean_rad),
            twist_rad: l(self.twist_rad, to.twist_rad),
            sway_m: l(self.sway_m, to.sway_m),
            breath_rad: l(self.breath_rad, to.breath_rad),
        }
    }
}

/// Where one hand should go.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HandGoal {
    /// Hanging relaxed at the side (swinging with the gait).
    Hang,
    /// A world point, metres.
    World(Vec3),
    /// An offset from the shoulder in the facing frame (x left, y up, z forward), metres.
    Body(Vec3),
}

/// One action's wish at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Intent {
    /// Trunk posture.
    pub trunk: Trunk,
    /// Left and right hand goals.
    pub hands: [HandGoal; 2],
    /// A world point to look at, if any.
    pub look: Option<Vec3>,
}

/// The facing frame of the performer when a segment starts: floor position and yaw.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    /// Support centre on the floor (x, z), metres.
    pub origin: Vec2,
    /// Facing yaw, radians.
    pub yaw: f32,
}

impl Frame {
    /// A frame-relative vector (x left, y up, z forward) in the world.
    pub fn world_from_frame(self, v: Vec3) -> Vec3 {
        let f = forward(self.yaw);
        let l = left(self.yaw);
        Vec3::new(l.x * v.x + f.x * v.z, v.y, l.y * v.x + f.y * v.z)
    }

    /// A world vector in this frame (x left, y up, z forward).
    pub fn frame_from_world(self, v: Vec3) -> Vec3 {
        let f = forward(self.yaw);
        let l = left(self.yaw);
        Vec3::new(l.x * v.x + l.y * v.z, v.y, f.x * v.x + f.y * v.z)
    }
}

/// The intent of `segment` at time `t` (which may lie past the segment's end: actions hold).
pub fn intent(segment: &Segment, body: Proportions, t: f32) -> Intent {
    let frame = segment.frame;
    let tau = t - segment.start_s;
    let scale = body.height_m / crate::DEFAULT_HEIGHT_M;
    let idle = Intent {
        trunk: Trunk::default(),
        hands: [HandGoal::Hang; 2],
        look: None,
    };
    match &segment.action {
        Action::Idle { breath_hz, sway_m } => {
            let phase = std::f32::consts::TAU * tau;
            let trunk = Trunk {
                sway_m: sway_m * (phase / 7.0).sin(),
                breath_rad: 0.02 * (phase * breath_hz).sin(),
                ..Trunk::default()
            };
            Intent { trunk, ..idle }
        }
        Action::Walk { .. } => Intent {
            trunk: Trunk {
                lean_rad: 0.05,
                ..Trunk::default()
            },
            ..idle
        },
        Action::Turn { .. } | Action::Step { .. } | Action::End => idle,
        Action::LiftFoot { .. } => Intent {
            // Arms a little out for balance.
            hands: [0, 1].map(|s| HandGoal::Body(Vec3::new(side_sign(s) * 0.3, -0.5, 0.1) * scale)),
            ..idle
        },
        Action::Crouch { depth_m } => Intent {
            trunk: Trunk {
                crouch_m: *depth_m,
                lean_rad: 1.2 * depth_m,
                ..Trunk::default()
            },
            hands: [0, 1]
                .map(|s| HandGoal::Body(Vec3::new(-side_sign(s) * 0.05, -0.2, 0.45) * scale)),
            look: None,
        },
        Action::Reach { hands, target } => {
            let goals = spread(*hands, *target, frame, 0.14 * scale);
            Intent {
                trunk: toward(*target, frame, body),
                hands: goals,
                look: Some(*target),
            }
        }
        Action::HoldUp { hands } => {
            let up = [0, 1].map(|s| {
                if hands.uses(s) {
                    HandGoal::Body(Vec3::new(
                        side_sign(s) * 0.08 * scale,
                        0.95 * arm_m(body),
                        0.08 * scale,
                    ))
                } else {
                    HandGoal::Hang
                }
            });
            Intent { hands: up, ..idle }
        }
        Action::Pull { grip, to, pull_s } => {
            let s = smoothstep((tau - segment.blend_s - PULL_DELAY_S) / pull_s);
            let held = grip.lerp(*to, s);
            let mut trunk = toward(held, frame, body);
            // Lean back against the pull in proportion to how far toward the body it draws.
            let toward_body = frame.frame_from_world(*grip - *to).z;
            trunk.lean_rad -= 1.5 * s * toward_body.clamp(0.0, 0.4);
            Intent {
                trunk,
                hands: spread(Hands::Both, held, frame, 0.12 * scale),
                look: Some(*grip),
            }
        }
        Action::Swing {
            hands,
            through,
            speed_m_s,
            repeat,
        }
        | Action::Punch {
            hands,
            through,
            speed_m_s,
            repeat,
        } => {
            let punch = matches!(segment.action, Action::Punch { .. });
            let strike = Strike::new(punch, *through, *speed_m_s, *repeat, segment.blend_s, body);
            let side = usize::from(*hands == Hands::Right);
            let dir = strike_dir(punch, side, *through, frame, body);
            let lift = if punch {
                frame.world_from_frame(Vec3::new(-side_sign(side), 0.0, 0.0))
            } else {
                Vec3::Y
            };
            let hand = strike.hand_at(tau, dir, lift);
            // The chest turns with the swing: back at the wind-up, through at the follow-through.
            let across = frame.frame_from_world(hand - *through).x;
            let twist = if punch {
                0.0
            } else {
                0.7 * across.clamp(-0.6, 0.6)
            };
            let trunk = Trunk {
                twist_rad: twist,
                ..toward(*through, frame, body)
            };
            Intent {
                trunk,
                hands: spread(*hands, hand, frame, 0.08 * scale),
                look: Some(*through),
            }
        }
    }
}

/// Arm length (shoulder to wrist), metres.
fn arm_m(body: Proportions) -> f32 {
    body.upper_arm_m() + body.forearm_m()
}

/// The shoulder position of `side` for a standing performer in `frame`.
fn rest_shoulder(side: usize, frame: Frame, body: Proportions) -> Vec3 {
    let offset = Vec3::new(
        side_sign(side) * body.shoulder_half_width_m(),
        body.hip_height_m() + body.shoulder_above_hip_m(),
        0.0,
    );
    Vec3::new(frame.origin.x, 0.0, frame.origin.y) + frame.world_from_frame(offset)
}

/// The unit direction a strike travels at the target.
fn strike_dir(punch: bool, side: usize, through: Vec3, frame: Frame, body: Proportions) -> Vec3 {
    if punch {
        (through - rest_shoulder(side, frame, body)).normalize_or(frame.world_from_frame(Vec3::Z))
    } else {
        // A forehand sweeps across the body toward the other side, a little forward.
        frame.world_from_frame(Vec3::new(side_sign(1 - side), 0.0, 0.5).normalize())
    }
}

/// Hand goals for `hands` at `point`: one hand on it, or both side by side `half_gap` apart.
fn spread(hands: Hands, point: Vec3, frame: Frame, half_gap: f32) -> [HandGoal; 2] {
    [0, 1].map(|s| match hands {
        Hands::Both => {
            HandGoal::World(point + frame.world_from_frame(Vec3::X * side_sign(s) * half_gap))
        }
        _ if hands.uses(s) => HandGoal::World(point),
        _ => HandGoal::Hang,
    })
}

/// Trunk posture that brings the shoulders toward a target: lean for far or low targets,
/// crouch for very low ones, a twist toward the side it lies on.
fn toward(target: Vec3, frame: Frame, body: Proportions) -> Trunk {
    let local = frame.frame_from_world(target - Vec3::new(frame.origin.x, 0.0, frame.origin.y));
    let shoulder_y = body.hip_height_m() + body.shoulder_above_hip_m();
    let arm = arm_m(body);
    let low = (shoulder_y - 0.6 * arm - target.y).max(0.0);
    let far = (local.z - 0.7 * arm).max(0.0);
    let crouch_m = (0.5 * (body.hip_height_m() * 0.8 - target.y)).clamp(0.0, 0.3);
    Trunk {
        crouch_m,
        lean_rad: (0.9 * low + 0.8 * far).min(0.7),
        twist_rad: (0.5 * local.x.atan2(local.z.max(0.2))).clamp(-0.5, 0.5),
        ..Trunk::default()
    }
}
