//! Keyboard shortcuts: the list shown in the help panel, and turning key presses into actions.

use egui::{Context, Key};

/// Something a shortcut does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Shortcut {
    /// Play or pause every performance source.
    PlayPause,
    /// Kinematic forces on or off (ramped).
    ToggleKinematic,
    /// Start or stop the left hand's grasp.
    GraspLeft,
    /// Start or stop the right hand's grasp.
    GraspRight,
    /// Start or stop recording a take.
    Record,
    /// Actor projection full screen on or off.
    FullScreen,
    /// Force arrows on or off in the 3D views.
    ToggleForces,
    /// Actor camera: third-person follow or first-person head.
    ToggleActorCamera,
    /// Restart the performance sources.
    Restart,
    /// Help panel on or off.
    ToggleHelp,
}

/// Every shortcut: key, action, what it does (the help panel and the README list these).
pub const SHORTCUTS: [(Key, Shortcut, &str); 10] = [
    (
        Key::Space,
        Shortcut::PlayPause,
        "play / pause the performance",
    ),
    (
        Key::K,
        Shortcut::ToggleKinematic,
        "kinematic forces on / off (ramped)",
    ),
    (
        Key::G,
        Shortcut::GraspLeft,
        "grasp with the left hand / release",
    ),
    (
        Key::H,
        Shortcut::GraspRight,
        "grasp with the right hand / release",
    ),
    (
        Key::R,
        Shortcut::Record,
        "record a take (restarts the scene) / stop",
    ),
    (
        Key::F11,
        Shortcut::FullScreen,
        "actor projection full screen",
    ),
    (
        Key::F,
        Shortcut::ToggleForces,
        "contact force arrows on / off",
    ),
    (
        Key::C,
        Shortcut::ToggleActorCamera,
        "actor camera: follow / first person",
    ),
    (Key::Backspace, Shortcut::Restart, "restart the performance"),
    (Key::F1, Shortcut::ToggleHelp, "this help"),
];

/// The shortcuts pressed this frame. Keys typed into a text field are left to the field.
pub fn pressed(ctx: &Context) -> Vec<Shortcut> {
    if ctx.egui_wants_keyboard_input() {
        return Vec::new();
    }
    ctx.input(|i| {
        SHORTCUTS
            .iter()
            .filter(|(key, _, _)| i.key_pressed(*key) && i.modifiers.is_none())
            .map(|&(_, action, _)| action)
            .collect()
    })
}

/// Keys read while held (not on press), with what they do; listed after [`SHORTCUTS`].
pub const HELD_KEYS: [(&str, &str); 2] = [
    (
        "Up / Down",
        "car throttle forward / reverse (the selected car, else the first)",
    ),
    ("Left / Right", "car steering left / right"),
];

/// Shows the shortcut list.
pub fn help(ui: &mut egui::Ui) {
    egui::Grid::new("shortcuts").num_columns(2).show(ui, |ui| {
        for (key, _, what) in SHORTCUTS {
            ui.monospace(key.name());
            ui.label(what);
            ui.end_row();
        }
        for (keys, what) in HELD_KEYS {
            ui.monospace(keys);
            ui.label(what);
            ui.end_row();
        }
    });
}
