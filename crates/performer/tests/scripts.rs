//! Script parsing and planning: good scripts load, bad ones fail with an error that says where
//! (ron's line and column, or the entry and field) and why.

use kdcap_performer::{Action, Hands, Performance, Script, ScriptError};

fn error_of(text: &str) -> String {
    match Performance::from_ron(text, 1.75) {
        Ok(_) => panic!("accepted a bad script: {text}"),
        Err(err) => err.to_string(),
    }
}

#[test]
fn a_script_parses_with_defaults_filled_in() {
    let script = Script::from_ron(
        "[(at: 0.0, action: Idle()), (at: 1.0, action: Reach(hands: Both, target: (0.0, 1.0, 0.5)), blend_s: 0.3), (at: 4.0, action: End)]",
    )
    .unwrap();
    assert_eq!(script.duration_s(), 4.0);
    assert_eq!(
        script.entries[0].action,
        Action::Idle {
            breath_hz: 0.25,
            sway_m: 0.02
        }
    );
    assert_eq!(script.entries[1].blend_s, 0.3);
    assert!(matches!(
        script.entries[1].action,
        Action::Reach {
            hands: Hands::Both,
            ..
        }
    ));
}

#[test]
fn syntax_errors_name_the_line_and_column() {
    let text = "[\n  (at: 0.0, action: Idle()),\n  (at: 1.0, action: Jump()),\n  (at: 2.0, action: End),\n]";
    let err = Performance::from_ron(text, 1.75).err().unwrap();
    match &err {
        ScriptError::Syntax {
            line,
            column,
            message,
        } => {
            assert_eq!(*line, 3, "{err}");
            assert!(*column > 1, "{err}");
            assert!(message.contains("Jump"), "{err}");
        }
        other => panic!("expected a syntax error, got {other}"),
    }
    assert!(error_of("[(at: 0.0, action: Idle(), speed: 3.0)]").contains("speed"));
    assert!(error_of("[(at: 0.0, action: Walk(speed_m_s: 1.0))]").contains("heading_deg"));
}

#[test]
fn bad_values_name_the_entry_and_field() {
    let err = error_of(
        "[(at: 0.0, action: Idle()), (at: 1.0, action: Walk(speed_m_s: 9.0, heading_deg: 0.0)), (at: 9.0, action: End)]",
    );
    assert!(
        err.contains("entry 2") && err.contains("speed_m_s"),
        "{err}"
    );
    let err = error_of(
        "[(at: 0.0, action: Idle()), (at: 1.0, action: Reach(hands: Left, target: (0.0, -1.0, 0.5))), (at: 3.0, action: End)]",
    );
    assert!(err.contains("entry 2") && err.contains("target"), "{err}");
    let err =
        error_of("[(at: 0.0, action: Idle()), (at: 3.0, action: Idle()), (at: 2.0, action: End)]");
    assert!(err.contains("entry 3") && err.contains("`at`"), "{err}");
    let err = error_of("[(at: 0.0, action: Idle())]");
    assert!(err.contains("End"), "{err}");
    let err = error_of("[(at: 0.0, action: End), (at: 1.0, action: End)]");
    assert!(err.contains("entry 1"), "{err}");
    assert!(error_of("[]").contains("no entries"));
    let err = error_of("[(at: 0.0, action: Idle()), (at: 1.0e9, action: End)]");
    assert!(err.contains("entry 2") && err.contains("`at`"), "{err}");
}

#[test]
fn actions_that_do_not_fit_before_the_next_entry_are_rejected() {
    // Two swings need about 4 s; the next entry comes after 1 s.
    let err = error_of(
        "[(at: 0.0, action: Swing(hands: Right, through: (0.0, 1.2, 0.5), speed_m_s: 4.0, repeat: 2)), (at: 1.0, action: End)]",
    );
    assert!(err.contains("entry 1") && err.contains("needs"), "{err}");
    // A walk needs room for at least two steps.
    let err = error_of(
        "[(at: 0.0, action: Walk(speed_m_s: 1.0, heading_deg: 0.0)), (at: 0.5, action: End)]",
    );
    assert!(err.contains("entry 1") && err.contains("steps"), "{err}");
}

#[test]
fn files_name_themselves_in_errors() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.ron");
    std::fs::write(&path, "[(at: 0.0 action: Idle())]").unwrap();
    let err = Performance::from_file(&path, 1.75)
        .err()
        .unwrap()
        .to_string();
    assert!(err.starts_with(&format!("{}:1:", path.display())), "{err}");
    let missing = Performance::from_file(&dir.path().join("none.ron"), 1.75)
        .err()
        .unwrap()
        .to_string();
    assert!(missing.contains("none.ron"), "{missing}");
    assert!(matches!(
        Performance::from_ron(
            "[(at: 0.0, action: Idle()), (at: 1.0, action: End)]",
            f32::NAN
        ),
        Err(ScriptError::Height { .. })
    ));
}
