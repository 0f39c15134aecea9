//! The KD controller: every step, `u_K` on every body and `u_D` on every non-root joint of one
//! character, through `kdcap-physics`'s servo primitives.

use glam::{DMat3, DVec3, Vec3};
use kdcap_physics::{
    BodyMass, Character, PdGains, PhysicsWorld, SegmentKind, ServoForm, TargetVelocities, Targets,
    outboard_inertia_into,
};

use crate::stability::{ServoMargin, StabilityInputs};
use crate::{
    ClassMultipliers, DEFAULT_RAMP_S, DampingMode, Gains, LimbClass, Multipliers, ServoMode,
    TemporalBlend,
};

/// The limb class of a segment, for the paper's default multipliers.
pub fn limb_class(kind: SegmentKind) -> LimbClass {
    match kind {
        SegmentKind::LeftFoot
        | SegmentKind::RightFoot
        | SegmentKind::LeftToe
        | SegmentKind::RightToe => LimbClass::Foot,
        SegmentKind::LeftShin | SegmentKind::RightShin => LimbClass::LowerLeg,
        SegmentKind::LeftThigh | SegmentKind::RightThigh => LimbClass::UpperLeg,
        _ => LimbClass::Other,
    }
}

fn trace(m: &DMat3) -> f64 {
    m.x_axis.x + m.y_axis.y + m.z_axis.z
}

/// The stable joint servo as explicit gains on the current error: the PD law evaluated at
/// the end of the step (Tan, Liu & Turk 2011) with the step's response scaled by `ratio`, so
/// that it stays stable when the torque's reaction on a light parent body is what moves:
/// `α = (kq·(e + h·ė) + dq·ė) / (1 + ratio·(h·dq + h²·kq))`.
///
/// `kdcap-physics`'s stable form is implicit in the child side only (ratio 1); its reaction
/// `−u` on a parent much lighter than the outboard subtree (the pelvis under the whole upper
/// body) then over-corrects each step and the damping itself goes unstable at dq = 10 and
/// dt = 1/480.
pub fn stable_joint_gains(kq: f32, dq: f32, h: f32, ratio: f32) -> PdGains {
    let denominator = 1.0 + ratio.max(1.0) * (h * dq + h * h * kq);
    PdGains::new(kq / denominator, (h * kq + dq) / denominator)
}

/// What one controller step did.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StepOutcome {
    /// Servos skipped because their target was not finite.
    pub non_finite_outputs: u32,
    /// Sum of the magnitudes of `u_K` over the bodies, newtons (for plots and the no-step test).
    pub kinematic_force_n: f32,
    /// Sum of the magnitudes of `u_D` over the joints, N·m.
    pub dynamic_torque_nm: f32,
}

/// The KD controller of one character. All settings are public and may change between steps;
/// switching the kinematic forces goes through [`TemporalBlend`] so it ramps.
#[derive(Debug, Clone)]
pub struct KdController {
    /// kp, dp, kq, dq.
    pub gains: Gains,
    /// Per-body multipliers of the kinematic servo.
    pub multipliers: Multipliers,
    /// The kinematic on/off ramp and per-body blend weights.
    pub blend: TemporalBlend,
    /// Stable (implicit) or explicit servo integration.
    pub servo: ServoMode,
    /// Relative or absolute damping.
    pub damping: DampingMode,
    parents: Vec<Option<usize>>,
    masses: Vec<BodyMass>,
    joint_points: Vec<DVec3>,
    inertia_scratch: Vec<DMat3>,
    outboard: Vec<DMat3>,
    loads: Vec<f64>,
}

impl KdController {
    /// A controller for `character` with `gains` and multipliers from the class table.
    pub fn new(character: &Character, gains: Gains, multipliers: &ClassMultipliers) -> Self {
        let spec = character.spec();
        let classes: Vec<LimbClass> = spec.segments.iter().map(|s| limb_class(s.kind)).collect();
        let n = classes.len();
        Self {
            gains,
            multipliers: Multipliers::from_classes(&classes, multipliers),
            blend: TemporalBlend::new(n, DEFAULT_RAMP_S),
            servo: ServoMode::default(),
            damping: DampingMode::default(),
            parents: spec.segments.iter().map(|s| s.parent).collect(),
            masses: Vec::with_capacity(n),
            joint_points: Vec::with_capacity(n),
            inertia_scratch: Vec::with_capacity(n),
            outboard: Vec::with_capacity(n),
            loads: Vec::with_capacity(n),
        }
    }

