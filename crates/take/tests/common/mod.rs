//! Shared helpers of the take crate's integration tests: a workspace scene recorded as a take,
//! a take replayed.

use std::path::{Path, PathBuf};

use kdcap_scene::{CommandList, RunOptions};
use kdcap_take::{ReplayChanges, RunOutcome, replay_take, run_scene};

/// The scene file `name` in the workspace's `scenes/` folder.
pub fn scene(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes")
        .join(name)
}

/// Run options for `seconds` of simulated time, the rest default.
pub fn for_seconds(seconds: f64) -> RunOptions {
    RunOptions {
        seconds: Some(seconds),
        ..RunOptions::default()
    }
}

/// Runs the scene file `name` (in `scenes/`) with `options` and `commands`, recording a take
/// into `dir`. Panics on any error, a write error during the run included.
pub fn record_with(
    name: &str,
    options: &RunOptions,
    commands: &CommandList,
    dir: &Path,
) -> RunOutcome {
    let outcome = run_scene(&scene(name), options, commands, Some(dir), |e| {
        panic!("write error: {e}")
    })
    .unwrap_or_else(|e| panic!("recording {name}: {e}"));
    if let Some(Err(e)) = &outcome.take {
        panic!("recording {name}: {e}");
    }
    outcome
}

/// [`record_with`] for `seconds`, without commands.
pub fn record(name: &str, seconds: f64, dir: &Path) -> RunOutcome {
    record_with(name, &for_seconds(seconds), &CommandList::default(), dir)
}

/// Replays the take in `dir` with `changes`; panics on any error.
pub fn replay(dir: &Path, changes: &ReplayChanges) -> RunOutcome {
    replay_take(dir, changes, |e| panic!("write error: {e}"))
        .unwrap_or_else(|e| panic!("replaying {}: {e}", dir.display()))
}

/// Replays the take in `dir` unchanged, recording the replay as a new take into `again`.
pub fn replay_into(dir: &Path, again: &Path) -> RunOutcome {
    replay(
        dir,
        &ReplayChanges {
            record: Some(again.to_owned()),
            ..ReplayChanges::default()
        },
    )
}
