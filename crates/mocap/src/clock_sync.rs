//! Mapping a remote sender's capture timestamps onto the receiver's clock.

use serde::{Deserialize, Serialize};

/// How a network receiver puts the sender's capture timestamps on its own clock (the clock of
/// the `now_s` it is polled with), so that freshness can be judged.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum ClockSync {
    /// The sender's stamps are already on the receiver's clock (same process, or clocks that
    /// are known to agree); they are used as they are.
    Shared,
    /// The clocks are unrelated: the offset is estimated as the smallest
    /// `receive time − capture time` over the last [`OFFSET_WINDOW`] datagrams, i.e. the
    /// least-delayed recent datagram is taken as "no delay". Packets delayed more than that one
    /// (queued, retransmitted, replayed) then show their extra age. A windowed minimum recovers
    /// from a sender restart or one absurd stamp within the window.
    #[default]
    EstimateOffset,
}

/// Datagrams over which [`ClockSync::EstimateOffset`] takes its minimum (about 2 s at 120 Hz).
pub const OFFSET_WINDOW: usize = 256;

/// The running state of a [`ClockSync`]; allocation-free after construction.
#[derive(Debug, Clone)]
pub(crate) struct ClockMapper {
    mode: ClockSync,
    /// The last `receive − capture` candidates (ring buffer, finite values only).
    candidates: Vec<f64>,
    next: usize,
}

impl ClockMapper {
    pub(crate) fn new(mode: ClockSync) -> Self {
        Self {
            mode,
            candidates: Vec::with_capacity(OFFSET_WINDOW),
            next: 0,
        }
    }

    /// `capture_s` (sender clock) on the receiver's clock, given that it was received at
    /// `receive_s`. Non-finite stamps pass through unchanged (conditioning rejects them).
    pub(crate) fn map_to_local(&mut self, capture_s: f64, receive_s: f64) -> f64 {
        if self.mode == ClockSync::Shared || !capture_s.is_finite() {
            return capture_s;
        }
        let candidate = receive_s - capture_s;
        if candidate.is_finite() {
            if self.candidates.len() < OFFSET_WINDOW {
                self.candidates.push(candidate);
            } else {
                self.candidates[self.next] = candidate;
            }
            self.next = (self.next + 1) % OFFSET_WINDOW;
        }
        let offset = self
            .candidates
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min);
        if offset.is_finite() {
            capture_s + offset
        } else {
            receive_s
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shared_clocks_pass_through() {
        let mut m = ClockMapper::new(ClockSync::Shared);
        assert_eq!(m.map_to_local(3.0, 10.0), 3.0);
    }

    #[test]
    fn the_least_delayed_packet_sets_the_offset() {
        let mut m = ClockMapper::new(ClockSync::EstimateOffset);
        // Sender clock is 1000 s ahead; first packet arrives 5 ms late, second 1 ms late.
        assert!((m.map_to_local(1000.0, 0.005) - 0.005).abs() < 1e-12);
        assert!((m.map_to_local(1000.1, 0.101) - 0.101).abs() < 1e-12);
        // A packet stamped 200 ms before the last one, received now, is 200 ms old.
        let local = m.map_to_local(999.901, 0.102);
        assert!((0.102 - local - 0.2).abs() < 1e-9, "{local}");
    }

    #[test]
    fn one_absurd_stamp_is_forgotten_after_the_window() {
        let mut m = ClockMapper::new(ClockSync::EstimateOffset);
        m.map_to_local(1e12, 0.0);
        for k in 0..OFFSET_WINDOW {
            let t = k as f64 * 0.01;
            m.map_to_local(t + 50.0, t);
        }
        assert!((m.map_to_local(60.0, 10.0) - 10.0).abs() < 1e-9);
    }
}
