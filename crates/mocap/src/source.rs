//! The live-source contract: anything that yields timestamped poses (clip playback, the stand-in
//! performer, UDP and VMC receivers, remote actors).

use serde::Serialize;

use crate::{Pose, Skeleton};

/// One pose from a live source, as captured.
#[derive(Debug, PartialEq)]
pub struct Sample {
    /// Monotonic sequence number assigned by the sender (or the source), starting anywhere.
    pub sequence: u64,
    /// Capture time in seconds on the source's clock (wall clock for live sources, the driving
    /// clock for deterministic playback).
    pub capture_time_s: f64,
    /// The pose, on [`LiveSource::skeleton`], in skeleton units.
    pub pose: Pose,
}

impl Clone for Sample {
    fn clone(&self) -> Self {
        Self {
            sequence: self.sequence,
            capture_time_s: self.capture_time_s,
            pose: self.pose.clone(),
        }
    }

    /// Copies `source` into this sample's own pose vectors.
    fn clone_from(&mut self, source: &Self) {
        self.sequence = source.sequence;
        self.capture_time_s = source.capture_time_s;
        self.pose.clone_from(&source.pose);
    }
}

impl Sample {
    /// A sample with an empty pose, to be filled in place.
    fn empty() -> Self {
        Self {
            sequence: 0,
            capture_time_s: 0.0,
            pose: Pose {
                translations: Vec::new(),
                rotations: Vec::new(),
            },
        }
    }
}

/// The samples polls deliver, in order: a list that keeps the storage of every sample it ever
/// held (their poses' vectors included) when it is cleared or truncated, so that sources fill
/// reused samples in place and steady-state polling allocates nothing.
///
/// ```
/// use kdcap_mocap::{Pose, Sample, SampleBuffer, Skeleton};
///
/// let skeleton = Skeleton { joints: Vec::new() };
/// let mut samples = SampleBuffer::new();
/// samples.push_with(|sample| {
///     sample.sequence = 7;
///     sample.capture_time_s = 0.25;
///     sample.pose.clone_from(&Pose::rest(&skeleton));
/// });
/// assert_eq!(samples.len(), 1);
/// samples.clear();
/// assert!(samples.is_empty());
/// ```
#[derive(Debug, Default, Clone)]
pub struct SampleBuffer {
    /// The samples in use (`..len`) and the spare ones kept for reuse (`len..`).
    slots: Vec<Sample>,
    len: usize,
}

impl SampleBuffer {
    /// An empty buffer.
    pub fn new() -> Self {
        Self::default()
    }

    /// Forgets every sample, keeping their storage for the next pushes.
    pub fn clear(&mut self) {
        self.len = 0;
    }

    /// Keeps the first `len` samples (and the storage of the others).
    pub fn truncate(&mut self, len: usize) {
        self.len = self.len.min(len);
    }

    /// Appends a sample that `fill` writes in place. The sample it gets is a reused one, still
    /// holding old values, or a new one with an empty pose: `fill` must set every field (pose
    /// vectors through `clear`/`extend`/`clone_from`, which reuse their capacity).
    pub fn push_with(&mut self, fill: impl FnOnce(&mut Sample)) {
        if self.len == self.slots.len() {
            self.slots.push(Sample::empty());
        }
        fill(&mut self.slots[self.len]);
        self.len += 1;
    }

    /// Appends a copy of `sample`, into a reused sample's storage where there is one.
    pub fn push_copy(&mut self, sample: &Sample) {
        self.push_with(|slot| slot.clone_from(sample));
    }

    /// Appends `sample` itself (for sources that build owned samples).
    pub fn push(&mut self, sample: Sample) {
        if self.len == self.slots.len() {
            self.slots.push(sample);
        } else {
            self.slots[self.len] = sample;
        }
        self.len += 1;
    }
}

impl std::ops::Deref for SampleBuffer {
    type Target = [Sample];

    fn deref(&self) -> &[Sample] {
        &self.slots[..self.len]
    }
}

impl std::ops::DerefMut for SampleBuffer {
    fn deref_mut(&mut self) -> &mut [Sample] {
        &mut self.slots[..self.len]
    }
}

/// Equal when they hold the same samples (spare storage aside).
impl PartialEq for SampleBuffer {
    fn eq(&self, other: &Self) -> bool {
        self[..] == other[..]
    }
}

impl<'a> IntoIterator for &'a SampleBuffer {
    type Item = &'a Sample;
    type IntoIter = std::slice::Iter<'a, Sample>;

    fn into_iter(self) -> Self::IntoIter {
        self.iter()
    }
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
    /// Datagrams from a sender not on the receiver's allow-list, dropped unread (not counted
    /// in `received`; see [`AllowedSenders`](crate::AllowedSenders)).
    pub foreign_sender: u64,
}

/// A stream of [`Sample`]s on one skeleton.
///
/// Sources are polled: `poll` appends every sample that has become available by `now_s` and
/// returns at once, filling the buffer's reused samples in place where it can
/// ([`SampleBuffer::push_with`]) so that polling does not allocate once warm. Playback-style sources compute samples from `now_s` itself, so a headless
/// run that drives them with simulation time is deterministic; network sources drain their
/// sockets and use `now_s` as the receive time. Wall-clock sources use
/// [`monotonic_now_s`](crate::monotonic_now_s) as their clock, so callers poll them with it.
pub trait LiveSource: Send {
    /// A short human-readable name for status displays and reports (`"default.ron"`, `"udp:9763"`).
    fn name(&self) -> &str;

    /// The skeleton every sample is on.
    fn skeleton(&self) -> &Skeleton;

    /// Appends the samples available by `now_s` (seconds on the source's clock) to `out`.
    fn poll(&mut self, now_s: f64, out: &mut SampleBuffer);

    /// What the source dropped before building samples; zero for sources that cannot fail.
    fn source_counters(&self) -> SourceCounters {
        SourceCounters::default()
    }

    /// What conditioning judged, for a [`Conditioned`](crate::Conditioned) source (wrappers
    /// pass it on); `None` for sources that are not conditioned.
    fn condition_counters(&self) -> Option<crate::ConditionCounters> {
        None
    }

    /// Loop seams the source bridged itself so far (a looping clip's passes after the
    /// first, see [`crate::loop_seam`]); wrappers pass it on.
    fn loop_seams(&self) -> u64 {
        0
    }
}
