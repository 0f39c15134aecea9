//! Support-aware multipliers (beyond the paper, whose §7 assumes the ground is the only
//! support): the high kinematic multipliers go to whichever segments currently bear support —
//! a hand on a wall, a knee on the floor — and the chain inboard of them, instead of always
//! to the legs; ramped in and out so the servo force never steps.
//!
//! A segment bears support when it touches the ground or a fixed body (a wall, a table), or
//! when a foot or toe stands on a moving one (a board, another character: the contact pushes
//! it up within 45° of vertical). A hand, arm or head touching a moving object — a ball it
//! hits, a box it holds — bears no support: pinning it to the performance at 125× would soak
//! up exactly the interaction the operator wants to see.

use kdcap_physics::{CharacterSpec, PhysicsWorld, SegmentKind};
use serde::{Deserialize, Serialize};

use crate::{ColliderOwner, ContactPoint, ContactReadout};

/// A contact normal (into the segment) at least this close to straight up bears a foot on a
/// moving body: cos 45°.
const STANDING_NORMAL_MIN_Y: f32 = std::f32::consts::FRAC_1_SQRT_2;

/// Settings of support-aware multipliers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SupportMultiplierSettings {
    /// On or off (default off: the paper's fixed leg multipliers).
    pub enabled: bool,
    /// Multipliers of a supporting segment, its parent, its grandparent… (default the paper's
    /// foot, lower-leg and upper-leg values: 125, 25, 5); every other segment gets 1.
    pub chain: Vec<f32>,
    /// Time for a multiplier to go from 1 to the highest value or back, seconds (default 0.25).
    pub ramp_s: f32,
}

impl Default for SupportMultiplierSettings {
    fn default() -> Self {
        Self {
            enabled: false,
            chain: vec![125.0, 25.0, 5.0],
            ramp_s: 0.25,
        }
    }
}

/// Per-segment kinematic multipliers that follow the support.
#[derive(Debug, Clone)]
pub struct SupportMultipliers {
    /// The settings; may change between steps.
    pub settings: SupportMultiplierSettings,
    character: usize,
    parents: Vec<Option<usize>>,
    /// Per segment, whether it is a foot or a toe (what may stand on a moving body).
    feet: Vec<bool>,
    /// The multipliers the controller had when this took over; switched off, the values
    /// slew back to them.
    fixed: Vec<f32>,
    goals: Vec<f32>,
    values: Vec<f32>,
}

impl SupportMultipliers {
    /// Multipliers for character number `character` built from `spec`, starting at
    /// `initial` per segment (the fixed multipliers the controller had).
    pub fn new(
        spec: &CharacterSpec,
        character: usize,
        settings: SupportMultiplierSettings,
        initial: &[f32],
    ) -> Self {
        let n = spec.segments.len();
        let mut values = initial.to_vec();
        values.resize(n, 1.0);
        Self {
            settings,
            character,
            parents: spec.segments.iter().map(|s| s.parent).collect(),
            feet: spec
                .segments
                .iter()
                .map(|s| {
                    matches!(
                        s.kind,
                        SegmentKind::LeftFoot
                            | SegmentKind::RightFoot
                            | SegmentKind::LeftToe
                            | SegmentKind::RightToe
                    )
                })
                .collect(),
            fixed: values.clone(),
            goals: values.clone(),
            values,
        }
    }

    /// Takes over from the controller's multipliers `current` (one per segment): the values
    /// start there, and slew back there once switched off.
    pub fn engage(&mut self, current: &[f32]) {
        self.fixed.clear();
        self.fixed.extend_from_slice(current);
        self.fixed.resize(self.values.len(), 1.0);
        self.values.clone_from(&self.fixed);
    }

    /// Whether the values are the controller's to use now: switched on, or still slewing
    /// back to the multipliers it had.
    pub fn active(&self) -> bool {
        self.settings.enabled || self.values != self.fixed
    }

    /// Whether `point` bears segment `segment` (see the module's rule), in `world`.
    fn bears(&self, world: &PhysicsWorld, segment: usize, point: &ContactPoint) -> bool {
        match point.other {
            ColliderOwner::Ground => return true,
            ColliderOwner::Segment { character, .. } if character == self.character => {
                return false;
            }
            _ => {}
        }
        let rapier = &world.rapier;
        let fixed = rapier
            .colliders
            .get(point.other_collider)
            .and_then(rapier3d::geometry::Collider::parent)
            .and_then(|b| rapier.bodies.get(b))
            .is_none_or(|b| !b.is_dynamic());
        fixed || (self.feet.get(segment) == Some(&true) && point.normal.y >= STANDING_NORMAL_MIN_Y)
    }

    /// The multiplier of every segment now.
    pub fn values(&self) -> &[f32] {
        &self.values
    }

    /// Takes the contacts of the last step (of `dt_s` seconds) in `world`: the segments
    /// bearing support (the module's rule) and their chains get the high multipliers; moves
    /// every multiplier toward its goal. Switched off, the goals are the fixed multipliers.
    pub fn update(&mut self, world: &PhysicsWorld, contacts: &ContactReadout, dt_s: f32) {
        if self.settings.enabled {
            self.goals.iter_mut().for_each(|g| *g = 1.0);
            for (s, points) in contacts.segments.iter().enumerate() {
                if !points.iter().any(|p| self.bears(world, s, p)) {
                    continue;
                }
                let mut at = Some(s);
                for &m in &self.settings.chain {
                    let Some(i) = at else { break };
                    if let Some(goal) = self.goals.get_mut(i) {
                        *goal = goal.max(m);
                    }
                    at = self.parents.get(i).copied().flatten();
                }
            }
        } else {
            self.goals.clone_from(&self.fixed);
        }
        let highest = self.settings.chain.iter().copied().fold(1.0_f32, f32::max);
        let rate = if self.settings.ramp_s > 0.0 {
            (highest - 1.0) / self.settings.ramp_s
        } else {
            f32::INFINITY
        };
        let max_change = rate * dt_s.max(0.0);
        for (v, g) in self.values.iter_mut().zip(&self.goals) {
            let change = (*g - *v).clamp(-max_change, max_change);
            *v += if change.is_finite() { change } else { *g - *v };
        }
    }
}
