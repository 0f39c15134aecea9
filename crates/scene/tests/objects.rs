//! Scene objects: the `objects` format and its errors, objects in the world (registered,
//! graspable, reported), object commands (move, add, remove, refusals), and the behaviours
//! (rope, buoyancy, hinge drive, car, gate) on their own.

#![expect(clippy::unwrap_used, reason = "test helpers panic on broken fixtures")]

#[expect(dead_code, reason = "these tests use only some of the shared helpers")]
mod support;

use std::path::Path;

use glam::{Quat, Vec3};
use kdcap_scene::objects::ObjectCommand;
use kdcap_scene::{Command, CommandList, Run, RunOptions, Scene, SceneError, TimedCommand, World};

use support::workspace;

/// A scene with one stand-in character and `objects` (RON list body).
fn scene(objects: &str, commands: &str) -> Result<Scene, SceneError> {
    Scene::parse(
        &format!(
            r#"(characters: [(name: "actor", source: Performance("assets/performances/default.ron"))],
               objects: [{objects}], commands: [{commands}])"#
        ),
        Path::new("inline.ron"),
        &workspace(),
    )
}

fn world(objects: &str, commands: &str) -> World {
    World::from_scene(&scene(objects, commands).unwrap(), &RunOptions::default()).unwrap()
}

fn run(world: &mut World, seconds: f64) -> kdcap_scene::Report {
    Run::for_seconds(seconds).on(world)
}

/// The names of the world's objects, in order.
fn names(world: &World) -> Vec<&str> {
    world
        .objects
        .iter()
        .map(kdcap_scene::SceneObject::name)
        .collect()
}

/// The position and rotation of the object `name`.
fn pose(world: &World, name: &str) -> (Vec3, Quat) {
    world.objects.get(name).unwrap().pose(&world.physics)
}

#[test]
fn bad_object_specs_name_the_field_path() {
    let cases = [
        (
            r#"(name: "a", shape: Sphere(radius_m: -1.0))"#,
            "objects[0].shape.radius_m",
        ),
        (
            r#"(name: "a", shape: Sphere(radius_m: 1.0)), (name: "a", shape: Sphere(radius_m: 1.0))"#,
            "objects[1].name",
        ),
        (
            r#"(name: "a", shape: Box(half_extents_m: (1, 0, 1)))"#,
            "objects[0].shape.half_extents_m",
        ),
        (
            r#"(name: "a", shape: Mesh(asset: "teapot"))"#,
            "objects[0].shape.asset",
        ),
        (
            r#"(name: "a", shape: Sphere(radius_m: 1.0), body: Dynamic(mass_kg: 0))"#,
            "objects[0].body.mass_kg",
        ),
        (
            r#"(name: "a", shape: Sphere(radius_m: 1.0), joint: Rope(to: Object("b"), anchor: (0, 0, 0), length_m: 1))"#,
            "objects[0].joint.to",
        ),
        (
            r#"(name: "a", shape: Sphere(radius_m: 1.0), drive: (amplitude_nm: 1, frequency_hz: 1))"#,
            "objects[0].drive",
        ),
        (
            r#"(name: "a", shape: Sphere(radius_m: 1.0), body: Static, gate: (watch: "nobody"))"#,
            "objects[0].gate.watch",
        ),
        (
            r#"(name: "a", shape: Sphere(radius_m: 1.0), thrust: (force_n: 1, rider: "ghost"))"#,
            "objects[0].thrust.rider",
        ),
        (
            r#"(name: "a", shape: Sphere(radius_m: 1.0), restitution: 2)"#,
            "objects[0].restitution",
        ),
    ];
    for (text, field) in cases {
        let err = scene(text, "").unwrap_err();
        let SceneError::Invalid { field: f, .. } = &err else {
            panic!("{text}: {err}");
        };
        assert_eq!(f, field, "{err}");
    }
    let err = scene(
        r#"(name: "a", shape: Sphere(radius_m: 1.0, colour: 3))"#,
        "",
    )
    .unwrap_err()
    .to_string();
    assert!(
        err.contains("colour") && err.starts_with("inline.ron:"),
        "{err}"
    );
}

