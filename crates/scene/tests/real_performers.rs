//! Real performers: CMU clips (both unit scales) stand on the floor, the floor is found from
//! the feet and applied up or down under an explicit root offset, and a clip that opens on a
//! T-pose frame starts cleanly.

#![expect(clippy::unwrap_used, reason = "test helpers panic on broken fixtures")]

#[expect(dead_code, reason = "these tests use only some of the shared helpers")]
mod support;

use std::path::{Path, PathBuf};

use glam::Vec3;
use kdcap_mocap::{Clip, Pose, read_bvh_file, write_bvh_file};
use kdcap_scene::{CharacterReport, Report, RunOptions, Scene, World, run_headless};
use kdcap_testkit::testdata::shared_data;

use support::workspace;

fn scene(name: &str) -> Scene {
    Scene::load(&workspace().join("scenes").join(name)).unwrap()
}

fn run(scene: &Scene, clip: &Path, seconds: f64) -> Report {
    let options = RunOptions {
        clips: vec![clip.to_owned()],
        seconds: Some(seconds),
        ..RunOptions::default()
    };
    run_headless(scene, &options).unwrap()
}

fn only(report: &Report) -> &CharacterReport {
    &report.characters[0]
}

/// The shared CMU clips, unscaled and metre-scaled.
fn cmu_clips() -> Vec<PathBuf> {
    ["131_01", "scaled_131_01", "131_02", "scaled_131_02"]
        .iter()
        .filter_map(|c| shared_data(&format!("mocap/cmu/{c}.bvh")))
        .collect()
}

#[test]
fn cmu_clips_stand_on_the_floor_in_the_default_scene() {
    let default = scene("default.ron");
    for clip in cmu_clips() {
        let report = run(&default, &clip, 12.0);
        let c = only(&report);
        let name = clip.display();
        println!(
            "{name}: rms {:.4} max {:.3} sole median {:.4} ground offset {:.4} support {:.4} m² \
             COM outside {:.2}",
            c.tracking_rms_m,
            c.tracking_max_m,
            c.sole_height_median_m,
            c.ground_offset_m,
            c.support_area_m2_median,
            c.com_outside_fraction
        );
        assert!(!c.fell, "{name} fell");
        assert_eq!(c.watchdog_resets, 0, "{name}");
        assert!(c.tracking_rms_m <= 0.04, "{name}: {}", c.tracking_rms_m);
        assert!(
            c.sole_height_median_m.abs() <= 0.01,
            "{name}: soles at {} m",
            c.sole_height_median_m
        );
        assert_eq!(c.reference_frames_skipped, 0, "{name}");
        // A flat foot's box under the character most of the time (0.009–0.013 m² measured;
        // one sole alone is about 0.011 m²).
        assert!(
            c.support_area_m2_median > 0.005,
            "{name}: {}",
            c.support_area_m2_median
        );
        // 131_02 stands and walks on flat feet: the COM is over the support most of the time
        // (outside 0.32–0.35 measured). 131_01's walk has a crouch on the toes, a hop and a
        // stance on raised heels; its own targets have the COM outside their feet's footprint
        // about 0.47 of the time, the character 0.66 (not asserted).
        if name.to_string().contains("131_02") {
            assert!(
                c.com_outside_fraction < 0.5,
                "{name}: {}",
                c.com_outside_fraction
            );
        }
    }
}

#[test]
fn planting_the_feet_of_a_cmu_clip_keeps_its_com_over_the_support_more_often() {
    let Some(clip) = shared_data("mocap/cmu/131_01.bvh") else {
        return;
    };
    let unplanted = scene("default.ron");
    let mut planting = unplanted.clone();
    planting.characters[0].plant_feet = true;
    let planted = only(&run(&planting, &clip, 12.0)).clone();
    let unplanted = only(&run(&unplanted, &clip, 12.0)).clone();
    println!(
        "planted {:.2}: support {:.4} m², COM outside {:.2}; unplanted: {:.4} m², {:.2}",
        planted.feet_planted_fraction,
        planted.support_area_m2_median,
        planted.com_outside_fraction,
        unplanted.support_area_m2_median,
        unplanted.com_outside_fraction
    );
    assert_eq!(unplanted.feet_planted_fraction, 0.0);
    // Planted about a third of the time (0.31 measured), the COM is over the support more
    // often (outside 0.62 of the steps against 0.66).
    assert!(planted.feet_planted_fraction > 0.2);
    assert!(planted.com_outside_fraction < unplanted.com_outside_fraction - 0.03);
    assert!(planted.tracking_rms_m <= 0.04 && !planted.fell);
    assert_eq!(planted.watchdog_resets, 0);
}

/// The stand-in's default performance as a clip, its root raised by `raise_m`, written into
/// `dir`.
fn raised_standin_clip(dir: &Path, raise_m: f32) -> PathBuf {
    let performance =
        kdcap_performer::Performance::builtin("default", kdcap_performer::DEFAULT_HEIGHT_M)
            .unwrap();
    let mut poses = performance.sample(120.0);
    poses.truncate(600);
    for pose in &mut poses {
        pose.translations[0] += Vec3::Y * raise_m;
    }
    let clip = Clip::from_poses(performance.skeleton().clone(), 1.0 / 120.0, &poses).unwrap();
    let path = dir.join(format!("raised_{raise_m}.bvh"));
    write_bvh_file(&clip, &path).unwrap();
    path
}

