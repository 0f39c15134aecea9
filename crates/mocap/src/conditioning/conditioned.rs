//! Any live source, conditioned.

use crate::conditioning::{ConditionCounters, Conditioner, ConditioningConfig};
use crate::{LiveSource, Sample, SampleBuffer, Skeleton, SourceCounters};

/// A [`LiveSource`] whose samples pass through a [`Conditioner`]: as a `LiveSource` it yields
/// only accepted, filtered samples; [`Conditioned::poll_latest`] gives the newest good sample,
/// held while nothing better arrives, without allocating.
#[derive(Debug)]
pub struct Conditioned<S> {
    source: S,
    conditioner: Conditioner,
    raw: SampleBuffer,
}

impl<S: LiveSource> Conditioned<S> {
    /// Wraps `source`.
    pub fn new(source: S, config: ConditioningConfig) -> Self {
        let joints = source.skeleton().joint_count();
        Self {
            source,
            conditioner: Conditioner::new(joints, config),
            raw: SampleBuffer::new(),
        }
    }

    /// Drains the source at `now_s` and returns the newest good sample — the held one if this
    /// poll brought nothing acceptable, `None` before the first.
    pub fn poll_latest(&mut self, now_s: f64) -> Option<&Sample> {
        self.drain(now_s, None);
        self.conditioner.latest()
    }

    /// The newest good sample, without polling.
    pub fn latest(&self) -> Option<&Sample> {
        self.conditioner.latest()
    }

    /// All counters, the source's included.
    pub fn counters(&self) -> ConditionCounters {
        self.conditioner
            .counters()
            .with_source(self.source.source_counters())
    }

    /// The wrapped source.
    pub fn source(&self) -> &S {
        &self.source
    }

    /// The wrapped source, mutably (e.g. to seek a playback).
    pub fn source_mut(&mut self) -> &mut S {
        &mut self.source
    }

    /// Polls the source and conditions what it gave, appending accepted samples to `out`.
    fn drain(&mut self, now_s: f64, mut out: Option<&mut SampleBuffer>) {
        self.raw.clear();
        self.source.poll(now_s, &mut self.raw);
        let mut accepted_any = false;
        for sample in &self.raw {
            if let Ok(good) = self.conditioner.offer(sample, now_s) {
                accepted_any = true;
                if let Some(out) = out.as_deref_mut() {
                    out.push_copy(good);
                }
            }
        }
        if !accepted_any {
            self.conditioner.note_empty_poll();
        }
    }
}

impl<S: LiveSource> LiveSource for Conditioned<S> {
    fn name(&self) -> &str {
        self.source.name()
    }

    fn skeleton(&self) -> &Skeleton {
        self.source.skeleton()
    }

    fn poll(&mut self, now_s: f64, out: &mut SampleBuffer) {
        self.drain(now_s, Some(out));
    }

    fn source_counters(&self) -> SourceCounters {
        self.source.source_counters()
    }

    fn condition_counters(&self) -> Option<ConditionCounters> {
        Some(self.counters())
    }

    fn loop_seams(&self) -> u64 {
        self.source.loop_seams()
    }
}
