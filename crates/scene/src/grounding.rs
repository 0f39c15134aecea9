//! Grounding: where the performance's floor is, estimated from its feet, and the vertical
//! offset that puts the character's soles on the world's floor (y = 0).
//!
//! Mocap does not put the floor at y = 0 of the performance: CMU's toe joints stand 5.6–8 cm
//! above it, and our soles reach below the joints. A planted foot is on the floor, so the
//! lowest sole point of a foot that stands still is the floor's height. The estimate is the
//! lowest such point over the last [`WINDOW_S`], updated with every sample; the applied offset
//! follows it at a bounded rate so that the targets never jump. It goes up or down: an explicit
//! `root.offset_m` (already in the samples) stays on top of it.

use glam::{Quat, Vec3};
use kdcap_physics::{CharacterSpec, SegmentKind, Targets};

use crate::foot_planting::{FootPlanting, level_sole_y};

/// How long a still foot's height counts towards the floor, seconds.
pub const WINDOW_S: f64 = 2.0;
/// A foot target slower than this stands still, m/s.
const STILL_SPEED_M_PER_S: f32 = 0.15;
/// A foot whose sole faces down within this of straight down stands flat, radians (30°): a
/// kneeling performer's foot lies on its instep and says nothing about the floor.
const FLAT_RAD: f32 = 0.52;
/// How fast the applied offset follows the estimate, m/s (a foot planted later on a floor 1 cm
/// away moves the body by 1 cm in 0.1 s).
const FOLLOW_SPEED_M_PER_S: f32 = 0.1;
/// The largest offset applied either way, metres (a performance whose feet never come near
/// its floor, such as one hanging from a bar, is not pulled down to it).
const MAX_OFFSET_M: f32 = 0.5;
/// Buckets of the window (each keeps its lowest still sole).
const BUCKETS: usize = 8;

/// The floor estimate and the offset applied to one character's targets.
#[derive(Debug, Clone)]
pub(crate) struct Grounding {
    /// The performance's explicit vertical offset (`root.offset_m.y`), world metres: the
    /// floor of the delivered samples lies this much above the performance's own.
    explicit_m: f32,
    /// Lowest still sole per bucket, with the bucket's index in time (`None`: no still foot).
    buckets: [Option<(i64, f32)>; BUCKETS],
    /// The floor of the delivered samples, metres.
    floor_m: f32,
    /// The offset added to the targets now, metres.
    applied_m: f32,
    last_time_s: f64,
    /// Foot and toe segments of each side.
    feet: [(Option<usize>, Option<usize>); 2],
    /// Turns still feet at the floor sole-flat.
    planting: FootPlanting,
}

impl Grounding {
    /// Starts from the first targets (before any offset): their lowest foot point is the
    /// floor until still feet say otherwise. `explicit_m` is the scene's `root.offset_m.y`,
    /// `plant_feet` its `plant_feet`.
    pub(crate) fn new(
        spec: &CharacterSpec,
        first: &Targets,
        time_s: f64,
        explicit_m: f32,
        plant_feet: bool,
    ) -> Self {
        let feet = [
            (SegmentKind::LeftFoot, SegmentKind::LeftToe),
            (SegmentKind::RightFoot, SegmentKind::RightToe),
        ]
        .map(|(f, t)| (spec.find(f), spec.find(t)));
        let mut grounding = Self {
            explicit_m,
            buckets: [None; BUCKETS],
            floor_m: 0.0,
            applied_m: 0.0,
            last_time_s: time_s,
            feet,
            planting: FootPlanting::new(plant_feet),
        };
        let lowest = [0, 1]
            .map(|side| grounding.sole_y(spec, first, side))
            .into_iter()
            .flatten()
            .fold(f32::INFINITY, |m, (y, _)| m.min(y));
        let lowest = if lowest.is_finite() {
            lowest
        } else {
            spec.lowest_point_y_m(&first.poses)
        };
        grounding.floor_m = if lowest.is_finite() { lowest } else { 0.0 };
        grounding.applied_m = grounding.target_m();
        grounding
    }

    /// The offset applied to the targets now (up positive), world metres: the report's
    /// `ground_offset_m`. The samples carry the explicit offset already, so this is the
    /// performance's own floor, negated.
    pub(crate) fn offset_m(&self) -> f32 {
        self.applied_m
    }

    /// The share of samples and feet with the foot planted (the report's
    /// `feet_planted_fraction`).
    pub(crate) fn feet_planted_fraction(&self) -> f64 {
        self.planting.planted_fraction()
    }

