//! scenes/balloon.ron: the stand-in holds the balloon's string; the scripted inflation lifts
//! the character off the ground.

use std::path::Path;

use kdcap_scene::{Run, RunOptions, Scene, World};

#[test]
fn the_inflated_balloon_lifts_the_character() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/balloon.ron");
    let scene = Scene::load(&path).unwrap();
    let mut world = World::from_scene(&scene, &RunOptions::default()).unwrap();
    let standing = f64::from(world.characters[0].standing_pelvis_height_m());
    let report = Run::for_seconds(20.0).on(&mut world);
    let actor = &report.characters[0];
    println!(
        "standing pelvis {standing:.3} m, max {:.3} m; grasps {:?}; objects {:?}",
        actor.pelvis_max_height_m, actor.grasps, report.objects
    );
    assert_eq!(actor.nan_events, 0);
    assert_eq!(actor.grasps.len(), 1);
    assert_eq!(
        actor.grasps[0].refused_reason, None,
        "{:?}",
        actor.grasps[0]
    );
    assert!(
        actor.pelvis_max_height_m - standing >= 0.5,
        "lifted by only {:.3} m",
        actor.pelvis_max_height_m - standing
    );
    for o in &report.objects {
        assert!(
            o.max_height_m.is_finite() && o.max_speed_mps.is_finite(),
            "{o:?}"
        );
    }
}
