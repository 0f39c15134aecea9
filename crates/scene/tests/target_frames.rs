//! Target frames (`frame: World | Root | Object("name")`): the glider's board carries its
//! rider; a board nobody rides hovers; a root-frame character pushed away stays where it went.

#![expect(clippy::unwrap_used, reason = "test helpers panic on broken fixtures")]

#[expect(dead_code, reason = "these tests use only some of the shared helpers")]
mod support;

use std::path::Path;

use kdcap_scene::{CommandList, Run, RunOptions, Scene, World};

use support::workspace;

fn glider_text() -> String {
    std::fs::read_to_string(workspace().join("scenes/glider.ron")).unwrap()
}

fn parse(text: &str) -> Scene {
    Scene::parse(text, Path::new("glider.ron"), &workspace().join("scenes")).unwrap()
}

#[test]
fn the_glider_board_carries_its_rider() {
    let mut world = World::from_scene(&parse(&glider_text()), &RunOptions::default()).unwrap();
    let dt = world.dt_s();
    let steps = (world.longest_source_s() / dt).round() as usize;
    let start = world.objects.get("glider").unwrap().pose(&world.physics).0;
    let (mut travelled, mut apart) = (0.0_f32, 0.0_f32);
    for _ in 0..steps {
        world.step();
        let board = world.objects.get("glider").unwrap().pose(&world.physics).0;
        let pelvis = world.characters[0].state().segments[0].com_m;
        travelled = travelled.max((board - start).with_y(0.0).length());
        apart = apart.max((board - pelvis).with_y(0.0).length());
    }
    let report = Run::for_seconds(0.0).on(&mut world);
    let board = report.objects.iter().find(|o| o.name == "glider").unwrap();
    let rider = &report.characters[0];
    println!(
        "glider: board went {travelled:.2} m from its start, at most {apart:.3} m from the \
         rider's pelvis, max height {:.2} m; rider fell {}, tracking rms {:.3} m",
        board.max_height_m, rider.fell, rider.tracking_rms_m
    );
    assert!(travelled > 1.0, "the board stayed put ({travelled} m)");
    assert!(apart < 0.3, "the rider was left behind ({apart} m)");
    assert!(board.max_height_m <= 5.0);
    assert!(!rider.fell);
}

#[test]
fn a_board_nobody_stands_on_hovers() {
    // The board 3 m to the side of its rider: nobody stands on it.
    let text = glider_text().replace("position: (0.0, 0.99, 0.0)", "position: (3.0, 0.99, 0.0)");
    let mut world = World::from_scene(&parse(&text), &RunOptions::default()).unwrap();
    let report = Run::for_seconds(10.0).on(&mut world);
    let board = report.objects.iter().find(|o| o.name == "glider").unwrap();
    println!(
        "riderless board: max height {:.2} m, max speed {:.2} m/s",
        board.max_height_m, board.max_speed_mps
    );
    assert!(
        board.max_height_m <= 5.0,
        "it flew off to {} m",
        board.max_height_m
    );
}

#[test]
fn a_root_frame_character_stays_where_a_push_put_it() {
    let push = CommandList::parse(
        r#"[(at_s: 1.0, character: "actor", command: Push(segment: "pelvis", force_n: (0, 0, 400), seconds: 0.3))]"#,
        Path::new("push.ron"),
    )
    .unwrap();
    let displaced = |frame: &str| {
        let text = format!(
            r#"(characters: [(name: "actor", source: StandIn("default"), frame: {frame})])"#
        );
        let scene = Scene::parse(&text, Path::new("inline.ron"), &workspace()).unwrap();
        let run = |commands: &CommandList| {
            let mut world = World::from_scene(&scene, &RunOptions::default()).unwrap();
            Run::for_seconds(3.0).commands(commands).on(&mut world);
            world.characters[0].state().segments[0].com_m
        };
        (run(&push) - run(&CommandList::default()))
            .with_y(0.0)
            .length()
    };
    let (world, root) = (displaced("World"), displaced("Root"));
    println!(
        "pelvis 2 s after a push: {world:.3} m off in the world frame, {root:.3} m in the root frame"
    );
    assert!(
        root > 0.05 && root > 3.0 * world,
        "world {world} m, root {root} m"
    );
}

#[test]
fn an_object_frame_names_an_object() {
    let text = glider_text().replace(r#"frame: Object("glider")"#, r#"frame: Object("kite")"#);
    let err = World::from_scene(&parse(&text), &RunOptions::default()).unwrap_err();
    assert!(err.to_string().contains("characters[0].frame"), "{err}");
}

#[test]
fn a_gate_is_no_grasp_target() {
    let world = World::from_scene(&parse(&glider_text()), &RunOptions::default()).unwrap();
    let why = world.grasp_target("gate_2").unwrap_err();
    assert!(why.to_string().contains("gate"), "{why}");
    assert!(world.grasp_target("glider").is_ok());
}
