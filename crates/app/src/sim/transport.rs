//! Source transport (play, pause, loop, restart, speed, time offset) as a wrapper around a live
//! source, so the world keeps polling it with simulated time.
//!
//! The wrapped source runs on its own clock, which advances by `speed × Δt` of simulated time
//! while playing and stands still while paused (the character holds the last pose). Our sources
//! only move forward (they emit each frame once, and loop their performance), so restart and
//! offset changes seek *forward* to the wanted source time modulo the performance's length,
//! discarding the frames skipped. Samples are re-stamped in simulated time, which is what the
//! world's target velocities and latency figures are read in.

use std::sync::{Arc, Mutex, PoisonError};

use kdcap_mocap::{ConditionCounters, LiveSource, SampleBuffer, Skeleton, SourceCounters};

use super::command::TransportCommand;
use super::snapshot::TransportView;

/// The transport of one source, shared between the wrapper (inside the world) and the
/// simulation thread's command handling (both on the simulation thread).
#[derive(Debug, Clone, PartialEq)]
pub struct TransportState {
    /// Source name.
    pub name: String,
    /// Whether the source clock advances.
    pub playing: bool,
    /// Whether to keep going past the end of the performance (else pause there).
    pub looping: bool,
    /// Source seconds per simulated second.
    pub speed: f64,
    /// The operator's time offset, seconds (source time = played time + offset).
    pub offset_s: f64,
    /// Length of one pass of the performance, seconds (0: unknown, no end).
    pub duration_s: f64,
    /// Played time: source seconds advanced while playing since the last restart.
    played_s: f64,
    /// The wrapped source's own clock (monotonic).
    inner_clock_s: f64,
    /// Simulated time of the last poll.
    last_sim_s: Option<f64>,
    /// A restart or offset change waits for the next poll.
    pending_seek: bool,
    /// Capture time, in simulated time, of the newest sample passed on.
    newest_capture_sim_s: Option<f64>,
}

impl TransportState {
    /// A playing, looping transport at speed 1 for a source of `duration_s`.
    pub fn new(name: &str, duration_s: f64) -> Self {
        Self {
            name: name.to_owned(),
            playing: true,
            looping: true,
            speed: 1.0,
            offset_s: 0.0,
            duration_s: if duration_s.is_finite() && duration_s > 0.0 {
                duration_s
            } else {
                0.0
            },
            played_s: 0.0,
            inner_clock_s: 0.0,
            last_sim_s: None,
            pending_seek: false,
            newest_capture_sim_s: None,
        }
    }

    /// Applies a transport command; the error says why a value was refused.
    pub fn apply(&mut self, command: TransportCommand) -> Result<(), String> {
        match command {
            TransportCommand::Play => self.playing = true,
            TransportCommand::Pause => self.playing = false,
            TransportCommand::SetLooping(on) => self.looping = on,
            TransportCommand::Restart => {
                self.played_s = 0.0;
                self.playing = true;
                self.pending_seek = true;
            }
            TransportCommand::SetSpeed(speed) => {
                if !(speed.is_finite() && speed > 0.0 && speed <= 16.0) {
                    return Err(format!("speed {speed} must be in (0, 16]"));
                }
                self.speed = speed;
            }
            TransportCommand::SetOffset(offset) => {
                if !offset.is_finite() {
                    return Err(format!("time offset {offset} is not finite"));
                }
                self.offset_s = offset;
                self.pending_seek = true;
            }
        }
        Ok(())
    }

    /// The source time the transport asks for now.
    pub fn source_time_s(&self) -> f64 {
        self.played_s + self.offset_s
    }

    /// Capture time (simulated time) of the newest sample passed on.
    pub fn newest_capture_sim_s(&self) -> Option<f64> {
        self.newest_capture_sim_s
    }

    /// The view the panel shows.
    pub fn view(&self) -> TransportView {
        TransportView {
            source: self.name.clone(),
            playing: self.playing,
            looping: self.looping,
            speed: self.speed,
            offset_s: self.offset_s,
            source_time_s: self.source_time_s(),
        }
    }

