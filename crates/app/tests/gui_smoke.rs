//! Smoke test of the real GUI: the `kdcap` binary under `xvfb-run` (on Mesa's lavapipe when no
//! GPU is present) opens the operator window and the actor projection on the default scene,
//! runs 5 s, writes a screenshot of each and exits 0. Skipped, with the reason, when
//! `xvfb-run` is missing — except under CI, where that fails.

mod screens;

use std::path::Path;
use std::process::Command;

use screens::{assert_not_blank, xvfb_run_available};

#[test]
fn gui_opens_both_windows_screenshots_and_exits() {
    if !xvfb_run_available() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let shot = dir.path().join("operator.png");
    let workspace = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let output = Command::new("timeout")
        .arg("120")
        .args(["xvfb-run", "-a", "-s", "-screen 0 1600x1000x24"])
        .arg(env!("CARGO_BIN_EXE_kdcap"))
        .args([
            "--screenshot-after",
            "4",
            "--exit-after",
            "5",
            "--screenshot",
        ])
        .arg(&shot)
        .current_dir(&workspace)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        output.status.success(),
        "kdcap exited {:?}:\n{stderr}",
        output.status
    );
    assert_not_blank(&shot);
    assert_not_blank(&dir.path().join("operator-actor.png"));
}
