//! The character on every common skeleton naming (`kdcap_mocap::naming`): the stand-in's
//! performances written as BVH on each convention's skeleton (renamed joints, Mixamo's
//! namespace, end joints, eyes and fingers, `MocapBank`'s missing toes) at 30, 60 and 120 Hz,
//! looped in scenes/default.ron.

#![expect(clippy::unwrap_used, reason = "test helpers panic on broken fixtures")]

use std::path::{Path, PathBuf};

use glam::Vec3;
use kdcap_mocap::naming::{Convention, Side, joint_sides};
use kdcap_performer::{DEFAULT_HEIGHT_M, Performance};
use kdcap_physics::{BuildOptions, CharacterSpec, SegmentKind};
use kdcap_scene::{CharacterReport, Run, RunOptions, Scene, World, run_headless};
fn default_scene() -> Scene {
    Scene::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/default.ron")).unwrap()
}

/// Writes built-in performance `script` on `convention`'s skeleton at `rate_hz` into `dir`.
fn clip_file(dir: &Path, script: &str, convention: Convention, rate_hz: f64) -> PathBuf {
    let performance = Performance::builtin(script, DEFAULT_HEIGHT_M).unwrap();
    let clip = performance.clip_on(convention, rate_hz).unwrap();
    let path = dir.join(format!("{script}_{}_{rate_hz}.bvh", convention.name()));
    kdcap_mocap::write_bvh_file(&clip, &path).unwrap();
    path
}

fn run(clip: PathBuf, seconds: f64) -> CharacterReport {
    let options = RunOptions {
        clips: vec![clip],
        seconds: Some(seconds),
        ..RunOptions::default()
    };
    let report = run_headless(&default_scene(), &options).unwrap();
    report.characters[0].clone()
}

#[test]
fn every_convention_builds_a_character_with_its_sides_and_soles() {
    for convention in Convention::ALL {
        let performance = Performance::builtin("turn_in_place", DEFAULT_HEIGHT_M).unwrap();
        let clip = performance.clip_on(convention, 30.0).unwrap();
        let skeleton = clip.skeleton();
        let spec = CharacterSpec::from_skeleton(skeleton, 1.0, &BuildOptions::default())
            .unwrap_or_else(|e| panic!("{}: {e}", convention.name()));
        let name = convention.name();
        let toes = if convention.has_toes() { 18 } else { 16 };
        assert_eq!(spec.segment_count(), toes, "{name}");
        let sides = joint_sides(skeleton);
        for (kind, side) in [
            (SegmentKind::LeftHand, Side::Left),
            (SegmentKind::RightHand, Side::Right),
            (SegmentKind::LeftFoot, Side::Left),
            (SegmentKind::RightThigh, Side::Right),
        ] {
            let segment = &spec.segments[spec.find(kind).unwrap()];
            assert_eq!(sides[segment.start_joint], Some(side), "{name}: {kind:?}");
            // Fingers, eyes and end joints ride on the hand and head: none starts a segment.
            for &j in &segment.merged_joints {
                assert_eq!(sides[j], Some(side), "{name}: {}", skeleton.joints[j].name);
            }
        }
        // Every foot stands on a sole along the facing (+Z), toes or not.
        for kind in [SegmentKind::LeftFoot, SegmentKind::RightFoot] {
            let foot = &spec.segments[spec.find(kind).unwrap()];
            let rotation = spec.reference_layout.rotations[spec.find(kind).unwrap()];
            let axis = rotation * (foot.bone_in_body_m[1] - foot.bone_in_body_m[0]);
            assert!(
                axis.normalize().dot(Vec3::Z) > 0.95 && foot.length_m > 0.1,
                "{name}: {kind:?} axis {axis}"
            );
        }
    }
}