#[test]
fn objects_are_built_registered_graspable_and_reported() {
    let mut world = world(
        r#"
        (name: "table", shape: Box(half_extents_m: (0.4, 0.4, 0.4)), body: Static,
         position: (0.0, 0.4, 1.5)),
        (name: "ball", shape: Sphere(radius_m: 0.1), body: Dynamic(mass_kg: 0.5),
         position: (0.0, 2.0, 1.5), velocity_m_per_s: (0.0, 1.0, 0.0)),
        (name: "stapler", shape: Mesh(asset: "stapler", scale: 3.0), body: Dynamic(mass_kg: 2),
         position: (1.5, 0.5, 0.0), yaw_pitch_roll_deg: (90, 0, 0)),
        "#,
        "",
    );
    assert_eq!(names(&world), ["table", "ball", "stapler"]);
    for name in ["table", "ball", "stapler"] {
        assert!(
            world.grasp_target(name).is_ok(),
            "{name} is not a grasp target"
        );
    }
    let (p, q) = pose(&world, "stapler");
    assert!((p - Vec3::new(1.5, 0.5, 0.0)).length() < 1e-6);
    assert!(((q * Vec3::X) - Vec3::NEG_Z).length() < 1e-5, "{q}");
    let report = run(&mut world, 1.0);
    let ball = report.objects.iter().find(|o| o.name == "ball").unwrap();
    // Thrown up at 1 m/s from 2 m: peaks 5 cm higher, lands on the table top (0.8 m + 0.1 m).
    assert!((ball.max_height_m - 2.051).abs() < 0.01, "{ball:?}");
    let (p, _) = pose(&world, "ball");
    assert!((p.y - 0.9).abs() < 0.02, "ball at {p}");
    assert!((ball.displacement_m - 1.1).abs() < 0.02, "{ball:?}");
    assert!(ball.max_speed_mps > 4.0, "{ball:?}");
    let table = report.objects.iter().find(|o| o.name == "table").unwrap();
    assert_eq!((table.max_speed_mps, table.displacement_m), (0.0, 0.0));
    // The stapler's convex hull rests on the floor.
    let (p, _) = pose(&world, "stapler");
    assert!(p.y < 0.2 && p.y > -0.05, "stapler at {p}");
}

#[test]
fn object_commands_move_add_remove_and_refusals_are_recorded() {
    let commands = r#"
        (at_s: 0.1, command: Object(Move(object: "ball", position: (3.0, 0.5, 0.0)))),
        (at_s: 0.2, command: Object(Add((name: "box", shape: Box(half_extents_m: (0.1, 0.1, 0.1)),
                                         position: (-3.0, 0.1, 0.0))))),
        (at_s: 0.3, command: Object(Remove(object: "ball"))),
        (at_s: 0.4, command: Object(Move(object: "ball", position: (0.0, 1.0, 0.0)))),
    "#;
    let mut world = world(
        r#"(name: "ball", shape: Sphere(radius_m: 0.1), position: (0.0, 0.1, 2.0))"#,
        commands,
    );
    let report = run(&mut world, 0.5);
    assert_eq!(names(&world), ["box"]);
    assert!(world.grasp_target("ball").is_err());
    assert!(world.grasp_target("box").is_ok());
    // The removed ball keeps its report: it was moved 3.6 m away before it went.
    let ball = &report.objects[0];
    assert_eq!(ball.name, "ball");
    assert!(ball.displacement_m > 3.0, "{ball:?}");
    assert_eq!(
        report.object_refusals.len(),
        1,
        "{:?}",
        report.object_refusals
    );
    let refusal = &report.object_refusals[0];
    assert_eq!(refusal.object, "ball");
    assert!((refusal.at_s - 0.4).abs() < 0.01 && refusal.reason.contains("no object"));
    // Checking a command list against the world names the field.
    let list = CommandList::new(
        vec![TimedCommand {
            at_s: 0.0,
            character: String::new(),
            command: Command::Object(ObjectCommand::Car {
                object: "box".into(),
                throttle: 1.0,
                steer: 0.0,
            }),
        }],
        Path::new("c.ron"),
    );
    let err = list.check(&world).unwrap_err().to_string();
    assert!(
        err.contains("[0].command.object") && err.contains("no car"),
        "{err}"
    );
}

