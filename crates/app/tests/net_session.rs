//! `kdcap serve` and `kdcap join` as real processes on loopback: two actors play the tug of
//! war for 30 s and agree with the server on the state; a client killed mid-session comes
//! back to its character; wrong, missing and untrusted credentials are refused; a played
//! character is refused to a second join, or with take-over allowed its first client exits
//! saying why.

#![expect(clippy::unwrap_used, reason = "test helpers panic on broken fixtures")]

#[expect(dead_code, reason = "these tests use only some of the shared helpers")]
mod common;
mod screens;

use std::io::{BufRead as _, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::Duration;

use common::{kdcap_command, ok, read_json, workspace};
use screens::{assert_not_blank, xvfb_run_available};
use serde_json::Value;

/// A running `kdcap serve` and what it printed.
struct Served {
    child: Child,
    addr: String,
    token: String,
    fingerprint: String,
    report: PathBuf,
}

fn serve(scene: &Path, seconds: f64, dir: &Path) -> Served {
    serve_with(scene, seconds, dir, &[])
}

/// [`serve`] with `extra` arguments.
fn serve_with(scene: &Path, seconds: f64, dir: &Path, extra: &[&str]) -> Served {
    let report = dir.join("server.json");
    let mut child = kdcap_command()
        .args([
            "serve",
            scene.to_str().unwrap(),
            "--listen",
            "127.0.0.1:0",
            "--headless",
        ])
        .args([
            "--seconds",
            &seconds.to_string(),
            "--report",
            report.to_str().unwrap(),
        ])
        .args(["--cert-dir", dir.join("certs").to_str().unwrap()])
        .args(extra)
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let mut lines = BufReader::new(child.stdout.take().unwrap()).lines();
    let mut field = |name: &str| {
        let line = lines.next().unwrap().unwrap();
        line.strip_prefix(&format!("{name}: "))
            .unwrap_or_else(|| panic!("{line}"))
            .to_owned()
    };
    let (addr, token, fingerprint) = (field("listening"), field("token"), field("fingerprint"));
    assert_eq!(fingerprint.len(), 64);
    Served {
        child,
        addr,
        token,
        fingerprint,
        report,
    }
}

fn join(served: &Served, character: &str, source: &str, report: &Path, extra: &[&str]) -> Command {
    let mut command = kdcap_command();
    command
        .args([
            "join",
            &served.addr,
            "--as",
            character,
            "--source",
            source,
            "--headless",
        ])
        .args(["--report", report.to_str().unwrap()])
        .args([
            "--trust-dir",
            report.parent().unwrap().join("trust").to_str().unwrap(),
        ])
        .args(extra);
    command
}

fn credentials(served: &Served) -> [&str; 4] {
    [
        "--token",
        &served.token,
        "--trust-fingerprint",
        &served.fingerprint,
    ]
}

/// The client's last state hash is the one the server sent for that step.
fn check_agrees(client: &Value, server: &Value) {
    let step = client["last_state_step"].as_u64().unwrap();
    let sent = server["recent_states"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["step"] == step)
        .unwrap_or_else(|| panic!("step {step} not among the server's recent states"));
    assert_eq!(client["last_state_hash"], sent["state_hash"], "{client}");
    assert_eq!(client["end_reason"], "server ended the session", "{client}");
    assert_eq!(client["session_end"]["step"], server["scene"]["steps"]);
    assert_eq!(
        client["session_end"]["state_hash"],
        server["scene"]["state_hash"]
    );
}

fn link<'a>(server: &'a Value, character: &str) -> &'a Value {
    server["clients"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["character"] == character)
        .unwrap()
}

