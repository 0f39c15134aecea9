//! Foot planting: a foot that stands still with its sole at the floor is turned sole-flat on
//! it in the targets, as animators clean up foot contacts.
//!
//! Mocap's still feet are rarely level: the ankle and toe rotations of a clip (CMU's among
//! them) pitch a standing foot by 10–40°, so a flat sole following them touches the floor along
//! an edge, the support polygon has no area and the balance display shows the centre of mass
//! outside it. A foot whose ankle is still and whose sole, turned level about the ankle, lies at
//! the floor is planted: its target (and its toe's) is turned towards sole-flat, keeping its
//! heading, by a weight that rises and falls over [`BLEND_S`], so a foot lifting off or starting
//! to move is released smoothly. A foot on tiptoe is not planted: turned level about its raised
//! ankle, its sole would hang above the floor.
//!
//! A planted foot is also set onto the floor: turned level, its sole lies where its ankle puts
//! it, and a standing ankle's height wavers by ±1 cm in a clip (CMU `131_01`).
//!
//! It is a character's choice (`plant_feet`, off by default): on the CMU clips it helps one
//! and not the other (`com_outside_fraction` `131_01`: 0.66 → 0.62, `131_02`: 0.32 → 0.39).

use glam::{Quat, Vec3};
use kdcap_physics::{CharacterSpec, Targets};

/// An ankle target slower than this stands still, m/s (the grounding's still foot).
const STILL_SPEED_M_PER_S: f32 = 0.15;
/// A foot is planted only if its sole, turned level about the ankle, lies within this of the
/// floor, metres: farther up it stands on tiptoe (or is held in the air), farther down the
/// floor estimate has not caught up yet.
const NEAR_FLOOR_M: f32 = 0.03;
/// How long planting takes to blend in or out, seconds (a few frames of a 120 Hz clip: a heel
/// lifting off releases within a tenth of a second).
const BLEND_S: f32 = 0.1;
/// The planting weight at or above which a foot counts as planted in the report.
const PLANTED_WEIGHT: f32 = 0.5;

/// Planting state of one character's feet.
#[derive(Debug, Clone)]
pub(crate) struct FootPlanting {
    enabled: bool,
    /// Per side, the planting of the latest sample and of the one before.
    sides: [SidePlanting; 2],
    /// Samples × sides seen, and those with the foot planted.
    observed: u64,
    planted: u64,
}

/// One foot's planting at the latest sample, and what it was at the one before (a sample
/// planted again after a bridge starts from there, not from itself).
#[derive(Debug, Clone, Copy, Default)]
struct SidePlanting {
    /// The latest sample's time and its ankle as performed (before planting moved it).
    latest: Option<(f64, Vec3)>,
    /// The ankle as performed at the sample before.
    before: Option<(f64, Vec3)>,
    /// Planting weight after the latest sample, 0 (as performed) to 1 (sole-flat on the floor).
    weight: f32,
    weight_before: f32,
}

impl FootPlanting {
    /// Planting as the scene's `plant_feet` says.
    pub(crate) fn new(enabled: bool) -> Self {
        Self {
            enabled,
            sides: [SidePlanting::default(); 2],
            observed: 0,
            planted: 0,
        }
    }

    /// The share of samples and feet with the foot planted (0 when planting is off).
    pub(crate) fn planted_fraction(&self) -> f64 {
        if self.observed == 0 {
            0.0
        } else {
            self.planted as f64 / self.observed as f64
        }
    }

    /// Plants the feet of `latest` (the targets of the sample at `time_s`), the floor at world
    /// height `floor_y_m`. `feet` are each side's foot and toe segments. The same sample may
    /// be planted again (after a bridge replaced its targets): it is planted from the state
    /// before it, once.
    pub(crate) fn plant(
        &mut self,
        spec: &CharacterSpec,
        feet: &[(Option<usize>, Option<usize>); 2],
        latest: &mut Targets,
        time_s: f64,
        floor_y_m: f32,
    ) {
        if !self.enabled || !time_s.is_finite() || !floor_y_m.is_finite() {
            return;
        }
        for (side, &(foot, toe)) in feet.iter().enumerate() {
            let Some(foot) = foot else {
                continue;
            };
            let Some(&ankle) = latest.poses.origins_m.get(foot) else {
                continue;
            };
            let state = &mut self.sides[side];
            let again = state.latest.is_some_and(|(t, _)| t == time_s);
            if again {
                state.weight = state.weight_before;
            } else {
                state.before = state.latest;
                state.weight_before = state.weight;
                self.observed += 1;
            }
            state.latest = Some((time_s, ankle));
            let (still, dt_s) = match state.before {
                Some((t, before)) if time_s > t => {
                    let dt = (time_s - t) as f32;
                    (ankle.distance(before) / dt < STILL_SPEED_M_PER_S, dt)
                }
                _ => (false, 0.0),
            };
            let sole_y = level_sole_y(spec, latest, foot);
            let near = sole_y.is_some_and(|y| (y - floor_y_m).abs() < NEAR_FLOOR_M);
            let goal = if still && near { 1.0 } else { 0.0 };
            let step = dt_s / BLEND_S;
            state.weight += (goal - state.weight).clamp(-step, step);
            let weight = state.weight;
            if !again {
                self.planted += u64::from(weight >= PLANTED_WEIGHT);
            }
            if weight > 0.0 {
                turn_foot(spec, latest, foot, toe, weight);
                // Turned level about the ankle, the sole lies where the ankle puts it; a
                // standing ankle's height wavers by ±1 cm in a clip (CMU 131_01), so the
                // planted foot is also set onto the floor.
                if let Some(y) = sole_y.filter(|_| near) {
                    raise_foot(latest, foot, toe, weight * (floor_y_m - y));
                }
            }
        }
    }
}

