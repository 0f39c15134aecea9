//! The physics world: rapier's pipeline with a ground plane, gravity and a fixed step.

use glam::Vec3;
use rapier3d::prelude::{ColliderBuilder, ColliderHandle, RigidBodyBuilder, RigidBodyHandle};

/// Settings of a [`PhysicsWorld`].
#[derive(Debug, Clone, PartialEq)]
pub struct WorldSettings {
    /// Fixed physics step, seconds (default 1/480 s).
    pub dt_s: f32,
    /// Gravity, m/s² (default 9.81 down −Y).
    pub gravity_m_per_s2: Vec3,
    /// rapier solver iterations per step (default 4, rapier's default).
    pub solver_iterations: usize,
    /// The ground plane y = 0 with this friction coefficient; `None` for no ground.
    pub ground_friction: Option<f32>,
}

impl Default for WorldSettings {
    fn default() -> Self {
        Self {
            dt_s: 1.0 / 480.0,
            gravity_m_per_s2: Vec3::new(0.0, -9.81, 0.0),
            solver_iterations: 2,
            ground_friction: Some(1.0),
        }
    }
}

/// Half the thickness of the ground box, metres (its top face is y = 0).
const GROUND_HALF_THICKNESS_M: f32 = 0.5;
/// Half the width of the ground box, metres.
const GROUND_HALF_WIDTH_M: f32 = 500.0;

/// rapier's world (bodies, colliders, joints, pipeline) stepped at a fixed dt.
///
/// Forces and torques added to bodies act for the next [`PhysicsWorld::step`] only: the step
/// clears every body's user forces afterwards (rapier itself would keep them).
/// Same inputs in the same order give the same state bit for bit ([`PhysicsWorld::state_hash`]).
pub struct PhysicsWorld {
    /// The rapier world; add scene objects here.
    pub rapier: rapier3d::prelude::PhysicsWorld,
    ground: Option<(RigidBodyHandle, ColliderHandle)>,
    steps: u64,
}

impl std::fmt::Debug for PhysicsWorld {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PhysicsWorld")
            .field("bodies", &self.rapier.bodies.len())
            .field("dt_s", &self.dt_s())
            .field("steps", &self.steps)
            .finish_non_exhaustive()
    }
}

impl PhysicsWorld {
    /// A world with `settings`.
    pub fn new(settings: &WorldSettings) -> Self {
        let mut rapier = rapier3d::prelude::PhysicsWorld::new();
        rapier.gravity = settings.gravity_m_per_s2;
        rapier.integration_parameters.dt = settings.dt_s;
        rapier.integration_parameters.num_solver_iterations = settings.solver_iterations.max(1);
        let ground = settings.ground_friction.map(|friction| {
            let body = rapier
                .bodies
                .insert(RigidBodyBuilder::fixed().translation(Vec3::new(
                    0.0,
                    -GROUND_HALF_THICKNESS_M,
                    0.0,
                )));
            let collider = rapier.colliders.insert_with_parent(
                ColliderBuilder::cuboid(
                    GROUND_HALF_WIDTH_M,
                    GROUND_HALF_THICKNESS_M,
                    GROUND_HALF_WIDTH_M,
                )
                .friction(friction),
                body,
                &mut rapier.bodies,
            );
            (body, collider)
        });
        Self {
            rapier,
            ground,
            steps: 0,
        }
    }

    /// The fixed step, seconds.
    pub fn dt_s(&self) -> f32 {
        self.rapier.integration_parameters.dt
    }

    /// Steps taken so far.
    pub fn step_count(&self) -> u64 {
        self.steps
    }

    /// Simulated time, seconds.
    pub fn time_s(&self) -> f64 {
        self.steps as f64 * f64::from(self.dt_s())
    }

    /// The ground's body and collider, if the world has a ground.
    pub fn ground(&self) -> Option<(RigidBodyHandle, ColliderHandle)> {
        self.ground
    }

    /// Advances one fixed step, then clears all user forces and torques.
    #[tracing::instrument(level = "trace", skip_all)]
    pub fn step(&mut self) {
        self.rapier.step();
        for (_, body) in self.rapier.bodies.iter_mut() {
            body.reset_forces(false);
            body.reset_torques(false);
        }
        self.steps += 1;
    }

    /// A hash of the bit patterns of every body's position, rotation and velocities, in body
    /// order: equal hashes mean (practically) identical states.
    pub fn state_hash(&self) -> u64 {
        let mut hash = Fnv1a::default();
        for (_, body) in self.rapier.bodies.iter() {
            let pose = body.position();
            for v in [pose.translation, body.linvel(), body.angvel()] {
                hash.write_floats(&v.to_array());
            }
            hash.write_floats(&pose.rotation.to_array());
        }
        hash.finish()
    }
}

/// 64-bit FNV-1a over f32 bit patterns.
struct Fnv1a(u64);

impl Default for Fnv1a {
    fn default() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }
}

impl Fnv1a {
    fn write_floats(&mut self, values: &[f32]) {
        for v in values {
            for byte in v.to_bits().to_le_bytes() {
                self.0 ^= u64::from(byte);
                self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
            }
        }
    }

    fn finish(&self) -> u64 {
        self.0
    }
}
