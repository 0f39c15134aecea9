//! A character's reactions beyond the paper's fixed blend, each on or off per character (the
//! scene's `reactions: (impact_blend: true, support_aware: false, honest_support: false)`, the
//! `Reactions(…)` command, the operator panel):
//!
//! - `impact_blend`: contact-driven blending ([`kdcap_contact::ImpactSoftener`]): a strike
//!   from an object or another character, or a push, softens the struck limb's kinematic
//!   servo, which then eases back.
//! - `support_aware`: the high kinematic multipliers follow the segments in support contact
//!   ([`kdcap_contact::SupportMultipliers`]) instead of always the legs.
//! - `honest_support`: the kinematic servos may not lift the body more than its support could
//!   ([`HonestSupport`]): without support the character falls.
//!
//! ```ron
//! (at_s: 2.0, character: "actor", command: Reactions(impact_blend: false)),
//! ```

use glam::Vec3;
use kdcap_physics::{Character, PhysicsWorld};
use serde::{Deserialize, Serialize};

/// Which reactions a character has (defaults per field).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Reactions {
    /// Contact-driven blending (default on: walking and standing count no impact, so only
    /// real strikes and pushes soften).
    pub impact_blend: bool,
    /// Support-aware multipliers (default off: the paper's fixed leg multipliers).
    pub support_aware: bool,
    /// The kinematic servos' lift bounded by the support (default off: measured, the CMU
    /// clips float 2–4 cm above the floor and the paper's servos hold them there).
    pub honest_support: bool,
}

impl Default for Reactions {
    fn default() -> Self {
        Self {
            impact_blend: true,
            support_aware: false,
            honest_support: false,
        }
    }
}

impl Reactions {
    /// Whether these are the defaults (the scene file leaves them out).
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }

    /// These reactions with the ones `change` names switched.
    #[must_use]
    pub fn changed(
        self,
        impact_blend: Option<bool>,
        support_aware: Option<bool>,
        honest_support: Option<bool>,
    ) -> Self {
        Self {
            impact_blend: impact_blend.unwrap_or(self.impact_blend),
            support_aware: support_aware.unwrap_or(self.support_aware),
            honest_support: honest_support.unwrap_or(self.honest_support),
        }
    }
}

/// The most a support may lift through the kinematic servos, in body weights: a person's
/// push-off in a jump peaks at about two.
pub const SUPPORTED_LIFT_BODY_WEIGHTS: f32 = 2.0;

/// Honest support: the kinematic servo `u_K` is a force from outside the body (the paper's
/// eq. 1 pulls every segment toward a world point), so it can carry the body where no real
/// force could. The rule: the net upward force of `u_K` over the whole body is at most what
/// the current support could give — nothing while no segment bears support, at most
/// [`SUPPORTED_LIFT_BODY_WEIGHTS`] body weights while one does. The excess is taken off every
/// segment in proportion to its mass (a uniform acceleration, so the pose servos keep their
/// shape and no torque is added about the COM). Horizontal forces are left alone.
#[derive(Debug, Clone, Default)]
pub struct HonestSupport {
    /// On or off.
    pub enabled: bool,
    /// Per body, its user force's vertical component before the controller ran, N.
    before_y_n: Vec<f32>,
    /// The excess lift taken off in the last step, N (0: within the bound).
    pub last_excess_n: f32,
}

impl HonestSupport {
    /// Remembers every body's user force before the controller adds `u_K`.
    pub(crate) fn before(&mut self, world: &PhysicsWorld, character: &Character) {
        self.before_y_n.clear();
        if self.enabled {
            self.before_y_n.extend(
                character
                    .bodies()
                    .iter()
                    .map(|h| world.rapier.bodies[*h].user_force().y),
            );
        }
    }

    /// After the controller: takes the lift beyond what the support could give off every
    /// body; `supported` says whether any segment bore support in the last step.
    pub(crate) fn after(
        &mut self,
        world: &mut PhysicsWorld,
        character: &Character,
        supported: bool,
    ) {
        self.last_excess_n = 0.0;
        if !self.enabled || self.before_y_n.len() != character.bodies().len() {
            return;
        }
        let bodies = &mut world.rapier.bodies;
        let mut lift = 0.0_f32;
        let mut mass = 0.0_f32;
        for (h, before) in character.bodies().iter().zip(&self.before_y_n) {
            let b = &bodies[*h];
            lift += b.user_force().y - before;
            mass += b.mass();
        }
        let gravity = world.rapier.gravity.length();
        let allowed = if supported {
            SUPPORTED_LIFT_BODY_WEIGHTS * mass * gravity
        } else {
            0.0
        };
        let excess = lift - allowed;
        if !(excess > 0.0 && excess.is_finite() && mass > 0.0) {
            return;
        }
        self.last_excess_n = excess;
        for h in character.bodies() {
            let b = &mut bodies[*h];
            let share = b.mass() / mass;
            b.add_force(Vec3::NEG_Y * excess * share, true);
        }
    }
}

impl crate::DrivenCharacter {
    /// The reactions the character has now.
    pub fn reactions(&self) -> Reactions {
        Reactions {
            impact_blend: self.contacts.softener.settings.enabled,
            support_aware: self.contacts.support_multipliers.settings.enabled,
            honest_support: self.contacts.honest_support.enabled,
        }
    }

    /// Switches the character's reactions (each ramps by its own rule: softening eases
    /// back, support multipliers slew, see the modules they come from).
    pub fn set_reactions(&mut self, reactions: Reactions) {
        self.contacts.softener.settings.enabled = reactions.impact_blend;
        let support = &mut self.contacts.support_multipliers;
        if reactions.support_aware && !support.active() {
            support.engage(self.controller.multipliers.as_slice());
        }
        support.settings.enabled = reactions.support_aware;
        self.contacts.honest_support.enabled = reactions.honest_support;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_change_switches_only_what_it_names() {
        let r = Reactions::default().changed(Some(false), None, Some(false));
        assert!(!r.impact_blend && !r.honest_support);
        assert_eq!(r.support_aware, Reactions::default().support_aware);
    }
}
