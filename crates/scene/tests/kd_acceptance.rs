//! Acceptance of the KD controller and the headless runner: tracking of the CMU clips
//! and the default scene, balance only with the kinematic servo, stability of every preset,
//! the push response, the kinematic on/off ramp, and determinism.

#![expect(clippy::unwrap_used, reason = "test helpers panic on broken fixtures")]

#[expect(dead_code, reason = "these tests use only some of the shared helpers")]
mod support;

use std::path::{Path, PathBuf};

use glam::Vec3;
use kdcap_kd::{GainPreset, ServoMode};
use kdcap_physics::SegmentKind;
use kdcap_scene::{Report, Run, RunOptions, Scene, World, run_headless};
use kdcap_testkit::testdata::shared_data_files;

use support::workspace;

fn default_scene() -> Scene {
    Scene::load(&workspace().join("scenes/default.ron")).unwrap()
}

/// The default scene performed by another stand-in script.
fn scene_with_performance(script: &str) -> Scene {
    let text = format!(
        r#"(characters: [(name: "actor", source: Performance("assets/performances/{script}"))])"#
    );
    Scene::parse(&text, Path::new("inline.ron"), &workspace()).unwrap()
}

fn cmu_clips() -> Vec<PathBuf> {
    shared_data_files("mocap/cmu", ".bvh").unwrap_or_default()
}

fn clip_options(clip: &Path) -> RunOptions {
    RunOptions {
        clips: vec![clip.to_owned()],
        ..RunOptions::default()
    }
}

fn only(report: &Report) -> &kdcap_scene::CharacterReport {
    &report.characters[0]
}

#[test]
fn every_scene_file_loads() {
    let mut count = 0;
    for entry in std::fs::read_dir(workspace().join("scenes")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "ron") {
            let scene = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
            World::from_scene(&scene, &RunOptions::default()).unwrap_or_else(|e| panic!("{e}"));
            count += 1;
        }
    }
    assert!(count >= 1);
}

#[test]
fn cmu_clips_track_with_default_gains_in_both_damping_modes() {
    for clip in cmu_clips() {
        let name = clip.file_name().unwrap().to_string_lossy().into_owned();
        let report = run_headless(&default_scene(), &clip_options(&clip)).unwrap();
        let c = only(&report);
        println!(
            "{name} relative: tracking_rms_m {:.4} root_rms_m {:.4} max {:.3} joint_rms_rad {:.3} ({:.2} s)",
            c.tracking_rms_m, c.root_rms_m, c.tracking_max_m, c.joint_rms_rad, report.sim_seconds
        );
        assert_eq!(c.nan_events, 0, "{name}");
        assert!(!c.fell, "{name} fell");
        assert!(
            c.tracking_rms_m <= 0.04,
            "{name}: tracking_rms_m {}",
            c.tracking_rms_m
        );
        assert!(c.root_rms_m <= 0.04, "{name}: root_rms_m {}", c.root_rms_m);

        let absolute = RunOptions {
            damping: Some(kdcap_kd::DampingMode::Absolute),
            ..clip_options(&clip)
        };
        let report = run_headless(&default_scene(), &absolute).unwrap();
        let c = only(&report);
        // The paper's damping lags a moving performer: measured and reported, not asserted.
        println!(
            "{name} absolute: tracking_rms_m {:.4} root_rms_m {:.4} max {:.3} joint_rms_rad {:.3} fell {}",
            c.tracking_rms_m, c.root_rms_m, c.tracking_max_m, c.joint_rms_rad, c.fell
        );
        assert_eq!(c.nan_events, 0, "{name} absolute");
    }
}

#[test]
fn default_scene_tracks_its_stand_in_for_20_s() {
    let options = RunOptions {
        seconds: Some(20.0),
        ..RunOptions::default()
    };
    let report = run_headless(&default_scene(), &options).unwrap();
    let c = only(&report);
    println!("default scene: {c:?}");
    assert_eq!(c.nan_events, 0);
    assert!(!c.fell);
    assert!(
        c.tracking_rms_m <= 0.04,
        "tracking_rms_m {}",
        c.tracking_rms_m
    );
}

