//! Locating the shared test data (`/work/shared/data`: CMU clips, pybvh fixtures, golden FK
//! CSVs) from tests in any crate of the workspace.
//!
//! The data lives outside the repository. It is found through the environment variable
//! `KDCAP_SHARED_DATA`, else at `../shared/data` next to the workspace root. When it is missing a
//! test should skip — unless `CI` is set, where missing data is a failure.

use std::path::PathBuf;

/// The environment variable naming the shared data folder.
pub const SHARED_DATA_ENV: &str = "KDCAP_SHARED_DATA";

/// The shared data folder, or `None` (after printing why the caller skips) when it is missing.
///
/// # Panics
/// When the folder is missing and the environment variable `CI` is set: CI must not skip.
pub fn shared_data_dir() -> Option<PathBuf> {
    let dir = std::env::var_os(SHARED_DATA_ENV).map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data"),
        PathBuf::from,
    );
    if dir.is_dir() {
        return Some(dir);
    }
    skip(&format!(
        "shared test data not found at {} (set {SHARED_DATA_ENV} to its folder)",
        dir.display()
    ));
    None
}

/// `relative` inside the shared data folder (e.g. `mocap/cmu/131_02.bvh`), or `None` (with a
/// printed reason) when the folder or the file is missing; panics like [`shared_data_dir`]
/// when `CI` is set.
pub fn shared_data(relative: &str) -> Option<PathBuf> {
    let path = shared_data_dir()?.join(relative);
    if path.exists() {
        return Some(path);
    }
    skip(&format!(
        "shared test data file {} is missing",
        path.display()
    ));
    None
}

/// Prints why the calling test skips (`skipping: {reason}`) — or, when the environment
/// variable `CI` is set, fails it: CI must not skip. For any missing prerequisite of a test
/// (shared data, an external tool).
///
/// # Panics
/// When `CI` is set.
#[track_caller]
pub fn skip(reason: &str) {
    assert!(
        std::env::var_os("CI").is_none(),
        "{reason}; CI is set, so this is a failure"
    );
    #[expect(clippy::print_stderr, reason = "tests report why they skip")]
    {
        eprintln!("skipping: {reason}");
    }
}

/// Every file in the shared data sub-folder `relative` (recursively) whose name ends with
/// `suffix`, sorted; `None` as for [`shared_data_dir`].
pub fn shared_data_files(relative: &str, suffix: &str) -> Option<Vec<PathBuf>> {
    let mut pending = vec![shared_data_dir()?.join(relative)];
    let mut found = Vec::new();
    while let Some(dir) = pending.pop() {
        let Ok(entries) = std::fs::read_dir(&dir) else {
            continue;
        };
        for entry in entries.flatten() {
            let path = entry.path();
            if path.is_dir() {
                pending.push(path);
            } else if path.to_string_lossy().ends_with(suffix) {
                found.push(path);
            }
        }
    }
    found.sort();
    Some(found)
}
