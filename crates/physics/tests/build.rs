//! Building the character from real skeletons: mass table, name mapping, geometry vs mocap FK.

use kdcap_mocap::{Clip, Skeleton, UnitScale, read_bvh_file};
use kdcap_physics::{
    BuildError, BuildOptions, Character, CharacterOptions, CharacterSpec, PhysicsWorld,
    SegmentKind, SegmentMapping, WorldSettings,
};
use kdcap_testkit::testdata;

/// de Leva (1996), Table 4, male segment mass fractions (the table the crate cites).
const DE_LEVA_MALE: [(SegmentKind, f64); 14] = [
    (SegmentKind::Head, 0.0694),
    (SegmentKind::Chest, 0.1596),
    (SegmentKind::Abdomen, 0.1633),
    (SegmentKind::Pelvis, 0.1117),
    (SegmentKind::LeftUpperArm, 0.0271),
    (SegmentKind::RightUpperArm, 0.0271),
    (SegmentKind::LeftForearm, 0.0162),
    (SegmentKind::RightForearm, 0.0162),
    (SegmentKind::LeftHand, 0.0061),
    (SegmentKind::RightHand, 0.0061),
    (SegmentKind::LeftThigh, 0.1416),
    (SegmentKind::RightThigh, 0.1416),
    (SegmentKind::LeftShin, 0.0433),
    (SegmentKind::RightShin, 0.0433),
];
const DE_LEVA_FOOT: f64 = 0.0137;

fn load(relative: &str) -> Option<Clip> {
    let path = testdata::shared_data(relative)?;
    Some(read_bvh_file(&path).expect("shared BVH parses"))
}

fn metres_per_unit(skeleton: &Skeleton) -> f32 {
    UnitScale::detect(skeleton).metres_per_unit as f32
}

#[test]
fn total_mass_and_fractions_follow_de_leva() {
    let Some(clip) = load("mocap/cmu/131_01.bvh") else {
        return;
    };
    for (mass, scale) in [(70.0, 1.0), (83.5, 1.0), (70.0, 2.5)] {
        let options = BuildOptions {
            total_mass_kg: mass,
            scale,
            ..BuildOptions::default()
        };
        let spec = CharacterSpec::from_skeleton(
            clip.skeleton(),
            metres_per_unit(clip.skeleton()),
            &options,
        )
        .unwrap();
        let expected_total = mass * f64::from(scale).powi(3);
        let sum: f64 = spec.segments.iter().map(|s| s.mass_kg).sum();
        assert!(
            (sum - expected_total).abs() < 1e-6,
            "sum {sum} vs {expected_total}"
        );
        assert!((spec.total_mass_kg - expected_total).abs() < 1e-6);
        for (kind, fraction) in DE_LEVA_MALE {
            let seg = &spec.segments[spec.find(kind).unwrap()];
            assert!(
                (seg.mass_kg / expected_total - fraction).abs() < 1e-12,
                "{kind}: {} vs {fraction}",
                seg.mass_kg / expected_total
            );
        }
        for side in [
            [SegmentKind::LeftFoot, SegmentKind::LeftToe],
            [SegmentKind::RightFoot, SegmentKind::RightToe],
        ] {
            let foot: f64 = side
                .iter()
                .map(|k| spec.segments[spec.find(*k).unwrap()].mass_kg)
                .sum();
            assert!((foot / expected_total - DE_LEVA_FOOT).abs() < 1e-12);
        }
    }
}

