//! `kdcap tune`: a tiny search writes a gain set the GUI's Load button reads and a report of
//! every candidate; a bad goal value fails naming its field path; `kdcap run` warns of the
//! explicit servo at the paper's gains before the run.

mod common;

use common::{kdcap, ok, read_json, workspace};
use kdcap::ui::gain_file::GainSet;

const GOAL: &str = "(seconds: 0.8, push: (at_s: 0.3, duration_s: 0.1, force_n: (200, 0, 0), \
     min_deviation_m: 0.005, recover_within_s: 0.45), max_feet_displacement_m: 0.05)";

#[test]
fn a_tiny_search_writes_a_loadable_gain_set_and_its_candidates() {
    let dir = tempfile::tempdir().unwrap();
    let goal = dir.path().join("goal.ron");
    std::fs::write(&goal, GOAL).unwrap();
    let (gains, report) = (dir.path().join("gains.ron"), dir.path().join("tune.json"));
    let scene = workspace().join("scenes/default.ron");
    let out = kdcap(&[
        "tune",
        scene.to_str().unwrap(),
        "--goal",
        goal.to_str().unwrap(),
        "--out",
        gains.to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
        "--budget",
        "2",
        "--seed",
        "3",
    ]);
    ok(&out);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("tune: 2/2 candidates, best: tracking"),
        "{stderr}"
    );
    let set = GainSet::load(&gains).unwrap();
    let r = read_json(&report);
    assert_eq!(r["candidates"].as_array().unwrap().len(), 2, "{r}");
    assert_eq!(r["seed"], 3);
    let best = &r["best"]["candidate"]["gains"];
    // The report writes f32 values in their shortest form: compare as f32.
    assert_eq!(set.gains.kp, best["kp"].as_f64().unwrap() as f32);
    let feet = r["best"]["candidate"]["multipliers"]["feet"]
        .as_f64()
        .unwrap();
    let left_foot = set
        .multipliers
        .iter()
        .find(|(n, _)| n == "left_foot")
        .unwrap();
    assert_eq!(left_foot.1, feet as f32);
}

#[test]
fn a_bad_goal_value_names_its_field_path() {
    let dir = tempfile::tempdir().unwrap();
    let goal = dir.path().join("goal.ron");
    std::fs::write(
        &goal,
        "(seconds: 2, push: (segment: \"tail\", at_s: 1, duration_s: 0.1, force_n: (1, 0, 0), recover_within_s: 1))",
    )
    .unwrap();
    let out = kdcap(&[
        "tune",
        "--goal",
        goal.to_str().unwrap(),
        "--out",
        dir.path().join("g.ron").to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("goal.ron: push.segment: no segment `tail`"),
        "{stderr}"
    );
}

#[test]
fn run_warns_of_the_explicit_servo_at_the_papers_gains() {
    let dir = tempfile::tempdir().unwrap();
    let scene = workspace().join("scenes/default.ron");
    let report = dir.path().join("r.json");
    let run = |servo: &str| {
        kdcap(&[
            "run",
            scene.to_str().unwrap(),
            "--headless",
            "--seconds",
            "0.05",
            "--servo",
            servo,
            "--report",
            report.to_str().unwrap(),
        ])
    };
    let explicit = run("explicit");
    ok(&explicit);
    let stderr = String::from_utf8_lossy(&explicit.stderr);
    assert!(
        stderr.contains("warning: actor left_foot: Cartesian servo diverges: h²·k + 2·h·d = 13.108, explicit limit < 4"),
        "{stderr}"
    );
    let stable = run("stable");
    ok(&stable);
    let stderr = String::from_utf8_lossy(&stable.stderr);
    assert!(!stderr.contains("stability limit"), "{stderr}");
}
