//! Recording the default scene, reading the take back and replaying it: bit-identical
//! without changes, different with other gains; write errors stop the recording only.

#![expect(clippy::unwrap_used, reason = "tests panic on broken fixtures")]

mod common;

use std::path::Path;
use std::sync::{Arc, Mutex};

use common::{for_seconds, replay, replay_into};
use kdcap_mocap::read_bvh_file;
use kdcap_scene::CommandList;
use kdcap_take::{ReplayChanges, RunOutcome, TakeContents, replay_take, run_scene};

const SECONDS: f64 = 3.0;

fn commands() -> CommandList {
    CommandList::parse(
        r#"[
            (at_s: 1.0, character: "actor", command: Gains("kq=400")),
            (at_s: 2.0, character: "actor", command: Kinematic(false)),
        ]"#,
        Path::new("commands.ron"),
    )
    .unwrap()
}

/// The default scene with [`commands`] for [`SECONDS`], recorded into `dir`.
fn record(dir: &Path) -> RunOutcome {
    common::record_with("default.ron", &for_seconds(SECONDS), &commands(), dir)
}

fn read(path: impl AsRef<Path>) -> Vec<u8> {
    let path = path.as_ref();
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn a_take_replays_bit_for_bit_and_other_gains_change_it() {
    let tmp = tempfile::tempdir().unwrap();
    let (take, again, stiffer) = (
        tmp.path().join("take"),
        tmp.path().join("again"),
        tmp.path().join("stiffer"),
    );
    let recorded = record(&take);
    let summary = recorded.take.unwrap().unwrap();
    // One frame per 120 Hz sample, the one at time 0 included.
    let expected_frames = (SECONDS * 120.0).round() as u64 + 1;
    assert_eq!(summary.frames, [expected_frames]);
    assert_eq!(summary.commands, 2);

    // The take reads back: samples, commands, BVH on the input skeleton, report.
    let contents = TakeContents::read(&take).unwrap();
    let samples = &contents.samples[0];
    assert!(!samples.truncated);
    assert_eq!(samples.polls.len() as u64, expected_frames);
    assert_eq!(samples.sample_count() as u64, expected_frames);
    assert_eq!(contents.commands.len(), 2);
    let dt = recorded.report.physics_dt;
    for (c, at) in contents.commands.iter().zip([1.0, 2.0]) {
        assert!((c.at_s - at).abs() <= 0.5 * dt, "{c:?}");
        assert_eq!(c.at_s, c.step as f64 * dt);
    }
    let clip = read_bvh_file(take.join("actor.bvh")).unwrap();
    assert_eq!(clip.frame_count() as u64, expected_frames);
    assert_eq!(clip.skeleton(), &samples.header.skeleton);
    assert_eq!(clip.frame_time_s(), 1.0 / 120.0);
    let report: kdcap_scene::Report =
        serde_json::from_slice(&read(take.join("report.json"))).unwrap();
    assert_eq!(report.state_hash, recorded.report.state_hash);
    assert_eq!(
        read(take.join("scene.ron")),
        read(common::scene("default.ron"))
    );

    // The simulated motion, not the input: the BVH's root follows the pelvis body.
    let first = clip.pose(0).root_translation();
    let last = clip.pose(clip.frame_count() - 1).root_translation();
    assert!(first.is_finite() && last.is_finite());

    // Recording does not touch the simulation: a plain run ends in the same state.
    let plain = run_scene(
        &common::scene("default.ron"),
        &for_seconds(SECONDS),
        &commands(),
        None,
        |_| {},
    )
    .unwrap();
    assert!(plain.take.is_none());
    assert_eq!(plain.report.state_hash, recorded.report.state_hash);

    // Replay without changes: the same state and the same bytes.
    let replayed = replay_into(&take, &again);
    assert!(replayed.take.unwrap().is_ok());
    assert_eq!(replayed.report.state_hash, recorded.report.state_hash);
    assert_eq!(replayed.report.steps, recorded.report.steps);
    assert_eq!(replayed.report.characters, recorded.report.characters);
    for file in [
        "actor.bvh",
        "inputs/actor.samples",
        "commands.ron",
        "run.ron",
        "scene.ron",
    ] {
        assert!(
            read(take.join(file)) == read(again.join(file)),
            "{file} differs after a replay"
        );
    }

    // Replay with other gains: another motion from the same inputs.
    let changed = replay(
        &take,
        &ReplayChanges {
            set: Some("kp=50".into()),
            record: Some(stiffer.clone()),
            ..ReplayChanges::default()
        },
    );
    assert_ne!(changed.report.state_hash, recorded.report.state_hash);
    assert!(read(take.join("actor.bvh")) != read(stiffer.join("actor.bvh")));
    assert_eq!(
        read(take.join("inputs/actor.samples")),
        read(stiffer.join("inputs/actor.samples")),
        "the inputs are the take's"
    );
    let run: kdcap_take::TakeManifest =
        ron::from_str(&String::from_utf8(read(stiffer.join("run.ron"))).unwrap()).unwrap();
    assert_eq!(run.options.set.as_deref(), Some("kp=50"));
}

#[test]
fn an_unwritable_take_folder_fails_at_once_naming_it() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("a-file");
    std::fs::write(&file, "not a folder").unwrap();
    let dir = file.join("take");
    let err = run_scene(
        &common::scene("default.ron"),
        &for_seconds(0.1),
        &CommandList::default(),
        Some(&dir),
        |_| {},
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains("a-file"), "{err}");
}