#[test]
fn rapier_bodies_carry_the_table_masses() {
    let Some(clip) = load("mocap/cmu/131_01.bvh") else {
        return;
    };
    let spec = CharacterSpec::from_skeleton(
        clip.skeleton(),
        metres_per_unit(clip.skeleton()),
        &BuildOptions::default(),
    )
    .unwrap();
    let layout = spec.reference_layout.clone();
    let mut world = PhysicsWorld::new(&WorldSettings::default());
    let character = Character::insert(&mut world, spec, &layout, &CharacterOptions::default());
    for (seg, handle) in character.spec().segments.iter().zip(character.bodies()) {
        let body = &world.rapier.bodies[*handle];
        let rel = (f64::from(body.mass()) - seg.mass_kg).abs() / seg.mass_kg;
        assert!(
            rel < 1e-6,
            "{}: {} vs {}",
            seg.kind,
            body.mass(),
            seg.mass_kg
        );
        let com = body.center_of_mass();
        let expected = layout.origins_m[0]; // just finite and near the character
        assert!(com.is_finite() && com.distance(expected) < 2.0);
    }
}

/// The skeletons under the shared data that have a full human body, and the one that doesn't.
#[test]
fn built_joints_coincide_with_mocap_fk_of_frame_zero() {
    let Some(files) = testdata::shared_data_files("mocap", ".bvh") else {
        return;
    };
    let mut built = Vec::new();
    for path in &files {
        let clip = read_bvh_file(path).unwrap();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        let frame0 = clip.pose(0);
        let options = BuildOptions {
            reference_pose: Some(frame0.clone()),
            ..BuildOptions::default()
        };
        let m = metres_per_unit(clip.skeleton());
        let spec = match CharacterSpec::from_skeleton(clip.skeleton(), m, &options) {
            Ok(spec) => spec,
            Err(BuildError::MissingSegments { missing }) => {
                // Only the two-joint fixture lacks a body.
                assert_eq!(name, "pybvh_full_precision_frame_time.bvh", "{missing:?}");
                continue;
            }
            Err(err) => panic!("{name}: {err}"),
        };
        let fk = frame0.forward_kinematics(clip.skeleton());
        let targets = spec.targets(&frame0);
        for (s, seg) in spec.segments.iter().enumerate() {
            let mocap = fk.positions[seg.start_joint] * m;
            let err = targets.poses.origins_m[s].distance(mocap);
            assert!(err < 1e-3, "{name} {}: {err} m", seg.kind);
        }
        // The same joints in rapier, seen from both bodies of each joint.
        let mut world = PhysicsWorld::new(&WorldSettings::default());
        let character = Character::insert(
            &mut world,
            spec,
            &targets.poses,
            &CharacterOptions::default(),
        );
        for (s, [from_parent, from_child]) in character.joint_anchors_m(&world).iter().enumerate() {
            let seg = &character.spec().segments[s];
            let mocap = fk.positions[seg.start_joint] * m;
            assert!(from_parent.distance(mocap) < 1e-3, "{name} {}", seg.kind);
            assert!(from_child.distance(mocap) < 1e-3, "{name} {}", seg.kind);
        }
        built.push(name);
    }
    for expected in [
        "131_01.bvh",
        "scaled_131_01.bvh",
        "pybvh_bvh_test1.bvh",
        "pybvh_bvh_test2.bvh",
        "pybvh_bvh_test3.bvh",
        "pybvh_standard_skeleton.bvh",
    ] {
        assert!(
            built.iter().any(|b| b == expected),
            "{expected} not built: {built:?}"
        );
    }
}

