//! Shared helpers of the `kdcap` binary's command-line tests: the binary run in the workspace
//! root (so that `scenes/…` paths resolve), its exit checked, a JSON report read.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The workspace root.
pub fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The `kdcap` binary as a command that runs in the workspace root (for a test that spawns it
/// or sets its own pipes).
pub fn kdcap_command() -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_kdcap"));
    command.current_dir(workspace());
    command
}

/// Runs `kdcap args…` in the workspace root to its end.
pub fn kdcap(args: &[&str]) -> Output {
    kdcap_command()
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("running kdcap {args:?}: {e}"))
}

/// Asserts that the run exited 0; shows its stderr where not.
pub fn ok(out: &Output) {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The JSON file at `path` (a report the run wrote).
pub fn read_json(path: &Path) -> serde_json::Value {
    let text =
        std::fs::read_to_string(path).unwrap_or_else(|e| panic!("reading {}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}
