//! Root modifiers in a running scene: a mirrored performance reaches with the other hand, on the
//! other side, and a delayed one does it later; the simulated character follows both.

#![expect(clippy::unwrap_used, reason = "test helpers panic on broken fixtures")]

use std::path::Path;

use glam::Vec3;
use kdcap_physics::SegmentKind;
use kdcap_scene::{Run, RunOptions, Scene, World};

/// The simulated left and right hands after `seconds` of the default stand-in (which reaches
/// out with its right hand to (-0.3, 1.35, 0.45) from 4 s to 7 s) with `root` modifiers.
fn hands_at(seconds: f64, root: &str) -> [Vec3; 2] {
    let text = format!("(characters: [(name: \"a\", source: StandIn(\"default\"), root: {root})])");
    let scene = Scene::parse(&text, Path::new("inline.ron"), Path::new(".")).unwrap();
    let mut world = World::from_scene(&scene, &RunOptions::default()).unwrap();
    let report = Run::for_seconds(seconds).on(&mut world);
    let c = &report.characters[0];
    assert!(c.nan_events == 0 && !c.fell, "{root}: {c:?}");
    let a = world.character("a").unwrap();
    let spec = a.character.spec();
    [SegmentKind::LeftHand, SegmentKind::RightHand]
        .map(|k| a.state().segments[spec.find(k).unwrap()].com_m)
}

#[test]
fn a_mirrored_performance_reaches_with_the_other_hand_on_the_other_side() {
    let [left, right] = hands_at(6.0, "()");
    println!("plain: left {left:.3} right {right:.3}");
    assert!(
        right.y > 1.2 && right.x < -0.15 && left.y < 1.0,
        "{left} {right}"
    );
    let [m_left, m_right] = hands_at(6.0, "(mirror: true)");
    println!("mirrored: left {m_left:.3} right {m_right:.3}");
    assert!(
        m_left.y > 1.2 && m_left.x > 0.15 && m_right.y < 1.0,
        "{m_left} {m_right}"
    );
    // The mirror image of the plain reach, to within what the simulation adds.
    let reflected = Vec3::new(-right.x, right.y, right.z);
    assert!(m_left.distance(reflected) < 0.05, "{m_left} vs {reflected}");
}

#[test]
fn a_delayed_performance_reaches_later() {
    let [_, right] = hands_at(6.0, "(time_shift_s: 2.5)");
    assert!(right.y < 1.0, "already reaching at 6 s: {right}");
    let [_, right] = hands_at(9.0, "(time_shift_s: 2.5)");
    assert!(right.y > 1.2, "not reaching at 9 s: {right}");
}