#[test]
fn two_remote_actors_play_the_tug_of_war_for_30_seconds() {
    let dir = tempfile::tempdir().unwrap();
    let served = serve(&workspace().join("scenes/tug_of_war.ron"), 30.0, dir.path());
    let reports = [dir.path().join("red.json"), dir.path().join("blue.json")];
    let creds = credentials(&served);
    let mut red = join(&served, "red", "standin:tug_of_war", &reports[0], &creds)
        .spawn()
        .unwrap();
    let mut blue = join(&served, "1", "standin:tug_of_war", &reports[1], &creds)
        .spawn()
        .unwrap();
    assert!(red.wait().unwrap().success());
    assert!(blue.wait().unwrap().success());
    let mut child = served.child;
    assert!(child.wait().unwrap().success());
    let server = read_json(&served.report);
    assert_eq!(server["scene"]["steps"], 30 * 480);
    for (name, path) in ["red", "blue"].iter().zip(&reports) {
        let client = read_json(path);
        assert_eq!(client["character"], *name);
        check_agrees(&client, &server);
        // Two characters' states at 120 Hz for most of 30 s, nearly all of them arrive.
        assert!(
            client["states_received"].as_u64().unwrap() > 2 * 120 * 25,
            "{client}"
        );
        // And the bar's pose once a state (one objects datagram for the scene's one object).
        let states = client["states_received"].as_u64().unwrap();
        let objects = client["objects_received"].as_u64().unwrap();
        assert!(
            objects * 2 <= states + 4 && objects * 2 * 50 >= states * 49,
            "{client}"
        );
        assert!(
            client["downlink_loss_fraction"].as_f64().unwrap() < 0.02,
            "{client}"
        );
        let link = link(&server, name);
        // Each character was fed by its own client: its link counted that client's samples.
        let sent = client["samples_sent"].as_u64().unwrap();
        let received = link["samples_received"].as_u64().unwrap();
        assert!(
            sent > 120 * 25 && received + 5 >= sent && received <= sent,
            "{link} {client}"
        );
        assert!(
            link["samples_accepted"].as_u64().unwrap() as f64 > 0.95 * received as f64,
            "{link}"
        );
        assert_eq!(link["reconnects"], 0);
        assert!(link["rtt_ms_p50"].as_f64().unwrap() > 0.0, "{link}");
    }
    for c in server["scene"]["characters"].as_array().unwrap() {
        assert_eq!(c["nan_events"], 0, "{c}");
    }
}

const TWO_CHARACTERS: &str = r#"(
    characters: [
        (name: "left", source: StandIn("default"), root: (offset_m: (-1.5, 0.0, 0.0))),
        (name: "right", source: StandIn("default"), root: (offset_m: (1.5, 0.0, 0.0))),
    ],
)"#;

#[test]
fn a_killed_client_comes_back_and_bad_credentials_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("two.ron");
    std::fs::write(&scene, TWO_CHARACTERS).unwrap();
    // The killed client comes back before the server's idle timeout frees its character.
    let served = serve_with(&scene, 12.0, dir.path(), &["--allow-takeover"]);
    let creds = credentials(&served);
    let report = dir.path().join("left.json");
    let mut first = join(&served, "left", "standin:stroll", &report, &creds)
        .spawn()
        .unwrap();
    // Refusals meanwhile: wrong token, none (bad input: exit 2), an untrusted certificate (the
    // connection fails: exit 1).
    let refused = |extra: &[&str], expect: &str, code: i32| {
        let out = join(
            &served,
            "right",
            "standin:stroll",
            &dir.path().join("r.json"),
            extra,
        )
        .output()
        .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(code), "{stderr}");
        assert!(stderr.contains(expect), "{expect}: {stderr}");
    };
    refused(
        &[
            "--token",
            "nope",
            "--trust-fingerprint",
            &served.fingerprint,
        ],
        "wrong token",
        2,
    );
    refused(&["--trust-fingerprint", &served.fingerprint], "no token", 2);
    refused(
        &[
            "--token",
            &served.token,
            "--trust-fingerprint",
            &"ab".repeat(32),
        ],
        "fingerprint",
        1,
    );
    std::thread::sleep(Duration::from_secs(2));
    first.kill().unwrap();
    first.wait().unwrap();
    std::thread::sleep(Duration::from_millis(500));
    // The address is remembered with its fingerprint: the token is enough now.
    let again = join(
        &served,
        "left",
        "standin:stroll",
        &report,
        &["--token", &served.token],
    )
    .output()
    .unwrap();
    ok(&again);
    let mut child = served.child;
    assert!(child.wait().unwrap().success());
    let server = read_json(&served.report);
    let client = read_json(&report);
    check_agrees(&client, &server);
    assert!(
        client["states_received"].as_u64().unwrap() > 500,
        "{client}"
    );
    let left = link(&server, "left");
    assert_eq!(left["joins"], 2, "{left}");
    assert_eq!(left["reconnects"], 1, "{left}");
    assert_eq!(left["connected_at_end"], true, "{left}");
    assert!(
        left["samples_accepted"].as_u64().unwrap() > 120 * 5,
        "{left}"
    );
    assert_eq!(server["refused_joins"], 2, "{server}");
    assert_eq!(link(&server, "right")["joins"], 0);
    for c in server["scene"]["characters"].as_array().unwrap() {
        assert_eq!(c["nan_events"], 0, "{c}");
    }
}