#[test]
fn cmu_segments_map_to_the_expected_joints_and_merge_the_rest() {
    let Some(clip) = load("mocap/cmu/131_01.bvh") else {
        return;
    };
    let sk = clip.skeleton();
    let spec =
        CharacterSpec::from_skeleton(sk, metres_per_unit(sk), &BuildOptions::default()).unwrap();
    let start = |k: SegmentKind| {
        sk.joints[spec.segments[spec.find(k).unwrap()].start_joint]
            .name
            .as_str()
    };
    assert_eq!(start(SegmentKind::Pelvis), "Hips");
    assert_eq!(start(SegmentKind::Abdomen), "lowerback");
    assert_eq!(start(SegmentKind::Chest), "Chest");
    assert_eq!(start(SegmentKind::Head), "Neck");
    assert_eq!(start(SegmentKind::LeftUpperArm), "LeftShoulder");
    assert_eq!(start(SegmentKind::LeftThigh), "LeftHip");
    assert_eq!(start(SegmentKind::RightToe), "RightToe");
    assert_eq!(spec.segment_count(), 18);
    let chest = &spec.segments[spec.find(SegmentKind::Chest).unwrap()];
    let names: Vec<&str> = chest
        .driving_joints
        .iter()
        .map(|j| sk.joints[*j].name.as_str())
        .collect();
    assert_eq!(names, ["Chest", "Chest2"]);
    let head = &spec.segments[spec.find(SegmentKind::Head).unwrap()];
    let names: Vec<&str> = head
        .driving_joints
        .iter()
        .map(|j| sk.joints[*j].name.as_str())
        .collect();
    assert_eq!(names, ["lowerneck", "Neck", "Head"]);
    let arm = &spec.segments[spec.find(SegmentKind::LeftUpperArm).unwrap()];
    let names: Vec<&str> = arm
        .driving_joints
        .iter()
        .map(|j| sk.joints[*j].name.as_str())
        .collect();
    assert_eq!(names, ["LeftCollar", "LeftShoulder"]);
    let hand = &spec.segments[spec.find(SegmentKind::LeftHand).unwrap()];
    let merged: Vec<&str> = hand
        .merged_joints
        .iter()
        .map(|j| sk.joints[*j].name.as_str())
        .collect();
    assert_eq!(merged, ["LeftWrist", "lhand", "LFingers", "LThumb"]);
    // Every mocap joint rides on exactly one segment.
    let mut owners = vec![0; sk.joint_count()];
    for seg in &spec.segments {
        for j in &seg.merged_joints {
            owners[*j] += 1;
        }
    }
    assert!(owners.iter().all(|c| *c == 1), "{owners:?}");
}

#[test]
fn mixamo_like_spine_and_the_stand_in_skeleton_build() {
    let skeleton = kdcap_performer::humanoid_skeleton(1.8);
    let spec = CharacterSpec::from_skeleton(&skeleton, 1.0, &BuildOptions::default()).unwrap();
    assert_eq!(spec.segment_count(), 18);
    assert!(
        (spec.height_m - 1.8).abs() < 0.2,
        "height {}",
        spec.height_m
    );
    let Some(clip) = load("mocap/fixtures/pybvh_bvh_test1.bvh") else {
        return;
    };
    let sk = clip.skeleton();
    let spec =
        CharacterSpec::from_skeleton(sk, metres_per_unit(sk), &BuildOptions::default()).unwrap();
    let start = |k: SegmentKind| {
        sk.joints[spec.segments[spec.find(k).unwrap()].start_joint]
            .name
            .as_str()
    };
    assert_eq!(start(SegmentKind::Abdomen), "Spine");
    assert_eq!(start(SegmentKind::Chest), "Spine2");
    assert_eq!(start(SegmentKind::LeftUpperArm), "LeftArm");
    assert_eq!(start(SegmentKind::LeftToe), "LeftToeBase");
}

