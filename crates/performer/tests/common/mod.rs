//! Shared helpers of the performer's integration tests.

use std::path::PathBuf;

/// The workspace's `assets/performances` folder.
fn performances_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets/performances")
}

/// Every script in `assets/performances`, sorted by name.
pub fn scripts() -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(performances_dir())
        .expect("assets/performances is readable")
        .map(|e| e.expect("a directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .collect();
    out.sort();
    out
}
