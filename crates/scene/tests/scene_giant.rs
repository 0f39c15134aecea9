//! Acceptance: `scenes/giant.ron` — a character scaled 1.8× (mass ∝ scale³, the giant
//! gains) stands, reaches the regular-sized one, takes it under the arms with a hard grasp of
//! each upper arm (a cross-character `character/segment` target) and lifts its pelvis ≥ 0.3 m
//! while it holds it; a soft grasp of the same segments lifts it too. Headless, 20 s, no NaN.

#![expect(clippy::unwrap_used, reason = "test helpers panic on broken fixtures")]

use std::path::Path;

use kdcap_contact::GraspMode;
use kdcap_physics::Side;
use kdcap_scene::{Command, Report, RunObserver, RunOptions, Scene, World};

fn giant_scene() -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/giant.ron");
    Scene::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// The small character's pelvis height while both of the giant's hands hold something.
#[derive(Default)]
struct LiftWatch {
    held_steps: usize,
    max_held_pelvis_m: f32,
    all_finite: bool,
}

impl RunObserver for LiftWatch {
    fn stepped(&mut self, world: &World) {
        let giant = world.character("giant").unwrap();
        let small = world.character("small").unwrap();
        let finite = world
            .characters
            .iter()
            .all(|c| c.state().segments.iter().all(|s| s.com_m.is_finite()));
        self.all_finite &= finite;
        let grasps = &giant.contacts.grasps;
        if grasps.holding(Side::Left).is_some() && grasps.holding(Side::Right).is_some() {
            self.held_steps += 1;
            let pelvis = small.state().segments[0].com_m.y;
            self.max_held_pelvis_m = self.max_held_pelvis_m.max(pelvis);
        }
    }
}

/// Runs `scene` for 20 s; returns the report, the lift watch and the small one's standing
/// pelvis height.
fn run(scene: &Scene) -> (Report, LiftWatch, f32) {
    let mut world = World::from_scene(scene, &RunOptions::default()).unwrap();
    let standing = world.character("small").unwrap().standing_pelvis_height_m();
    let mut watch = LiftWatch {
        all_finite: true,
        ..LiftWatch::default()
    };
    let report = kdcap_scene::Run::for_seconds(20.0)
        .observer(&mut watch)
        .on(&mut world);
    (report, watch, standing)
}

fn check_run(report: &Report, watch: &LiftWatch, label: &str) {
    assert!(watch.all_finite, "{label}: a non-finite body position");
    for c in &report.characters {
        assert_eq!(c.nan_events, 0, "{label}: {}", c.name);
        assert!(c.tracking_rms_m.is_finite(), "{label}: {}", c.name);
    }
    let giant = report.character("giant").unwrap();
    assert!(!giant.fell, "{label}: the giant fell");
    assert_eq!(giant.grasps.len(), 2, "{label}: {:?}", giant.grasps);
    for g in &giant.grasps {
        assert_eq!(g.refused_reason, None, "{label}: {g:?}");
        assert!(g.object.starts_with("small/"), "{label}: {g:?}");
    }
    assert!(watch.held_steps > 0, "{label}: never held with both hands");
}

#[test]
fn the_giant_is_built_1_8_times_larger_with_mass_by_scale_cubed_and_stands() {
    let scene = giant_scene();
    let world = World::from_scene(&scene, &RunOptions::default()).unwrap();
    let giant = world.character("giant").unwrap().character.spec();
    let small = world.character("small").unwrap().character.spec();
    let mass: f64 = giant.segments.iter().map(|s| s.mass_kg).sum();
    let expected = 70.0 * 1.8_f64.powi(3);
    assert!(
        (mass - expected).abs() < 0.01 * expected,
        "{mass} kg vs {expected} kg"
    );
    let ratio = giant.height_m / small.height_m;
    assert!((ratio - 1.8).abs() < 0.01, "height ratio {ratio}");
    assert_eq!(
        world.character("giant").unwrap().controller.gains,
        kdcap_kd::GainPreset::Giant.gains()
    );
    // Alone, performing its script with nothing to lift, it stays up.
    let mut alone = scene.clone();
    alone.characters.retain(|c| c.name == "giant");
    alone
        .commands
        .retain(|c| c.character == "giant" && !matches!(c.command, Command::Grasp { .. }));
    let report = kdcap_scene::run_headless(
        &alone,
        &RunOptions {
            seconds: Some(10.0),
            ..RunOptions::default()
        },
    )
    .unwrap();
    let giant = report.character("giant").unwrap();
    assert!(!giant.fell && giant.nan_events == 0, "{giant:?}");
    println!(
        "giant alone: tracking_rms_m {:.3}, pelvis_max_height_m {:.3}",
        giant.tracking_rms_m, giant.pelvis_max_height_m
    );
}

#[test]
fn the_giant_lifts_the_small_one_by_its_arms_with_a_hard_grasp() {
    let (report, watch, standing) = run(&giant_scene());
    check_run(&report, &watch, "hard");
    let lift = watch.max_held_pelvis_m - standing;
    println!(
        "hard grasp: small pelvis standing {standing:.3} m, highest while held {:.3} m, lift {lift:.3} m; \
         report pelvis_max_height_m {:.3}; giant fell {}",
        watch.max_held_pelvis_m,
        report.character("small").unwrap().pelvis_max_height_m,
        report.character("giant").unwrap().fell,
    );
    assert!(lift >= 0.3, "lifted only {lift:.3} m");
    let small = report.character("small").unwrap();
    assert!(small.pelvis_max_height_m >= f64::from(standing) + 0.3);
}

#[test]
fn a_soft_grasp_of_the_same_segments_lifts_it_too() {
    let mut scene = giant_scene();
    for c in &mut scene.commands {
        if let Command::Grasp { mode, .. } = &mut c.command {
            *mode = GraspMode::Soft;
        }
    }
    let (report, watch, standing) = run(&scene);
    check_run(&report, &watch, "soft");
    assert!(
        report
            .character("giant")
            .unwrap()
            .grasps
            .iter()
            .all(|g| g.mode == GraspMode::Soft)
    );
    let lift = watch.max_held_pelvis_m - standing;
    println!(
        "soft grasp: small pelvis standing {standing:.3} m, highest while held {:.3} m, lift {lift:.3} m",
        watch.max_held_pelvis_m
    );
    assert!(lift >= 0.3, "lifted only {lift:.3} m");
}

#[test]
fn a_grasp_of_an_unknown_segment_or_character_is_refused_before_the_run() {
    let mut scene = giant_scene();
    let original = scene.commands.clone();
    for (target, word) in [("small/tail", "tail"), ("tiny/chest", "tiny")] {
        scene.commands = original.clone();
        if let Command::Grasp { target: t, .. } = &mut scene.commands[0].command {
            *t = target.to_owned();
        }
        let err = World::from_scene(&scene, &RunOptions::default())
            .unwrap_err()
            .to_string();
        assert!(
            err.contains(word) && err.contains("giant.ron") && err.contains("[0].command.target"),
            "{err}"
        );
    }
}
