//! The status block: rates, timings, latency, rejected samples.

use egui::Ui;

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
    if s.rejected.is_empty() {
        ui.label("rejected samples: none");
    } else {
        ui.label("rejected samples:");
        for (reason, count) in &s.rejected {
            ui.label(format!("  {reason}: {count}"));
        }
    }
}
