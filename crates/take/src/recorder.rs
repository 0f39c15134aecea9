//! [`TakeRecorder`]: writes a take while a run goes on (a [`RunObserver`] for the headless
//! runner; the GUI calls [`TakeRecorder::record_step`] and [`TakeRecorder::record_command`]
//! itself).

use std::path::{Path, PathBuf};

use kdcap_mocap::{Pose, monotonic_now_s};
use kdcap_physics::CharacterSpec;
use kdcap_scene::{Report, RunObserver, TimedCommand, World};

use crate::bvh_stream::BvhStream;
use crate::frame_grid::FrameGrid;
use crate::gltf_out::{GltfCharacter, TakeGltf};
use crate::integrity::FileDigest;
use crate::manifest::{
    RecordedCommand, TAKE_FORMAT, TakeCharacter, TakeManifest, file_stem, to_ron, write_atomically,
};
use crate::motion::MotionConverter;
use crate::samples::{SamplesWriter, SourceHeader};
use crate::{BvhUnits, RecordedOptions, TakeError, Timecode, timecode_fps, utc_seconds_of_day};

/// Simulated seconds between flushes at most.
pub const FLUSH_SIM_S: f64 = 0.5;
/// Wall-clock seconds between flushes at most (whichever of the two comes first).
pub const FLUSH_WALL_S: f64 = 0.5;

/// What a take needs to know besides the world: the scene file, how it was run, and the
/// sources' units and lengths.
#[derive(Debug, Clone)]
pub struct TakeSetup {
    /// The scene file's path (for `run.ron`).
    pub scene_file: PathBuf,
    /// The scene file's text (copied to `scene.ron` byte for byte).
    pub scene_text: String,
    /// The folder the scene's relative paths resolve against.
    pub base_dir: PathBuf,
    /// The run options in effect.
    pub options: RecordedOptions,
    /// Simulated seconds the run is asked for.
    pub seconds: f64,
    /// Per character in scene order: metres per skeleton unit (before the character's
    /// scale) and the length of one pass through its source, seconds.
    pub sources: Vec<(f32, f64)>,
    /// The take's start timecode where it is given (a replay keeps its take's); `None`: the
    /// UTC time of day when the recorder is created, at the take's rate once known.
    pub start_timecode: Option<Timecode>,
    /// The length unit of the take's BVH files.
    pub bvh_units: BvhUnits,
}

impl TakeSetup {
    /// The setup of a run of the scene file `scene_file` (read again here for its copy) with
    /// `options` for `seconds`, whose characters' sources are `sources` — call it before
    /// [`kdcap_scene::World::from_scene_with_sources`] takes them (the GUI builds its world
    /// this way to record a take from its start).
    pub fn for_run(
        scene_file: &Path,
        options: &kdcap_scene::RunOptions,
        seconds: f64,
        sources: &[kdcap_scene::OpenedSource],
    ) -> Result<Self, TakeError> {
        let bytes =
            crate::integrity::read_limited(scene_file, kdcap_scene::MAX_SCENE_BYTES as u64)?;
        let scene_text = String::from_utf8(bytes)
            .map_err(|_| TakeError::format(scene_file, "not UTF-8 text"))?;
        // A bare file name's folder is the current one.
        let base = match scene_file.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        let base_dir = std::path::absolute(base).map_err(|e| TakeError::io(base, e))?;
        Ok(Self {
            scene_file: scene_file.to_owned(),
            scene_text,
            base_dir,
            options: RecordedOptions::from_run(options),
            seconds,
            sources: sources
                .iter()
                .map(|s| (s.metres_per_unit, s.duration_s))
                .collect(),
            start_timecode: None,
            bvh_units: BvhUnits::Source,
        })
    }
}

/// What a finished take holds.
#[derive(Debug, Clone, PartialEq)]
pub struct TakeSummary {
    /// The take folder.
    pub dir: PathBuf,
    /// BVH frames written per character, in scene order.
    pub frames: Vec<u64>,
    /// Bytes of samples written per character.
    pub sample_bytes: Vec<u64>,
    /// Commands recorded.
    pub commands: usize,
    /// Flushes done.
    pub flushes: u64,
}

struct CharacterTake {
    samples: SamplesWriter,
    bvh: BvhStream,
    converter: MotionConverter,
    /// The latest good input pose (for the joints no segment drives).
    input: Pose,
    grid: FrameGrid,
    out: Pose,
    /// The character's build (for the backlog written at the end).
    spec: CharacterSpec,
}

