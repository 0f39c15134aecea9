//! The operator panel on the real simulation: `egui_kittest` drives the widgets, the simulation
//! thread runs `scenes/default.ron` with the stand-in performer, and the assertions read what
//! the simulation publishes (its controller's settings), not the panel's own state.

#![expect(clippy::unwrap_used, reason = "tests panic on broken fixtures")]

use std::path::Path;
use std::sync::Arc;
use std::time::{Duration, Instant};

use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable};
use glam::Vec3;
use kdcap::sim::{SceneSim, SimHandle, SimOptions, Snapshot, TakeConfig};
use kdcap::ui::panel::{OperatorPanel, PanelTab};
use kdcap::ui::shortcuts;
use kdcap::ui::{actor, toolbar};
use kdcap_contact::GraspMode;
use kdcap_physics::SegmentKind;
use kdcap_physics::rapier3d::prelude::{ColliderBuilder, RigidBodyBuilder};
use kdcap_render::{OffscreenOptions, OffscreenRenderer, RenderError};
use kdcap_scene::{RunOptions, Scene, World};
use kdcap_testkit::testdata::skip;

struct State {
    sim: SimHandle,
    panel: OperatorPanel,
}

fn default_world() -> World {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/default.ron");
    let scene = Scene::load(&path).expect("scenes/default.ron loads");
    World::from_scene(&scene, &RunOptions::default()).expect("the world builds")
}

fn start_sim(world: World) -> SimHandle {
    SimHandle::spawn(SceneSim::new(world, "default"), SimOptions::default())
        .expect("the simulation thread starts")
}

/// The default scene with two fixed boxes registered as objects: `near` around the actor's
/// right hand (a sensor, so it does not push the hand), `far` two metres in front of it.
fn world_with_boxes() -> World {
    let mut world = default_world();
    let actor = &world.characters[0];
    let hand = actor.character.spec().find(SegmentKind::RightHand).unwrap();
    let palm = world.physics.rapier.bodies[actor.character.bodies()[hand]].center_of_mass();
    for (name, centre) in [("near", palm), ("far", palm + Vec3::new(0.0, 0.0, 2.0))] {
        let rapier = &mut world.physics.rapier;
        let body = rapier
            .bodies
            .insert(RigidBodyBuilder::fixed().translation(centre));
        let collider = rapier.colliders.insert_with_parent(
            ColliderBuilder::cuboid(0.12, 0.12, 0.12).sensor(true),
            body,
            &mut rapier.bodies,
        );
        world.registry.add_object(name, collider);
    }
    world
}

fn harness() -> Harness<'static, State> {
    harness_on(default_world())
}

fn harness_on(world: World) -> Harness<'static, State> {
    harness_on_sim(start_sim(world))
}

fn harness_on_sim(sim: SimHandle) -> Harness<'static, State> {
    let state = State {
        sim,
        panel: OperatorPanel::default(),
    };
    Harness::builder()
        .with_size([520.0, 1000.0])
        // The panel follows a live simulation: a new object or grid row can take a few
        // frames to settle.
        .with_max_steps(16)
        .build_ui_state(
            |ui, state: &mut State| {
                let snap = state.sim.latest();
                let pressed = shortcuts::pressed(ui.ctx());
                let mut commands = Vec::new();
                state.panel.shortcuts(&pressed, &snap, &mut commands);
                commands.extend(state.panel.show(ui, &snap));
                for command in commands {
                    state.sim.send(command);
                }
            },
            state,
        )
}

