//! `kdcap mocap stream` run as the built binary against real receivers on loopback: every frame
//! of the file arrives, in order, with the file's pose (kdcap packets bit for bit, VMC within
//! float rounding); VMC frames of 21- and 31-joint skeletons are split into datagrams of at
//! most 1472 bytes that a receiver reassembles; bad arguments exit with code 2 and a message,
//! never a panic.

#![expect(clippy::unwrap_used, reason = "test helpers panic on broken fixtures")]

#[expect(dead_code, reason = "these tests use only some of the shared helpers")]
mod common;

use std::net::UdpSocket;
use std::path::Path;
use std::time::{Duration, Instant};

use kdcap_mocap::osc::{OscPacket, parse_packet};
use kdcap_mocap::udp::UdpReceiver;
use kdcap_mocap::units::UnitScale;
use kdcap_mocap::vmc::{BONE_ADDRESS, MAX_DATAGRAM_BYTES, OK_ADDRESS, VmcConfig, VmcReceiver};
use kdcap_mocap::{
    Clip, ClockSync, LiveSource, Sample, SampleBuffer, read_bvh_file, write_bvh_file,
};
use kdcap_testkit::testdata::shared_data;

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

/// The receiver settings for `clip` (its detected unit), and that unit.
fn vmc_config_for(clip: &Clip) -> (VmcConfig, UnitScale) {
    let scale = UnitScale::detect(clip.skeleton());
    let config = VmcConfig {
        skeleton_units_per_metre: (1.0 / scale.metres_per_unit) as f32,
        ..VmcConfig::default()
    };
    (config, scale)
}

/// Runs `kdcap mocap stream FILE --to TO --format vmc` to its end.
fn stream_vmc(file: &Path, to: &str) -> std::process::Output {
    kdcap(&[
        "mocap",
        "stream",
        file.to_str().unwrap(),
        "--to",
        to,
        "--format",
        "vmc",
    ])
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
    let (config, _) = vmc_config_for(&clip);
    let mut receiver = VmcReceiver::bind("127.0.0.1:0", clip.skeleton().clone(), config).unwrap();
    let to = receiver.local_addr().unwrap().to_string();
    let out = stream_vmc(&file, &to);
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

/// The first `frames` frames of the BVH file `source`, written to `dir/name` at 100 Hz.
fn short_clip(source: &Path, frames: usize, dir: &Path, name: &str) -> (std::path::PathBuf, Clip) {
    let clip = read_bvh_file(source).unwrap();
    let poses: Vec<_> = (0..frames).map(|k| clip.pose(k)).collect();
    let short = Clip::from_poses(clip.skeleton().clone(), 0.01, &poses).unwrap();
    let path = dir.join(name);
    write_bvh_file(&short, &path).unwrap();
    let written = read_bvh_file(&path).unwrap();
    (path, written)
}

/// Streams `file` as VMC with the built binary to a plain socket and returns every datagram.
fn vmc_datagrams(file: &Path) -> Vec<Vec<u8>> {
    let socket = UdpSocket::bind("127.0.0.1:0").unwrap();
    let to = socket.local_addr().unwrap().to_string();
    let out = stream_vmc(file, &to);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    socket.set_nonblocking(true).unwrap();
    let mut datagrams = Vec::new();
    let mut buffer = vec![0_u8; 65536];
    while let Ok(len) = socket.recv(&mut buffer) {
        datagrams.push(buffer[..len].to_vec());
    }
    datagrams
}

/// VMC frames go out in datagrams of at most 1472 bytes (an Ethernet frame's UDP payload),
/// each an OSC bundle the project's decoder reads, a frame's first opening and its last ending
/// with `/VMC/Ext/OK`; a VMC receiver given those datagrams puts every frame's full pose back
/// together.
/// Returns the bones sent per frame.
fn assert_vmc_frames_fit_and_reassemble(file: &Path, clip: &Clip) -> usize {
    let datagrams = vmc_datagrams(file);
    let frames = clip.frame_count();
    // More than one datagram per frame: these skeletons don't fit in one.
    assert!(datagrams.len() > frames, "{} datagrams", datagrams.len());
    let (mut oks, mut bones) = (0, 0);
    for datagram in &datagrams {
        assert!(
            datagram.len() <= MAX_DATAGRAM_BYTES,
            "a {} B datagram",
            datagram.len()
        );
        let OscPacket::Bundle(bundle) = parse_packet(datagram).unwrap() else {
            panic!("not a bundle");
        };
        for element in bundle.elements() {
            if let OscPacket::Message(m) = element.unwrap() {
                oks += usize::from(m.address() == OK_ADDRESS);
                bones += usize::from(m.address() == BONE_ADDRESS);
            }
        }
    }
    // One opens each frame (telling the receiver that OK ends frames), one ends it.
    assert_eq!(oks, 2 * frames);
    // Re-sent from a loopback socket, in order, to a receiver on the clip's skeleton.
    let (config, scale) = vmc_config_for(clip);
    let mut receiver = VmcReceiver::bind("127.0.0.1:0", clip.skeleton().clone(), config).unwrap();
    let relay = UdpSocket::bind("127.0.0.1:0").unwrap();
    relay.connect(receiver.local_addr().unwrap()).unwrap();
    for datagram in &datagrams {
        relay.send(datagram).unwrap();
    }
    let samples = receive(&mut receiver, frames);
    assert_eq!(samples.len(), frames);
    let mapped: Vec<usize> = (0..clip.skeleton().joint_count())
        .filter(|&j| receiver.bone_map().bone_for_joint(j).is_some())
        .collect();
    assert!(mapped.len() >= 15, "{} joints mapped", mapped.len());
    for (k, sample) in samples.iter().enumerate() {
        let expected = clip.pose(k);
        for &j in &mapped {
            let (got, want) = (sample.pose.rotations[j], expected.rotations[j]);
            assert!(
                got.dot(want).abs() > 1.0 - 1e-5,
                "frame {k} joint {j}: {got} vs {want}"
            );
        }
        let root_error = sample.pose.translations[0].distance(expected.translations[0]);
        assert!(
            root_error < 1e-3 / scale.metres_per_unit as f32,
            "frame {k}: {root_error}"
        );
    }
    eprintln!(
        "{frames} frames of {} bones in {} datagrams of at most {} B",
        bones / frames,
        datagrams.len(),
        datagrams.iter().map(Vec::len).max().unwrap_or(0)
    );
    bones / frames
}

#[test]
fn vmc_frames_of_the_built_in_skeleton_fit_ethernet_datagrams() {
    let dir = tempfile::tempdir().unwrap();
    let full = dir.path().join("synth.bvh");
    let script = common::workspace().join("assets/performances/default.ron");
    let out = kdcap(&[
        "mocap",
        "synth",
        script.to_str().unwrap(),
        "--out",
        full.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (file, clip) = short_clip(&full, 12, dir.path(), "synth-short.bvh");
    assert_eq!(clip.skeleton().joint_count(), 21);
    assert_eq!(assert_vmc_frames_fit_and_reassemble(&file, &clip), 21);
}

#[test]
fn vmc_frames_of_a_cmu_skeleton_fit_ethernet_datagrams() {
    let Some(cmu) = shared_data("mocap/cmu/131_02.bvh") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let (file, clip) = short_clip(&cmu, 12, dir.path(), "cmu-short.bvh");
    assert_eq!(clip.skeleton().joint_count(), 31);
    assert_eq!(assert_vmc_frames_fit_and_reassemble(&file, &clip), 31);
}