#[test]
fn a_scene_command_naming_an_unknown_object_fails_the_load() {
    let scene = scene(
        "",
        r#"(at_s: 1.0, command: Object(Thrust(object: "kite", force_n: 3.0)))"#,
    )
    .unwrap();
    let err = World::from_scene(&scene, &RunOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("kite") && err.contains("command.object"),
        "{err}"
    );
}

/// A 0.5 kg ball (radius 5 cm) thrown at `speed_m_per_s` at a free-standing 1.5 kg board (8 cm
/// thick), with `ccd` as given: how deep it got into the board over 0.5 s, metres.
fn thrown_ball_depth_m(speed_m_per_s: f32, ccd: bool) -> f32 {
    let (half_thickness, radius) = (0.04, 0.05);
    let mut world = world(
        &format!(
            r#"(name: "board", shape: Box(half_extents_m: ({half_thickness}, 0.3, 0.3)),
                body: Dynamic(mass_kg: 1.5), position: (3.0, 0.3, 0.0)),
               (name: "ball", shape: Sphere(radius_m: {radius}), body: Dynamic(mass_kg: 0.5),
                position: (1.5, 0.3, 0.0), velocity_m_per_s: ({speed_m_per_s}, 0.0, 0.0),
                ccd: {ccd})"#
        ),
        "",
    );
    let mut deepest = 0.0_f32;
    for _ in 0..240 {
        world.step();
        let (ball, _) = pose(&world, "ball");
        let (board, rotation) = pose(&world, "board");
        let local = rotation.inverse() * (ball - board);
        if local.y.abs() < 0.3 && local.z.abs() < 0.3 {
            deepest = deepest.max(half_thickness + radius - local.x.abs());
        }
    }
    deepest
}

// Without CCD, whether a fast ball is caught in time depends on where the discrete gaps fall:
// at 1.25 cm prediction some speeds sink in (8.9 mm at 10 m/s, 10.8 mm at 20 m/s) and others
// not. With `ccd` every speed stays within a few millimetres.
#[test]
fn a_fast_object_with_ccd_does_not_sink_into_what_it_hits() {
    for speed in [8.0, 10.0, 12.0, 16.0, 20.0] {
        let with = thrown_ball_depth_m(speed, true);
        let without = thrown_ball_depth_m(speed, false);
        println!(
            "ball at {speed} m/s into a free board: {:.2} mm deep with ccd, {:.2} mm without",
            with * 1e3,
            without * 1e3
        );
        assert!(
            with < 4.0e-3,
            "{speed} m/s: {:.2} mm deep with ccd",
            with * 1e3
        );
    }
    // And `ccd` is refused where it means nothing.
    let err = scene(
        r#"(name: "a", shape: Sphere(radius_m: 0.1), body: Static, ccd: true)"#,
        "",
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains("objects[0].ccd"), "{err}");
}

#[test]
fn a_rope_holds_its_length() {
    let mut world = world(
        r#"(name: "ball", shape: Sphere(radius_m: 0.1), body: Dynamic(mass_kg: 1.0),
            position: (3.0, 2.0, 0.0), velocity_m_per_s: (0.0, 0.0, 4.0),
            joint: Rope(to: World, anchor: (3.0, 3.0, 0.0), length_m: 1.0))"#,
        "",
    );
    let anchor = Vec3::new(3.0, 3.0, 0.0);
    let mut farthest: f32 = 0.0;
    for _ in 0..960 {
        world.step();
        let ball = world.objects.get("ball").unwrap();
        let (p, _) = ball.pose(&world.physics);
        farthest = farthest.max(p.distance(anchor));
        let (a, b) = ball.rope_ends_m(&world.physics).unwrap();
        assert!((a - anchor).length() < 1e-5 && (b - p).length() < 1e-5);
    }
    println!("farthest {farthest:.4} m from the anchor");
    assert!(farthest <= 1.01, "the rope stretched to {farthest} m");
    assert!(farthest > 0.99, "the ball never pulled the rope taut");
}