/// Waits (a bounded time) until the simulation publishes a snapshot that satisfies `what`.
fn wait_for(sim: &SimHandle, what: impl Fn(&Snapshot) -> bool) -> Arc<Snapshot> {
    let deadline = Instant::now() + Duration::from_secs(20);
    loop {
        let snap = sim.latest();
        if what(&snap) {
            return snap;
        }
        assert!(
            Instant::now() < deadline,
            "the simulation never published it"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
}

#[test]
fn dragging_the_kp_slider_changes_kp_in_the_simulation() {
    let mut harness = harness();
    harness.run();
    let before = harness.state().sim.latest().characters[0].gains;
    assert_eq!(
        before.kp, 160.0,
        "the default scene starts at the paper's kp"
    );
    let rect = harness.get_by_role_and_label(Role::Slider, "kp").rect();
    // Press at the slider's left end, move to three quarters of its width, release.
    let start = egui::pos2(rect.left() + 2.0, rect.center().y);
    let end = egui::pos2(rect.left() + rect.width() * 0.75, rect.center().y);
    harness.hover_at(start);
    harness.step();
    harness.drag_at(start);
    harness.step();
    harness.hover_at(end);
    harness.step();
    harness.drop_at(end);
    harness.run();
    let snap = wait_for(&harness.state().sim, |s| s.characters[0].gains.kp != 160.0);
    let gains = snap.characters[0].gains;
    // A 0..1200 slider dragged to 3/4 of its width: about 900, give or take the handle's
    // margin at the rail's ends.
    assert!((800.0..=1000.0).contains(&gains.kp), "kp = {}", gains.kp);
    // The slider now shows what the simulation runs with.
    harness.run();
    let shown = harness
        .get_by_role_and_label(Role::Slider, "kp")
        .accesskit_node()
        .numeric_value();
    assert_eq!(shown, Some(f64::from(gains.kp)));
    assert_eq!(
        (gains.dp, gains.kq, gains.dq),
        (before.dp, before.kq, before.dq)
    );
}

#[test]
fn a_gain_change_that_would_diverge_is_held_until_applied_anyway() {
    // The explicit servo at the balloon's gains (no Cartesian servo, soft joints) is within
    // every limit at 1/480 s; the default preset's feet would diverge.
    let mut world = default_world();
    let controller = &mut world.characters[0].controller;
    controller.servo = kdcap_kd::ServoMode::Explicit;
    controller.gains = kdcap_kd::GainPreset::Balloon.gains();
    let mut harness = harness_on(world);
    wait_for(&harness.state().sim, |s| s.stats.steps > 0);
    harness.run();
    harness.get_by_label_contains("every servo within its limit");
    harness.get_by_label("default").click();
    harness.run();
    harness.get_by_label_contains("would put 4 servos past their stability limit");
    harness.get_by_label_contains("left_foot: Cartesian servo diverges");
    let balloon = kdcap_kd::GainPreset::Balloon.gains();
    assert_eq!(harness.state().sim.latest().characters[0].gains, balloon);
    harness.get_by_label("Apply anyway").click();
    harness.run();
    let snap = wait_for(&harness.state().sim, |s| s.characters[0].gains != balloon);
    assert_eq!(
        snap.characters[0].gains,
        kdcap_kd::GainPreset::Default.gains()
    );
}

#[test]
fn tune_runs_in_the_background_while_the_simulation_runs_and_its_result_applies() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/default.ron");
    let scene = Scene::load(&path).unwrap();
    let mut harness = harness();
    let dir = tempfile::tempdir().unwrap();
    let goal = dir.path().join("goal.ron");
    std::fs::write(&goal, "(seconds: 0.5)").unwrap();
    {
        let tune = &mut harness.state_mut().panel.tune;
        tune.context = Some(Arc::new(kdcap::ui::tune_section::TuneContext {
            scene,
            options: RunOptions::default(),
        }));
        goal.to_str().unwrap().clone_into(&mut tune.goal_file);
        tune.budget = 3;
    }
    harness.run();
    harness
        .get_by_label("Tune (search the gains for a goal)")
        .click();
    harness.run();
    let steps_before = harness.state().sim.latest().stats.steps;
    harness.get_by_label("Tune").click();
    harness.run();
    let deadline = Instant::now() + Duration::from_mins(2);
    while harness.query_by_label("Apply").is_none() {
        assert!(Instant::now() < deadline, "the search never finished");
        std::thread::sleep(Duration::from_millis(50));
        harness.run();
    }
    let result = harness
        .get_by_label_contains("Result (3 candidates")
        .accesskit_node()
        .value()
        .unwrap_or_default();
    assert!(
        harness.state().sim.latest().stats.steps > steps_before,
        "the live simulation stopped while tuning"
    );
    harness.get_by_label("Apply").click();
    harness.run();
    let snap = wait_for(&harness.state().sim, |s| {
        s.characters[0].gains != kdcap_kd::GainPreset::Default.gains()
    });
    let kp = format!("kp {:.1}", snap.characters[0].gains.kp);
    assert!(result.contains(&kp), "{result} / {kp}");
}

#[test]
fn editing_a_multiplier_changes_that_segments_multiplier_in_the_simulation() {
    let mut harness = harness();
    harness.run();
    let snap = harness.state().sim.latest();
    let bodies = &snap.characters[0].bodies;
    let shin = bodies.iter().position(|b| b.name == "left_shin").unwrap();
    assert_eq!(
        bodies[shin].multiplier, 25.0,
        "paper default for a lower leg"
    );
    let field = harness.get_by_role_and_label(Role::SpinButton, "left_shin");
    field.set_value_accesskit(40.0);
    harness.run();
    let snap = wait_for(&harness.state().sim, |s| {
        s.characters[0].bodies[shin].multiplier != 25.0
    });
    let bodies = &snap.characters[0].bodies;
    assert_eq!(bodies[shin].multiplier, 40.0);
    let right = bodies.iter().position(|b| b.name == "right_shin").unwrap();
    assert_eq!(
        bodies[right].multiplier, 25.0,
        "only the edited segment changes"
    );

    // The paper's defaults are one click away.
    harness.get_by_label_contains("Paper defaults").click();
    harness.run();
    let snap = wait_for(&harness.state().sim, |s| {
        s.characters[0].bodies[shin].multiplier == 25.0
    });
    assert_eq!(snap.characters[0].bodies[shin].multiplier, 25.0);
}

#[test]
fn grasp_button_is_disabled_with_its_reason_when_out_of_reach() {
    let mut harness = harness_on(world_with_boxes());
    harness.state_mut().panel.tab = PanelTab::Grasp;
    harness.state_mut().panel.grasp[0].target = Some("far".to_owned());
    harness.run();
    let snap = wait_for(&harness.state().sim, |s| s.stats.steps > 0);
    let far = snap.characters[0]
        .grasp_targets
        .iter()
        .find(|t| t.name == "far")
        .unwrap();
    let gap = far.distance_m[0].unwrap();
    assert!(
        gap > snap.characters[0].grasp_reach_m,
        "far is {gap} m away"
    );
    let button = harness.get_by_label("Start grasp (left)");
    assert!(button.accesskit_node().is_disabled());
    // The reason is the contact crate's refusal, shown next to the button.
    harness.get_by_label_contains("Grasp left: the left hand is");
    harness.get_by_label_contains("from far, beyond the reach of 0.050 m");
    // Neither clicking the disabled button nor the shortcut sends anything.
    harness.get_by_label("Start grasp (left)").click();
    harness.key_press(egui::Key::G);
    harness.run();
    std::thread::sleep(Duration::from_millis(50));
    let snap = harness.state().sim.latest();
    assert_eq!(snap.stats.commands_applied, 0);
    assert_eq!(snap.stats.last_command_error, None);
    assert!(snap.characters[0].hands[0].holding.is_none());
    // Stop is disabled while the hand holds nothing.
    assert!(
        harness
            .get_by_label("Stop grasp (left)")
            .accesskit_node()
            .is_disabled()
    );
}

#[test]
fn grasp_button_in_reach_starts_a_grasp_in_the_simulation_and_stop_releases_it() {
    let mut harness = harness_on(world_with_boxes());
    harness.state_mut().panel.tab = PanelTab::Grasp;
    harness.run();
    wait_for(&harness.state().sim, |s| s.stats.steps > 0);
    harness.run();
    // The right hand's target is "nearest": the box around it.
    let button = harness.get_by_label("Start grasp (right)");
    assert!(!button.accesskit_node().is_disabled());
    button.click();
    harness.run();
    let snap = wait_for(&harness.state().sim, |s| {
        s.characters[0].hands[1].holding.is_some()
    });
    let hand = &snap.characters[0].hands[1];
    assert_eq!(hand.holding, Some(("near".to_owned(), GraspMode::Soft)));
    let [at_hand, at_box] = hand.anchors.unwrap();
    assert!(
        at_hand.distance(at_box) < 0.05,
        "grasp anchors {at_hand} {at_box}"
    );
    assert!(snap.characters[0].hands[0].holding.is_none());
    harness.run();
    harness.get_by_label_contains("The right hand holds near (soft)");
    // Started: the start button now says the hand is busy; H releases.
    harness.key_press(egui::Key::H);
    harness.run();
    let snap = wait_for(&harness.state().sim, |s| {
        s.characters[0].hands[1].holding.is_none()
    });
    assert_eq!(snap.stats.last_command_error, None);
}

/// The default scene's actor with a balloon and a car.
fn world_with_balloon_and_car() -> World {
    let scene = Scene::parse(
        r#"(characters: [(name: "actor", source: Performance("assets/performances/default.ron"))],
           objects: [
               (name: "red balloon", shape: Sphere(radius_m: 0.2), body: Dynamic(mass_kg: Some(0.01)),
                position: (-2.0, 1.5, 0.0), buoyancy: Some(())),
               (name: "car", shape: Box(half_extents_m: (0.3, 0.15, 0.5)), position: (3.0, 0.16, 0.0),
                car: Some((max_force_n: 200.0, max_yaw_rate_rad_per_s: 1.0))),
           ])"#,
        Path::new("inline.ron"),
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../.."),
    )
    .unwrap();
    World::from_scene(&scene, &RunOptions::default()).unwrap()
}

