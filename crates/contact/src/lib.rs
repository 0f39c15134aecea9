//! Contacts of kdcap: what each segment touches, balance, and grasping.
//!
//! Layer: on `kdcap-physics` (the character on rapier); below `kdcap-kd` and `kdcap-scene`,
//! which use it. It must not depend on the controller, scenes, networking, rendering or UI.
//!
//! # Main types
//! - [`ColliderRegistry`]: collider handle → [`ColliderOwner`] (ground, a character's
//!   segment, a named object) in O(1).
//! - [`ContactReadout::read`]: after a step, per segment, its [`ContactPoint`]s from rapier's
//!   narrow phase (the solver's manifolds): what it touches, point, normal into the segment,
//!   surface distance and normal impulse.
//! - [`BalanceEstimator::update`] → [`Balance`]: whole-body COM, its ground projection, the
//!   support polygon (convex hull of the load-bearing contacts whose normal is within 45° of
//!   up — feet, knees, a hand on a table) and the signed margin (negative outside).
//! - [`Grasps`]: per hand, [`GraspMode::Soft`] (PD spring, [`Grasps::apply`] each step) or
//!   [`GraspMode::Hard`] (a rapier fixed joint), refused with a [`GraspRefusal`] when out of
//!   reach ([`DEFAULT_REACH_M`]); every attempt is kept as a [`GraspRecord`].
//! - [`ImpactSoftener`]: contact-driven temporal blending — an impulse above
//!   [`ImpactSettings::threshold_n_s`] on a segment drops the kinematic weight of its limb
//!   chain to [`ImpactSettings::factor`], easing back over [`ImpactSettings::recovery_s`];
//!   the controller multiplies its per-body kinematic weight by [`ImpactSoftener::weights`].
//! - [`SupportMultipliers`]: optional support-aware multipliers — the high kinematic
//!   multipliers (125, 25, 5 by default) go to the segments touching something outside the
//!   character and their inboard chain, ramped, instead of always to the legs.
//! - [`convex_hull_into`], [`polygon_area`], [`signed_distance_to_convex`]: the planar
//!   geometry.
//!
//! ```
//! use glam::Vec2;
//! use kdcap_contact::{convex_hull_into, polygon_area, signed_distance_to_convex};
//! let mut points = vec![Vec2::ZERO, Vec2::X, Vec2::ONE, Vec2::Y, Vec2::splat(0.5)];
//! let mut hull = Vec::new();
//! convex_hull_into(&mut points, &mut hull);
//! assert_eq!(hull.len(), 4);
//! assert_eq!(polygon_area(&hull), 1.0);
//! assert_eq!(signed_distance_to_convex(Vec2::splat(0.5), &hull), Some(0.5));
//! assert_eq!(signed_distance_to_convex(Vec2::new(2.0, 0.5), &hull), Some(-1.0));
//! ```

mod balance;
mod grasp;
mod hull;
mod impact;
mod readout;
mod registry;
mod support_multipliers;

pub use balance::{Balance, BalanceEstimator, SupportSettings, is_support};
pub use grasp::{
    DEFAULT_REACH_M, GraspMode, GraspRecord, GraspRefusal, GraspSettings, GraspTarget, Grasps,
};
pub use hull::{convex_hull_into, polygon_area, signed_distance_to_convex};
pub use impact::{ImpactSettings, ImpactSoftener};
pub use readout::{ContactPoint, ContactReadout, DEFAULT_TOUCH_DISTANCE_M};
pub use registry::{ColliderOwner, ColliderRegistry};
pub use support_multipliers::{SupportMultiplierSettings, SupportMultipliers};
