//! scenes/glider.ron: the thrust board stays in the air under its rider, turns with the
//! rider's facing and, over the whole performance, flies the slalom: its gates in order, low,
//! the rider on board.

#![expect(clippy::unwrap_used, reason = "test helpers panic on broken fixtures")]

use std::path::Path;

use glam::Vec3;
use kdcap_scene::{Run, RunOptions, Scene, World};

/// The board's heading: the yaw of its local +Z, degrees.
fn heading_deg(world: &World) -> f32 {
    let (_, q) = world.objects.get("glider").unwrap().pose(&world.physics);
    let f = q * Vec3::Z;
    f.x.atan2(f.z).to_degrees()
}

#[test]
fn the_board_flies_under_its_rider_and_follows_the_turn() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/glider.ron");
    let scene = Scene::load(&path).unwrap();
    let mut world = World::from_scene(&scene, &RunOptions::default()).unwrap();
    let dt = world.dt_s();
    let (mut airborne_s, mut farthest_m) = (0.0, 0.0_f32);
    let (mut before_turn, mut after_turn) = (None, None);
    for _ in 0..(world.longest_source_s() / dt).round() as usize {
        world.step();
        let (board, _) = world.objects.get("glider").unwrap().pose(&world.physics);
        // Airborne: well clear of the ground (the board is 6 cm thick).
        if board.y > 0.5 {
            airborne_s += dt;
        }
        let pelvis = world.characters[0].state().segments[0].com_m;
        farthest_m = farthest_m.max((board - pelvis).with_y(0.0).length());
        let t = world.time_s();
        // The performer turns 90° left from 11 s.
        if (t - 10.9).abs() < 0.5 * dt {
            before_turn = Some(heading_deg(&world));
        }
        if (t - 14.4).abs() < 0.5 * dt {
            after_turn = Some(heading_deg(&world));
        }
    }
    let report = Run::for_seconds(0.0).on(&mut world);
    let (before, after) = (before_turn.unwrap(), after_turn.unwrap());
    println!(
        "airborne {airborne_s:.2} s, board at most {farthest_m:.3} m from the pelvis, heading {before:.1}° → {after:.1}°; {:?}",
        report.objects
    );
    assert_eq!(report.characters[0].nan_events, 0);
    assert!(airborne_s >= 10.0, "airborne for {airborne_s} s");
    assert!(
        farthest_m < 0.3,
        "the board left its rider ({farthest_m} m)"
    );
    assert!(after - before >= 45.0, "heading {before}° → {after}°");
    let passed: Vec<(String, f64)> = report
        .objects
        .iter()
        .filter_map(|o| Some((o.name.clone(), o.gate.as_ref()?.passed_at_s?)))
        .collect();
    assert!(passed.len() >= 3, "gates passed: {passed:?}");
    assert!(
        passed.windows(2).all(|w| w[0].1 < w[1].1),
        "gates out of order: {passed:?}"
    );
    assert!(
        passed.iter().all(|(_, at)| *at > 1.0),
        "the board starts in a gate: {passed:?}"
    );
    let board = report.objects.iter().find(|o| o.name == "glider").unwrap();
    assert!(board.max_height_m <= 5.0, "{board:?}");
    assert!(!report.characters[0].fell, "the rider fell");
}