fn object<'a>(snap: &'a Snapshot, name: &str) -> Option<&'a kdcap::sim::ObjectView> {
    snap.objects.iter().find(|o| o.name == name)
}

#[test]
fn objects_are_listed_edited_added_removed_and_the_car_drives_from_the_arrow_keys() {
    let mut harness = harness_on(world_with_balloon_and_car());
    harness.state_mut().panel.tab = PanelTab::Objects;
    harness.run();
    wait_for(&harness.state().sim, |s| s.stats.steps > 0);
    harness.run();
    // Select the balloon; its size is a live control.
    harness.get_by_label("red balloon").click();
    harness.run();
    harness
        .get_by_role_and_label(Role::SpinButton, "size (×)")
        .set_value_accesskit(2.0);
    harness.run();
    let snap = wait_for(&harness.state().sim, |s| {
        object(s, "red balloon").is_some_and(|b| b.controls.buoyancy.unwrap().settings.size == 2.0)
    });
    assert_eq!(
        object(&snap, "red balloon").unwrap().shape,
        kdcap::sim::ObjectShape::Sphere { radius: 0.4 },
        "size scales the shape"
    );
    // Move it numerically.
    harness
        .get_by_role_and_label(Role::SpinButton, "x")
        .set_value_accesskit(-3.0);
    harness.run();
    wait_for(&harness.state().sim, |s| {
        object(s, "red balloon").is_some_and(|b| (b.position.x + 3.0).abs() < 0.05)
    });
    // Add a box: it appears in the simulation, selected; then remove it.
    harness.get_by_label("Add object").click();
    harness.run();
    wait_for(&harness.state().sim, |s| object(s, "box 1").is_some());
    harness.run();
    harness.get_by_label("Remove box 1").click();
    harness.run();
    wait_for(&harness.state().sim, |s| object(s, "box 1").is_none());
    // The arrow keys drive the car while held.
    harness.key_down(egui::Key::ArrowUp);
    harness.key_down(egui::Key::ArrowLeft);
    harness.run();
    wait_for(&harness.state().sim, |s| {
        object(s, "car").is_some_and(|c| {
            let car = c.controls.car.unwrap();
            car.throttle == 1.0 && car.steer == 1.0
        })
    });
    harness.key_up(egui::Key::ArrowUp);
    harness.key_up(egui::Key::ArrowLeft);
    harness.run();
    let snap = wait_for(&harness.state().sim, |s| {
        object(s, "car").is_some_and(|c| c.controls.car.unwrap().throttle == 0.0)
    });
    assert_eq!(snap.stats.last_command_error, None);
}

