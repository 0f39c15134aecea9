//! Takes from the GUI (`kdcap-take`). Record (R) starts a new take: the scene restarts from
//! its beginning — a take is re-simulated from its scene and its recorded inputs, so it has to
//! start where the scene does — and every step's polls, every scene command (grasps, objects,
//! gains, kinematic on/off) and the simulated motion go to the take folder until R again, when
//! the report is written.

use std::path::{Path, PathBuf};
use std::time::Instant;

use kdcap_scene::{
    RunOptions, Scene, StepTimes, TimedCommand, World, open_scene_sources, world_report,
};
use kdcap_take::{RecordedOptions, TakeManifest, TakeRecorder, TakeSetup};

/// Where takes come from and go to.
#[derive(Debug, Clone)]
pub struct TakeConfig {
    /// The scene file the GUI runs (copied into each take).
    pub scene_file: PathBuf,
    /// The scene's text when it is not to be read from `scene_file`: the built-in copy of the
    /// default scene, for a binary installed without the scenes folder.
    pub scene_text: Option<String>,
    /// The run options the GUI was started with.
    pub options: RunOptions,
    /// The folder takes are written under, one sub-folder per take.
    pub takes_dir: PathBuf,
}

/// A take being recorded.
pub(crate) struct ActiveTake {
    recorder: TakeRecorder,
    steps: u64,
    started: Instant,
    times: StepTimes,
}

/// The first `<takes_dir>/<scene>-NNN` that does not exist yet.
fn next_take_dir(takes_dir: &Path, scene: &str) -> PathBuf {
    (1..=u32::MAX)
        .map(|n| takes_dir.join(format!("{scene}-{n:03}")))
        .find(|dir| !dir.exists())
        .unwrap_or_else(|| takes_dir.join(scene))
}

impl TakeConfig {
    /// Builds the scene afresh and opens a take folder for it under `takes_dir`; returns the
    /// new world (at time 0) and the take.
    pub(crate) fn start(&self, scene_name: &str) -> Result<(World, ActiveTake), String> {
        let scene_text = match &self.scene_text {
            Some(text) => text.clone(),
            None => std::fs::read_to_string(&self.scene_file)
                .map_err(|e| format!("{}: {e}", self.scene_file.display()))?,
        };
        let base = self.scene_file.parent().unwrap_or(Path::new(""));
        let base_dir = std::path::absolute(base).map_err(|e| format!("{}: {e}", base.display()))?;
        let scene = Scene::parse_with(
            &scene_text,
            &self.scene_file,
            &base_dir,
            self.options.path_rule,
        )
        .map_err(|e| e.to_string())?;
        let sources = open_scene_sources(&scene, &self.options).map_err(|e| e.to_string())?;
        let setup = TakeSetup {
            scene_file: self.scene_file.clone(),
            scene_text,
            base_dir,
            options: RecordedOptions::from_run(&self.options),
            seconds: 0.0,
            sources: sources
                .iter()
                .map(|s| (s.metres_per_unit, s.duration_s))
                .collect(),
            start_timecode: None,
            bvh_units: kdcap_take::BvhUnits::Source,
        };
        let world = World::from_scene_with_sources(&scene, &self.options, sources)
            .map_err(|e| e.to_string())?;
        let dir = next_take_dir(&self.takes_dir, scene_name);
        let recorder = TakeRecorder::create(&dir, &setup, &world).map_err(|e| e.to_string())?;
        Ok((
            world,
            ActiveTake {
                recorder,
                steps: 0,
                started: Instant::now(),
                times: StepTimes::new(),
            },
        ))
    }
}

impl ActiveTake {
    /// The take folder.
    pub(crate) fn dir(&self) -> &Path {
        self.recorder.dir()
    }

    /// The error that stopped the recording, if any.
    pub(crate) fn error(&self) -> Option<String> {
        self.recorder.error().map(ToString::to_string)
    }

    /// Records `world` after a step that took these times, microseconds.
    pub(crate) fn stepped(&mut self, world: &World, controller_us: f64, physics_us: f64) {
        self.steps += 1;
        self.times.push(controller_us, physics_us);
        self.recorder.record_step(world);
    }

    /// Records `command`, just applied to `world` (refused or not, as the headless runner
    /// does: a replay meets the same refusal).
    pub(crate) fn command(&mut self, world: &World, command: &TimedCommand) {
        self.recorder.record_command(world, command);
    }

    /// Writes the report and closes the take; says where it went or why it failed.
    pub(crate) fn finish(self, world: &World) -> Result<String, String> {
        let report = world_report(
            world,
            self.steps,
            self.started.elapsed().as_secs_f64(),
            &self.times,
        );
        let summary = self.recorder.finish(&report).map_err(|e| e.to_string())?;
        set_recorded_length(&summary.dir, report.sim_seconds)?;
        Ok(format!(
            "take written to {} ({:.1} s, {} commands)",
            summary.dir.display(),
            report.sim_seconds,
            summary.commands
        ))
    }
}

/// Writes the take's length into its `run.ron` (a GUI take's length is known only when it
/// ends; a replay runs that long).
fn set_recorded_length(dir: &Path, seconds: f64) -> Result<(), String> {
    let path = dir.join("run.ron");
    let fail = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let text = std::fs::read_to_string(&path).map_err(|e| fail(&e))?;
    let mut manifest: TakeManifest = ron::from_str(&text).map_err(|e| fail(&e))?;
    manifest.seconds = seconds;
    let text = ron::ser::to_string_pretty(&manifest, ron::ser::PrettyConfig::default())
        .map_err(|e| fail(&e))?;
    std::fs::write(&path, text).map_err(|e| fail(&e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn take_folders_are_numbered_from_the_first_free_one() {
        let dir = tempfile::tempdir().unwrap();
        assert_eq!(
            next_take_dir(dir.path(), "default"),
            dir.path().join("default-001")
        );
        std::fs::create_dir(dir.path().join("default-001")).unwrap();
        assert_eq!(
            next_take_dir(dir.path(), "default"),
            dir.path().join("default-002")
        );
    }
}