/// Writes a take folder incrementally; see the crate documentation for its layout.
///
/// Write errors never panic and never stop the simulation: the first one stops the
/// recording, goes to the error handler at once (default: `tracing::error!`) and is kept for
/// [`TakeRecorder::error`] and [`TakeRecorder::finish`].
pub struct TakeRecorder {
    dir: PathBuf,
    characters: Vec<CharacterTake>,
    gltf: TakeGltf,
    commands: Vec<RecordedCommand>,
    commands_written: Option<usize>,
    /// The digests of `scene.ron` and of `commands.ron` as last written.
    scene_digest: FileDigest,
    commands_digest: FileDigest,
    /// `run.ron`; its `seconds` follow the recording (rewritten at each flush).
    manifest: TakeManifest,
    /// Simulated time of the last step recorded, seconds.
    recorded_s: f64,
    /// Object keys due so far on the first character's grid.
    object_keys: u64,
    /// UTC seconds since midnight when the take started (its timecode's, in a replay).
    start_of_day_s: f64,
    dt_s: f64,
    last_flush_sim_s: f64,
    last_flush_wall_s: f64,
    flushes: u64,
    error: Option<TakeError>,
    on_error: Box<dyn FnMut(&TakeError) + Send>,
}

impl std::fmt::Debug for TakeRecorder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("TakeRecorder")
            .field("dir", &self.dir)
            .field("error", &self.error)
            .finish_non_exhaustive()
    }
}

fn write_manifest(dir: &Path, manifest: &TakeManifest) -> Result<(), TakeError> {
    let path = dir.join("run.ron");
    write_atomically(&path, &to_ron(manifest, &path)?)
}

fn create_dir(path: &Path) -> Result<(), TakeError> {
    std::fs::create_dir_all(path).map_err(|e| TakeError::io(path, e))
}

impl TakeRecorder {
    /// Creates the take folder `dir` for `world` (just built, not stepped yet): writes
    /// `scene.ron`, `run.ron`, `commands.ron`, the samples headers and the time-0 poll.
    /// Fails at once where the folder can't be created or written.
    pub fn create(dir: &Path, setup: &TakeSetup, world: &World) -> Result<Self, TakeError> {
        create_dir(dir)?;
        create_dir(&dir.join("inputs"))?;
        let mut names: Vec<TakeCharacter> = Vec::with_capacity(world.characters.len());
        for (i, c) in world.characters.iter().enumerate() {
            let stem = file_stem(&c.name, i, &names);
            names.push(TakeCharacter {
                name: c.name.clone(),
                file_stem: stem,
            });
        }
        let scene_copy = dir.join("scene.ron");
        std::fs::write(&scene_copy, &setup.scene_text)
            .map_err(|e| TakeError::io(&scene_copy, e))?;
        let scene_digest = FileDigest::of("scene.ron", setup.scene_text.as_bytes());
        let start_of_day_s = setup.start_timecode.map_or_else(
            || utc_seconds_of_day(std::time::SystemTime::now()),
            Timecode::seconds_of_day,
        );
        let manifest = TakeManifest {
            format: TAKE_FORMAT,
            scene_file: setup.scene_file.clone(),
            base_dir: setup.base_dir.clone(),
            seconds: setup.seconds,
            options: setup.options.clone(),
            characters: names.clone(),
            files: Vec::new(),
            start_timecode: setup.start_timecode,
            bvh_units: setup.bvh_units,
        };
        write_manifest(dir, &manifest)?;
        let mut characters = Vec::with_capacity(world.characters.len());
        for ((c, name), &(metres_per_unit, duration_s)) in
            world.characters.iter().zip(&names).zip(&setup.sources)
        {
            let spec = c.character.spec();
            let header = SourceHeader {
                name: c.source_name().to_owned(),
                metres_per_unit,
                duration_s,
                skeleton: spec.skeleton.clone(),
            };
            let samples_path = dir.join(TakeManifest::samples_file(name));
            let bvh_path = dir.join(format!("{}.bvh", name.file_stem));
            let mut bvh = BvhStream::create(&bvh_path, &spec.skeleton)?;
            bvh.set_start_of_day(start_of_day_s);
            bvh.set_length_scale(setup.bvh_units.factor(metres_per_unit));
            characters.push(CharacterTake {
                samples: SamplesWriter::create(&samples_path, &header)?,
                bvh,
                converter: MotionConverter::new(spec),
                input: kdcap_mocap::Pose::rest(&spec.skeleton),
                grid: FrameGrid::new(world.dt_s()),
                out: kdcap_mocap::Pose::rest(&spec.skeleton),
                spec: spec.clone(),
            });
        }
        let gltf_characters: Vec<GltfCharacter<'_>> = world
            .characters
            .iter()
            .zip(&names)
            .map(|(c, n)| GltfCharacter {
                name: &n.name,
                file_stem: &n.file_stem,
                spec: c.character.spec(),
            })
            .collect();
        let gltf = TakeGltf::create(dir, &gltf_characters)?;
        let mut recorder = Self {
            dir: dir.to_owned(),
            characters,
            gltf,
            commands: Vec::new(),
            commands_written: None,
            scene_digest,
            commands_digest: FileDigest::of("commands.ron", b""),
            manifest,
            recorded_s: world.time_s(),
            object_keys: 0,
            start_of_day_s,
            dt_s: world.dt_s(),
            last_flush_sim_s: world.time_s(),
            last_flush_wall_s: monotonic_now_s(),
            flushes: 0,
            error: None,
            on_error: Box::new(|e| tracing::error!("take recording stopped: {e}")),
        };
        recorder.record_polls(world)?;
        recorder.flush_now(false)?;
        Ok(recorder)
    }

