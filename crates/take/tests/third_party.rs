//! Third-party readers of a take's exports: every BVH loads in the Python library `pybvh`
//! with the right joints, frames and root motion. Skips (with the reason printed) where
//! python3 or pybvh are missing, unless `CI` is set.

#![expect(clippy::unwrap_used, reason = "tests panic on broken fixtures")]

use std::path::{Path, PathBuf};
use std::process::Command;

use kdcap_mocap::read_bvh_file;
use kdcap_scene::{CommandList, RunOptions};
use kdcap_take::run_scene;

fn here() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).to_owned()
}

/// Whether `program args…` runs and exits 0; otherwise skips (prints why) or, under CI, fails.
fn available(what: &str, program: &str, args: &[&str]) -> bool {
    let ok = Command::new(program)
        .args(args)
        .output()
        .is_ok_and(|o| o.status.success());
    if !ok {
        let reason = format!(
            "{what} is not available (`{program} {}` failed)",
            args.join(" ")
        );
        assert!(
            std::env::var_os("CI").is_none(),
            "{reason}; CI is set, so this is a failure"
        );
        #[expect(clippy::print_stderr, reason = "tests report why they skip")]
        {
            eprintln!("skipping: {reason}");
        }
    }
    ok
}

#[test]
fn exported_bvh_loads_in_pybvh_with_the_right_joints_frames_and_root() {
    if !available("pybvh", "python3", &["-c", "import pybvh"]) {
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let take = tmp.path().join("take");
    let options = RunOptions {
        seconds: Some(2.0),
        ..RunOptions::default()
    };
    let scene = here().join("../../scenes/default.ron");
    let outcome = run_scene(
        &scene,
        &options,
        &CommandList::default(),
        Some(&take),
        |e| panic!("{e}"),
    )
    .unwrap();
    outcome.take.unwrap().unwrap();
    let bvh = take.join("actor.bvh");
    let out = Command::new("python3")
        .arg(here().join("tests/pybvh_check.py"))
        .arg(&bvh)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let read: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let clip = read_bvh_file(&bvh).unwrap();
    let names: Vec<&str> = clip
        .skeleton()
        .joints
        .iter()
        .map(|j| j.name.as_str())
        .collect();
    assert_eq!(read["joints"], clip.skeleton().joint_count());
    assert_eq!(read["names"], serde_json::json!(names));
    assert_eq!(read["frames"], 241);
    assert_eq!(read["frames"], clip.frame_count());
    assert!((read["frame_time"].as_f64().unwrap() - 1.0 / 120.0).abs() < 1e-9);
    for (key, frame) in [("root_first", 0), ("root_last", clip.frame_count() - 1)] {
        let ours = clip.pose(frame).root_translation();
        let theirs = &read[key];
        for (axis, v) in ours.to_array().iter().enumerate() {
            let t = theirs[axis].as_f64().unwrap();
            assert!(
                (f64::from(*v) - t).abs() < 1e-5,
                "{key}[{axis}]: {v} vs {t}"
            );
        }
    }
}
