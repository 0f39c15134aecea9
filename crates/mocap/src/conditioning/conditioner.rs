//! Judging, counting and filtering samples one at a time.

use glam::{Quat, Vec3};

use crate::conditioning::{
    AngularSpeedPolicy, ConditionCounters, ConditioningConfig, OneEuroFilter, OneEuroRotation,
    Rejection,
};
use crate::{Pose, Sample};

/// Accepted sequence numbers remembered behind the newest, to tell a duplicate from a late
/// packet.
const SEEN_WINDOW: u64 = 64;
/// A fresh sample this many sequence numbers behind the newest means the sender restarted its
/// numbering (a reconnect); older fresh samples cannot exist otherwise.
pub const RESTART_BEHIND: u64 = 1024;
/// The step assumed between samples before two with distinct capture times were seen, seconds.
const DEFAULT_INTERVAL_S: f64 = 1.0 / 120.0;

/// The conditioning state of one stream on one skeleton: checks, counters, filters and the
/// last good sample. Allocation-free per sample once the first sample has been accepted.
#[derive(Debug, Clone)]
pub struct Conditioner {
    config: ConditioningConfig,
    joints: usize,
    /// Sequence and capture time of the newest accepted sample.
    newest: Option<(u64, f64)>,
    /// Bit i set: sequence `newest − i` was accepted.
    seen: u64,
    /// Rotations of the newest accepted sample before filtering (for the speed check).
    raw_rotations: Vec<Quat>,
    /// The last positive interval between accepted samples, seconds.
    interval_s: f64,
    rotation_filters: Vec<OneEuroRotation>,
    root_filter: Option<OneEuroFilter<Vec3>>,
    latest: Option<Sample>,
    counters: ConditionCounters,
}

impl Conditioner {
    /// A conditioner for samples on a skeleton of `joints` joints.
    pub fn new(joints: usize, config: ConditioningConfig) -> Self {
        Self {
            config,
            joints,
            newest: None,
            seen: 0,
            raw_rotations: Vec::with_capacity(joints),
            interval_s: DEFAULT_INTERVAL_S,
            rotation_filters: config
                .filter
                .map(|f| vec![OneEuroRotation::new(f); joints])
                .unwrap_or_default(),
            root_filter: config.filter.map(OneEuroFilter::new),
            latest: None,
            counters: ConditionCounters::default(),
        }
    }

    /// The settings.
    pub fn config(&self) -> &ConditioningConfig {
        &self.config
    }

    /// Counts so far (the source's fields are zero; [`Conditioned`](crate::Conditioned) fills
    /// them in).
    pub fn counters(&self) -> ConditionCounters {
        self.counters
    }

    /// The last accepted sample after filtering — held until a better one arrives.
    pub fn latest(&self) -> Option<&Sample> {
        self.latest.as_ref()
    }

    /// Records a poll that accepted nothing new while a good sample is held.
    pub fn note_empty_poll(&mut self) {
        if self.latest.is_some() {
            self.counters.held_polls += 1;
        }
    }