#[test]
fn a_turn_in_place_loop_tracks_on_every_convention_at_30_60_and_120_hz() {
    let dir = tempfile::tempdir().unwrap();
    for convention in Convention::ALL {
        for rate in [30.0, 60.0, 120.0] {
            let c = run(
                clip_file(dir.path(), "turn_in_place", convention, rate),
                6.0,
            );
            let label = format!("{} at {rate} Hz", convention.name());
            println!(
                "{label}: tracking_rms_m {:.4} joint_rms_rad {:.3} max_body_speed_mps {:.2} resets {} fell {}",
                c.tracking_rms_m, c.joint_rms_rad, c.max_body_speed_mps, c.watchdog_resets, c.fell
            );
            assert_eq!(c.watchdog_resets, 0, "{label}");
            assert_eq!(c.nan_events, 0, "{label}");
            assert!(!c.fell, "{label}");
            assert!(c.max_body_speed_mps < 10.0, "{label}: {c:?}");
            assert!(c.tracking_rms_m <= 0.04, "{label}: {c:?}");
        }
    }
}

#[test]
fn a_deep_squat_is_followed_not_a_fall() {
    // The performance's own hips drop more than a third of their standing height.
    let performance = Performance::builtin("squat", DEFAULT_HEIGHT_M).unwrap();
    let hips_y = |t: f64| {
        let pose = performance.pose_at(t);
        pose.forward_kinematics(performance.skeleton()).positions[0].y
    };
    let lowest = (0..60)
        .map(|i| hips_y(f64::from(i) * 0.1))
        .fold(f32::MAX, f32::min);
    assert!(lowest < 0.65 * hips_y(0.0), "hips down to {lowest} m");
    let dir = tempfile::tempdir().unwrap();
    for convention in [Convention::Mixamo, Convention::MocapBank] {
        let c = run(clip_file(dir.path(), "squat", convention, 60.0), 6.0);
        let label = convention.name();
        println!("{label} squat: {c:?}");
        assert!(c.pelvis_max_height_m > 0.85, "{label}: it stood up: {c:?}");
        assert!(!c.fell, "{label}: {c:?}");
        assert!(c.tracking_rms_m <= 0.04, "{label}: {c:?}");
    }
}

#[test]
fn a_character_pushed_over_while_the_performance_stands_fell() {
    let dir = tempfile::tempdir().unwrap();
    let options = RunOptions {
        clips: vec![clip_file(
            dir.path(),
            "turn_in_place",
            Convention::Mixamo,
            60.0,
        )],
        ..RunOptions::default()
    };
    let mut world = World::from_scene(&default_scene(), &options).unwrap();
    Run::for_seconds(0.5).on(&mut world);
    // The kinematic servo alone would pull any body back onto its target: take it away, as a
    // strong push overpowering the servos would, and push.
    world.characters[0]
        .controller
        .blend
        .set_kinematic_enabled(false);
    let chest = world.characters[0]
        .character
        .spec()
        .find(SegmentKind::Chest)
        .unwrap();
    // 1.5 kN forward for 0.1 s (48 steps): an impulse of 150 N·s, 2 m/s to a 70 kg body.
    for _ in 0..48 {
        world.push(0, chest, Vec3::new(0.0, 0.0, 1500.0));
        world.step();
    }
    let report = Run::for_seconds(3.0).on(&mut world);
    let c = &world.characters[0];
    assert!(
        c.has_fallen(),
        "pelvis at {:?}",
        c.state().segments[0].com_m
    );
    let at = c.fell_at_s().unwrap();
    assert!((0.5..4.0).contains(&at), "fell at {at} s");
    assert!(report.characters[0].fell && report.characters[0].fell_at_s == Some(at));
}

