//! Live plots: tracking error, balance margin, contact force and step times over the last
//! seconds of simulated time (the first character's).

use std::collections::VecDeque;

use egui::Ui;
use egui_plot::{Legend, Line, Plot, PlotPoints};

use crate::sim::Snapshot;

/// Seconds of history kept.
const HISTORY_S: f64 = 10.0;

/// Time series sampled from the snapshots the UI sees (one point per frame).
#[derive(Debug, Clone, Default)]
pub struct PlotHistory {
    tracking_mm: VecDeque<[f64; 2]>,
    margin_mm: VecDeque<[f64; 2]>,
    contact_n: VecDeque<[f64; 2]>,
    physics_us: VecDeque<[f64; 2]>,
    controller_us: VecDeque<[f64; 2]>,
    last_time_s: Option<f64>,
}

impl PlotHistory {
    /// Adds the snapshot's figures (once per simulated instant; time going back clears).
    pub fn record(&mut self, snap: &Snapshot) {
        let t = snap.sim_time_s;
        if let Some(last) = self.last_time_s {
            if t == last {
                return;
            }
            if t < last {
                *self = Self::default();
            }
        }
        self.last_time_s = Some(t);
        if let Some(c) = snap.characters.first() {
            push(
                &mut self.tracking_mm,
                t,
                f64::from(c.tracking_error_m) * 1000.0,
            );
            // No support: no margin (a gap in the line, not a zero).
            if let Some(m) = c.balance_margin_m {
                push(&mut self.margin_mm, t, f64::from(m) * 1000.0);
            }
            let total: f32 = c.contacts.iter().map(|p| p.force.length()).sum();
            push(&mut self.contact_n, t, f64::from(total));
        }
        push(&mut self.physics_us, t, snap.stats.physics_us);
        push(&mut self.controller_us, t, snap.stats.controller_us);
    }

    /// Points in the tracking-error series.
    pub fn len(&self) -> usize {
        self.tracking_mm.len()
    }

    /// Whether nothing was recorded yet.
    pub fn is_empty(&self) -> bool {
        self.tracking_mm.is_empty()
    }

    /// Draws the plots.
    pub fn show(&self, ui: &mut Ui) {
        ui.label("Tracking error (RMS, mm)");
        Plot::new("tracking error")
            .height(90.0)
            .allow_scroll(false)
            .show(ui, |plot| {
                plot.line(Line::new("tracking", series(&self.tracking_mm)));
            });
        ui.label("Step times (µs)");
        Plot::new("step times")
            .height(90.0)
            .allow_scroll(false)
            .legend(Legend::default())
            .show(ui, |plot| {
                plot.line(Line::new("physics", series(&self.physics_us)));
                plot.line(Line::new("controller", series(&self.controller_us)));
            });
        ui.label("Balance margin (mm; negative: COM outside the support)");
        Plot::new("balance margin")
            .height(90.0)
            .allow_scroll(false)
            .show(ui, |plot| {
                plot.line(Line::new("margin", series(&self.margin_mm)));
            });
        ui.label("Contact force, all contacts (N)");
        Plot::new("contact force")
            .height(90.0)
            .allow_scroll(false)
            .show(ui, |plot| {
                plot.line(Line::new("contact force", series(&self.contact_n)));
            });
    }
}

fn push(series: &mut VecDeque<[f64; 2]>, t: f64, value: f64) {
    if !value.is_finite() {
        return;
    }
    series.push_back([t, value]);
    while series.front().is_some_and(|p| p[0] < t - HISTORY_S) {
        series.pop_front();
    }
}

fn series(points: &VecDeque<[f64; 2]>) -> PlotPoints<'static> {
    points.iter().copied().collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::CharacterView;

    #[test]
    fn keeps_ten_seconds_and_resets_when_time_goes_back() {
        let mut h = PlotHistory::default();
        let mut snap = Snapshot {
            characters: vec![CharacterView::default()],
            ..Snapshot::default()
        };
        for i in 0..200 {
            snap.sim_time_s = f64::from(i) * 0.25;
            h.record(&snap);
            h.record(&snap);
        }
        assert_eq!(h.len(), 41, "49.75 s back to 39.75 s in steps of 0.25 s");
        assert!(h.margin_mm.is_empty(), "no support, no margin");
        assert_eq!(h.contact_n.len(), 41);
        snap.sim_time_s = 0.0;
        h.record(&snap);
        assert_eq!(h.len(), 1);
    }
}
