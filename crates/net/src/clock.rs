//! NTP-style clock synchronisation over the control stream, and latency statistics.
//!
//! A ping leaves at `t0` (pinger's clock), arrives at `t1` and the pong leaves at `t2`
//! (answerer's clock), and arrives back at `t3`. Then the round trip is
//! `(t3 − t0) − (t2 − t1)` and the answerer's clock is ahead by
//! `((t1 − t0) + (t2 − t3)) / 2`, exact when both legs take equally long. Of the recent
//! probes, the one with the shortest round trip gives the offset (least queueing, least
//! asymmetry).

/// Probes over which the shortest round trip is chosen.
pub const SYNC_WINDOW: usize = 32;
/// Round trips kept for the percentiles at most (older ones are dropped).
const MAX_RTT_SAMPLES: usize = 100_000;

/// The running offset and round-trip estimate of one peer's clock.
#[derive(Debug, Clone, Default)]
pub struct ClockEstimator {
    /// `(round trip, offset)` of the last [`SYNC_WINDOW`] probes, seconds.
    window: Vec<(f64, f64)>,
    next: usize,
    rtts_s: Vec<f64>,
}

impl ClockEstimator {
    /// Adds one probe; ignores non-finite or negative round trips (clock jumps).
    pub fn add(&mut self, t0: f64, t1: f64, t2: f64, t3: f64) {
        let rtt = (t3 - t0) - (t2 - t1);
        let offset = 0.5 * ((t1 - t0) + (t2 - t3));
        if !(rtt.is_finite() && offset.is_finite() && rtt >= 0.0) {
            return;
        }
        if self.window.len() < SYNC_WINDOW {
            self.window.push((rtt, offset));
        } else {
            self.window[self.next] = (rtt, offset);
        }
        self.next = (self.next + 1) % SYNC_WINDOW;
        if self.rtts_s.len() == MAX_RTT_SAMPLES {
            self.rtts_s.remove(0);
        }
        self.rtts_s.push(rtt);
    }

    /// How far the peer's clock is ahead of ours, seconds (`None` before the first probe).
    pub fn offset_s(&self) -> Option<f64> {
        self.window
            .iter()
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map(|&(_, offset)| offset)
    }

    /// Probes so far.
    pub fn probes(&self) -> usize {
        self.rtts_s.len()
    }

    /// The round trips so far, seconds.
    pub fn rtts_s(&self) -> &[f64] {
        &self.rtts_s
    }
}

/// The `p`-th percentile (0–100, nearest rank) of `values`; 0 with none.
pub fn percentile(values: &[f64], p: f64) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let rank = ((p / 100.0) * sorted.len() as f64).ceil() as usize;
    sorted[rank.clamp(1, sorted.len()) - 1]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offset_and_round_trip_from_symmetric_legs() {
        let mut c = ClockEstimator::default();
        assert_eq!(c.offset_s(), None);
        // Peer 100 s ahead, 5 ms each way, 1 ms to answer.
        c.add(1.0, 101.005, 101.006, 1.011);
        assert!((c.offset_s().unwrap() - 100.0).abs() < 1e-9);
        assert!((c.rtts_s()[0] - 0.010).abs() < 1e-9);
        // A slower probe with an asymmetric leg does not move the offset.
        c.add(2.0, 102.050, 102.051, 2.056);
        assert!((c.offset_s().unwrap() - 100.0).abs() < 1e-9);
        // Nonsense is ignored.
        c.add(3.0, f64::NAN, 1.0, 3.1);
        c.add(3.0, 103.0, 103.5, 3.1);
        assert_eq!(c.probes(), 2);
    }

    #[test]
    fn the_window_forgets_old_probes() {
        let mut c = ClockEstimator::default();
        c.add(0.0, 50.0, 50.0, 0.0001); // fastest, offset ≈ 50
        for k in 1..=SYNC_WINDOW {
            let t = k as f64;
            c.add(t, t + 10.001, t + 10.001, t + 0.002); // offset 10
        }
        assert!((c.offset_s().unwrap() - 10.0).abs() < 1e-6);
    }

    #[test]
    fn percentiles_by_nearest_rank() {
        let v: Vec<f64> = (1..=100).map(f64::from).collect();
        assert_eq!(percentile(&v, 50.0), 50.0);
        assert_eq!(percentile(&v, 99.0), 99.0);
        assert_eq!(percentile(&v, 100.0), 100.0);
        assert_eq!(percentile(&[], 50.0), 0.0);
        assert_eq!(percentile(&[3.0], 99.0), 3.0);
    }
}
