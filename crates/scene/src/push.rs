//! Pushes: a known force on one segment of a character for a while (the `Push` command, from
//! a scene, a command file or the operator), so the response to a known disturbance can be
//! seen and measured.
//!
//! ```ron
//! (at_s: 3.0, character: "actor", command: Push(segment: "chest", force_n: (0, 0, 200), seconds: 0.1)),
//! ```
//!
//! The force acts at the segment's centre of mass for `round(seconds / dt)` steps (at least
//! one), so the same command gives the same impulse on every run and every replay.

use crate::error::FieldError;
use glam::Vec3;

/// A push acting now.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActivePush {
    /// Character index, scene order.
    pub character: usize,
    /// Body index in the character's body order.
    pub segment: usize,
    /// The force, world newtons.
    pub force_n: Vec3,
    /// Steps it still acts for (the coming one included).
    pub steps_left: u64,
}

/// The pushes acting on a world's characters.
#[derive(Debug, Clone, Default)]
pub struct Pushes {
    active: Vec<ActivePush>,
}

/// Checks a push's force and duration; the error names the field under the command.
pub(crate) fn validate(force_n: Vec3, seconds: f64) -> Result<(), FieldError> {
    crate::limits::PUSH_FORCE_N
        .check_vec3(force_n)
        .map_err(|reason| FieldError::new("force_n", reason))?;
    crate::limits::PUSH_S
        .check(seconds)
        .map_err(|reason| FieldError::new("seconds", reason))
}

impl Pushes {
    /// Starts a push of `force_n` on `segment` of `character` for `seconds` of steps of `dt_s`.
    pub(crate) fn start(
        &mut self,
        character: usize,
        segment: usize,
        force_n: Vec3,
        seconds: f64,
        dt_s: f64,
    ) {
        let steps = if dt_s > 0.0 {
            (seconds / dt_s).round().max(1.0) as u64
        } else {
            1
        };
        self.active.push(ActivePush {
            character,
            segment,
            force_n,
            steps_left: steps,
        });
    }

    /// The pushes acting in the coming step.
    pub fn active(&self) -> &[ActivePush] {
        &self.active
    }

    /// Hands the coming step's forces to `out` as `(character, segment, force)` and counts
    /// the step off every push; finished pushes are dropped.
    pub(crate) fn take_step(&mut self, out: &mut Vec<(usize, usize, Vec3)>) {
        for p in &mut self.active {
            out.push((p.character, p.segment, p.force_n));
            p.steps_left = p.steps_left.saturating_sub(1);
        }
        self.active.retain(|p| p.steps_left > 0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_push_acts_for_its_steps_then_ends() {
        let mut pushes = Pushes::default();
        pushes.start(0, 2, Vec3::Z * 200.0, 0.1, 1.0 / 480.0);
        let mut out = Vec::new();
        let mut steps = 0;
        while !pushes.active().is_empty() {
            pushes.take_step(&mut out);
            steps += 1;
        }
        assert_eq!(steps, 48);
        assert_eq!(out.len(), 48);
        assert!(out.iter().all(|f| *f == (0, 2, Vec3::Z * 200.0)));
    }

    #[test]
    fn a_push_shorter_than_a_step_acts_once() {
        let mut pushes = Pushes::default();
        pushes.start(0, 0, Vec3::X, 1e-6, 1.0 / 480.0);
        let mut out = Vec::new();
        pushes.take_step(&mut out);
        assert_eq!(out.len(), 1);
        assert!(pushes.active().is_empty());
    }

    #[test]
    fn bad_forces_and_durations_are_refused_by_field() {
        assert_eq!(
            validate(Vec3::new(0.0, f32::NAN, 0.0), 0.1)
                .unwrap_err()
                .field,
            "force_n"
        );
        assert_eq!(validate(Vec3::Z, 0.0).unwrap_err().field, "seconds");
        assert_eq!(validate(Vec3::Z, 1e9).unwrap_err().field, "seconds");
        assert!(validate(Vec3::Z * 200.0, 0.1).is_ok());
    }
}
