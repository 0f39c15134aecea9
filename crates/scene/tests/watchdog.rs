//! The simulation watchdog: divergence injected through rapier — a body flung at
//! 1e6 m/s, a NaN velocity, a spin, an energy blow-up below the speed limit — is reset once,
//! the character is finite at once and tracks the performance again within a second; the
//! default scene and the CMU clips run without a single false reset.

#![expect(clippy::unwrap_used, reason = "test helpers panic on broken fixtures")]

#[expect(dead_code, reason = "these tests use only some of the shared helpers")]
mod support;

use glam::Vec3;
use kdcap_kd::GainPreset;
use kdcap_scene::{Divergence, Run, RunOptions, Scene, World};
use kdcap_testkit::testdata::shared_data_files;

use support::workspace;

fn default_world() -> World {
    let scene = Scene::load(&workspace().join("scenes/default.ron")).unwrap();
    World::from_scene(&scene, &RunOptions::default()).unwrap()
}

fn step_for(world: &mut World, seconds: f64) {
    let steps = (seconds / world.dt_s()).round() as usize;
    for _ in 0..steps {
        world.step();
    }
}

/// Largest distance between a body's centre of mass and its target, metres.
fn worst_tracking_error_m(world: &World) -> f32 {
    let c = &world.characters[0];
    c.state()
        .segments
        .iter()
        .zip(&c.targets().com_m)
        .map(|(s, t)| (s.com_m - *t).length())
        .fold(0.0, f32::max)
}

fn all_finite(world: &World) -> bool {
    world.characters[0].state().segments.iter().all(|s| {
        s.com_m.is_finite()
            && s.com_velocity_m_per_s.is_finite()
            && s.rotation.is_finite()
            && s.angular_velocity_rad_per_s.is_finite()
    })
}

/// Runs the default scene for 1 s, applies `inject` to the character's bodies, steps once, and
/// checks: exactly one reset for the expected cause, finite at once, tracking within a second.
/// Returns the report's `nan_events`.
fn injected_divergence_is_reset_once(
    inject: impl Fn(&mut World),
    expect: impl Fn(Divergence) -> bool,
) -> u64 {
    let mut world = default_world();
    step_for(&mut world, 1.0);
    let settled_error = worst_tracking_error_m(&world);
    assert!(settled_error < 0.1, "not tracking before: {settled_error}");
    assert_eq!(world.characters[0].watchdog.resets(), 0);
    inject(&mut world);
    world.step();
    let c = &world.characters[0];
    assert_eq!(c.watchdog.resets(), 1);
    let (_, why) = c.watchdog.last_reset().unwrap();
    assert!(expect(why), "{why:?}");
    assert!(all_finite(&world));
    // The kinematic servo restarts low and ramps back in.
    assert!(c.controller.blend.kinematic() < 0.5);
    step_for(&mut world, 1.0);
    let c = &world.characters[0];
    assert_eq!(c.watchdog.resets(), 1, "reset again while recovering");
    assert!(all_finite(&world));
    assert_eq!(c.controller.blend.kinematic(), 1.0);
    let error = worst_tracking_error_m(&world);
    assert!(
        error < 0.1,
        "not tracking 1 s after the reset: {error} m (before: {settled_error} m)"
    );
    let report = Run::for_seconds(0.5).on(&mut world);
    let r = &report.characters[0];
    assert_eq!(r.watchdog_resets, 1);
    let json = report.to_json();
    assert!(!json.contains("null") && !json.contains("NaN"), "{json}");
    assert!(r.max_body_speed_mps < 50.0, "{}", r.max_body_speed_mps);
    r.nan_events
}

fn body(world: &World, segment: usize) -> kdcap_physics::rapier3d::prelude::RigidBodyHandle {
    world.characters[0].character.bodies()[segment]
}

#[test]
fn a_body_flung_at_a_million_metres_per_second_is_reset() {
    let nan_events = injected_divergence_is_reset_once(
        |w| {
            let h = body(w, 5);
            w.physics.rapier.bodies[h].set_linvel(Vec3::new(1e6, 0.0, 0.0), true);
        },
        |d| matches!(d, Divergence::LinearSpeed { .. }),
    );
    assert_eq!(nan_events, 0);
}

#[test]
fn a_nan_velocity_is_reset_and_counted_as_a_nan_event() {
    let nan_events = injected_divergence_is_reset_once(
        |w| {
            // Rapier itself zeroes a NaN velocity; a NaN position goes through.
            let h = body(w, 3);
            w.physics.rapier.bodies[h].set_translation(Vec3::splat(f32::NAN), true);
        },
        |d| d == Divergence::NonFinite,
    );
    assert_eq!(nan_events, 1);
}

#[test]
fn a_spinning_body_is_reset() {
    injected_divergence_is_reset_once(
        |w| {
            let h = body(w, 2);
            w.physics.rapier.bodies[h].set_angvel(Vec3::new(0.0, 5000.0, 0.0), true);
        },
        |d| matches!(d, Divergence::AngularSpeed { .. }),
    );
}

#[test]
fn an_energy_blow_up_below_the_speed_limit_is_reset() {
    injected_divergence_is_reset_once(
        |w| {
            for h in w.characters[0].character.bodies().to_vec() {
                w.physics.rapier.bodies[h].set_linvel(Vec3::new(0.0, 30.0, 0.0), true);
            }
        },
        |d| matches!(d, Divergence::EnergyBlowUp { .. }),
    );
}

#[test]
fn the_default_scene_runs_twenty_seconds_without_a_reset() {
    let mut world = default_world();
    let report = Run::for_seconds(20.0).on(&mut world);
    let r = &report.characters[0];
    assert_eq!(
        r.watchdog_resets,
        0,
        "{:?}",
        world.characters[0].watchdog.last_reset()
    );
    assert_eq!(r.nan_events, 0);
    assert_eq!(r.stale_seconds, 0.0);
}

#[test]
fn every_preset_on_the_cmu_clips_runs_without_a_reset() {
    let clips = shared_data_files("mocap/cmu", ".bvh").unwrap_or_default();
    let scene = Scene::load(&workspace().join("scenes/default.ron")).unwrap();
    for clip in clips.iter().filter(|c| {
        // The two trials; their scaled copies are the same motion.
        !c.file_name()
            .unwrap()
            .to_string_lossy()
            .starts_with("scaled_")
    }) {
        for preset in [GainPreset::Default, GainPreset::Stapler] {
            let options = RunOptions {
                clips: vec![clip.clone()],
                preset: Some(preset),
                ..RunOptions::default()
            };
            let mut world = World::from_scene(&scene, &options).unwrap();
            let seconds = world.longest_source_s();
            let report = Run::for_seconds(seconds).on(&mut world);
            let r = &report.characters[0];
            assert_eq!(
                r.watchdog_resets,
                0,
                "{} {preset:?}: {:?} (fastest body {} m/s)",
                clip.display(),
                world.characters[0].watchdog.last_reset(),
                r.max_body_speed_mps
            );
        }
    }
}
