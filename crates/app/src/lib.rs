//! kdcap's application layer: the simulation thread that runs a scene in real time, the
//! operator panel and the actor projection (egui/eframe on wgpu).
//!
//! Layer: top — it may depend on every kdcap crate; nothing depends on it. The binary's
//! command-line code lives in `main.rs`/`commands/`; this library holds what the GUI tests
//! build without a window.
//!
//! Main types: [`sim::SimHandle`] (the simulation thread, its snapshots and commands),
//! [`ui::panel::OperatorPanel`] (the panel), `ui::app::KdcapApp` (the eframe app).
//!
//! ```
//! use kdcap::sim::Pacer;
//! let mut pacer = Pacer::new(1.0 / 480.0, 8, 0.0);
//! assert_eq!(pacer.due(0.5 / 480.0), 0);
//! ```

pub mod sim;
pub mod ui;
