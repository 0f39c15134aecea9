//! Every number of a scene file, a command file and the run options is checked against its
//! physical range (`kdcap_scene::limits`) before it reaches rapier, names are printable, and a
//! command file may name an object one of its own commands added.

#![expect(clippy::unwrap_used, reason = "test helpers panic on broken fixtures")]

#[expect(dead_code, reason = "these tests use only some of the shared helpers")]
mod support;

use std::path::Path;

use kdcap_scene::{CommandList, RunOptions, Scene, SceneError, World};

use support::workspace;

/// A scene with one stand-in character (`character` appended to its fields) and `objects`.
fn scene_text(character: &str, objects: &str) -> String {
    format!(
        r#"(characters: [(name: "actor", source: StandIn("default"){character})],
           objects: [{objects}])"#
    )
}

fn parse(text: &str) -> Result<Scene, SceneError> {
    Scene::parse(text, Path::new("inline.ron"), &workspace())
}

/// The field and the reason of a value the scene refuses.
fn refused(text: &str) -> (String, String) {
    match parse(text) {
        Err(SceneError::Invalid { field, reason, .. }) => (field, reason),
        other => panic!("{text}: expected a refused value, got {other:?}"),
    }
}

#[test]
fn out_of_range_scene_values_name_their_field_and_range() {
    let cases = [
        // Panicked inside parry's EPA (exit 101) before the limits.
        (
            scene_text(
                "",
                r#"(name: "b", shape: Box(half_extents_m: (1e20, 1, 1)))"#,
            ),
            "objects[0].shape.half_extents_m",
            "x: 1e20 is outside [0.001, 1000] m",
        ),
        (
            scene_text("", r#"(name: "s", shape: Sphere(radius_m: 0.0001))"#),
            "objects[0].shape.radius_m",
            "1e-4 is outside [0.001, 1000] m",
        ),
        (
            scene_text(
                "",
                r#"(name: "b", shape: Sphere(radius_m: 0.1), position: (0, 1e38, 0))"#,
            ),
            "objects[0].position",
            "y: 1e38 is outside [-10000, 10000] m",
        ),
        (
            scene_text(
                "",
                r#"(name: "b", shape: Sphere(radius_m: 0.1), velocity_m_per_s: (1e20, 0, 0))"#,
            ),
            "objects[0].velocity_m_per_s",
            "x: 1e20 is outside [-1000, 1000] m/s",
        ),
        (
            scene_text(
                "",
                r#"(name: "b", shape: Sphere(radius_m: 0.1), body: Dynamic(mass_kg: 1e30))"#,
            ),
            "objects[0].body.mass_kg",
            "1e30 is outside [0.001, 1000000] kg",
        ),
        (
            scene_text(", scale: 1e6", ""),
            "characters[0].scale",
            "1e6 is outside [0.05, 20]",
        ),
        (
            r#"(physics_dt_s: 1e-9, characters: [(name: "a", source: StandIn("default"))])"#
                .to_owned(),
            "physics_dt_s",
            "1e-9 is outside [0.0001, 0.02] s",
        ),
        (
            r#"(characters: [(name: "a", source: Udp(port: 0, skeleton: "x.bvh"))])"#.to_owned(),
            "characters[0].source.port",
            "0 is not a port to listen on (use 1 to 65535)",
        ),
    ];
    for (text, field, reason) in cases {
        assert_eq!(
            refused(&text),
            (field.to_owned(), reason.to_owned()),
            "{text}"
        );
    }
    // The values inside the ranges are fine.
    assert!(parse(&scene_text(", scale: 1.8", r#"(name: "b", shape: Box(half_extents_m: (0.5, 0.5, 0.5)), position: (0, 1, 0), velocity_m_per_s: (20, 0, 0))"#)).is_ok());
}

#[test]
fn names_with_control_or_bidi_characters_are_refused() {
    for (name, code) in [("evil\u{202E}txt", "U+202E"), ("a\u{0}b", "U+0000")] {
        let character = format!(r#"(characters: [(name: "{name}", source: StandIn("default"))])"#);
        let (field, reason) = refused(&character);
        assert_eq!(field, "characters[0].name");
        assert!(reason.contains(code), "{reason}");
        let object = scene_text(
            "",
            &format!(r#"(name: "{name}", shape: Sphere(radius_m: 0.1))"#),
        );
        let (field, reason) = refused(&object);
        assert_eq!(field, "objects[0].name");
        assert!(reason.contains(code), "{reason}");
    }
}

#[test]
fn run_options_out_of_range_name_the_flag() {
    let scene = parse(&scene_text("", "")).unwrap();
    for (options, expected) in [
        (
            RunOptions {
                seconds: Some(1e7),
                ..RunOptions::default()
            },
            "--seconds: 1e7 is outside (0, 86400] s",
        ),
        (
            RunOptions {
                dt_s: Some(1e-9),
                ..RunOptions::default()
            },
            "--dt: 1e-9 is outside [0.0001, 0.02] s",
        ),
    ] {
        assert_eq!(options.validate().unwrap_err().to_string(), expected);
        let err = World::from_scene(&scene, &options).unwrap_err();
        assert_eq!(err.to_string(), expected);
    }
}

fn world_with_a_ball() -> World {
    let scene = parse(&scene_text(
        "",
        r#"(name: "ball", shape: Sphere(radius_m: 0.1), position: (0, 0.1, 1))"#,
    ))
    .unwrap();
    World::from_scene(&scene, &RunOptions::default()).unwrap()
}

fn commands(text: &str) -> CommandList {
    CommandList::parse(text, Path::new("c.ron")).unwrap()
}

#[test]
fn object_commands_are_checked_against_the_ranges() {
    let world = world_with_a_ball();
    for (text, field, reason) in [
        (
            r#"[(at_s: 0.1, command: Object(Add((name: "big", shape: Box(half_extents_m: (1e20, 1e20, 1e20))))))]"#,
            "[0].command.shape.half_extents_m",
            "x: 1e20 is outside [0.001, 1000] m",
        ),
        (
            r#"[(at_s: 0.1, command: Object(Move(object: "ball", position: (1e38, 0, 0))))]"#,
            "[0].command.position",
            "x: 1e38 is outside [-10000, 10000] m",
        ),
        (
            r#"[(at_s: 0.1, command: Object(Add((name: "x\u{202E}y", shape: Sphere(radius_m: 0.1)))))]"#,
            "[0].command.name",
            "holds the control character U+202E; names are printable text",
        ),
    ] {
        match commands(text).check(&world) {
            Err(SceneError::Invalid {
                field: f,
                reason: r,
                ..
            }) => {
                assert_eq!((f.as_str(), r.as_str()), (field, reason), "{text}");
            }
            other => panic!("{text}: {other:?}"),
        }
    }
    let err = CommandList::parse(
        r#"[(at_s: 1e12, command: Object(Remove(object: "ball")))]"#,
        Path::new("c.ron"),
    )
    .unwrap_err();
    assert_eq!(
        err.to_string(),
        "c.ron: [0].at_s: 1e12 is outside [0, 86400] s"
    );
}

#[test]
fn a_command_file_may_move_and_remove_what_it_added() {
    let world = world_with_a_ball();
    let list = commands(
        r#"[
            (at_s: 0.1, command: Object(Add((name: "crate", shape: Box(half_extents_m: (0.2, 0.2, 0.2)), position: (1, 0.2, 0))))),
            (at_s: 0.2, command: Object(Move(object: "crate", position: (2, 0.2, 0)))),
            (at_s: 0.3, character: "actor", command: Grasp(hand: Right, target: "crate", mode: Soft)),
            (at_s: 0.4, command: Object(Remove(object: "crate"))),
            (at_s: 0.5, command: Object(Remove(object: "ball"))),
        ]"#,
    );
    list.check(&world).unwrap();
    // An object neither in the scene nor added is still refused before the run (one an
    // earlier command removed is refused at run time, in the report's object_refusals).
    let list = commands(
        r#"[
            (at_s: 0.1, command: Object(Add((name: "crate", shape: Sphere(radius_m: 0.1))))),
            (at_s: 0.2, command: Object(Move(object: "crates", position: (0, 1, 0)))),
        ]"#,
    );
    let err = list.check(&world).unwrap_err().to_string();
    assert_eq!(
        err,
        "c.ron: [1].command.object: no object `crates` in the scene"
    );
}