    fn form(&self) -> ServoForm {
        match self.servo {
            ServoMode::Stable => ServoForm::Stable,
            ServoMode::Explicit => ServoForm::Explicit,
        }
    }

    /// Fills `self.loads`: for every body, the summed outboard inertia (trace) of the joints it
    /// takes part in (its own and its children's) over its own inertia (trace) — how much
    /// faster than nominal the joint servos' torques can turn that body on its own.
    fn update_loads(&mut self) {
        let n = self.masses.len();
        self.loads.clear();
        self.loads.resize(n, 0.0);
        for j in 1..n.min(self.outboard.len()) {
            let t = trace(&self.outboard[j]);
            self.loads[j] += t;
            if let Some(p) = self.parents[j] {
                self.loads[p] += t;
            }
        }
        for (load, body) in self.loads.iter_mut().zip(&self.masses) {
            let own = trace(&body.inertia_kg_m2);
            *load = if own > 0.0 && own.is_finite() {
                (*load / own).max(1.0)
            } else {
                1.0
            };
        }
    }

    /// The stable-form ratio of joint `j`: the larger load of its two bodies.
    fn joint_ratio(&self, j: usize) -> f32 {
        let parent = self.parents[j].unwrap_or(0);
        self.loads[j].max(self.loads[parent]) as f32
    }

    /// Reads the masses and the outboard inertia of every joint from `world` as it stands,
    /// and the load ratios from them (what [`Self::apply`] does first for the joint servos;
    /// before a run, for the stability advisor).
    pub fn refresh_loads(&mut self, world: &PhysicsWorld, character: &Character) {
        character.body_masses(world, &mut self.masses);
        self.joint_points.clear();
        self.joint_points.extend(
            character
                .bodies()
                .iter()
                .map(|h| world.rapier.bodies[*h].translation().as_dvec3()),
        );
        outboard_inertia_into(
            &self.masses,
            &self.parents,
            &self.joint_points,
            &mut self.inertia_scratch,
            &mut self.outboard,
        );
        self.update_loads();
    }

