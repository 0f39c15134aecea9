//! The live-source contract: anything that yields timestamped poses (clip playback, the stand-in
//! performer, UDP and VMC receivers, remote actors).

use serde::Serialize;

use crate::{Pose, Skeleton};

/// One pose from a live source, as captured.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// Monotonic sequence number assigned by the sender (or the source), starting anywhere.
    pub sequence: u64,
    /// Capture time in seconds on the source's clock (wall clock for live sources, the driving
    /// clock for deterministic playback).
    pub capture_time_s: f64,
    /// The pose, on [`LiveSource::skeleton`], in skeleton units.
    pub pose: Pose,
}

/// What a source dropped before it could even build a [`Sample`] (network sources count
/// undecodable datagrams here). Cumulative since the source was made.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct SourceCounters {
    /// Datagrams (or OSC packets) received, good or bad.
    pub received: u64,
    /// Datagrams or messages that could not be decoded (bad magic, truncated, garbage…).
    pub malformed: u64,
    /// Well-formed data for another skeleton (skeleton id or joint count differ).
    pub wrong_skeleton: u64,
}

/// A stream of [`Sample`]s on one skeleton.
///
/// Sources are polled: `poll` appends every sample that has become available by `now_s` and
/// returns at once. Playback-style sources compute samples from `now_s` itself, so a headless
/// run that drives them with simulation time is deterministic; network sources drain their
/// sockets and use `now_s` as the receive time. Wall-clock sources use
/// [`monotonic_now_s`](crate::monotonic_now_s) as their clock, so callers poll them with it.
pub trait LiveSource: Send {
    /// A short human-readable name for status displays and reports (`"default.ron"`, `"udp:9763"`).
    fn name(&self) -> &str;

    /// The skeleton every sample is on.
    fn skeleton(&self) -> &Skeleton;

    /// Appends the samples available by `now_s` (seconds on the source's clock) to `out`.
    fn poll(&mut self, now_s: f64, out: &mut Vec<Sample>);

    /// What the source dropped before building samples; zero for sources that cannot fail.
    fn source_counters(&self) -> SourceCounters {
        SourceCounters::default()
    }

    /// What conditioning judged, for a [`Conditioned`](crate::Conditioned) source (wrappers
    /// pass it on); `None` for sources that are not conditioned.
    fn condition_counters(&self) -> Option<crate::ConditionCounters> {
        None
    }
}
