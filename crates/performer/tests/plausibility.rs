//! Every shipped script performs plausibly: constant bones, hinges bending one way, joints in
//! range, planted feet still, feet on the floor, no jumps, bounded angular speed.

mod common;

use kdcap_performer::Performance;
use kdcap_performer::plausibility::{Report, measure};

#[test]
fn every_script_keeps_the_plausibility_bounds() {
    let scripts = common::scripts();
    assert!(
        scripts.len() >= 7,
        "expected the default and six scene scripts, found {scripts:?}"
    );
    let mut failures = Vec::new();
    for path in scripts {
        let performance = Performance::from_file(&path, 1.75).unwrap();
        let report = measure_performance(&performance, 120.0);
        println!("{}: {report:?}", path.display());
        for v in report.violations() {
            failures.push(format!("{}: {v}", path.display()));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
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
