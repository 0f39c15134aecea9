//! BVH reading against the shared data: forward kinematics of every golden file matches the
//! independent implementation (pybvh 0.9.0) within 1e-4 × skeleton height, and every clip
//! survives read → write → read with skeleton, channels and values intact (1e-6 file units).

use std::collections::HashMap;
use std::path::Path;

use glam::Vec3;
use kdcap_mocap::{parse_bvh, read_bvh_file, to_bvh_string};
use kdcap_testkit::testdata::{shared_data, shared_data_files};

/// `(frame, joint, position)` rows of a golden `frame,joint,x,y,z` CSV.
fn read_golden(path: &Path) -> Vec<(usize, String, Vec3)> {
    let text = std::fs::read_to_string(path).expect("golden file is readable");
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("frame,joint,x,y,z"),
        "{}",
        path.display()
    );
    lines
        .map(|line| {
            let fields: Vec<&str> = line.split(',').collect();
            assert_eq!(fields.len(), 5, "{line}");
            let coord = |i: usize| fields[i].parse::<f32>().expect("coordinate");
            (
                fields[0].parse().expect("frame index"),
                fields[1].to_owned(),
                Vec3::new(coord(2), coord(3), coord(4)),
            )
        })
        .collect()
}

/// The largest extent along any axis of the listed positions of frame 0.
fn extent_of_first_frame(rows: &[(usize, String, Vec3)]) -> f32 {
    let first: Vec<Vec3> = rows.iter().filter(|r| r.0 == 0).map(|r| r.2).collect();
    let min = first.iter().fold(Vec3::INFINITY, |a, &b| a.min(b));
    let max = first.iter().fold(Vec3::NEG_INFINITY, |a, &b| a.max(b));
    (max - min).max_element()
}

#[test]
fn forward_kinematics_matches_every_golden_file() {
    let Some(goldens) = shared_data_files("golden", ".fk.csv") else {
        return;
    };
    assert!(
        goldens.len() >= 9,
        "expected the 9 golden files, found {goldens:?}"
    );
    for golden in goldens {
        let stem = golden
            .file_name()
            .unwrap()
            .to_string_lossy()
            .replace(".fk.csv", ".bvh");
        let folder = if stem.starts_with("pybvh_") {
            "fixtures"
        } else {
            "cmu"
        };
        let Some(bvh) = shared_data(&format!("mocap/{folder}/{stem}")) else {
            return;
        };
        let clip = read_bvh_file(&bvh).unwrap();
        let rows = read_golden(&golden);
        let height = extent_of_first_frame(&rows);
        assert!(height > 0.0);
        let tolerance = 1e-4 * height;
        let skeleton = clip.skeleton();
        let names: HashMap<&str, usize> = skeleton
            .joints
            .iter()
            .enumerate()
            .map(|(i, j)| (j.name.as_str(), i))
            .collect();
        let mut cached_frame = usize::MAX;
        let mut world = kdcap_mocap::WorldPose::default();
        let mut max_error = 0.0_f32;
        let mut frames_seen = std::collections::HashSet::new();
        for (frame, joint, expected) in &rows {
            assert!(
                *frame < clip.frame_count(),
                "{}: frame {frame}",
                golden.display()
            );
            if *frame != cached_frame {
                clip.pose(*frame)
                    .forward_kinematics_into(skeleton, &mut world);
                cached_frame = *frame;
            }
            let index = names[joint.as_str()];
            let got: Vec3 = world.positions[index];
            let error = (got - *expected).abs().max_element();
            max_error = max_error.max(error);
            assert!(
                error <= tolerance,
                "{}: frame {frame} joint {joint}: got {got}, golden {expected} (error {error}, tolerance {tolerance})",
                golden.display()
            );
            frames_seen.insert(*frame);
        }
        // Every joint of every listed frame is in the golden file (end sites excluded).
        assert_eq!(
            rows.len(),
            frames_seen.len() * skeleton.joint_count(),
            "{}",
            golden.display()
        );
        eprintln!(
            "{}: max error {max_error:.2e} (tolerance {tolerance:.2e})",
            golden.display()
        );
    }
}

