//! `kdcap soak`: a short soak over the workspace's scenes with faults injected reports every
//! figure, rejects every injected fault, stays finite and keeps memory flat; a scene that
//! cannot load is skipped and named; bad options fail with a message.

#![expect(clippy::unwrap_used, reason = "test helpers panic on broken fixtures")]

#[expect(dead_code, reason = "these tests use only some of the shared helpers")]
mod common;

use std::path::Path;
use std::process::Output;

use common::{kdcap, ok, workspace};

fn soak(args: &[&str], report: &Path) -> (Output, serde_json::Value) {
    let mut all = vec!["soak", "--report", report.to_str().unwrap()];
    all.extend_from_slice(args);
    let out = kdcap(&all);
    let text = std::fs::read_to_string(report)
        .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&out.stderr)));
    (out, serde_json::from_str(&text).unwrap())
}

fn count(v: &serde_json::Value, key: &str) -> u64 {
    v[key]
        .as_u64()
        .unwrap_or_else(|| panic!("{key} missing: {v}"))
}

#[test]
fn a_short_soak_rejects_every_fault_stays_finite_and_keeps_memory_flat() {
    let dir = tempfile::tempdir().unwrap();
    let (out, r) = soak(&["--minutes", "0.2"], &dir.path().join("soak.json"));
    assert!(
        out.status.success(),
        "{}\n{r}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(count(&r, "rounds") >= 2, "{r}");
    assert_eq!(count(&r, "panics"), 0);
    assert_eq!(count(&r, "non_finite_cycles"), 0);
    assert_eq!(r["failures"].as_array().unwrap().len(), 0, "{r}");
    // Every scene of the workspace was cycled with every preset.
    let scenes = std::fs::read_dir(workspace().join("scenes"))
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == "ron")
        })
        .count();
    let cycled =
        r["scenes"].as_array().unwrap().len() + r["scenes_skipped"].as_array().unwrap().len();
    assert_eq!(cycled, scenes, "{r}");
    assert_eq!(r["presets"].as_array().unwrap().len(), 5);
    // Every injected fault was rejected for its reason, and the stalls made the sources stale.
    let injected = &r["faults_injected"];
    let rejected = &r["samples_rejected"];
    assert!(
        count(injected, "nan") > 0 && count(injected, "stalled") > 0,
        "{r}"
    );
    assert!(
        count(rejected, "non_finite") >= count(injected, "nan"),
        "{r}"
    );
    assert!(count(rejected, "wrong_joint_set") >= count(injected, "wrong_joint_set"));
    assert!(count(rejected, "non_unit_quaternion") >= count(injected, "non_unit"));
    assert!(r["stale_seconds"].as_f64().unwrap() > 0.0, "{r}");
    // Only the samples are spoiled: the physics never diverges.
    assert_eq!(count(&r, "watchdog_resets"), 0, "{r}");
    // Memory stays flat after the first round.
    let start = r["rss_mb_start"].as_f64().unwrap();
    let end = r["rss_mb_end"].as_f64().unwrap();
    assert!(start > 1.0, "{r}");
    assert!(end < start * 1.05, "RSS {start} → {end} MB");
}

#[test]
fn scenes_that_fail_to_load_are_skipped_and_named() {
    let dir = tempfile::tempdir().unwrap();
    let scenes = dir.path().join("scenes");
    std::fs::create_dir(&scenes).unwrap();
    std::fs::write(
        scenes.join("good.ron"),
        r#"(characters: [(name: "a", source: StandIn("default"))])"#,
    )
    .unwrap();
    std::fs::write(scenes.join("broken.ron"), "(characters: [(name: ").unwrap();
    let (out, r) = soak(
        &[
            "--minutes",
            "0.001",
            "--cycle-seconds",
            "1",
            "--scenes",
            scenes.to_str().unwrap(),
        ],
        &dir.path().join("soak.json"),
    );
    ok(&out);
    assert_eq!(r["scenes"].as_array().unwrap().len(), 1, "{r}");
    let skipped = r["scenes_skipped"].as_array().unwrap();
    assert_eq!(skipped.len(), 1, "{r}");
    assert!(skipped[0]["path"].as_str().unwrap().ends_with("broken.ron"));
    assert!(
        skipped[0]["error"]
            .as_str()
            .unwrap()
            .contains("broken.ron:1:"),
        "{r}"
    );
    assert_eq!(count(&r, "rounds"), 2);
}

#[test]
fn bad_options_fail_with_a_message() {
    for (args, needle) in [
        (vec!["soak", "--minutes=-1"], "--minutes"),
        (vec!["soak", "--cycle-seconds", "0"], "--cycle-seconds"),
        (vec!["soak", "--scenes", "/nonexistent"], "/nonexistent"),
    ] {
        let out = kdcap(&args);
        assert!(!out.status.success());
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}
