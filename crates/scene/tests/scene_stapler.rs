//! scenes/stapler.ron: the wind-up drive shakes the stapler's top; held by the stand-in's
//! hands, it moves far less than on its own.

#![expect(clippy::unwrap_used, reason = "test helpers panic on broken fixtures")]

use std::path::Path;

use kdcap_scene::{Report, RunOptions, Scene, World};

/// Runs the scene for 20 s; returns the report and the top's hinge angle range (max − min)
/// over 6–20 s (the hands hold it from 3.5 s, the drive runs from 4 s), radians.
fn run(scene: &Scene) -> (Report, f32) {
    let mut world = World::from_scene(scene, &RunOptions::default()).unwrap();
    let (mut lo, mut hi) = (f32::MAX, f32::MIN);
    let steps = (20.0 / world.dt_s()).round() as usize;
    for _ in 0..steps {
        world.step();
        if world.time_s() >= 6.0 {
            let a = world
                .objects
                .get("stapler_top")
                .unwrap()
                .hinge_angle_rad(&world.physics)
                .unwrap();
            assert!(a.is_finite());
            lo = lo.min(a);
            hi = hi.max(a);
        }
    }
    (kdcap_scene::Run::for_seconds(0.0).on(&mut world), hi - lo)
}

#[test]
fn held_the_stapler_top_moves_less_than_free() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/stapler.ron");
    let held_scene = Scene::load(&path).unwrap();
    // Free: the same stapler 3 m to the side, out of the hands' reach (the grasps are refused).
    let mut free_scene = held_scene.clone();
    for o in &mut free_scene.objects {
        o.position.x += 3.0;
    }
    let (held, held_range) = run(&held_scene);
    let (free, free_range) = run(&free_scene);
    println!(
        "hinge range held {:.2}°, free {:.2}° (ratio {:.2}); held grasps {:?}",
        held_range.to_degrees(),
        free_range.to_degrees(),
        held_range / free_range,
        held.characters[0].grasps
    );
    assert!(
        held.characters[0]
            .grasps
            .iter()
            .all(|g| g.refused_reason.is_none())
    );
    assert!(
        free.characters[0]
            .grasps
            .iter()
            .all(|g| g.refused_reason.is_some())
    );
    assert_eq!(
        held.characters[0].nan_events + free.characters[0].nan_events,
        0
    );
    assert!(
        free_range > 5_f32.to_radians(),
        "the drive barely moves the free top"
    );
    assert!(
        held_range < 0.7 * free_range,
        "held {held_range} rad against free {free_range} rad"
    );
}
