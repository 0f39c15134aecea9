//! Third-party readers of a take's exports: every BVH loads in the Python library `pybvh`
//! with the right joints, frames and root motion. Skips (with the reason printed) where
//! python3 or pybvh are missing, unless `CI` is set.

#![expect(clippy::unwrap_used, reason = "tests panic on broken fixtures")]

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use kdcap_mocap::read_bvh_file;
use kdcap_scene::{CommandList, RunOptions};
use kdcap_testkit::testdata::skip;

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

/// The take's glTF, parsed.
fn gltf_json(take: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(take.join(kdcap_take::TAKE_GLTF)).unwrap()).unwrap()
}

/// The names of the nodes of `doc`.
fn node_names(doc: &serde_json::Value) -> Vec<&str> {
    doc["nodes"]
        .as_array()
        .map(|n| n.iter().map(|n| n["name"].as_str().unwrap()).collect())
        .unwrap_or_default()
}

/// The animation channels of `doc` as (node, path).
fn channels(doc: &serde_json::Value) -> Vec<(u64, &str)> {
    doc["animations"][0]["channels"]
        .as_array()
        .map(|c| {
            c.iter()
                .map(|c| {
                    let t = &c["target"];
                    (t["node"].as_u64().unwrap(), t["path"].as_str().unwrap())
                })
                .collect()
        })
        .unwrap_or_default()
}

