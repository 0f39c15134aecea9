//! The One Euro filter (Casiez, Roussel & Vogel, "1€ Filter: A Simple Speed-based Low-pass
//! Filter for Noisy Input in Interactive Systems", CHI 2012): a low-pass filter whose cutoff
//! rises with the signal's speed, so slow motion is smoothed hard (no jitter) and fast motion
//! passes with little lag.
//!
//! For a signal sample `x` after `dt` seconds, with the previous filtered value `x̂'`:
//! `ẋ = (x − x̂') / dt`, `ẋ̂ = ẋ̂' + α(f_d)(ẋ − ẋ̂')`, `f_c = f_min + β |ẋ̂|`,
//! `x̂ = x̂' + α(f_c)(x − x̂')`, where `α(f) = 1 / (1 + τ/dt)` and `τ = 1 / (2π f)`.

use glam::{Quat, Vec3, Vec4};
use serde::{Deserialize, Serialize};

/// One Euro parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct OneEuroConfig {
    /// Cutoff at rest, Hz: lower removes more jitter from slow motion but lags more.
    pub min_cutoff_hz: f32,
    /// How fast the cutoff rises with speed, Hz per (signal unit per second): higher means less
    /// lag on fast motion.
    pub beta: f32,
    /// Cutoff of the speed estimate itself, Hz.
    pub derivative_cutoff_hz: f32,
}

impl Default for OneEuroConfig {
    fn default() -> Self {
        Self {
            min_cutoff_hz: 1.0,
            beta: 5.0,
            derivative_cutoff_hz: 1.0,
        }
    }
}

/// The smoothing factor of a first-order low-pass at `cutoff_hz` for a step of `dt_s`.
fn alpha(cutoff_hz: f32, dt_s: f32) -> f32 {
    let tau = 1.0 / (std::f32::consts::TAU * cutoff_hz.max(f32::MIN_POSITIVE));
    1.0 / (1.0 + tau / dt_s)
}

/// A vector the filter can run on.
pub trait FilterSignal:
    Copy
    + std::ops::Add<Output = Self>
    + std::ops::Sub<Output = Self>
    + std::ops::Mul<f32, Output = Self>
{
    /// The zero vector.
    const ZERO: Self;
    /// Euclidean length.
    fn magnitude(self) -> f32;
}

impl FilterSignal for Vec3 {
    const ZERO: Self = Vec3::ZERO;
    fn magnitude(self) -> f32 {
        self.length()
    }
}

impl FilterSignal for Vec4 {
    const ZERO: Self = Vec4::ZERO;
    fn magnitude(self) -> f32 {
        self.length()
    }
}

/// A One Euro filter on a vector signal; the cutoff follows the speed's magnitude.
#[derive(Debug, Clone, PartialEq)]
pub struct OneEuroFilter<V> {
    config: OneEuroConfig,
    /// Filtered value and filtered derivative, once a sample has been seen.
    state: Option<(V, V)>,
}

impl<V: FilterSignal> OneEuroFilter<V> {
    /// A filter that has seen nothing yet.
    pub fn new(config: OneEuroConfig) -> Self {
        Self {
            config,
            state: None,
        }
    }

    /// Forgets the history: the next sample passes unfiltered.
    pub fn reset(&mut self) {
        self.state = None;
    }

    /// The last filtered value.
    pub fn value(&self) -> Option<V> {
        self.state.map(|(x, _)| x)
    }

    /// Filters `x`, observed `dt_s` seconds after the previous sample (must be > 0; otherwise
    /// the previous value is kept).
    pub fn filter(&mut self, x: V, dt_s: f32) -> V {
        let Some((x_prev, dx_prev)) = self.state else {
            self.state = Some((x, V::ZERO));
            return x;
        };
        if dt_s.is_nan() || dt_s <= 0.0 {
            return x_prev;
        }
        let dx = (x - x_prev) * (1.0 / dt_s);
        let dx_hat = dx_prev + (dx - dx_prev) * alpha(self.config.derivative_cutoff_hz, dt_s);
        let cutoff = self.config.min_cutoff_hz + self.config.beta * dx_hat.magnitude();
        let x_hat = x_prev + (x - x_prev) * alpha(cutoff, dt_s);
        self.state = Some((x_hat, dx_hat));
        x_hat
    }

    /// Replaces the filtered value (keeping the derivative), e.g. after renormalising it.
    fn set_value(&mut self, x: V) {
        if let Some((value, _)) = &mut self.state {
            *value = x;
        }
    }
}

/// A One Euro filter on unit quaternions: each sample is first put in the hemisphere of the
/// previous output (q and −q are the same rotation), the four components are filtered, and the
/// result is renormalised (and becomes the filter's state, so it stays on the unit sphere).
/// For the small steps between mocap frames this is a close approximation of filtering in the
/// rotation's tangent space; the speed that drives the cutoff is |dq/dt| ≈ half the angular
/// speed in rad/s.
#[derive(Debug, Clone, PartialEq)]
pub struct OneEuroRotation {
    inner: OneEuroFilter<Vec4>,
}

