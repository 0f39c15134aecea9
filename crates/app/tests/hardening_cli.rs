//! Bad files, values and takes at the `kdcap` binary: each is refused with exit status 2 and
//! one message that says where and why, before anything reaches the physics (each used to fail
//! worse: a box of 1e20 m panicked in parry with exit 101, `--seconds 1e7` aborted on a 38 GB
//! allocation with 134, a clip that is `/dev/zero` grew without bound, tampered takes replayed silently).

#![expect(clippy::unwrap_used, reason = "test helpers panic on broken fixtures")]

mod common;

use std::path::Path;
use std::process::Output;

use common::{kdcap, ok};

fn text(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Asserts exit status 2 and that stderr holds `expected`.
fn refused(out: &Output, expected: &str) {
    let err = stderr(out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains(expected), "expected `{expected}` in: {err}");
    assert!(!err.contains("panicked"), "{err}");
}

const ACTOR: &str = r#"(name: "actor", source: StandIn("default"))"#;

#[test]
fn out_of_range_scene_values_and_flags_exit_2_naming_the_field() {
    let tmp = tempfile::tempdir().unwrap();
    let cases = [
        (
            format!(
                r#"(characters: [{ACTOR}], objects: [(name: "big", shape: Box(half_extents_m: (1e20, 1e20, 1e20)))])"#
            ),
            "objects[0].shape.half_extents_m: x: 1e20 is outside [0.001, 1000] m",
        ),
        (
            format!(
                r#"(characters: [{ACTOR}], objects: [(name: "far", shape: Sphere(radius_m: 0.1), position: (0, 1e38, 0))])"#
            ),
            "objects[0].position: y: 1e38 is outside [-10000, 10000] m",
        ),
        (
            format!(
                r#"(characters: [{ACTOR}], objects: [(name: "fast", shape: Sphere(radius_m: 0.1), velocity_m_per_s: (1e20, 0, 0))])"#
            ),
            "objects[0].velocity_m_per_s: x: 1e20 is outside [-1000, 1000] m/s",
        ),
        (
            r#"(characters: [(name: "actor", source: StandIn("default"), scale: 1e6)])"#.to_owned(),
            "characters[0].scale: 1e6 is outside [0.05, 20]",
        ),
        (
            format!("(physics_dt_s: 1e-9, characters: [{ACTOR}])"),
            "physics_dt_s: 1e-9 is outside [0.0001, 0.02] s",
        ),
        (
            r#"(characters: [(name: "actor", source: Udp(port: 0, skeleton: "x.bvh"))])"#
                .to_owned(),
            "characters[0].source.port: 0 is not a port to listen on",
        ),
        (
            "(characters: [(name: \"ev\u{202E}il\", source: StandIn(\"default\"))])".to_owned(),
            "characters[0].name: holds the control character U+202E",
        ),
        (
            r#"(characters: [(name: "a\u{0}b", source: StandIn("default"))])"#.to_owned(),
            "characters[0].name: holds the control character U+0000",
        ),
    ];
    let scene = tmp.path().join("scene.ron");
    for (content, expected) in cases {
        std::fs::write(&scene, &content).unwrap();
        let out = kdcap(&["run", text(&scene), "--headless", "--seconds", "0.1"]);
        refused(&out, expected);
    }
    std::fs::write(&scene, format!("(characters: [{ACTOR}])")).unwrap();
    for (flag, value, expected) in [
        ("--seconds", "1e7", "--seconds: 1e7 is outside (0, 86400] s"),
        ("--dt", "1e-9", "--dt: 1e-9 is outside [0.0001, 0.02] s"),
    ] {
        let mut args = vec!["run", text(&scene), "--headless", flag, value];
        if flag == "--dt" {
            args.extend(["--seconds", "0.1"]);
        }
        refused(&kdcap(&args), expected);
    }
}

#[test]
fn a_command_file_may_move_and_remove_what_it_added_and_adds_are_checked() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = tmp.path().join("scene.ron");
    std::fs::write(&scene, format!("(characters: [{ACTOR}])")).unwrap();
    let commands = tmp.path().join("commands.ron");
    let report = tmp.path().join("report.json");
    std::fs::write(
        &commands,
        r#"[
            (at_s: 0.1, command: Object(Add((name: "crate", shape: Box(half_extents_m: (0.2, 0.2, 0.2)), position: (1, 0.2, 0))))),
            (at_s: 0.2, command: Object(Move(object: "crate", position: (2, 0.2, 0)))),
            (at_s: 0.3, command: Object(Remove(object: "crate"))),
        ]"#,
    )
    .unwrap();
    let out = kdcap(&[
        "run",
        text(&scene),
        "--headless",
        "--seconds",
        "0.5",
        "--commands",
        text(&commands),
        "--report",
        text(&report),
    ]);
    ok(&out);
    let report = common::read_json(&report);
    assert_eq!(report["object_refusals"], serde_json::json!([]));
    assert_eq!(report["objects"][0]["name"], "crate");
    std::fs::write(
        &commands,
        r#"[(at_s: 0.1, command: Object(Add((name: "big", shape: Box(half_extents_m: (1e20, 1e20, 1e20))))))]"#,
    )
    .unwrap();
    let out = kdcap(&[
        "run",
        text(&scene),
        "--headless",
        "--seconds",
        "0.5",
        "--commands",
        text(&commands),
    ]);
    refused(
        &out,
        "[0].command.shape.half_extents_m: x: 1e20 is outside [0.001, 1000] m",
    );
}

