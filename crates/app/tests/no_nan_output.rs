//! No NaN reaches an output: after divergence injected through rapier (a NaN body
//! position, a body flung at 1e6 m/s), the watchdog's reset leaves every number of the GUI's
//! snapshot (through `fill_world_view`, the path the renderer and headless screenshots read)
//! and of the report finite.

use std::path::{Path, PathBuf};

use glam::Vec3;
use kdcap::sim::{Snapshot, fill_world_view};
use kdcap_scene::{Run, RunOptions, Scene, World};

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn assert_no_non_finite(what: &str, text: &str) {
    assert!(
        !text.contains("NaN") && !text.contains("inf"),
        "{what} holds a non-finite number: {text}"
    );
}

#[test]
fn snapshots_and_reports_stay_finite_through_injected_divergence() {
    let scene = Scene::load(&workspace().join("scenes/default.ron")).unwrap();
    let mut world = World::from_scene(&scene, &RunOptions::default()).unwrap();
    Run::for_seconds(0.5).on(&mut world);
    let bodies = world.characters[0].character.bodies().to_vec();
    world.physics.rapier.bodies[bodies[3]].set_translation(Vec3::splat(f32::NAN), true);
    world.step();
    let mut snap = Snapshot::default();
    fill_world_view(&world, &mut snap);
    assert_no_non_finite("the snapshot after a NaN", &format!("{snap:?}"));
    // Past the first event (a divergence within 0.1 s of a reset is the same event).
    Run::for_seconds(0.5).on(&mut world);
    world.physics.rapier.bodies[bodies[5]].set_linvel(Vec3::new(1e6, 0.0, 0.0), true);
    world.step();
    fill_world_view(&world, &mut snap);
    assert_no_non_finite("the snapshot after 1e6 m/s", &format!("{snap:?}"));
    let report = Run::for_seconds(0.5).on(&mut world);
    assert_eq!(report.characters[0].watchdog_resets, 2);
    assert_no_non_finite("the report", &format!("{report:?}"));
    assert!(!report.to_json().contains("null,"), "{}", report.to_json());
}
