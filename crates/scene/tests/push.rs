//! The `Push` command: a known force on one segment for a while. The default scene's actor
//! pushed on the chest gives way and comes back, its feet stay put, and a take with the push
//! replays bit for bit.

#![expect(clippy::unwrap_used, reason = "test helpers panic on broken fixtures")]

#[expect(dead_code, reason = "these tests use only some of the shared helpers")]
mod support;

use std::path::Path;

use glam::Vec3;
use kdcap_physics::SegmentKind;
use kdcap_scene::{CommandList, Run, RunObserver, RunOptions, Scene, World};
use kdcap_take::{ReplayChanges, replay_take, run_scene};

use support::workspace;

const PUSH_AT_S: f64 = 3.0;
const RECOVERY_S: f64 = 1.5;

const PUSH: &str = r#"[
    (at_s: 3.0, character: "actor", command: Push(segment: "chest", force_n: (0, 0, 200), seconds: 0.1)),
]"#;

/// Per step: time, chest COM, both feet's COMs.
#[derive(Default)]
struct Track(Vec<(f64, Vec3, Vec3, Vec3)>);

impl RunObserver for Track {
    fn stepped(&mut self, world: &World) {
        let actor = &world.characters[0];
        let spec = actor.character.spec();
        let com = |kind| actor.state().segments[spec.find(kind).unwrap()].com_m;
        self.0.push((
            world.time_s(),
            com(SegmentKind::Chest),
            com(SegmentKind::LeftFoot),
            com(SegmentKind::RightFoot),
        ));
    }
}

fn default_scene() -> Scene {
    Scene::load(&workspace().join("scenes/default.ron")).unwrap()
}

fn run(commands: &CommandList, seconds: f64) -> Track {
    let mut world = World::from_scene(&default_scene(), &RunOptions::default()).unwrap();
    let mut track = Track::default();
    Run::for_seconds(seconds)
        .commands(commands)
        .observer(&mut track)
        .on(&mut world);
    track
}

#[test]
fn a_push_on_the_chest_gives_way_comes_back_and_leaves_the_feet() {
    let seconds = PUSH_AT_S + RECOVERY_S + 0.01;
    let plain = run(&CommandList::default(), seconds);
    let pushed = run(
        &CommandList::parse(PUSH, Path::new("push.ron")).unwrap(),
        seconds,
    );
    assert_eq!(plain.0.len(), pushed.0.len());
    let mut peak = 0.0_f32;
    let mut feet = 0.0_f32;
    let mut at_recovery = f32::NAN;
    for (a, b) in plain.0.iter().zip(&pushed.0) {
        let chest = (a.1 - b.1).length();
        peak = peak.max(chest);
        feet = feet.max((a.2 - b.2).length()).max((a.3 - b.3).length());
        if at_recovery.is_nan() && b.0 >= PUSH_AT_S + RECOVERY_S - 1e-9 {
            at_recovery = chest;
        }
        if b.0 < PUSH_AT_S {
            assert_eq!(a.1, b.1, "the runs differ before the push at {} s", b.0);
        }
    }
    println!(
        "chest: peak deviation {:.1} cm, {:.1} cm at {RECOVERY_S} s after; feet moved {:.2} cm",
        peak * 100.0,
        at_recovery * 100.0,
        feet * 100.0
    );
    assert!(peak >= 0.05, "the chest gave way {:.1} cm", peak * 100.0);
    assert!(
        at_recovery <= 0.03,
        "the chest is {:.1} cm off {RECOVERY_S} s after",
        at_recovery * 100.0
    );
    assert!(feet <= 0.03, "the feet moved {:.1} cm", feet * 100.0);
}

#[test]
fn a_take_with_a_push_replays_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let take = dir.path().join("take");
    let list = CommandList::parse(
        r#"[(at_s: 0.2, character: "actor", command: Push(segment: "chest", force_n: (0, 0, 200), seconds: 0.1))]"#,
        Path::new("push.ron"),
    )
    .unwrap();
    let options = RunOptions {
        seconds: Some(0.4),
        ..RunOptions::default()
    };
    let scene = workspace().join("scenes/default.ron");
    let recorded = run_scene(&scene, &options, &list, Some(&take), |e| {
        panic!("write error: {e}")
    })
    .unwrap();
    let plain = run_scene(&scene, &options, &CommandList::default(), None, |_| {}).unwrap();
    assert_ne!(plain.report.state_hash, recorded.report.state_hash);
    let replayed = replay_take(&take, &ReplayChanges::default(), |e| {
        panic!("write error: {e}")
    })
    .unwrap();
    assert_eq!(replayed.report.state_hash, recorded.report.state_hash);
}

#[test]
fn bad_pushes_are_refused_where_they_are_written() {
    let world = World::from_scene(&default_scene(), &RunOptions::default()).unwrap();
    let unknown = CommandList::parse(
        r#"[(at_s: 1, character: "actor", command: Push(segment: "tail", force_n: (0, 0, 1), seconds: 0.1))]"#,
        Path::new("push.ron"),
    )
    .unwrap_err();
    assert!(
        unknown.to_string().contains("[0].command.segment"),
        "{unknown}"
    );
    let forever = CommandList::parse(
        r#"[(at_s: 1, character: "actor", command: Push(segment: "chest", force_n: (0, 0, 1), seconds: 1e9))]"#,
        Path::new("push.ron"),
    )
    .unwrap_err();
    assert!(
        forever.to_string().contains("[0].command.seconds"),
        "{forever}"
    );
    let nobody = CommandList::parse(
        r#"[(at_s: 1, character: "nobody", command: Push(segment: "chest", force_n: (0, 0, 1), seconds: 0.1))]"#,
        Path::new("push.ron"),
    )
    .unwrap();
    assert!(nobody.check(&world).is_err());
}