#[cfg(unix)]
#[test]
fn a_full_disk_stops_the_recording_at_once_and_the_run_goes_on() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("take");
    std::fs::create_dir(&dir).unwrap();
    // Every write to /dev/full fails with ENOSPC, as on a full disk.
    std::os::unix::fs::symlink("/dev/full", dir.join("actor.bvh")).unwrap();
    let errors = Arc::new(Mutex::new(Vec::new()));
    let heard = Arc::clone(&errors);
    let outcome = run_scene(
        &common::scene("default.ron"),
        &for_seconds(1.5),
        &CommandList::default(),
        Some(&dir),
        move |e| {
            heard.lock().unwrap().push(e.to_string());
        },
    )
    .unwrap();
    let errors = errors.lock().unwrap();
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert!(errors[0].contains("actor.bvh"), "{}", errors[0]);
    let err = outcome.take.unwrap().unwrap_err().to_string();
    assert_eq!(err, errors[0]);
    // The simulation ran its whole length.
    assert_eq!(
        outcome.report.sim_seconds,
        outcome.report.steps as f64 * outcome.report.physics_dt
    );
    assert!((outcome.report.sim_seconds - 1.5).abs() < 0.01);
    assert_eq!(outcome.report.characters[0].nan_events, 0);
    // What was flushed before the error reads back.
    let samples = TakeContents::read(&dir).unwrap().samples;
    assert!(!samples[0].polls.is_empty());
}

