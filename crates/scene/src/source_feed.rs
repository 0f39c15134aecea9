//! A driven character's live source as the step polls it: on the character's own clock
//! (shifted by its `TimeOffset`), every delivery kept as delivered (takes record it), each
//! sample checked by the source health before it may drive the targets.

use kdcap_mocap::{LiveSource, Sample, SampleBuffer};

use crate::SampleRejections;
use crate::source_health::{Refusal, SourceHealth};

/// What one poll gave.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Polled {
    /// Samples that passed the checks and were handed on.
    pub(crate) accepted: usize,
    /// Whether a refused sample held a non-finite value.
    pub(crate) non_finite: bool,
}

/// A character's source, its latest poll and its health.
pub(crate) struct SourceFeed {
    source: Box<dyn LiveSource>,
    /// Every sample the latest poll delivered.
    samples: SampleBuffer,
    last_poll_s: f64,
    health: SourceHealth,
    /// The source's delay, seconds (a `TimeOffset` command): it is polled at `now − offset`
    /// and its samples are read `offset` later.
    time_offset_s: f64,
}

impl SourceFeed {
    /// Feeds from `source`, whose poll at time 0 delivered `initial_poll`, the first sample
    /// of which was captured at `first_capture_s`.
    pub(crate) fn new(
        source: Box<dyn LiveSource>,
        initial_poll: SampleBuffer,
        first_capture_s: f64,
    ) -> Self {
        Self {
            source,
            samples: initial_poll,
            last_poll_s: 0.0,
            health: SourceHealth::new(first_capture_s),
            time_offset_s: 0.0,
        }
    }

    /// Polls the source for the simulation time `now_s` and hands every sample that passes
    /// the checks to `take` with its capture time on the simulation clock.
    pub(crate) fn poll(&mut self, now_s: f64, mut take: impl FnMut(&Sample, f64)) -> Polled {
        self.samples.clear();
        // The source is polled (and recorded) on its own, shifted clock.
        let offset = self.time_offset_s;
        self.last_poll_s = crate::root_modifiers::shifted_time(now_s, offset);
        self.source.poll(self.last_poll_s, &mut self.samples);
        let joints = self.source.skeleton().joint_count();
        let mut polled = Polled {
            accepted: 0,
            non_finite: false,
        };
        for sample in &self.samples {
            if let Err(why) = self.health.accept(sample, joints) {
                // A non-unit rotation is refused but is no non-finite value.
                polled.non_finite |= why != Refusal::NonUnitQuaternion;
                continue;
            }
            polled.accepted += 1;
            take(sample, sample.capture_time_s + offset);
        }
        self.health.note_poll(now_s, polled.accepted);
        polled
    }

    /// Sets the source's delay, seconds.
    pub(crate) fn set_time_offset(&mut self, offset_s: f64) {
        self.time_offset_s = offset_s;
    }

    /// The live source.
    pub(crate) fn source(&self) -> &dyn LiveSource {
        self.source.as_ref()
    }

    /// Puts `source` in place of the live source and returns the old one.
    pub(crate) fn replace(&mut self, source: Box<dyn LiveSource>) -> Box<dyn LiveSource> {
        std::mem::replace(&mut self.source, source)
    }

    /// The latest poll's time on the source's clock and everything it delivered.
    pub(crate) fn last_poll(&self) -> (f64, &[Sample]) {
        (self.last_poll_s, &self.samples)
    }

    /// Whether the source is stale, and for how long (see [`SourceHealth`]).
    pub(crate) fn health(&self) -> &SourceHealth {
        &self.health
    }

    /// Samples rejected so far, per reason (the source's own and the health check's).
    pub(crate) fn rejections(&self) -> SampleRejections {
        self.health.rejections(self.source.as_ref())
    }
}