#[test]
fn r_records_a_take_from_the_scene_start_that_replays_bit_for_bit() {
    let takes = tempfile::tempdir().unwrap();
    let scene_file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/default.ron");
    let config = TakeConfig {
        scene_file: scene_file.clone(),
        scene_text: None,
        options: RunOptions::default(),
        takes_dir: takes.path().to_owned(),
    };
    let sim = SceneSim::new(default_world(), "default").with_takes(config);
    let mut harness = harness_on_sim(
        SimHandle::spawn(sim, SimOptions::default()).expect("the simulation thread starts"),
    );
    harness.state_mut().panel.tab = PanelTab::Transport;
    harness.run();
    wait_for(&harness.state().sim, |s| s.sim_time_s > 0.3);
    harness.key_press(egui::Key::R);
    harness.run();
    let snap = wait_for(&harness.state().sim, |s| s.take.recording.is_some());
    let dir = takes.path().join("default-001");
    assert_eq!(snap.take.recording, Some(dir.display().to_string()));
    assert!(
        snap.sim_time_s < 0.3,
        "the scene restarted: t = {}",
        snap.sim_time_s
    );
    harness.run();
    harness.get_by_label_contains("recording to");
    // A gain change while recording is a recorded command.
    harness.state_mut().panel.tab = PanelTab::Controller;
    harness.run();
    harness
        .get_by_role_and_label(Role::Slider, "kp")
        .set_value_accesskit(300.0);
    harness.run();
    wait_for(&harness.state().sim, |s| {
        s.characters[0].gains.kp == 300.0 && s.sim_time_s > 0.5
    });
    harness.key_press(egui::Key::R);
    harness.run();
    let snap = wait_for(&harness.state().sim, |s| s.take.recording.is_none());
    let message = snap.take.message.clone().unwrap();
    assert!(message.starts_with("take written to"), "{message}");
    for file in [
        "scene.ron",
        "run.ron",
        "commands.ron",
        "report.json",
        "actor.bvh",
    ] {
        assert!(dir.join(file).is_file(), "{file} missing");
    }
    let recorded: kdcap_scene::Report =
        serde_json::from_str(&std::fs::read_to_string(dir.join("report.json")).unwrap()).unwrap();
    assert!(recorded.sim_seconds > 0.5);
    let commands = std::fs::read_to_string(dir.join("commands.ron")).unwrap();
    assert!(commands.contains("kp=300"), "{commands}");
    // The take re-simulates to the very state the GUI reached.
    let replay =
        kdcap_take::replay_take(&dir, &kdcap_take::ReplayChanges::default(), |_| {}).unwrap();
    assert_eq!(replay.report.steps, recorded.steps);
    assert_eq!(replay.report.state_hash, recorded.state_hash);
}