/// A performance that kneels down with its buttocks towards its heels (hips flexed 50°, knees
/// 140°, shins flat on the floor, the trunk upright), holds it, and stands up again: the stand-in
/// skeleton's standing pose with those joint angles eased in and out, lowered so the knees touch
/// the floor. Its pelvis drops to about a third of its standing height.
fn kneeling_clip(dir: &Path) -> PathBuf {
    use kdcap_performer::joint;
    let performance = Performance::builtin("squat", DEFAULT_HEIGHT_M).unwrap();
    let skeleton = performance.skeleton().clone();
    let standing = performance.pose_at(0.0);
    let rate_hz = 60.0;
    let kneel_depth = |t: f64| -> f32 {
        // 0 standing, 1 kneeling: down over 1.5 s from 1 s, held to 6 s, up by 7.5 s.
        let ease = |x: f64| {
            let x = x.clamp(0.0, 1.0);
            x * x * (3.0 - 2.0 * x)
        };
        (ease((t - 1.0) / 1.5) - ease((t - 6.0) / 1.5)) as f32
    };
    let floor_y = |pose: &kdcap_mocap::Pose| {
        let world = pose.forward_kinematics(&skeleton);
        [joint::LEG, joint::FOOT, joint::TOE]
            .iter()
            .flatten()
            .map(|&j| world.positions[j].y)
            .fold(f32::MAX, f32::min)
    };
    let standing_floor = floor_y(&standing);
    let poses: Vec<_> = (0..(9.0 * rate_hz) as usize)
        .map(|frame| {
            let k = kneel_depth(frame as f64 / rate_hz);
            let mut pose = standing.clone();
            let hip = (-50.0_f32).to_radians() * k;
            let knee = 140.0_f32.to_radians() * k;
            let ankle = 60.0_f32.to_radians() * k;
            for side in 0..2 {
                for (j, angle) in [
                    (joint::UP_LEG[side], hip),
                    (joint::LEG[side], knee),
                    (joint::FOOT[side], ankle),
                ] {
                    pose.rotations[j] *= glam::Quat::from_rotation_x(angle);
                }
            }
            // Knees (and feet) on the floor: the lowest of them where the standing soles were,
            // plus the knee's flesh as it kneels.
            let lift = standing_floor + 0.05 * k - floor_y(&pose);
            pose.translations[0].y += lift;
            pose
        })
        .collect();
    let clip = kdcap_mocap::Clip::from_poses(skeleton, 1.0 / rate_hz, &poses).unwrap();
    let path = dir.join("kneel.bvh");
    kdcap_mocap::write_bvh_file(&clip, &path).unwrap();
    path
}

#[test]
fn a_kneeling_performance_is_followed_not_a_fall() {
    let dir = tempfile::tempdir().unwrap();
    let clip = kneeling_clip(dir.path());
    let options = RunOptions {
        clips: vec![clip],
        seconds: Some(8.0),
        ..RunOptions::default()
    };
    let mut world = World::from_scene(&default_scene(), &options).unwrap();
    let pelvis_y = |world: &World| world.characters[0].state().segments[0].com_m.y;
    world.step();
    let standing = pelvis_y(&world);
    // Under the old rule (the pelvis below half its standing height for 0.5 s) this is a fall.
    let mut below_half_s = 0.0_f64;
    let mut lowest = f32::MAX;
    let steps = (8.0 / world.dt_s()).round() as usize;
    for _ in 0..steps {
        world.step();
        let y = pelvis_y(&world);
        lowest = lowest.min(y);
        if y < 0.5 * standing {
            below_half_s += world.dt_s();
        }
    }
    let report = Run::for_seconds(0.0).on(&mut world);
    let c = &report.characters[0];
    println!("kneel: pelvis {standing:.3} -> {lowest:.3} m, {below_half_s:.2} s below half; {c:?}");
    assert!(
        below_half_s > 2.0,
        "the kneel goes below half the standing pelvis height"
    );
    assert!(!c.fell, "{c:?}");
    assert!(c.fell_at_s.is_none(), "{c:?}");
    assert_eq!(c.watchdog_resets, 0, "{c:?}");
    assert!(c.tracking_rms_m <= 0.04, "{c:?}");
    assert!(pelvis_y(&world) > 0.85 * standing, "it stood up again");
}