/// Moves the foot's and the toe's targets up by `rise_m` (down when negative).
fn raise_foot(targets: &mut Targets, foot: usize, toe: Option<usize>, rise_m: f32) {
    for s in std::iter::once(foot).chain(toe) {
        if let Some(o) = targets.poses.origins_m.get_mut(s) {
            o.y += rise_m;
        }
        if let Some(c) = targets.com_m.get_mut(s) {
            c.y += rise_m;
        }
    }
}

/// The rotation that turns `segment`'s box of `targets` sole-flat (its up axis onto world up)
/// by the shortest arc, which keeps its heading.
fn flattening(spec: &CharacterSpec, targets: &Targets, segment: usize) -> Option<Quat> {
    let rotation = *targets.poses.rotations.get(segment)?;
    let up = (rotation * spec.segments.get(segment)?.shape_in_body() * Vec3::Y).try_normalize()?;
    Some(Quat::from_rotation_arc(up, Vec3::Y))
}

/// The lowest point of `segment`'s shape with its target turned sole-flat about its joint
/// (see [`flattening`]), world y.
pub(crate) fn level_sole_y(spec: &CharacterSpec, targets: &Targets, segment: usize) -> Option<f32> {
    let turn = flattening(spec, targets, segment)?;
    let origin = *targets.poses.origins_m.get(segment)?;
    let rotation = *targets.poses.rotations.get(segment)?;
    Some(
        spec.segments
            .get(segment)?
            .lowest_point_y_m(origin, turn * rotation),
    )
}

/// Turns the foot's target by `weight` of its flattening about the ankle, carries the toe
/// with it and flattens the toe by the same weight, then updates their COM targets and joint
/// rotations.
fn turn_foot(
    spec: &CharacterSpec,
    targets: &mut Targets,
    foot: usize,
    toe: Option<usize>,
    weight: f32,
) {
    let Some(full) = flattening(spec, targets, foot) else {
        return;
    };
    let turn = Quat::IDENTITY.slerp(full, weight);
    let Some(&ankle) = targets.poses.origins_m.get(foot) else {
        return;
    };
    rotate_segment(spec, targets, foot, turn, ankle);
    if let Some(toe) = toe {
        rotate_segment(spec, targets, toe, turn, ankle);
        if let Some(full) = flattening(spec, targets, toe) {
            let own = Quat::IDENTITY.slerp(full, weight);
            if let Some(&joint) = targets.poses.origins_m.get(toe) {
                rotate_segment(spec, targets, toe, own, joint);
            }
        }
    }
}

/// Turns `segment`'s target pose by `turn` about the world point `pivot` and updates its COM
/// target and its joint rotation (and its children's joint rotations, which are relative to
/// it).
fn rotate_segment(
    spec: &CharacterSpec,
    targets: &mut Targets,
    segment: usize,
    turn: Quat,
    pivot: Vec3,
) {
    let (Some(origin), Some(rotation), Some(seg)) = (
        targets.poses.origins_m.get_mut(segment),
        targets.poses.rotations.get_mut(segment),
        spec.segments.get(segment),
    ) else {
        return;
    };
    *origin = pivot + turn * (*origin - pivot);
    *rotation = (turn * *rotation).normalize();
    let (origin, rotation) = (*origin, *rotation);
    if let Some(com) = targets.com_m.get_mut(segment) {
        *com = origin + rotation * seg.com_in_body_m;
    }
    for (s, child) in spec.segments.iter().enumerate() {
        let parent = if s == segment {
            child.parent
        } else if child.parent == Some(segment) {
            Some(segment)
        } else {
            continue;
        };
        let (Some(p), Some(&own)) = (
            parent.and_then(|p| targets.poses.rotations.get(p).copied()),
            targets.poses.rotations.get(s),
        ) else {
            continue;
        };
        if let Some(q) = targets.joint_rotations.get_mut(s) {
            *q = (p.inverse() * own).normalize();
        }
    }
}
