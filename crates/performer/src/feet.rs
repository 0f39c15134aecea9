//! Foot placement: each foot's track of plants and moves, and the support centre the pelvis
//! follows.
//!
//! A foot is either planted (exactly still: its ankle target does not change, so IK keeps it
//! from sliding) or moving between two places along a smooth arc. The pelvis follows a
//! smoothed, weight-averaged centre of the feet, so it anticipates steps and shifts over the
//! stance foot before the other lifts.

use glam::{Vec2, Vec3};

use crate::blend::smoothstep;

/// Where a foot is: ankle position on the floor plane, its yaw and how far it is raised.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootPlace {
    /// Ankle position projected on the floor (world x, z), metres.
    pub xz: Vec2,
    /// Yaw of the foot, radians (0 = toes toward +Z).
    pub yaw: f32,
    /// Height the foot is raised above flat-on-the-floor, metres (0 = planted).
    pub lift_m: f32,
}

impl FootPlace {
    fn lerp(self, to: Self, s: f32) -> Self {
        Self {
            xz: self.xz.lerp(to.xz, s),
            yaw: self.yaw + (to.yaw - self.yaw) * s,
            lift_m: self.lift_m + (to.lift_m - self.lift_m) * s,
        }
    }
}

/// One move of a foot from wherever it is to `to`, over `[start_s, end_s]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootMove {
    /// When the foot leaves, seconds.
    pub start_s: f32,
    /// When it arrives, seconds.
    pub end_s: f32,
    /// Where it goes.
    pub to: FootPlace,
    /// Peak height of the arc above the straight path, metres.
    pub clearance_m: f32,
    /// How long before leaving the foot starts to give up its share of the weight, seconds.
    pub unload_s: f32,
}

/// The history of one foot: its starting place and its moves in time order (non-overlapping).
#[derive(Debug, Clone, PartialEq)]
pub struct FootTrack {
    /// Where the foot stands at time 0.
    pub start: FootPlace,
    /// Moves, in time order.
    pub moves: Vec<FootMove>,
}

/// The state of one foot at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootState {
    /// Where the foot is (the arc's height included in `lift_m`).
    pub place: FootPlace,
    /// Its share of supporting the body, 0..1.
    pub load: f32,
}

/// The lowest load a foot in the air carries in the support average (keeps the average defined).
const AIR_LOAD: f32 = 0.02;
/// How long a landed foot takes to take its share of the weight back, seconds.
const LOAD_S: f32 = 0.15;
/// The share of a move after which the foot stands over its new place (it only comes down
/// after that): with the step's clearance of 7 cm the foot is still 1.9 cm up then.
const ARRIVE_FRACTION: f32 = 0.85;

impl FootTrack {
    /// A track that starts at `start` and has no moves yet.
    pub fn new(start: FootPlace) -> Self {
        Self {
            start,
            moves: Vec::new(),
        }
    }

    /// Where the foot is after its last move.
    pub fn last_place(&self) -> FootPlace {
        self.moves.last().map_or(self.start, |m| m.to)
    }

    /// When the foot's last move ends (0 if none).
    pub fn free_from_s(&self) -> f32 {
        self.moves.last().map_or(0.0, |m| m.end_s)
    }

    /// Appends a move.
    pub fn push(&mut self, mv: FootMove) {
        debug_assert!(mv.start_s >= self.free_from_s() - 1.0e-4);
        self.moves.push(mv);
    }

    /// The time intervals, within `[0, until_s]`, in which the foot stands on the floor without
    /// moving.
    pub fn planted_intervals(&self, until_s: f32) -> Vec<(f32, f32)> {
        let mut out = Vec::new();
        let mut place = self.start;
        let mut since = 0.0;
        for mv in &self.moves {
            if place.lift_m <= 0.0 && mv.start_s > since {
                out.push((since, mv.start_s.min(until_s)));
            }
            place = mv.to;
            since = mv.end_s;
        }
        if place.lift_m <= 0.0 && since < until_s {
            out.push((since, until_s));
        }
        out
    }

