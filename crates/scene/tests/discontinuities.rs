//! Source discontinuities are bridged, never teleported: the tug of war's stand-in loop seam
//! while both hands hard-grasp the bar, a looping CMU walk (both unit scales) in the default
//! and giant scenes, and a stream whose root jumps and whose sequence restarts.

#![expect(clippy::unwrap_used, reason = "test helpers panic on broken fixtures")]

use std::path::Path;

use glam::Vec3;
use kdcap_mocap::{LiveSource, SampleBuffer, Skeleton};
use kdcap_performer::{DEFAULT_HEIGHT_M, DEFAULT_RATE_HZ, Performance, Performer};
use kdcap_scene::{OpenedSource, Report, Run, RunObserver, RunOptions, Scene, World};
use kdcap_testkit::testdata;

fn scene(name: &str) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../scenes/{name}.ron"));
    Scene::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// The largest horizontal step of the first character's target pelvis between two physics
/// steps, metres (a teleported root shows as a step of metres).
#[derive(Default)]
struct RootSteps {
    last: Option<Vec3>,
    largest_m: f32,
}

impl RunObserver for RootSteps {
    fn stepped(&mut self, world: &World) {
        let pelvis = world.characters[0].targets().com_m[0];
        if let Some(last) = self.last {
            let step = (pelvis - last) * Vec3::new(1.0, 0.0, 1.0);
            self.largest_m = self.largest_m.max(step.length());
        }
        self.last = Some(pelvis);
    }
}

fn run_watching_root(world: &mut World, seconds: f64) -> (Report, f32) {
    let mut steps = RootSteps::default();
    let report = Run::for_seconds(seconds).observer(&mut steps).on(world);
    (report, steps.largest_m)
}

#[test]
fn the_tug_of_war_loop_seam_keeps_both_grasps_and_resets_nothing() {
    let options = RunOptions {
        seconds: Some(30.0),
        ..RunOptions::default()
    };
    // The scene lets go of the bar at 20 s, as its performance does; without those releases
    // the grasps must hold through the seams.
    let mut holding = scene("tug_of_war");
    holding
        .commands
        .retain(|c| !matches!(c.command, kdcap_scene::Command::Release { .. }));
    let report = kdcap_scene::run_headless(&holding, &options).unwrap();
    for c in &report.characters {
        // The stand-in's script ends at 22 s and loops: red's seam at 22 s, blue's at 23 s.
        assert_eq!(c.discontinuities_bridged, 1, "{}", c.name);
        assert_eq!(c.watchdog_resets, 0, "{}", c.name);
        assert!(
            c.max_body_speed_mps < 15.0,
            "{}: {}",
            c.name,
            c.max_body_speed_mps
        );
        assert_eq!(c.grasps.len(), 2, "{}", c.name);
        // The bridge keeps the hands on the bar through the seam; the restarted performance's
        // hands then leave it, and the scene lets go as the performance does, no sooner.
        let seam_s = if c.name == "red" { 22.0 } else { 23.0 };
        for g in &c.grasps {
            assert!(
                g.end_s
                    .is_none_or(|end| end >= seam_s + kdcap_scene::LET_GO_AFTER_S),
                "{}: {g:?}",
                c.name
            );
        }
    }
}

/// A CMU walk looped in `scene_name` for 12 s: the root walks on across the seams.
fn walk_loops(scene_name: &str, clip: &Path) {
    let options = RunOptions {
        clips: vec![clip.to_owned()],
        ..RunOptions::default()
    };
    let mut world = World::from_scene(&scene(scene_name), &options).unwrap();
    let (report, largest_step_m) = run_watching_root(&mut world, 12.0);
    let c = &report.characters[0];
    let what = format!("{scene_name} {}", clip.display());
    assert!(c.discontinuities_bridged >= 1, "{what}: no seam in 12 s");
    assert_eq!(c.watchdog_resets, 0, "{what}");
    assert!(!c.fell, "{what}");
    assert!(c.tracking_max_m <= 0.3, "{what}: {}", c.tracking_max_m);
    // 2.6 m of travel per pass would come back at every seam if the root snapped back; a
    // giant's walk moves 8 mm per 1/480 s step at most.
    assert!(
        largest_step_m < 0.02,
        "{what}: root step {largest_step_m} m"
    );
}

#[test]
fn a_looping_cmu_walk_walks_on_in_both_unit_scales() {
    for (scene_name, clip) in [
        ("default", "mocap/cmu/131_01.bvh"),
        ("default", "mocap/cmu/scaled_131_01.bvh"),
        ("giant", "mocap/cmu/131_02.bvh"),
        ("giant", "mocap/cmu/scaled_131_02.bvh"),
    ] {
        let Some(path) = testdata::shared_data(clip) else {
            testdata::skip(&format!("{clip} is not in the shared data"));
            return;
        };
        walk_loops(scene_name, &path);
    }
}

/// The stand-in's default performance whose root jumps 2 m sideways at 1 s and whose
/// sequence numbers start over at 2 s (a source switched under the character).
struct Jumpy {
    inner: Performer,
    restarted: Option<Performer>,
}

impl LiveSource for Jumpy {
    fn name(&self) -> &'static str {
        "jumpy"
    }
    fn skeleton(&self) -> &Skeleton {
        self.inner.skeleton()
    }
    fn poll(&mut self, now_s: f64, out: &mut SampleBuffer) {
        let start = out.len();
        match (&mut self.restarted, now_s >= 2.0) {
            (Some(restarted), true) => restarted.poll(now_s - 2.0, out),
            _ => self.inner.poll(now_s, out),
        }
        for s in &mut out[start..] {
            if now_s >= 2.0 {
                s.capture_time_s += 2.0;
            }
            if now_s >= 1.0 {
                s.pose.translations[0].x += 2.0;
            }
        }
    }
}

#[test]
fn a_jumping_or_restarting_stream_is_bridged_not_teleported() {
    let performer = || {
        let performance = Performance::builtin("default", DEFAULT_HEIGHT_M).unwrap();
        Performer::new("default", performance, DEFAULT_RATE_HZ)
    };
    let source = OpenedSource {
        source: Box::new(Jumpy {
            inner: performer(),
            restarted: Some(performer()),
        }),
        metres_per_unit: 1.0,
        duration_s: 3.0,
        reference_frames_skipped: 0,
    };
    let scene = scene("default");
    let mut world =
        World::from_scene_with_sources(&scene, &RunOptions::default(), vec![source]).unwrap();
    let (report, largest_step_m) = run_watching_root(&mut world, 3.0);
    let c = &report.characters[0];
    assert_eq!(c.discontinuities_bridged, 2, "{c:?}");
    assert_eq!(c.watchdog_resets, 0);
    assert!(largest_step_m < 0.02, "root step {largest_step_m} m");
    assert!(c.max_body_speed_mps < 5.0, "{}", c.max_body_speed_mps);
}
