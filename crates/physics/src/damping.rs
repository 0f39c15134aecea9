//! Passive viscous joint friction applied as body torques before a step, solved implicitly for
//! the two bodies of each joint, instead of as rapier joint motors (extra constraint rows that
//! rapier re-linearises every solver iteration).

use glam::{Mat3, Vec3};

use crate::{Character, PhysicsWorld};

/// The implicit viscous torque on the child of a joint: `τ = −c·(E + h·c·M)⁻¹·ω`, where `ω`
/// is the child's angular velocity relative to its parent and `M = I_c⁻¹ + I_p⁻¹` (world) is
/// how fast the torque pair `±τ` changes `ω`. It is the torque `−c·ω'` at the end of the step
/// (`ω' = ω + h·M·τ`), so a large `c` on light bodies only brings `ω` to rest, never past it.
pub fn implicit_damping_torque(
    damping_n_m_s_per_rad: f32,
    relative_angular_velocity_rad_per_s: Vec3,
    mobility: &Mat3,
    dt_s: f32,
) -> Vec3 {
    let c = damping_n_m_s_per_rad;
    let system = Mat3::IDENTITY + *mobility * (dt_s * c);
    let determinant = system.determinant();
    if !(determinant.abs() > f32::MIN_POSITIVE && determinant.is_finite()) {
        return Vec3::ZERO;
    }
    -(system.inverse() * relative_angular_velocity_rad_per_s) * c
}

impl Character {
    /// Applies the passive joint friction of [`crate::CharacterOptions`] as torques for the
    /// next step, when the character was inserted with `joint_damping_in_solver: false`
    /// (otherwise rapier's joint motors do it and this does nothing). Call it once right
    /// before every [`PhysicsWorld::step`] (kdcap-scene's world does): it is part of the
    /// physics step, like the motors it replaces.
    pub fn apply_joint_damping(&self, world: &mut PhysicsWorld) {
        let c = self.joint_damping_by_caller_n_m_s_per_rad();
        if c <= 0.0 {
            return;
        }
        let dt = world.dt_s();
        let bodies = &mut world.rapier.bodies;
        let inverse_inertia = |s: usize, body: &rapier3d::prelude::RigidBody| {
            if body.is_dynamic() {
                self.cached_inertia(s).world_inverse(*body.rotation())
            } else {
                Mat3::ZERO
            }
        };
        for (j, seg) in self.spec().segments.iter().enumerate() {
            let Some(p) = seg.parent else { continue };
            let (child, parent) = (self.bodies()[j], self.bodies()[p]);
            let (omega, mobility) = {
                let (c_body, p_body) = (&bodies[child], &bodies[parent]);
                (
                    c_body.angvel() - p_body.angvel(),
                    inverse_inertia(j, c_body) + inverse_inertia(p, p_body),
                )
            };
            let torque = implicit_damping_torque(c, omega, &mobility, dt);
            if torque.is_finite() {
                bodies[child].add_torque(torque, true);
                bodies[parent].add_torque(-torque, true);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_light_pair_is_brought_to_rest_not_past_it() {
        // Two 1e-5 kg·m² bodies: explicit damping at c = 0.05 and h = 1/480 would reverse ω
        // (h·c·M = 20); the implicit torque stops just short of it.
        let m = Mat3::from_diagonal(Vec3::splat(2.0 / 1e-5));
        let (c, h, omega) = (0.05, 1.0 / 480.0, Vec3::new(3.0, -1.0, 0.5));
        let tau = implicit_damping_torque(c, omega, &m, h);
        let after = omega + m * tau * h;
        assert!(after.length() < omega.length() * 0.05, "{after}");
        assert!(after.dot(omega) > 0.0, "reversed: {after}");
    }

    #[test]
    fn heavy_bodies_get_the_plain_viscous_torque() {
        let m = Mat3::from_diagonal(Vec3::splat(1e-3));
        let omega = Vec3::new(1.0, 2.0, 3.0);
        let tau = implicit_damping_torque(0.05, omega, &m, 1.0 / 480.0);
        assert!((tau + omega * 0.05).length() < 1e-6);
    }
}
