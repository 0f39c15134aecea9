//! Conditioning of live samples: the paper's "time stamps all packets … ensures data is fresh,
//! checks and throws out poor samples, and filters the data".
//!
//! A [`Conditioner`] judges each sample in order — wrong joint set, NaN/inf, non-unit
//! quaternion, duplicate or out-of-order sequence, stale capture time, implausible angular
//! speed — counts every rejection by reason in [`ConditionCounters`], and runs a One Euro
//! filter ([`OneEuroRotation`], [`OneEuroFilter`]) over the rotations and the root translation
//! of the samples it accepts. It holds the last good sample for when nothing new arrives.
//! [`Conditioned`] wraps any [`LiveSource`](crate::LiveSource) with one.

mod conditioned;
mod conditioner;
mod config;
mod one_euro;

pub use conditioned::Conditioned;
pub use conditioner::{Conditioner, RESTART_BEHIND};
pub use config::{AngularSpeedPolicy, ConditionCounters, ConditioningConfig, Rejection};
pub use one_euro::{FilterSignal, OneEuroConfig, OneEuroFilter, OneEuroRotation};
