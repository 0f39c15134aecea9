//! The live source a remote actor's character is driven by on the server: fed through a
//! bounded channel by the network side, conditioned on the server's wall clock, handed to the
//! simulation on its own clock.

use std::sync::mpsc::{Receiver, SyncSender, TrySendError};
use std::sync::{Arc, Mutex, PoisonError};

use kdcap_mocap::{
    ConditionCounters, Conditioner, ConditioningConfig, LiveSource, Sample, SampleBuffer, Skeleton,
    monotonic_now_s,
};

/// Samples queued between the network and the simulation per character at most (about 4 s
/// at 120 Hz); more are dropped and counted.
pub const UPLINK_QUEUE: usize = 512;

/// Ages kept for the percentiles at most.
const MAX_AGES_KEPT: usize = 200_000;

/// What a [`NetSource`] tells the network side after every poll.
#[derive(Debug, Clone, Default)]
pub(crate) struct SourceStats {
    /// Conditioning counts, cumulative over restarts.
    pub(crate) conditioning: ConditionCounters,
    /// Capture → the step that used the sample, seconds on the server's clock, per accepted sample.
    pub(crate) step_ages_s: Vec<f64>,
}

/// What the network side sends a character's source.
#[derive(Debug)]
pub(crate) enum Uplink {
    /// A sample, capture time on the server's clock.
    Sample(Sample),
    /// A new client took the character over: its numbering starts afresh.
    Restart,
}

/// The sending half, kept by the network side.
#[derive(Debug, Clone)]
pub(crate) struct UplinkSender(SyncSender<Uplink>);

impl UplinkSender {
    /// Queues `uplink`; `false` when the queue is full (the sample is dropped).
    pub(crate) fn offer(&self, uplink: Uplink) -> bool {
        // Disconnected: the simulation has ended, nothing to drive any more (not a drop).
        !matches!(self.0.try_send(uplink), Err(TrySendError::Full(_)))
    }
}

/// A [`LiveSource`] fed by the network: each poll drains the queue, conditions every sample
/// at the server's wall-clock time (freshness, order, plausibility, One Euro filter) and
/// hands the accepted ones on with their capture times moved onto the simulation clock
/// (same age). When nothing arrives the character keeps its last targets.
#[derive(Debug)]
pub struct NetSource {
    name: String,
    skeleton: Skeleton,
    receiver: Receiver<Uplink>,
    config: ConditioningConfig,
    conditioner: Conditioner,
    stats: Arc<Mutex<SourceStats>>,
    /// Counters of conditioners replaced at restarts.
    earlier: ConditionCounters,
}

impl NetSource {
    /// A source for a character on `skeleton`, and the sender that feeds it; `stats`
    /// receives the conditioning counts and sample ages after every poll.
    pub(crate) fn new(
        name: String,
        skeleton: Skeleton,
        config: ConditioningConfig,
        stats: Arc<Mutex<SourceStats>>,
    ) -> (Self, UplinkSender) {
        let (sender, receiver) = std::sync::mpsc::sync_channel(UPLINK_QUEUE);
        let conditioner = Conditioner::new(skeleton.joint_count(), config);
        (
            Self {
                name,
                skeleton,
                receiver,
                config,
                conditioner,
                stats,
                earlier: ConditionCounters::default(),
            },
            UplinkSender(sender),
        )
    }

    fn total(&self) -> ConditionCounters {
        let a = self.earlier;
        let b = self.conditioner.counters();
        ConditionCounters {
            accepted: a.accepted + b.accepted,
            wrong_joint_set: a.wrong_joint_set + b.wrong_joint_set,
            non_finite: a.non_finite + b.non_finite,
            non_unit_quaternion: a.non_unit_quaternion + b.non_unit_quaternion,
            outside_capture_volume: a.outside_capture_volume + b.outside_capture_volume,
            duplicate: a.duplicate + b.duplicate,
            out_of_order: a.out_of_order + b.out_of_order,
            stale: a.stale + b.stale,
            angular_speed: a.angular_speed + b.angular_speed,
            held_joints: a.held_joints + b.held_joints,
            sender_restarts: a.sender_restarts + b.sender_restarts,
            sequence_gaps: a.sequence_gaps + b.sequence_gaps,
            held_polls: a.held_polls + b.held_polls,
            ..ConditionCounters::default()
        }
    }
}

