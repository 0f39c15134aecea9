//! `SceneSim` on the real default scene, stepped directly (no thread, no window): commands
//! change the controller (through the scene's commands, so takes record them) and the
//! transport drives the performance the character follows.

use std::path::Path;

use glam::Vec3;
use kdcap::sim::{SceneSim, SimCommand, SimWorld, Snapshot, TakeConfig, TransportCommand};
use kdcap_kd::{DampingMode, Gains, ServoMode};
use kdcap_scene::{Command, ObjectCommand, RunOptions, Scene, World};

fn default_sim() -> SceneSim {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/default.ron");
    let scene = Scene::load(&path).expect("scenes/default.ron loads");
    let world = World::from_scene(&scene, &RunOptions::default()).expect("the world builds");
    SceneSim::new(world, "default")
}

/// The default scene's simulation, recording its takes into `takes_dir`.
fn recording_default_sim(takes_dir: &Path) -> SceneSim {
    let config = TakeConfig {
        scene_file: Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/default.ron"),
        scene_text: None,
        options: RunOptions::default(),
        takes_dir: takes_dir.to_owned(),
    };
    default_sim().with_takes(config)
}

fn run_for(sim: &mut SceneSim, seconds: f64) -> Snapshot {
    let steps = (seconds / sim.dt_s()).round() as usize;
    for _ in 0..steps {
        sim.step();
    }
    let mut snap = Snapshot::default();
    sim.fill_snapshot(&mut snap);
    snap
}

fn ghost_distance(a: &Snapshot, b: &Snapshot) -> f32 {
    let bones = |s: &Snapshot| -> Vec<Vec3> {
        s.characters[0]
            .ghost_bones
            .iter()
            .flatten()
            .copied()
            .collect()
    };
    bones(a)
        .iter()
        .zip(bones(b))
        .map(|(p, q)| p.distance(q))
        .fold(0.0, f32::max)
}

#[test]
fn transport_pauses_and_resumes_the_performance() {
    let mut sim = default_sim();
    // The default performance reaches with the right hand from 4 s on.
    let before = run_for(&mut sim, 4.5);
    let later = run_for(&mut sim, 1.0);
    assert!(
        ghost_distance(&before, &later) > 0.05,
        "the performance moves while playing"
    );
    sim.apply(&SimCommand::Transport {
        source: 0,
        command: TransportCommand::Pause,
    })
    .unwrap();
    let paused = run_for(&mut sim, 0.05);
    let still = run_for(&mut sim, 1.0);
    assert!(
        ghost_distance(&paused, &still) < 1e-6,
        "paused: the ghost holds"
    );
    assert!(!still.transport[0].playing);
    sim.apply(&SimCommand::Transport {
        source: 0,
        command: TransportCommand::Play,
    })
    .unwrap();
    // 5.5 s → 9 s of the performance: the reach ends at 7 s and the arm comes back down.
    let resumed = run_for(&mut sim, 3.5);
    assert!(ghost_distance(&still, &resumed) > 0.05, "playing again");
    assert!(sim.sim_time_s() > 8.0);
}

#[test]
fn commands_change_the_controller_and_bad_ones_are_refused() {
    let mut sim = default_sim();
    let actor = sim.world().characters[0].name.clone();
    let gains = Gains::preset("glider").unwrap();
    sim.apply(&SimCommand::gains(&actor, gains)).unwrap();
    assert_eq!(sim.world().characters[0].controller.gains, gains);
    let segment = sim.world().characters[0].character.spec().segments[2]
        .kind
        .name();
    sim.apply(&SimCommand::multiplier(&actor, segment, 7.0))
        .unwrap();
    assert_eq!(sim.world().characters[0].controller.multipliers.get(2), 7.0);
    sim.apply(&SimCommand::scene(&actor, Command::PaperMultipliers))
        .unwrap();
    assert_eq!(sim.world().characters[0].controller.multipliers.get(2), 1.0);
    let bad = [
        SimCommand::gains(
            &actor,
            Gains {
                kp: f32::NAN,
                ..gains
            },
        ),
        SimCommand::multiplier(&actor, "tail", 1.0),
        SimCommand::multiplier(&actor, segment, f32::NAN),
        SimCommand::scene("nobody", Command::Kinematic(false)),
        SimCommand::object(ObjectCommand::Remove {
            object: "ghost".to_owned(),
        }),
        SimCommand::Transport {
            source: 0,
            command: TransportCommand::SetSpeed(-2.0),
        },
    ];
    for command in bad {
        let err = sim.apply(&command).unwrap_err();
        assert!(!err.is_empty(), "{command:?}");
    }
    assert_eq!(sim.world().characters[0].controller.gains, gains);
}

