//! The run statistics of one driven character: the report's accumulators that no other part
//! keeps (non-finite events, accepted samples, top speed, highest pelvis, sole heights).

use kdcap_physics::CharacterState;

use crate::binned_median::BinnedMedian;

/// What a character's run has amounted to so far, updated after every step.
#[derive(Debug, Clone)]
pub(crate) struct RunStatistics {
    nan_events: u64,
    /// Samples that passed every check and drove the targets.
    samples_accepted: u64,
    max_body_speed_m_per_s: f32,
    pelvis_max_height_m: f32,
    /// The simulated soles' lowest point above the ground after every step, m.
    sole_heights_m: BinnedMedian,
}

impl Default for RunStatistics {
    fn default() -> Self {
        Self {
            nan_events: 0,
            samples_accepted: 0,
            max_body_speed_m_per_s: 0.0,
            pelvis_max_height_m: f32::NEG_INFINITY,
            // 0.1 mm bins over ±0.5 m.
            sole_heights_m: BinnedMedian::new(-0.5, 0.5, 10_000),
        }
    }
}

impl RunStatistics {
    /// Counts a step that met a non-finite value.
    pub(crate) fn note_non_finite(&mut self) {
        self.nan_events += 1;
    }

    /// Counts `count` samples that drove the targets.
    pub(crate) fn note_accepted(&mut self, count: usize) {
        self.samples_accepted += count as u64;
    }

    /// Records the soles' lowest point above the ground after a step, m.
    pub(crate) fn record_sole_height(&mut self, height_m: f32) {
        self.sole_heights_m.push(f64::from(height_m));
    }

    /// Records the bodies' speeds and the pelvis height above `ground_y_m` after a step.
    pub(crate) fn record_state(&mut self, state: &CharacterState, ground_y_m: f32) {
        for s in &state.segments {
            self.max_body_speed_m_per_s = self
                .max_body_speed_m_per_s
                .max(s.com_velocity_m_per_s.length());
        }
        let pelvis_y = state.segments.first().map_or(0.0, |s| s.com_m.y);
        self.pelvis_max_height_m = self.pelvis_max_height_m.max(pelvis_y - ground_y_m);
    }

    /// Steps that met a non-finite value.
    pub(crate) fn nan_events(&self) -> u64 {
        self.nan_events
    }

    /// Samples that drove the targets.
    pub(crate) fn samples_accepted(&self) -> u64 {
        self.samples_accepted
    }

    /// The fastest any body's centre of mass moved, m/s.
    pub(crate) fn max_body_speed_mps(&self) -> f64 {
        f64::from(self.max_body_speed_m_per_s)
    }

    /// The pelvis' highest point above the ground, m (0 before any step).
    pub(crate) fn pelvis_max_height_m(&self) -> f64 {
        if self.pelvis_max_height_m.is_finite() {
            f64::from(self.pelvis_max_height_m)
        } else {
            0.0
        }
    }

    /// The median of the soles' lowest point above the ground, m.
    pub(crate) fn sole_height_median_m(&self) -> f64 {
        self.sole_heights_m.median()
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec3;
    use kdcap_physics::SegmentState;

    use super::*;

    fn state(pelvis_y: f32, speeds: &[f32]) -> CharacterState {
        CharacterState {
            segments: speeds
                .iter()
                .map(|v| SegmentState {
                    com_m: Vec3::Y * pelvis_y,
                    com_velocity_m_per_s: Vec3::X * *v,
                    ..SegmentState::default()
                })
                .collect(),
            ..CharacterState::default()
        }
    }

    #[test]
    fn before_any_step_the_figures_are_zero() {
        let s = RunStatistics::default();
        assert_eq!(s.pelvis_max_height_m(), 0.0);
        assert_eq!(s.max_body_speed_mps(), 0.0);
        assert_eq!((s.nan_events(), s.samples_accepted()), (0, 0));
    }

    #[test]
    fn the_top_speed_and_the_highest_pelvis_are_kept_over_the_steps() {
        let mut s = RunStatistics::default();
        s.record_state(&state(1.0, &[0.5, 3.0]), 0.25);
        s.record_state(&state(0.5, &[2.0, 1.0]), 0.25);
        assert_eq!(s.max_body_speed_mps(), 3.0);
        assert_eq!(s.pelvis_max_height_m(), 0.75);
        s.note_accepted(3);
        s.note_accepted(2);
        s.note_non_finite();
        assert_eq!((s.nan_events(), s.samples_accepted()), (1, 5));
    }
}
