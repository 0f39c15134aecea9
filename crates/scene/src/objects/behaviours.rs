//! The behaviours applied to objects before every physics step: buoyancy, the wind-up hinge
//! drive, thrust (steered by its rider) and the car. Each is a pure force/torque law on the
//! body's state plus a few numbers of its own, stepped in object order.

use std::f32::consts::TAU;

use glam::{EulerRot, Quat, Vec3};
use kdcap_physics::rapier3d::prelude::RigidBody;
use serde::{Deserialize, Serialize};

use super::spec::{BuoyancySpec, CarSpec, DriveSpec, ObjectSpec, ThrustSpec};

/// The live controls of one object: what [`super::ObjectCommand`]s change.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Controls {
    /// Buoyancy, if the object has it.
    pub buoyancy: Option<Buoyancy>,
    /// The hinge drive, if the object has one.
    pub drive: Option<Drive>,
    /// Thrust, if the object has it.
    pub thrust: Option<ThrustSpec>,
    /// The car, if the object is one.
    pub car: Option<Car>,
}

impl Controls {
    /// The controls `spec` starts with; `volume_m3` is its shape's volume as written.
    pub(crate) fn from_spec(spec: &ObjectSpec, volume_m3: f32) -> Self {
        Self {
            buoyancy: spec.buoyancy.map(|settings| Buoyancy {
                settings,
                volume_m3,
            }),
            drive: spec.drive.map(|settings| Drive {
                settings,
                phase_rad: 0.0,
            }),
            thrust: spec.thrust.clone(),
            car: spec.car.map(|settings| Car {
                settings,
                throttle: 0.0,
                steer: 0.0,
            }),
        }
    }
}

/// Buoyancy and its settings now.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Buoyancy {
    /// Lift, size and drag now.
    pub settings: BuoyancySpec,
    /// The shape's volume at size 1, m³.
    pub volume_m3: f32,
}

impl Buoyancy {
    /// The upward force and the air drag on a body moving at `velocity_m_per_s`, N.
    pub fn force_n(&self, velocity_m_per_s: Vec3) -> Vec3 {
        let s = &self.settings;
        let volume = self.volume_m3 * s.size.powi(3);
        let area = volume.powf(2.0 / 3.0);
        Vec3::Y * (s.lift_n_per_m3 * volume) - velocity_m_per_s * (s.drag_n_s_per_m3 * area)
    }
}

/// A wind-up-toy hinge drive: the torque's settings and its phase.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Drive {
    /// Amplitude and frequency now.
    pub settings: DriveSpec,
    /// 2π × the cycles driven so far (advanced each step, so a frequency change keeps the
    /// torque continuous), radians.
    pub phase_rad: f32,
}

impl Drive {
    /// The torque about the hinge axis for the step now, N·m, and advances the phase by `dt_s`.
    pub fn torque_nm(&mut self, dt_s: f32) -> f32 {
        let torque = self.settings.amplitude_nm * self.phase_rad.sin();
        self.phase_rad = (self.phase_rad + TAU * self.settings.frequency_hz * dt_s) % TAU;
        torque
    }
}

/// A car's settings and its throttle and steering now.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Car {
    /// Force and yaw rate at full input.
    pub settings: CarSpec,
    /// −1 (full reverse) to 1 (full forward).
    pub throttle: f32,
    /// −1 (full right) to 1 (full left: a positive yaw about +Y).
    pub steer: f32,
}

/// How fast the car's side slip settles, s⁻¹.
const CAR_GRIP_PER_S: f32 = 10.0;

impl Car {
    /// Drives `body` for one step: throttle along its forward (+Z) in the ground plane,
    /// steering as a yaw rate growing with speed, and tyre grip removing side slip.
    pub fn apply(&self, body: &mut RigidBody) {
        let rotation = *body.rotation();
        let forward = (rotation * Vec3::Z).with_y(0.0).normalize_or_zero();
        let side = Vec3::Y.cross(forward);
        let v = body.linvel();
        let speed = v.dot(forward);
        let mass = body.mass();
        let s = &self.settings;
        let drive = forward * (self.throttle.clamp(-1.0, 1.0) * s.max_force_n);
        let grip = -side * (v.dot(side) * mass * CAR_GRIP_PER_S);
        body.add_force(drive + grip, true);
        let reach = (speed / s.full_steer_speed_m_per_s).clamp(-1.0, 1.0);
        let yaw_rate = self.steer.clamp(-1.0, 1.0) * s.max_yaw_rate_rad_per_s * reach;
        // The tyres set the yaw rate: the steered one, whatever the ground's friction (a
        // torque would have to beat the sliding friction of the whole box first).
        body.set_angvel(body.angvel().with_y(yaw_rate), true);
    }
}

