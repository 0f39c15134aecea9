//! Live plots: tracking error, balance margin, contact force and step times over the last
//! seconds of simulated time (the first character's), drawn from the simulation thread's
//! [`crate::sim::PlotHistory`], with labelled axes.

use std::collections::VecDeque;
use std::sync::PoisonError;

use egui::Ui;
use egui_plot::{Legend, Line, Plot, PlotPoints};

use crate::sim::SharedPlots;

/// Draws the plots of `history`.
pub fn show(ui: &mut Ui, history: &SharedPlots) {
    let h = history.lock().unwrap_or_else(PoisonError::into_inner);
    let plot = |id: &str, y_label: &str| {
        Plot::new(id.to_owned())
            .height(110.0)
            .allow_scroll(false)
            .x_axis_label("simulated time (s)")
            .y_axis_label(y_label.to_owned())
    };
    ui.label("Tracking error (RMS)");
    plot("tracking error", "mm").show(ui, |plot| {
        plot.line(Line::new("tracking", series(&h.tracking_mm)));
    });
    ui.label("Step times");
    plot("step times", "µs")
        .legend(Legend::default())
        .show(ui, |plot| {
            plot.line(Line::new("physics", series(&h.physics_us)));
            plot.line(Line::new("controller", series(&h.controller_us)));
        });
    ui.label("Balance margin (negative: COM outside the support)");
    plot("balance margin", "mm").show(ui, |plot| {
        plot.line(Line::new("margin", series(&h.margin_mm)));
    });
    ui.label("Contact force, all contacts");
    plot("contact force", "N").show(ui, |plot| {
        plot.line(Line::new("contact force", series(&h.contact_n)));
    });
}

fn series(points: &VecDeque<[f64; 2]>) -> PlotPoints<'static> {
    points.iter().copied().collect()
}
