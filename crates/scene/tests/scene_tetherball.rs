//! scenes/tetherball.ron: the ball hangs still until the stand-in swings at it, then flies.

use std::path::Path;

use kdcap_scene::{CommandList, Report, Run, RunOptions, Scene, World};

fn assert_finite(report: &Report) {
    for c in &report.characters {
        assert_eq!(c.nan_events, 0, "{}: non-finite values met", c.name);
        assert!(c.tracking_rms_m.is_finite() && c.max_body_speed_mps.is_finite());
    }
    for o in &report.objects {
        assert!(
            o.max_speed_mps.is_finite()
                && o.max_height_m.is_finite()
                && o.displacement_m.is_finite(),
            "{o:?}"
        );
    }
}

#[test]
fn the_swing_sends_the_ball_flying() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/tetherball.ron");
    let scene = Scene::load(&path).unwrap();
    let mut world = World::from_scene(&scene, &RunOptions::default()).unwrap();
    let none = CommandList::default();
    // The first swing starts at 2 s: until then the ball hangs against the pole.
    let before = Run::for_seconds(1.9).commands(&none).on(&mut world);
    let ball = |r: &Report| r.objects.iter().find(|o| o.name == "ball").unwrap().clone();
    let still = ball(&before);
    println!("before the swing: {still:?}");
    assert!(
        still.max_speed_mps < 0.3,
        "the ball moved before the swing: {still:?}"
    );
    let after = Run::for_seconds(18.1).commands(&none).on(&mut world);
    let hit = ball(&after);
    println!("after the swings: {hit:?}");
    assert_finite(&after);
    assert!(
        hit.max_speed_mps > 1.0,
        "the ball was not sent flying: {hit:?}"
    );
    // The rope holds it: never farther from the pole top than the rope's length.
    let (p, _) = world.objects.get("ball").unwrap().pose(&world.physics);
    let top = glam::Vec3::new(0.0, 2.8, 0.75);
    assert!(
        p.distance(top) <= 1.35 + 0.01,
        "ball at {p}, {} m from the top",
        p.distance(top)
    );
    assert!(!after.characters[0].fell);
}
