//! Pinned behaviour: the exact state hash after a fixed number of simulated seconds of two
//! scenes. Running twice only shows that a run repeats itself; these goldens show that it still
//! does what it did. A commit that changes behaviour on purpose updates the values here and
//! says why in its message; any other change to them is a regression.

#![expect(clippy::unwrap_used, reason = "test helpers panic on broken fixtures")]

#[expect(dead_code, reason = "these tests use only some of the shared helpers")]
mod support;

use kdcap_scene::{RunOptions, Scene, run_headless};

use support::workspace;

/// The state hash of `scene_file` (relative to the workspace) after `seconds`.
fn state_hash_after(scene_file: &str, seconds: f64) -> String {
    let scene = Scene::load(&workspace().join(scene_file)).unwrap();
    let options = RunOptions {
        seconds: Some(seconds),
        ..RunOptions::default()
    };
    run_headless(&scene, &options).unwrap().state_hash
}

#[test]
fn the_default_scene_after_two_seconds_is_pinned() {
    assert_eq!(
        state_hash_after("scenes/default.ron", 2.0),
        "ee87c3909af1114d"
    );
}

#[test]
fn the_tetherball_scene_after_two_seconds_is_pinned() {
    assert_eq!(
        state_hash_after("scenes/tetherball.ron", 2.0),
        "b3a22b9df3a4e019"
    );
}
