//! The measurement code shared by `kdcap bench` and the criterion benchmarks of the
//! `kdcap-benches` workspace member, so both time exactly the same work.
//!
//! Layer: above kdcap-scene (it builds scene worlds) and below the application; it must not
//! depend on rendering, UI or the application crate.
//!
//! Main types: [`StandingCharacter`] (one character standing at rest targets: the KD
//! controller and the physics step alone), [`SceneFixture`] (the default scene with any number
//! of characters driven by their performance: the full step and the 120 Hz mocap frame),
//! [`run`] and its [`BenchReport`] (the figures of `kdcap bench`, with stable JSON names).
//!
//! ```
//! let mut standing = kdcap_bench::StandingCharacter::new(0.0).unwrap();
//! let outcome = standing.controller_step();
//! assert_eq!(outcome.non_finite_outputs, 0);
//! standing.physics_step();
//! ```

mod fixtures;
mod machine;
mod report;

pub use fixtures::{SceneFixture, StandingCharacter, substeps_per_frame};
pub use machine::Machine;
pub use report::{BenchError, BenchOptions, BenchReport, ScalingPoint, run};

/// The mocap frame rate the real-time capacity is judged at, Hz.
pub const MOCAP_RATE_HZ: f64 = 120.0;
