//! A character's reactions (`reactions: (impact_blend, support_aware, honest_support)`):
//! impacts count strikes from objects, never the feet's support; honest support lets a
//! character held up by nothing but its servos fall.

#![expect(clippy::unwrap_used, reason = "test helpers panic on broken fixtures")]

#[expect(dead_code, reason = "these tests use only some of the shared helpers")]
mod support;

use std::path::Path;

use kdcap_scene::{CharacterReport, Run, RunOptions, Scene, World};

use support::workspace;

/// One "actor" on the stand-in script `script` with `reactions` and extra `fields`, plus
/// `objects`, run for `seconds` (the whole performance when `None`).
fn run(script: &str, fields: &str, objects: &str, seconds: Option<f64>) -> CharacterReport {
    let text = format!(
        r#"(characters: [(name: "actor", source: StandIn("{script}"), {fields})], objects: [{objects}])"#
    );
    let scene = Scene::parse(&text, Path::new("inline.ron"), &workspace()).unwrap();
    let mut world = World::from_scene(&scene, &RunOptions::default()).unwrap();
    let seconds = seconds.unwrap_or_else(|| world.longest_source_s());
    let report = Run::for_seconds(seconds).on(&mut world);
    report.characters[0].clone()
}

#[test]
fn walking_on_open_ground_counts_no_impact() {
    for script in ["stroll", "default"] {
        let r = run(script, "reactions: (impact_blend: true)", "", None);
        println!("{script}: {} impacts", r.impacts);
        assert_eq!(r.impacts, 0, "{script}");
    }
}

#[test]
fn a_fast_ball_into_the_chest_is_counted() {
    // 4 kg at 8 m/s from 0.6 m in front of the chest (the performer faces +Z).
    let ball = r#"(name: "ball", shape: Sphere(radius_m: 0.1), body: Dynamic(mass_kg: 4.0),
        position: (0.0, 1.3, 0.6), velocity_m_per_s: (0.0, 0.0, -8.0), ccd: true)"#;
    let r = run(
        "default",
        "reactions: (impact_blend: true)",
        ball,
        Some(0.5),
    );
    // Each segment the ball strikes counts once (chest, and what it glances on the way).
    println!("4 kg ball at 8 m/s: {} impacts", r.impacts);
    assert!(r.impacts >= 1, "the ball's strike was not counted");
}

#[test]
fn the_tetherball_hits_are_counted() {
    let scene = Scene::load(&workspace().join("scenes/tetherball.ron")).unwrap();
    let mut world = World::from_scene(&scene, &RunOptions::default()).unwrap();
    let seconds = world.longest_source_s();
    let report = Run::for_seconds(seconds).on(&mut world);
    let impacts = report.characters[0].impacts;
    println!("tetherball over {seconds:.1} s: {impacts} impacts");
    assert!(impacts >= 1);
}

#[test]
fn held_up_by_nothing_it_falls_with_honest_support_only() {
    let raised = "root: (offset_m: (0, 1, 0))";
    let honest = run(
        "default",
        &format!("{raised}, reactions: (honest_support: true)"),
        "",
        Some(3.0),
    );
    let paper = run(
        "default",
        &format!("{raised}, reactions: (honest_support: false)"),
        "",
        Some(3.0),
    );
    println!(
        "raised 1 m: honest support fell {} at {:?} s; the paper's fell {} (tracking rms {:.3} m)",
        honest.fell, honest.fell_at_s, paper.fell, paper.tracking_rms_m
    );
    assert!(honest.fell, "with honest support it hung in the air");
    assert!(!paper.fell, "the paper's servos hold it up");
}

#[test]
fn support_aware_multipliers_on_the_cmu_clips() {
    let clips = kdcap_testkit::testdata::shared_data_files("mocap/cmu", ".bvh").unwrap_or_default();
    let scene = Scene::load(&workspace().join("scenes/default.ron")).unwrap();
    for clip in clips {
        let name = clip.file_name().unwrap().to_string_lossy().into_owned();
        let mut reports = Vec::new();
        for support_aware in [false, true] {
            let options = RunOptions {
                clips: vec![clip.clone()],
                ..RunOptions::default()
            };
            let mut world = World::from_scene(&scene, &options).unwrap();
            let reactions = kdcap_scene::Reactions {
                support_aware,
                ..world.characters[0].reactions()
            };
            world.characters[0].set_reactions(reactions);
            let seconds = world.longest_source_s();
            let report = Run::for_seconds(seconds).on(&mut world);
            let c = report.characters[0].clone();
            println!(
                "{name} support_aware {support_aware}: tracking rms {:.4} m, root rms {:.4} m, \
                 balance margin median {:.4} m, COM outside {:.3}, support area {:.4} m², fell {}",
                c.tracking_rms_m,
                c.root_rms_m,
                c.balance_margin_m_median,
                c.com_outside_fraction,
                c.support_area_m2_median,
                c.fell
            );
            reports.push(c);
        }
        assert!(
            !reports[1].fell,
            "{name} fell with support-aware multipliers"
        );
    }
}
