//! The live plots' data: a few figures of the first character and the step times, on a
//! grid of simulated time.

use std::collections::VecDeque;
use std::sync::{Arc, Mutex};

use super::snapshot::Snapshot;

/// Seconds of history kept.
const HISTORY_S: f64 = 10.0;

/// Simulated seconds between two points of a series.
pub const SAMPLE_S: f64 = 1.0 / 60.0;

/// Time series on a grid of simulated time, recorded by the simulation thread from the
/// snapshots it publishes (every [`SAMPLE_S`] of simulated time, whatever the UI's frame
/// rate), read by the panel's plots.
#[derive(Debug, Clone, Default)]
pub struct PlotHistory {
    /// RMS tracking error, mm.
    pub tracking_mm: VecDeque<[f64; 2]>,
    /// Balance margin, mm.
    pub margin_mm: VecDeque<[f64; 2]>,
    /// Total contact force, N.
    pub contact_n: VecDeque<[f64; 2]>,
    /// Physics step time, µs.
    pub physics_us: VecDeque<[f64; 2]>,
    /// Controller step time, µs.
    pub controller_us: VecDeque<[f64; 2]>,
    last_time_s: Option<f64>,
}

/// The history shared between the simulation thread (writer) and the panel (reader).
pub type SharedPlots = Arc<Mutex<PlotHistory>>;

impl PlotHistory {
    /// Adds the snapshot's figures when [`SAMPLE_S`] of simulated time has passed since the
    /// last point (time going back — a restarted scene — clears the history).
    pub fn record(&mut self, snap: &Snapshot) {
        let t = snap.sim_time_s;
        if let Some(last) = self.last_time_s {
            if t < last {
                *self = Self::default();
            } else if t < last + SAMPLE_S - 1e-9 {
                return;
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

    #[test]
    fn points_lie_on_a_grid_of_simulated_time() {
        let mut h = PlotHistory::default();
        let mut snap = Snapshot {
            characters: vec![CharacterView::default()],
            ..Snapshot::default()
        };
        // A step of 1/480 s published every step: one point per 1/60 s, not per publish.
        for i in 0..480 {
            snap.sim_time_s = f64::from(i) / 480.0;
            h.record(&snap);
        }
        assert_eq!(h.len(), 60);
    }
}
