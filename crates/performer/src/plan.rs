//! Compiling a [`Script`] into a plan: the feet's tracks (every step, turn and lifted foot,
//! placed ahead of time) and the timed action segments the upper body blends between.

use glam::Vec2;

use crate::ScriptError;
use crate::actions::Frame;
use crate::feet::{FootMove, FootPlace, FootTrack};
use crate::script::{Action, Foot, Script, ScriptEntry};
use crate::skeleton::Proportions;
use crate::strike::Strike;

/// One action in time: it fades in over `[start_s, start_s + blend_s]` and is the newest
/// action until `end_s`.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    /// Start time, seconds.
    pub start_s: f32,
    /// End time (the next entry's start), seconds.
    pub end_s: f32,
    /// Cross-fade time, seconds.
    pub blend_s: f32,
    /// The action.
    pub action: Action,
    /// Where the performer stood and faced when the action started.
    pub frame: Frame,
}

/// A compiled performance plan.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// The two feet (left, right).
    pub feet: [FootTrack; 2],
    /// The action segments, in time order.
    pub segments: Vec<Segment>,
    /// Duration, seconds.
    pub duration_s: f32,
}

/// Gait constants for a 1.75 m performer (lengths scale with height).
mod gait {
    /// Half the distance between the ankles when standing, metres.
    pub const STANCE_HALF_WIDTH_M: f32 = 0.10;
    /// Peak foot clearance of a step, metres.
    pub const CLEARANCE_M: f32 = 0.07;
    /// One walking step, seconds (about 110 steps a minute).
    pub const WALK_STEP_S: f32 = 0.5;
    /// The part of a walking step the foot is in the air.
    pub const WALK_SWING_FRACTION: f32 = 0.8;
    /// One turning step, seconds.
    pub const TURN_STEP_S: f32 = 0.6;
    /// The air time of a turning step, seconds.
    pub const TURN_SWING_S: f32 = 0.45;
    /// The most a turning step rotates a foot relative to the other, radians (45°).
    pub const TURN_MAX_RAD: f32 = std::f32::consts::FRAC_PI_4;
    /// How long the weight takes to shift off a foot before a step from standing, seconds.
    pub const SHIFT_S: f32 = 0.3;
    /// Time to raise or lower a foot, seconds.
    pub const LIFT_S: f32 = 0.7;
}

/// The forward direction on the floor (x, z) for a yaw.
pub fn forward(yaw: f32) -> Vec2 {
    Vec2::new(yaw.sin(), yaw.cos())
}

/// The performer's left on the floor (x, z) for a yaw.
pub fn left(yaw: f32) -> Vec2 {
    Vec2::new(yaw.cos(), -yaw.sin())
}

/// The side sign of a foot or hand: +1 left, −1 right.
pub fn side_sign(side: usize) -> f32 {
    if side == 0 { 1.0 } else { -1.0 }
}

struct Planner {
    feet: [FootTrack; 2],
    scale: f32,
}

impl Planner {
    fn facing(&self) -> f32 {
        0.5 * (self.feet[0].last_place().yaw + self.feet[1].last_place().yaw)
    }

    fn centre(&self) -> Vec2 {
        0.5 * (self.feet[0].last_place().xz + self.feet[1].last_place().xz)
    }

    fn free_from(&self) -> f32 {
        self.feet[0].free_from_s().max(self.feet[1].free_from_s())
    }

    fn half_width(&self) -> f32 {
        gait::STANCE_HALF_WIDTH_M * self.scale
    }

    fn step(&mut self, side: usize, start_s: f32, air_s: f32, unload_s: f32, to: FootPlace) {
        self.feet[side].push(FootMove {
            start_s,
            end_s: start_s + air_s,
            to,
            clearance_m: gait::CLEARANCE_M * self.scale,
            unload_s,
        });
    }

