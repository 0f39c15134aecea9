//! `kdcap mocap info|export|convert` run as the built binary: real files in, real files out;
//! bad files exit with code 2 and one line `FILE:LINE:COL: message`, never a panic (101).

#[expect(dead_code, reason = "these tests use only some of the shared helpers")]
mod common;

use std::path::Path;
use std::process::Output;

use kdcap_testkit::testdata::shared_data;

use common::kdcap;

fn stdout(output: &Output) -> String {
    String::from_utf8(output.stdout.clone()).expect("UTF-8 stdout")
}

fn stderr(output: &Output) -> String {
    String::from_utf8(output.stderr.clone()).expect("UTF-8 stderr")
}

fn path_str(path: &Path) -> &str {
    path.to_str().expect("UTF-8 path")
}

const SMALL: &str = "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n\tJOINT Head\n\t{\n\t\tOFFSET 0 60 0\n\t\tCHANNELS 3 Zrotation Yrotation Xrotation\n\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 20 0\n\t\t}\n\t}\n\tJOINT Foot\n\t{\n\t\tOFFSET 0 -90 0\n\t\tCHANNELS 3 Zrotation Yrotation Xrotation\n\t}\n}\nMOTION\nFrames: 3\nFrame Time: 0.0417083750417\n0 90 0 0 0 0 0 0 0 0 0 0\n1 91 1 0 90 0 10 0 0 0 0 0\n2 92 2 0 180 0 20 0 0 0 0 0\n";

fn small_file(dir: &Path) -> std::path::PathBuf {
    let path = dir.join("small.bvh");
    std::fs::write(&path, SMALL).expect("temp file is writable");
    path
}