    /// The foot's place and load at time `t`.
    pub fn state_at(&self, t: f32) -> FootState {
        // Index of the first move that has not ended by `t`.
        let i = self.moves.partition_point(|m| m.end_s <= t);
        let before = if i == 0 {
            self.start
        } else {
            self.moves[i - 1].to
        };
        let landed_load = |place: FootPlace, since_s: Option<f32>| {
            if place.lift_m > 1.0e-4 {
                AIR_LOAD
            } else {
                since_s.map_or(1.0, |s| {
                    AIR_LOAD + (1.0 - AIR_LOAD) * smoothstep((t - s) / LOAD_S)
                })
            }
        };
        let since = (i > 0).then(|| self.moves[i - 1].end_s);
        let Some(next) = self.moves.get(i) else {
            return FootState {
                place: before,
                load: landed_load(before, since),
            };
        };
        if t < next.start_s {
            let unload = if next.to.lift_m > 1.0e-4 || next.to.xz != before.xz {
                smoothstep((next.start_s - t) / next.unload_s.max(1.0e-3))
            } else {
                1.0
            };
            let load = landed_load(before, since);
            return FootState {
                place: before,
                load: AIR_LOAD + (load - AIR_LOAD) * unload,
            };
        }
        let s = (t - next.start_s) / (next.end_s - next.start_s);
        // The foot arrives over its place before it comes down: the last part of the arc only
        // lowers it, so a landing foot does not slide in along the floor.
        let mut place = before.lerp(next.to, smoothstep(s / ARRIVE_FRACTION));
        place.lift_m = before.lift_m + (next.to.lift_m - before.lift_m) * smoothstep(s);
        place.lift_m += next.clearance_m * (std::f32::consts::PI * s).sin().powi(2);
        let moves_on_floor = next.to.xz == before.xz && before.lift_m <= 1.0e-4;
        FootState {
            place,
            load: if moves_on_floor && next.to.lift_m <= 1.0e-4 {
                1.0
            } else {
                AIR_LOAD
            },
        }
    }
}

/// The support centre the pelvis follows at time `t`: the load-weighted mean of the feet's
/// support points (`forward_m` ahead of each ankle), smoothed with a raised-cosine window of
/// `window_s` centred on `t`. Returns (centre on the floor, mean yaw).
pub fn smoothed_support(
    feet: &[FootTrack; 2],
    forward_m: f32,
    t: f32,
    window_s: f32,
) -> (Vec2, f32) {
    const SAMPLES: usize = 17;
    let mut centre = Vec2::ZERO;
    let mut yaw = 0.0;
    let mut total = 0.0;
    for k in 0..SAMPLES {
        let u = k as f32 / (SAMPLES - 1) as f32 * 2.0 - 1.0;
        let weight = 0.5 + 0.5 * (std::f32::consts::PI * u).cos();
        let (c, y) = support_at(feet, forward_m, t + 0.5 * u * window_s);
        centre += c * weight;
        yaw += y * weight;
        total += weight;
    }
    (centre / total, yaw / total)
}

/// The unsmoothed support centre and mean yaw at time `t`.
fn support_at(feet: &[FootTrack; 2], forward_m: f32, t: f32) -> (Vec2, f32) {
    let mut centre = Vec2::ZERO;
    let mut yaw = 0.0;
    let mut total = 0.0;
    for track in feet {
        let s = track.state_at(t.max(0.0));
        let ahead = Vec2::new(s.place.yaw.sin(), s.place.yaw.cos()) * forward_m;
        centre += (s.place.xz + ahead) * s.load;
        yaw += s.place.yaw * s.load;
        total += s.load;
    }
    (centre / total, yaw / total)
}

/// The world ankle position of a foot place for a skeleton whose ankle stands `ankle_height_m`
/// above the floor when the foot is flat.
pub fn ankle_position(place: FootPlace, ankle_height_m: f32) -> Vec3 {
    Vec3::new(place.xz.x, ankle_height_m + place.lift_m, place.xz.y)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn place(x: f32, z: f32) -> FootPlace {
        FootPlace {
            xz: Vec2::new(x, z),
            yaw: 0.0,
            lift_m: 0.0,
        }
    }

    #[test]
    fn a_planted_foot_is_exactly_still_and_a_moving_one_arrives() {
        let mut track = FootTrack::new(place(0.1, 0.0));
        track.push(FootMove {
            start_s: 1.0,
            end_s: 1.4,
            to: place(0.1, 0.5),
            clearance_m: 0.05,
            unload_s: 0.1,
        });
        assert_eq!(track.state_at(0.2).place, track.state_at(0.99).place);
        let mid = track.state_at(1.2);
        assert!(mid.place.lift_m > 0.04 && mid.load < 0.1);
        assert_eq!(track.state_at(1.4).place, place(0.1, 0.5));
        assert_eq!(track.state_at(3.0).load, 1.0);
    }
}
