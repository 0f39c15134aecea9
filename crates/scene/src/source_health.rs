//! How a character's live source is doing: whether it is stale (no good sample for a while),
//! for how long it has been stale in all, and what was rejected, per reason.

use kdcap_mocap::{ConditionCounters, LiveSource, Sample};
use serde::{Deserialize, Serialize};

/// A source with no good sample for longer than this is stale, seconds (12 frames at 120 Hz).
pub const STALE_AFTER_S: f64 = 0.1;

/// How far from 1 a rotation's length may be (as conditioning's default).
const UNIT_QUATERNION_TOLERANCE: f32 = 1e-3;

/// Samples (or datagrams) thrown out before they could drive the character, per reason.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SampleRejections {
    /// Datagrams or messages that could not be decoded (network sources).
    pub malformed: u64,
    /// Data for another skeleton: a skeleton id or joint count that differs from the one the
    /// character was built on (the old skeleton is kept).
    pub wrong_skeleton: u64,
    /// Poses without one translation and one rotation per joint.
    pub wrong_joint_set: u64,
    /// NaN or infinite values in a pose or its capture time.
    pub non_finite: u64,
    /// A rotation that is not a unit quaternion.
    pub non_unit_quaternion: u64,
    /// A sequence number already accepted.
    pub duplicate: u64,
    /// A sequence number older than the newest accepted.
    pub out_of_order: u64,
    /// A capture time outside the freshness window (late, or a sender clock that jumped).
    pub stale: u64,
    /// A joint turning faster than the plausible limit.
    pub angular_speed: u64,
    /// A root outside the capture volume (±1 km by default).
    pub outside_capture_volume: u64,
    /// Datagrams from a sender not on the receiver's allow-list (network sources).
    pub foreign_sender: u64,
}

impl SampleRejections {
    /// The sum over every reason.
    pub fn total(&self) -> u64 {
        self.malformed
            + self.wrong_skeleton
            + self.wrong_joint_set
            + self.non_finite
            + self.non_unit_quaternion
            + self.duplicate
            + self.out_of_order
            + self.stale
            + self.angular_speed
            + self.outside_capture_volume
            + self.foreign_sender
    }

    /// Adds `other`'s counts, reason by reason (to sum over characters or runs).
    pub fn add(&mut self, other: &Self) {
        self.malformed += other.malformed;
        self.wrong_skeleton += other.wrong_skeleton;
        self.wrong_joint_set += other.wrong_joint_set;
        self.non_finite += other.non_finite;
        self.non_unit_quaternion += other.non_unit_quaternion;
        self.duplicate += other.duplicate;
        self.out_of_order += other.out_of_order;
        self.stale += other.stale;
        self.angular_speed += other.angular_speed;
        self.outside_capture_volume += other.outside_capture_volume;
        self.foreign_sender += other.foreign_sender;
    }

    fn add_conditioning(&mut self, c: &ConditionCounters) {
        self.wrong_joint_set += c.wrong_joint_set;
        self.non_finite += c.non_finite;
        self.non_unit_quaternion += c.non_unit_quaternion;
        self.duplicate += c.duplicate;
        self.out_of_order += c.out_of_order;
        self.stale += c.stale;
        self.angular_speed += c.angular_speed;
        self.outside_capture_volume += c.outside_capture_volume;
    }
}

/// Why a character refused a sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Refusal {
    /// Not one translation and one rotation per joint.
    WrongJointSet,
    /// A NaN or infinite value.
    NonFinite,
    /// A rotation that is not a unit quaternion.
    NonUnitQuaternion,
}

/// The health of one character's source, updated at every poll.
#[derive(Debug, Clone, Default)]
pub(crate) struct SourceHealth {
    last_good_s: Option<f64>,
    last_poll_s: Option<f64>,
    stale_s: f64,
    /// Rejected by the character itself (checks that run whatever the source).
    own: SampleRejections,
}

impl SourceHealth {
    /// Starts with a good sample at `at_s`.
    pub(crate) fn new(at_s: f64) -> Self {
        Self {
            last_good_s: Some(at_s),
            ..Self::default()
        }
    }

    /// Records a poll at `now_s` that brought `good` usable samples.
    pub(crate) fn note_poll(&mut self, now_s: f64, good: usize) {
        if let Some(last) = self.last_poll_s
            && self.is_stale_at(last)
        {
            self.stale_s += (now_s - last).max(0.0);
        }
        if good > 0 {
            self.last_good_s = Some(now_s);
        }
        self.last_poll_s = Some(now_s);
    }