    /// Plants the still feet of `latest` (raised by the applied offset; the targets of the
    /// sample at `time_s`) on the floor: see [`FootPlanting`].
    pub(crate) fn plant(&mut self, spec: &CharacterSpec, latest: &mut Targets, time_s: f64) {
        let floor_y_m = self.floor_m + self.applied_m;
        self.planting
            .plant(spec, &self.feet, latest, time_s, floor_y_m);
    }

    /// The offset the estimate asks for. The floor of the samples includes the explicit
    /// offset, so the difference is the performance's own floor, negated, and that is what is
    /// bounded (bounded around the explicit offset instead, a performance raised 1 m was
    /// raised 0.5 m more: the bound forced an offset of at least 0.5 m).
    fn target_m(&self) -> f32 {
        (self.explicit_m - self.floor_m).clamp(-MAX_OFFSET_M, MAX_OFFSET_M)
    }

    /// The lowest point of side `side`'s foot shape at `targets` turned sole-flat about its
    /// ankle, world y, and whether the foot stands flat. Turned level, the sole's height
    /// follows the ankle's and not the clip's foot pitch, which wavers by ±10° in a standing
    /// foot (CMU `131_01`): the lowest corner of the pitched box, taken over a window, put the
    /// floor 1–1.5 cm under the level soles. The toes are left out: a clip's toe rotations
    /// are its least reliable (CMU's point into the floor in a crouch on the balls of the
    /// feet).
    fn sole_y(&self, spec: &CharacterSpec, targets: &Targets, side: usize) -> Option<(f32, bool)> {
        let foot = self.feet[side].0?;
        let rotation = *targets.poses.rotations.get(foot)?;
        let seg = spec.segments.get(foot)?;
        let up = rotation * seg.shape_in_body() * Vec3::Y;
        Some((
            level_sole_y(spec, targets, foot)?,
            up.angle_between(Vec3::Y) < FLAT_RAD,
        ))
    }

    fn side_sole_y(
        &self,
        spec: &CharacterSpec,
        side: usize,
        pose: impl Fn(usize) -> Option<(Vec3, Quat)>,
    ) -> Option<f32> {
        let (foot, toe) = self.feet[side];
        [foot, toe]
            .into_iter()
            .flatten()
            .filter_map(|s| {
                let (origin, rotation) = pose(s)?;
                Some(spec.segments.get(s)?.lowest_point_y_m(origin, rotation))
            })
            .reduce(f32::min)
    }

    /// The lowest point of both feet's shapes with each segment at `pose(segment)` (body
    /// origin and rotation, world), y, metres.
    pub(crate) fn lowest_sole_y(
        &self,
        spec: &CharacterSpec,
        pose: impl Fn(usize) -> Option<(Vec3, Quat)> + Copy,
    ) -> Option<f32> {
        [0, 1]
            .into_iter()
            .filter_map(|side| self.side_sole_y(spec, side, pose))
            .reduce(f32::min)
    }

    /// Takes the sample at `time_s` (its targets, raised by `lifted_m`, and their COM
    /// velocities) into the estimate and moves the applied offset towards it.
    pub(crate) fn observe(
        &mut self,
        spec: &CharacterSpec,
        targets: &Targets,
        com_velocities_m_per_s: &[Vec3],
        lifted_m: f32,
        time_s: f64,
    ) {
        let bucket_s = WINDOW_S / BUCKETS as f64;
        let now_bucket = (time_s / bucket_s).floor() as i64;
        for side in 0..2 {
            let (foot, toe) = self.feet[side];
            let still = [foot, toe].into_iter().flatten().all(|s| {
                com_velocities_m_per_s
                    .get(s)
                    .is_some_and(|v| v.is_finite() && v.length() < STILL_SPEED_M_PER_S)
            });
            let Some((y, flat)) = self.sole_y(spec, targets, side) else {
                continue;
            };
            let y = y - lifted_m;
            if !(still && flat && y.is_finite()) {
                continue;
            }
            let slot = &mut self.buckets[now_bucket.rem_euclid(BUCKETS as i64) as usize];
            *slot = match *slot {
                Some((b, lowest)) if b == now_bucket => Some((b, lowest.min(y))),
                _ => Some((now_bucket, y)),
            };
        }
        let lowest = self
            .buckets
            .iter()
            .flatten()
            .filter(|(b, _)| now_bucket - b < BUCKETS as i64 && *b <= now_bucket)
            .map(|(_, y)| *y)
            .reduce(f32::min);
        if let Some(floor) = lowest {
            self.floor_m = floor;
        }
        let dt = (time_s - self.last_time_s).max(0.0) as f32;
        self.last_time_s = self.last_time_s.max(time_s);
        let step = FOLLOW_SPEED_M_PER_S * dt;
        self.applied_m += (self.target_m() - self.applied_m).clamp(-step, step);
    }
}
