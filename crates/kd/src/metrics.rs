//! Tracking metrics: how far the simulated character is from the performance, per body and
//! per joint, accumulated over a run.

use glam::{Quat, Vec3};

/// Running sum of squares, count and maximum of one error signal.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ErrorStats {
    sum_sq: f64,
    count: u64,
    max: f64,
}

impl ErrorStats {
    /// Adds one sample (non-finite samples are ignored: the NaN counters report those).
    pub fn add(&mut self, error: f64) {
        if error.is_finite() {
            self.sum_sq += error * error;
            self.count += 1;
            self.max = self.max.max(error);
        }
    }

    /// Merges another accumulator into this one.
    pub fn merge(&mut self, other: &Self) {
        self.sum_sq += other.sum_sq;
        self.count += other.count;
        self.max = self.max.max(other.max);
    }

    /// Root mean square of the samples (0 with none).
    pub fn rms(&self) -> f64 {
        if self.count == 0 {
            0.0
        } else {
            (self.sum_sq / self.count as f64).sqrt()
        }
    }

    /// The largest sample (0 with none).
    pub fn max(&self) -> f64 {
        self.max
    }

    /// Number of samples.
    pub fn count(&self) -> u64 {
        self.count
    }
}

/// The angle, radians in [0, π], of the rotation that takes `actual` to `target`.
pub fn angle_between(target: Quat, actual: Quat) -> f32 {
    let d = target.dot(actual).abs().min(1.0);
    2.0 * d.acos()
}

/// Per-body position errors (metres) against p̂ and per-joint angle errors (radians) against q̂,
/// accumulated over a run.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TrackingMetrics {
    bodies: Vec<ErrorStats>,
    joints: Vec<ErrorStats>,
    last_body_errors: Vec<f32>,
}

impl TrackingMetrics {
    /// Empty metrics for `body_count` bodies and `joint_count` joints.
    pub fn new(body_count: usize, joint_count: usize) -> Self {
        Self {
            bodies: vec![ErrorStats::default(); body_count],
            joints: vec![ErrorStats::default(); joint_count],
            last_body_errors: vec![0.0; body_count],
        }
    }

    /// Records one instant: body positions against their targets, joint rotations against
    /// theirs. Matched by index; extra entries on either side are ignored.
    pub fn record(
        &mut self,
        positions: impl IntoIterator<Item = Vec3>,
        target_positions: impl IntoIterator<Item = Vec3>,
        rotations: impl IntoIterator<Item = Quat>,
        target_rotations: impl IntoIterator<Item = Quat>,
    ) {
        for (((stats, last), p), t) in self
            .bodies
            .iter_mut()
            .zip(&mut self.last_body_errors)
            .zip(positions)
            .zip(target_positions)
        {
            let e = p.distance(t);
            *last = e;
            stats.add(f64::from(e));
        }
        for ((stats, q), t) in self.joints.iter_mut().zip(rotations).zip(target_rotations) {
            stats.add(f64::from(angle_between(t, q)));
        }
    }

    /// The statistics of body `body`'s position error.
    pub fn body(&self, body: usize) -> Option<&ErrorStats> {
        self.bodies.get(body)
    }

    /// The statistics of joint `joint`'s angle error.
    pub fn joint(&self, joint: usize) -> Option<&ErrorStats> {
        self.joints.get(joint)
    }

    /// Each body's position error at the last recorded instant, metres.
    pub fn last_body_errors(&self) -> &[f32] {
        &self.last_body_errors
    }

    /// Position error over all bodies and instants, metres.
    pub fn all_bodies(&self) -> ErrorStats {
        merged(&self.bodies)
    }

    /// Angle error over all joints and instants, radians.
    pub fn all_joints(&self) -> ErrorStats {
        merged(&self.joints)
    }
}

fn merged(stats: &[ErrorStats]) -> ErrorStats {
    let mut out = ErrorStats::default();
    for s in stats {
        out.merge(s);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rms_and_max_over_bodies_and_time() {
        let mut m = TrackingMetrics::new(2, 1);
        let targets = [Vec3::ZERO, Vec3::X];
        m.record([Vec3::new(0.3, 0.0, 0.0), Vec3::X], targets, [], []);
        m.record([Vec3::new(0.0, 0.4, 0.0), Vec3::X], targets, [], []);
        let b0 = m.body(0).unwrap();
        assert!((b0.rms() - (0.125_f64).sqrt()).abs() < 1e-6);
        assert!((b0.max() - 0.4).abs() < 1e-6);
        let all = m.all_bodies();
        assert_eq!(all.count(), 4);
        assert!((all.rms() - (0.25_f64 / 4.0).sqrt()).abs() < 1e-6);
        assert_eq!(m.last_body_errors()[0], 0.4);
    }

    #[test]
    fn joint_angle_error_is_the_relative_rotation_angle() {
        let mut m = TrackingMetrics::new(0, 1);
        let q = Quat::from_rotation_y(0.3);
        m.record([], [], [q], [Quat::from_rotation_y(-0.2)]);
        assert!((m.joint(0).unwrap().rms() - 0.5).abs() < 1e-5);
        // q and −q are the same rotation.
        assert!(angle_between(q, -q) < 1e-3);
    }

    #[test]
    fn nan_samples_are_not_averaged() {
        let mut s = ErrorStats::default();
        s.add(f64::NAN);
        s.add(2.0);
        assert_eq!(s.count(), 1);
        assert_eq!(s.rms(), 2.0);
    }
}