/// What the rider of a thrust board asks of it: heading (yaw of the pelvis, radians about
/// +Y) and the slope of the line from the right foot to the left foot (radians, left higher
/// positive).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RiderInput {
    /// The rider's facing, radians about +Y (0: facing +Z).
    pub heading_rad: f32,
    /// The foot line's slope, radians.
    pub foot_slope_rad: f32,
}

/// Thrust along the body's local +Y, less air drag; with a rider, PD torques turn the board
/// towards the attitude the rider asks for: heading = the rider's facing, roll about the
/// board's forward (+Z) axis = the foot line's slope × `pitch_per_foot_pitch`, so the board
/// tilts the way the feet do and the thrust carries it towards the lower foot. A board no
/// rider stands on (`ridden` false) thrusts no more than its own weight: it hovers, it does
/// not fly off.
pub fn apply_thrust(
    thrust: &ThrustSpec,
    rider: Option<RiderInput>,
    ridden: bool,
    gravity_m_per_s2: f32,
    body: &mut RigidBody,
) {
    let rotation = *body.rotation();
    let force = if ridden {
        thrust.force_n
    } else {
        thrust.force_n.min(body.mass() * gravity_m_per_s2)
    };
    let drag = -body.linvel() * thrust.drag_n_s_per_m;
    body.add_force(rotation * Vec3::Y * force + drag, true);
    let Some(rider) = rider else {
        return;
    };
    let target = Quat::from_euler(
        EulerRot::YXZ,
        rider.heading_rad,
        0.0,
        -rider.foot_slope_rad * thrust.pitch_per_foot_pitch,
    );
    let torque = attitude_torque(
        rotation,
        target,
        body.angvel(),
        thrust.attitude_stiffness_per_s2,
        thrust.attitude_damping_per_s,
    );
    let inertia = body.mass_properties().local_mprops.principal_inertia();
    // Per-unit-inertia torque in the body frame, scaled by the body's inertia.
    let local = rotation.inverse() * torque;
    body.add_torque(rotation * (local * inertia), true);
}

/// The PD angular acceleration (world, rad/s²) that turns `rotation` towards `target`.
pub(crate) fn attitude_torque(
    rotation: Quat,
    target: Quat,
    angular_velocity: Vec3,
    stiffness: f32,
    damping: f32,
) -> Vec3 {
    let error = target * rotation.inverse();
    let error = if error.w < 0.0 { -error } else { error };
    let (axis, angle) = error.to_axis_angle();
    let rotation_vector = if angle.is_finite() {
        axis * angle
    } else {
        Vec3::ZERO
    };
    rotation_vector * stiffness - angular_velocity * damping
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn buoyancy_lifts_with_volume_and_size_and_drags_against_motion() {
        let mut b = Buoyancy {
            settings: BuoyancySpec {
                lift_n_per_m3: 10.0,
                size: 1.0,
                drag_n_s_per_m3: 1.0,
            },
            volume_m3: 0.5,
        };
        assert!((b.force_n(Vec3::ZERO) - Vec3::Y * 5.0).length() < 1e-6);
        b.settings.size = 2.0;
        assert!((b.force_n(Vec3::ZERO).y - 40.0).abs() < 1e-4);
        let rising = b.force_n(Vec3::Y * 2.0);
        assert!(rising.y < 40.0 && rising.y > 0.0, "{rising}");
        b.settings.lift_n_per_m3 = 0.0;
        assert!(b.force_n(Vec3::X).x < 0.0);
    }

    #[test]
    fn drive_torque_has_the_set_amplitude_and_period() {
        let dt = 1.0 / 480.0;
        let mut d = Drive {
            settings: DriveSpec {
                amplitude_nm: 30.0,
                frequency_hz: 2.0,
            },
            phase_rad: 0.0,
        };
        let torques: Vec<f32> = (0..480).map(|_| d.torque_nm(dt)).collect();
        let peak = torques.iter().copied().fold(0.0_f32, f32::max);
        assert!((peak - 30.0).abs() < 0.01, "{peak}");
        // Two periods a second: the torque repeats every 240 steps, and its sign changes
        // four times.
        assert!((torques[10] - torques[250]).abs() < 1e-3);
        let changes = torques
            .windows(2)
            .filter(|w| w[0] < 0.0 && w[1] >= 0.0 || w[0] >= 0.0 && w[1] < 0.0)
            .count();
        assert!((3..=4).contains(&changes), "{changes}");
    }

    #[test]
    fn attitude_torque_turns_towards_the_target() {
        let target = Quat::from_rotation_y(0.5);
        let t = attitude_torque(Quat::IDENTITY, target, Vec3::ZERO, 10.0, 1.0);
        assert!((t - Vec3::Y * 5.0).length() < 1e-4, "{t}");
        let damped = attitude_torque(target, target, Vec3::Y, 10.0, 2.0);
        assert!((damped + Vec3::Y * 2.0).length() < 1e-5, "{damped}");
    }
}
