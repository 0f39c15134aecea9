//! Shared helpers of the scene crate's integration tests.

use std::path::{Path, PathBuf};

use kdcap_scene::{RunOptions, Scene, World};

/// The workspace root (scene paths such as `assets/…` resolve against it).
pub fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// One character, "actor", on the default stand-in performance, with default options.
pub fn actor_world() -> World {
    let scene = Scene::parse(
        r#"(characters: [(name: "actor", source: Performance("assets/performances/default.ron"))])"#,
        Path::new("inline.ron"),
        &workspace(),
    )
    .expect("the one-actor scene parses");
    World::from_scene(&scene, &RunOptions::default()).expect("the one-actor scene builds")
}
