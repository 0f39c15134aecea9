//! A take proves its integrity: `run.ron`'s format number is checked, every file a replay
//! reads has its SHA-256 there and must match (unless trusted), file names stay inside the
//! take, sizes and lengths are bounded, and a take with nothing recorded says so.

#![expect(clippy::unwrap_used, reason = "tests panic on broken fixtures")]

#[expect(dead_code, reason = "these tests use only some of the shared helpers")]
mod common;

use std::path::Path;

use kdcap_take::{Integrity, ReplayChanges, TAKE_FORMAT, TakeContents, TakeError, replay_take};

/// A second of the default scene, recorded into `dir`.
fn record(dir: &Path) {
    common::record("default.ron", 1.0, dir);
}

fn replay_error(dir: &Path, integrity: Integrity) -> TakeError {
    let changes = ReplayChanges {
        integrity,
        ..ReplayChanges::default()
    };
    replay_take(dir, &changes, |_| {}).unwrap_err()
}

/// Rewrites `run.ron` of the take in `dir` with `edit` applied to its text.
fn edit_manifest(dir: &Path, edit: impl Fn(&str) -> String) {
    let path = dir.join("run.ron");
    let text = std::fs::read_to_string(&path).unwrap();
    let edited = edit(&text);
    assert_ne!(edited, text, "the edit changed nothing");
    std::fs::write(&path, edited).unwrap();
}

#[test]
fn run_ron_lists_the_sha256_of_every_file_a_replay_reads() {
    let tmp = tempfile::tempdir().unwrap();
    let take = tmp.path().join("take");
    record(&take);
    let contents = TakeContents::read(&take).unwrap();
    let manifest = &contents.manifest;
    assert_eq!(manifest.format, TAKE_FORMAT);
    let listed: Vec<&str> = manifest.files.iter().map(|f| f.path.as_str()).collect();
    assert_eq!(
        listed,
        ["scene.ron", "commands.ron", "inputs/actor.samples"]
    );
    for file in &manifest.files {
        let bytes = std::fs::read(take.join(&file.path)).unwrap();
        assert_eq!(file.bytes, bytes.len() as u64, "{}", file.path);
        assert_eq!(file.sha256.len(), 64, "{}", file.path);
        assert_eq!(
            *file,
            kdcap_take::FileDigest::of(&file.path, &bytes),
            "{}",
            file.path
        );
    }
}

#[test]
fn a_flipped_byte_or_an_edited_scene_is_named_and_force_replays_anyway() {
    let tmp = tempfile::tempdir().unwrap();
    let take = tmp.path().join("take");
    record(&take);
    // One bit of the last sample's last rotation.
    let samples = take.join("inputs/actor.samples");
    let mut bytes = std::fs::read(&samples).unwrap();
    let last = bytes.len() - 1;
    bytes[last] ^= 0x01;
    std::fs::write(&samples, &bytes).unwrap();
    let err = replay_error(&take, Integrity::Verify);
    assert!(matches!(err, TakeError::Mismatch { .. }), "{err}");
    assert_eq!(
        err.to_string(),
        format!(
            "{}: does not match its SHA-256 in run.ron (changed since it was recorded; --force replays it anyway)",
            samples.display()
        )
    );
    let forced = ReplayChanges {
        integrity: Integrity::Trust,
        ..ReplayChanges::default()
    };
    replay_take(&take, &forced, |_| {}).unwrap();

    let take = tmp.path().join("scene_edited");
    record(&take);
    let scene = take.join("scene.ron");
    let text = std::fs::read_to_string(&scene).unwrap();
    std::fs::write(&scene, text.replacen('(', "( ", 1)).unwrap();
    let err = replay_error(&take, Integrity::Verify).to_string();
    assert!(
        err.starts_with(&format!("{}: does not match", scene.display())),
        "{err}"
    );
    // Bytes appended to a file written whole are a change too.
    let take = tmp.path().join("commands_edited");
    record(&take);
    let commands = take.join("commands.ron");
    let mut text = std::fs::read_to_string(&commands).unwrap();
    text.push_str("// more\n");
    std::fs::write(&commands, text).unwrap();
    assert!(matches!(
        replay_error(&take, Integrity::Verify),
        TakeError::Mismatch { .. }
    ));
}