    /// Every joint's load ratio as of the last step or [`Self::refresh_loads`] (index 0, the
    /// root, has no joint: 1): how many times the nominal joint gains the lighter of its two
    /// bodies feels. Empty before either.
    pub fn joint_ratios(&self) -> impl Iterator<Item = f32> + '_ {
        (0..self.loads.len()).map(|j| if j == 0 { 1.0 } else { self.joint_ratio(j) })
    }

    /// Fills `out` with what the stability advisor needs besides the gains (multipliers, the
    /// load ratios of the last step or [`Self::refresh_loads`], the servo form) for a physics
    /// step of `h` seconds.
    pub fn stability_inputs_into(&self, h: f32, out: &mut StabilityInputs) {
        out.fill(
            &self.multipliers,
            self.parents.len(),
            self.joint_ratios(),
            self.servo,
            h,
        );
    }

    /// Every servo's stability margin at the current gains (see [`crate::stability`]).
    pub fn stability(&self, h: f32) -> Vec<ServoMargin> {
        let mut inputs = StabilityInputs::default();
        self.stability_inputs_into(h, &mut inputs);
        inputs.margins(&self.gains)
    }

    /// The outboard inertia of each joint as of the last step (world, about the joint, kg·m²).
    pub fn outboard_inertia(&self) -> &[DMat3] {
        &self.outboard
    }

    /// Computes and applies `u_K` and `u_D` for the next physics step toward `targets`
    /// (with `velocities` for relative damping), then advances the blend ramps by one step.
    pub fn apply(
        &mut self,
        world: &mut PhysicsWorld,
        character: &Character,
        targets: &Targets,
        velocities: &TargetVelocities,
    ) -> StepOutcome {
        let form = self.form();
        let relative = self.damping == DampingMode::Relative;
        let mut outcome = StepOutcome::default();
        let n = character.bodies().len().min(targets.com_m.len());

        // u_K: mass-normalised Cartesian servo on every body, root included.
        for s in 0..n {
            let (fk, fd) = self.multipliers.factors(s);
            let w = self.blend.kinematic_weight(s);
            let gains = PdGains::new(self.gains.kp * fk * w, self.gains.dp * fd * w);
            if gains.stiffness_per_s2 == 0.0 && gains.damping_per_s == 0.0 {
                continue;
            }
            let target_velocity = if relative {
                velocities.com_m_per_s.get(s).copied().unwrap_or(Vec3::ZERO)
            } else {
                Vec3::ZERO
            };
            let target = targets.com_m[s];
            if !(target.is_finite() && target_velocity.is_finite()) {
                outcome.non_finite_outputs += 1;
                continue;
            }
            let force =
                character.apply_cartesian_servo(world, s, target, target_velocity, gains, form);
            outcome.kinematic_force_n += force.length();
        }

        // u_D: joint servo scaled by the outboard inertia on every non-root joint.
        self.refresh_loads(world, character);
        let (kq, dq) = (self.gains.kq, self.gains.dq);
        let h = world.dt_s();
        if kq != 0.0 || dq != 0.0 {
            for j in 1..n.min(targets.joint_rotations.len()) {
                let (joint_gains, joint_form) = match self.servo {
                    ServoMode::Explicit => (PdGains::new(kq, dq), ServoForm::Explicit),
                    ServoMode::Stable => {
                        let ratio = self.joint_ratio(j);
                        (stable_joint_gains(kq, dq, h, ratio), ServoForm::Explicit)
                    }
                };
                let target_velocity = if relative {
                    velocities
                        .joint_angular_velocity_rad_per_s
                        .get(j)
                        .copied()
                        .unwrap_or(Vec3::ZERO)
                } else {
                    Vec3::ZERO
                };
                let target = targets.joint_rotations[j];
                if !(target.is_finite() && target_velocity.is_finite()) {
                    outcome.non_finite_outputs += 1;
                    continue;
                }
                let torque = character.apply_joint_servo(
                    world,
                    j,
                    target,
                    target_velocity,
                    &self.outboard[j],
                    joint_gains,
                    joint_form,
                );
                outcome.dynamic_torque_nm += torque.length();
            }
        }

        self.blend.advance(world.dt_s());
        outcome
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec3;
    use kdcap_physics::servo_acceleration;

    use super::*;

    #[test]
    fn stable_joint_gains_at_ratio_one_are_the_physics_stable_form() {
        let (kq, dq, h) = (450.0, 10.0, 1.0 / 480.0);
        let (e, v) = (Vec3::new(0.2, -0.1, 0.05), Vec3::new(1.0, 0.5, -2.0));
        let stable = servo_acceleration(ServoForm::Stable, PdGains::new(kq, dq), e, v, h);
        let as_explicit = servo_acceleration(
            ServoForm::Explicit,
            stable_joint_gains(kq, dq, h, 1.0),
            e,
            v,
            h,
        );
        assert!((stable - as_explicit).length() < 1e-5 * stable.length());
    }

    #[test]
    fn a_heavier_load_softens_the_step_response() {
        let (kq, dq, h) = (450.0, 10.0, 1.0 / 480.0);
        let light = stable_joint_gains(kq, dq, h, 1.0);
        let heavy = stable_joint_gains(kq, dq, h, 100.0);
        assert!(heavy.stiffness_per_s2 < light.stiffness_per_s2);
        assert!(heavy.damping_per_s < light.damping_per_s);
        // The implied per-step response on the lightest body stays below 1 (no overshoot).
        assert!(100.0 * h * heavy.damping_per_s < 1.0);
        // Ratios below 1 are treated as 1.
        assert_eq!(stable_joint_gains(kq, dq, h, 0.1), light);
    }

    #[test]
    fn legs_get_the_papers_classes() {
        assert_eq!(limb_class(SegmentKind::LeftToe), LimbClass::Foot);
        assert_eq!(limb_class(SegmentKind::RightFoot), LimbClass::Foot);
        assert_eq!(limb_class(SegmentKind::LeftShin), LimbClass::LowerLeg);
        assert_eq!(limb_class(SegmentKind::RightThigh), LimbClass::UpperLeg);
        assert_eq!(limb_class(SegmentKind::Chest), LimbClass::Other);
    }
}
