//! Controller and time-offset commands (`Multiplier`, `ClassMultiplier`, `PaperMultipliers`,
//! `Damping`, `Servo`, `TimeOffset`): checked at parse, applied at the step boundary after
//! their time, and replayed bit-identically from a take.

#![expect(clippy::unwrap_used, reason = "test helpers panic on broken fixtures")]

mod support;

use std::path::Path;

use kdcap_kd::{DampingMode, ServoMode};
use kdcap_physics::SegmentKind;
use kdcap_physics::Targets;
use kdcap_scene::{
    Command, CommandError, CommandList, Run, RunOptions, SceneError, TimedCommand, World,
};
use kdcap_take::{ReplayChanges, replay_take, run_scene};

use support::{actor_world, workspace};

fn commands(text: &str) -> CommandList {
    CommandList::parse(text, Path::new("commands.ron")).unwrap()
}

fn multiplier(world: &World, kind: SegmentKind) -> f32 {
    let actor = &world.characters[0];
    let body = actor.character.spec().find(kind).unwrap();
    actor.controller.multipliers.get(body)
}

const CONTROL: &str = r#"[
    (at_s: 0.1, character: "actor", command: Multiplier(segment: "left_foot", value: 50.0)),
    (at_s: 0.1, character: "actor", command: ClassMultiplier(class: "lower_leg", value: 10.0)),
    (at_s: 0.1, character: "actor", command: Damping(absolute)),
    (at_s: 0.1, character: "actor", command: Servo(explicit)),
    (at_s: 0.2, character: "actor", command: PaperMultipliers),
]"#;

#[test]
fn multiplier_and_mode_commands_apply_at_the_step_after_their_time() {
    let list = commands(CONTROL);
    // Just before 0.1 s nothing has changed.
    let mut before = actor_world();
    list.check(&before).unwrap();
    Run::for_seconds(0.09).commands(&list).on(&mut before);
    assert_eq!(multiplier(&before, SegmentKind::LeftFoot), 125.0);
    assert_eq!(multiplier(&before, SegmentKind::LeftShin), 25.0);
    let controller = &before.characters[0].controller;
    assert_eq!(controller.damping, DampingMode::Relative);
    assert_eq!(controller.servo, ServoMode::Stable);
    // After 0.1 s: the foot, both shins and the modes are set; other segments keep theirs.
    let mut after = actor_world();
    Run::for_seconds(0.11).commands(&list).on(&mut after);
    assert_eq!(multiplier(&after, SegmentKind::LeftFoot), 50.0);
    assert_eq!(multiplier(&after, SegmentKind::RightFoot), 125.0);
    assert_eq!(multiplier(&after, SegmentKind::LeftShin), 10.0);
    assert_eq!(multiplier(&after, SegmentKind::RightShin), 10.0);
    assert_eq!(multiplier(&after, SegmentKind::LeftThigh), 5.0);
    let controller = &after.characters[0].controller;
    assert_eq!(controller.damping, DampingMode::Absolute);
    assert_eq!(controller.servo, ServoMode::Explicit);
    // After 0.2 s the paper's defaults are back.
    let mut reset = actor_world();
    Run::for_seconds(0.21).commands(&list).on(&mut reset);
    assert_eq!(multiplier(&reset, SegmentKind::LeftFoot), 125.0);
    assert_eq!(multiplier(&reset, SegmentKind::LeftShin), 25.0);
}

/// Every step's targets of a run of `steps` steps, with `command` applied before step `at`.
fn targets_per_step(steps: usize, at: usize, command: Option<&Command>) -> Vec<Targets> {
    let mut world = actor_world();
    let mut out = Vec::with_capacity(steps);
    for k in 0..steps {
        if k == at
            && let Some(command) = command
        {
            let timed = TimedCommand {
                at_s: world.time_s(),
                character: "actor".into(),
                command: command.clone(),
            };
            world.try_command(&timed).unwrap();
        }
        world.step();
        out.push(world.characters[0].targets().clone());
    }
    out
}

/// Asserts the sampled targets (segment poses, joint rotations) agree to float precision;
/// returns the largest distance between the COM targets, which are bridged between frames.
fn assert_targets_close(a: &Targets, b: &Targets, context: &str) -> f32 {
    for (p, q) in a.poses.origins_m.iter().zip(&b.poses.origins_m) {
        assert!(p.distance(*q) < 1e-5, "{context}: origin {p} vs {q}");
    }
    for (p, q) in a.joint_rotations.iter().zip(&b.joint_rotations) {
        assert!(
            p.dot(*q).abs() > 1.0 - 1e-6,
            "{context}: rotation {p} vs {q}"
        );
    }
    a.com_m
        .iter()
        .zip(&b.com_m)
        .map(|(p, q)| p.distance(*q))
        .fold(0.0, f32::max)
}

