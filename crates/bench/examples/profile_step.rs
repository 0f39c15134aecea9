//! The hot path as a small binary, for instruction-level profiling with
//! `valgrind --tool=callgrind` (instruction counts stay stable on a loaded machine, unlike
//! times), and the accuracy-versus-cost table behind the rapier solver settings.
//!
//! ```text
//! cargo build --release -p kdcap-bench --example profile_step
//! valgrind --tool=callgrind --toggle-collect='*run_steps*' \
//!     target/release/examples/profile_step [standing|controller|scene] [STEPS]
//! target/release/examples/profile_step accuracy
//! target/release/examples/profile_step impact
//! ```
//!
//! `standing`: [`StandingCharacter::full_step`] (controller + rapier step); `controller`: the
//! controller step alone; `scene`: the default scene's whole step. Settling happens outside
//! `run_steps`, so `--toggle-collect` counts the steady state only. Env
//! `KDCAP_SOLVER_ITERATIONS`, `KDCAP_STABILIZATION_ITERATIONS` and `KDCAP_WARMSTART_JOINTS`
//! (0 or 1) override rapier's settings (after settling). `accuracy`: the solver settings'
//! accuracy table; `impact`: how deep a thrown ball sinks into a capsule per contact
//! prediction distance.

use std::hint::black_box;
use std::path::Path;

use glam::Vec3;
use kdcap_bench::{SceneFixture, StandingCharacter};
use kdcap_physics::rapier3d::prelude::{ColliderBuilder, RigidBodyBuilder};

type Error = Box<dyn std::error::Error>;

#[inline(never)]
fn run_steps(
    mode: &str,
    steps: usize,
    standing: &mut StandingCharacter,
    scene: Option<&mut SceneFixture>,
) {
    match (mode, scene) {
        ("controller", _) => {
            for _ in 0..steps {
                black_box(standing.controller_step());
                standing.clear_forces();
            }
        }
        ("scene", Some(f)) => {
            for _ in 0..steps {
                f.step();
            }
        }
        _ => {
            for _ in 0..steps {
                standing.full_step();
            }
        }
    }
}

fn env_usize(name: &str) -> Option<usize> {
    std::env::var(name).ok().and_then(|v| v.parse().ok())
}

/// rapier's solver settings the profile and the accuracy table vary.
#[derive(Debug, Clone, Copy)]
struct Solver {
    iterations: usize,
    stabilization: usize,
    warmstart_joints: bool,
}

impl Solver {
    /// `defaults` overridden by env `KDCAP_SOLVER_ITERATIONS`, `KDCAP_STABILIZATION_ITERATIONS`
    /// and `KDCAP_WARMSTART_JOINTS` (0 or 1).
    fn from_env(defaults: &kdcap_physics::rapier3d::prelude::IntegrationParameters) -> Self {
        Self {
            iterations: env_usize("KDCAP_SOLVER_ITERATIONS")
                .unwrap_or(defaults.num_solver_iterations),
            stabilization: env_usize("KDCAP_STABILIZATION_ITERATIONS")
                .unwrap_or(defaults.num_internal_stabilization_iterations),
            warmstart_joints: env_usize("KDCAP_WARMSTART_JOINTS")
                .map_or(defaults.warmstart_joints, |v| v != 0),
        }
    }

    fn apply(self, world: &mut kdcap_physics::PhysicsWorld) {
        let p = &mut world.rapier.integration_parameters;
        p.num_solver_iterations = self.iterations;
        p.num_internal_stabilization_iterations = self.stabilization;
        p.warmstart_joints = self.warmstart_joints;
    }
}

fn main() -> Result<(), Error> {
    let mut args = std::env::args().skip(1);
    let mode = args.next().unwrap_or_else(|| "standing".to_owned());
    if mode == "accuracy" {
        return accuracy();
    }
    if mode == "impact" {
        impacts();
        return Ok(());
    }
    let steps: usize = args.next().map_or(Ok(480), |s| s.parse())?;
    let mut standing = StandingCharacter::new(0.0)?;
    let solver = Solver::from_env(&standing.world.rapier.integration_parameters);
    solver.apply(&mut standing.world);
    let mut scene = if mode == "scene" {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        let scene = kdcap_scene::Scene::load(&root.join("scenes/default.ron"))?;
        let mut fixture = SceneFixture::new(&scene, 1)?;
        solver.apply(&mut fixture.world.physics);
        Some(fixture)
    } else {
        None
    };
    run_steps(&mode, steps, &mut standing, scene.as_mut());
    println!(
        "{mode}: {steps} steps ({solver:?}), pelvis at {:.4} m",
        standing.pelvis_height_m()
    );
    Ok(())
}

