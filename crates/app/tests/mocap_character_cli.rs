//! `kdcap mocap character` run as the built binary on real skeletons: the JSON lists the
//! segments and totals; a skeleton without a body exits 2 naming the missing segments.

#[expect(dead_code, reason = "these tests use only some of the shared helpers")]
mod common;

use kdcap_testkit::testdata::shared_data;

use common::kdcap;

#[test]
fn character_json_lists_segments_and_totals() {
    let Some(file) = shared_data("mocap/cmu/131_01.bvh") else {
        return;
    };
    let file = file.to_str().unwrap().to_owned();
    let out = kdcap(&[
        "mocap",
        "character",
        &file,
        "--mass",
        "80",
        "--scale",
        "2",
        "--json",
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(report["segment_count"], 18);
    assert_eq!(report["joint_count"], 17);
    let total = report["total_mass_kg"].as_f64().unwrap();
    assert!((total - 640.0).abs() < 1e-6, "{total}");
    let segments = report["segments"].as_array().unwrap();
    let chest = segments.iter().find(|s| s["name"] == "chest").unwrap();
    assert_eq!(
        chest["driving_joints"],
        serde_json::json!(["Chest", "Chest2"])
    );
    assert_eq!(chest["parent"], "abdomen");
    let sum: f64 = segments
        .iter()
        .map(|s| s["mass_kg"].as_f64().unwrap())
        .sum();
    assert!((sum - total).abs() < 1e-6);
    assert!(
        segments
            .iter()
            .all(|s| s["length_m"].as_f64().unwrap() > 0.0)
    );
}

#[test]
fn a_skeleton_without_a_body_exits_2_naming_the_missing_segments() {
    let Some(file) = shared_data("mocap/fixtures/pybvh_full_precision_frame_time.bvh") else {
        return;
    };
    let out = kdcap(&["mocap", "character", file.to_str().unwrap(), "--json"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("lacks segments"), "{err}");
    assert!(
        err.contains("left_thigh") && err.contains("right_hand"),
        "{err}"
    );
    let bad = kdcap(&["mocap", "character", file.to_str().unwrap(), "--mass=-3"]);
    assert_eq!(bad.status.code(), Some(2));
}
