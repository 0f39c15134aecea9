//! Whether the GUI can open a window here. Checked before winit starts, so that a machine without
//! a display gets one line saying what is missing and what to do, not winit's error (which names
//! a source file inside the cargo registry). This build's windows are X11 ones (eframe's `x11`
//! feature): under Wayland they need `XWayland`, which sets `DISPLAY`.

/// What to do without a display.
pub const NO_DISPLAY_HINT: &str = "run without a window (`kdcap run SCENE --headless`) or under a virtual display (`xvfb-run kdcap …`)";

/// Why no window can open here (no X11 display named), or `None` when one may.
pub fn missing_display() -> Option<String> {
    if !cfg!(target_os = "linux") || std::env::var_os("DISPLAY").is_some_and(|d| !d.is_empty()) {
        return None;
    }
    let wayland = std::env::var_os("WAYLAND_DISPLAY").is_some_and(|d| !d.is_empty());
    let missing = if wayland {
        "no X11 display: DISPLAY is not set (under Wayland the GUI needs XWayland)"
    } else {
        "no display: neither DISPLAY nor WAYLAND_DISPLAY is set"
    };
    Some(format!("{missing}; {NO_DISPLAY_HINT}"))
}

/// The line for winit's failure to start its event loop (a display named but not reachable):
/// winit's reason without the source location it prefixes (`os error at FILE:LINE: `).
pub fn event_loop_failure(winit_error: &str) -> String {
    let reason = winit_error
        .strip_prefix("os error at ")
        .and_then(|rest| rest.split_once(": "))
        .map_or(winit_error, |(_, reason)| reason);
    let display = std::env::var("DISPLAY").unwrap_or_default();
    format!("can't open a window on display `{display}` ({reason}); {NO_DISPLAY_HINT}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn winit_location_is_left_out() {
        let line = event_loop_failure(
            "os error at /root/.cargo/registry/src/winit-0.30.13/src/platform_impl/linux/mod.rs:764: failed to open display",
        );
        assert!(line.contains("(failed to open display)"), "{line}");
        assert!(!line.contains("registry"), "{line}");
        assert!(
            line.contains("--headless") && line.contains("xvfb-run"),
            "{line}"
        );
    }
}