#[test]
fn a_played_character_is_refused_and_a_replaced_client_exits_saying_why() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("two.ron");
    std::fs::write(&scene, TWO_CHARACTERS).unwrap();
    for takeover in [false, true] {
        let run = dir
            .path()
            .join(if takeover { "takeover" } else { "refuse" });
        std::fs::create_dir_all(&run).unwrap();
        let extra: &[&str] = if takeover { &["--allow-takeover"] } else { &[] };
        let served = serve_with(&scene, 5.0, &run, extra);
        let creds = credentials(&served);
        let first = join(
            &served,
            "left",
            "standin:stroll",
            &run.join("first.json"),
            &creds,
        )
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
        std::thread::sleep(Duration::from_millis(1500));
        let second = join(
            &served,
            "left",
            "standin:stroll",
            &run.join("second.json"),
            &creds,
        )
        .output()
        .unwrap();
        let first = first.wait_with_output().unwrap();
        let (first_err, second_err) = (
            String::from_utf8_lossy(&first.stderr),
            String::from_utf8_lossy(&second.stderr),
        );
        let mut child = served.child;
        assert!(child.wait().unwrap().success());
        let server = read_json(&served.report);
        if takeover {
            ok(&second);
            assert!(!first.status.success(), "the replaced client: {first_err}");
            assert!(
                first_err.contains("replaced: character `left` taken over by a new join"),
                "{first_err}"
            );
            assert_eq!(server["takeovers"], 1, "{server}");
            assert_eq!(link(&server, "left")["joins"], 2);
        } else {
            ok(&first);
            assert!(!second.status.success(), "the second join: {second_err}");
            assert!(
                second_err.contains("character `left` is already played"),
                "{second_err}"
            );
            assert!(second_err.contains("--allow-takeover"), "{second_err}");
            assert_eq!(server["takeovers"], 0, "{server}");
            assert_eq!(link(&server, "left")["joins"], 1);
        }
    }
}

#[test]
fn a_joining_gui_shows_the_shared_scene() {
    if !xvfb_run_available() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("two.ron");
    std::fs::write(&scene, TWO_CHARACTERS).unwrap();
    let served = serve(&scene, 10.0, dir.path());
    let creds = credentials(&served);
    let report = dir.path().join("left.json");
    let shot = dir.path().join("shot.png");
    let trust = dir.path().join("trust");
    let join_args = [
        "join",
        &served.addr,
        "--as",
        "left",
        "--source",
        "standin:stroll",
        "--report",
        report.to_str().unwrap(),
        "--trust-dir",
        trust.to_str().unwrap(),
    ];
    let out = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1600x1000x24"])
        .arg(env!("CARGO_BIN_EXE_kdcap"))
        .args(join_args)
        .args(creds)
        // The window's options belong to the command that opens it.
        .args([
            "--screenshot-after",
            "4",
            "--screenshot",
            shot.to_str().unwrap(),
            "--exit-after",
            "5",
        ])
        .current_dir(workspace())
        .output()
        .unwrap();
    ok(&out);
    let mut child = served.child;
    assert!(child.wait().unwrap().success());
    let client = read_json(&report);
    // The window closed after 5 s and the client left then, having shown what it received.
    assert!(
        client["states_received"].as_u64().unwrap() > 2 * 120 * 3,
        "{client}"
    );
    assert!(client["wall_seconds"].as_f64().unwrap() < 9.0, "{client}");
    assert_eq!(client["end_reason"], "viewer closed", "{client}");
    let server = read_json(&served.report);
    assert_eq!(link(&server, "left")["joins"], 1);
    assert_not_blank(&shot);
    assert_not_blank(&dir.path().join("shot-actor.png"));
}
