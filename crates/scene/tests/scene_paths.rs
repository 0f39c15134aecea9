//! The scene path rule on real files: asset paths are relative to the scene's folder;
//! absolute paths and `..` above it are refused with the file, the line and the field path
//! unless the run allows them; built-in stand-in scripts need no path; `--clip` replaces a
//! source but keeps the character's root modifiers.

#![expect(clippy::unwrap_used, reason = "test helpers panic on broken fixtures")]

use std::path::{Path, PathBuf};

use glam::Vec3;
use kdcap_scene::{PathRule, RunOptions, Scene, SceneError, World};
use kdcap_testkit::testdata::shared_data;

const SCRIPT: &str = "[(at: 0.0, action: Idle()), (at: 2.0, action: End)]";

/// A temporary tree: `scenes/` (where the scene goes) and `scripts/p.ron` beside it.
fn tree() -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("scenes")).unwrap();
    std::fs::create_dir(dir.path().join("scripts")).unwrap();
    std::fs::write(dir.path().join("scripts/p.ron"), SCRIPT).unwrap();
    std::fs::write(dir.path().join("scenes/inside.ron"), SCRIPT).unwrap();
    let scene = dir.path().join("scenes/s.ron");
    (dir, scene)
}

fn scene_text(second_source: &str) -> String {
    format!(
        "// two characters\n(\n    characters: [\n        (name: \"a\", source: Performance(\"inside.ron\")),\n        (\n            name: \"b\",\n            source: {second_source},\n            root: (offset_m: (1.5, 0.0, 0.0)),\n        ),\n    ],\n)\n"
    )
}

#[test]
fn a_dot_dot_escape_is_refused_with_file_line_and_field_unless_allowed() {
    let (_dir, path) = tree();
    std::fs::write(&path, scene_text("Performance(\"../scripts/p.ron\")")).unwrap();
    let err = Scene::load(&path).unwrap_err();
    let SceneError::Field { line, field, .. } = &err else {
        panic!("{err}");
    };
    assert_eq!((*line, field.as_str()), (Some(7), "characters[1].source"));
    let message = err.to_string();
    assert!(
        message.starts_with(&format!(
            "{}:7: characters[1].source: `../scripts/p.ron` leaves",
            path.display()
        )),
        "{message}"
    );
    assert!(message.contains("--allow-outside-paths"), "{message}");

    let scene = Scene::load_with(&path, PathRule::AllowOutside).unwrap();
    let mut world = World::from_scene(&scene, &RunOptions::default()).unwrap();
    for _ in 0..240 {
        world.step();
    }
    let b = world.character("b").unwrap();
    assert_eq!(b.source_name(), "p.ron");
    assert!(b.state().segments[0].com_m.is_finite());
}

#[test]
fn an_absolute_path_is_refused_unless_allowed() {
    let (dir, path) = tree();
    let absolute = dir.path().join("scripts/p.ron");
    let source = format!("Performance(\"{}\")", absolute.display());
    std::fs::write(&path, scene_text(&source)).unwrap();
    let message = Scene::load(&path).unwrap_err().to_string();
    assert!(
        message.starts_with(&format!("{}:7: characters[1].source:", path.display()))
            && message.contains("is absolute"),
        "{message}"
    );
    let scene = Scene::load_with(&path, PathRule::AllowOutside).unwrap();
    assert!(World::from_scene(&scene, &RunOptions::default()).is_ok());
}

#[test]
fn an_unknown_stand_in_is_refused_listing_the_built_in_scripts() {
    let (_dir, path) = tree();
    std::fs::write(&path, scene_text("StandIn(\"tug-of-war\")")).unwrap();
    let message = Scene::load(&path).unwrap_err().to_string();
    assert!(
        message.starts_with(&format!(
            "{}:7: characters[1].source: no built-in stand-in script `tug-of-war`",
            path.display()
        )),
        "{message}"
    );
    for name in kdcap_performer::builtin_names() {
        assert!(message.contains(name), "{message} lacks {name}");
    }
}

#[test]
fn every_scene_in_scenes_loads_under_the_path_rule() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    let mut count = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "ron") {
            Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
            count += 1;
        }
    }
    assert!(count >= 3, "{count} scenes");
}

/// The first pelvis target of a one-character scene performed by `clip`, with `root` as its
/// root modifiers.
fn first_pelvis_target(clip: &Path, root: &str) -> Vec3 {
    let text = format!("(characters: [(name: \"a\", source: StandIn(\"default\"), root: {root})])");
    let scene = Scene::parse(&text, Path::new("inline.ron"), Path::new(".")).unwrap();
    let options = RunOptions {
        clips: vec![clip.to_owned()],
        ..RunOptions::default()
    };
    let world = World::from_scene(&scene, &options).unwrap();
    let a = world.character("a").unwrap();
    assert_eq!(a.source_name(), clip.file_name().unwrap().to_str().unwrap());
    a.targets().com_m[0]
}

#[test]
fn a_clip_replaces_the_source_and_keeps_the_root_modifiers() {
    let Some(clip) = shared_data("mocap/cmu/131_01.bvh") else {
        return;
    };
    let plain = first_pelvis_target(&clip, "()");
    let turned = first_pelvis_target(&clip, "(yaw_deg: 180, offset_m: (1.0, 0.0, 2.0))");
    let expected = Vec3::new(1.0 - plain.x, plain.y, 2.0 - plain.z);
    assert!(
        turned.distance(expected) < 1e-3,
        "{turned} vs {expected} (plain {plain})"
    );
}
