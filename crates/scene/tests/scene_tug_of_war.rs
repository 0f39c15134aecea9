//! Acceptance: `scenes/tug_of_war.ron` — two characters facing each other, one
//! stand-in script played twice through root modifiers (the second turned 180°, 1.6 m away, a
//! second later), both holding one bar. Each one's hands end displaced toward the other
//! relative to its own performance, and removing one character changes the other's motion.
//! Headless, 20 s, no NaN.

#![expect(clippy::unwrap_used, reason = "test helpers panic on broken fixtures")]

use std::path::Path;

use glam::Vec3;
use kdcap_physics::SegmentKind;
use kdcap_scene::{Report, RunObserver, RunOptions, Scene, World};

const SECONDS: f64 = 20.0;
/// The window at the end the displacement is averaged over, seconds.
const END_WINDOW_S: f64 = 1.0;

fn tug_scene() -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/tug_of_war.ron");
    Scene::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// Per character: the mean of its two hands, simulated and as performed (the KD targets), at
/// every step.
#[derive(Default)]
struct HandWatch {
    names: Vec<String>,
    /// `[character][step]`: (time, simulated hands' mean, performed hands' mean).
    paths: Vec<Vec<(f64, Vec3, Vec3)>>,
    all_finite: bool,
}

impl RunObserver for HandWatch {
    fn stepped(&mut self, world: &World) {
        for (c, path) in world.characters.iter().zip(&mut self.paths) {
            let spec = c.character.spec();
            let hands =
                [SegmentKind::LeftHand, SegmentKind::RightHand].map(|k| spec.find(k).unwrap());
            let simulated = hands
                .iter()
                .map(|&i| c.state().segments[i].com_m)
                .sum::<Vec3>()
                / 2.0;
            let performed = hands.iter().map(|&i| c.targets().com_m[i]).sum::<Vec3>() / 2.0;
            self.all_finite &=
                simulated.is_finite() && c.state().segments.iter().all(|s| s.com_m.is_finite());
            path.push((world.time_s(), simulated, performed));
        }
    }
}

impl HandWatch {
    fn path(&self, name: &str) -> &[(f64, Vec3, Vec3)] {
        let i = self.names.iter().position(|n| n == name).unwrap();
        &self.paths[i]
    }

    /// Mean over the last second of (simulated − performed) hands along `toward`.
    fn end_displacement_m(&self, name: &str, toward: Vec3) -> f32 {
        let path = self.path(name);
        let end = path.last().unwrap().0;
        let window: Vec<f32> = path
            .iter()
            .filter(|(t, ..)| *t > end - END_WINDOW_S)
            .map(|(_, sim, perf)| (*sim - *perf).dot(toward))
            .collect();
        window.iter().sum::<f32>() / window.len() as f32
    }
}

/// Runs `scene` headless for 20 s, watching the hands; also returns where each character's
/// pelvis starts.
fn run(scene: &Scene) -> (Report, HandWatch, Vec<(String, Vec3)>) {
    let mut world = World::from_scene(scene, &RunOptions::default()).unwrap();
    // Where each one's pelvis stands at the start (its first target).
    let starts = world
        .characters
        .iter()
        .map(|c| (c.name.clone(), c.targets().com_m[0]))
        .collect();
    let mut watch = HandWatch {
        names: world.characters.iter().map(|c| c.name.clone()).collect(),
        paths: vec![Vec::new(); world.characters.len()],
        all_finite: true,
    };
    let report = kdcap_scene::Run::for_seconds(SECONDS)
        .observer(&mut watch)
        .on(&mut world);
    (report, watch, starts)
}

fn check_run(report: &Report, watch: &HandWatch, label: &str) {
    assert!(watch.all_finite, "{label}: a non-finite body position");
    for c in &report.characters {
        assert_eq!(c.nan_events, 0, "{label}: {}", c.name);
        assert!(!c.fell, "{label}: {} fell", c.name);
        assert_eq!(c.grasps.len(), 2, "{label}: {:?}", c.grasps);
        for g in &c.grasps {
            assert_eq!(g.refused_reason, None, "{label}: {} {g:?}", c.name);
            assert_eq!(
                (g.object.as_str(), g.end_s),
                ("bar", None),
                "{label}: {g:?}"
            );
        }
    }
}

/// Horizontal unit vector from `from` to `to`.
fn toward(from: Vec3, to: Vec3) -> Vec3 {
    let d = to - from;
    Vec3::new(d.x, 0.0, d.z).normalize()
}

#[test]
fn each_is_pulled_toward_the_other_and_alone_moves_differently() {
    let scene = tug_scene();
    let (report, watch, starts) = run(&scene);
    check_run(&report, &watch, "two");
    let (red, blue) = (starts[0].1, starts[1].1);
    assert!(red.distance(blue) > 1.0, "{red} {blue}");
    let red_toward_blue = toward(red, blue);
    let red_pulled = watch.end_displacement_m("red", red_toward_blue);
    let blue_pulled = watch.end_displacement_m("blue", -red_toward_blue);

    // The same scene without blue (and its commands): red holds the hanging bar alone.
    let mut alone = scene.clone();
    alone.characters.retain(|c| c.name == "red");
    alone.commands.retain(|c| c.character == "red");
    let (alone_report, alone_watch, _) = run(&alone);
    check_run(&alone_report, &alone_watch, "alone");
    let red_alone_pulled = alone_watch.end_displacement_m("red", red_toward_blue);
    let difference_rms_m = {
        let (a, b) = (watch.path("red"), alone_watch.path("red"));
        assert_eq!(a.len(), b.len());
        let sum: f32 = a
            .iter()
            .zip(b)
            .map(|((_, x, _), (_, y, _))| x.distance_squared(*y))
            .sum();
        (sum / a.len() as f32).sqrt()
    };
    let bar = report.objects.iter().find(|o| o.name == "bar").unwrap();
    println!(
        "tug of war: hands displaced toward the other over the last {END_WINDOW_S} s: red {red_pulled:.3} m, \
         blue {blue_pulled:.3} m; red alone {red_alone_pulled:.3} m; red's hands with vs without blue: \
         RMS difference {difference_rms_m:.3} m; bar max speed {:.2} m/s, displacement {:.3} m",
        bar.max_speed_mps, bar.displacement_m
    );
    // Held back by the other: each one's hands lag its performance toward the other one.
    assert!(red_pulled > 0.05, "red {red_pulled}");
    assert!(blue_pulled > 0.05, "blue {blue_pulled}");
    // Without blue nothing holds the bar back: red's hands follow its performance closely,
    // and its motion differs.
    assert!(
        red_pulled - red_alone_pulled > 0.05,
        "{red_pulled} vs {red_alone_pulled}"
    );
    assert!(difference_rms_m > 0.03, "{difference_rms_m}");
}