#[test]
fn multiplier_damping_servo_and_time_offset_edits_are_recorded_and_replay_bit_for_bit() {
    let takes = tempfile::tempdir().unwrap();
    let mut sim = recording_default_sim(takes.path());
    sim.apply(&SimCommand::RecordStart).unwrap();
    run_for(&mut sim, 0.1);
    let left_foot = sim.world().characters[0]
        .character
        .spec()
        .find(kdcap_physics::SegmentKind::LeftFoot)
        .unwrap();
    let actor = sim.world().characters[0].name.clone();
    let edits = [
        SimCommand::multiplier(&actor, "left_foot", 40.0),
        SimCommand::scene(&actor, Command::Damping(DampingMode::Absolute)),
        SimCommand::scene(&actor, Command::Servo(ServoMode::Explicit)),
        // The transport's time offset is in the take as the samples it delivered.
        SimCommand::Transport {
            source: 0,
            command: TransportCommand::SetOffset(0.5),
        },
    ];
    for edit in &edits {
        sim.apply(edit).unwrap();
        run_for(&mut sim, 0.05);
    }
    let controller = &sim.world().characters[0].controller;
    assert_eq!(controller.multipliers.get(left_foot), 40.0);
    assert_eq!(controller.damping, DampingMode::Absolute);
    assert_eq!(controller.servo, ServoMode::Explicit);
    sim.apply(&SimCommand::scene(&actor, Command::PaperMultipliers))
        .unwrap();
    run_for(&mut sim, 0.1);
    let recorded_hash = sim.world().state_hash();
    sim.apply(&SimCommand::RecordStop).unwrap();
    let dir = takes.path().join("default-001");
    let commands = std::fs::read_to_string(dir.join("commands.ron")).unwrap();
    for text in [
        "Multiplier(segment:\"left_foot\",value:40.0",
        "Damping(absolute)",
        "Servo(explicit)",
        "PaperMultipliers",
    ] {
        assert!(
            commands.replace([' ', '\n'], "").contains(text),
            "{text} not in {commands}"
        );
    }
    // The take re-simulates to the very state the GUI reached.
    let replay =
        kdcap_take::replay_take(&dir, &kdcap_take::ReplayChanges::default(), |_| {}).unwrap();
    assert_eq!(replay.report.state_hash, recorded_hash);
    // Without the edits the run ends elsewhere: they changed the simulation.
    let plain = kdcap_take::replay_take(
        &dir,
        &kdcap_take::ReplayChanges {
            commands: Some(kdcap_scene::CommandList::default()),
            ..kdcap_take::ReplayChanges::default()
        },
        |_| {},
    )
    .unwrap();
    assert_ne!(plain.report.state_hash, recorded_hash);
}

#[test]
fn a_gui_push_and_reaction_switch_show_in_the_snapshot_and_replay_bit_for_bit() {
    let takes = tempfile::tempdir().unwrap();
    let mut sim = recording_default_sim(takes.path());
    sim.apply(&SimCommand::RecordStart).unwrap();
    run_for(&mut sim, 0.1);
    let actor = sim.world().characters[0].name.clone();
    let push = kdcap::ui::reactions_section::PushTool::default().command(&actor);
    sim.apply(&push).unwrap();
    let acting = run_for(&mut sim, 0.05);
    let arrows = &acting.characters[0].pushes;
    assert_eq!(arrows.len(), 1, "the push acts for 0.1 s");
    assert_eq!(arrows[0].force_n, Vec3::new(0.0, 0.0, 200.0));
    let done = run_for(&mut sim, 0.1);
    assert!(done.characters[0].pushes.is_empty(), "the push ended");
    let reactions = kdcap_scene::Reactions {
        honest_support: true,
        ..done.characters[0].reactions
    };
    let switch = Command::Reactions {
        impact_blend: Some(reactions.impact_blend),
        support_aware: Some(reactions.support_aware),
        honest_support: Some(reactions.honest_support),
    };
    sim.apply(&SimCommand::scene(&actor, switch)).unwrap();
    let after = run_for(&mut sim, 0.05);
    assert!(after.characters[0].reactions.honest_support);
    let tail = Command::Push {
        segment: "tail".to_owned(),
        force_n: Vec3::Z,
        seconds: 0.1,
    };
    let refused = sim.apply(&SimCommand::scene(&actor, tail));
    assert!(refused.is_err());
    let recorded_hash = sim.world().state_hash();
    sim.apply(&SimCommand::RecordStop).unwrap();
    let dir = takes.path().join("default-001");
    let commands = std::fs::read_to_string(dir.join("commands.ron")).unwrap();
    assert!(commands.contains("Push("), "{commands}");
    assert!(commands.contains("Reactions("), "{commands}");
    let replay =
        kdcap_take::replay_take(&dir, &kdcap_take::ReplayChanges::default(), |_| {}).unwrap();
    assert_eq!(replay.report.state_hash, recorded_hash);
}