#[test]
fn exported_gltf_passes_the_khronos_validator_with_its_objects_animated() {
    let Some(modules) = gltf_validator() else {
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    // A sphere on a rope and a capsule pole; a box and two glTF meshes (the stapler's base and
    // arm); no objects at all (the character alone).
    for (scene, objects, ropes) in [
        ("tetherball.ron", vec!["pole", "ball"], vec!["ball rope"]),
        (
            "stapler.ron",
            vec!["plinth", "stapler", "stapler_top"],
            vec![],
        ),
        ("default.ron", vec![], vec![]),
    ] {
        let take = tmp.path().join(scene);
        common::record(scene, 2.0, &take);
        let gltf = take.join(kdcap_take::TAKE_GLTF);
        let report = validate(&modules, &gltf);
        let doc = gltf_json(&take);
        let nodes = node_names(&doc);
        for name in objects.iter().chain(&ropes) {
            assert!(nodes.contains(name), "{scene}: {nodes:?}");
        }
        // One animation: a translation and a rotation channel per object and a scale one
        // more per rope, 241 keys each, beside the character's (its 21 joints' rotations and
        // its root's translation).
        let channels = channels(&doc);
        assert_eq!(
            channels.len(),
            2 * objects.len() + 3 * ropes.len() + 21 + 1,
            "{scene}"
        );
        let animation = &doc["animations"][0];
        for (c, (node, _)) in channels.iter().enumerate() {
            let name = &nodes[*node as usize];
            if objects.contains(name) || ropes.contains(name) {
                let sampler = animation["channels"][c]["sampler"].as_u64().unwrap() as usize;
                let input = animation["samplers"][sampler]["input"].as_u64().unwrap() as usize;
                assert_eq!(doc["accessors"][input]["count"], 241, "{scene}");
            }
        }
        assert_eq!(report["info"]["animationCount"], 1);
        assert_eq!(doc["skins"].as_array().unwrap().len(), 1, "{scene}");
    }
}

#[test]
fn a_tug_of_war_take_holds_both_characters_skinned_and_animated_per_joint() {
    let Some(modules) = gltf_validator() else {
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let take = tmp.path().join("take");
    common::record("tug_of_war.ron", 1.0, &take);
    let report = validate(&modules, &take.join(kdcap_take::TAKE_GLTF));
    assert_eq!(report["issues"]["numErrors"], 0);
    let doc = gltf_json(&take);
    let nodes = node_names(&doc);
    let channels = channels(&doc);
    let skins = doc["skins"].as_array().unwrap();
    assert_eq!(skins.len(), 2, "one skin per character");
    let skinned: Vec<&serde_json::Value> = doc["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|n| n.get("skin").is_some())
        .collect();
    let names: Vec<&str> = skinned
        .iter()
        .map(|n| n["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["red", "blue"]);
    for (s, skin) in skins.iter().enumerate() {
        let joints: Vec<u64> = skin["joints"]
            .as_array()
            .unwrap()
            .iter()
            .map(|j| j.as_u64().unwrap())
            .collect();
        assert!(joints.len() >= 17, "{} joints", joints.len());
        assert_eq!(nodes[joints[0] as usize], "Hips");
        for j in &joints {
            assert!(
                channels.contains(&(*j, "rotation")),
                "skin {s}: joint {} has no rotation channel",
                nodes[*j as usize]
            );
        }
        assert!(channels.contains(&(joints[0], "translation")));
        // The mesh is the mannequin, bound to the skin.
        let mesh = &doc["meshes"][skinned[s]["mesh"].as_u64().unwrap() as usize];
        let attributes = &mesh["primitives"][0]["attributes"];
        for attribute in ["POSITION", "NORMAL", "JOINTS_0", "WEIGHTS_0"] {
            assert!(attributes.get(attribute).is_some(), "{attribute}");
        }
        let binds = skin["inverseBindMatrices"].as_u64().unwrap() as usize;
        assert_eq!(doc["accessors"][binds]["count"], joints.len());
    }
    // 1 s at the stand-in's 120 Hz: 121 keys per joint.
    let input = doc["animations"][0]["samplers"][0]["input"]
        .as_u64()
        .unwrap() as usize;
    assert_eq!(doc["accessors"][input]["count"], 121);
    eprintln!(
        "tug_of_war take glTF: {} skins, joints {:?}, {} channels, validator errors {}",
        skins.len(),
        skins
            .iter()
            .map(|s| s["joints"].as_array().unwrap().len())
            .collect::<Vec<_>>(),
        channels.len(),
        report["issues"]["numErrors"]
    );
}

#[test]
fn a_cmu_clip_take_exports_its_31_joint_skeleton_to_pybvh_and_replays_bit_for_bit() {
    let Some(clip_path) = kdcap_testkit::testdata::shared_data("mocap/cmu/131_02.bvh") else {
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
    // Its glTF skins the mannequin on the same 31 joints, one rotation channel each.
    if let Some(modules) = gltf_validator() {
        validate(&modules, &take.join(kdcap_take::TAKE_GLTF));
        let doc = gltf_json(&take);
        let joints = doc["skins"][0]["joints"].as_array().unwrap().len();
        assert_eq!(joints, 31);
        let rotations = channels(&doc).iter().filter(|c| c.1 == "rotation").count();
        assert_eq!(rotations, 31);
    }
}

#[test]
fn a_centimetre_bvh_loads_in_pybvh_a_hundred_times_larger() {
    if !available("pybvh", "python3", &["-c", "import pybvh"]) {
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let (metres, centimetres) = (tmp.path().join("m"), tmp.path().join("cm"));
    let options = common::for_seconds(0.5);
    for (dir, units) in [
        (&metres, kdcap_take::BvhUnits::Source),
        (&centimetres, kdcap_take::BvhUnits::Centimetres),
    ] {
        let outcome = kdcap_take::run_scene_with_units(
            &common::scene("default.ron"),
            &options,
            &CommandList::default(),
            Some(dir),
            units,
            |e| panic!("write error: {e}"),
        )
        .unwrap();
        outcome.take.unwrap().unwrap();
    }
    let (m, cm) = (
        pybvh_read(&metres.join("actor.bvh")),
        pybvh_read(&centimetres.join("actor.bvh")),
    );
    assert_eq!(m["names"], cm["names"]);
    assert_eq!(m["frames"], cm["frames"]);
    for key in ["root_first", "root_last"] {
        for axis in 0..3 {
            let (a, b) = (
                m[key][axis].as_f64().unwrap(),
                cm[key][axis].as_f64().unwrap(),
            );
            assert!(
                (a * 100.0 - b).abs() < 1e-3 * (1.0 + b.abs()),
                "{key}: {a} m, {b} cm"
            );
        }
    }
    // The take says so, and its replay (recorded again) keeps the unit.
    let contents = kdcap_take::TakeContents::read(&centimetres).unwrap();
    assert_eq!(
        contents.manifest.bvh_units,
        kdcap_take::BvhUnits::Centimetres
    );
    let again = tmp.path().join("again");
    common::replay_into(&centimetres, &again);
    assert!(
        std::fs::read(centimetres.join("actor.bvh")).unwrap()
            == std::fs::read(again.join("actor.bvh")).unwrap()
    );
}