#[test]
fn a_time_offset_delays_the_targets() {
    // 1/480 s steps: 0.25 s is 120 steps; the offset is set at 0.5 s (step 240).
    let (lag, at, steps) = (120, 240, 720);
    let plain = targets_per_step(steps, at, None);
    let delayed = targets_per_step(steps, at, Some(&Command::TimeOffset(0.25)));
    // Before the command both runs see the same targets.
    for k in 0..at {
        let com = assert_targets_close(&delayed[k], &plain[k], &format!("step {k}"));
        assert!(com < 1e-6, "step {k}: COM {com} m apart");
    }
    // The source only moves forward: the character holds until its time catches up, then
    // its target at t is the plain one at t − 0.25 s: the sampled targets at once, the COM
    // targets (bridged from frame to frame) within six 120 Hz frames.
    for k in at..at + lag {
        assert_eq!(
            delayed[k].poses.origins_m,
            delayed[at - 1].poses.origins_m,
            "step {k}: not held"
        );
    }
    let settled = at + lag + 24;
    let mut moved = 0.0_f32;
    for k in settled..steps {
        let com = assert_targets_close(&delayed[k], &plain[k - lag], &format!("step {k}"));
        assert!(
            com < 1e-5,
            "step {k}: COM {com} m from the plain run's at t − 0.25 s"
        );
        moved = moved.max(delayed[k].com_m[0].distance(plain[k].com_m[0]));
    }
    // The delay shows: the delayed targets are not the plain ones.
    assert!(moved > 1e-3, "the delayed targets never differ ({moved} m)");
}

#[test]
fn bad_controller_commands_say_where_and_why() {
    for (text, field) in [
        (
            r#"[(at_s: 0.0, character: "actor", command: Multiplier(segment: "tail", value: 2.0))]"#,
            "[0].command.segment",
        ),
        (
            r#"[(at_s: 0.0, character: "actor", command: ClassMultiplier(class: "wing", value: 2.0))]"#,
            "[0].command.class",
        ),
        (
            r#"[(at_s: 0.0, character: "actor", command: Multiplier(segment: "head", value: -1.0))]"#,
            "[0].command.value",
        ),
        (
            r#"[(at_s: 0.0, character: "actor", command: TimeOffset(1e9))]"#,
            "[0].command",
        ),
    ] {
        let err = CommandList::parse(text, Path::new("c.ron")).unwrap_err();
        assert!(matches!(err, SceneError::Invalid { .. }), "{err}");
        assert!(err.to_string().contains(field), "{field}: {err}");
    }
    let err = CommandList::parse(
        r#"[(at_s: 0.0, character: "actor", command: Damping(sideways))]"#,
        Path::new("c.ron"),
    )
    .unwrap_err();
    assert!(matches!(err, SceneError::Syntax { .. }), "{err}");
    // Through the scene's command path too (the GUI's way): refused, nothing changed.
    let mut world = actor_world();
    let refused = world.try_command(&TimedCommand {
        at_s: 0.0,
        character: "actor".into(),
        command: Command::Multiplier {
            segment: "left_foot".into(),
            value: f32::NAN,
        },
    });
    let refused = refused.unwrap_err();
    assert!(
        matches!(&refused, CommandError::Invalid(e) if e.field == "value"),
        "{refused:?}"
    );
    assert!(refused.to_string().contains("multiplier"));
    assert_eq!(multiplier(&world, SegmentKind::LeftFoot), 125.0);
}

#[test]
fn a_take_with_controller_commands_replays_bit_identically() {
    let dir = tempfile::tempdir().unwrap();
    let take = dir.path().join("take");
    let list = commands(
        r#"[
        (at_s: 0.1, character: "actor", command: Multiplier(segment: "left_foot", value: 60.0)),
        (at_s: 0.1, character: "actor", command: ClassMultiplier(class: "upper_leg", value: 2.0)),
        (at_s: 0.2, character: "actor", command: Damping(absolute)),
        (at_s: 0.25, character: "actor", command: Servo(explicit)),
        (at_s: 0.3, character: "actor", command: TimeOffset(0.1)),
        (at_s: 0.5, character: "actor", command: TimeOffset(-0.05)),
        (at_s: 0.55, character: "actor", command: PaperMultipliers),
    ]"#,
    );
    let options = RunOptions {
        seconds: Some(0.7),
        ..RunOptions::default()
    };
    let scene = workspace().join("scenes/default.ron");
    let recorded = run_scene(&scene, &options, &list, Some(&take), |e| {
        panic!("write error: {e}")
    })
    .unwrap();
    let plain = run_scene(&scene, &options, &CommandList::default(), None, |_| {}).unwrap();
    assert_ne!(
        plain.report.state_hash, recorded.report.state_hash,
        "the commands changed nothing"
    );
    let replayed = replay_take(&take, &ReplayChanges::default(), |e| {
        panic!("write error: {e}")
    })
    .unwrap();
    assert_eq!(replayed.report.state_hash, recorded.report.state_hash);
    let actor = &replayed.world.characters[0];
    assert_eq!(actor.controller.servo, ServoMode::Explicit);
}