/// One second of the standing character, pushed forward on the chest (250 N for 0.2 s),
/// under the KD controller or as a ragdoll (joint friction only): every body's COM per step
/// and the worst joint separation.
fn pushed(solver: Solver, ragdoll: bool) -> Result<(Vec<Vec3>, f32), Error> {
    let mut s = StandingCharacter::new(0.0)?;
    solver.apply(&mut s.world);
    let character = s.character().clone();
    let chest = character.bodies()[2];
    let mut coms = Vec::new();
    let mut worst = 0.0_f32;
    for step in 0..480 {
        if !ragdoll {
            s.controller_step();
        }
        if step < 96 {
            s.world.rapier.bodies[chest].add_force(Vec3::Z * 250.0, true);
        }
        s.physics_step();
        worst = worst.max(character.max_joint_separation_m(&s.world));
        coms.extend(
            character
                .bodies()
                .iter()
                .map(|h| s.world.rapier.bodies[*h].center_of_mass()),
        );
    }
    Ok((coms, worst))
}

/// The accuracy of rapier's solver settings against a 32-iteration reference.
fn accuracy() -> Result<(), Error> {
    for ragdoll in [false, true] {
        let what = if ragdoll {
            "ragdoll falling"
        } else {
            "KD-controlled, pushed"
        };
        println!(
            "{what}: iterations, stabilization, joint warm start | worst joint separation mm | max / rms COM deviation from 32 iterations mm"
        );
        let reference_solver = Solver {
            iterations: 32,
            stabilization: 1,
            warmstart_joints: false,
        };
        let (reference, _) = pushed(reference_solver, ragdoll)?;
        for (iterations, stabilization, warmstart_joints) in [
            (1, 1, false),
            (2, 0, false),
            (2, 1, false),
            (2, 1, true),
            (3, 1, false),
            (4, 0, false),
            (4, 1, false),
            (8, 1, false),
        ] {
            let solver = Solver {
                iterations,
                stabilization,
                warmstart_joints,
            };
            let (coms, separation) = pushed(solver, ragdoll)?;
            let d: Vec<f32> = coms
                .iter()
                .zip(&reference)
                .map(|(a, b)| a.distance(*b))
                .collect();
            let max = d.iter().copied().fold(0.0, f32::max);
            let rms = (d.iter().map(|x| x * x).sum::<f32>() / d.len() as f32).sqrt();
            let warm = if warmstart_joints { "warm" } else { "cold" };
            println!(
                "{iterations} {stabilization} {warm} | {:.3} | {:.2} / {:.2}",
                separation * 1e3,
                max * 1e3,
                rms * 1e3
            );
        }
    }
    Ok(())
}

/// A 0.5 kg ball (radius 5 cm) thrown at a free 1.5 kg capsule (a forearm: radius 4 cm), no
/// gravity, for 1 s: the deepest penetration and the capsule's final speed, per contact
/// prediction distance (`WorldSettings::prediction_distance_m`) and throw speed.
fn impacts() {
    println!(
        "prediction distance mm, ball speed m/s | deepest penetration mm | capsule speed after m/s"
    );
    for speed_m_per_s in [2.0, 5.0, 8.0, 12.0] {
        for prediction_distance_m in [0.02, 0.01] {
            let mut world = kdcap_physics::PhysicsWorld::new(&kdcap_physics::WorldSettings {
                prediction_distance_m,
                gravity_m_per_s2: Vec3::ZERO,
                ground_friction: None,
                ..kdcap_physics::WorldSettings::default()
            });
            let (arm_radius, ball_radius) = (0.04, 0.05);
            let r = &mut world.rapier;
            let arm = r.bodies.insert(RigidBodyBuilder::dynamic());
            r.colliders.insert_with_parent(
                ColliderBuilder::capsule_x(0.13, arm_radius).mass(1.5),
                arm,
                &mut r.bodies,
            );
            let ball = r.bodies.insert(
                RigidBodyBuilder::dynamic()
                    .translation(Vec3::new(0.0, 0.5, 0.0))
                    .linvel(Vec3::new(0.0, -speed_m_per_s, 0.0)),
            );
            r.colliders.insert_with_parent(
                ColliderBuilder::ball(ball_radius).mass(0.5),
                ball,
                &mut r.bodies,
            );
            let mut deepest = 0.0_f32;
            for _ in 0..480 {
                world.step();
                let b = &world.rapier.bodies;
                let gap =
                    b[ball].translation().y - b[arm].translation().y - arm_radius - ball_radius;
                deepest = deepest.max(-gap);
            }
            println!(
                "{:.0} {speed_m_per_s:.0} | {:.2} | {:.3}",
                prediction_distance_m * 1e3,
                deepest * 1e3,
                world.rapier.bodies[arm].linvel().length()
            );
        }
    }
}