    /// Whether `sample` would be accepted at `now_s`, and if not why. Checks run in a fixed
    /// order and the first failure is the reason: joint set, finiteness, unit quaternions,
    /// capture volume, sequence, freshness, angular speed. A fresh sample more than [`RESTART_BEHIND`] behind
    /// the newest is a sender restart and is accepted as a new start.
    pub fn check(&self, sample: &Sample, now_s: f64) -> Result<(), Rejection> {
        let pose = &sample.pose;
        if pose.translations.len() != self.joints || pose.rotations.len() != self.joints {
            return Err(Rejection::WrongJointSet);
        }
        if !pose.is_finite() || !sample.capture_time_s.is_finite() {
            return Err(Rejection::NonFinite);
        }
        let tolerance = self.config.unit_quaternion_tolerance;
        if pose
            .rotations
            .iter()
            .any(|q| (q.length() - 1.0).abs() > tolerance)
        {
            return Err(Rejection::NonUnitQuaternion);
        }
        let half_extent_units = self.config.capture_volume_half_extent_m
            / self.config.metres_per_unit.max(f32::MIN_POSITIVE);
        if pose
            .translations
            .first()
            .is_some_and(|root| root.abs().max_element() > half_extent_units)
        {
            return Err(Rejection::OutsideCaptureVolume);
        }
        if let Some((newest, newest_time_s)) = self.newest {
            if sample.sequence <= newest {
                let behind = newest - sample.sequence;
                let fresh = (now_s - sample.capture_time_s).abs() <= self.config.freshness_window_s;
                if behind > RESTART_BEHIND && fresh {
                    // The sender restarted: start over from this sample (see `accept`).
                    return Ok(());
                }
                let seen = behind < SEEN_WINDOW && self.seen & (1 << behind) != 0;
                return Err(if seen {
                    Rejection::Duplicate
                } else {
                    Rejection::OutOfOrder
                });
            }
            if (now_s - sample.capture_time_s).abs() > self.config.freshness_window_s {
                return Err(Rejection::Stale);
            }
            let rejects = self.config.angular_speed_policy == AngularSpeedPolicy::RejectSample;
            let dt = sample.capture_time_s - newest_time_s;
            if rejects && let Some(max_angle) = self.max_plausible_angle(dt) {
                let too_fast = self
                    .raw_rotations
                    .iter()
                    .zip(&pose.rotations)
                    .any(|(a, b)| a.angle_between(*b) > max_angle);
                if too_fast {
                    return Err(Rejection::AngularSpeed);
                }
            }
        } else if (now_s - sample.capture_time_s).abs() > self.config.freshness_window_s {
            return Err(Rejection::Stale);
        }
        Ok(())
    }

    /// The largest plausible rotation of a joint over `dt` seconds; `None` when capture times
    /// do not advance (they carry no speed information then).
    fn max_plausible_angle(&self, dt: f64) -> Option<f32> {
        (dt > 0.0).then(|| (f64::from(self.config.max_angular_speed_rad_per_s) * dt) as f32)
    }

    /// Checks `sample` at `now_s`; accepts it (counting, filtering, and holding it as the
    /// latest) or counts the rejection. Returns the filtered sample when accepted.
    pub fn offer(&mut self, sample: &Sample, now_s: f64) -> Result<&Sample, Rejection> {
        if let Err(rejection) = self.check(sample, now_s) {
            self.counters.count(rejection);
            tracing::trace!(sequence = sample.sequence, %rejection, "rejected sample");
            return Err(rejection);
        }
        self.accept(sample);
        self.latest.as_ref().ok_or(Rejection::WrongJointSet)
    }

