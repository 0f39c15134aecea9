//! Shared helpers of the performer's integration tests.

use std::path::PathBuf;

use kdcap_performer::Performance;
use kdcap_performer::plausibility::{Report, measure};

/// The workspace's `assets/performances` folder.
pub fn performances_dir() -> PathBuf {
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

/// Samples `performance` at `rate_hz` over `[0, until_s]` (looping past the duration) and
/// measures it against the plausibility bounds.
pub fn measure_performance(performance: &Performance, rate_hz: f64) -> Report {
    let frames = (performance.duration_s() * rate_hz).floor() as usize + 1;
    let poses: Vec<_> = (0..frames)
        .map(|i| performance.pose_at(i as f64 / rate_hz))
        .collect();
    let stances = [0, 1].map(|side| {
        performance
            .stance_intervals(side)
            .into_iter()
            .filter_map(|(a, b)| {
                let first = (a * rate_hz).ceil() as usize;
                let last = ((b * rate_hz).floor() as usize).min(frames - 1);
                (first < last).then_some((first, last))
            })
            .collect()
    });
    measure(
        performance.skeleton(),
        performance.proportions(),
        &poses,
        rate_hz as f32,
        &stances,
    )
}