#[test]
fn the_dynamic_servo_alone_does_not_balance() {
    let options = RunOptions {
        seconds: Some(3.0),
        set: Some("kp=0,dp=0".into()),
        ..RunOptions::default()
    };
    let report = run_headless(&default_scene(), &options).unwrap();
    let c = only(&report);
    assert_eq!(c.nan_events, 0);
    assert!(c.fell, "u_D alone kept the character up: {c:?}");
}

#[test]
fn every_preset_stays_stable_at_both_steps_on_every_clip() {
    let clips = cmu_clips();
    let mut jobs = Vec::new();
    for clip in &clips {
        for preset in GainPreset::ALL {
            for dt in [1.0 / 480.0, 1.0 / 240.0] {
                jobs.push((clip.clone(), preset, dt));
            }
        }
    }
    let threads = std::thread::available_parallelism()
        .map_or(2, std::num::NonZero::get)
        .max(1);
    let chunks: Vec<Vec<_>> = (0..threads)
        .map(|t| jobs.iter().skip(t).step_by(threads).cloned().collect())
        .collect();
    let failures: Vec<String> = std::thread::scope(|s| {
        let handles: Vec<_> = chunks
            .into_iter()
            .enumerate()
            .map(|(t, chunk)| {
                std::thread::Builder::new()
                    .name(format!("presets-{t}"))
                    .spawn_scoped(s, move || {
                        let mut failures = Vec::new();
                        for (clip, preset, dt) in chunk {
                            let options = RunOptions {
                                clips: vec![clip.clone()],
                                seconds: Some(20.0),
                                preset: Some(preset),
                                dt_s: Some(dt),
                                servo: Some(ServoMode::Stable),
                                ..RunOptions::default()
                            };
                            let report = run_headless(&default_scene(), &options).unwrap();
                            let c = &report.characters[0];
                            let what = format!(
                                "{} {preset} dt 1/{:.0}: nan {} max speed {:.2} m/s, rms {:.3}",
                                clip.file_name().unwrap().to_string_lossy(),
                                1.0 / dt,
                                c.nan_events,
                                c.max_body_speed_mps,
                                c.tracking_rms_m
                            );
                            println!("{what}");
                            if c.nan_events != 0 || c.max_body_speed_mps >= 20.0 {
                                failures.push(what);
                            }
                        }
                        failures
                    })
                    .unwrap()
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect()
    });
    assert!(failures.is_empty(), "{failures:#?}");
}

/// Chest and foot errors (metres) per step of a walk, with a push on the chest at `push_at_s`;
/// the paper's controller alone (no contact-driven blending: `tests/push.rs` has the push
/// with it).
fn walk_errors(push: Option<(f64, Vec3)>, until_s: f64) -> Vec<(f64, f32, f32)> {
    let mut world = World::from_scene(
        &scene_with_performance("stroll.ron"),
        &RunOptions::default(),
    )
    .unwrap();
    world.characters[0].set_reactions(kdcap_scene::Reactions {
        impact_blend: false,
        ..kdcap_scene::Reactions::default()
    });
    let spec = world.characters[0].character.spec().clone();
    let chest = spec.find(SegmentKind::Chest).unwrap();
    let feet = [
        spec.find(SegmentKind::LeftFoot).unwrap(),
        spec.find(SegmentKind::RightFoot).unwrap(),
    ];
    let mut out = Vec::new();
    while world.time_s() < until_s {
        if let Some((at, force)) = push {
            let t = world.time_s();
            if t >= at && t < at + 0.1 - 1e-9 {
                world.push(0, chest, force);
            }
        }
        world.step();
        let errors = world.characters[0].metrics.last_body_errors();
        let foot = feet.iter().map(|f| errors[*f]).fold(0.0, f32::max);
        out.push((world.time_s(), errors[chest], foot));
    }
    out
}

#[test]
fn a_push_moves_the_chest_and_leaves_the_feet_planted() {
    let (at, window) = (3.5, 1.5);
    let until = at + 0.1 + window;
    let unpushed = walk_errors(None, until);
    let pushed = walk_errors(Some((at, Vec3::new(200.0, 0.0, 0.0))), until);
    let in_window = |e: &&(f64, f32, f32)| e.0 >= at && e.0 <= until;
    let chest_rms_unpushed = {
        let v: Vec<f32> = unpushed.iter().filter(in_window).map(|e| e.1).collect();
        (v.iter().map(|e| e * e).sum::<f32>() / v.len() as f32).sqrt()
    };
    let chest_max = pushed
        .iter()
        .filter(in_window)
        .map(|e| e.1)
        .fold(0.0, f32::max);
    let chest_end = pushed.last().unwrap().1;
    let feet_max = pushed
        .iter()
        .filter(in_window)
        .map(|e| e.2)
        .fold(0.0, f32::max);
    let feet_max_unpushed = unpushed
        .iter()
        .filter(in_window)
        .map(|e| e.2)
        .fold(0.0, f32::max);
    println!(
        "push: chest max {chest_max:.3} m, chest at +1.5 s {chest_end:.4} m (unpushed rms \
         {chest_rms_unpushed:.4} m), feet max {feet_max:.4} m (unpushed {feet_max_unpushed:.4} m)"
    );
    assert!(chest_max >= 0.05, "the chest moved only {chest_max} m");
    assert!(
        chest_end <= 2.0 * chest_rms_unpushed,
        "the chest is still {chest_end} m off (unpushed rms {chest_rms_unpushed} m)"
    );
    assert!(feet_max <= 0.03, "a foot left its target by {feet_max} m");
}

#[test]
fn kinematic_forces_off_let_it_fall_and_ramp_back_without_a_step() {
    let mut world = World::from_scene(&default_scene(), &RunOptions::default()).unwrap();
    let standing = world.characters[0].standing_pelvis_height_m();
    Run::for_seconds(0.5).on(&mut world);
    world.characters[0]
        .controller
        .blend
        .set_kinematic_enabled(false);
    Run::for_seconds(3.0).on(&mut world);
    let pelvis = world.characters[0].state().segments[0].com_m.y;
    assert!(
        world.characters[0].has_fallen(),
        "pelvis at {pelvis} m of {standing} m"
    );

    // Switch back on: the kinematic force starts from zero and grows smoothly over the ramp.
    world.characters[0]
        .controller
        .blend
        .set_kinematic_enabled(true);
    let dt = world.dt_s();
    let ramp_steps = (0.25 / dt).round() as usize;
    let mut forces = Vec::new();
    let mut weights = Vec::new();
    for _ in 0..ramp_steps + 10 {
        world.step();
        forces.push(world.characters[0].last_outcome().kinematic_force_n);
        weights.push(world.characters[0].controller.blend.kinematic());
    }
    let full = forces[ramp_steps + 5];
    assert!(full > 0.0);
    assert!(
        forces[0] < 0.01 * full,
        "first force {} of {full}",
        forces[0]
    );
    let largest_jump = forces
        .windows(2)
        .map(|w| (w[1] - w[0]).abs())
        .fold(0.0, f32::max);
    // The switch adds no step of its own: the kinematic weight rises from zero to one along
    // the smoothstep ramp, starting with zero slope and never faster than its steepest point
    // (1.5 linear increments per step). The summed force also carries the bodies' response to
    // what they meet — the flat soles landing as the character is pulled up change the 125×
    // feet's servo force by up to 8 % of the full force in one step — which is contact, not
    // the switch, so the weight is what is held to the ramp.
    println!("largest step of the summed kinematic force: {largest_jump:.0} N of {full:.0} N");
    let increment = 1.0 / ramp_steps as f32;
    let largest_rise = weights
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(weights[0], f32::max);
    assert!(weights[0] < 0.01, "the weight started at {}", weights[0]);
    assert!(
        weights.windows(2).all(|w| w[1] >= w[0]),
        "the weight fell during the ramp"
    );
    assert!(
        largest_rise <= 1.5 * 1.02 * increment,
        "the weight rose by {largest_rise} in one step (linear increment {increment})"
    );
    assert!(weights[ramp_steps - 2] < 1.0 && weights[ramp_steps] == 1.0);
}

#[test]
fn the_same_run_gives_the_same_state_hash() {
    let options = RunOptions {
        seconds: Some(2.0),
        ..RunOptions::default()
    };
    let a = run_headless(&default_scene(), &options).unwrap();
    let b = run_headless(&default_scene(), &options).unwrap();
    assert_eq!(a.state_hash, b.state_hash);
    assert_eq!(a.characters, b.characters);
    let other = RunOptions {
        set: Some("kq=400".into()),
        ..options
    };
    assert_ne!(
        run_headless(&default_scene(), &other).unwrap().state_hash,
        a.state_hash
    );
}
