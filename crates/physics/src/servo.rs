//! PD servo primitives: the Cartesian servo force on a body and the joint servo
//! torque, each in `explicit` form and in the `stable` (implicit) form of Tan, Liu & Turk
//! (2011), "Stable Proportional-Derivative Controllers", IEEE CG&A 31(4).

use glam::{DMat3, Vec3};

use crate::targets::rotation_vector;
use crate::{Character, PhysicsWorld};
use glam::Quat;

/// How a PD servo is integrated (`stable`/`explicit` in files and on the command line; the
/// controller's servo mode is this same enum).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "snake_case")]
pub enum ServoForm {
    /// `a = kp·e + dp·ė`: the paper's formulation; needs tiny steps at high gains.
    Explicit,
    /// `a = (kp·(e + h·ė) + dp·ė) / (1 + h·dp + h²·kp)`: the PD law evaluated at the end of the
    /// step, solved for the acceleration (unconditionally stable for one body).
    #[default]
    Stable,
}

impl ServoForm {
    /// The name on the command line and in reports.
    pub fn name(self) -> &'static str {
        match self {
            Self::Stable => "stable",
            Self::Explicit => "explicit",
        }
    }
}

impl std::fmt::Display for ServoForm {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A servo form name that does not exist.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("servo mode `{0}` is unknown (expected stable or explicit)")]
pub struct UnknownServoForm(pub String);

impl std::str::FromStr for ServoForm {
    type Err = UnknownServoForm;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "stable" => Ok(Self::Stable),
            "explicit" => Ok(Self::Explicit),
            other => Err(UnknownServoForm(other.to_owned())),
        }
    }
}

/// Mass- (or inertia-) normalised PD gains.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct PdGains {
    /// Stiffness kp, 1/s² (acceleration per metre or per radian of error).
    pub stiffness_per_s2: f32,
    /// Damping dp, 1/s (acceleration per m/s or rad/s of velocity error).
    pub damping_per_s: f32,
}

impl PdGains {
    /// Gains `kp`, `dp`.
    pub fn new(stiffness_per_s2: f32, damping_per_s: f32) -> Self {
        Self {
            stiffness_per_s2,
            damping_per_s,
        }
    }

    /// Both gains multiplied by `factor` (a per-limb multiplier).
    #[must_use]
    pub fn scaled(self, factor: f32) -> Self {
        Self::new(self.stiffness_per_s2 * factor, self.damping_per_s * factor)
    }
}

/// The servo's acceleration for a position error `error` (target − current) and a velocity
/// error `velocity_error` (target velocity − current velocity; pass `−velocity` for the paper's
/// absolute damping), over a step of `dt_s`.
///
/// The stable form is the PD law applied to the state at the end of a semi-implicit Euler step
/// (`v' = v + h·a`, `x' = x + h·v'`): `a = kp·(e + h·ė − h²·a) + dp·(ė − h·a)`, solved for `a`.
/// With absolute damping that is `(kp·(p̂ − p − h·ṗ) − dp·ṗ)/(1 + h·dp + h²·kp)`.
pub fn servo_acceleration(
    form: ServoForm,
    gains: PdGains,
    error: Vec3,
    velocity_error: Vec3,
    dt_s: f32,
) -> Vec3 {
    let kp = gains.stiffness_per_s2;
    let dp = gains.damping_per_s;
    match form {
        ServoForm::Explicit => error * kp + velocity_error * dp,
        ServoForm::Stable => {
            let h = dt_s;
            (kp * (error + velocity_error * h) + dp * velocity_error) / (1.0 + h * dp + h * h * kp)
        }
    }
}

/// The joint servo's commanded acceleration α (world axes; the torque is `I_j·α`).
///
/// `error` is `log(q̂·q⁻¹)` and `velocity_error` is `q̇̂ − q̇`, both in world axes.
/// `mobility` is `M = (I_c⁻¹ + I_p⁻¹)·I_j`: how much relative angular acceleration of the joint
/// one unit of commanded α produces when the torque `±I_j·α` turns the child and parent bodies
/// about their own centres of mass (`I_c`, `I_p`, world axes). Joints pass forces but no
/// torque, so that is the most the pair can turn; the outboard inertia `I_j` is larger than
/// either body's own inertia, so a one-body implicit form would under-damp a light body (the
/// pelvis between two legs and the trunk) and blow up.
///
/// The stable form solves the PD law at the end of the step for the relative motion,
/// `α = kp·(e + h·ė − h²·M·α) + dp·(ė − h·M·α)`, that is
/// `α = (E + (h·dp + h²·kp)·M)⁻¹ · (kp·(e + h·ė) + dp·ė)`.
/// The explicit form ignores `mobility`.
pub fn joint_servo_acceleration(
    form: ServoForm,
    gains: PdGains,
    error: Vec3,
    velocity_error: Vec3,
    dt_s: f32,
    mobility: &DMat3,
) -> Vec3 {
    match form {
        ServoForm::Explicit => servo_acceleration(form, gains, error, velocity_error, dt_s),
        ServoForm::Stable => {
            let h = f64::from(dt_s);
            let kp = f64::from(gains.stiffness_per_s2);
            let dp = f64::from(gains.damping_per_s);
            let e = error.as_dvec3();
            let v = velocity_error.as_dvec3();
            let rhs = (e + v * h) * kp + v * dp;
            let system = DMat3::IDENTITY + *mobility * (h * dp + h * h * kp);
            if system.determinant().abs() < 1e-300 {
                return Vec3::ZERO;
            }
            (system.inverse() * rhs).as_vec3()
        }
    }
}

