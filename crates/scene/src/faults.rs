//! Fault injection for live sources: a [`LiveSource`] wrapper that spoils samples on a fixed
//! schedule — NaN values, poses for another joint set, non-unit quaternions — and stalls the
//! stream for a while, to check that nothing of it reaches the simulation (`kdcap soak`, tests).
//!
//! ```
//! use kdcap_scene::{FaultPlan, FaultInjector};
//! let plan = FaultPlan::default();
//! assert!(plan.stall_every_s > plan.stall_s);
//! ```

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use glam::Quat;
use kdcap_mocap::{ConditionCounters, LiveSource, Sample, SampleBuffer, Skeleton, SourceCounters};

/// What to spoil, and how often.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FaultPlan {
    /// Samples before this time (on the poll clock) pass untouched, seconds.
    pub clean_until_s: f64,
    /// Every n-th sample gets a NaN rotation (0: never).
    pub nan_every: u64,
    /// Every n-th sample loses a joint (0: never).
    pub wrong_joint_set_every: u64,
    /// Every n-th sample gets a rotation of twice unit length (0: never).
    pub non_unit_every: u64,
    /// A stall starts this often, seconds (0: never).
    pub stall_every_s: f64,
    /// Each stall lasts this long: the source's samples are drained and dropped, seconds.
    pub stall_s: f64,
}

impl Default for FaultPlan {
    fn default() -> Self {
        Self {
            clean_until_s: 0.5,
            nan_every: 7,
            wrong_joint_set_every: 11,
            non_unit_every: 13,
            stall_every_s: 2.0,
            stall_s: 0.5,
        }
    }
}

/// How many faults were injected, shared with whoever wants to compare them with what the
/// simulation rejected.
#[derive(Debug, Default)]
pub struct InjectedFaults {
    /// Samples given a NaN rotation.
    pub nan: AtomicU64,
    /// Samples that lost a joint.
    pub wrong_joint_set: AtomicU64,
    /// Samples given a non-unit rotation.
    pub non_unit: AtomicU64,
    /// Samples dropped during stalls.
    pub stalled: AtomicU64,
}

impl InjectedFaults {
    /// The counts now: NaN, wrong joint set, non-unit, stalled.
    pub fn counts(&self) -> [u64; 4] {
        [
            self.nan.load(Ordering::Relaxed),
            self.wrong_joint_set.load(Ordering::Relaxed),
            self.non_unit.load(Ordering::Relaxed),
            self.stalled.load(Ordering::Relaxed),
        ]
    }
}

/// A live source whose samples are spoiled according to a [`FaultPlan`].
pub struct FaultInjector {
    inner: Box<dyn LiveSource>,
    plan: FaultPlan,
    seen: u64,
    injected: Arc<InjectedFaults>,
}

impl std::fmt::Debug for FaultInjector {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FaultInjector")
            .field("source", &self.inner.name())
            .field("plan", &self.plan)
            .finish_non_exhaustive()
    }
}

impl FaultInjector {
    /// Wraps `inner`; the counts of what was injected go to `injected`.
    pub fn new(inner: Box<dyn LiveSource>, plan: FaultPlan, injected: Arc<InjectedFaults>) -> Self {
        Self {
            inner,
            plan,
            seen: 0,
            injected,
        }
    }

    fn stalled_at(&self, now_s: f64) -> bool {
        let p = &self.plan;
        p.stall_every_s > 0.0 && now_s >= p.clean_until_s && now_s % p.stall_every_s < p.stall_s
    }

    fn spoil(&self, sample: &mut Sample) {
        let every = |n: u64| n > 0 && self.seen.is_multiple_of(n);
        let pose = &mut sample.pose;
        if every(self.plan.nan_every) {
            if let Some(q) = pose.rotations.first_mut() {
                *q = Quat::from_xyzw(f32::NAN, 0.0, 0.0, 1.0);
            }
            self.injected.nan.fetch_add(1, Ordering::Relaxed);
        } else if every(self.plan.wrong_joint_set_every) {
            pose.rotations.pop();
            pose.translations.pop();
            self.injected
                .wrong_joint_set
                .fetch_add(1, Ordering::Relaxed);
        } else if every(self.plan.non_unit_every) {
            if let Some(q) = pose.rotations.last_mut() {
                *q *= 2.0;
            }
            self.injected.non_unit.fetch_add(1, Ordering::Relaxed);
        }
    }
}

impl LiveSource for FaultInjector {
    fn name(&self) -> &str {
        self.inner.name()
    }

    fn skeleton(&self) -> &Skeleton {
        self.inner.skeleton()
    }

    fn poll(&mut self, now_s: f64, out: &mut SampleBuffer) {
        let start = out.len();
        self.inner.poll(now_s, out);
        if self.stalled_at(now_s) {
            self.injected
                .stalled
                .fetch_add((out.len() - start) as u64, Ordering::Relaxed);
            out.truncate(start);
            return;
        }
        if now_s >= self.plan.clean_until_s {
            for k in start..out.len() {
                self.seen += 1;
                self.spoil(&mut out[k]);
            }
        }
    }

    fn source_counters(&self) -> SourceCounters {
        self.inner.source_counters()
    }

    fn condition_counters(&self) -> Option<ConditionCounters> {
        self.inner.condition_counters()
    }

    fn loop_seams(&self) -> u64 {
        self.inner.loop_seams()
    }
}

/// `opened` with its source behind a [`FaultInjector`].
pub fn inject_faults(
    opened: crate::OpenedSource,
    plan: FaultPlan,
    injected: &Arc<InjectedFaults>,
) -> crate::OpenedSource {
    let inner = opened.source;
    crate::OpenedSource {
        source: Box::new(FaultInjector::new(inner, plan, Arc::clone(injected))),
        ..opened
    }
}