#[test]
fn a_car_drives_and_turns_when_steered() {
    let car = r#"(name: "car", shape: Box(half_extents_m: (0.5, 0.25, 1.0)), body: Dynamic(mass_kg: 200),
        position: (4.0, 0.26, 0.0), friction: 0.1,
        car: (max_force_n: 1500, max_yaw_rate_rad_per_s: 1.0))"#;
    let heading = |world: &World| {
        let (_, q) = pose(world, "car");
        let f = q * Vec3::Z;
        f.x.atan2(f.z)
    };
    let mut straight = world(
        car,
        r#"(at_s: 0.0, command: Object(Car(object: "car", throttle: 1.0, steer: 0.0)))"#,
    );
    let report = run(&mut straight, 2.0);
    let (p, _) = pose(&straight, "car");
    assert!(p.z > 3.0, "the car went only to {p}");
    assert!(heading(&straight).abs() < 0.02, "{}", heading(&straight));
    assert!(report.objects[0].max_speed_mps > 3.0);
    let mut turning = world(
        car,
        r#"(at_s: 0.0, command: Object(Car(object: "car", throttle: 1.0, steer: 1.0)))"#,
    );
    run(&mut turning, 2.0);
    let turned = heading(&turning).to_degrees();
    println!("turned {turned:.1}°");
    assert!(turned > 30.0, "steered left, the car turned {turned}°");
    let mut right = world(
        car,
        r#"(at_s: 0.0, command: Object(Car(object: "car", throttle: 1.0, steer: -0.5)))"#,
    );
    run(&mut right, 2.0);
    let right_turn = heading(&right).to_degrees();
    assert!(right_turn < -10.0 && right_turn > -turned, "{right_turn}°");
}

#[test]
fn a_hinge_drive_swings_its_object_and_a_gate_notes_the_pass() {
    let mut world = world(
        r#"(name: "flap", shape: Box(half_extents_m: (0.4, 0.02, 0.2)), body: Dynamic(mass_kg: 1.0),
            position: (3.0, 1.0, 0.0),
            joint: Hinge(to: World, anchor: (2.6, 1.0, 0.0), attach: (-0.4, 0.0, 0.0), axis: (0, 0, 1),
                         spring_nm_per_rad: 20.0),
            drive: (amplitude_nm: 10.0, frequency_hz: 1.0)),
           (name: "gate_1", shape: Box(half_extents_m: (0.3, 0.3, 0.3)), body: Static, position: (3.4, 2.0, 0.0),
            gate: (watch: "flap"))"#,
        "",
    );
    let (mut lo, mut hi) = (0.0_f32, 0.0_f32);
    for _ in 0..960 {
        world.step();
        let a = world
            .objects
            .get("flap")
            .unwrap()
            .hinge_angle_rad(&world.physics)
            .unwrap();
        lo = lo.min(a);
        hi = hi.max(a);
    }
    println!(
        "flap angle {:.1}° to {:.1}°",
        lo.to_degrees(),
        hi.to_degrees()
    );
    assert!(hi - lo > 0.3, "the drive barely moved the flap");
    let report = run(&mut world, 0.0);
    let gate = report.objects[1].gate.clone().unwrap();
    assert_eq!(gate.watch, "flap");
    // The flap's centre is 0.4 m from the hinge: it never reaches the gate 1 m up.
    assert!(!gate.passed);
}