    /// Whether a sample may drive a character on a skeleton of `joints` joints; a refusal (a
    /// wrong joint set, a NaN or infinite value, a rotation that is not a unit quaternion) is
    /// counted.
    pub(crate) fn accept(&mut self, sample: &Sample, joints: usize) -> Result<(), Refusal> {
        let pose = &sample.pose;
        let (why, counter) = if pose.rotations.len() != joints || pose.translations.len() != joints
        {
            (Refusal::WrongJointSet, &mut self.own.wrong_joint_set)
        } else if !pose.is_finite() || !sample.capture_time_s.is_finite() {
            (Refusal::NonFinite, &mut self.own.non_finite)
        } else if pose
            .rotations
            .iter()
            .any(|q| (q.length() - 1.0).abs() > UNIT_QUATERNION_TOLERANCE)
        {
            (
                Refusal::NonUnitQuaternion,
                &mut self.own.non_unit_quaternion,
            )
        } else {
            return Ok(());
        };
        *counter += 1;
        Err(why)
    }

    fn is_stale_at(&self, t: f64) -> bool {
        self.last_good_s.is_none_or(|good| t - good > STALE_AFTER_S)
    }

    /// Whether the source is stale as of the latest poll.
    pub(crate) fn is_stale(&self) -> bool {
        self.last_poll_s.is_some_and(|t| self.is_stale_at(t))
    }

    /// What an operator should read about a stale source (`None` while it is fresh): how long
    /// without a good sample, and what has been rejected so far (`rejections`).
    pub(crate) fn status(&self, rejections: &SampleRejections) -> Option<String> {
        let now = self.last_poll_s?;
        if !self.is_stale_at(now) {
            return None;
        }
        let since = self.last_good_s.map_or(now, |good| now - good);
        let mut text = format!("no good sample for {since:.1} s, holding the last good pose");
        let r = rejections;
        let reasons = [
            (r.malformed, "undecodable"),
            (
                r.wrong_skeleton,
                "for another skeleton (the character keeps its own)",
            ),
            (r.wrong_joint_set, "with the wrong joint set"),
            (r.non_finite, "with NaN or infinite values"),
            (r.non_unit_quaternion, "with non-unit rotations"),
            (r.duplicate, "duplicated"),
            (r.out_of_order, "out of order"),
            (r.stale, "too old or from the future (a sender clock jump?)"),
            (r.angular_speed, "turning implausibly fast"),
            (
                r.outside_capture_volume,
                "with the root outside the capture volume",
            ),
            (
                r.foreign_sender,
                "from senders not allowed (--allow-sender)",
            ),
        ];
        let rejected: Vec<String> = reasons
            .iter()
            .filter(|(count, _)| *count > 0)
            .map(|(count, why)| format!("{count} {why}"))
            .collect();
        if !rejected.is_empty() {
            text.push_str("; rejected so far: ");
            text.push_str(&rejected.join(", "));
        }
        Some(text)
    }

    /// Seconds spent stale so far.
    pub(crate) fn stale_seconds(&self) -> f64 {
        self.stale_s
    }

    /// Every rejection so far: `source`'s (decoding, conditioning) and the character's own.
    pub(crate) fn rejections(&self, source: &dyn LiveSource) -> SampleRejections {
        let mut all = SampleRejections::default();
        let s = source.source_counters();
        all.malformed += s.malformed;
        all.wrong_skeleton += s.wrong_skeleton;
        all.foreign_sender += s.foreign_sender;
        if let Some(c) = source.condition_counters() {
            all.add_conditioning(&c);
        }
        all.wrong_joint_set += self.own.wrong_joint_set;
        all.non_finite += self.own.non_finite;
        all.non_unit_quaternion += self.own.non_unit_quaternion;
        all
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejections_add_reason_by_reason() {
        let a = SampleRejections {
            malformed: 1,
            wrong_skeleton: 2,
            wrong_joint_set: 3,
            non_finite: 4,
            non_unit_quaternion: 5,
            duplicate: 6,
            out_of_order: 7,
            stale: 8,
            angular_speed: 9,
            outside_capture_volume: 10,
            foreign_sender: 11,
        };
        let mut sum = a;
        sum.add(&a);
        sum.add(&SampleRejections {
            stale: 100,
            ..SampleRejections::default()
        });
        assert_eq!(sum.total(), 2 * a.total() + 100);
        assert_eq!((sum.malformed, sum.angular_speed, sum.stale), (2, 18, 116));
    }

    #[test]
    fn stale_time_counts_only_polls_past_the_threshold() {
        let mut h = SourceHealth::new(0.0);
        let dt = 0.01;
        for k in 1..=100 {
            // Good samples until 0.3 s, then nothing until 0.8 s, then good again.
            let t = f64::from(k) * dt;
            let good = usize::from(!(0.3..0.8).contains(&t));
            h.note_poll(t, good);
            if (0.45..0.75).contains(&t) {
                assert!(h.is_stale(), "{t}");
            }
        }
        assert!(!h.is_stale());
        // Stale from 0.3 + 0.1 to 0.8 s.
        assert!(
            (h.stale_seconds() - 0.4).abs() < 0.015,
            "{}",
            h.stale_seconds()
        );
    }
}
