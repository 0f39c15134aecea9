//! The `kdcap` binary behaves like the command-line tools users already trust, run as a
//! subprocess: a closed stdout ends it quietly (exit 0, no panic); a failure is one line with
//! its cause once, exit 2 for usage and bad input, 1 for a runtime failure; no display gives one
//! line saying what to do; options act only where they can (GUI options only on the commands
//! that open a window) and negative numbers are values, checked.

#![expect(clippy::unwrap_used, reason = "test helpers panic on broken fixtures")]

#[expect(dead_code, reason = "these tests use only some of the shared helpers")]
mod common;

use std::process::{Output, Stdio};

use common::{kdcap, kdcap_command};

/// A two-joint clip, three frames.
const CLIP: &str = "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n\tJOINT Head\n\t{\n\t\tOFFSET 0 60 0\n\t\tCHANNELS 3 Zrotation Yrotation Xrotation\n\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 20 0\n\t\t}\n\t}\n}\nMOTION\nFrames: 3\nFrame Time: 0.01\n0 90 0 0 0 0 0 0 0\n1 91 1 0 90 0 10 0 0\n2 92 2 0 180 0 20 0 0\n";

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Runs `kdcap args…` with its stdout a pipe whose reading end is already closed, so that its
/// first write to stdout fails with `EPIPE` (as under `| head` once `head` has exited).
fn with_closed_stdout(args: &[&str]) -> Output {
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    kdcap_command()
        .args(args)
        .stdout(writer)
        .stderr(Stdio::piped())
        .output()
        .unwrap()
}

fn assert_quiet_end(args: &[&str]) {
    let out = with_closed_stdout(args);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(0), "{args:?}: {err}");
    assert!(
        !err.contains("panicked") && !err.contains("Broken pipe"),
        "{args:?}: {err}"
    );
}

#[test]
fn a_closed_stdout_ends_the_command_quietly() {
    let dir = tempfile::tempdir().unwrap();
    let clip = dir.path().join("clip.bvh");
    std::fs::write(&clip, CLIP).unwrap();
    let clip = clip.to_str().unwrap();
    assert_quiet_end(&["mocap", "info", clip, "--json"]);
    assert_quiet_end(&["mocap", "info", clip]);
    assert_quiet_end(&[
        "run",
        "scenes/default.ron",
        "--headless",
        "--seconds",
        "0.05",
    ]);
    // The take's replay prints its report the same way.
    let take = dir.path().join("take");
    let recorded = kdcap(&[
        "run",
        "scenes/default.ron",
        "--headless",
        "--seconds",
        "0.05",
        "--record",
        take.to_str().unwrap(),
        "--report",
        dir.path().join("r.json").to_str().unwrap(),
    ]);
    assert!(recorded.status.success(), "{}", stderr(&recorded));
    assert_quiet_end(&["replay", take.to_str().unwrap()]);
}

/// Asserts the run failed with exit status `code` and one line on stderr; returns the line.
fn one_line_failure(args: &[&str], code: i32) -> String {
    let out = kdcap(args);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(code), "{args:?}: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
    err.trim_end().to_owned()
}

#[test]
fn a_failure_is_one_line_with_its_cause_once() {
    let missing = one_line_failure(&["run", "nonexist.ron", "--headless"], 2);
    assert!(missing.starts_with("nonexist.ron"), "{missing}");
    let cause = std::io::Error::from(std::io::ErrorKind::NotFound).to_string();
    assert_eq!(
        missing.matches("No such file").count(),
        1,
        "{missing} ({cause})"
    );

    let dir = tempfile::tempdir().unwrap();
    let bad_clip = dir.path().join("bad.bvh");
    std::fs::write(&bad_clip, "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 zero 0\n").unwrap();
    let bad_clip = bad_clip.to_str().unwrap();
    let clip_error = one_line_failure(
        &[
            "run",
            "scenes/default.ron",
            "--headless",
            "--clip",
            bad_clip,
        ],
        2,
    );
    assert_eq!(clip_error.matches(bad_clip).count(), 1, "{clip_error}");
    assert!(
        clip_error.contains(&format!("{bad_clip}:4:")),
        "{clip_error}"
    );

    // A runtime failure (the report can't be written) exits 1.
    let unwritable = dir.path().join("no-such-folder/report.json");
    let write_error = one_line_failure(
        &[
            "run",
            "scenes/default.ron",
            "--headless",
            "--seconds",
            "0.05",
            "--report",
            unwritable.to_str().unwrap(),
        ],
        1,
    );
    assert!(write_error.contains("writing the report"), "{write_error}");
}

#[test]
fn no_display_says_what_to_do_and_exits_2() {
    for args in [&[][..], &["run", "scenes/default.ron"][..]] {
        let out = kdcap_command()
            .args(args)
            .env_remove("DISPLAY")
            .env_remove("WAYLAND_DISPLAY")
            .output()
            .unwrap();
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains("DISPLAY"), "{err}");
        assert!(
            err.contains("--headless") && err.contains("xvfb-run"),
            "{err}"
        );
        assert!(!err.contains(".cargo"), "{err}");
    }
}

#[test]
fn gui_options_are_refused_where_no_window_opens() {
    let dir = tempfile::tempdir().unwrap();
    let clip = dir.path().join("clip.bvh");
    std::fs::write(&clip, CLIP).unwrap();
    let clip = clip.to_str().unwrap();
    let shot = dir.path().join("x.png");
    let shot = shot.to_str().unwrap();
    for args in [
        &["mocap", "info", clip, "--screenshot", shot][..],
        &["mocap", "info", clip, "--exit-after", "1"][..],
        &["replay", "some-take", "--screenshot", shot][..],
        &["soak", "--screenshot-after", "1"][..],
        &["bench", "--exit-after", "1"][..],
        // The top-level options are the no-command GUI's: not with a command.
        &["--screenshot", shot, "mocap", "info", clip][..],
        // Headless, the window's timings have nothing to act on.
        &[
            "run",
            "scenes/default.ron",
            "--headless",
            "--exit-after",
            "1",
        ][..],
        // --size and --camera shape the headless screenshot only.
        &["run", "scenes/default.ron", "--headless", "--size", "64x64"][..],
        &[
            "run",
            "scenes/default.ron",
            "--screenshot",
            shot,
            "--camera",
            "follow",
        ][..],
    ] {
        let out = kdcap(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
    }
    assert!(!dir.path().join("x.png").exists());
}

#[test]
fn negative_numbers_are_values_and_are_checked() {
    for (args, value) in [
        (
            &["run", "scenes/default.ron", "--headless", "--seconds", "-1"][..],
            "-1",
        ),
        (
            &["run", "scenes/default.ron", "--headless", "--dt", "-0.01"][..],
            "-0.01",
        ),
        (&["soak", "--minutes", "-1"][..], "-1"),
        (&["--exit-after", "-2"][..], "-2"),
    ] {
        // A usage error in clap's words: the value reached its parser, which refused it.
        let out = kdcap(args);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(&format!("invalid value '{value}'")),
            "{args:?}: {err}"
        );
        assert!(!err.contains("unexpected argument"), "{args:?}: {err}");
    }
}
