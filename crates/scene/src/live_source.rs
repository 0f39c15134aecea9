//! A scene character driven live over the network: `Udp(port: …, skeleton: "…")` opens a
//! conditioned kdcap UDP receiver for the skeleton of a BVH file, `Vmc(port: …)` a conditioned
//! VMC (OSC) receiver for the humanoid skeleton (the stand-in's on Unity's bone names, which
//! VMC sends); both bound and filtered by the run's [`ReceiverAccess`] (loopback only unless
//! `kdcap run --bind/--allow-sender`; the streams are unauthenticated). Roots outside the
//! capture volume are rejected.
//!
//! The UDP receiver puts the sender's timestamps on the simulation clock (offset estimation),
//! the VMC one stamps each frame with the poll's time, so a run with a live source must follow
//! the wall clock ([`crate::SourceSpec::is_live`]; the GUI does, and `kdcap run --headless`
//! paces its steps to it). Until the stream's first good sample arrives the character holds
//! the skeleton's start pose (the BVH file's first frame, the stand-in's first pose).

use std::path::Path;

use kdcap_mocap::naming::Convention;
use kdcap_mocap::udp::UdpReceiver;
use kdcap_mocap::vmc::{VmcConfig, VmcReceiver};
use kdcap_mocap::{
    ClockSync, ConditionCounters, Conditioned, ConditioningConfig, LiveSource, Pose,
    ReceiverAccess, Sample, SampleBuffer, Skeleton, SourceCounters, UnitScale, read_bvh_file,
};

use crate::{OpenedSource, SceneError};

/// A live source that yields a start pose at its first poll if the stream has nothing yet.
struct WithStartPose<S> {
    inner: Conditioned<S>,
    start: Option<Pose>,
}

impl<S: LiveSource> LiveSource for WithStartPose<S> {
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

    fn loop_seams(&self) -> u64 {
        self.inner.loop_seams()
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

/// The humanoid skeleton a `Vmc` source drives, with a pose to start from: the stand-in's
/// default performance on Unity's humanoid bone names (as VMC sends them), in metres, at
/// 120 Hz. Its first frame is the pose a character holds until the stream begins.
pub fn vmc_humanoid_clip() -> Result<kdcap_mocap::Clip, SceneError> {
    let built_in = |reason: String| SceneError::Source {
        path: "the built-in humanoid skeleton (standin:default on Unity bone names)".into(),
        reason,
    };
    kdcap_performer::Performance::builtin("default", kdcap_performer::DEFAULT_HEIGHT_M)
        .map_err(|e| built_in(e.to_string()))?
        .clip_on(Convention::Unity, kdcap_performer::DEFAULT_RATE_HZ)
        .map_err(|e| built_in(e.to_string()))
}

/// Opens a VMC receiver on `port` (address and senders from `access`) for the humanoid
/// skeleton: the stand-in's default performance on Unity's bone names, in metres.
pub(crate) fn open_vmc(port: u16, access: &ReceiverAccess) -> Result<OpenedSource, SceneError> {
    let source_error = |reason: String| SceneError::Source {
        path: format!("Vmc(port: {port})").into(),
        reason,
    };
    let clip = vmc_humanoid_clip()?;
    let start = clip.pose(0);
    let addr = access.socket_addr(port);
    let receiver = VmcReceiver::bind(addr, clip.skeleton().clone(), VmcConfig::default())
        .map_err(|e| source_error(format!("cannot receive VMC on UDP {addr}: {e}")))?
        .allowing(access.senders().clone());
    Ok(OpenedSource {
        source: Box::new(WithStartPose {
            inner: Conditioned::new(receiver, ConditioningConfig::default()),
            start: Some(start),
        }),
        metres_per_unit: 1.0,
        // A live stream has no end; one pass is the stand-in performance's length.
        duration_s: clip.frame_time_s() * clip.frame_count().saturating_sub(1) as f64,
        reference_frames_skipped: 0,
    })
}
