//! Smoke test of the real GUI: the `kdcap` binary under `xvfb-run` (on Mesa's lavapipe when no
//! GPU is present) opens the operator window and the actor projection on the default scene,
//! runs 5 s, writes a screenshot of each and exits 0. Skipped, with the reason, when
//! `xvfb-run` is missing — except under CI, where that fails.

use std::path::Path;
use std::process::Command;

fn xvfb_run_available() -> bool {
    Command::new("sh")
        .args(["-c", "command -v xvfb-run"])
        .output()
        .is_ok_and(|o| o.status.success())
}

/// Fails unless the image has real content: several distinct colours and no single colour
/// covering nearly all of it.
fn assert_not_blank(path: &Path) {
    let image = image::open(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .to_rgba8();
    assert!(
        image.width() >= 320 && image.height() >= 200,
        "{}: tiny",
        path.display()
    );
    let mut counts = std::collections::HashMap::new();
    for pixel in image.pixels() {
        *counts.entry(pixel.0).or_insert(0_usize) += 1;
    }
    let total = image.pixels().len();
    let most = counts.values().copied().max().unwrap_or(0);
    assert!(
        counts.len() > 50,
        "{}: only {} colours",
        path.display(),
        counts.len()
    );
    assert!(
        most * 10 < total * 9,
        "{}: one colour covers {most} of {total} pixels",
        path.display()
    );
}

#[test]
fn gui_opens_both_windows_screenshots_and_exits() {
    if !xvfb_run_available() {
        assert!(
            std::env::var_os("CI").is_none(),
            "xvfb-run is missing under CI (install the xvfb package)"
        );
        eprintln!("skipped: xvfb-run is not installed (apt-get install xvfb)");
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
