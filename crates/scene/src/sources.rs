//! Opening a character's live source from its [`SourceSpec`].

use kdcap_mocap::{Clip, LiveSource, Sample, Skeleton, UnitScale, Wrap, read_bvh_file};
use kdcap_performer::{DEFAULT_HEIGHT_M, DEFAULT_RATE_HZ, Performance, Performer};

use crate::{SceneError, SourceSpec};

/// An opened source: the live source, metres per skeleton unit, and the length of one pass
/// through its performance (seconds).
pub struct OpenedSource {
    /// The source, polled with simulation time.
    pub source: Box<dyn LiveSource>,
    /// Metres per unit of the source's skeleton.
    pub metres_per_unit: f32,
    /// Length of the clip or script, seconds.
    pub duration_s: f64,
}

/// Opens `spec` (paths already resolved); `unit_scale` overrides a clip's detected scale.
pub fn open_source(spec: &SourceSpec, unit_scale: Option<f32>) -> Result<OpenedSource, SceneError> {
    match spec {
        SourceSpec::Performance(path) => {
            let performance =
                Performance::from_file(path, DEFAULT_HEIGHT_M).map_err(|e| SceneError::Source {
                    path: path.clone(),
                    reason: e.to_string(),
                })?;
            let duration_s = performance.duration_s();
            let name = path.file_name().map_or_else(
                || path.display().to_string(),
                |n| n.to_string_lossy().into_owned(),
            );
            Ok(OpenedSource {
                source: Box::new(Performer::new(name, performance, DEFAULT_RATE_HZ)),
                metres_per_unit: unit_scale.unwrap_or(1.0),
                duration_s,
            })
        }
        SourceSpec::Clip(path) => {
            let clip = read_bvh_file(path).map_err(|e| SceneError::Source {
                path: path.clone(),
                reason: e.to_string(),
            })?;
            let metres_per_unit = unit_scale
                .unwrap_or_else(|| UnitScale::detect(clip.skeleton()).metres_per_unit as f32);
            let name = path.file_name().map_or_else(
                || path.display().to_string(),
                |n| n.to_string_lossy().into_owned(),
            );
            let duration_s = clip.duration_s();
            Ok(OpenedSource {
                source: Box::new(SimClockPlayback::new(name, clip)),
                metres_per_unit,
                duration_s,
            })
        }
    }
}

/// A clip replayed on the caller's clock: frame k is captured at k × frame time, looping.
struct SimClockPlayback {
    name: String,
    clip: Clip,
    next_frame: u64,
}

impl SimClockPlayback {
    fn new(name: String, clip: Clip) -> Self {
        Self {
            name,
            clip,
            next_frame: 0,
        }
    }
}

impl LiveSource for SimClockPlayback {
    fn name(&self) -> &str {
        &self.name
    }

    fn skeleton(&self) -> &Skeleton {
        self.clip.skeleton()
    }

    fn poll(&mut self, now_s: f64, out: &mut Vec<Sample>) {
        if !now_s.is_finite() || now_s < 0.0 {
            return;
        }
        let frame_time = self.clip.frame_time_s();
        let last = (now_s / frame_time + 1e-9).floor() as u64;
        while self.next_frame <= last {
            let time = self.next_frame as f64 * frame_time;
            out.push(Sample {
                sequence: self.next_frame,
                capture_time_s: time,
                pose: self.clip.sample(time, Wrap::Loop),
            });
            self.next_frame += 1;
        }
    }
}
