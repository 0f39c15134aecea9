//! The KD controller of kdcap (Nguyen et al. 2010, §4).
//!
//! Layer 2: it sits on `kdcap-physics` (the character, its state read-out and the servo
//! primitives); it must not depend on scenes, networking, rendering
//! or UI.
//!
//! Every step it turns the performance's targets into two inputs on the same simulated
//! character: Cartesian forces `u_K` on every body (mass-normalised, scaled per segment by
//! [`Multipliers`], the paper's eq. 1) and joint torques `u_D` on every non-root joint (scaled
//! by the outboard inertia, eq. 2). [`Gains`] hold kp/dp/kq/dq ([`GainPreset`] has the paper's
//! table); [`TemporalBlend`] ramps the kinematic forces on and off without a step;
//! [`TrackingMetrics`] measures how closely the character follows; [`stability`] says how far
//! each servo is from diverging or going dead.
//!
//! ```
//! use kdcap_kd::{Gains, GainPreset};
//! let g = Gains::preset("giant")?.with_overrides("dq=20")?;
//! assert_eq!((g.kp, g.dq), (420.0, 20.0));
//! assert_eq!(GainPreset::Default.gains(), Gains::default());
//! # Ok::<(), kdcap_kd::KdError>(())
//! ```

mod blend;
mod controller;
mod error;
mod gains;
mod metrics;
mod modes;
mod multipliers;
mod overrides;
pub mod stability;

pub use blend::{DEFAULT_RAMP_S, Ramp, TemporalBlend};
pub use controller::{KdController, StepOutcome, limb_class};
pub use error::KdError;
pub use gains::{GainPreset, Gains};
pub use metrics::{ErrorStats, TrackingMetrics, angle_between};
pub use modes::{DampingMode, ServoMode};
pub use multipliers::{ClassMultipliers, LimbClass, MultiplierScope, Multipliers};
pub use overrides::{GainOverrides, text_form as gain_text_form};
