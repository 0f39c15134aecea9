//! Contact read-out + balance + support polygon for one standing character, per step.
//!
//! `cargo bench -p kdcap-contact --bench contact_step`

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use kdcap_contact::{Balance, BalanceEstimator, ColliderRegistry, ContactReadout, SupportSettings};
use kdcap_physics::CharacterState;
use kdcap_testkit::Standing;

fn contact_step(c: &mut Criterion) {
    let Standing {
        mut world,
        character,
        targets,
        ..
    } = Standing::new().expect("stand-in builds");
    let mut registry = ColliderRegistry::new(&world);
    registry.add_character(0, &character);
    // A few steps at the rest pose on the floor: the feet's contacts are live.
    for _ in 0..3 {
        character.teleport(&mut world, &targets.poses, None);
        world.step();
    }
    let mut state = CharacterState::default();
    character.read_state(&world, &mut state);
    let mut readout = ContactReadout::new(character.bodies().len());
    let mut estimator = BalanceEstimator::new(character.spec(), 0, SupportSettings::default());
    let mut balance = Balance::default();
    readout.read(&world, &registry, &character);
    let points = readout.points().count();
    assert!(points >= 4, "only {points} contact points");
    c.bench_function(
        "contact readout + balance + support polygon (1 character)",
        |b| {
            b.iter(|| {
                readout.read(black_box(&world), &registry, &character);
                estimator.update(&state, &readout, &mut balance);
                black_box(balance.margin_m)
            });
        },
    );
    // Baseline: the state read-out every controller already does per step.
    c.bench_function("baseline: character state read-out (1 character)", |b| {
        b.iter(|| {
            character.read_state(black_box(&world), &mut state);
            black_box(state.segments.len())
        });
    });
}

criterion_group!(benches, contact_step);
criterion_main!(benches);