#[test]
fn thrust_pushes_along_the_body_up_and_a_trimesh_holds_things_up() {
    // A board rolled 90° (its up along −X) with thrust of its weight: it falls under gravity
    // and is pushed along −X at g. The stapler base as a static trimesh catches a ball.
    let mut world = world(
        r#"(name: "board", shape: Box(half_extents_m: (0.3, 0.02, 0.3)), body: Dynamic(mass_kg: 2.0),
            position: (3.0, 5.0, 0.0), yaw_pitch_roll_deg: (0, 0, 90),
            thrust: (force_n: 19.62)),
           (name: "base", shape: Mesh(asset: "stapler", node: "base", collider: TriMesh, scale: 10.0),
            body: Static, position: (-3.0, 0.0, 0.0)),
           (name: "ball", shape: Sphere(radius_m: 0.05), position: (-3.0, 1.0, 0.0))"#,
        "",
    );
    run(&mut world, 0.5);
    let (p, _) = pose(&world, "board");
    let (v, _) = world.objects.get("board").unwrap().velocity(&world.physics);
    println!("board at {p}, moving {v}");
    // 0.5 s at g: 4.9 m/s down and 4.9 m/s along −X, 1.23 m each way.
    assert!(
        (v.x + 4.905).abs() < 0.05 && (v.y + 4.905).abs() < 0.05,
        "{v}"
    );
    assert!((p.x - (3.0 - 1.226)).abs() < 0.02, "{p}");
    run(&mut world, 1.0);
    let (ball, _) = pose(&world, "ball");
    // The base's top is 10 × 2 cm up: the ball rests on it, not on the floor.
    assert!((ball.y - (0.2 + 0.05)).abs() < 0.01, "ball at {ball}");
}

#[test]
fn same_scene_same_run_bit_for_bit() {
    let path = workspace().join("scenes/tetherball.ron");
    let scene = Scene::load(&path).unwrap();
    let run_once = || {
        let mut world = World::from_scene(&scene, &RunOptions::default()).unwrap();
        let report = run(&mut world, 3.0);
        (report.state_hash, report.objects)
    };
    let (hash_a, objects_a) = run_once();
    let (hash_b, objects_b) = run_once();
    assert_eq!(hash_a, hash_b);
    assert_eq!(objects_a, objects_b);
}

#[test]
fn removing_a_grasped_object_leaves_the_hand_free() {
    let mut world = world("", "");
    let actor = &world.characters[0];
    let hand = actor
        .character
        .spec()
        .find(kdcap_physics::SegmentKind::RightHand)
        .unwrap();
    let palm = world.physics.rapier.bodies[actor.character.bodies()[hand]].center_of_mass();
    let add = CommandList::parse(
        &format!(
            r#"[(at_s: 0.0, command: Object(Add((name: "cup", shape: Sphere(radius_m: 0.05),
                body: Dynamic(mass_kg: 0.2), position: ({}, {}, {})))))]"#,
            palm.x,
            palm.y - 0.09,
            palm.z
        ),
        Path::new("c.ron"),
    )
    .unwrap();
    world.try_command(&add.commands[0]).unwrap();
    for mode in ["Soft", "Hard"] {
        let grasp = CommandList::parse(
            &format!(
                r#"[(at_s: 0.0, character: "actor", command: Grasp(hand: Right, target: "cup", mode: {mode}))]"#
            ),
            Path::new("c.ron"),
        )
        .unwrap();
        world.try_command(&grasp.commands[0]).unwrap();
        world.step();
        world
            .try_command(&TimedCommand {
                at_s: 0.0,
                character: "actor".into(),
                command: Command::Release {
                    hand: kdcap_physics::Side::Right,
                },
            })
            .unwrap();
    }
    world.try_command(&CommandList::parse(
        r#"[(at_s: 0.0, character: "actor", command: Grasp(hand: Right, target: "cup", mode: Soft))]"#,
        Path::new("c.ron"),
    )
    .unwrap()
    .commands[0])
    .unwrap();
    world
        .object_command(&ObjectCommand::Remove {
            object: "cup".into(),
        })
        .unwrap();
    let report = run(&mut world, 0.5);
    assert!(report.objects.iter().any(|o| o.name == "cup"));
    assert_eq!(report.characters[0].nan_events, 0);
    assert!(world.grasp_target("cup").is_err());
}