    /// Calls `handler` with the first write error, at once (the CLI prints it).
    pub fn set_error_handler(&mut self, handler: impl FnMut(&TakeError) + Send + 'static) {
        self.on_error = Box::new(handler);
    }

    /// The take folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The error that stopped the recording, if any.
    pub fn error(&self) -> Option<&TakeError> {
        self.error.as_ref()
    }

    /// The take's start timecode: the UTC time of day it started at, at its rate (its first
    /// character's BVH rate), once that is known.
    pub fn start_timecode(&self) -> Option<Timecode> {
        self.manifest.start_timecode
    }

    /// UTC seconds since midnight when the take started (the start of its timecode's frame
    /// in a replay).
    pub fn start_time_of_day_s(&self) -> f64 {
        self.start_of_day_s
    }

    /// Whether the recording is still going (no error so far).
    pub fn is_recording(&self) -> bool {
        self.error.is_none()
    }

    /// Records `world` after a step: each character's poll and, where it delivered samples,
    /// a BVH frame of the simulated pose; flushes every [`FLUSH_SIM_S`] or [`FLUSH_WALL_S`].
    pub fn record_step(&mut self, world: &World) {
        if self.error.is_some() {
            return;
        }
        self.recorded_s = world.time_s();
        let result = self.record_polls(world);
        self.note(result);
        if self.error.is_some() {
            return;
        }
        let wall = monotonic_now_s();
        if world.time_s() - self.last_flush_sim_s >= FLUSH_SIM_S
            || wall - self.last_flush_wall_s >= FLUSH_WALL_S
        {
            self.last_flush_sim_s = world.time_s();
            self.last_flush_wall_s = wall;
            let result = self.flush_now(false);
            self.note(result);
        }
    }

    /// Records `command`, just applied to `world`.
    pub fn record_command(&mut self, world: &World, command: &TimedCommand) {
        if self.error.is_some() {
            return;
        }
        self.commands.push(RecordedCommand {
            step: world.physics.step_count(),
            at_s: world.time_s(),
            character: command.character.clone(),
            command: command.command.clone(),
        });
    }

    /// Writes everything still queued and `report.json`; returns what the take holds, or the
    /// error that stopped the recording.
    pub fn finish(self, report: &Report) -> Result<TakeSummary, TakeError> {
        self.finish_with(Some(report))
    }

    /// [`TakeRecorder::finish`] without a report (a recording stopped mid-run, where no
    /// report was made): no `report.json`.
    pub fn finish_without_report(self) -> Result<TakeSummary, TakeError> {
        self.finish_with(None)
    }

    fn finish_with(mut self, report: Option<&Report>) -> Result<TakeSummary, TakeError> {
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        self.close_grids();
        self.flush_now(true)?;
        if let Some(report) = report {
            let path = self.dir.join("report.json");
            std::fs::write(&path, format!("{}\n", report.to_json()))
                .map_err(|e| TakeError::io(&path, e))?;
        }
        Ok(TakeSummary {
            dir: self.dir.clone(),
            frames: self
                .characters
                .iter()
                .map(|c| c.bvh.frames_written())
                .collect(),
            sample_bytes: self
                .characters
                .iter()
                .map(|c| c.samples.bytes_written())
                .collect(),
            commands: self.commands.len(),
            flushes: self.flushes,
        })
    }

    fn note(&mut self, result: Result<(), TakeError>) {
        if let Err(e) = result {
            (self.on_error)(&e);
            self.error = Some(e);
        }
    }

