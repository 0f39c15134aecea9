//! The KD controller's cost for one character (18 segments, the stand-in skeleton, default
//! gains and multipliers, standing): the controller step alone (state read-out, outboard
//! inertia, `u_K` on every body, `u_D` on every joint), the full step (controller + rapier), and
//! the headless realtime factor of the default scene at dt = 1/480 s.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use kdcap_kd::{ClassMultipliers, Gains, KdController};
use kdcap_physics::{Character, CharacterState, PhysicsWorld, TargetVelocities, Targets};
use kdcap_scene::{Run, RunOptions, Scene, World};

struct Standing {
    world: PhysicsWorld,
    character: Character,
    controller: KdController,
    targets: Targets,
    velocities: TargetVelocities,
    state: CharacterState,
}

fn standing() -> Standing {
    let kdcap_testkit::Standing {
        world,
        character,
        targets,
        ..
    } = kdcap_testkit::Standing::new().expect("the stand-in skeleton builds");
    let controller = KdController::new(&character, Gains::default(), &ClassMultipliers::default());
    let velocities = TargetVelocities::zero(targets.com_m.len());
    let mut s = Standing {
        world,
        character,
        controller,
        targets,
        velocities,
        state: CharacterState::default(),
    };
    // Settle for half a second so contacts are established.
    for _ in 0..240 {
        full_step(&mut s);
    }
    s
}

fn controller_step(s: &mut Standing) {
    s.character.read_state(&s.world, &mut s.state);
    let outcome = s
        .controller
        .apply(&mut s.world, &s.character, &s.targets, &s.velocities);
    black_box((outcome, &s.state));
}

fn full_step(s: &mut Standing) {
    controller_step(s);
    s.world.step();
}

fn benches(c: &mut Criterion) {
    let mut s = standing();
    c.bench_function(
        "kd controller step (read-out + u_K + u_D), 18 segments",
        |b| {
            b.iter(|| {
                controller_step(&mut s);
                // The step would clear the forces; clear them here so they do not pile up.
                for h in s.character.bodies() {
                    s.world.rapier.bodies[*h].reset_forces(false);
                    s.world.rapier.bodies[*h].reset_torques(false);
                }
            });
        },
    );
    let mut s = standing();
    c.bench_function(
        "kd full step (controller + rapier), 18 segments, dt 1/480",
        |b| {
            b.iter(|| full_step(&mut s));
        },
    );

    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let scene = Scene::load(&root.join("scenes/default.ron")).expect("scenes/default.ron loads");
    let mut group = c.benchmark_group("headless");
    group.sample_size(10);
    group.bench_function("default scene, 1 s simulated at dt 1/480", |b| {
        b.iter_batched(
            || World::from_scene(&scene, &RunOptions::default()).expect("the scene builds"),
            |mut world| black_box(Run::for_seconds(1.0).on(&mut world).state_hash),
            criterion::BatchSize::LargeInput,
        );
    });
    group.finish();
}

criterion_group!(kd, benches);
criterion_main!(kd);
