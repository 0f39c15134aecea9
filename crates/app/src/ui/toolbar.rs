//! The operator window's toolbar, always visible above the panels: scene, transport, the REC
//! button with the take's name and elapsed time, the simulated time and the timecode.

use egui::{Color32, RichText, Ui};
use kdcap_take::Timecode;

use super::controls;
use crate::sim::{SimCommand, Snapshot};

/// The tally red of REC indicators (toolbar and actor window).
pub const TALLY_RED: Color32 = Color32::from_rgb(220, 30, 30);

/// Frames per second of the timecode shown (the usual video rate of a previs monitor).
pub const TIMECODE_FPS: u32 = 30;

/// The take being recorded, as the tallies show it: its name (the take folder's) and how long
/// it has run (the scene restarts at 0 when a take starts, so that is the simulated time).
pub fn recording(snap: &Snapshot) -> Option<(String, f64)> {
    let dir = snap.take.recording.as_ref()?;
    let name = std::path::Path::new(dir)
        .file_name()
        .map_or_else(|| dir.clone(), |n| n.to_string_lossy().into_owned());
    Some((name, snap.sim_time_s))
}

/// `m:ss.s` for a duration in seconds.
pub fn elapsed_text(seconds: f64) -> String {
    let s = seconds.max(0.0);
    let minutes = (s / 60.0).floor();
    format!("{minutes:.0}:{:04.1}", s - minutes * 60.0)
}

/// Draws the toolbar; `timecode` is the time of day to show (`None` when the clock cannot
/// give one). Returns nothing: the commands go to `out`.
pub fn show(ui: &mut Ui, snap: &Snapshot, timecode: Option<Timecode>, out: &mut Vec<SimCommand>) {
    ui.horizontal(|ui| {
        ui.strong(format!("kdcap — {}", snap.scene));
        ui.separator();
        let playing = snap.transport.iter().any(|t| t.playing);
        let play = if playing { "Pause" } else { "Play" };
        if ui
            .add_enabled(!snap.transport.is_empty(), egui::Button::new(play))
            .on_hover_text("space")
            .clicked()
        {
            controls::play_pause_all(snap, out);
        }
        if ui
            .add_enabled(!snap.transport.is_empty(), egui::Button::new("Restart"))
            .on_hover_text("Backspace")
            .clicked()
        {
            controls::restart_all(snap, out);
        }
        ui.separator();
        if let Some((name, elapsed)) = recording(snap) {
            let stop = egui::Button::new(RichText::new("Stop REC").strong());
            if ui.add(stop).on_hover_text("R").clicked() {
                out.extend(controls::record_toggle(snap));
            }
            egui::Frame::new()
                .fill(TALLY_RED)
                .corner_radius(4.0)
                .inner_margin(egui::Margin::symmetric(6, 2))
                .show(ui, |ui| {
                    tally_dot(ui);
                    ui.label(
                        RichText::new(format!("REC  {name}  {}", elapsed_text(elapsed)))
                            .color(Color32::WHITE)
                            .strong(),
                    );
                });
        } else {
            let button = ui.add_enabled(
                snap.take.available,
                egui::Button::new(RichText::new("REC").color(TALLY_RED).strong()),
            );
            if button.clicked() {
                out.extend(controls::record_toggle(snap));
            }
            if snap.take.available {
                button.on_hover_text("R: record a take (restarts the scene)");
            } else {
                button.on_disabled_hover_text(
                    "this simulation was started without its scene file, so it cannot record takes",
                );
            }
        }
        if let Some(e) = &snap.take.error {
            ui.colored_label(
                ui.visuals().error_fg_color,
                format!("recording stopped: {e}"),
            );
        }
        ui.separator();
        ui.label(RichText::new(format!("t {:.2} s", snap.sim_time_s)).monospace());
        if let Some(tc) = timecode {
            ui.separator();
            ui.label(RichText::new(format!("TC {tc}")).monospace().strong())
                .on_hover_text(format!("time of day (UTC), SMPTE at {} fps", tc.fps()));
        }
    });
}

/// A white dot the height of a line (the tally's lamp; the default fonts have no record glyph).
fn tally_dot(ui: &mut Ui) {
    let size = ui.text_style_height(&egui::TextStyle::Body);
    let (rect, _) = ui.allocate_exact_size(egui::vec2(size, size), egui::Sense::hover());
    ui.painter()
        .circle_filled(rect.center(), size * 0.35, Color32::WHITE);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn elapsed_reads_minutes_and_tenths() {
        assert_eq!(elapsed_text(0.0), "0:00.0");
        assert_eq!(elapsed_text(75.26), "1:15.3");
        assert_eq!(elapsed_text(-3.0), "0:00.0");
    }

    #[test]
    fn the_take_name_is_its_folder() {
        let mut snap = Snapshot::default();
        assert_eq!(recording(&snap), None);
        snap.take.recording = Some("/tmp/takes/default-004".to_owned());
        snap.sim_time_s = 2.5;
        assert_eq!(recording(&snap), Some(("default-004".to_owned(), 2.5)));
    }
}
