//! Support-aware multipliers (beyond the paper, whose §7 assumes the ground is the only
//! support): the high kinematic multipliers go to whichever segments currently bear support —
//! a hand on a wall, a knee on the floor — and the chain inboard of them, instead of always
//! to the legs; ramped in and out so the servo force never steps.

use kdcap_physics::CharacterSpec;
use serde::{Deserialize, Serialize};

use crate::{ColliderOwner, ContactReadout};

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
            goals: values.clone(),
            values,
        }
    }

    /// The multiplier of every segment now.
    pub fn values(&self) -> &[f32] {
        &self.values
    }

    /// Takes the contacts of the last step (of `dt_s` seconds): a segment touching anything
    /// outside its own character bears support; moves every multiplier toward its goal.
    pub fn update(&mut self, contacts: &ContactReadout, dt_s: f32) {
        if !self.settings.enabled {
            return;
        }
        self.goals.iter_mut().for_each(|g| *g = 1.0);
        for (s, points) in contacts.segments.iter().enumerate() {
            let supported = points.iter().any(|p| {
                !matches!(p.other, ColliderOwner::Segment { character, .. } if character == self.character)
            });
            if !supported {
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
