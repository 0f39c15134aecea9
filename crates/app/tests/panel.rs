//! The operator panel on the real simulation: `egui_kittest` drives the widgets, the simulation
//! thread runs `scenes/default.ron` with the stand-in performer, and the assertions read what
//! the simulation publishes (its controller's settings), not the panel's own state.

use std::path::Path;
use std::sync::Arc;
use std::time::{Duration, Instant};

use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable};
use kdcap::sim::{GRASP_UNAVAILABLE, SceneSim, SimHandle, SimOptions, Snapshot};
use kdcap::ui::panel::OperatorPanel;
use kdcap::ui::shortcuts;
use kdcap_scene::{RunOptions, Scene, World};

struct State {
    sim: SimHandle,
    panel: OperatorPanel,
}

fn start_sim() -> SimHandle {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/default.ron");
    let scene = Scene::load(&path).expect("scenes/default.ron loads");
    let world = World::from_scene(&scene, &RunOptions::default()).expect("the world builds");
    SimHandle::spawn(SceneSim::new(world, "default"), SimOptions::default())
        .expect("the simulation thread starts")
}

fn harness() -> Harness<'static, State> {
    let state = State {
        sim: start_sim(),
        panel: OperatorPanel::default(),
    };
    Harness::builder()
        .with_size([520.0, 1900.0])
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
fn grasp_buttons_are_disabled_with_the_reason_shown() {
    let mut harness = harness();
    harness.run();
    for name in ["left", "right"] {
        let label = format!("Start grasp ({name})");
        let button = harness.get_by_label(&label);
        assert!(button.accesskit_node().is_disabled(), "{name} start");
        harness.get_by_label(&format!("Grasp {name}: {GRASP_UNAVAILABLE}"));
    }
    // Clicking a disabled button sends nothing.
    harness.get_by_label("Start grasp (left)").click();
    harness.run();
    std::thread::sleep(Duration::from_millis(50));
    assert_eq!(harness.state().sim.latest().stats.last_command_error, None);
}

#[test]
fn panel_snapshot() {
    let mut harness = harness();
    wait_for(&harness.state().sim, |s| s.stats.steps > 0);
    harness.run();
    // Mask what changes every frame (the source clock, plots, live figures).
    let clock = harness.get_by_label_contains(" - t = ").rect();
    harness.mask(clock);
    let plots = harness.get_by_label("Plots").rect();
    harness.mask(egui::Rect::from_min_max(
        egui::pos2(0.0, plots.bottom()),
        egui::pos2(
            520.0,
            harness
                .get_by_label_contains("Keyboard shortcuts")
                .rect()
                .top(),
        ),
    ));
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