    fn accept(&mut self, sample: &Sample) {
        self.counters.accepted += 1;
        if self
            .newest
            .is_some_and(|(newest, _)| sample.sequence <= newest)
        {
            // A restarted sender: forget the old numbering, speed baseline and filter history.
            self.counters.sender_restarts += 1;
            self.newest = None;
            self.seen = 0;
            self.rotation_filters
                .iter_mut()
                .for_each(OneEuroRotation::reset);
            if let Some(root_filter) = &mut self.root_filter {
                root_filter.reset();
            }
        }
        let mut dt = DEFAULT_INTERVAL_S;
        let mut max_angle = None;
        if let Some((newest, newest_time_s)) = self.newest {
            max_angle = self.max_plausible_angle(sample.capture_time_s - newest_time_s);
            let step = sample.sequence - newest;
            self.counters.sequence_gaps = self.counters.sequence_gaps.saturating_add(step - 1);
            self.seen = if step >= SEEN_WINDOW {
                0
            } else {
                self.seen << step
            };
            let interval = sample.capture_time_s - newest_time_s;
            if interval > 0.0 {
                self.interval_s = interval;
            }
            dt = self.interval_s;
        }
        self.seen |= 1;
        self.newest = Some((sample.sequence, sample.capture_time_s));
        let hold = self.config.angular_speed_policy == AngularSpeedPolicy::HoldJoint;
        match max_angle {
            Some(max_angle) if hold => {
                // Offending joints keep their last good rotation, which stays the baseline.
                for (good, new) in self.raw_rotations.iter_mut().zip(&sample.pose.rotations) {
                    if good.angle_between(*new) > max_angle {
                        self.counters.held_joints += 1;
                    } else {
                        *good = *new;
                    }
                }
            }
            _ => {
                self.raw_rotations.clear();
                self.raw_rotations.extend_from_slice(&sample.pose.rotations);
            }
        }

        let latest = self.latest.get_or_insert_with(|| Sample {
            sequence: sample.sequence,
            capture_time_s: sample.capture_time_s,
            pose: Pose {
                translations: Vec::with_capacity(sample.pose.translations.len()),
                rotations: Vec::with_capacity(sample.pose.rotations.len()),
            },
        });
        latest.sequence = sample.sequence;
        latest.capture_time_s = sample.capture_time_s;
        latest.pose.translations.clear();
        latest
            .pose
            .translations
            .extend_from_slice(&sample.pose.translations);
        latest.pose.rotations.clear();
        latest.pose.rotations.extend_from_slice(&self.raw_rotations);
        let dt = dt as f32;
        if let (Some(root_filter), Some(root)) =
            (&mut self.root_filter, latest.pose.translations.first_mut())
        {
            *root = root_filter.filter(*root, dt);
        }
        for (filter, q) in self
            .rotation_filters
            .iter_mut()
            .zip(&mut latest.pose.rotations)
        {
            *q = filter.filter(*q, dt);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DT: f64 = 1.0 / 120.0;

    fn sample(sequence: u64, capture_time_s: f64, angle: f32) -> Sample {
        Sample {
            sequence,
            capture_time_s,
            pose: Pose {
                translations: vec![Vec3::new(0.0, 1.0, 0.0), Vec3::Y],
                rotations: vec![Quat::IDENTITY, Quat::from_rotation_z(angle)],
            },
        }
    }

    fn unfiltered() -> ConditioningConfig {
        ConditioningConfig {
            filter: None,
            ..ConditioningConfig::default()
        }
    }

    #[test]
    fn each_bad_sample_is_rejected_for_its_reason() {
        let mut c = Conditioner::new(2, unfiltered());
        assert!(c.offer(&sample(10, 1.0, 0.0), 1.0).is_ok());
        let mut wrong = sample(11, 1.0 + DT, 0.0);
        wrong.pose.rotations.pop();
        assert_eq!(
            c.offer(&wrong, 1.0 + DT).err(),
            Some(Rejection::WrongJointSet)
        );
        let mut nan = sample(11, 1.0 + DT, 0.0);
        nan.pose.translations[0].x = f32::NAN;
        assert_eq!(c.offer(&nan, 1.0 + DT).err(), Some(Rejection::NonFinite));
        let mut inf_time = sample(11, f64::INFINITY, 0.0);
        inf_time.capture_time_s = f64::INFINITY;
        assert_eq!(
            c.offer(&inf_time, 1.0 + DT).err(),
            Some(Rejection::NonFinite)
        );
        let mut long = sample(11, 1.0 + DT, 0.0);
        long.pose.rotations[1] = Quat::from_xyzw(0.0, 0.0, 0.0, 1.01);
        assert_eq!(
            c.offer(&long, 1.0 + DT).err(),
            Some(Rejection::NonUnitQuaternion)
        );
        assert_eq!(
            c.offer(&sample(10, 1.0, 0.0), 1.0 + DT).err(),
            Some(Rejection::Duplicate)
        );
        assert_eq!(
            c.offer(&sample(9, 1.0, 0.0), 1.0 + DT).err(),
            Some(Rejection::OutOfOrder)
        );
        assert_eq!(
            c.offer(&sample(11, 0.9, 0.0), 1.0 + DT).err(),
            Some(Rejection::Stale)
        );
        assert_eq!(
            c.offer(&sample(11, 1.2, 0.0), 1.0 + DT).err(),
            Some(Rejection::Stale)
        );
        // 1 rad in 1/120 s = 120 rad/s.
        assert_eq!(
            c.offer(&sample(11, 1.0 + DT, 1.0), 1.0 + DT).err(),
            Some(Rejection::AngularSpeed)
        );
        // 0.2 rad in 1/120 s = 24 rad/s: fine.
        assert!(
            c.offer(&sample(12, 1.0 + 2.0 * DT, 0.2), 1.0 + 2.0 * DT)
                .is_ok()
        );
        let n = c.counters();
        assert_eq!(
            (
                n.accepted,
                n.wrong_joint_set,
                n.non_finite,
                n.non_unit_quaternion
            ),
            (2, 1, 2, 1)
        );
        assert_eq!(
            (n.duplicate, n.out_of_order, n.stale, n.angular_speed),
            (1, 1, 2, 1)
        );
        assert_eq!(n.sequence_gaps, 1, "sequence 11 was never accepted");
        assert_eq!(n.rejected(), 9);
    }

    #[test]
    fn a_root_outside_the_capture_volume_is_rejected_and_counted() {
        // Metres: the default volume is ±1 km.
        let metres = ConditioningConfig {
            metres_per_unit: 1.0,
            ..unfiltered()
        };
        let mut c = Conditioner::new(2, metres);
        let mut far = sample(1, 1.0, 0.0);
        far.pose.translations[0] = Vec3::new(0.0, 1.0, 1e30);
        assert_eq!(
            c.offer(&far, 1.0).err(),
            Some(Rejection::OutsideCaptureVolume)
        );
        far.pose.translations[0] = Vec3::new(-1000.5, 1.0, 0.0);
        assert_eq!(
            c.offer(&far, 1.0).err(),
            Some(Rejection::OutsideCaptureVolume)
        );
        let mut edge = sample(2, 1.0, 0.0);
        edge.pose.translations[0] = Vec3::new(999.0, 1.0, -999.0);
        assert!(c.offer(&edge, 1.0).is_ok());
        assert_eq!(c.counters().outside_capture_volume, 2);
        assert_eq!(c.counters().rejected(), 2);
        // Centimetres and a ±10 m volume: ±1000 units.
        let centimetres = ConditioningConfig {
            metres_per_unit: 0.01,
            capture_volume_half_extent_m: 10.0,
            ..unfiltered()
        };
        let mut c = Conditioner::new(2, centimetres);
        let mut inside = sample(1, 1.0, 0.0);
        inside.pose.translations[0] = Vec3::new(999.0, 1.0, 0.0);
        assert!(c.offer(&inside, 1.0).is_ok());
        inside.sequence = 2;
        inside.pose.translations[0].x = 1001.0;
        assert_eq!(
            c.offer(&inside, 1.0).err(),
            Some(Rejection::OutsideCaptureVolume)
        );
    }

    #[test]
    fn a_forged_huge_sequence_does_not_overflow_the_gap_count() {
        let mut c = Conditioner::new(2, unfiltered());
        assert!(c.offer(&sample(0, 1.0, 0.0), 1.0).is_ok());
        assert!(
            c.offer(&sample(u64::MAX - 1, 1.0 + DT, 0.0), 1.0 + DT)
                .is_ok()
        );
        // A restart far behind, then another jump to the top.
        assert!(
            c.offer(&sample(0, 1.0 + 2.0 * DT, 0.0), 1.0 + 2.0 * DT)
                .is_ok()
        );
        assert!(
            c.offer(&sample(u64::MAX, 1.0 + 3.0 * DT, 0.0), 1.0 + 3.0 * DT)
                .is_ok()
        );
        assert_eq!(c.counters().sequence_gaps, u64::MAX);
    }

    #[test]
    fn late_packets_are_duplicates_only_if_accepted_before() {
        let mut c = Conditioner::new(2, unfiltered());
        for seq in [1, 2, 4, 5] {
            c.offer(&sample(seq, seq as f64 * DT, 0.0), seq as f64 * DT)
                .unwrap();
        }
        let now = 5.0 * DT;
        assert_eq!(
            c.offer(&sample(2, 2.0 * DT, 0.0), now).err(),
            Some(Rejection::Duplicate)
        );
        assert_eq!(
            c.offer(&sample(3, 3.0 * DT, 0.0), now).err(),
            Some(Rejection::OutOfOrder)
        );
        assert_eq!(c.counters().sequence_gaps, 1);
    }

    #[test]
    fn hold_joint_keeps_the_body_and_freezes_the_glitching_joint() {
        let config = ConditioningConfig {
            angular_speed_policy: AngularSpeedPolicy::HoldJoint,
            ..unfiltered()
        };
        let mut c = Conditioner::new(2, config);
        c.offer(&sample(1, 0.0, 0.1), 0.0).unwrap();
        // Joint 1 jumps by 2 rad in one frame; joint 0 (the root) moves plausibly.
        let mut glitch = sample(2, DT, 2.1);
        glitch.pose.rotations[0] = Quat::from_rotation_y(0.05);
        glitch.pose.translations[0].x = 0.5;
        let out = c.offer(&glitch, DT).unwrap();
        assert_eq!(out.pose.rotations[0], Quat::from_rotation_y(0.05));
        assert_eq!(out.pose.rotations[1], Quat::from_rotation_z(0.1), "held");
        assert_eq!(out.pose.translations[0].x, 0.5);
        // The held value stays the baseline: back near it is plausible again.
        let out = c.offer(&sample(3, 2.0 * DT, 0.12), 2.0 * DT).unwrap();
        assert!((out.pose.rotations[1].angle_between(Quat::IDENTITY) - 0.12).abs() < 1e-5);
        let n = c.counters();
        assert_eq!((n.accepted, n.angular_speed, n.held_joints), (3, 0, 1));
    }

    #[test]
    fn a_restarted_sender_is_followed_and_old_packets_are_not() {
        let mut c = Conditioner::new(2, unfiltered());
        for seq in 5000..5010 {
            let t = seq as f64 * DT;
            c.offer(&sample(seq, t, 0.0), t).unwrap();
        }
        let now = 5010.0 * DT;
        // Far behind but stale: an old packet, not a restart.
        let old = sample(10, now - 1.0, 0.0);
        assert_eq!(c.offer(&old, now).err(), Some(Rejection::OutOfOrder));
        // Far behind and fresh: the sender restarted its numbering.
        assert!(c.offer(&sample(3, now, 0.0), now).is_ok());
        assert!(c.offer(&sample(4, now + DT, 0.0), now + DT).is_ok());
        assert_eq!(
            c.offer(&sample(3, now, 0.0), now + DT).err(),
            Some(Rejection::Duplicate)
        );
        let n = c.counters();
        assert_eq!((n.accepted, n.sender_restarts, n.sequence_gaps), (12, 1, 0));
    }

    #[test]
    fn the_last_good_sample_is_held() {
        let mut c = Conditioner::new(2, unfiltered());
        c.note_empty_poll();
        assert_eq!(c.counters().held_polls, 0, "nothing to hold yet");
        c.offer(&sample(1, 0.0, 0.1), 0.0).unwrap();
        let mut nan = sample(2, DT, 0.0);
        nan.pose.rotations[0] = Quat::from_xyzw(f32::NAN, 0.0, 0.0, 1.0);
        assert!(c.offer(&nan, DT).is_err());
        c.note_empty_poll();
        let held = c.latest().unwrap();
        assert_eq!(held.sequence, 1);
        assert!(held.pose.is_finite());
        assert_eq!(c.counters().held_polls, 1);
    }

    #[test]
    fn the_filter_smooths_accepted_samples() {
        let mut c = Conditioner::new(2, ConditioningConfig::default());
        c.offer(&sample(0, 0.0, 0.0), 0.0).unwrap();
        let out = c.offer(&sample(1, DT, 0.1), DT).unwrap();
        let angle = out.pose.rotations[1].angle_between(Quat::IDENTITY);
        assert!(angle > 0.0 && angle < 0.1, "filtered {angle}");
        let mut unfiltered = Conditioner::new(2, unfiltered());
        unfiltered.offer(&sample(0, 0.0, 0.0), 0.0).unwrap();
        let raw = unfiltered.offer(&sample(1, DT, 0.1), DT).unwrap();
        assert!((raw.pose.rotations[1].angle_between(Quat::IDENTITY) - 0.1).abs() < 1e-5);
    }
}
