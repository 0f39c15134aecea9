//! Third-party readers of a take's exports: every BVH loads in the Python library `pybvh`
//! with the right joints, frames and root motion. Skips (with the reason printed) where
//! python3 or pybvh are missing, unless `CI` is set.

#![expect(clippy::unwrap_used, reason = "tests panic on broken fixtures")]

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use kdcap_mocap::read_bvh_file;
use kdcap_mocap::testdata::skip;
use kdcap_scene::{CommandList, RunOptions};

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
        skip(&format!(
            "{what} is not available (`{program} {}` failed)",
            args.join(" ")
        ));
    }
    ok
}

/// What `pybvh` reads from the BVH file `bvh` (joints, names, frames, frame time, first and
/// last root translation: see `tests/pybvh_check.py`).
fn pybvh_read(bvh: &Path) -> serde_json::Value {
    let out = Command::new("python3")
        .arg(here().join("tests/pybvh_check.py"))
        .arg(bvh)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn exported_bvh_loads_in_pybvh_with_the_right_joints_frames_and_root() {
    if !available("pybvh", "python3", &["-c", "import pybvh"]) {
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let take = tmp.path().join("take");
    common::record("default.ron", 2.0, &take);
    let bvh = take.join("actor.bvh");
    let read = pybvh_read(&bvh);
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

/// The `node_modules` folder holding `gltf-validator`: `KDCAP_NODE_MODULES`, else
/// `crates/take/tests/node_modules` (where CI installs it); `None` (with the reason printed)
/// when node or the validator are missing, a failure under CI.
fn gltf_validator() -> Option<PathBuf> {
    if !available("node", "node", &["--version"]) {
        return None;
    }
    let dir = std::env::var_os("KDCAP_NODE_MODULES")
        .map_or_else(|| here().join("tests/node_modules"), PathBuf::from);
    if dir.join("gltf-validator").is_dir() {
        return Some(dir);
    }
    skip(&format!(
        "gltf-validator is not installed in {} (npm install --prefix crates/take/tests gltf-validator, or set KDCAP_NODE_MODULES)",
        dir.display()
    ));
    None
}

/// Validates `gltf` with the Khronos validator; returns its report.
fn validate(modules: &Path, gltf: &Path) -> serde_json::Value {
    let out = Command::new("node")
        .arg(here().join("tests/gltf_validate.js"))
        .arg(modules)
        .arg(gltf)
        .output()
        .unwrap();
    let report: serde_json::Value = serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&out.stderr)));
    assert!(
        out.status.success() && report["issues"]["numErrors"] == 0,
        "{}: {:#}",
        gltf.display(),
        report["issues"]
    );
    let issues = &report["issues"];
    #[expect(
        clippy::print_stderr,
        reason = "the validator's summary, for the record"
    )]
    {
        eprintln!(
            "{}: {} errors, {} warnings, {} infos, {} hints; {:?}",
            gltf.display(),
            issues["numErrors"],
            issues["numWarnings"],
            issues["numInfos"],
            issues["numHints"],
            issues["messages"]
                .as_array()
                .map(|m| m.iter().map(|m| m["code"].to_string()).collect::<Vec<_>>())
        );
    }
    report
}

#[test]
fn exported_gltf_passes_the_khronos_validator_with_its_objects_animated() {
    let Some(modules) = gltf_validator() else {
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    // A sphere on a rope and a capsule pole; a box and two glTF meshes (the stapler's base and
    // arm); no objects at all.
    for (scene, objects) in [
        ("tetherball.ron", vec!["pole", "ball"]),
        ("stapler.ron", vec!["plinth", "stapler", "stapler_top"]),
        ("default.ron", vec![]),
    ] {
        let take = tmp.path().join(scene);
        common::record(scene, 2.0, &take);
        let gltf = take.join("objects.gltf");
        let report = validate(&modules, &gltf);
        let doc: serde_json::Value =
            serde_json::from_slice(&std::fs::read(&gltf).unwrap()).unwrap();
        let nodes: Vec<&str> = doc["nodes"]
            .as_array()
            .map(|n| n.iter().map(|n| n["name"].as_str().unwrap()).collect())
            .unwrap_or_default();
        for name in &objects {
            assert!(nodes.contains(name), "{scene}: {nodes:?}");
        }
        if scene == "default.ron" {
            assert!(nodes.is_empty() && doc.get("animations").is_none());
            continue;
        }
        // One animation, a translation and a rotation channel per object, 241 keys each.
        let animation = &doc["animations"][0];
        assert_eq!(
            animation["channels"].as_array().unwrap().len(),
            2 * nodes.len()
        );
        let input = animation["samplers"][0]["input"].as_u64().unwrap() as usize;
        assert_eq!(doc["accessors"][input]["count"], 241, "{scene}");
        assert_eq!(report["info"]["animationCount"], 1);
    }
}

#[test]
fn a_cmu_clip_take_exports_its_31_joint_skeleton_to_pybvh_and_replays_bit_for_bit() {
    let Some(clip_path) = kdcap_mocap::testdata::shared_data("mocap/cmu/131_02.bvh") else {
        return;
    };
    if !available("pybvh", "python3", &["-c", "import pybvh"]) {
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let (take, again) = (tmp.path().join("take"), tmp.path().join("again"));
    let options = RunOptions {
        clips: vec![clip_path.clone()],
        ..common::for_seconds(2.0)
    };
    let recorded = common::record_with("default.ron", &options, &CommandList::default(), &take);
    let input = read_bvh_file(&clip_path).unwrap();
    let read = pybvh_read(&take.join("actor.bvh"));
    // The input skeleton, exactly: CMU's joints, its offsets and channels; at its 120 Hz.
    let exported = read_bvh_file(take.join("actor.bvh")).unwrap();
    assert_eq!(input.skeleton().joint_count(), 31);
    assert_eq!(exported.skeleton(), input.skeleton());
    assert_eq!(read["joints"], input.skeleton().joint_count());
    assert_eq!(read["frames"], 241);
    assert!((exported.frame_time_s() - input.frame_time_s()).abs() < 1e-9);
    let replayed = common::replay_into(&take, &again);
    assert_eq!(replayed.report.state_hash, recorded.report.state_hash);
    assert!(
        std::fs::read(take.join("actor.bvh")).unwrap()
            == std::fs::read(again.join("actor.bvh")).unwrap()
    );
}
