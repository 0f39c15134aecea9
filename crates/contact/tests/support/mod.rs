//! A stand-in character standing under the KD servos (kinematic Cartesian servo with the
//! paper's leg multipliers, joint servo on every joint), built from `kdcap-physics` primitives
//! only (the controller crate sits above this one), with contact read-out and balance.

#![expect(dead_code, reason = "each test file uses a part of the rig")]

use glam::{Quat, Vec3};
use kdcap_contact::{Balance, BalanceEstimator, ColliderRegistry, ContactReadout, SupportSettings};
use kdcap_mocap::Pose;
use kdcap_physics::{
    Character, CharacterState, PdGains, PhysicsWorld, SegmentKind, ServoForm, Targets,
};
use kdcap_testkit::{PAPER_JOINT_GAINS, PAPER_KINEMATIC_GAINS, Standing, paper_leg_multiplier};
use rapier3d::prelude::{ColliderBuilder, ColliderHandle, RigidBodyBuilder, RigidBodyHandle};

pub struct Rig {
    pub world: PhysicsWorld,
    pub character: Character,
    pub registry: ColliderRegistry,
    pub readout: ContactReadout,
    pub estimator: BalanceEstimator,
    pub balance: Balance,
    pub state: CharacterState,
    pub skeleton: kdcap_mocap::Skeleton,
    pub targets: Targets,
    /// Kinematic weight per segment (1: the servo at full strength).
    pub kinematic_weight: Vec<f32>,
    /// Kinematic multiplier per segment (default the paper's leg table).
    pub multipliers: Vec<f32>,
    pub joint_gains: PdGains,
    pub kinematic_gains: PdGains,
    /// How far the rest targets were raised onto the floor, metres.
    lift_m: f32,
    inertia: Vec<glam::DMat3>,
}

impl Rig {
    /// The stand-in (1.75 m) in its rest pose, feet on the floor.
    pub fn standing() -> Self {
        let Standing {
            world,
            character,
            targets,
            skeleton,
            lift_m,
        } = Standing::new().expect("stand-in skeleton builds");
        let mut registry = ColliderRegistry::new(&world);
        registry.add_character(0, &character);
        let n = character.bodies().len();
        let estimator = BalanceEstimator::new(character.spec(), 0, SupportSettings::default());
        Self {
            world,
            registry,
            readout: ContactReadout::new(n),
            estimator,
            balance: Balance::default(),
            state: CharacterState::default(),
            skeleton,
            targets,
            kinematic_weight: vec![1.0; n],
            multipliers: character
                .spec()
                .segments
                .iter()
                .map(|s| paper_leg_multiplier(s.kind))
                .collect(),
            joint_gains: PAPER_JOINT_GAINS,
            kinematic_gains: PAPER_KINEMATIC_GAINS,
            lift_m,
            inertia: Vec::new(),
            character,
        }
    }

    pub fn segment(&self, kind: SegmentKind) -> usize {
        self.character.spec().find(kind).expect("segment exists")
    }

    /// Targets from `pose`, lifted like the rest pose.
    pub fn set_pose(&mut self, pose: &Pose) {
        self.targets = self.character.spec().targets(pose);
        self.targets.translate(Vec3::Y * self.lift_m);
    }

    /// Servos toward the targets (call before stepping).
    pub fn servo(&mut self) {
        self.character
            .outboard_inertia(&self.world, &mut self.inertia);
        for s in 0..self.multipliers.len() {
            let w = self.kinematic_weight[s] * self.multipliers[s];
            if w > 0.0 {
                self.character.apply_cartesian_servo(
                    &mut self.world,
                    s,
                    self.targets.com_m[s],
                    Vec3::ZERO,
                    self.kinematic_gains.scaled(w),
                    ServoForm::Stable,
                );
            }
            self.character.apply_joint_servo(
                &mut self.world,
                s,
                self.targets.joint_rotations[s],
                Vec3::ZERO,
                &self.inertia[s],
                self.joint_gains,
                ServoForm::Stable,
            );
        }
    }

    /// Steps the world and reads state, contacts and balance.
    pub fn step(&mut self) {
        self.world.step();
        self.observe();
    }

    pub fn observe(&mut self) {
        self.character.read_state(&self.world, &mut self.state);
        self.readout
            .read(&self.world, &self.registry, &self.character);
        self.estimator
            .update(&self.state, &self.readout, &mut self.balance);
    }

    /// Servo and step for `seconds`.
    pub fn run(&mut self, seconds: f32) {
        let steps = (seconds / self.world.dt_s()).round() as usize;
        for _ in 0..steps {
            self.servo();
            self.step();
        }
    }

    /// A dynamic box of `half_extents_m` and `mass_kg` at `centre_m`, registered as `name`.
    pub fn add_box(
        &mut self,
        name: &str,
        centre_m: Vec3,
        half_extents_m: Vec3,
        mass_kg: f32,
    ) -> (RigidBodyHandle, ColliderHandle) {
        let rapier = &mut self.world.rapier;
        let body = rapier.bodies.insert(
            RigidBodyBuilder::dynamic()
                .translation(centre_m)
                .can_sleep(false),
        );
        let volume = 8.0 * half_extents_m.x * half_extents_m.y * half_extents_m.z;
        let collider = rapier.colliders.insert_with_parent(
            ColliderBuilder::cuboid(half_extents_m.x, half_extents_m.y, half_extents_m.z)
                .density(mass_kg / volume)
                .friction(0.8),
            body,
            &mut rapier.bodies,
        );
        self.registry.add_object(name, collider);
        (body, collider)
    }

    /// A fixed box (a wall, a table) turned by `rotation`, registered as `name`.
    pub fn add_fixed_box(
        &mut self,
        name: &str,
        centre_m: Vec3,
        rotation: Quat,
        half_extents_m: Vec3,
    ) -> ColliderHandle {
        let rapier = &mut self.world.rapier;
        let body = rapier.bodies.insert(
            RigidBodyBuilder::fixed().pose(rapier3d::prelude::Pose::from_parts(centre_m, rotation)),
        );
        let collider = rapier.colliders.insert_with_parent(
            ColliderBuilder::cuboid(half_extents_m.x, half_extents_m.y, half_extents_m.z),
            body,
            &mut rapier.bodies,
        );
        self.registry.add_object(name, collider);
        collider
    }

    /// World centre of mass of segment `s`.
    pub fn com(&self, s: usize) -> Vec3 {
        self.world.rapier.bodies[self.character.bodies()[s]].center_of_mass()
    }
}

/// The rest pose with joint `name` turned by `rotation` (local, pre-multiplied).
pub fn pose_with(skeleton: &kdcap_mocap::Skeleton, turns: &[(&str, Quat)]) -> Pose {
    let mut pose = Pose::rest(skeleton);
    for (name, q) in turns {
        let j = skeleton
            .joints
            .iter()
            .position(|j| j.name == *name)
            .expect("joint exists");
        pose.rotations[j] = *q * pose.rotations[j];
    }
    pose
}
