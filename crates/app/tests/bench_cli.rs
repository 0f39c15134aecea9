//! `kdcap bench --json --quick`: the JSON carries every stable field, finite and positive
//! (no timing is asserted), and the scaling curve covers the real-time capacity.

#[expect(dead_code, reason = "these tests use only some of the shared helpers")]
mod common;

use common::{kdcap, ok};

#[test]
fn quick_json_has_every_figure() {
    let out = kdcap(&["bench", "--json", "--quick"]);
    ok(&out);
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for field in [
        "controller_step_us",
        "physics_step_us",
        "full_step_us",
        "mocap_frame_us",
        "physics_dt_s",
    ] {
        let v = json[field].as_f64().unwrap_or(f64::NAN);
        assert!(v.is_finite() && v > 0.0, "{field} = {}", json[field]);
    }
    assert_eq!(json["substeps_per_frame"], 4, "120 Hz mocap at dt 1/480");
    let capacity = json["max_realtime_characters"].as_u64().unwrap();
    // The quick run tries at most 4 characters: a capacity of 4 is only a lower bound.
    assert_eq!(
        json["max_realtime_characters_capped"].as_bool(),
        Some(capacity == 4),
        "{json}"
    );
    let scaling = json["scaling"].as_array().unwrap();
    assert!(!scaling.is_empty());
    for p in scaling {
        let us = p["step_us"].as_f64().unwrap();
        assert!(us.is_finite() && us > 0.0, "{p}");
    }
    if capacity > 0 {
        assert!(
            scaling
                .iter()
                .any(|p| p["characters"].as_u64() == Some(capacity)),
            "the capacity {capacity} was measured"
        );
    }
    assert!(json["machine"]["cores"].as_u64().unwrap() >= 1);
    assert!(!json["machine"]["cpu_model"].as_str().unwrap().is_empty());
}

#[test]
fn table_names_every_figure() {
    let out = kdcap(&["bench", "--quick"]);
    ok(&out);
    let text = String::from_utf8(out.stdout).unwrap();
    for name in [
        "controller_step_us",
        "full_step_us",
        "max_realtime_characters",
        "machine",
    ] {
        assert!(text.contains(name), "{name} missing from:\n{text}");
    }
}