impl Character {
    /// Applies the Cartesian servo on `segment`: `f = m·a` with `a` from
    /// [`servo_acceleration`] toward `target_com_m` (p̂) with `target_velocity_m_per_s` (ṗ̂;
    /// zero for absolute damping). `gains` already include any per-limb multiplier.
    /// Returns the force, world, newtons.
    pub fn apply_cartesian_servo(
        &self,
        world: &mut PhysicsWorld,
        segment: usize,
        target_com_m: Vec3,
        target_velocity_m_per_s: Vec3,
        gains: PdGains,
        form: ServoForm,
    ) -> Vec3 {
        let dt = world.dt_s();
        let mass = self.spec().segments[segment].mass_kg as f32;
        let body = &mut world.rapier.bodies[self.bodies()[segment]];
        let error = target_com_m - body.center_of_mass();
        let velocity_error = target_velocity_m_per_s - body.linvel();
        let force = servo_acceleration(form, gains, error, velocity_error, dt) * mass;
        if force.is_finite() {
            body.add_force(force, true);
            force
        } else {
            Vec3::ZERO
        }
    }

    /// Applies the joint servo on joint `joint` (between segment `joint` and its parent):
    /// `u = I_j·α`, α from [`joint_servo_acceleration`] with error `log(q̂·q⁻¹)` and velocity
    /// error `q̇̂ − q̇`, both turned into world axes; `+u` on the child, `−u` on the parent.
    /// `target_rotation` (q̂) and `target_angular_velocity_rad_per_s` (q̇̂) are in the parent's
    /// body frame; `outboard_inertia_kg_m2` is `I_j` (world, about the joint). Returns u, world, N·m.
    #[expect(
        clippy::too_many_arguments,
        reason = "the servo's inputs, each named by the spec"
    )]
    pub fn apply_joint_servo(
        &self,
        world: &mut PhysicsWorld,
        joint: usize,
        target_rotation: Quat,
        target_angular_velocity_rad_per_s: Vec3,
        outboard_inertia_kg_m2: &DMat3,
        gains: PdGains,
        form: ServoForm,
    ) -> Vec3 {
        let Some(parent) = self.spec().segments.get(joint).and_then(|s| s.parent) else {
            return Vec3::ZERO;
        };
        let dt = world.dt_s();
        let bodies = &mut world.rapier.bodies;
        let (parent_handle, child_handle) = (self.bodies()[parent], self.bodies()[joint]);
        let (parent_rotation, parent_angvel) = {
            let b = &bodies[parent_handle];
            (*b.rotation(), b.angvel())
        };
        let (child_rotation, child_angvel) = {
            let b = &bodies[child_handle];
            (*b.rotation(), b.angvel())
        };
        let current = parent_rotation.inverse() * child_rotation;
        let error = parent_rotation * rotation_vector(target_rotation * current.inverse());
        let velocity_error =
            parent_rotation * target_angular_velocity_rad_per_s - (child_angvel - parent_angvel);
        let alpha = match form {
            ServoForm::Explicit => servo_acceleration(form, gains, error, velocity_error, dt),
            ServoForm::Stable => {
                let inverse_inertia = |segment: usize, rotation: Quat| {
                    self.cached_inertia(segment).world(rotation).inverse()
                };
                let mobility = (inverse_inertia(joint, child_rotation)
                    + inverse_inertia(parent, parent_rotation))
                    * *outboard_inertia_kg_m2;
                joint_servo_acceleration(form, gains, error, velocity_error, dt, &mobility)
            }
        };
        let torque = (*outboard_inertia_kg_m2 * alpha.as_dvec3()).as_vec3();
        if !torque.is_finite() {
            return Vec3::ZERO;
        }
        bodies[child_handle].add_torque(torque, true);
        bodies[parent_handle].add_torque(-torque, true);
        torque
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stable_reduces_to_explicit_as_the_step_vanishes() {
        let g = PdGains::new(160.0, 25.0);
        let e = Vec3::new(0.1, -0.2, 0.3);
        let v = Vec3::new(1.0, 0.0, -1.0);
        let a = servo_acceleration(ServoForm::Explicit, g, e, v, 1e-7);
        let b = servo_acceleration(ServoForm::Stable, g, e, v, 1e-7);
        assert!((a - b).length() < 1e-3 * a.length());
    }

    #[test]
    fn stable_matches_the_spec_formula_with_absolute_damping() {
        let g = PdGains::new(20_000.0, 3125.0);
        let (h, e, v) = (1.0 / 120.0, Vec3::X * 0.5, Vec3::Y * 2.0);
        let spec = (g.stiffness_per_s2 * (e - h * v) - g.damping_per_s * v)
            / (1.0 + h * g.damping_per_s + h * h * g.stiffness_per_s2);
        let a = servo_acceleration(ServoForm::Stable, g, e, -v, h);
        assert!((a - spec).length() < 1e-5 * spec.length());
    }
}
