//! `World::rebuild_character`: a character of a running world rebuilt on another source's
//! skeleton keeps its place in the scene, its grasps and the other character untouched; a
//! source with no pose yet changes nothing.

#![expect(clippy::unwrap_used, reason = "test helpers panic on broken fixtures")]

use std::path::Path;

use kdcap_contact::ColliderOwner;
use kdcap_mocap::{LiveSource, SampleBuffer, Skeleton};
use kdcap_physics::Side;
use kdcap_scene::{OpenedSource, Rebuilt, RunOptions, Scene, SourceSpec, World, open_source};
use kdcap_testkit::testdata::shared_data;

fn tug_of_war() -> (Scene, World) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/tug_of_war.ron");
    let scene = Scene::load(&path).unwrap();
    let world = World::from_scene(&scene, &RunOptions::default()).unwrap();
    (scene, world)
}

#[test]
fn a_character_rebuilt_mid_run_on_a_cmu_skeleton_keeps_its_grasps_and_runs_on() {
    let Some(clip) = shared_data("mocap/cmu/131_02.bvh") else {
        return;
    };
    let (scene, mut world) = tug_of_war();
    // Past the scripted grasps (4 s, 5 s): both hold the bar with both hands.
    run(&mut world, 5.5);
    for c in &world.characters {
        assert!(
            c.contacts.grasps.holding(Side::Left).is_some(),
            "{}",
            c.name
        );
    }
    let blue_bodies = world.characters[1].character.bodies().to_vec();
    let old_red = world.characters[0].character.bodies().to_vec();
    let bodies_before = world.physics.rapier.bodies.len();
    let opened = open_source(&SourceSpec::Clip(clip), None).unwrap();
    let done = world
        .rebuild_character(0, &scene.characters[0], &RunOptions::default(), opened)
        .unwrap();
    assert!(matches!(done, Rebuilt::Done), "{done:?}");
    let red = &world.characters[0];
    assert_eq!(red.name, "red");
    assert_eq!(red.source_skeleton().joint_count(), 31);
    let new_red = red.character.bodies().len();
    assert_eq!(
        world.physics.rapier.bodies.len(),
        bodies_before - old_red.len() + new_red
    );
    assert!(
        old_red
            .iter()
            .all(|b| world.physics.rapier.bodies.get(*b).is_none())
    );
    for (segment, collider) in red.character.colliders().iter().enumerate() {
        assert_eq!(
            world.registry.owner(*collider),
            ColliderOwner::Segment {
                character: 0,
                segment
            }
        );
    }
    // Red's hands took the bar up again (each attempt is in its records, held or refused).
    let records = red.contacts.grasps.records();
    assert_eq!(records.len(), 2, "{records:?}");
    assert!(records.iter().all(|r| r.object == "bar" && r.start_s > 5.0));
    // Blue is the same body and still holds the bar.
    assert_eq!(world.characters[1].character.bodies(), &blue_bodies[..]);
    assert!(
        world.characters[1]
            .contacts
            .grasps
            .holding(Side::Right)
            .is_some()
    );
    run(&mut world, 1.0);
    let report = world.characters[0].report();
    assert_eq!(report.joints, 31);
    assert_eq!(report.nan_events, 0);
    assert!(
        world
            .characters
            .iter()
            .all(|c| c.state().segments.iter().all(|s| s.com_m.is_finite()))
    );
}

#[test]
fn a_source_without_a_pose_yet_changes_nothing() {
    let (scene, mut world) = tug_of_war();
    run(&mut world, 0.1);
    let hash = world.state_hash();
    // A live stream that has not started.
    let skeleton = world.characters[1].source_skeleton().clone();
    let opened = OpenedSource {
        source: Box::new(Silent(skeleton)),
        metres_per_unit: 1.0,
        duration_s: 0.0,
        reference_frames_skipped: 0,
    };
    let pending = world
        .rebuild_character(1, &scene.characters[1], &RunOptions::default(), opened)
        .unwrap();
    assert!(matches!(pending, Rebuilt::NoPoseYet(_)), "{pending:?}");
    assert_eq!(world.state_hash(), hash);
    assert_eq!(world.characters[1].source_skeleton().joint_count(), 21);
}

/// A source that never gives a sample.
struct Silent(Skeleton);

impl LiveSource for Silent {
    fn name(&self) -> &'static str {
        "silent"
    }

    fn skeleton(&self) -> &Skeleton {
        &self.0
    }

    fn poll(&mut self, _now_s: f64, _out: &mut SampleBuffer) {}
}

/// Steps `world` for `seconds`.
fn run(world: &mut World, seconds: f64) {
    for _ in 0..(seconds / world.dt_s()).round() as u64 {
        world.step();
    }
}
