//! The benchmark fixtures: one character standing at rest targets, and scene worlds with any
//! number of performance-driven characters.

use glam::Vec3;
use kdcap_kd::{ClassMultipliers, Gains, KdController, StepOutcome};
use kdcap_physics::{
    Character, CharacterOptions, CharacterState, PhysicsWorld, TargetVelocities, Targets,
};
use kdcap_scene::{RunOptions, Scene, World};
use kdcap_testkit::{Standing, StandingSetup};

use crate::BenchError;

/// Steps a fixture takes before it is handed out, so contacts are established (0.5 s).
const SETTLE_STEPS: usize = 240;

/// Distance between neighbouring characters of a [`SceneFixture`], metres.
const CHARACTER_SPACING_M: f32 = 1.5;

/// Physics steps per mocap frame at `dt_s` (4 at 120 Hz and 1/480 s).
pub fn substeps_per_frame(dt_s: f64) -> usize {
    ((1.0 / crate::MOCAP_RATE_HZ) / dt_s).round().max(1.0) as usize
}

/// One character (the stand-in skeleton, 18 segments, 1.75 m, 70 kg) standing on the ground
/// under the KD controller with default gains and multipliers, its targets the rest pose.
pub struct StandingCharacter {
    /// The physics world (ground and the character).
    pub world: PhysicsWorld,
    character: Character,
    controller: KdController,
    targets: Targets,
    velocities: TargetVelocities,
    state: CharacterState,
}

impl StandingCharacter {
    /// Builds the character standing at x = `x_m` and lets it settle for half a second.
    pub fn new(x_m: f32) -> Result<Self, BenchError> {
        let Standing {
            world,
            character,
            targets,
            ..
        } = StandingSetup {
            character: CharacterOptions {
                joint_damping_in_solver: false,
                ..CharacterOptions::default()
            },
            offset_m: Vec3::X * x_m,
            ..StandingSetup::default()
        }
        .build()
        .map_err(|e| BenchError::Build(e.to_string()))?;
        let controller =
            KdController::new(&character, Gains::default(), &ClassMultipliers::default());
        let velocities = TargetVelocities::zero(targets.com_m.len());
        let mut standing = Self {
            world,
            character,
            controller,
            targets,
            velocities,
            state: CharacterState::default(),
        };
        for _ in 0..SETTLE_STEPS {
            standing.full_step();
        }
        Ok(standing)
    }

    /// The controller step: state read-out, then `u_K` on every body and `u_D` on every joint
    /// (outboard inertia included); the forces wait for the next physics step.
    pub fn controller_step(&mut self) -> StepOutcome {
        self.character.read_state(&self.world, &mut self.state);
        self.controller.apply(
            &mut self.world,
            &self.character,
            &self.targets,
            &self.velocities,
        )
    }

    /// Clears the forces a [`StandingCharacter::controller_step`] applied, for timing the
    /// controller alone without forces piling up.
    pub fn clear_forces(&mut self) {
        for h in self.character.bodies() {
            self.world.rapier.bodies[*h].reset_forces(false);
            self.world.rapier.bodies[*h].reset_torques(false);
        }
    }

    /// One physics step of the world (dt 1/480 s): the character's joint friction, then
    /// rapier's step.
    pub fn physics_step(&mut self) {
        self.character.apply_joint_damping(&mut self.world);
        self.world.step();
    }

    /// Controller, then physics.
    pub fn full_step(&mut self) {
        self.controller_step();
        self.physics_step();
    }

    /// The character.
    pub fn character(&self) -> &Character {
        &self.character
    }

    /// The character's pelvis height, metres (a check that it still stands).
    pub fn pelvis_height_m(&mut self) -> f32 {
        self.character.read_state(&self.world, &mut self.state);
        self.state.segments.first().map_or(0.0, |s| s.com_m.y)
    }
}

/// A scene world whose first character is copied `n` times, side by side 1.5 m apart, each
/// driven by its own instance of that character's source.
pub struct SceneFixture {
    /// The simulation.
    pub world: World,
}

impl SceneFixture {
    /// Builds `scene` with `characters` copies of its first character, each placed beside the
    /// last by its root offset, and settles it for half a second.
    pub fn new(scene: &Scene, characters: usize) -> Result<Self, BenchError> {
        let template = scene.characters.first().ok_or(BenchError::EmptyScene)?;
        let mut scene = scene.clone();
        scene.characters = (0..characters.max(1))
            .map(|i| {
                let mut c = template.clone();
                c.name = format!("{}{i}", template.name);
                c.root.offset_m += Vec3::X * CHARACTER_SPACING_M * i as f32;
                c
            })
            .collect();
        let world = World::from_scene(&scene, &RunOptions::default())
            .map_err(|e| BenchError::Build(e.to_string()))?;
        let mut fixture = Self { world };
        for _ in 0..SETTLE_STEPS {
            fixture.step();
        }
        Ok(fixture)
    }

    /// One step of the whole simulation: sources, target conditioning, KD controller, physics,
    /// metrics.
    pub fn step(&mut self) {
        self.world.step();
    }

    /// One 120 Hz mocap frame: all its physics substeps.
    pub fn frame(&mut self) {
        for _ in 0..substeps_per_frame(self.world.dt_s()) {
            self.step();
        }
    }
}
