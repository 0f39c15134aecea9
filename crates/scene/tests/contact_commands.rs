//! Contacts in the runner: the report's balance and grasp fields, and timed commands
//! (grasps, kinematic forces off, gain changes) applied at step boundaries.

mod support;

use std::path::Path;

use glam::Vec3;
use kdcap_contact::GraspMode;
use kdcap_physics::SegmentKind;
use kdcap_physics::rapier3d::prelude::{ColliderBuilder, RigidBodyBuilder};
use kdcap_scene::{CommandList, Run, SceneError};

use support::actor_world;

#[test]
fn report_has_support_and_grasp_figures_and_commands_apply_on_time() {
    let mut world = actor_world();
    // A 1 kg box right under the actor's right hand, and one far away.
    let actor = &world.characters[0];
    let hand = actor.character.spec().find(SegmentKind::RightHand).unwrap();
    let palm = world.physics.rapier.bodies[actor.character.bodies()[hand]].center_of_mass();
    for (name, centre) in [
        ("near", palm - Vec3::Y * 0.09),
        ("far", palm + Vec3::new(0.0, 0.0, 2.0)),
    ] {
        let rapier = &mut world.physics.rapier;
        let body = rapier
            .bodies
            .insert(RigidBodyBuilder::kinematic_position_based().translation(centre));
        let collider = rapier.colliders.insert_with_parent(
            ColliderBuilder::cuboid(0.05, 0.05, 0.05),
            body,
            &mut rapier.bodies,
        );
        world.registry.add_object(name, collider);
    }
    let commands = CommandList::parse(
        r#"[
            (at_s: 0.2, character: "actor", command: Release(hand: Right)),
            (at_s: 0.1, character: "actor", command: Grasp(hand: Left, target: "far", mode: Hard)),
            (at_s: 0.1, character: "actor", command: Grasp(hand: Right, target: "near", mode: Soft)),
            (at_s: 0.3, character: "actor", command: Gains("kp=300")),
            (at_s: 0.4, character: "actor", command: Kinematic(false)),
        ]"#,
        Path::new("commands.ron"),
    )
    .unwrap();
    commands.check(&world).unwrap();
    let report = Run::for_seconds(0.5).commands(&commands).on(&mut world);
    let c = &report.characters[0];
    println!("{}", report.to_json());
    assert!(c.support_area_m2_median > 0.0, "no support polygon");
    assert!(c.com_outside_fraction >= 0.0 && c.com_outside_fraction <= 1.0);
    assert_eq!(c.grasps.len(), 2);
    let (far, near) = (&c.grasps[0], &c.grasps[1]);
    assert_eq!((far.hand.as_str(), far.object.as_str()), ("left", "far"));
    assert!(
        far.refused_reason
            .as_deref()
            .unwrap()
            .contains("beyond the reach")
    );
    assert_eq!(near.mode, GraspMode::Soft);
    assert_eq!(near.refused_reason, None);
    let dt = report.physics_dt;
    assert!(
        (near.start_s - 0.1).abs() <= dt,
        "started at {}",
        near.start_s
    );
    assert!((near.end_s.unwrap() - 0.2).abs() <= dt);
    let actor = &world.characters[0];
    assert_eq!(actor.controller.gains.kp, 300.0);
    assert!(!actor.controller.blend.kinematic_enabled());
}

#[test]
fn bad_command_files_say_where_and_why() {
    let world = actor_world();
    let err =
        CommandList::parse("[(at_s: 1.0, character: \"actor\")]", Path::new("c.ron")).unwrap_err();
    assert!(matches!(err, SceneError::Syntax { .. }), "{err}");
    assert!(err.to_string().starts_with("c.ron:1:"), "{err}");
    let err = CommandList::parse(
        "[(at_s: -1.0, character: \"actor\", command: Kinematic(true))]",
        Path::new("c.ron"),
    )
    .unwrap_err();
    assert!(err.to_string().contains("[0].at_s"), "{err}");
    for (text, field) in [
        (
            "[(at_s: 0.0, character: \"nobody\", command: Kinematic(true))]",
            "[0].character",
        ),
        (
            "[(at_s: 0.0, character: \"actor\", command: Grasp(hand: Left, target: \"ghost\", mode: Soft))]",
            "[0].command.target",
        ),
        (
            "[(at_s: 0.0, character: \"actor\", command: Grasp(hand: Left, target: \"actor/tail\", mode: Soft))]",
            "[0].command.target",
        ),
        (
            "[(at_s: 0.0, character: \"actor\", command: Gains(\"kp=-1\"))]",
            "[0].command",
        ),
    ] {
        let list = CommandList::parse(text, Path::new("c.ron")).unwrap();
        let err = list.check(&world).unwrap_err();
        assert!(err.to_string().contains(field), "{err}");
    }
}
