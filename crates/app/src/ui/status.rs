//! The status block: rates, timings, latency, rejected samples.

use egui::Ui;

use kdcap_scene::SampleRejections;

use crate::sim::{LatencySummary, Snapshot};

/// Shows the pipeline's health; `presented` is the UI's own capture -> frame-presented latency.
pub fn show(ui: &mut Ui, snap: &Snapshot, presented: LatencySummary) {
    let s = &snap.stats;
    egui::Grid::new("status").num_columns(2).show(ui, |ui| {
        ui.label("simulated time");
        ui.label(format!("{:.2} s ({} steps)", snap.sim_time_s, s.steps));
        ui.end_row();
        ui.label("simulation rate");
        let target = if s.dt_s > 0.0 { 1.0 / s.dt_s } else { 0.0 };
        ui.label(format!("{:.0} Hz (target {target:.0} Hz)", s.rate_hz));
        ui.end_row();
        ui.label("fell behind real time");
        ui.label(format!("{:.2} s", s.slipped_s));
        ui.end_row();
        ui.label("simulation thread");
        ui.label(format!("priority {}", s.sim_priority));
        ui.end_row();
        ui.label("physics / controller");
        ui.label(format!(
            "{:.0} µs / {:.0} µs",
            s.physics_us, s.controller_us
        ));
        ui.end_row();
        ui.label("capture -> state p50/p99");
        ui.label(format!(
            "{:.2} / {:.2} ms",
            s.capture_to_publish_p50_s * 1e3,
            s.capture_to_publish_p99_s * 1e3
        ));
        ui.end_row();
        ui.label("capture -> frame p50/p99");
        ui.label(format!(
            "{:.2} / {:.2} ms",
            presented.p50_s * 1e3,
            presented.p99_s * 1e3
        ));
        ui.end_row();
        ui.label("commands applied");
        ui.label(s.commands_applied.to_string());
        ui.end_row();
    });
    if let Some(err) = &s.last_command_error {
        ui.colored_label(
            ui.visuals().error_fg_color,
            format!("last command refused: {err}"),
        );
    }
    for c in &snap.characters {
        let reasons: Vec<String> = rejection_reasons(&c.samples_rejected)
            .into_iter()
            .filter(|(_, n)| *n > 0)
            .map(|(reason, n)| format!("{reason} {n}"))
            .collect();
        let stale = if c.source_stale {
            " (source stale: holding the last pose)"
        } else {
            ""
        };
        if reasons.is_empty() {
            ui.label(format!("{}: rejected samples: none{stale}", c.name));
        } else {
            ui.label(format!(
                "{}: rejected samples: {}{stale}",
                c.name,
                reasons.join(", ")
            ));
        }
    }
}

/// Every rejection reason with its count, in the report's order and wording.
pub fn rejection_reasons(r: &SampleRejections) -> [(&'static str, u64); 9] {
    [
        ("malformed", r.malformed),
        ("wrong skeleton", r.wrong_skeleton),
        ("wrong joint set", r.wrong_joint_set),
        ("non-finite", r.non_finite),
        ("non-unit quaternion", r.non_unit_quaternion),
        ("duplicate", r.duplicate),
        ("out of order", r.out_of_order),
        ("stale", r.stale),
        ("angular speed", r.angular_speed),
    ]
}