    /// Advances the clocks to simulated time `sim_s`; returns the inner clock to poll at and
    /// whether that is a seek (frames before it are to be discarded).
    fn advance(&mut self, sim_s: f64) -> (f64, bool) {
        let dt = self.last_sim_s.map_or(0.0, |last| (sim_s - last).max(0.0));
        self.last_sim_s = Some(sim_s);
        let before = self.source_time_s();
        if self.playing {
            self.played_s += dt * self.speed;
            if !self.looping && self.duration_s > 0.0 && self.source_time_s() >= self.duration_s {
                self.played_s = self.duration_s - self.offset_s;
                self.playing = false;
            }
        }
        let wanted = self.source_time_s();
        if !self.pending_seek {
            self.inner_clock_s += (wanted - before).max(0.0);
            return (self.inner_clock_s, false);
        }
        self.pending_seek = false;
        let now = self.inner_clock_s;
        let target = if self.duration_s > 0.0 {
            // The first inner time ≥ now that shows the same moment of the loop as `wanted`.
            let candidate =
                now - now.rem_euclid(self.duration_s) + wanted.rem_euclid(self.duration_s);
            if candidate + 1e-9 < now {
                candidate + self.duration_s
            } else {
                candidate
            }
        } else {
            now.max(wanted)
        };
        self.inner_clock_s = target;
        (target, true)
    }
}

/// A live source behind a transport.
pub struct TransportSource {
    inner: Box<dyn LiveSource>,
    state: Arc<Mutex<TransportState>>,
}

impl TransportSource {
    /// Wraps `inner`, driven by `state`.
    pub fn new(inner: Box<dyn LiveSource>, state: Arc<Mutex<TransportState>>) -> Self {
        Self { inner, state }
    }
}

impl LiveSource for TransportSource {
    fn name(&self) -> &str {
        self.inner.name()
    }

    fn skeleton(&self) -> &Skeleton {
        self.inner.skeleton()
    }

    fn source_counters(&self) -> SourceCounters {
        self.inner.source_counters()
    }

    fn condition_counters(&self) -> Option<ConditionCounters> {
        self.inner.condition_counters()
    }

    fn loop_seams(&self) -> u64 {
        self.inner.loop_seams()
    }

    fn poll(&mut self, now_s: f64, out: &mut SampleBuffer) {
        if !now_s.is_finite() {
            return;
        }
        let mut state = self.state.lock().unwrap_or_else(PoisonError::into_inner);
        let (inner_now, seek) = state.advance(now_s);
        let start = out.len();
        self.inner.poll(inner_now, out);
        if seek && out.len() > start + 1 {
            // A seek delivers only the newest sample.
            let newest = out.len() - 1;
            out.swap(start, newest);
            out.truncate(start + 1);
        }
        let speed = state.speed.max(1e-6);
        for sample in &mut out[start..] {
            // Re-stamp in simulated time: how long ago (in source time) it was captured,
            // read at the playback speed; never later than now.
            let age_s = ((inner_now - sample.capture_time_s) / speed).max(0.0);
            sample.capture_time_s = now_s - age_s;
            state.newest_capture_sim_s = Some(sample.capture_time_s);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pause_holds_and_speed_scales_the_source_clock() {
        let mut s = TransportState::new("clip", 10.0);
        assert_eq!(s.advance(0.0), (0.0, false));
        assert_eq!(s.advance(1.0).0, 1.0);
        s.apply(TransportCommand::Pause).unwrap();
        assert_eq!(s.advance(2.0).0, 1.0);
        s.apply(TransportCommand::Play).unwrap();
        s.apply(TransportCommand::SetSpeed(0.5)).unwrap();
        assert_eq!(s.advance(4.0).0, 2.0);
        assert!(s.apply(TransportCommand::SetSpeed(0.0)).is_err());
        assert!(s.apply(TransportCommand::SetOffset(f64::NAN)).is_err());
    }

    #[test]
    fn restart_and_offset_seek_forward_to_the_same_phase() {
        let mut s = TransportState::new("clip", 10.0);
        s.advance(0.0);
        s.advance(3.0);
        s.apply(TransportCommand::Restart).unwrap();
        let (inner, seek) = s.advance(3.0);
        assert!(seek);
        assert!((inner - 10.0).abs() < 1e-9, "{inner}");
        assert_eq!(s.source_time_s(), 0.0);
        s.apply(TransportCommand::SetOffset(2.5)).unwrap();
        let (inner, seek) = s.advance(3.0);
        assert!(seek && (inner - 12.5).abs() < 1e-9, "{inner}");
    }

    #[test]
    fn without_loop_pauses_at_the_end() {
        let mut s = TransportState::new("clip", 2.0);
        s.apply(TransportCommand::SetLooping(false)).unwrap();
        s.advance(0.0);
        s.advance(5.0);
        assert!(!s.playing);
        assert!((s.source_time_s() - 2.0).abs() < 1e-9);
    }
}
