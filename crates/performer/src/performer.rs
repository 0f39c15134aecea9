//! The stand-in performer as a live source.

use kdcap_mocap::{LiveSource, Pose, Sample, SampleBuffer, Skeleton};

use crate::Performance;

/// The default rate the performer emits samples at, Hz.
pub const DEFAULT_RATE_HZ: f64 = 120.0;

/// The most a single poll catches up, seconds: a source polled after a long pause skips ahead
/// (as a live device would) instead of flooding the caller.
const MAX_CATCH_UP_S: f64 = 1.0;

/// A [`LiveSource`] that performs a [`Performance`], looping: frame `k` is the pose at
/// `k / rate` seconds (modulo the duration), captured at that time, with sequence number `k`.
#[derive(Debug, Clone)]
pub struct Performer {
    name: String,
    performance: Performance,
    rate_hz: f64,
    next_frame: u64,
}

impl Performer {
    /// A performer named `name` (shown in status displays) at `rate_hz` samples per second.
    pub fn new(name: impl Into<String>, performance: Performance, rate_hz: f64) -> Self {
        Self {
            name: name.into(),
            performance,
            rate_hz: if rate_hz.is_finite() && rate_hz > 0.0 {
                rate_hz
            } else {
                DEFAULT_RATE_HZ
            },
            next_frame: 0,
        }
    }

    /// The performance being performed.
    pub fn performance(&self) -> &Performance {
        &self.performance
    }

    /// Samples per second.
    pub fn rate_hz(&self) -> f64 {
        self.rate_hz
    }

    /// The sample for frame `k`.
    pub fn sample(&self, frame: u64) -> Sample {
        let mut sample = Sample {
            sequence: frame,
            capture_time_s: 0.0,
            pose: Pose::rest(self.skeleton()),
        };
        self.sample_into(frame, &mut sample);
        sample
    }

    /// The sample for frame `k`, written into `sample`'s storage.
    fn sample_into(&self, frame: u64, sample: &mut Sample) {
        let time = frame as f64 / self.rate_hz;
        let duration = self.performance.duration_s();
        let t = if duration > 0.0 {
            time.rem_euclid(duration)
        } else {
            0.0
        };
        sample.sequence = frame;
        sample.capture_time_s = time;
        self.performance.pose_into(t, &mut sample.pose);
    }
}

impl LiveSource for Performer {
    fn name(&self) -> &str {
        &self.name
    }

    fn skeleton(&self) -> &Skeleton {
        self.performance.skeleton()
    }

    fn poll(&mut self, now_s: f64, out: &mut SampleBuffer) {
        if !now_s.is_finite() || now_s < 0.0 {
            return;
        }
        let last = (now_s * self.rate_hz + 1.0e-9).floor() as u64;
        let earliest = ((now_s - MAX_CATCH_UP_S).max(0.0) * self.rate_hz).ceil() as u64;
        self.next_frame = self.next_frame.max(earliest);
        while self.next_frame <= last {
            out.push_with(|sample| self.sample_into(self.next_frame, sample));
            self.next_frame += 1;
        }
    }
}