    /// Lowers any raised foot except `keep`; returns when both are down.
    fn lower_feet(&mut self, from_s: f32, keep: Option<usize>) -> f32 {
        let mut t = from_s.max(self.free_from());
        for side in 0..2 {
            let place = self.feet[side].last_place();
            if place.lift_m > 0.0 && keep != Some(side) {
                self.feet[side].push(FootMove {
                    start_s: t,
                    end_s: t + gait::LIFT_S,
                    to: FootPlace {
                        lift_m: 0.0,
                        ..place
                    },
                    clearance_m: 0.0,
                    unload_s: 0.0,
                });
                t += gait::LIFT_S;
            }
        }
        t
    }

    /// Steps in place to `facing`; returns when done.
    fn turn(&mut self, from_s: f32, facing: f32) -> f32 {
        let start = self.facing();
        let delta = wrap_angle(facing - start);
        if delta.abs() < 1.0e-3 {
            return from_s;
        }
        let centre = self.centre();
        let steps = (delta.abs() / gait::TURN_MAX_RAD).ceil() as usize;
        let mut side = usize::from(delta <= 0.0);
        let mut t = from_s + gait::SHIFT_S;
        for i in 1..=steps + 1 {
            let yaw = start + delta * (i.min(steps) as f32 / steps as f32);
            let xz = centre + left(yaw) * side_sign(side) * self.half_width();
            let unload = if i == 1 { gait::SHIFT_S } else { 0.15 };
            self.step(
                side,
                t,
                gait::TURN_SWING_S,
                unload,
                FootPlace {
                    xz,
                    yaw,
                    lift_m: 0.0,
                },
            );
            t += gait::TURN_STEP_S;
            side = 1 - side;
        }
        t - gait::TURN_STEP_S + gait::TURN_SWING_S
    }

    /// Walks along `heading` until `until_s`, closing with the feet side by side.
    fn walk(&mut self, from_s: f32, until_s: f32, speed: f32, heading: f32) -> Option<f32> {
        let step_s = gait::WALK_STEP_S;
        let air_s = gait::WALK_SWING_FRACTION * step_s;
        let start = from_s + gait::SHIFT_S;
        let count = ((until_s - start - air_s) / step_s).floor() + 1.0;
        if count < 2.0 {
            return None;
        }
        let count = count as usize;
        let length = speed * step_s;
        let origin = self.centre();
        let mut side = 0;
        let mut distance = 0.5 * length;
        for i in 0..count {
            if i + 1 == count {
                distance -= length; // The closing step joins the other foot.
            }
            let xz = origin
                + forward(heading) * distance
                + left(heading) * side_sign(side) * self.half_width();
            let unload = if i == 0 { gait::SHIFT_S } else { 0.1 };
            let t = start + i as f32 * step_s;
            self.step(
                side,
                t,
                air_s,
                unload,
                FootPlace {
                    xz,
                    yaw: heading,
                    lift_m: 0.0,
                },
            );
            distance += length;
            side = 1 - side;
        }
        Some(start + (count - 1) as f32 * step_s + air_s)
    }
}

/// The smallest equivalent of an angle in (−π, π].
pub fn wrap_angle(a: f32) -> f32 {
    let tau = std::f32::consts::TAU;
    let w = a.rem_euclid(tau);
    if w > std::f32::consts::PI { w - tau } else { w }
}

