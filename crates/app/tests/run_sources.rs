//! `kdcap run --source clip:F|standin:NAME|udp:PORT|vmc:PORT` (the syntax of `kdcap join`):
//! `--clip F` is its shorthand, a VMC stream from python-osc drives the default scene's
//! character headless on the wall clock, and sources that cannot be are refused with the reason.

#![expect(clippy::unwrap_used, reason = "test helpers panic on broken fixtures")]

mod common;
#[path = "../../scene/tests/vmc/mod.rs"]
mod vmc;

use std::process::Stdio;

use common::{kdcap, kdcap_command, ok, read_json};

fn report(dir: &std::path::Path, name: &str, extra: &[&str]) -> serde_json::Value {
    let path = dir.join(name);
    let mut args = vec![
        "run",
        "scenes/default.ron",
        "--headless",
        "--seconds",
        "0.5",
    ];
    args.extend_from_slice(extra);
    args.extend_from_slice(&["--report", path.to_str().unwrap()]);
    ok(&kdcap(&args));
    read_json(&path)
}

#[test]
fn source_clip_is_what_clip_is_and_bad_sources_say_why() {
    let dir = tempfile::tempdir().unwrap();
    let clip = dir.path().join("stroll.bvh");
    ok(&kdcap(&[
        "mocap",
        "synth",
        "assets/performances/stroll.ron",
        "--out",
        clip.to_str().unwrap(),
    ]));
    let by_clip = report(dir.path(), "a.json", &["--clip", clip.to_str().unwrap()]);
    let source = format!("clip:{}", clip.display());
    let by_source = report(dir.path(), "b.json", &["--source", &source]);
    assert_eq!(by_clip["state_hash"], by_source["state_hash"]);
    // The scene's own source given on the command line changes nothing.
    let standin = report(dir.path(), "c.json", &["--source", "standin:default"]);
    assert_eq!(
        standin["state_hash"],
        report(dir.path(), "d.json", &[])["state_hash"]
    );
    for (args, expected) in [
        (vec!["--source", "tape:1"], "expected clip:FILE"),
        (
            vec![
                "--source",
                "standin:stroll",
                "--clip",
                clip.to_str().unwrap(),
            ],
            "2 sources given",
        ),
        (vec!["--source", "udp:39999"], "names no BVH file"),
    ] {
        let mut all = vec![
            "run",
            "scenes/default.ron",
            "--headless",
            "--seconds",
            "0.1",
        ];
        all.extend_from_slice(&args);
        let out = kdcap(&all);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(expected), "{args:?}: {stderr}");
    }
}

#[test]
fn a_vmc_stream_from_python_osc_drives_a_headless_run() {
    if !vmc::python_osc_available() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("vmc.json");
    let port = std::net::UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let source = format!("vmc:{port}");
    let run = kdcap_command()
        .args([
            "run",
            "scenes/default.ron",
            "--source",
            &source,
            "--headless",
        ])
        .args(["--seconds", "5", "--report", path.to_str().unwrap()])
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // The receiver binds before the run starts; give the process a moment to get there.
    std::thread::sleep(std::time::Duration::from_millis(500));
    let mut performer = vmc::perform(port, 3.5, 0.3);
    assert!(performer.wait().unwrap().success());
    ok(&run.wait_with_output().unwrap());
    let report = read_json(&path);
    let c = &report["characters"][0];
    // Paced to the wall clock: the 5 s took at least 5 s.
    assert!(report["wall_seconds"].as_f64().unwrap() >= 5.0, "{report}");
    assert!(c["samples_accepted"].as_u64().unwrap() > 100, "{c}");
    assert_eq!(c["fell"], false, "{c}");
    // The character follows the performance it is given (its pelvis within 5 cm).
    assert!(c["root_rms_m"].as_f64().unwrap() < 0.05, "{c}");
}
