//! `--bind` and `--allow-sender` on the commands that open live receivers: beyond loopback the
//! senders must be named (the receivers are unauthenticated), and a bad sender is refused.

#[expect(dead_code, reason = "these tests use only some of the shared helpers")]
mod common;

use common::kdcap;

fn stderr_of(args: &[&str]) -> (Option<i32>, String) {
    let out = kdcap(args);
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn an_open_bind_without_named_senders_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let trust = dir.path().to_str().unwrap();
    let fingerprint = "ab".repeat(32);
    let join = [
        "join",
        "127.0.0.1:9",
        "--as",
        "left",
        "--token",
        "t",
        "--trust-fingerprint",
        &fingerprint,
        "--trust-dir",
        trust,
        "--source",
        "udp:0",
        "--headless",
        "--bind",
        "0.0.0.0",
    ];
    let run = [
        "run",
        "scenes/default.ron",
        "--headless",
        "--seconds",
        "0.1",
        "--bind",
        "0.0.0.0",
    ];
    for args in [&join[..], &run[..]] {
        let (code, stderr) = stderr_of(args);
        assert_eq!(code, Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains("unauthenticated"), "{args:?}: {stderr}");
        assert!(stderr.contains("--allow-sender"), "{args:?}: {stderr}");
    }
}

#[test]
fn a_sender_that_is_no_address_is_refused_and_a_named_one_is_taken() {
    let (code, stderr) = stderr_of(&["run", "scenes/default.ron", "--allow-sender", "10.0.0"]);
    assert_eq!(code, Some(2), "{stderr}");
    assert!(stderr.contains("`10.0.0`"), "{stderr}");
    let dir = tempfile::tempdir().unwrap();
    let report = dir.path().join("r.json");
    let out = kdcap(&[
        "run",
        "scenes/default.ron",
        "--headless",
        "--seconds",
        "0.1",
        "--bind",
        "0.0.0.0",
        "--allow-sender",
        "10.0.0.7",
        "--report",
        report.to_str().unwrap(),
    ]);
    common::ok(&out);
}