#[test]
fn an_unknown_format_is_refused_even_when_forced() {
    let tmp = tempfile::tempdir().unwrap();
    let take = tmp.path().join("take");
    record(&take);
    edit_manifest(&take, |t| t.replacen("format: 3,", "format: 7,", 1));
    for integrity in [Integrity::Verify, Integrity::Trust] {
        let err = replay_error(&take, integrity);
        assert_eq!(
            err.to_string(),
            format!(
                "{}: take format 7; this kdcap reads formats 2 to 3 (and 1 with --force)",
                take.join("run.ron").display()
            )
        );
    }
    // A format 1 take (no digests) replays only when forced.
    edit_manifest(&take, |t| {
        let start = t.find("    files: [").unwrap();
        let end = start + t[start..].find("    ],\n").unwrap() + 7;
        format!("{}{}", &t[..start], &t[end..]).replacen("format: 7,", "format: 1,", 1)
    });
    let err = replay_error(&take, Integrity::Verify);
    assert!(matches!(err, TakeError::Unverified { .. }), "{err}");
    let forced = ReplayChanges {
        integrity: Integrity::Trust,
        ..ReplayChanges::default()
    };
    replay_take(&take, &forced, |_| {}).unwrap();
}

#[test]
fn file_names_that_leave_the_take_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let take = tmp.path().join("take");
    record(&take);
    // A samples file outside the take, where a `../` stem would lead.
    std::fs::copy(
        take.join("inputs/actor.samples"),
        tmp.path().join("actor.samples"),
    )
    .unwrap();
    edit_manifest(&take, |t| {
        t.replacen("file_stem: \"actor\"", "file_stem: \"../../actor\"", 1)
    });
    for integrity in [Integrity::Verify, Integrity::Trust] {
        let err = replay_error(&take, integrity);
        assert_eq!(
            err.to_string(),
            format!(
                "{}: file name `inputs/../../actor.samples` leaves the take folder",
                take.join("run.ron").display()
            )
        );
    }
}

#[test]
fn an_empty_take_says_so_and_lengths_are_bounded() {
    let tmp = tempfile::tempdir().unwrap();
    let take = tmp.path().join("take");
    record(&take);
    // What a take killed before its first flush (after the one at time 0) leaves.
    edit_manifest(&take, |t| {
        let start = t.find("seconds: ").unwrap();
        let end = start + t[start..].find(',').unwrap();
        format!("{}seconds: 0.0{}", &t[..start], &t[end..])
    });
    let err = replay_error(&take, Integrity::Verify);
    assert_eq!(
        err.to_string(),
        format!("take {} is empty: nothing was recorded", take.display())
    );
    edit_manifest(&take, |t| t.replacen("seconds: 0.0", "seconds: 1e12", 1));
    let err = replay_error(&take, Integrity::Trust);
    assert_eq!(
        err.to_string(),
        format!(
            "{}: seconds: 1e12 is outside (0, 86400] s",
            take.join("run.ron").display()
        )
    );
}

#[cfg(unix)]
#[test]
fn a_samples_file_that_never_ends_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let take = tmp.path().join("take");
    record(&take);
    let samples = take.join("inputs/actor.samples");
    std::fs::remove_file(&samples).unwrap();
    std::os::unix::fs::symlink("/dev/zero", &samples).unwrap();
    // Only the bytes run.ron vouches for are read, and they do not match.
    let err = replay_error(&take, Integrity::Verify);
    assert!(matches!(err, TakeError::Mismatch { .. }), "{err}");
    // A run.ron that vouches for more than a samples file may hold is refused unread.
    edit_manifest(&take, |t| {
        let at = t.find("path: \"inputs/actor.samples\"").unwrap();
        let start = at + t[at..].find("bytes: ").unwrap() + 7;
        let end = start + t[start..].find(',').unwrap();
        format!("{}{}{}", &t[..start], u64::MAX, &t[end..])
    });
    let err = replay_error(&take, Integrity::Verify);
    assert_eq!(
        err.to_string(),
        format!(
            "{}: larger than the {} bytes this take file may have",
            samples.display(),
            kdcap_take::MAX_SAMPLES_BYTES
        )
    );
}

#[test]
fn a_format_2_take_without_a_timecode_replays_verified() {
    let tmp = tempfile::tempdir().unwrap();
    let take = tmp.path().join("take");
    record(&take);
    // What a format 2 take's run.ron is: no start timecode.
    edit_manifest(&take, |t| {
        let start = t.find("    start_timecode: ").unwrap();
        let end = start + t[start..].find(")),\n").unwrap() + 4;
        format!("{}{}", &t[..start], &t[end..]).replacen("format: 3,", "format: 2,", 1)
    });
    let manifest = TakeContents::read(&take).unwrap().manifest;
    assert_eq!((manifest.format, manifest.start_timecode), (2, None));
    let outcome = replay_take(&take, &ReplayChanges::default(), |_| {}).unwrap();
    assert_eq!(outcome.start_timecode, None);
}
