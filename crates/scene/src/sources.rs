//! Opening a character's live source from its [`SourceSpec`].

use kdcap_mocap::{
    ClipPlayback, Conditioned, ConditioningConfig, LiveSource, ReceiverAccess, UnitScale,
    read_bvh_file, reference_frames::without_leading_reference_frames,
};
use kdcap_performer::{DEFAULT_HEIGHT_M, DEFAULT_RATE_HZ, Performance, Performer};

use crate::{SceneError, SourceSpec};

/// An opened source: the live source, metres per skeleton unit, and the length of one pass
/// through its performance (seconds; a clip's pass ends on its last frame).
pub struct OpenedSource {
    /// The source, polled with simulation time.
    pub source: Box<dyn LiveSource>,
    /// Metres per unit of the source's skeleton.
    pub metres_per_unit: f32,
    /// Length of the clip or script, seconds.
    pub duration_s: f64,
    /// T- or A-pose reference frames dropped from the start of a clip (they never reach the
    /// character, at any loop).
    pub reference_frames_skipped: usize,
}

/// How a scene's file sources are conditioned: every check that counts rejected samples, but
/// no filter (the targets stay the performance as recorded) and no angular-speed limit (a
/// loop's wrap is a real jump, which the character bridges).
pub(crate) fn file_source_conditioning() -> ConditioningConfig {
    ConditioningConfig {
        max_angular_speed_rad_per_s: f32::INFINITY,
        filter: None,
        ..ConditioningConfig::default()
    }
}

/// Opens `spec` (paths already resolved): file sources conditioned with every counting check
/// but no filter and no angular-speed limit, a `Udp` or `Vmc` stream with the live defaults
/// on loopback; `unit_scale` overrides a clip's detected scale.
pub fn open_source(spec: &SourceSpec, unit_scale: Option<f32>) -> Result<OpenedSource, SceneError> {
    open_source_with(spec, unit_scale, &ReceiverAccess::default())
}

/// [`open_source`] with a `Udp` or `Vmc` stream bound and filtered by `receivers`.
pub fn open_source_with(
    spec: &SourceSpec,
    unit_scale: Option<f32>,
    receivers: &ReceiverAccess,
) -> Result<OpenedSource, SceneError> {
    match spec {
        SourceSpec::StandIn(name) => performer_source(
            spec,
            Performance::builtin(name, DEFAULT_HEIGHT_M),
            format!("{name}.ron"),
            unit_scale,
        ),
        SourceSpec::Performance(path) => performer_source(
            spec,
            Performance::from_file(path, DEFAULT_HEIGHT_M),
            file_name(path),
            unit_scale,
        ),
        SourceSpec::Udp { port, skeleton } => {
            crate::live_source::open_udp(*port, skeleton, unit_scale, receivers)
        }
        SourceSpec::Vmc { port } => crate::live_source::open_vmc(*port, receivers),
        SourceSpec::Clip(path) => {
            let clip = read_bvh_file(path).map_err(|e| SceneError::Source {
                path: path.clone(),
                reason: e.to_string(),
            })?;
            let (clip, reference_frames_skipped) =
                without_leading_reference_frames(clip).map_err(|e| SceneError::Source {
                    path: path.clone(),
                    reason: e.to_string(),
                })?;
            let metres_per_unit = unit_scale
                .unwrap_or_else(|| UnitScale::detect(clip.skeleton()).metres_per_unit as f32);
            let name = file_name(path);
            // One pass ends on the last frame; the next poll would wrap to the first.
            let duration_s = clip.frame_time_s() * clip.frame_count().saturating_sub(1) as f64;
            Ok(OpenedSource {
                source: Box::new(Conditioned::new(
                    ClipPlayback::new(name, clip, 0.0, true),
                    file_source_conditioning(),
                )),
                metres_per_unit,
                duration_s,
                reference_frames_skipped,
            })
        }
    }
}

/// The path a source's errors name: its file, or `StandIn("name")`.
fn spec_path(spec: &SourceSpec) -> std::path::PathBuf {
    match spec {
        SourceSpec::Performance(path)
        | SourceSpec::Clip(path)
        | SourceSpec::Udp { skeleton: path, .. } => path.clone(),
        SourceSpec::StandIn(name) => format!("StandIn(\"{name}\")").into(),
        SourceSpec::Vmc { port } => format!("Vmc(port: {port})").into(),
    }
}

fn file_name(path: &std::path::Path) -> String {
    path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}

/// The stand-in performer playing `performance` (planned from `spec`), conditioned.
fn performer_source(
    spec: &SourceSpec,
    performance: Result<Performance, kdcap_performer::ScriptError>,
    name: String,
    unit_scale: Option<f32>,
) -> Result<OpenedSource, SceneError> {
    let performance = performance.map_err(|e| SceneError::Source {
        path: spec_path(spec),
        reason: e.to_string(),
    })?;
    let duration_s = performance.duration_s();
    Ok(OpenedSource {
        source: Box::new(Conditioned::new(
            Performer::new(name, performance, DEFAULT_RATE_HZ),
            file_source_conditioning(),
        )),
        metres_per_unit: unit_scale.unwrap_or(1.0),
        duration_s,
        reference_frames_skipped: 0,
    })
}