impl LiveSource for NetSource {
    fn name(&self) -> &str {
        &self.name
    }

    fn skeleton(&self) -> &Skeleton {
        &self.skeleton
    }

    fn poll(&mut self, now_s: f64, out: &mut SampleBuffer) {
        let wall_s = monotonic_now_s();
        let mut accepted = false;
        let mut stats = self.stats.lock().unwrap_or_else(PoisonError::into_inner);
        while let Ok(uplink) = self.receiver.try_recv() {
            match uplink {
                Uplink::Restart => {
                    self.earlier = self.total();
                    // Keep holding the last pose until the new client's first good sample.
                    self.conditioner = Conditioner::new(self.skeleton.joint_count(), self.config);
                }
                Uplink::Sample(sample) => {
                    if let Ok(good) = self.conditioner.offer(&sample, wall_s) {
                        accepted = true;
                        if stats.step_ages_s.len() < MAX_AGES_KEPT {
                            stats.step_ages_s.push(wall_s - good.capture_time_s);
                        }
                        out.push_with(|sample| {
                            sample.clone_from(good);
                            sample.capture_time_s = now_s - (wall_s - good.capture_time_s);
                        });
                    }
                }
            }
        }
        if !accepted {
            self.conditioner.note_empty_poll();
        }
        stats.conditioning = self.total();
    }
}

#[cfg(test)]
mod tests {
    use glam::{Quat, Vec3};
    use kdcap_mocap::{Joint, Pose};

    use super::*;

    fn skeleton() -> Skeleton {
        Skeleton {
            joints: vec![Joint {
                name: "Hips".into(),
                parent: None,
                offset: Vec3::ZERO,
                channels: vec![],
                end_site: None,
            }],
        }
    }

    fn sample(sequence: u64, capture_time_s: f64) -> Uplink {
        Uplink::Sample(Sample {
            sequence,
            capture_time_s,
            pose: Pose {
                translations: vec![Vec3::ZERO],
                rotations: vec![Quat::IDENTITY],
            },
        })
    }

    #[test]
    fn fresh_samples_pass_on_the_simulation_clock_and_stale_ones_are_counted() {
        let stats = Arc::new(Mutex::new(SourceStats::default()));
        let config = ConditioningConfig {
            filter: None,
            ..ConditioningConfig::default()
        };
        let (mut source, sender) = NetSource::new("n".into(), skeleton(), config, stats.clone());
        let now = monotonic_now_s();
        assert!(sender.offer(sample(1, now - 0.01)));
        assert!(sender.offer(sample(2, now - 10.0)));
        let mut out = SampleBuffer::new();
        source.poll(100.0, &mut out);
        assert_eq!(out.len(), 1);
        let age = 100.0 - out[0].capture_time_s;
        assert!(age > 0.009 && age < 0.5, "{age}");
        assert_eq!(stats.lock().unwrap().conditioning.stale, 1);
        let ages = stats.lock().unwrap().step_ages_s.clone();
        assert!(
            ages.len() == 1 && ages[0] > 0.009 && ages[0] < 0.5,
            "{ages:?}"
        );
        // A restart accepts a new client's numbering from 0; the counts carry over.
        assert!(sender.offer(Uplink::Restart));
        assert!(sender.offer(sample(0, monotonic_now_s())));
        out.clear();
        source.poll(101.0, &mut out);
        assert_eq!(out.len(), 1);
        let c = stats.lock().unwrap().conditioning;
        assert_eq!((c.accepted, c.stale, c.out_of_order), (2, 1, 0));
    }

    #[test]
    fn a_full_queue_refuses() {
        let (_source, sender) = NetSource::new(
            "n".into(),
            skeleton(),
            ConditioningConfig::default(),
            Arc::default(),
        );
        let refused = (0..UPLINK_QUEUE as u64 + 5)
            .filter(|&k| !sender.offer(sample(k, 0.0)))
            .count();
        assert_eq!(refused, 5);
    }
}
