//! The scaling fixture: copies of the default scene's character stand side by side, each
//! following its own copy of the performance, and none falls.

use std::path::Path;

use kdcap_bench::SceneFixture;

#[test]
fn copies_stand_side_by_side_and_keep_their_feet() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let scene = kdcap_scene::Scene::load(&root.join("scenes/default.ron")).unwrap();
    let mut f = SceneFixture::new(&scene, 3).unwrap();
    for _ in 0..480 {
        f.step();
    }
    assert_eq!(f.world.characters.len(), 3);
    let x0 = f.world.characters[0].state().segments[0].com_m.x;
    for (i, c) in f.world.characters.iter().enumerate() {
        let pelvis = c.state().segments[0].com_m;
        assert!(
            (pelvis.x - x0 - 1.5 * i as f32).abs() < 0.3,
            "{}: pelvis at {pelvis}, first at x {x0}",
            c.name
        );
        assert!(!c.has_fallen(), "{} fell", c.name);
        assert!(
            c.report().tracking_rms_m < 0.2,
            "{}: {:?}",
            c.name,
            c.report()
        );
    }
}