/// Whether a graphics adapter exists to render on; where none does, the calling test skips with
/// the reason printed (under `CI` that fails).
fn adapter_available() -> bool {
    match OffscreenRenderer::new(OffscreenOptions::default()) {
        Ok(_) => true,
        Err(err @ RenderError::NoAdapter { .. }) => {
            skip(&format!(
                "no graphics adapter to render the panel on ({err}); apt-get install mesa-vulkan-drivers"
            ));
            false
        }
        Err(err) => panic!("{err}"),
    }
}

/// The panel's golden image (`tests/snapshots/operator_panel.png`) was rendered on lavapipe, the
/// CPU Vulkan driver, and holds there (`egui_kittest`'s default threshold). On a machine with a
/// hardware GPU, text anti-aliasing and blending differ by vendor, so a failure there is not by
/// itself a regression: look at the `.diff.png` it writes beside the golden, or run with
/// lavapipe (`VK_ICD_FILENAMES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json`).
#[test]
fn panel_snapshot() {
    if !adapter_available() {
        return;
    }
    let mut harness = harness();
    wait_for(&harness.state().sim, |s| s.stats.steps > 0);
    harness.run();
    // Every tab is one click away.
    for tab in PanelTab::ALL {
        harness.get_by_label(tab.title());
    }
    let image = harness.render().unwrap();
    assert!(image.width() > 100 && image.height() > 100);
    harness.snapshot("operator_panel");
}