impl OneEuroRotation {
    /// A filter that has seen nothing yet.
    pub fn new(config: OneEuroConfig) -> Self {
        Self {
            inner: OneEuroFilter::new(config),
        }
    }

    /// Forgets the history.
    pub fn reset(&mut self) {
        self.inner.reset();
    }

    /// Filters the rotation `q`, observed `dt_s` seconds after the previous one.
    pub fn filter(&mut self, q: Quat, dt_s: f32) -> Quat {
        let mut x = Vec4::from(q);
        if let Some(prev) = self.inner.value()
            && prev.dot(x) < 0.0
        {
            x = -x;
        }
        let filtered = self.inner.filter(x, dt_s);
        let unit = filtered.try_normalize().unwrap_or(x);
        self.inner.set_value(unit);
        Quat::from_vec4(unit)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DT: f32 = 1.0 / 120.0;

    #[test]
    fn a_step_converges() {
        let mut f = OneEuroFilter::new(OneEuroConfig::default());
        f.filter(Vec3::ZERO, DT);
        let target = Vec3::new(1.0, -2.0, 0.5);
        let mut last = Vec3::ZERO;
        for k in 0..240 {
            let y = f.filter(target, DT);
            // Monotone approach: each output is closer than the one before, never past.
            assert!(
                y.distance(target) <= last.distance(target) + 1e-6,
                "step {k}"
            );
            last = y;
        }
        assert!(last.distance(target) < 1e-3, "{last}");
        // The first output after the step already moved, but did not jump all the way.
        let mut g = OneEuroFilter::new(OneEuroConfig::default());
        g.filter(Vec3::ZERO, DT);
        let first = g.filter(target, DT);
        assert!(first.length() > 0.0 && first.distance(target) > 0.1 * target.length());
    }

    fn jitter(k: usize) -> f32 {
        // Deterministic zero-mean noise in [-1, 1].
        let x = (k as u32).wrapping_mul(2_654_435_761) >> 8;
        (x as f32 / (1 << 24) as f32) * 2.0 - 1.0
    }

    #[test]
    fn jitter_is_reduced() {
        let mut f = OneEuroFilter::new(OneEuroConfig::default());
        let (mut raw_energy, mut out_energy) = (0.0, 0.0);
        let base = Vec3::new(0.3, 1.0, -0.2);
        for k in 0..600 {
            let noise = Vec3::new(jitter(3 * k), jitter(3 * k + 1), jitter(3 * k + 2)) * 0.01;
            let y = f.filter(base + noise, DT);
            if k >= 120 {
                raw_energy += noise.length_squared();
                out_energy += (y - base).length_squared();
            }
        }
        assert!(
            out_energy < 0.1 * raw_energy,
            "raw {raw_energy}, filtered {out_energy}"
        );
    }

    #[test]
    fn rotations_converge_stay_unit_and_ignore_the_sign() {
        let mut f = OneEuroRotation::new(OneEuroConfig::default());
        f.filter(Quat::IDENTITY, DT);
        let target = Quat::from_rotation_y(1.0);
        let mut y = Quat::IDENTITY;
        for k in 0..360 {
            // Alternate q and −q: the same rotation, which must not confuse the filter.
            let q = if k % 2 == 0 { target } else { -target };
            y = f.filter(q, DT);
            assert!((y.length() - 1.0).abs() < 1e-5);
        }
        assert!(
            y.angle_between(target) < 1e-3,
            "{}",
            y.angle_between(target)
        );
    }

    #[test]
    fn rotation_jitter_is_reduced() {
        let mut f = OneEuroRotation::new(OneEuroConfig::default());
        let base = Quat::from_rotation_x(0.4);
        let (mut raw, mut out) = (0.0, 0.0);
        for k in 0..600 {
            let noise =
                Quat::from_scaled_axis(Vec3::new(jitter(2 * k), jitter(2 * k + 1), 0.0) * 0.02);
            let q = base * noise;
            let y = f.filter(q, DT);
            if k >= 120 {
                raw += q.angle_between(base).powi(2);
                out += y.angle_between(base).powi(2);
            }
        }
        eprintln!("rotation jitter energy ratio {}", out / raw);
        assert!(out < 0.1 * raw, "raw {raw}, filtered {out}");
    }

    #[test]
    fn fast_motion_lags_less_with_higher_beta() {
        let lag = |beta| {
            let mut f = OneEuroFilter::new(OneEuroConfig {
                beta,
                ..OneEuroConfig::default()
            });
            let mut err = 0.0_f32;
            for k in 0..120 {
                let x = Vec3::new(k as f32 * DT * 2.0, 0.0, 0.0); // 2 units/s ramp
                err = f.filter(x, DT).distance(x);
            }
            err
        };
        assert!(lag(2.0) < 0.5 * lag(0.0), "{} vs {}", lag(2.0), lag(0.0));
    }
}