#[test]
fn every_shared_clip_round_trips_through_the_writer() {
    let Some(files) = shared_data_files("mocap", ".bvh") else {
        return;
    };
    assert!(
        files.len() >= 9,
        "expected the shared clips, found {files:?}"
    );
    for path in files {
        let clip = read_bvh_file(&path).unwrap();
        let text = to_bvh_string(&clip);
        let again = parse_bvh(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert_eq!(again.skeleton(), clip.skeleton(), "{}", path.display());
        assert_eq!(
            again.frame_time_s(),
            clip.frame_time_s(),
            "{}",
            path.display()
        );
        assert_eq!(
            again.frame_count(),
            clip.frame_count(),
            "{}",
            path.display()
        );
        for (a, b) in clip.values().iter().zip(again.values()) {
            assert!((a - b).abs() <= 1e-6, "{}: {a} vs {b}", path.display());
        }
        assert!(clip.frame_count() > 0, "{}", path.display());
    }
}

#[test]
fn many_digit_frame_time_is_kept_exactly() {
    let Some(path) = shared_data("mocap/fixtures/pybvh_full_precision_frame_time.bvh") else {
        return;
    };
    let clip = read_bvh_file(path).unwrap();
    assert_eq!(clip.frame_time_s(), 0.041_708_375_041_7);
    assert_eq!(clip.frame_count(), 3);
    assert!(to_bvh_string(&clip).contains("Frame Time: 0.0417083750417\n"));
}

#[test]
fn unit_scale_is_detected_from_standing_height() {
    use kdcap_mocap::units::{LengthUnit, UnitScale, standing_height_m, standing_height_units};
    let cases = [
        ("mocap/cmu/131_01.bvh", LengthUnit::CmuUnits),
        ("mocap/cmu/131_02.bvh", LengthUnit::CmuUnits),
        ("mocap/cmu/scaled_131_01.bvh", LengthUnit::Metres),
        ("mocap/cmu/scaled_131_02.bvh", LengthUnit::Metres),
    ];
    for (file, unit) in cases {
        let Some(path) = shared_data(file) else {
            return;
        };
        let clip = read_bvh_file(path).unwrap();
        let scale = UnitScale::detect(clip.skeleton());
        let height_m = standing_height_m(clip.skeleton(), scale);
        eprintln!(
            "{file}: {} units, {:?}, {height_m:.3} m",
            standing_height_units(clip.skeleton()),
            scale.unit
        );
        assert_eq!(scale.unit, Some(unit), "{file}");
        assert!((1.2..=2.1).contains(&height_m), "{file}: {height_m} m");
    }
    // The unscaled and scaled trials are the same performer.
    let (Some(raw), Some(scaled)) = (
        shared_data("mocap/cmu/131_01.bvh"),
        shared_data("mocap/cmu/scaled_131_01.bvh"),
    ) else {
        return;
    };
    let raw = read_bvh_file(raw).unwrap();
    let scaled = read_bvh_file(scaled).unwrap();
    let ratio = standing_height_units(scaled.skeleton()) / standing_height_units(raw.skeleton());
    assert!(
        (ratio - 0.0565).abs() < 0.001,
        "metres per CMU unit: {ratio}"
    );
    // The human-like fixtures (the frame-time fixture is a two-joint toy, not a person).
    let fixtures = shared_data_files("mocap/fixtures", ".bvh").unwrap_or_default();
    for file in fixtures
        .iter()
        .filter(|f| !f.ends_with("pybvh_full_precision_frame_time.bvh"))
    {
        let clip = read_bvh_file(file).unwrap();
        let scale = UnitScale::detect(clip.skeleton());
        let height_m = standing_height_m(clip.skeleton(), scale);
        eprintln!("{}: {:?}, {height_m:.3} m", file.display(), scale.unit);
        assert!(
            (1.2..=2.2).contains(&height_m),
            "{}: {height_m} m",
            file.display()
        );
    }
}

#[test]
fn poses_of_every_shared_clip_survive_euler_conversion() {
    use kdcap_mocap::Clip;
    use kdcap_mocap::units::standing_height_units;
    let Some(files) = shared_data_files("mocap", ".bvh") else {
        return;
    };
    for path in files {
        let clip = read_bvh_file(&path).unwrap();
        let skeleton = clip.skeleton();
        let frames: Vec<usize> = (0..clip.frame_count()).step_by(7).collect();
        let poses: Vec<_> = frames.iter().map(|&f| clip.pose(f)).collect();
        let rebuilt = Clip::from_poses(skeleton.clone(), clip.frame_time_s(), &poses).unwrap();
        let tolerance = 1e-4 * standing_height_units(skeleton) as f32;
        for (k, pose) in poses.iter().enumerate() {
            let a = pose.forward_kinematics(skeleton);
            let b = rebuilt.pose(k).forward_kinematics(skeleton);
            for (p, q) in a.positions.iter().zip(&b.positions) {
                let error = (*p - *q).abs().max_element();
                assert!(
                    error <= tolerance,
                    "{}: frame {}: {p} vs {q}",
                    path.display(),
                    frames[k]
                );
            }
        }
    }
}
