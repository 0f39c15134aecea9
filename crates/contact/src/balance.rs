//! Balance: the whole-body centre of mass, its ground projection, the support polygon (convex
//! hull of the load-bearing contacts on supporting surfaces) and the signed balance margin.

use glam::{Vec2, Vec3};
use kdcap_physics::{CharacterSpec, CharacterState};

use crate::hull::{convex_hull_into, polygon_area, signed_distance_to_convex};
use crate::{ColliderOwner, ContactReadout};

/// What counts as support.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SupportSettings {
    /// A contact supports when its normal is within this angle of straight up (default 45°),
    /// radians: floors, table tops, a box's top — not walls.
    pub max_tilt_rad: f32,
    /// … and its normal impulse in the last step is at least this, N·s (default 0: every
    /// touching point, loaded or not — under the KD servos the kinematic forces carry much of
    /// the weight, and a foot flat on the floor supports whether or not it is pressed).
    pub min_impulse_n_s: f32,
}

impl Default for SupportSettings {
    fn default() -> Self {
        Self {
            max_tilt_rad: std::f32::consts::FRAC_PI_4,
            min_impulse_n_s: 0.0,
        }
    }
}

/// Whether `point`, a contact of character `character`, bears support under `settings`.
pub fn is_support(
    point: &crate::ContactPoint,
    character: usize,
    settings: &SupportSettings,
) -> bool {
    let own = matches!(point.other, ColliderOwner::Segment { character: c, .. } if c == character);
    !own && point.normal.y >= settings.max_tilt_rad.cos()
        && point.impulse_n_s >= settings.min_impulse_n_s
}

/// The balance of one character after a step (ground plane coordinates are world (x, z)).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Balance {
    /// Whole-body centre of mass, world, metres.
    pub com_m: Vec3,
    /// Its vertical projection on the ground plane, (x, z), metres.
    pub com_ground_m: Vec2,
    /// Support polygon, counter-clockwise in (x, z), metres; fewer than 3 points when the
    /// support is a line, a point or nothing.
    pub support_polygon: Vec<Vec2>,
    /// Area of the support polygon, m².
    pub support_area_m2: f32,
    /// Signed distance from the COM projection to the polygon's edge, metres: positive
    /// inside, negative outside (a line or point support has no inside). `None`: no support.
    pub margin_m: Option<f32>,
    /// Which segments bore support in the last step.
    pub supporting_segments: Vec<bool>,
}

impl Balance {
    /// Whether the COM projection lies outside the support (or there is none).
    pub fn com_outside(&self) -> bool {
        self.margin_m.is_none_or(|m| m < 0.0)
    }
}

/// Computes [`Balance`] for one character each step without allocating.
#[derive(Debug, Clone)]
pub struct BalanceEstimator {
    /// What counts as support.
    pub settings: SupportSettings,
    character: usize,
    masses_kg: Vec<f32>,
    total_mass_kg: f32,
    scratch: Vec<Vec2>,
}

impl BalanceEstimator {
    /// An estimator for character number `character` (its index in the
    /// [`crate::ColliderRegistry`]) built from `spec`.
    pub fn new(spec: &CharacterSpec, character: usize, settings: SupportSettings) -> Self {
        let masses_kg: Vec<f32> = spec.segments.iter().map(|s| s.mass_kg as f32).collect();
        Self {
            settings,
            character,
            total_mass_kg: masses_kg.iter().sum(),
            masses_kg,
            scratch: Vec::new(),
        }
    }

    /// Whole-body centre of mass of `state`, world, metres.
    pub fn com_m(&self, state: &CharacterState) -> Vec3 {
        if self.total_mass_kg <= 0.0 {
            return Vec3::ZERO;
        }
        let sum: Vec3 = state
            .segments
            .iter()
            .zip(&self.masses_kg)
            .map(|(s, m)| s.com_m * *m)
            .sum();
        sum / self.total_mass_kg
    }

    /// Updates `out` from the state and contacts of the last step.
    pub fn update(&mut self, state: &CharacterState, contacts: &ContactReadout, out: &mut Balance) {
        out.com_m = self.com_m(state);
        out.com_ground_m = Vec2::new(out.com_m.x, out.com_m.z);
        self.scratch.clear();
        out.supporting_segments.clear();
        out.supporting_segments
            .resize(contacts.segments.len(), false);
        for (s, points) in contacts.segments.iter().enumerate() {
            for p in points {
                if is_support(p, self.character, &self.settings) {
                    self.scratch.push(Vec2::new(p.point_m.x, p.point_m.z));
                    out.supporting_segments[s] = true;
                }
            }
        }
        convex_hull_into(&mut self.scratch, &mut out.support_polygon);
        out.support_area_m2 = polygon_area(&out.support_polygon);
        out.margin_m = signed_distance_to_convex(out.com_ground_m, &out.support_polygon);
    }
}
