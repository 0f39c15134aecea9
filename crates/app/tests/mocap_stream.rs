//! `kdcap mocap stream` run as the built binary against real receivers on loopback: every frame
//! of the file arrives, in order, with the file's pose (kdcap packets bit for bit, VMC within
//! float rounding); bad arguments exit with code 2 and a message, never a panic.

#[expect(dead_code, reason = "these tests use only some of the shared helpers")]
mod common;

use std::path::Path;
use std::time::{Duration, Instant};

use kdcap_mocap::udp::UdpReceiver;
use kdcap_mocap::units::UnitScale;
use kdcap_mocap::vmc::{VmcConfig, VmcReceiver};
use kdcap_mocap::{Clip, ClockSync, LiveSource, Sample, SampleBuffer, read_bvh_file};

use common::kdcap;

/// Three joints, four frames at 100 Hz, in centimetres.
const CLIP: &str = "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n\tJOINT Head\n\t{\n\t\tOFFSET 0 60 0\n\t\tCHANNELS 3 Zrotation Yrotation Xrotation\n\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 20 0\n\t\t}\n\t}\n\tJOINT Foot\n\t{\n\t\tOFFSET 0 -90 0\n\t\tCHANNELS 3 Zrotation Yrotation Xrotation\n\t}\n}\nMOTION\nFrames: 4\nFrame Time: 0.01\n0 90 0 0 0 0 0 0 0 0 0 0\n1 91 1 0 90 0 10 0 0 0 0 5\n2 92 2 0 180 0 20 0 0 0 3 0\n3 93 3 5 10 15 30 -20 10 0 0 0\n";

fn clip_file(dir: &Path) -> (std::path::PathBuf, Clip) {
    let path = dir.join("clip.bvh");
    std::fs::write(&path, CLIP).expect("temp file is writable");
    let clip = read_bvh_file(&path).expect("the test clip parses");
    (path, clip)
}

/// Polls `source` until `count` samples arrived (or a few seconds passed).
fn receive(source: &mut dyn LiveSource, count: usize) -> Vec<Sample> {
    let mut out = SampleBuffer::new();
    let deadline = Instant::now() + Duration::from_secs(5);
    while out.len() < count && Instant::now() < deadline {
        source.poll(0.0, &mut out);
        std::thread::sleep(Duration::from_millis(1));
    }
    out.to_vec()
}

#[test]
fn kdcap_format_delivers_every_frame_exactly() {
    let dir = tempfile::tempdir().unwrap();
    let (file, clip) = clip_file(dir.path());
    let mut receiver =
        UdpReceiver::bind("127.0.0.1:0", clip.skeleton().clone(), ClockSync::Shared).unwrap();
    let to = receiver.local_addr().unwrap().to_string();
    let out = kdcap(&["mocap", "stream", file.to_str().unwrap(), "--to", &to]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        String::from_utf8_lossy(&out.stdout).trim(),
        format!("sent 4 frames to {to}")
    );
    let samples = receive(&mut receiver, 4);
    let sequences: Vec<u64> = samples.iter().map(|s| s.sequence).collect();
    assert_eq!(sequences, [0, 1, 2, 3]);
    for (k, sample) in samples.iter().enumerate() {
        assert_eq!(sample.pose, clip.pose(k), "frame {k}");
    }
    // Frames were paced at the file's 100 Hz.
    let span = samples[3].capture_time_s - samples[0].capture_time_s;
    assert!((span - 0.03).abs() < 1e-9, "{span}");
    assert_eq!(receiver.source_counters().malformed, 0);
}

#[test]
fn vmc_format_delivers_rotations_and_root_in_metres() {
    let dir = tempfile::tempdir().unwrap();
    let (file, clip) = clip_file(dir.path());
    let scale = UnitScale::detect(clip.skeleton());
    let config = VmcConfig {
        skeleton_units_per_metre: (1.0 / scale.metres_per_unit) as f32,
        ..VmcConfig::default()
    };
    let mut receiver = VmcReceiver::bind("127.0.0.1:0", clip.skeleton().clone(), config).unwrap();
    let to = receiver.local_addr().unwrap().to_string();
    let out = kdcap(&[
        "mocap",
        "stream",
        file.to_str().unwrap(),
        "--to",
        &to,
        "--format",
        "vmc",
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let samples = receive(&mut receiver, 4);
    assert_eq!(samples.len(), 4);
    for (k, sample) in samples.iter().enumerate() {
        let expected = clip.pose(k);
        for (got, want) in sample.pose.rotations.iter().zip(&expected.rotations) {
            assert!(
                got.dot(*want).abs() > 1.0 - 1e-6,
                "frame {k}: {got} vs {want}"
            );
        }
        let root_error = sample.pose.translations[0].distance(expected.translations[0]);
        assert!(root_error < 1e-3, "frame {k}: {root_error}");
    }
}

#[test]
fn resampling_changes_the_frame_count() {
    let dir = tempfile::tempdir().unwrap();
    let (file, clip) = clip_file(dir.path());
    let mut receiver =
        UdpReceiver::bind("127.0.0.1:0", clip.skeleton().clone(), ClockSync::Shared).unwrap();
    let to = receiver.local_addr().unwrap().to_string();
    let out = kdcap(&[
        "mocap",
        "stream",
        file.to_str().unwrap(),
        "--to",
        &to,
        "--rate",
        "200",
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let expected = clip.resampled(200.0).unwrap().frame_count();
    assert!(expected > 4);
    assert_eq!(receive(&mut receiver, expected).len(), expected);
}

#[test]
fn streaming_to_nobody_is_not_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let (file, _) = clip_file(dir.path());
    // A port that was free a moment ago: the receiver may simply not be up yet.
    let port = std::net::UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let to = format!("127.0.0.1:{port}");
    for format in ["kdcap", "vmc"] {
        let args = [
            "mocap",
            "stream",
            file.to_str().unwrap(),
            "--to",
            &to,
            "--format",
            format,
        ];
        let out = kdcap(&args);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

#[test]
fn bad_arguments_exit_2_with_a_message() {
    let dir = tempfile::tempdir().unwrap();
    let (file, _) = clip_file(dir.path());
    let file = file.to_str().unwrap();
    for args in [
        vec!["mocap", "stream", file, "--to", "not-an-address"],
        vec![
            "mocap",
            "stream",
            file,
            "--to",
            "127.0.0.1:9",
            "--rate",
            "-5",
        ],
        vec![
            "mocap",
            "stream",
            file,
            "--to",
            "127.0.0.1:9",
            "--format",
            "midi",
        ],
        vec![
            "mocap",
            "stream",
            "/no/such/file.bvh",
            "--to",
            "127.0.0.1:9",
        ],
    ] {
        let out = kdcap(&args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(!stderr.trim().is_empty(), "{args:?}");
    }
    let garbage = dir.path().join("garbage.bvh");
    std::fs::write(&garbage, b"\x00\xffnot a bvh").unwrap();
    let out = kdcap(&[
        "mocap",
        "stream",
        garbage.to_str().unwrap(),
        "--to",
        "127.0.0.1:9",
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr.starts_with(garbage.to_str().unwrap()), "{stderr}");
}
