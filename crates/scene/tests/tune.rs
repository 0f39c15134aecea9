//! Gain tuning on the default stand-in character: a tiny search is reproducible (same seed,
//! same gains), its push is measured against the unpushed run, and the stability advisor reads
//! the real character's loads (the explicit servo at the paper's gains flagged at 1/480 s, the
//! stable form at every preset not).

#![expect(clippy::unwrap_used, reason = "test helpers panic on broken fixtures")]

use std::path::Path;

use kdcap_kd::{GainPreset, ServoMode, stability::violations};
use kdcap_scene::tune::{Evaluator, Goal, NelderMead, tune};
use kdcap_scene::{RunOptions, Scene, World};

const SCENE: &str = r#"(physics_dt_s: 0.0020833333333333333,
    characters: [(name: "actor", source: StandIn("default"), preset: "default")])"#;

fn scene() -> Scene {
    Scene::parse(SCENE, Path::new("inline.ron"), Path::new(".")).unwrap()
}

const GOAL: &str = "(seconds: 1.0, push: (at_s: 0.4, duration_s: 0.1, force_n: (200, 0, 0), \
     min_deviation_m: 0.01, recover_within_s: 0.5), max_feet_displacement_m: 0.05)";

#[test]
fn the_same_seed_gives_the_same_gains() {
    let scene = scene();
    let goal = Goal::parse(GOAL, Path::new("goal.ron")).unwrap();
    let evaluator = Evaluator::new(&scene, &RunOptions::default(), None, &goal, 2).unwrap();
    let search = |seed| NelderMead {
        seed,
        budget: 3,
        ..NelderMead::default()
    };
    let mut seen = Vec::new();
    let first = tune(&evaluator, &goal, &search(5), |p| seen.push(p.evaluated)).unwrap();
    let again = tune(&evaluator, &goal, &search(5), |_| ()).unwrap();
    let other = tune(&evaluator, &goal, &search(6), |_| ()).unwrap();
    assert_eq!(seen, vec![3], "the initial simplex is one batch");
    assert_eq!(first.candidates.len(), 3);
    assert_eq!(first.best, again.best);
    assert_eq!(first.candidates, again.candidates);
    assert_ne!(first.candidates[1].candidate, other.candidates[1].candidate);
    // The start is the scene's own gains, and the push shows on the chest.
    let start = &first.start;
    assert_eq!(start.candidate.gains, GainPreset::Default.gains());
    let deviation = start.measures.push_deviation_m.unwrap();
    assert!(deviation > 0.005, "the push moved the chest {deviation} m");
    assert!(start.measures.tracking_rms_m > 0.0);
    assert!(
        start.measures.unstable_servos.is_empty(),
        "{:?}",
        start.measures
    );
    println!("{}", first.to_json());
}

#[test]
fn the_advisor_flags_the_explicit_servo_and_not_the_stable_presets() {
    let scene = scene();
    for preset in GainPreset::ALL {
        for servo in [ServoMode::Stable, ServoMode::Explicit] {
            let options = RunOptions {
                preset: Some(preset),
                servo: Some(servo),
                ..RunOptions::default()
            };
            let mut world = World::from_scene(&scene, &options).unwrap();
            let dt = world.dt_s() as f32;
            let c = &mut world.characters[0];
            c.controller.refresh_loads(&world.physics, &c.character);
            let margins = c.controller.stability(dt);
            let flagged: Vec<String> = violations(&margins).map(ToString::to_string).collect();
            println!("{preset} {servo:?}: {} flagged", flagged.len());
            match servo {
                ServoMode::Stable => assert!(flagged.is_empty(), "{preset}: {flagged:?}"),
                ServoMode::Explicit => {
                    if preset == GainPreset::Default {
                        assert!(!flagged.is_empty(), "explicit at {preset} not flagged");
                    }
                }
            }
        }
    }
}
