//! Every shipped script survives synth → BVH → read back with the same forward kinematics
//! (1e-6 m), and the third-party `pybvh` library reads the BVH with the right joints and frame
//! count and computes the same world joint positions (1e-4 × height).

mod common;

use std::path::Path;
use std::process::Command;

use kdcap_mocap::{Clip, parse_bvh, to_bvh_string};
use kdcap_performer::{JOINT_NAMES, Performance};

const RATE_HZ: f64 = 120.0;
const HEIGHT_M: f32 = 1.75;

fn clip_of(performance: &Performance) -> Clip {
    let poses = performance.sample(RATE_HZ);
    Clip::from_poses(performance.skeleton().clone(), 1.0 / RATE_HZ, &poses)
        .expect("the poses make a clip")
}

#[test]
fn synth_to_bvh_and_back_keeps_the_forward_kinematics() {
    for path in common::scripts() {
        let performance = Performance::from_file(&path, HEIGHT_M).unwrap();
        let text = to_bvh_string(&clip_of(&performance));
        let back = parse_bvh(&text).unwrap();
        assert_eq!(
            back.skeleton(),
            performance.skeleton(),
            "{}",
            path.display()
        );
        let poses = performance.sample(RATE_HZ);
        assert_eq!(back.frame_count(), poses.len());
        let mut worst = 0.0_f32;
        for (f, pose) in poses.iter().enumerate() {
            let ours = pose.forward_kinematics(performance.skeleton());
            let read = back.pose(f).forward_kinematics(back.skeleton());
            for (a, b) in ours.positions.iter().zip(&read.positions) {
                worst = worst.max(a.distance(*b));
            }
        }
        println!(
            "{}: worst FK difference after the round trip {worst:e} m",
            path.display()
        );
        assert!(worst < 1.0e-6, "{}: {worst} m", path.display());
    }
}

/// Whether python3 with pybvh is here; without it the test is skipped, except under CI.
fn pybvh_available() -> bool {
    let ok = Command::new("python3")
        .args(["-c", "import pybvh"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !ok {
        assert!(
            std::env::var_os("CI").is_none(),
            "CI is set but python3 with pybvh is missing (pip install pybvh)"
        );
        println!("skipped: python3 with pybvh is not installed");
    }
    ok
}

#[derive(serde::Deserialize)]
struct PybvhFk {
    joints: Vec<String>,
    frames: usize,
    frame_time: f64,
    positions: Vec<f64>,
}

fn pybvh_fk(file: &Path) -> PybvhFk {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/pybvh_fk.py");
    let out = Command::new("python3")
        .arg(script)
        .arg(file)
        .output()
        .expect("python3 runs");
    assert!(
        out.status.success(),
        "pybvh failed on {}: {}",
        file.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("the script prints JSON")
}

#[test]
fn pybvh_reads_every_script_with_the_same_joints_frames_and_fk() {
    if !pybvh_available() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    for path in common::scripts() {
        let performance = Performance::from_file(&path, HEIGHT_M).unwrap();
        let file = dir
            .path()
            .join(path.file_name().unwrap())
            .with_extension("bvh");
        kdcap_mocap::write_bvh_file(&clip_of(&performance), &file).unwrap();
        let theirs = pybvh_fk(&file);
        let poses = performance.sample(RATE_HZ);
        assert_eq!(theirs.joints, JOINT_NAMES, "{}", path.display());
        assert_eq!(theirs.frames, poses.len(), "{}", path.display());
        assert!((theirs.frame_time - 1.0 / RATE_HZ).abs() < 1.0e-12);
        let joints = JOINT_NAMES.len();
        assert_eq!(theirs.positions.len(), poses.len() * joints * 3);
        let mut worst = 0.0_f64;
        for (f, pose) in poses.iter().enumerate() {
            let ours = pose.forward_kinematics(performance.skeleton());
            for (j, p) in ours.positions.iter().enumerate() {
                let k = (f * joints + j) * 3;
                let d = (f64::from(p.x) - theirs.positions[k]).powi(2)
                    + (f64::from(p.y) - theirs.positions[k + 1]).powi(2)
                    + (f64::from(p.z) - theirs.positions[k + 2]).powi(2);
                worst = worst.max(d.sqrt());
            }
        }
        println!(
            "{}: worst difference from pybvh {worst:e} m",
            path.display()
        );
        assert!(
            worst < 1.0e-4 * f64::from(HEIGHT_M),
            "{}: {worst} m",
            path.display()
        );
    }
}
