//! Smooth blending primitives.

/// The smoothstep ease `3s² − 2s³` of `s` clamped to [0, 1]: zero slope at both ends.
pub fn smoothstep(s: f32) -> f32 {
    let s = s.clamp(0.0, 1.0);
    s * s * (3.0 - 2.0 * s)
}

/// A smooth minimum of `values` with softness `k` (same units): never above the true minimum,
/// within `k·ln(n)` below it, and smooth where the true minimum has a kink.
pub fn soft_min(values: &[f32], k: f32) -> f32 {
    let min = values.iter().copied().fold(f32::INFINITY, f32::min);
    let sum: f32 = values.iter().map(|v| (-(v - min) / k).exp()).sum();
    min - k * sum.ln()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn smoothstep_is_clamped_and_symmetric() {
        assert_eq!(smoothstep(-1.0), 0.0);
        assert_eq!(smoothstep(2.0), 1.0);
        assert!((smoothstep(0.25) + smoothstep(0.75) - 1.0).abs() < 1.0e-6);
    }

    #[test]
    fn soft_min_stays_below_and_near_the_minimum() {
        let m = soft_min(&[1.0, 1.5, 3.0], 0.02);
        assert!(m <= 1.0 && m > 0.99);
        let tie = soft_min(&[1.0, 1.0], 0.02);
        assert!((tie - (1.0 - 0.02 * 2.0_f32.ln())).abs() < 1.0e-6);
    }
}
