//! The median of a run-long series in fixed memory, so that a run of any length neither grows
//! nor allocates per step.

/// A histogram of equal bins over `[low, high]` whose median is the centre of the bin that
/// holds it: exact to half a bin width for values in the range. Values below or above the
/// range (and non-finite ones) count in the end bins.
#[derive(Debug, Clone)]
pub(crate) struct BinnedMedian {
    low: f64,
    bin_width: f64,
    counts: Vec<u32>,
    total: u64,
}

impl BinnedMedian {
    /// `bins` bins (at least one) over `[low, high]`.
    pub(crate) fn new(low: f64, high: f64, bins: usize) -> Self {
        let bins = bins.max(1);
        Self {
            low,
            bin_width: (high - low) / bins as f64,
            counts: vec![0; bins],
            total: 0,
        }
    }

    /// Counts `value`.
    pub(crate) fn push(&mut self, value: f64) {
        let last = self.counts.len() - 1;
        let bin = if value.is_nan() {
            0
        } else {
            // Saturating float-to-int casts put values out of range in the end bins.
            (((value - self.low) / self.bin_width).floor().max(0.0) as usize).min(last)
        };
        self.counts[bin] = self.counts[bin].saturating_add(1);
        self.total += 1;
    }

    /// Whether nothing was counted.
    pub(crate) fn is_empty(&self) -> bool {
        self.total == 0
    }

    /// The median of the values counted (the mean of the two middle ones for an even count),
    /// to the bins' resolution; 0 when none were.
    pub(crate) fn median(&self) -> f64 {
        if self.total == 0 {
            return 0.0;
        }
        let lower = self.centre_of_rank((self.total - 1) / 2);
        let upper = self.centre_of_rank(self.total / 2);
        0.5 * (lower + upper)
    }

    /// The centre of the bin holding the value of rank `rank` (0-based, ascending).
    fn centre_of_rank(&self, rank: u64) -> f64 {
        let mut seen = 0_u64;
        let mut bin = self.counts.len() - 1;
        for (i, &count) in self.counts.iter().enumerate() {
            seen += u64::from(count);
            if seen > rank {
                bin = i;
                break;
            }
        }
        self.low + (bin as f64 + 0.5) * self.bin_width
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::median;

    #[test]
    fn agrees_with_the_exact_median_to_half_a_bin() {
        let mut binned = BinnedMedian::new(-1.0, 1.0, 20_000);
        let mut values = Vec::new();
        let mut x = 0.123_f64;
        for n in 1..=2001 {
            // A deterministic, uneven spread over (-0.7, 0.9).
            x = (x * 7.31 + 0.17).fract();
            let value = 1.6 * x * x - 0.7;
            values.push(value);
            binned.push(value);
            if n % 500 == 0 || n == 2001 || n < 4 {
                let exact = median(&mut values.clone());
                assert!(
                    (binned.median() - exact).abs() <= 0.5 * 1e-4 + 1e-12,
                    "after {n}: {} vs {exact}",
                    binned.median()
                );
            }
        }
    }

    #[test]
    fn empty_even_and_out_of_range() {
        let mut binned = BinnedMedian::new(0.0, 1.0, 10);
        assert_eq!(binned.median(), 0.0);
        binned.push(0.21);
        binned.push(0.43);
        // Centres 0.25 and 0.45, averaged.
        assert!((binned.median() - 0.35).abs() < 1e-12);
        for value in [5.0, 7.0, f64::INFINITY] {
            binned.push(value);
        }
        // Above the range: the last bin.
        assert!((binned.median() - 0.95).abs() < 1e-12);
        for value in [-3.0, f64::NEG_INFINITY, f64::NAN, -1.0] {
            binned.push(value);
        }
        // Below (and NaN): the first bin. Now 4 low, 2 in range, 3 high: the middle one is 0.21.
        assert!(
            (binned.median() - 0.25).abs() < 1e-12,
            "{}",
            binned.median()
        );
    }
}
