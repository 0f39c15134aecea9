//! Latency statistics: a bounded window of recent samples and their percentiles.

use std::collections::VecDeque;

/// The last `capacity` latency samples (seconds) with their p50/p99.
#[derive(Debug, Clone)]
pub struct LatencyWindow {
    samples: VecDeque<f64>,
    capacity: usize,
    scratch: Vec<f64>,
}

/// Percentiles of a latency window, seconds.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LatencySummary {
    /// Median.
    pub p50_s: f64,
    /// 99th percentile.
    pub p99_s: f64,
    /// Samples the figures come from.
    pub count: usize,
}

impl LatencyWindow {
    /// An empty window keeping the newest `capacity` samples.
    pub fn new(capacity: usize) -> Self {
        Self {
            samples: VecDeque::with_capacity(capacity),
            capacity: capacity.max(1),
            scratch: Vec::with_capacity(capacity),
        }
    }

    /// Adds one sample; non-finite or negative values are ignored (clock noise, not latency).
    pub fn push(&mut self, latency_s: f64) {
        if !latency_s.is_finite() || latency_s < 0.0 {
            return;
        }
        if self.samples.len() == self.capacity {
            self.samples.pop_front();
        }
        self.samples.push_back(latency_s);
    }

    /// p50 and p99 of the samples in the window (zeros when empty).
    pub fn summary(&mut self) -> LatencySummary {
        if self.samples.is_empty() {
            return LatencySummary::default();
        }
        self.scratch.clear();
        self.scratch.extend(self.samples.iter().copied());
        self.scratch.sort_by(f64::total_cmp);
        LatencySummary {
            p50_s: percentile(&self.scratch, 0.50),
            p99_s: percentile(&self.scratch, 0.99),
            count: self.scratch.len(),
        }
    }
}

/// Nearest-rank percentile of sorted, non-empty `sorted`.
fn percentile(sorted: &[f64], fraction: f64) -> f64 {
    let rank = (fraction * sorted.len() as f64).ceil() as usize;
    sorted[rank.clamp(1, sorted.len()) - 1]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_of_a_known_set() {
        let mut w = LatencyWindow::new(1000);
        for i in 1..=100 {
            w.push(f64::from(i) * 1e-3);
        }
        let s = w.summary();
        assert_eq!(s.count, 100);
        assert!((s.p50_s - 0.050).abs() < 1e-12);
        assert!((s.p99_s - 0.099).abs() < 1e-12);
    }

    #[test]
    fn keeps_only_the_newest_and_ignores_garbage() {
        let mut w = LatencyWindow::new(3);
        for v in [9.0, 1.0, f64::NAN, -1.0, 2.0, 3.0] {
            w.push(v);
        }
        let s = w.summary();
        assert_eq!(s.count, 3);
        assert_eq!(s.p99_s, 3.0);
        assert_eq!(s.p50_s, 2.0);
        assert_eq!(LatencyWindow::new(4).summary(), LatencySummary::default());
    }
}
