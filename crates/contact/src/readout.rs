//! Contact read-out: every step, what each segment of a character touches, where, along
//! which normal and with which impulse, from rapier's narrow phase.

use glam::Vec3;
use kdcap_physics::{Character, PhysicsWorld};
use rapier3d::prelude::ColliderHandle;

use crate::{ColliderOwner, ColliderRegistry};

/// Contact points farther apart than this are predicted, not touching, and are left out
/// unless the solver pushed on them (a fast object met ahead of touching), m.
pub const DEFAULT_TOUCH_DISTANCE_M: f32 = 0.002;

/// One contact point of a segment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactPoint {
    /// What the segment touches.
    pub other: ColliderOwner,
    /// The other collider.
    pub other_collider: ColliderHandle,
    /// The contact point (midway between the two surfaces), world, metres.
    pub point_m: Vec3,
    /// The contact normal pointing from the other surface into the segment (the direction
    /// the contact pushes the segment), world, unit.
    pub normal: Vec3,
    /// Signed distance between the surfaces, metres (negative: penetrating).
    pub distance_m: f32,
    /// Normal impulse the solver applied in the last step, N·s.
    pub impulse_n_s: f32,
}

impl ContactPoint {
    /// The normal force of the last step on the segment, world, newtons.
    pub fn force_n(&self, dt_s: f32) -> Vec3 {
        if dt_s > 0.0 {
            self.normal * (self.impulse_n_s / dt_s)
        } else {
            Vec3::ZERO
        }
    }
}

/// The contacts of every segment of one character after a step.
#[derive(Debug, Clone, Default)]
pub struct ContactReadout {
    /// Per segment, its contact points.
    pub segments: Vec<Vec<ContactPoint>>,
    /// The step these contacts come from, seconds.
    pub dt_s: f32,
    /// Points with a larger surface distance and no impulse are not read, metres.
    pub touch_distance_m: f32,
}

impl ContactReadout {
    /// An empty read-out for `segments` segments.
    pub fn new(segments: usize) -> Self {
        Self {
            segments: vec![Vec::new(); segments],
            dt_s: 0.0,
            touch_distance_m: DEFAULT_TOUCH_DISTANCE_M,
        }
    }

    /// Reads the contacts of `character` from `world`'s narrow phase (after a step), owners
    /// named by `registry`. Reuses the point buffers.
    pub fn read(
        &mut self,
        world: &PhysicsWorld,
        registry: &ColliderRegistry,
        character: &Character,
    ) {
        let rapier = &world.rapier;
        self.dt_s = world.dt_s();
        let colliders = character.colliders();
        self.segments.resize_with(colliders.len(), Vec::new);
        for (points, handle) in self.segments.iter_mut().zip(colliders) {
            points.clear();
            for pair in rapier.contact_pairs_with(*handle) {
                if !pair.has_any_active_contact() {
                    continue;
                }
                let ours_first = pair.collider1 == *handle;
                let other_collider = if ours_first {
                    pair.collider2
                } else {
                    pair.collider1
                };
                let (Some(c1), Some(c2)) = (
                    rapier.colliders.get(pair.collider1),
                    rapier.colliders.get(pair.collider2),
                ) else {
                    continue;
                };
                let other = registry.owner(other_collider);
                for manifold in pair.solver_manifolds() {
                    // rapier's normal points out of collider 1 toward collider 2.
                    let normal = if ours_first {
                        -manifold.data.normal
                    } else {
                        manifold.data.normal
                    };
                    for contact in &manifold.points {
                        // rapier resolves a fast approach within its prediction distance
                        // before the surfaces meet: the impulse says the contact acted.
                        if contact.dist > self.touch_distance_m && contact.data.impulse <= 0.0 {
                            continue;
                        }
                        let p1 = c1.position().transform_point(contact.local_p1);
                        let p2 = c2.position().transform_point(contact.local_p2);
                        points.push(ContactPoint {
                            other,
                            other_collider,
                            point_m: 0.5 * (p1 + p2),
                            normal,
                            distance_m: contact.dist,
                            impulse_n_s: contact.data.impulse,
                        });
                    }
                }
            }
        }
    }

    /// Every contact point of every segment, with its segment index.
    pub fn points(&self) -> impl Iterator<Item = (usize, &ContactPoint)> {
        self.segments
            .iter()
            .enumerate()
            .flat_map(|(s, points)| points.iter().map(move |p| (s, p)))
    }

    /// Sum of the normal impulses on segment `segment` in the last step, N·s.
    pub fn segment_impulse_n_s(&self, segment: usize) -> f32 {
        self.segments
            .get(segment)
            .map_or(0.0, |points| points.iter().map(|p| p.impulse_n_s).sum())
    }

    /// Whether segment `segment` touches `other`.
    pub fn touches(&self, segment: usize, other: ColliderOwner) -> bool {
        self.segments
            .get(segment)
            .is_some_and(|points| points.iter().any(|p| p.other == other))
    }
}