#[test]
fn a_take_with_objects_replays_to_the_same_gltf_bytes() {
    let tmp = tempfile::tempdir().unwrap();
    let (take, again) = (tmp.path().join("take"), tmp.path().join("again"));
    let recorded = common::record("tetherball.ron", 2.0, &take);
    let replayed = replay_into(&take, &again);
    assert_eq!(replayed.report.state_hash, recorded.report.state_hash);
    assert_eq!(replayed.report.objects, recorded.report.objects);
    let mut files = vec![kdcap_take::TAKE_GLTF.to_owned()];
    for folder in ["objects", "characters"] {
        for entry in std::fs::read_dir(take.join(folder)).unwrap() {
            files.push(format!(
                "{folder}/{}",
                entry.unwrap().file_name().to_string_lossy()
            ));
        }
    }
    assert!(files.len() > 4 + 21, "{files:?}");
    for file in &files {
        assert!(
            read(take.join(file)) == read(again.join(file)),
            "{file} differs"
        );
    }
    // The ball moves: its translations are not all the same.
    let doc: serde_json::Value =
        serde_json::from_slice(&read(take.join(kdcap_take::TAKE_GLTF))).unwrap();
    // The objects' nodes are those with a mesh and no skin, in the order of their files.
    let ball = doc["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|n| n.get("mesh").is_some() && n.get("skin").is_none())
        .position(|n| n["name"] == "ball")
        .unwrap();
    let bin = read(take.join(format!("objects/{ball}.translations.bin")));
    assert_eq!(bin.len(), 241 * 12);
    assert!(bin[..12] != bin[bin.len() - 12..], "the ball never moved");
    // Its rope (1.35 m) is a capsule of unit length stretched between its ends: never longer
    // than the rope, taut while the ball hangs.
    let scales = read(take.join(format!("objects/{ball}.rope.scales.bin")));
    assert_eq!(scales.len(), 241 * 12);
    let lengths: Vec<f32> = scales
        .chunks_exact(12)
        .map(|s| f32::from_le_bytes(s[4..8].try_into().unwrap()))
        .collect();
    assert!(
        lengths.iter().all(|l| *l > 0.5 && *l <= 1.35 + 0.01),
        "{lengths:?}"
    );
    assert!((lengths[0] - 1.35).abs() < 0.05, "{}", lengths[0]);
}

#[test]
fn replay_commands_replace_the_takes_and_are_recorded() {
    let tmp = tempfile::tempdir().unwrap();
    let (take, other) = (tmp.path().join("take"), tmp.path().join("other"));
    let recorded = record(&take);
    let commands = CommandList::parse(
        r#"[(at_s: 0.5, character: "actor", command: Gains("kp=10"))]"#,
        Path::new("other.ron"),
    )
    .unwrap();
    let replayed = replay(
        &take,
        &ReplayChanges {
            commands: Some(commands),
            record: Some(other.clone()),
            ..ReplayChanges::default()
        },
    );
    assert_ne!(replayed.report.state_hash, recorded.report.state_hash);
    let listed = TakeContents::read(&other).unwrap().commands;
    assert_eq!(listed.len(), 1);
    assert_eq!(listed[0].step, 240);
    assert_eq!(
        listed[0].command,
        kdcap_scene::Command::Gains("kp=10".parse().unwrap())
    );
}

#[test]
fn a_missing_or_damaged_take_is_an_error_naming_the_file() {
    let tmp = tempfile::tempdir().unwrap();
    let missing = replay_take(&tmp.path().join("none"), &ReplayChanges::default(), |_| {})
        .unwrap_err()
        .to_string();
    assert!(missing.contains("run.ron"), "{missing}");
    let take = tmp.path().join("take");
    record(&take);
    let samples = take.join("inputs/actor.samples");
    let mut bytes = read(&samples);
    bytes[3] = b'X';
    std::fs::write(&samples, &bytes).unwrap();
    let damaged = replay_take(&take, &ReplayChanges::default(), |_| {})
        .unwrap_err()
        .to_string();
    assert!(
        damaged.contains("actor.samples") && damaged.contains("does not match its SHA-256"),
        "{damaged}"
    );
    // Trusted, the file itself is found wrong.
    let trusted = ReplayChanges {
        integrity: kdcap_take::Integrity::Trust,
        ..ReplayChanges::default()
    };
    let damaged = replay_take(&take, &trusted, |_| {})
        .unwrap_err()
        .to_string();
    assert!(
        damaged.contains("actor.samples") && damaged.contains("magic"),
        "{damaged}"
    );
}

#[test]
fn two_characters_get_their_own_inputs_and_bvh_and_replay_bit_for_bit() {
    let tmp = tempfile::tempdir().unwrap();
    for scene in ["tug_of_war.ron", "giant.ron"] {
        let (take, again) = (
            tmp.path().join(scene),
            tmp.path().join(format!("{scene}.again")),
        );
        let recorded = common::record(scene, 1.0, &take);
        let replayed = replay_into(&take, &again);
        assert_eq!(
            replayed.report.state_hash, recorded.report.state_hash,
            "{scene}"
        );
        let contents = TakeContents::read(&take).unwrap();
        assert_eq!(contents.manifest.characters.len(), 2, "{scene}");
        for c in &contents.manifest.characters {
            for file in [
                format!("{}.bvh", c.file_stem),
                format!("inputs/{}.samples", c.file_stem),
            ] {
                assert!(
                    read(take.join(&file)) == read(again.join(&file)),
                    "{scene}: {file}"
                );
            }
            let clip = read_bvh_file(take.join(format!("{}.bvh", c.file_stem))).unwrap();
            assert_eq!(clip.frame_count(), 121, "{scene}: {}", c.name);
        }
    }
}

#[test]
fn a_take_carries_its_start_timecode_in_run_ron_bvh_and_gltf_and_its_replay_keeps_it() {
    let tmp = tempfile::tempdir().unwrap();
    let (take, again) = (tmp.path().join("take"), tmp.path().join("again"));
    let before = kdcap_take::utc_seconds_of_day(std::time::SystemTime::now());
    let recorded = common::record("default.ron", 1.0, &take);
    let after = kdcap_take::utc_seconds_of_day(std::time::SystemTime::now());
    let start = TakeContents::read(&take)
        .unwrap()
        .manifest
        .start_timecode
        .unwrap();
    assert_eq!(recorded.start_timecode, Some(start));
    // The time of day the recording started, at the stand-in's 120 Hz (past midnight the
    // clock wrapped between the two readings).
    assert_eq!(start.fps(), 120);
    let at = start.seconds_of_day();
    assert!(
        (before - 1.0 / 120.0..=after).contains(&at) || after < before,
        "{before} ≤ {at} ≤ {after}"
    );
    let bvh = String::from_utf8(read(take.join("actor.bvh"))).unwrap();
    let line = format!("# kdcap take start timecode {start} at 120 fps (UTC time of day)");
    assert_eq!(bvh.lines().nth(1), Some(line.as_str()), "{}", &bvh[..80]);
    // The BVH still reads, here and in the take's own reader.
    assert_eq!(
        read_bvh_file(take.join("actor.bvh")).unwrap().frame_count(),
        121
    );
    let gltf: serde_json::Value =
        serde_json::from_slice(&read(take.join(kdcap_take::TAKE_GLTF))).unwrap();
    assert_eq!(gltf["extras"]["start_timecode"], start.to_string());
    assert_eq!(gltf["extras"]["timecode_fps"], 120);

    // A replay reports the take's timecode; recorded again, it writes the same one (and so
    // the same bytes).
    let replayed = replay_into(&take, &again);
    assert_eq!(replayed.start_timecode, Some(start));
    for file in ["actor.bvh", kdcap_take::TAKE_GLTF] {
        assert!(read(take.join(file)) == read(again.join(file)), "{file}");
    }
    let again_start = TakeContents::read(&again).unwrap().manifest.start_timecode;
    assert_eq!(again_start, Some(start));
}