#[test]
fn missing_segments_are_named_and_a_mapping_file_fills_them() {
    let Some(clip) = load("mocap/cmu/131_01.bvh") else {
        return;
    };
    // Rename the knees so that the shins can't be found by convention.
    let mut sk = clip.skeleton().clone();
    for joint in &mut sk.joints {
        joint.name = joint.name.replace("Knee", "Kneecap");
    }
    let err = CharacterSpec::from_skeleton(&sk, metres_per_unit(&sk), &BuildOptions::default())
        .unwrap_err();
    assert_eq!(
        err,
        BuildError::MissingSegments {
            missing: vec![SegmentKind::LeftShin, SegmentKind::RightShin]
        }
    );
    // The message names each missing segment with the names it looked for.
    let message = err.to_string();
    assert!(
        message.contains("left_shin (named LeftLowerLeg / LeftLeg / LeftShin / LeftKnee")
            && message.contains("right_shin (named RightLowerLeg")
            && message.contains("sided as R…, ….R, …_R"),
        "{err}"
    );
    let mapping = SegmentMapping::from_ron_str(
        r#"(start_joints: { LeftShin: "LeftKneecap", RightShin: "RightKneecap" })"#,
        "<test>",
    )
    .unwrap();
    let options = BuildOptions {
        mapping: Some(mapping),
        ..BuildOptions::default()
    };
    let spec = CharacterSpec::from_skeleton(&sk, metres_per_unit(&sk), &options).unwrap();
    assert_eq!(spec.segment_count(), 18);
    let bad = SegmentMapping::from_ron_str(r"(start_joints: { LeftShin: 3 })", "map.ron");
    assert!(bad.unwrap_err().to_string().starts_with("map.ron:1:"));
    let unknown =
        SegmentMapping::from_ron_str(r#"(start_joints: { LeftShin: "Nope" })"#, "m").unwrap();
    let options = BuildOptions {
        mapping: Some(unknown),
        ..BuildOptions::default()
    };
    let err = CharacterSpec::from_skeleton(&sk, 0.05, &options).unwrap_err();
    assert!(matches!(err, BuildError::UnknownJoint { .. }), "{err}");
}

#[test]
fn bad_parameters_are_rejected() {
    let skeleton = kdcap_performer::humanoid_skeleton(1.8);
    for (mass, scale, unit) in [(0.0, 1.0, 1.0), (70.0, f32::NAN, 1.0), (70.0, 1.0, -1.0)] {
        let options = BuildOptions {
            total_mass_kg: mass,
            scale,
            ..BuildOptions::default()
        };
        let err = CharacterSpec::from_skeleton(&skeleton, unit, &options).unwrap_err();
        assert!(matches!(err, BuildError::InvalidParameter { .. }), "{err}");
    }
}

/// Built from the rest pose, the character's joints follow the mocap's through a whole clip,
/// off only by the merged joints with length (frozen in the rest pose). The root is exact.
#[test]
fn rest_built_character_follows_the_mocap_joints_through_a_clip() {
    let Some(clip) = load("mocap/cmu/131_01.bvh") else {
        return;
    };
    let sk = clip.skeleton();
    let m = metres_per_unit(sk);
    let spec = CharacterSpec::from_skeleton(sk, m, &BuildOptions::default()).unwrap();
    let mut worst = vec![0.0_f32; spec.segment_count()];
    for frame in (0..clip.frame_count()).step_by(5) {
        let pose = clip.pose(frame);
        let fk = pose.forward_kinematics(sk);
        let targets = spec.targets(&pose);
        for (s, seg) in spec.segments.iter().enumerate() {
            let err = targets.poses.origins_m[s].distance(fk.positions[seg.start_joint] * m);
            worst[s] = worst[s].max(err);
        }
    }
    let report: Vec<String> = spec
        .segments
        .iter()
        .zip(&worst)
        .map(|(seg, w)| format!("{} {:.1} mm", seg.kind, w * 1e3))
        .collect();
    println!("worst joint offset over 131_01: {}", report.join(", "));
    assert!(worst[0] < 1e-5, "root off by {} m", worst[0]);
    // Legs hang from the pelvis through LHipJoint/RHipJoint only, which never rotate in CMU
    // data: hips, knees, ankles and toes are exact up to float rounding.
    for kind in [
        SegmentKind::LeftThigh,
        SegmentKind::RightShin,
        SegmentKind::LeftFoot,
        SegmentKind::RightToe,
    ] {
        let w = worst[spec.find(kind).unwrap()];
        assert!(w < 1e-4, "{kind} off by {w} m");
    }
    let overall = worst.iter().copied().fold(0.0, f32::max);
    // Measured: head 30 mm (lowerneck and Chest2 frozen), arms 21 mm (Chest2 frozen).
    assert!(overall < 0.04, "worst joint offset {overall} m");
}
