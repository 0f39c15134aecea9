//! Scenes let go when the performance does: the stapler, balloon and tug-of-war scenes
//! release their grasps in their own commands, and the live rule releases the stapler's
//! hands when its commands do not.

#![expect(clippy::unwrap_used, reason = "test helpers panic on broken fixtures")]

#[expect(dead_code, reason = "these tests use only some of the shared helpers")]
mod support;

use kdcap_scene::{CharacterReport, Command, RunOptions, Scene, run_headless};

use support::workspace;

fn scene(name: &str) -> Scene {
    Scene::load(&workspace().join(format!("scenes/{name}.ron"))).unwrap()
}

/// Each grasp of `c` that held: (hand, start, end).
fn held(c: &CharacterReport) -> Vec<(String, f64, Option<f64>)> {
    c.grasps
        .iter()
        .filter(|g| g.refused_reason.is_none())
        .map(|g| (g.hand.clone(), g.start_s, g.end_s))
        .collect()
}

#[test]
fn the_scenes_release_their_grasps_when_the_performance_lets_go() {
    for (name, let_go_s) in [("stapler", 20.0), ("balloon", 21.0), ("tug_of_war", 20.0)] {
        let report = run_headless(&scene(name), &RunOptions::default()).unwrap();
        for c in &report.characters {
            let grasps = held(c);
            println!("{name} {}: {grasps:?}", c.name);
            assert!(!grasps.is_empty(), "{name}: {} held nothing", c.name);
            for (hand, start, end) in grasps {
                let end = end.unwrap_or_else(|| panic!("{name}: the {hand} hand never let go"));
                assert!(
                    end > start + 1.0 && (end - let_go_s).abs() < 0.01,
                    "{name}: the {hand} hand let go at {end} s"
                );
            }
        }
    }
}

#[test]
fn dropped_arms_let_the_stapler_go_without_a_release_command() {
    let mut s = scene("stapler");
    s.commands
        .retain(|c| !matches!(c.command, Command::Release { .. }));
    let report = run_headless(&s, &RunOptions::default()).unwrap();
    let grasps = held(&report.characters[0]);
    println!("stapler without releases: {grasps:?}");
    assert_eq!(grasps.len(), 2);
    for (hand, _, end) in grasps {
        let end = end.unwrap_or_else(|| panic!("the {hand} hand held on"));
        // The performance drops its arms from 20 s on.
        assert!(
            (20.0..21.5).contains(&end),
            "the {hand} hand let go at {end} s"
        );
    }
}
