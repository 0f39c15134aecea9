//! Takes from the command line: `kdcap run --headless --record DIR` and `kdcap replay DIR`
//! (byte-equal outputs without changes, other ones with `--set`), a take killed with
//! SIGKILL reads back with at most a second missing (BVH, samples, glTF), an unwritable take
//! folder fails at once.

#![expect(clippy::unwrap_used, reason = "test helpers panic on broken fixtures")]

mod common;

use std::path::Path;
use std::process::Stdio;
use std::time::{Duration, SystemTime};

use common::{kdcap, kdcap_command, ok, read_json};
use kdcap_mocap::read_bvh_file;
use kdcap_take::TakeContents;

fn text(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn record_then_replay_gives_the_same_bytes_and_set_changes_them() {
    let tmp = tempfile::tempdir().unwrap();
    let (take, again, changed) = (
        tmp.path().join("take"),
        tmp.path().join("again"),
        tmp.path().join("changed"),
    );
    let (r1, r2, r3) = (
        tmp.path().join("r1.json"),
        tmp.path().join("r2.json"),
        tmp.path().join("r3.json"),
    );
    ok(&kdcap(&[
        "run",
        "scenes/default.ron",
        "--headless",
        "--seconds",
        "3",
        "--record",
        text(&take),
        "--report",
        text(&r1),
    ]));
    let replayed = kdcap(&[
        "replay",
        text(&take),
        "--record",
        text(&again),
        "--report",
        text(&r2),
    ]);
    ok(&replayed);
    // The replay names the take's start timecode.
    let start = TakeContents::read(&take)
        .unwrap()
        .manifest
        .start_timecode
        .unwrap();
    let said = String::from_utf8_lossy(&replayed.stderr);
    assert!(
        said.contains(&format!("start timecode {start} at 120 fps")),
        "{said}"
    );
    // The changed replay writes its BVH in centimetres (the stand-in's skeleton is in metres).
    ok(&kdcap(&[
        "replay",
        text(&take),
        "--set",
        "kp=40,dq=5",
        "--record",
        text(&changed),
        "--bvh-units",
        "cm",
        "--report",
        text(&r3),
    ]));
    let (r1, r2, r3) = (read_json(&r1), read_json(&r2), read_json(&r3));
    assert_eq!(r1["state_hash"], r2["state_hash"]);
    assert_eq!(r1["characters"], r2["characters"]);
    assert_eq!(
        read_json(&take.join("report.json"))["state_hash"],
        r1["state_hash"]
    );
    assert_ne!(r1["state_hash"], r3["state_hash"]);
    let bvh = |dir: &Path| std::fs::read(dir.join("actor.bvh")).unwrap();
    assert!(
        bvh(&take) == bvh(&again),
        "a plain replay writes the same BVH"
    );
    assert!(bvh(&take) != bvh(&changed), "other gains, other motion");
    let metres = read_bvh_file(take.join("actor.bvh")).unwrap();
    assert_eq!(metres.frame_count(), 361);
    let centimetres = read_bvh_file(changed.join("actor.bvh")).unwrap();
    for (m, cm) in metres
        .skeleton()
        .joints
        .iter()
        .zip(&centimetres.skeleton().joints)
    {
        assert!((m.offset * 100.0).distance(cm.offset) < 1e-4, "{}", m.name);
    }
}

#[test]
fn a_take_killed_mid_run_reads_back_with_at_most_a_second_missing() {
    let tmp = tempfile::tempdir().unwrap();
    let take = tmp.path().join("take");
    let mut child = kdcap_command()
        .args([
            "run",
            "scenes/tetherball.ron",
            "--headless",
            "--seconds",
            "86400",
            "--record",
            text(&take),
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(2500));
    assert!(child.try_wait().unwrap().is_none(), "the run ended early");
    // Child::kill sends SIGKILL on Unix.
    child.kill().unwrap();
    let killed_at = SystemTime::now();
    child.wait().unwrap();

    let bvh_path = take.join("actor.bvh");
    let last_write = std::fs::metadata(&bvh_path).unwrap().modified().unwrap();
    let unwritten = killed_at.duration_since(last_write).unwrap_or_default();
    assert!(
        unwritten <= Duration::from_secs(1),
        "the BVH was last written {unwritten:?} before the kill"
    );
    let clip = read_bvh_file(&bvh_path).unwrap();
    let contents = TakeContents::read(&take).unwrap();
    let polls = contents.samples[0].polls.len();
    let last_poll_s = contents.samples[0].polls.last().unwrap().time_s;
    // One frame per poll with samples (120 Hz); the BVH trails the samples by one flush.
    let frames = clip.frame_count();
    assert!(frames >= 120, "{frames} frames after 2.5 s");
    assert!(
        frames <= polls && polls - frames <= 120,
        "{frames} BVH frames for {polls} polls up to {last_poll_s} s"
    );
    assert_eq!(clip.skeleton(), &contents.samples[0].header.skeleton);
    assert!(!take.join("report.json").exists(), "killed before the end");

    // The glTF names no more bytes than its files hold, and its keys trail the BVH by at
    // most a flush.
    let gltf: serde_json::Value =
        serde_json::from_slice(&std::fs::read(take.join(kdcap_take::TAKE_GLTF)).unwrap()).unwrap();
    for buffer in gltf["buffers"].as_array().unwrap() {
        let file = take.join(buffer["uri"].as_str().unwrap());
        let on_disk = std::fs::metadata(&file).unwrap().len();
        assert!(
            buffer["byteLength"].as_u64().unwrap() <= on_disk,
            "{buffer}"
        );
    }
    let animation = &gltf["animations"][0];
    let input = animation["samplers"][0]["input"].as_u64().unwrap() as usize;
    let keys = gltf["accessors"][input]["count"].as_u64().unwrap() as usize;
    assert!(
        keys <= frames && frames - keys <= 120,
        "{keys} keys, {frames} frames"
    );

    // The killed take replays what it recorded (run.ron's length is up to its last flush).
    // Flushes come every 0.5 s, counted in steps of the f32 time step (240 × 1/480 s reads as
    // 0.500000026 s), hence the 1e-6 s allowance when the kill lands just before a flush.
    let recorded_s = contents.manifest.seconds;
    assert!(
        recorded_s >= last_poll_s - 0.5 - 1e-6 && recorded_s <= last_poll_s + 0.5,
        "{recorded_s} s for polls up to {last_poll_s} s"
    );
    let report_path = tmp.path().join("replay.json");
    ok(&kdcap(&[
        "replay",
        text(&take),
        "--report",
        text(&report_path),
    ]));
    let replayed = read_json(&report_path);
    let sim = replayed["sim_seconds"].as_f64().unwrap();
    assert!((sim - recorded_s).abs() < 1e-6, "{sim} vs {recorded_s}");
    assert_eq!(replayed["characters"][0]["nan_events"], 0);
}

#[test]
fn an_unwritable_take_folder_fails_before_the_run() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("plain-file");
    std::fs::write(&file, "x").unwrap();
    let report = tmp.path().join("r.json");
    let out = kdcap(&[
        "run",
        "scenes/default.ron",
        "--headless",
        "--seconds",
        "1",
        "--record",
        text(&file.join("take")),
        "--report",
        text(&report),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("recording the take") && stderr.contains("plain-file"),
        "{stderr}"
    );
    assert!(!report.exists(), "nothing ran");
    let out = kdcap(&["run", "scenes/default.ron", "--record", "x"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--record needs --headless"));
}

#[cfg(unix)]
#[test]
fn a_write_error_mid_run_is_printed_and_the_run_finishes_with_status_1() {
    let tmp = tempfile::tempdir().unwrap();
    let take = tmp.path().join("take");
    std::fs::create_dir(&take).unwrap();
    // Writes to /dev/full fail with ENOSPC, as on a full disk; the BVH is first written at
    // the first flush, after the run has started.
    std::os::unix::fs::symlink("/dev/full", take.join("actor.bvh")).unwrap();
    let report_path = tmp.path().join("r.json");
    let out = kdcap(&[
        "run",
        "scenes/default.ron",
        "--headless",
        "--seconds",
        "2",
        "--record",
        text(&take),
        "--report",
        text(&report_path),
    ]);
    // A runtime failure, not bad input.
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("take recording stopped") && stderr.contains("actor.bvh"),
        "{stderr}"
    );
    // The simulation ran to its end and reported.
    let report = read_json(&report_path);
    assert!((report["sim_seconds"].as_f64().unwrap() - 2.0).abs() < 0.01);
}