#[cfg(unix)]
#[test]
fn a_clip_that_never_ends_is_refused_at_the_byte_limit() {
    let tmp = tempfile::tempdir().unwrap();
    let clip = tmp.path().join("clip.bvh");
    std::os::unix::fs::symlink("/dev/zero", &clip).unwrap();
    let limit = "larger than the 134217728 bytes a BVH file may have";
    refused(&kdcap(&["mocap", "info", text(&clip)]), limit);
    let out = kdcap(&[
        "run",
        "scenes/default.ron",
        "--headless",
        "--seconds",
        "0.1",
        "--clip",
        text(&clip),
    ]);
    refused(&out, limit);
}

#[test]
fn tampered_takes_are_refused_naming_the_file_and_force_replays() {
    let tmp = tempfile::tempdir().unwrap();
    let take = tmp.path().join("take");
    ok(&kdcap(&[
        "run",
        "scenes/default.ron",
        "--headless",
        "--seconds",
        "1",
        "--record",
        text(&take),
    ]));
    ok(&kdcap(&["replay", text(&take)]));
    let copy = |name: &str| {
        let dir = tmp.path().join(name);
        std::fs::create_dir_all(dir.join("inputs")).unwrap();
        for file in [
            "run.ron",
            "scene.ron",
            "commands.ron",
            "inputs/actor.samples",
        ] {
            std::fs::copy(take.join(file), dir.join(file)).unwrap();
        }
        dir
    };
    let edit = |dir: &Path, file: &str, change: &dyn Fn(&mut Vec<u8>)| {
        let path = dir.join(file);
        let mut bytes = std::fs::read(&path).unwrap();
        change(&mut bytes);
        std::fs::write(&path, bytes).unwrap();
    };
    let edit_manifest = |dir: &Path, from: &str, to: &str| {
        edit(dir, "run.ron", &|b: &mut Vec<u8>| {
            let text = String::from_utf8(b.clone()).unwrap();
            let start = text.find(from).unwrap();
            let end = start + text[start..].find(',').unwrap();
            *b = format!("{}{to}{}", &text[..start], &text[end..]).into_bytes();
        });
    };

    let flipped = copy("flipped");
    edit(&flipped, "inputs/actor.samples", &|b: &mut Vec<u8>| {
        let last = b.len() - 1;
        b[last] ^= 1;
    });
    let samples = flipped.join("inputs/actor.samples");
    refused(
        &kdcap(&["replay", text(&flipped)]),
        &format!(
            "{}: does not match its SHA-256 in run.ron",
            samples.display()
        ),
    );
    ok(&kdcap(&["replay", text(&flipped), "--force"]));

    let scene = copy("scene");
    edit(&scene, "scene.ron", &|b: &mut Vec<u8>| {
        b.extend_from_slice(b"// edited\n");
    });
    refused(
        &kdcap(&["replay", text(&scene)]),
        &format!(
            "{}: does not match its SHA-256",
            scene.join("scene.ron").display()
        ),
    );

    // Refused even with --force: what the take says is not a take this kdcap reads.
    for (name, field, value, expected) in [
        (
            "format",
            "format: ",
            "format: 9",
            "take format 9; this kdcap reads formats 2 to 3",
        ),
        (
            "outside",
            "file_stem: ",
            "file_stem: \"../../actor\"",
            "file name `inputs/../../actor.samples` leaves the take folder",
        ),
        (
            "long",
            "seconds: ",
            "seconds: 1e12",
            "seconds: 1e12 is outside (0, 86400] s",
        ),
    ] {
        let dir = copy(name);
        edit_manifest(&dir, field, value);
        refused(&kdcap(&["replay", text(&dir), "--force"]), expected);
    }

    // What a take killed before its first flush after time 0 says.
    let empty = copy("empty");
    edit_manifest(&empty, "seconds: ", "seconds: 0.0");
    refused(
        &kdcap(&["replay", text(&empty)]),
        &format!("take {} is empty: nothing was recorded", empty.display()),
    );
}
