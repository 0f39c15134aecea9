//! Acceptance: VMC interop with a third-party OSC implementation. `vmc_sender.py` (python-osc)
//! sends VMC frames — bundled, loose, and nested — over loopback to the [`VmcReceiver`]; every
//! frame must come out as one sample whose rotations match the sent ones within 1e-5 after the
//! documented Unity → kdcap conversion.

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use glam::{Quat, Vec3, Vec4};
use kdcap_mocap::vmc::{VmcConfig, VmcReceiver};
use kdcap_mocap::{Joint, LiveSource, SampleBuffer, Skeleton};

const FRAMES: usize = 30;

/// The stand-in performer's joint names (a subset): Mixamo-like, mapped by the bone table.
fn skeleton() -> Skeleton {
    let joints = [
        ("Hips", None),
        ("Spine", Some(0)),
        ("Chest", Some(1)),
        ("Neck", Some(2)),
        ("Head", Some(3)),
        ("LeftShoulder", Some(2)),
        ("LeftArm", Some(5)),
        ("LeftForeArm", Some(6)),
        ("LeftHand", Some(7)),
        ("RightUpLeg", Some(0)),
        ("RightLeg", Some(9)),
        ("RightFoot", Some(10)),
        ("RightToe", Some(11)),
    ];
    Skeleton {
        joints: joints
            .iter()
            .map(|&(name, parent)| Joint {
                name: name.into(),
                parent,
                offset: Vec3::new(0.0, 0.1, 0.0),
                channels: vec![],
                end_site: None,
            })
            .collect(),
    }
}

fn python_osc_available() -> bool {
    Command::new("python3")
        .args(["-c", "import pythonosc"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

fn vec3(v: &serde_json::Value) -> Vec3 {
    let f = |i: usize| v[i].as_f64().expect("a number") as f32;
    Vec3::new(f(0), f(1), f(2))
}

fn quat(v: &serde_json::Value) -> Quat {
    let f = |i: usize| v[i].as_f64().expect("a number") as f32;
    Quat::from_xyzw(f(0), f(1), f(2), f(3))
}

/// Max component difference of two rotations, q and −q being the same.
fn rotation_error(a: Quat, b: Quat) -> f32 {
    let b = if a.dot(b) < 0.0 { -b } else { b };
    (Vec4::from(a) - Vec4::from(b)).abs().max_element()
}

#[test]
fn python_osc_vmc_frames_arrive_with_their_rotations() {
    if !python_osc_available() {
        assert!(
            std::env::var_os("CI").is_none(),
            "python3 with python-osc is required in CI (pip install python-osc)"
        );
        eprintln!("skipped: python3 with python-osc not available (pip install python-osc)");
        return;
    }
    let config = VmcConfig::default();
    let mut receiver =
        VmcReceiver::bind("127.0.0.1:0", skeleton(), config).expect("bind VMC receiver");
    let port = receiver.local_addr().unwrap().port();
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/vmc_sender.py");
    let mut child = Command::new("python3")
        .args([
            script,
            "127.0.0.1",
            &port.to_string(),
            &FRAMES.to_string(),
            "7",
        ])
        .stdout(Stdio::piped())
        .spawn()
        .expect("spawn python3");

    let mut samples = SampleBuffer::new();
    let deadline = Instant::now() + Duration::from_secs(30);
    let mut exited = None;
    while samples.len() < FRAMES && Instant::now() < deadline {
        receiver.poll(0.0, &mut samples);
        if exited.is_none() {
            exited = child.try_wait().unwrap();
        } else if samples.len() < FRAMES {
            std::thread::sleep(Duration::from_millis(5));
        }
        std::thread::sleep(Duration::from_millis(1));
    }
    let output = child.wait_with_output().expect("python3 output");
    assert!(output.status.success(), "vmc_sender.py failed");
    let sent: serde_json::Value = serde_json::from_slice(&output.stdout).expect("sender JSON");
    let frames = sent["frames"].as_array().unwrap();
    assert_eq!(frames.len(), FRAMES);
    assert_eq!(samples.len(), FRAMES, "one sample per VMC frame");
    assert_eq!(receiver.source_counters().malformed, 0);

    let map = receiver.bone_map().clone();
    let axes = config.axes;
    for (k, (sample, frame)) in samples.iter().zip(frames).enumerate() {
        assert_eq!(sample.sequence, k as u64);
        let bones = frame["bones"].as_object().unwrap();
        assert_eq!(bones.len(), 13);
        for (bone, q) in bones {
            let joint = map
                .joint_for_bone(bone)
                .unwrap_or_else(|| panic!("{bone} unmapped"));
            let expected = axes.rotation(quat(q));
            let got = sample.pose.rotations[joint];
            let err = rotation_error(got, expected);
            assert!(
                err <= 1e-5,
                "frame {k} bone {bone}: {got} vs {expected} ({err})"
            );
        }
        // Root/Pos (identity rotation) composed with the Hips bone's position.
        let root = axes.position(vec3(&frame["root"])) + axes.position(vec3(&frame["hips"]));
        let got = sample.pose.translations[0];
        assert!(
            got.distance(root) <= 1e-5,
            "frame {k}: root {got} vs {root}"
        );
    }
}
