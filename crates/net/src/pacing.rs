//! How fast a client forwards a receiver's samples: at the source's rate, not at whatever
//! rate datagrams reach the receiver — so a burst or a flood at the local port cannot crowd
//! the real samples out of the server's per-client limit.

/// The allowance above the nominal rate, so a source that runs a little fast (clock drift,
/// jitter) loses nothing.
const RATE_MARGIN: f64 = 1.25;
/// Samples that may go at once after a quiet moment.
const BURST: f64 = 4.0;

/// A token bucket at [`RATE_MARGIN`] × the source's rate. Of the samples one poll brings, the
/// newest go while tokens last; the older ones are superseded (counted by the caller).
#[derive(Debug, Clone)]
pub(crate) struct Pacer {
    rate_hz: f64,
    tokens: f64,
    last_s: f64,
}

impl Pacer {
    /// A pacer for a source of `rate_hz` samples per second, starting full at `now_s`.
    pub(crate) fn new(rate_hz: f64, now_s: f64) -> Self {
        Self {
            rate_hz: rate_hz * RATE_MARGIN,
            tokens: BURST,
            last_s: now_s,
        }
    }

    /// How many of `available` samples (the newest of them) may go at `now_s`.
    pub(crate) fn allow(&mut self, available: usize, now_s: f64) -> usize {
        let elapsed = (now_s - self.last_s).max(0.0);
        self.tokens = (self.tokens + elapsed * self.rate_hz).min(BURST);
        self.last_s = now_s;
        let allowed = (self.tokens.floor() as usize).min(available);
        self.tokens -= allowed as f64;
        allowed
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_flood_is_cut_to_the_rate_and_a_steady_stream_passes() {
        // 100 samples per 1 ms poll for a second, from a 120 Hz source.
        let mut pacer = Pacer::new(120.0, 0.0);
        let sent: usize = (1..=1000)
            .map(|ms| pacer.allow(100, f64::from(ms) * 1e-3))
            .sum();
        assert!(
            (148..=154).contains(&sent),
            "{sent} at 1.25 × 120 Hz + a burst of 4"
        );
        // One sample per 1/120 s passes whole.
        let mut pacer = Pacer::new(120.0, 0.0);
        let sent: usize = (1..=1200)
            .map(|k| pacer.allow(1, f64::from(k) / 120.0))
            .sum();
        assert_eq!(sent, 1200);
    }
}