/// Compiles a validated script for a performer of the given proportions.
pub fn compile(script: &Script, body: Proportions) -> Result<Plan, ScriptError> {
    let scale = body.height_m / crate::DEFAULT_HEIGHT_M;
    let half = gait::STANCE_HALF_WIDTH_M * scale;
    let foot = |x: f32| {
        FootTrack::new(FootPlace {
            xz: Vec2::new(x, 0.0),
            yaw: 0.0,
            lift_m: 0.0,
        })
    };
    let mut planner = Planner {
        feet: [foot(half), foot(-half)],
        scale,
    };
    let mut segments = Vec::new();
    let entries = &script.entries;
    for (i, pair) in entries.windows(2).enumerate() {
        let (entry, next) = (&pair[0], &pair[1]);
        let (start_s, end_s) = (entry.at, next.at);
        let frame = Frame {
            origin: planner.centre(),
            yaw: planner.facing(),
        };
        let done =
            plan_feet(&mut planner, entry, end_s).ok_or_else(|| too_short(i, entry, None))?;
        let needed = upper_body_needs_s(entry, body).max(done - start_s);
        if start_s + needed > end_s + 1.0e-4 {
            return Err(too_short(i, entry, Some(needed)));
        }
        segments.push(Segment {
            start_s,
            end_s,
            blend_s: entry.blend_s,
            action: entry.action.clone(),
            frame,
        });
    }
    if segments.is_empty() {
        return Err(ScriptError::Empty);
    }
    Ok(Plan {
        feet: planner.feet,
        segments,
        duration_s: script.duration_s(),
    })
}

/// Places the feet for one entry; returns when its foot work is done (`None`: it cannot fit).
fn plan_feet(planner: &mut Planner, entry: &ScriptEntry, end_s: f32) -> Option<f32> {
    let keep = match entry.action {
        Action::LiftFoot { foot, .. } => Some(foot.side()),
        _ => None,
    };
    let t = planner.lower_feet(entry.at, keep);
    let done = match entry.action {
        Action::Walk {
            speed_m_s,
            heading_deg,
        } => {
            let heading =
                planner.facing() + wrap_angle(heading_deg.to_radians() - planner.facing());
            let t = planner.turn(t, heading);
            planner.walk(t, end_s, speed_m_s, heading)?
        }
        Action::Turn { facing_deg } => planner.turn(t, facing_deg.to_radians()),
        Action::Step {
            foot,
            forward_m,
            left_m,
        } => {
            let side = foot.side();
            let yaw = planner.facing();
            let mut place = planner.feet[side].last_place();
            place.xz += (forward(yaw) * forward_m + left(yaw) * left_m) * planner.scale;
            planner.step(side, t + gait::SHIFT_S, 0.5, gait::SHIFT_S, place);
            t + gait::SHIFT_S + 0.5
        }
        Action::LiftFoot { foot, height_m } => lift(planner, t, foot, height_m),
        _ => t,
    };
    (done <= end_s + 1.0e-4).then_some(done)
}

fn lift(planner: &mut Planner, t: f32, foot: Foot, height_m: f32) -> f32 {
    let side = foot.side();
    let place = planner.feet[side].last_place();
    let start = t + 2.0 * gait::SHIFT_S;
    planner.feet[side].push(FootMove {
        start_s: start,
        end_s: start + gait::LIFT_S,
        to: FootPlace {
            lift_m: height_m,
            ..place
        },
        clearance_m: 0.0,
        unload_s: 2.0 * gait::SHIFT_S,
    });
    start + gait::LIFT_S
}

/// How long an entry's arm work takes from its start, seconds.
fn upper_body_needs_s(entry: &ScriptEntry, body: Proportions) -> f32 {
    match &entry.action {
        Action::Swing {
            speed_m_s,
            repeat,
            through,
            ..
        }
        | Action::Punch {
            speed_m_s,
            repeat,
            through,
            ..
        } => {
            let punch = matches!(entry.action, Action::Punch { .. });
            Strike::new(punch, *through, *speed_m_s, *repeat, entry.blend_s, body).total_s()
        }
        Action::Pull { pull_s, .. } => entry.blend_s + crate::actions::PULL_DELAY_S + pull_s,
        _ => entry.blend_s,
    }
}

fn too_short(i: usize, entry: &ScriptEntry, needed: Option<f32>) -> ScriptError {
    let reason = match needed {
        Some(s) => format!("needs {s:.2} s before the next entry starts"),
        None => "leaves too little time before the next entry for its steps".to_owned(),
    };
    ScriptError::Invalid {
        entry: i + 1,
        at_s: entry.at,
        action: entry.action.name(),
        field: "at",
        reason,
    }
}