#[test]
fn the_floor_is_found_up_or_down_and_an_explicit_offset_stays_on_top() {
    let dir = tempfile::tempdir().unwrap();
    let default = scene("default.ron");
    let ground = |raise: f32| {
        let clip = raised_standin_clip(dir.path(), raise);
        only(&run(&default, &clip, 3.0)).clone()
    };
    let (level, raised) = (ground(0.0), ground(0.06));
    println!(
        "ground offset: as performed {:.4}, raised 6 cm {:.4}; soles {:.4} / {:.4}",
        level.ground_offset_m,
        raised.ground_offset_m,
        level.sole_height_median_m,
        raised.sole_height_median_m
    );
    // The stand-in's balls stand on y = 0 and the soles reach below them: lifted. Raised 6 cm,
    // the same performance is lowered onto the floor.
    assert!(level.ground_offset_m > 0.0);
    assert!(raised.ground_offset_m < 0.0);
    assert!((level.ground_offset_m - raised.ground_offset_m - 0.06).abs() < 0.002);
    for c in [&level, &raised] {
        assert!(c.sole_height_median_m.abs() < 0.005, "{c:?}");
    }

    // A negative `root.offset_m` is no longer cancelled: the targets stand that much lower.
    let pelvis_target_y = |offset_y: f32| {
        let text = format!(
            r#"(characters: [(name: "actor", source: StandIn("default"),
                 root: (offset_m: (0.0, {offset_y}, 0.0)))])"#
        );
        let scene = Scene::parse(&text, Path::new("inline.ron"), &workspace()).unwrap();
        let world = World::from_scene(&scene, &RunOptions::default()).unwrap();
        world.characters[0].targets().com_m[0].y
    };
    let lowered = pelvis_target_y(0.0) - pelvis_target_y(-0.04);
    assert!((lowered - 0.04).abs() < 1e-4, "lowered by {lowered}");
}

/// `clip` with a T-pose frame (every rotation at rest, the root where the take starts) before
/// its first frame, written into `dir`.
fn with_t_pose_frame(clip: &Path, dir: &Path) -> PathBuf {
    let clip = read_bvh_file(clip).unwrap();
    let mut t_pose = Pose::rest(clip.skeleton());
    t_pose.translations[0] = clip.pose(0).translations[0];
    let poses: Vec<Pose> = std::iter::once(t_pose)
        .chain((0..clip.frame_count()).map(|f| clip.pose(f)))
        .collect();
    let with = Clip::from_poses(clip.skeleton().clone(), clip.frame_time_s(), &poses).unwrap();
    let path = dir.join("t_pose_first.bvh");
    write_bvh_file(&with, &path).unwrap();
    path
}

/// The fastest any body's target moves in `scene` performed by `clip` over `seconds`, m/s.
fn fastest_target_speed(scene: &Scene, clip: &Path, seconds: f64) -> f64 {
    let options = RunOptions {
        clips: vec![clip.to_owned()],
        ..RunOptions::default()
    };
    let mut world = World::from_scene(scene, &options).unwrap();
    let mut fastest = 0.0_f32;
    while world.time_s() < seconds {
        world.step();
        for v in &world.characters[0].target_velocities().com_m_per_s {
            fastest = fastest.max(v.length());
        }
    }
    f64::from(fastest)
}

#[test]
fn a_t_pose_frame_at_the_start_of_a_clip_never_reaches_the_character() {
    let Some(walk) = shared_data("mocap/cmu/131_01.bvh") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let t_posed = with_t_pose_frame(&walk, dir.path());
    // Over the first pass of the clip (8.3 s; the loop seam is not this test's).
    for name in ["default.ron", "giant.ron"] {
        let scene = scene(name);
        let report = run(&scene, &t_posed, 8.0);
        let plain = run(&scene, &walk, 8.0);
        let (c, p) = (only(&report), only(&plain));
        println!(
            "{name}: skipped {} max speed {:.2} m/s (without the T-pose frame {:.2}) tracking max \
             {:.3} m, resets {}",
            c.reference_frames_skipped,
            c.max_body_speed_mps,
            p.max_body_speed_mps,
            c.tracking_max_m,
            c.watchdog_resets
        );
        assert_eq!(c.reference_frames_skipped, 1, "{name}");
        assert_eq!(c.watchdog_resets, 0, "{name}");
        assert!(c.tracking_max_m <= 0.3, "{name}: {}", c.tracking_max_m);
        // The run is the clip's own: nothing of the T-pose frame remains.
        assert!(
            (c.max_body_speed_mps - p.max_body_speed_mps).abs() < 0.05 * p.max_body_speed_mps,
            "{name}"
        );
        if name == "default.ron" {
            // No body outruns 10 m/s, or the performance's own fastest body: 131_01's right
            // toe kicks at 9.97 m/s in the targets themselves (at 6.04 s), which a tracking
            // character meets with a few per cent of overshoot (10.33 m/s measured).
            let performed = fastest_target_speed(&scene, &walk, 8.0);
            let bound = 10.0_f64.max(1.05 * performed);
            println!("{name}: fastest target {performed:.2} m/s, bound {bound:.2} m/s");
            assert!(c.max_body_speed_mps <= bound, "{}", c.max_body_speed_mps);
        }
    }
}