#[test]
fn info_reports_joints_frames_frame_time_units_and_height() {
    let dir = tempfile::tempdir().unwrap();
    let file = small_file(dir.path());
    let out = kdcap(&["mocap", "info", path_str(&file)]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(text.contains("joints: 3 (Hips, Head, Foot)"), "{text}");
    assert!(text.contains("frames: 3"), "{text}");
    assert!(text.contains("frame time: 0.0417083750417 s"), "{text}");
    // 170 units tall: centimetres, 1.7 m.
    assert!(
        text.contains("unit scale: 0.01 m per unit (cm, detected)"),
        "{text}"
    );
    assert!(text.contains("standing height: 1.700 m"), "{text}");

    let out = kdcap(&["mocap", "info", path_str(&file), "--json", "--units", "in"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let json: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
    assert_eq!(json["frames"], 3);
    assert_eq!(json["joint_count"], 3);
    assert_eq!(json["frame_time_s"], 0.041_708_375_041_7);
    assert_eq!(json["joints"][1]["name"], "Head");
    assert_eq!(json["joints"][1]["parent"], "Hips");
    assert_eq!(json["unit_scale"]["unit"], "in");
    assert_eq!(json["unit_scale"]["detected"], false);
    let height = json["standing_height_m"].as_f64().unwrap();
    assert!((height - 170.0 * 0.0254).abs() < 1e-4, "{height}");
}

#[test]
fn info_detects_cmu_units_and_metres_on_the_shared_clips() {
    let (Some(raw), Some(scaled)) = (
        shared_data("mocap/cmu/131_02.bvh"),
        shared_data("mocap/cmu/scaled_131_02.bvh"),
    ) else {
        return;
    };
    for (file, unit, frames) in [(raw, "cmu", 1247), (scaled, "m", 1248)] {
        let out = kdcap(&["mocap", "info", path_str(&file), "--json"]);
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
        let json: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
        assert_eq!(json["unit_scale"]["unit"], unit);
        assert_eq!(json["frames"], frames);
        assert_eq!(json["joint_count"], 31);
        let height = json["standing_height_m"].as_f64().unwrap();
        assert!((1.3..1.45).contains(&height), "{height}");
    }
}

#[test]
fn export_writes_the_golden_layout_and_matches_the_golden_values() {
    let (Some(bvh), Some(golden)) = (
        shared_data("mocap/cmu/131_01.bvh"),
        shared_data("golden/131_01.fk.csv"),
    ) else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("positions.csv");
    let out = kdcap(&[
        "mocap",
        "export",
        path_str(&bvh),
        "--positions",
        path_str(&csv),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let ours = std::fs::read_to_string(&csv).unwrap();
    let golden = std::fs::read_to_string(golden).unwrap();
    let ours: Vec<&str> = ours.lines().collect();
    assert_eq!(ours[0], "frame,joint,x,y,z");
    // Every frame, every joint (994 frames × 31 joints).
    assert_eq!(ours.len(), 1 + 994 * 31);
    let by_key: std::collections::HashMap<(&str, &str), &str> = ours[1..]
        .iter()
        .map(|line| {
            let mut parts = line.splitn(3, ',');
            (
                (parts.next().unwrap(), parts.next().unwrap()),
                parts.next().unwrap(),
            )
        })
        .collect();
    let mut compared = 0;
    for line in golden.lines().skip(1) {
        let mut parts = line.splitn(3, ',');
        let key = (parts.next().unwrap(), parts.next().unwrap());
        let expected: Vec<f64> = parts
            .next()
            .unwrap()
            .split(',')
            .map(|v| v.parse().unwrap())
            .collect();
        let got_text = by_key[&key];
        // Same layout: three numbers with six decimals.
        assert!(
            got_text
                .split(',')
                .all(|v| v.split_once('.').unwrap().1.len() == 6),
            "{got_text}"
        );
        let got: Vec<f64> = got_text.split(',').map(|v| v.parse().unwrap()).collect();
        for (g, e) in got.iter().zip(&expected) {
            assert!(
                (g - e).abs() < 1e-4 * 24.0,
                "{key:?}: {got:?} vs {expected:?}"
            );
        }
        compared += 1;
    }
    assert_eq!(compared, 100 * 31);
}

#[test]
fn convert_round_trips_resamples_and_scales() {
    let dir = tempfile::tempdir().unwrap();
    let file = small_file(dir.path());
    let copy = dir.path().join("copy.bvh");
    let out = kdcap(&["mocap", "convert", path_str(&file), path_str(&copy)]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let original = kdcap_mocap::read_bvh_file(&file).unwrap();
    assert_eq!(kdcap_mocap::read_bvh_file(&copy).unwrap(), original);

    let converted = dir.path().join("converted.bvh");
    let args = [
        "mocap",
        "convert",
        path_str(&file),
        path_str(&converted),
        "--rate",
        "48",
        "--scale",
        "metres",
    ];
    let out = kdcap(&args);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let clip = kdcap_mocap::read_bvh_file(&converted).unwrap();
    assert!((clip.frame_time_s() - 1.0 / 48.0).abs() < 1e-12);
    // The span 2 × 0.0417 s at 48 Hz holds frames 0..=4.
    assert_eq!(clip.frame_count(), 5);
    assert!((clip.skeleton().joints[1].offset.y - 0.6).abs() < 1e-6);
    // Halfway between frames 0 and 1 the root is halfway from y = 0.90 m to 0.91 m.
    let mid = clip.sample(0.5 * original.frame_time_s(), kdcap_mocap::Wrap::Clamp);
    assert!(
        (mid.translations[0].y - 0.905).abs() < 1e-4,
        "{}",
        mid.translations[0]
    );

    let out = kdcap(&[
        "mocap",
        "convert",
        path_str(&file),
        path_str(&converted),
        "--rate",
        "-3",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("expected a positive number, got `-3`"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn bad_files_exit_2_with_one_line_file_line_col_message() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.bvh");
    std::fs::write(
        &bad,
        SMALL.replace("1 91 1 0 90 0 10 0 0 0 0 0", "1 91 1 0 90 0 10 0 0 0 0"),
    )
    .unwrap();
    let garbage = dir.path().join("garbage.bvh");
    std::fs::write(&garbage, [0xff_u8, 0x00, 0x13, 0x37, b'\n', 0x80]).unwrap();
    let csv = dir.path().join("out.csv");
    let out_bvh = dir.path().join("out.bvh");
    let cases: Vec<(Vec<&str>, String)> = vec![
        (
            vec!["mocap", "info", path_str(&bad)],
            format!(
                "{}:25:25: frame 1 has 11 values, expected 12 (one per channel)",
                path_str(&bad)
            ),
        ),
        (
            vec!["mocap", "info", path_str(&bad), "--json"],
            format!("{}:25:25:", path_str(&bad)),
        ),
        (
            vec![
                "mocap",
                "export",
                path_str(&bad),
                "--positions",
                path_str(&csv),
            ],
            format!("{}:25:25:", path_str(&bad)),
        ),
        (
            vec!["mocap", "convert", path_str(&bad), path_str(&out_bvh)],
            format!("{}:25:25:", path_str(&bad)),
        ),
        (
            vec!["mocap", "info", path_str(&garbage)],
            format!("{}:1:1: expected `HIERARCHY`, found", path_str(&garbage)),
        ),
        (
            vec!["mocap", "info", "/nonexistent/clip.bvh"],
            "/nonexistent/clip.bvh: ".to_owned(),
        ),
    ];
    for (args, expected) in cases {
        let out = kdcap(&args);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(
            err.starts_with(&expected),
            "{args:?}: `{err}` does not start with `{expected}`"
        );
        assert!(stdout(&out).is_empty());
    }
    assert!(!out_bvh.exists());
}
