//! `kdcap run … --headless`: the report file, determinism across processes, and exit code 2
//! with a message naming the field for bad scene files and bad `--set` values.

#![expect(clippy::unwrap_used, reason = "test helpers panic on broken fixtures")]

mod common;

use std::path::Path;

use common::{kdcap, ok, read_json};

fn report_of(dir: &Path, name: &str, extra: &[&str]) -> serde_json::Value {
    let path = dir.join(name);
    let mut args = vec![
        "run",
        "scenes/default.ron",
        "--headless",
        "--seconds",
        "1",
        "--report",
        path.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    ok(&kdcap(&args));
    read_json(&path)
}

#[test]
fn headless_runs_are_deterministic_across_processes() {
    let dir = tempfile::tempdir().unwrap();
    let a = report_of(dir.path(), "a.json", &[]);
    let b = report_of(dir.path(), "b.json", &[]);
    assert_eq!(a["state_hash"], b["state_hash"]);
    assert_eq!(a["characters"], b["characters"]);
    assert_eq!(a["steps"], 480);
    assert_eq!(a["characters"][0]["name"], "actor");
    let c = report_of(
        dir.path(),
        "c.json",
        &["--set", "kq=300", "--servo", "explicit"],
    );
    assert_ne!(a["state_hash"], c["state_hash"]);
}

#[test]
fn bad_set_values_exit_2_naming_the_field() {
    for (set, field, why) in [
        ("kp=-1", "kp", "negative"),
        ("kz=3", "kz", "unknown"),
        ("dq=fast", "dq", "not a number"),
    ] {
        let out = kdcap(&["run", "scenes/default.ron", "--headless", "--set", set]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{set}: {err}");
        assert!(err.contains(field) && err.contains(why), "{set}: {err}");
    }
}

#[test]
fn bad_scene_files_exit_2_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        (
            r#"(characters: [(name: "a", source: Performance("x.ron"), mass: 3)])"#,
            "mass",
        ),
        (
            r#"(characters: [(name: "a", source: Performance("x.ron"), scale: -2)])"#,
            "characters[0].scale",
        ),
        (r#"(characters: [(name: "a")])"#, "source"),
    ];
    for (i, (text, field)) in cases.into_iter().enumerate() {
        let path = dir.path().join(format!("bad{i}.ron"));
        std::fs::write(&path, text).unwrap();
        let out = kdcap(&["run", path.to_str().unwrap(), "--headless"]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{text}: {err}");
        assert!(err.contains(field), "{text}: {err}");
    }
}
