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

/// Running sums of a subtree: mass, first moment and second moment about the world origin.
#[derive(Debug, Clone, Copy, Default)]
struct Moments {
    mass: f64,
    first: DVec3,
    second: DMat3,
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
pub fn outboard_inertia_into(
    bodies: &[BodyMass],
    parents: &[Option<usize>],
    joint_points_m: &[DVec3],
    scratch: &mut Vec<DMat3>,
    out: &mut Vec<DMat3>,
) {
    let n = bodies.len();
    let mut moments: Vec<Moments> = bodies
        .iter()
        .map(|b| Moments {
            mass: b.mass_kg,
            first: b.com_m * b.mass_kg,
            second: b.inertia_kg_m2 + point_inertia(b.com_m) * b.mass_kg,
        })
        .collect();
    for i in (1..n).rev() {
        if let Some(p) = parents[i] {
            let m = moments[i];
            moments[p].mass += m.mass;
            moments[p].first += m.first;
            moments[p].second += m.second;
        }
    }
    scratch.clear();
    out.clear();
    for (m, x) in moments.iter().zip(joint_points_m) {
        // Shift the origin-based second moment to the joint:
        // I_x = J + (M|x|² − 2 S·x) E − (M x xᵀ − S xᵀ − x Sᵀ).
        let x = *x;
        let diag = m.mass * x.length_squared() - 2.0 * m.first.dot(x);
        let off = outer(x, x) * m.mass - outer(m.first, x) - outer(x, m.first);
        out.push(m.second + DMat3::from_diagonal(DVec3::splat(diag)) - off);
    }
}

impl Character {
    /// The mass distribution of every segment now.
    pub fn body_masses(&self, world: &PhysicsWorld, out: &mut Vec<BodyMass>) {
        out.clear();
        for (seg, handle) in self.spec().segments.iter().zip(self.bodies()) {
            let body = &world.rapier.bodies[*handle];
            let r = DMat3::from_quat(body.rotation().as_dquat());
            let local = seg.inertia_in_body_kg_m2();
            out.push(BodyMass {
                mass_kg: seg.mass_kg,
                com_m: body.center_of_mass().as_dvec3(),
                inertia_kg_m2: r * local * r.transpose(),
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
