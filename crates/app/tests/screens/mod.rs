//! Shared helpers of the tests that run the real GUI under `xvfb-run`: whether it can run
//! here, and whether a screenshot it wrote has real content.

use std::path::Path;
use std::process::Command;

/// Whether `xvfb-run` is installed. Where it is not, a test skips with the reason printed —
/// except under CI, where that fails.
pub fn xvfb_run_available() -> bool {
    let available = Command::new("sh")
        .args(["-c", "command -v xvfb-run"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !available {
        assert!(
            std::env::var_os("CI").is_none(),
            "xvfb-run is missing under CI (install the xvfb package)"
        );
        eprintln!("skipped: xvfb-run is not installed (apt-get install xvfb)");
    }
    available
}

/// Fails unless the image has real content: several distinct colours and no single colour
/// covering nearly all of it.
pub fn assert_not_blank(path: &Path) {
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
