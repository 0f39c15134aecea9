//! Outboard inertia `I_j`: the inertia about joint j, in the world frame, of all bodies outboard
//! of j (Zordan & Hodgins 2002), accumulated child-to-parent in one pass, in f64.

use glam::{DMat3, DVec3};

use crate::{Character, PhysicsWorld};

/// Mass distribution of one body, world frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BodyMass {
    /// Mass, kg.
    pub mass_kg: f64,
    /// Centre of mass, world, metres.
    pub com_m: DVec3,
    /// Inertia about the COM, world axes, kg·m².
    pub inertia_kg_m2: DMat3,
}

/// `(|v|² E − v vᵀ)`: the parallel-axis term of a unit point mass at `v`.
fn point_inertia(v: DVec3) -> DMat3 {
    DMat3::from_diagonal(DVec3::splat(v.length_squared())) - outer(v, v)
}

fn outer(a: DVec3, b: DVec3) -> DMat3 {
    DMat3::from_cols(a * b.x, a * b.y, a * b.z)
}

/// Outboard inertias of a tree of bodies.
///
/// `parents[i]` must precede `i` (parent-first order); `joint_points_m[i]` is the world point
/// of the joint between body `i` and its parent. `out[i]` becomes the inertia about
/// `joint_points_m[i]`, world axes, of body `i` and everything below it (for the root: the whole
/// tree about its point). `scratch` keeps the subtree sums between calls.
/// Bodies beyond `joint_points_m.len()` are ignored.
pub fn outboard_inertia_into(
    bodies: &[BodyMass],
    parents: &[Option<usize>],
    joint_points_m: &[DVec3],
    scratch: &mut Vec<DMat3>,
    out: &mut Vec<DMat3>,
) {
    let n = bodies.len().min(joint_points_m.len());
    // `out[i]` accumulates the subtree's second moment about the world origin; `scratch[i]`
    // its first moment (column x) and mass (column y, x component), so that no buffer is
    // allocated per call once both have grown to the body count.
    out.clear();
    scratch.clear();
    for b in &bodies[..n] {
        out.push(b.inertia_kg_m2 + point_inertia(b.com_m) * b.mass_kg);
        scratch.push(DMat3::from_cols(
            b.com_m * b.mass_kg,
            DVec3::new(b.mass_kg, 0.0, 0.0),
            DVec3::ZERO,
        ));
    }
    for i in (1..n).rev() {
        if let Some(p) = parents[i] {
            let (second, sums) = (out[i], scratch[i]);
            out[p] += second;
            scratch[p].x_axis += sums.x_axis;
            scratch[p].y_axis.x += sums.y_axis.x;
        }
    }
    for ((second, sums), x) in out.iter_mut().zip(scratch.iter()).zip(joint_points_m) {
        // Shift the origin-based second moment to the joint:
        // I_x = J + (M|x|² − 2 S·x) E − (M x xᵀ − S xᵀ − x Sᵀ).
        let (first, mass, x) = (sums.x_axis, sums.y_axis.x, *x);
        let diag = mass * x.length_squared() - 2.0 * first.dot(x);
        let off = outer(x, x) * mass - outer(first, x) - outer(x, first);
        *second += DMat3::from_diagonal(DVec3::splat(diag)) - off;
    }
}

impl Character {
    /// The mass distribution of every segment now.
    pub fn body_masses(&self, world: &PhysicsWorld, out: &mut Vec<BodyMass>) {
        out.clear();
        for (s, (seg, handle)) in self.spec().segments.iter().zip(self.bodies()).enumerate() {
            let body = &world.rapier.bodies[*handle];
            out.push(BodyMass {
                mass_kg: seg.mass_kg,
                com_m: body.center_of_mass().as_dvec3(),
                inertia_kg_m2: self.cached_inertia(s).world(*body.rotation()),
            });
        }
    }

    /// Outboard inertia `I_j` about every joint, world frame, kg·m², indexed like the child
    /// segment (index 0: the whole character about the root origin).
    pub fn outboard_inertia(&self, world: &PhysicsWorld, out: &mut Vec<DMat3>) {
        let mut masses = Vec::with_capacity(self.bodies().len());
        self.body_masses(world, &mut masses);
        let parents: Vec<Option<usize>> = self.spec().segments.iter().map(|s| s.parent).collect();
        let points: Vec<DVec3> = self
            .bodies()
            .iter()
            .map(|h| world.rapier.bodies[*h].translation().as_dvec3())
            .collect();
        outboard_inertia_into(&masses, &parents, &points, &mut Vec::new(), out);
    }
}