    /// Records every character's latest poll and the frames due on its grid; the objects
    /// at time 0 and then on the first character's grid.
    fn record_polls(&mut self, world: &World) -> Result<(), TakeError> {
        let time_s = world.time_s();
        for (take, c) in self.characters.iter_mut().zip(&world.characters) {
            let (poll_s, samples) = c.last_poll();
            take.samples.record_poll(poll_s, samples);
            let joints = take.input.rotations.len();
            for s in samples {
                let good = s.pose.is_finite()
                    && s.pose.rotations.len() == joints
                    && s.pose.translations.len() == joints
                    && s.capture_time_s.is_finite();
                if good {
                    take.input.clone_from(&s.pose);
                    take.grid.note_sample(s);
                }
            }
            if take.grid.wants(time_s) {
                let bodies = c.character.poses(&world.physics);
                let spec = c.character.spec();
                let CharacterTake {
                    grid,
                    converter,
                    bvh,
                    out,
                    input,
                    ..
                } = take;
                grid.offer(time_s, &bodies, input, &mut |b, i| {
                    converter.convert_into(spec, b, i, out);
                    bvh.push(out);
                });
                if let Some(t) = grid.frame_time_s() {
                    bvh.set_frame_time(t);
                }
            }
        }
        let grid = self.characters.first().and_then(|c| c.grid.frame_time_s());
        let due = |k: u64| match grid {
            _ if k == 0 => true,
            Some(t) => k as f64 * t - 0.5 * self.dt_s <= time_s,
            None => false,
        };
        if due(self.object_keys) {
            while due(self.object_keys) {
                self.object_keys += 1;
            }
            self.gltf.record_objects(world)?;
        }
        Ok(())
    }

    /// Settles every grid and writes its backlog (the end of a take).
    fn close_grids(&mut self) {
        for take in &mut self.characters {
            let CharacterTake {
                grid,
                converter,
                bvh,
                out,
                spec,
                ..
            } = take;
            grid.close(&mut |b, i| {
                converter.convert_into(spec, b, i, out);
                bvh.push(out);
            });
            if let Some(t) = grid.frame_time_s() {
                bvh.set_frame_time(t);
            }
        }
    }

    /// Writes the inputs (samples, commands), then `run.ron` vouching for them, then the
    /// outputs (BVH, glTF): a kill between two of these leaves the outputs a flush behind
    /// the inputs a replay reads, never ahead of them.
    fn flush_now(&mut self, closing: bool) -> Result<(), TakeError> {
        let written_timecode = self.manifest.start_timecode;
        for c in &mut self.characters {
            c.samples.flush()?;
        }
        let mut files = vec![self.scene_digest.clone()];
        if self.commands_written != Some(self.commands.len()) {
            let path = self.dir.join("commands.ron");
            let text = to_ron(&self.commands, &path)?;
            write_atomically(&path, &text)?;
            self.commands_written = Some(self.commands.len());
            self.commands_digest = FileDigest::of("commands.ron", text.as_bytes());
        }
        files.push(self.commands_digest.clone());
        for (c, name) in self.characters.iter().zip(&self.manifest.characters) {
            files.push(c.samples.digest(&TakeManifest::samples_file(name)));
        }
        // The take's rate is its first character's BVH rate (the fallback a closing BVH
        // flush takes where its source told none).
        let rate = self
            .characters
            .first()
            .and_then(|c| c.bvh.frame_time_s().or(closing.then_some(self.dt_s)));
        if self.manifest.start_timecode.is_none()
            && let Some(t) = rate
        {
            self.manifest.start_timecode = timecode_fps(t)
                .and_then(|fps| Timecode::from_seconds_of_day(self.start_of_day_s, fps).ok());
        }
        // What run.ron vouches for is on disk before it.
        if self.manifest.seconds != self.recorded_s
            || self.manifest.files != files
            || self.manifest.start_timecode != written_timecode
        {
            self.manifest.seconds = self.recorded_s;
            self.manifest.files = files;
            write_manifest(&self.dir, &self.manifest)?;
        }
        for (i, c) in self.characters.iter_mut().enumerate() {
            let gltf = &mut self.gltf;
            c.bvh
                .flush_with(closing, self.dt_s, |frames, frame_time_s| {
                    gltf.push_frames(i, frames, frame_time_s);
                })?;
        }
        if let Some(t) = self.manifest.start_timecode {
            self.gltf.set_extras(serde_json::json!({
                "start_timecode": t.to_string(),
                "timecode_fps": t.fps(),
                "timecode_clock": "UTC time of day",
            }));
        }
        self.gltf.flush()?;
        self.flushes += 1;
        Ok(())
    }
}

impl RunObserver for TakeRecorder {
    fn command_applied(&mut self, world: &World, command: &TimedCommand) {
        self.record_command(world, command);
    }

    fn stepped(&mut self, world: &World) {
        self.record_step(world);
    }
}
