//! The process-wide monotonic clock that wall-clock live sources stamp their samples with.

use std::sync::OnceLock;
use std::time::Instant;

static EPOCH: OnceLock<Instant> = OnceLock::new();

/// Seconds since this process first asked for the time (monotonic, never goes back).
///
/// Wall-clock live sources ([`WallClockPlayback`](crate::WallClockPlayback), the UDP and VMC
/// receivers' receive times, the UDP sender's capture stamps) all use this clock, so one
/// `monotonic_now_s()` passed to [`LiveSource::poll`](crate::LiveSource::poll) is comparable with
/// every capture timestamp they produce.
pub fn monotonic_now_s() -> f64 {
    EPOCH.get_or_init(Instant::now).elapsed().as_secs_f64()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_clock_moves_forward() {
        let a = monotonic_now_s();
        std::thread::sleep(std::time::Duration::from_millis(2));
        let b = monotonic_now_s();
        assert!(b > a, "{a} then {b}");
    }
}
