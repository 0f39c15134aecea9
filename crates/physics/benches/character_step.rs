//! One character (18 segments, the built-in stand-in skeleton) standing on the ground under
//! both servos (Cartesian on every body, joint servo on every joint, stable form, the paper's
//! default gains and per-limb multipliers): time per physics step at 1/480 s, servo
//! computation and outboard inertia included, at 4 (rapier's default), 2 and 1 solver
//! iterations. Before timing, each variant prints its accuracy after 2 s of standing.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use glam::{DMat3, Vec3};
use kdcap_physics::{
    BuildOptions, Character, CharacterOptions, PhysicsWorld, ServoForm, Targets, WorldSettings,
};
use kdcap_testkit::{
    PAPER_JOINT_GAINS, PAPER_KINEMATIC_GAINS, StandingSetup, paper_leg_multiplier,
};

struct Standing {
    world: PhysicsWorld,
    character: Character,
    targets: Targets,
    inertia: Vec<DMat3>,
}

impl Standing {
    fn new(solver_iterations: usize, joint_damping: f32, boxes: bool) -> Self {
        let standing = StandingSetup {
            world: WorldSettings {
                solver_iterations,
                ..WorldSettings::default()
            },
            build: BuildOptions {
                boxes,
                ..BuildOptions::default()
            },
            character: CharacterOptions {
                joint_damping_n_m_s_per_rad: joint_damping,
                ..CharacterOptions::default()
            },
            ..StandingSetup::default()
        }
        .build()
        .expect("stand-in skeleton builds");
        Self {
            world: standing.world,
            character: standing.character,
            targets: standing.targets,
            inertia: Vec::new(),
        }
    }

    fn step(&mut self) {
        let (kp, kq) = (PAPER_KINEMATIC_GAINS, PAPER_JOINT_GAINS);
        self.character
            .outboard_inertia(&self.world, &mut self.inertia);
        for (s, seg) in self.character.spec().segments.iter().enumerate() {
            self.character.apply_cartesian_servo(
                &mut self.world,
                s,
                self.targets.com_m[s],
                Vec3::ZERO,
                kp.scaled(paper_leg_multiplier(seg.kind)),
                ServoForm::Stable,
            );
            if seg.parent.is_some() {
                self.character.apply_joint_servo(
                    &mut self.world,
                    s,
                    self.targets.joint_rotations[s],
                    Vec3::ZERO,
                    &self.inertia[s],
                    kq,
                    ServoForm::Stable,
                );
            }
        }
        self.world.step();
    }

    /// Largest COM tracking error (m) and joint separation (m) over `steps` steps.
    fn accuracy(&mut self, steps: usize) -> (f32, f32) {
        let mut state = kdcap_physics::CharacterState::default();
        let (mut tracking, mut separation) = (0.0_f32, 0.0_f32);
        for _ in 0..steps {
            self.step();
            self.character.read_state(&self.world, &mut state);
            for (s, seg) in state.segments.iter().enumerate() {
                tracking = tracking.max(seg.com_m.distance(self.targets.com_m[s]));
            }
            separation = separation.max(self.character.max_joint_separation_m(&self.world));
        }
        (tracking, separation)
    }
}

fn standing(c: &mut Criterion) {
    let mut group = c.benchmark_group("character_step");
    let friction = CharacterOptions::default().joint_damping_n_m_s_per_rad;
    // `_capsules`: feet, toes and chest as capsules, as before their boxes (same run, for the
    // ratio).
    for (iterations, damping, boxes, suffix) in [
        (4, friction, true, ""),
        (4, 0.0, true, "_no_joint_friction"),
        (2, friction, true, ""),
        (2, friction, false, "_capsules"),
        (1, friction, true, ""),
    ] {
        let (tracking, separation) = Standing::new(iterations, damping, boxes).accuracy(960);
        println!(
            "solver iterations {iterations}{suffix}: over 2 s standing, worst COM tracking \
             error {:.2} mm, worst joint separation {:.4} mm",
            tracking * 1e3,
            separation * 1e3
        );
        let mut standing = Standing::new(iterations, damping, boxes);
        group.bench_function(
            format!("standing_both_servos_iter{iterations}{suffix}"),
            |b| {
                b.iter(|| {
                    standing.step();
                    black_box(&standing.world);
                });
            },
        );
    }
    group.finish();
}

criterion_group!(benches, standing);
criterion_main!(benches);
