//! A scene character driven live over the network: `Udp(port: …, skeleton: "…")` opens a
//! conditioned kdcap UDP receiver for the skeleton of a BVH file, bound and filtered by the
//! run's [`ReceiverAccess`] (loopback only unless `kdcap run --bind/--allow-sender`; the
//! stream is unauthenticated). Roots outside the capture volume are rejected.
//!
//! The receiver puts the sender's timestamps on the simulation clock (offset estimation), so a
//! live source is meant for real-time runs (the GUI); a headless run, faster than real time,
//! sees it stale. Until the stream's first good sample arrives the character holds the BVH
//! file's first frame.

use std::path::Path;

use kdcap_mocap::udp::UdpReceiver;
use kdcap_mocap::{
    ClockSync, ConditionCounters, Conditioned, ConditioningConfig, LiveSource, Pose,
    ReceiverAccess, Sample, SampleBuffer, Skeleton, SourceCounters, UnitScale, read_bvh_file,
};

use crate::{OpenedSource, SceneError};

/// A live source that yields a start pose at its first poll if the stream has nothing yet.
struct WithStartPose {
    inner: Conditioned<UdpReceiver>,
    start: Option<Pose>,
}

impl LiveSource for WithStartPose {
    fn name(&self) -> &str {
        self.inner.name()
    }

    fn skeleton(&self) -> &Skeleton {
        self.inner.skeleton()
    }

    fn poll(&mut self, now_s: f64, out: &mut SampleBuffer) {
        let before = out.len();
        self.inner.poll(now_s, out);
        if let Some(pose) = self.start.take()
            && out.len() == before
        {
            out.push(Sample {
                sequence: 0,
                capture_time_s: now_s,
                pose,
            });
        }
    }

    fn source_counters(&self) -> SourceCounters {
        self.inner.source_counters()
    }

    fn condition_counters(&self) -> Option<ConditionCounters> {
        self.inner.condition_counters()
    }
}

/// Opens a UDP receiver on `port` (address and senders from `access`) for the skeleton of the
/// BVH file `skeleton` (path resolved); `unit_scale` overrides the detected metres per unit.
pub(crate) fn open_udp(
    port: u16,
    skeleton: &Path,
    unit_scale: Option<f32>,
    access: &ReceiverAccess,
) -> Result<OpenedSource, SceneError> {
    let source_error = |reason: String| SceneError::Source {
        path: skeleton.to_owned(),
        reason,
    };
    let clip = read_bvh_file(skeleton).map_err(|e| source_error(e.to_string()))?;
    let metres_per_unit =
        unit_scale.unwrap_or_else(|| UnitScale::detect(clip.skeleton()).metres_per_unit as f32);
    let start = clip.pose(0);
    let addr = access.socket_addr(port);
    let receiver = UdpReceiver::bind(addr, clip.skeleton().clone(), ClockSync::EstimateOffset)
        .map_err(|e| source_error(format!("cannot receive on UDP {addr}: {e}")))?
        .allowing(access.senders().clone());
    let conditioning = ConditioningConfig {
        metres_per_unit,
        ..ConditioningConfig::default()
    };
    Ok(OpenedSource {
        source: Box::new(WithStartPose {
            inner: Conditioned::new(receiver, conditioning),
            start: Some(start),
        }),
        metres_per_unit,
        // A live stream has no end; one pass is the skeleton file's length (the default run).
        duration_s: clip.frame_time_s() * clip.frame_count().saturating_sub(1) as f64,
        reference_frames_skipped: 0,
    })
}