#[test]
fn keyboard_shortcuts_reach_the_simulation() {
    let mut harness = harness();
    harness.run();
    let snap = harness.state().sim.latest();
    assert!(snap.characters[0].kinematic_on);
    assert!(snap.transport[0].playing);
    harness.key_press(egui::Key::K);
    harness.run();
    wait_for(&harness.state().sim, |s| !s.characters[0].kinematic_on);
    harness.key_press(egui::Key::Space);
    harness.run();
    wait_for(&harness.state().sim, |s| !s.transport[0].playing);
    // The source clock stands still while paused.
    let paused_at = harness.state().sim.latest().transport[0].source_time_s;
    std::thread::sleep(Duration::from_millis(100));
    assert_eq!(
        harness.state().sim.latest().transport[0].source_time_s,
        paused_at
    );
}

/// The toolbar alone, on the live simulation, with a fixed timecode.
fn toolbar_harness(sim: SimHandle) -> Harness<'static, State> {
    let state = State {
        sim,
        panel: OperatorPanel::default(),
    };
    Harness::builder()
        .with_size([900.0, 40.0])
        .with_max_steps(16)
        .build_ui_state(
            |ui, state: &mut State| {
                let snap = state.sim.latest();
                let mut commands = Vec::new();
                let timecode = kdcap_take::Timecode::parse("14:03:27:12", 30).ok();
                toolbar::show(ui, &snap, timecode, &mut commands);
                for command in commands {
                    state.sim.send(command);
                }
            },
            state,
        )
}

#[test]
fn the_toolbar_records_a_take_and_both_windows_say_rec() {
    let takes = tempfile::tempdir().unwrap();
    let config = TakeConfig {
        scene_file: Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/default.ron"),
        scene_text: None,
        options: RunOptions::default(),
        takes_dir: takes.path().to_owned(),
    };
    let sim = SceneSim::new(default_world(), "default").with_takes(config);
    let mut harness = toolbar_harness(
        SimHandle::spawn(sim, SimOptions::default()).expect("the simulation thread starts"),
    );
    harness.run();
    harness.get_by_label("TC 14:03:27:12");
    assert_eq!(
        actor::window_title(&harness.state().sim.latest()),
        "kdcap - actor projection"
    );
    harness.get_by_label("REC").click();
    harness.run();
    let snap = wait_for(&harness.state().sim, |s| s.take.recording.is_some());
    harness.run();
    // The tally names the take and counts its time.
    harness.get_by_label_contains("REC  default-001  0:0");
    assert!(actor::window_title(&snap).starts_with("REC default-001"));
    harness.get_by_label("Stop REC").click();
    harness.run();
    let snap = wait_for(&harness.state().sim, |s| s.take.recording.is_none());
    assert!(
        snap.take
            .message
            .as_deref()
            .unwrap_or("")
            .starts_with("take written to"),
        "{:?}",
        snap.take.message
    );
    harness.run();
    assert!(harness.query_by_label_contains("REC  default").is_none());
    harness.get_by_label("REC");
}

/// The toolbar while recording, on a fixed snapshot (golden `tests/snapshots/toolbar_rec.png`,
/// also the README's picture of it).
#[test]
fn toolbar_rec_snapshot() {
    if !adapter_available() {
        return;
    }
    let snap = Snapshot {
        scene: "tug_of_war".to_owned(),
        sim_time_s: 12.43,
        take: kdcap::sim::TakeView {
            available: true,
            recording: Some("takes/tug_of_war-003".to_owned()),
            ..Default::default()
        },
        transport: vec![kdcap::sim::TransportView {
            source: "standin:tug_of_war".to_owned(),
            playing: true,
            looping: true,
            speed: 1.0,
            offset_s: 0.0,
            source_time_s: 12.43,
        }],
        ..Snapshot::default()
    };
    let mut harness = Harness::builder().with_size([840.0, 36.0]).build_ui(|ui| {
        let timecode = kdcap_take::Timecode::parse("14:03:27:12", 30).ok();
        toolbar::show(ui, &snap, timecode, &mut Vec::new());
    });
    harness.run();
    harness.get_by_label("REC  tug_of_war-003  0:12.4");
    harness.snapshot("toolbar_rec");
}
