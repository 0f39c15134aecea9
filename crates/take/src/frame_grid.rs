//! When a character's BVH gets its frames: on a fixed grid of the simulation clock, frame `k`
//! being the state after the first step that ends at or after `k × T − dt/2`, so the BVH's time
//! is the simulation's even where the source pauses, drops out or starts late.
//!
//! `T` is the source's frame interval, read off its first two good samples with different
//! sequence numbers (capture-time difference ÷ sequence difference); until it is known, the
//! states wait in a backlog and go out on the grid once it is. A source that gives no such pair
//! within [`FRAME_TIME_WAIT_S`] gets [`FALLBACK_FRAME_TIME_S`].

use kdcap_mocap::{Pose, Sample};
use kdcap_physics::SegmentPoses;

/// How long the grid waits for two samples to tell the source's rate, simulated seconds.
pub const FRAME_TIME_WAIT_S: f64 = 1.0;
/// The frame time of a source that did not tell its rate in time (120 Hz), seconds.
pub const FALLBACK_FRAME_TIME_S: f64 = 1.0 / 120.0;

/// A state waiting for the frame time.
#[derive(Debug, Clone)]
struct Waiting {
    time_s: f64,
    bodies: SegmentPoses,
    input: Pose,
}

/// The frame grid of one character.
#[derive(Debug, Clone)]
pub(crate) struct FrameGrid {
    frame_time_s: Option<f64>,
    first_sample: Option<(u64, f64)>,
    next_frame: u64,
    half_step_s: f64,
    backlog: Vec<Waiting>,
}

impl FrameGrid {
    /// A grid for a world stepping `dt_s`.
    pub(crate) fn new(dt_s: f64) -> Self {
        Self {
            frame_time_s: None,
            first_sample: None,
            next_frame: 0,
            half_step_s: 0.5 * dt_s,
            backlog: Vec::new(),
        }
    }

    /// The frame time, once known.
    pub(crate) fn frame_time_s(&self) -> Option<f64> {
        self.frame_time_s
    }

    /// Learns the source's rate from a good sample.
    pub(crate) fn note_sample(&mut self, sample: &Sample) {
        if self.frame_time_s.is_some() {
            return;
        }
        let here = (sample.sequence, sample.capture_time_s);
        match self.first_sample {
            None => self.first_sample = Some(here),
            Some((seq, capture)) if sample.sequence > seq => {
                let t = (sample.capture_time_s - capture) / (sample.sequence - seq) as f64;
                if t.is_finite() && t > 0.0 {
                    self.frame_time_s = Some(t);
                }
            }
            Some(_) => {}
        }
    }

    /// Whether the state at `time_s` is needed (a frame is due, or the grid is still waiting).
    pub(crate) fn wants(&self, time_s: f64) -> bool {
        self.frame_time_s
            .is_none_or(|t| self.next_frame as f64 * t - self.half_step_s <= time_s)
    }

    /// Offers the state at `time_s`: `emit` gets every frame due (none while the frame time is
    /// unknown and `time_s` is before [`FRAME_TIME_WAIT_S`]); returns how many it got.
    pub(crate) fn offer(
        &mut self,
        time_s: f64,
        bodies: &SegmentPoses,
        input: &Pose,
        emit: &mut dyn FnMut(&SegmentPoses, &Pose),
    ) -> u64 {
        if self.frame_time_s.is_none() && time_s < FRAME_TIME_WAIT_S {
            self.backlog.push(Waiting {
                time_s,
                bodies: bodies.clone(),
                input: input.clone(),
            });
            return 0;
        }
        let mut emitted = self.drain(emit);
        emitted += self.emit_due(time_s, bodies, input, emit);
        emitted
    }

    /// At the end of a take: the frame time is settled and the backlog goes out.
    pub(crate) fn close(&mut self, emit: &mut dyn FnMut(&SegmentPoses, &Pose)) -> u64 {
        self.drain(emit)
    }

    fn drain(&mut self, emit: &mut dyn FnMut(&SegmentPoses, &Pose)) -> u64 {
        self.frame_time_s.get_or_insert(FALLBACK_FRAME_TIME_S);
        let backlog = std::mem::take(&mut self.backlog);
        backlog
            .iter()
            .map(|w| self.emit_due(w.time_s, &w.bodies, &w.input, emit))
            .sum()
    }

    fn emit_due(
        &mut self,
        time_s: f64,
        bodies: &SegmentPoses,
        input: &Pose,
        emit: &mut dyn FnMut(&SegmentPoses, &Pose),
    ) -> u64 {
        let frame_time = self.frame_time_s.unwrap_or(FALLBACK_FRAME_TIME_S);
        let mut emitted = 0;
        while self.next_frame as f64 * frame_time - self.half_step_s <= time_s {
            emit(bodies, input);
            self.next_frame += 1;
            emitted += 1;
        }
        emitted
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(sequence: u64, capture_time_s: f64) -> Sample {
        Sample {
            sequence,
            capture_time_s,
            pose: Pose {
                translations: vec![],
                rotations: vec![],
            },
        }
    }

    /// Runs `steps` steps of `dt`, a sample every `every` steps from `start` (sequence = its
    /// 120 Hz frame number); returns, for every frame, the step whose state it shows.
    fn frames(dt: f64, steps: u64, every: u64, start: u64) -> (Vec<u64>, Option<f64>) {
        let mut grid = FrameGrid::new(dt);
        let mut out = Vec::new();
        let pose = sample(0, 0.0).pose;
        for step in 0..=steps {
            let t = step as f64 * dt;
            if step == 0 || (step >= start && step % every == 0) {
                grid.note_sample(&sample((t * 120.0).round() as u64, t));
            }
            if grid.wants(t) {
                // The state names its step.
                let state = SegmentPoses {
                    origins_m: vec![glam::Vec3::X * step as f32],
                    rotations: vec![],
                };
                grid.offer(t, &state, &pose, &mut |b, _| {
                    out.push(b.origins_m[0].x as u64);
                });
            }
        }
        grid.close(&mut |b, _| out.push(b.origins_m[0].x as u64));
        (out, grid.frame_time_s())
    }

    /// One second at 120 Hz: 121 frames, frame k from step 4k (480 Hz steps).
    fn assert_a_second_at_120_hz(frames: &[u64], frame_time_s: Option<f64>) {
        assert_eq!(frame_time_s, Some(1.0 / 120.0));
        assert_eq!(frames.len(), 121);
        assert!(
            frames.iter().enumerate().all(|(k, s)| *s == 4 * k as u64),
            "{frames:?}"
        );
    }

    #[test]
    fn frames_follow_the_clock_at_the_sources_rate() {
        // 120 Hz samples, 480 Hz steps: a frame every fourth step, frame 0 at step 0.
        let (f, t) = frames(1.0 / 480.0, 480, 4, 0);
        assert_a_second_at_120_hz(&f, t);
    }

    #[test]
    fn a_late_source_still_gets_frames_for_the_time_it_was_silent() {
        // Only the time-0 sample, then silence until step 300 (0.625 s).
        let (f, t) = frames(1.0 / 480.0, 480, 4, 300);
        // The backlog went out on the grid: frame k from step 4k.
        assert_a_second_at_120_hz(&f, t);
        // A source that never tells its rate: the fallback, after the wait.
        let (f, t) = frames(1.0 / 480.0, 960, 1_000_000, 2000);
        assert_eq!(t, Some(FALLBACK_FRAME_TIME_S));
        assert_eq!(f.len(), 241);
    }
}
