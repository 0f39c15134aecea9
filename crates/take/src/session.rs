//! Recording a scene run and replaying a take: the two entry points of `kdcap run --record`
//! and `kdcap replay`.

use std::path::{Path, PathBuf};

use kdcap_scene::{
    CommandList, OpenedSource, Report, Run, RunOptions, Scene, World, open_scene_sources,
};

use crate::integrity::{
    Extent, Integrity, MAX_COMMANDS_BYTES, MAX_RON_BYTES, read_limited, read_vouched,
};
use crate::manifest::{RecordedCommand, TakeManifest, parse_ron};
use crate::recorder::{TakeRecorder, TakeSetup, TakeSummary};
use crate::samples::{RecordedSource, SamplesFile};
use crate::{BvhUnits, TakeError, Timecode};

/// A finished run, with or without a take.
#[derive(Debug)]
pub struct RunOutcome {
    /// The world as the run left it.
    pub world: World,
    /// The run's report.
    pub report: Report,
    /// The take written, or the error that stopped its recording (the run itself went on);
    /// `None` without recording.
    pub take: Option<Result<TakeSummary, TakeError>>,
    /// A replay's: the start timecode of the take replayed (`None` for a take recorded before
    /// takes carried one, or killed before its rate was known); a recording's: its own.
    pub start_timecode: Option<Timecode>,
}

/// What a replay changes.
#[derive(Debug, Clone, Default)]
pub struct ReplayChanges {
    /// Gain overrides applied after the take's own `--set`.
    pub set: Option<String>,
    /// Commands in place of the take's.
    pub commands: Option<CommandList>,
    /// Record the replay as a new take here.
    pub record: Option<PathBuf>,
    /// Whether the take's files must match their SHA-256 (`kdcap replay --force` trusts them).
    pub integrity: Integrity,
    /// The length unit of the new take's BVH files, in place of the take's.
    pub bvh_units: Option<BvhUnits>,
}

/// A take folder read back.
#[derive(Debug, Clone)]
pub struct TakeContents {
    /// `run.ron`.
    pub manifest: TakeManifest,
    /// `scene.ron`, as text.
    pub scene_text: String,
    /// `inputs/<character>.samples` per character, in scene order.
    pub samples: Vec<SamplesFile>,
    /// `commands.ron`.
    pub commands: Vec<RecordedCommand>,
}

impl TakeContents {
    /// Reads the take folder `dir` (a take cut short reads back up to its last flush), every
    /// file checked against its SHA-256 in `run.ron`.
    pub fn read(dir: &Path) -> Result<Self, TakeError> {
        Self::read_with(dir, Integrity::Verify)
    }

    /// [`TakeContents::read`], the files checked or trusted as `integrity` says. Every file
    /// name stays inside `dir` and every file has a size limit, checked or not.
    pub fn read_with(dir: &Path, integrity: Integrity) -> Result<Self, TakeError> {
        let manifest_path = dir.join("run.ron");
        let manifest = TakeManifest::parse(
            &utf8(read_limited(&manifest_path, MAX_RON_BYTES)?, &manifest_path)?,
            &manifest_path,
        )?;
        let read = |name: &str, limit: (u64, Extent)| {
            read_vouched(dir, name, limit, &manifest.files, integrity).map(|b| (dir.join(name), b))
        };
        let (scene_path, scene_bytes) = read("scene.ron", (MAX_RON_BYTES, Extent::Exact))?;
        let scene_text = utf8(scene_bytes, &scene_path)?;
        let (commands_path, commands_bytes) =
            read("commands.ron", (MAX_COMMANDS_BYTES, Extent::Exact))?;
        let commands = parse_ron(&utf8(commands_bytes, &commands_path)?, &commands_path)?;
        let samples = manifest
            .characters
            .iter()
            .map(|c| {
                let (path, bytes) = read(
                    &TakeManifest::samples_file(c),
                    (crate::MAX_SAMPLES_BYTES, Extent::Prefix),
                )?;
                SamplesFile::parse(&bytes, &path)
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self {
            manifest,
            scene_text,
            samples,
            commands,
        })
    }
}

/// Runs `scene_file` headless with `options` and `commands`, recording the take into
/// `record` where given. `on_error` hears of a write error at once; the run goes on.
pub fn run_scene(
    scene_file: &Path,
    options: &RunOptions,
    commands: &CommandList,
    record: Option<&Path>,
    on_error: impl FnMut(&TakeError) + Send + 'static,
) -> Result<RunOutcome, TakeError> {
    run_scene_with_units(
        scene_file,
        options,
        commands,
        record,
        BvhUnits::Source,
        on_error,
    )
}

/// [`run_scene`], the take's BVH files in `bvh_units`.
pub fn run_scene_with_units(
    scene_file: &Path,
    options: &RunOptions,
    commands: &CommandList,
    record: Option<&Path>,
    bvh_units: BvhUnits,
    on_error: impl FnMut(&TakeError) + Send + 'static,
) -> Result<RunOutcome, TakeError> {
    let mut setup = TakeSetup::for_run(scene_file, options, 0.0, &[])?;
    setup.bvh_units = bvh_units;
    let scene = Scene::parse_with(
        &setup.scene_text,
        scene_file,
        &setup.base_dir,
        options.path_rule,
    )?;
    let sources = open_scene_sources(&scene, options)?;
    let live = options.has_live_source(&scene);
    run_with_sources(
        &scene,
        setup,
        (options.seconds, live),
        sources,
        commands,
        record,
        on_error,
    )
}

/// Re-simulates the take in `dir` from its recorded inputs and commands, with `changes`.
/// Without changes the run is bit-identical to the recorded one.
pub fn replay_take(
    dir: &Path,
    changes: &ReplayChanges,
    on_error: impl FnMut(&TakeError) + Send + 'static,
) -> Result<RunOutcome, TakeError> {
    let take = TakeContents::read_with(dir, changes.integrity)?;
    if take.manifest.is_empty() {
        return Err(TakeError::Empty {
            dir: dir.to_owned(),
        });
    }
    let manifest = &take.manifest;
    let scene = Scene::parse_with(
        &take.scene_text,
        &dir.join("scene.ron"),
        &manifest.base_dir,
        manifest.options.path_rule(),
    )?;
    let mut options = manifest.options.clone();
    if let Some(set) = &changes.set {
        options.set = Some(match &options.set {
            Some(recorded) => format!("{recorded},{set}"),
            None => set.clone(),
        });
    }
    let sources = take
        .samples
        .into_iter()
        .map(|file| OpenedSource {
            metres_per_unit: file.header.metres_per_unit,
            duration_s: file.header.duration_s,
            // The recorded samples start after any reference frames the recording skipped.
            reference_frames_skipped: 0,
            source: Box::new(RecordedSource::new(file)),
        })
        .collect();
    let commands = changes
        .commands
        .clone()
        .unwrap_or_else(|| RecordedCommand::to_command_list(&take.commands));
    let setup = TakeSetup {
        scene_file: manifest.scene_file.clone(),
        scene_text: take.scene_text.clone(),
        base_dir: manifest.base_dir.clone(),
        options: options.clone(),
        seconds: 0.0,
        sources: Vec::new(),
        start_timecode: manifest.start_timecode,
        bvh_units: changes.bvh_units.unwrap_or(manifest.bvh_units),
    };
    let run_options = options.to_run(manifest.seconds);
    run_with_sources(
        &scene,
        setup,
        // A replay's sources are its recorded samples: nothing live, as fast as it goes.
        (run_options.seconds, false),
        sources,
        &commands,
        changes.record.as_deref(),
        on_error,
    )
}

/// The text of a file's `bytes`; not UTF-8 is a format error of `path`.
fn utf8(bytes: Vec<u8>, path: &Path) -> Result<String, TakeError> {
    String::from_utf8(bytes).map_err(|e| {
        TakeError::format(
            path,
            format!("not UTF-8 text (byte {})", e.utf8_error().valid_up_to()),
        )
    })
}

/// Runs `scene` on `sources` for `seconds` (default: the longest source), paced to the wall
/// clock when `live`; recorded into `record`.
fn run_with_sources(
    scene: &Scene,
    mut setup: TakeSetup,
    (seconds, live): (Option<f64>, bool),
    sources: Vec<OpenedSource>,
    commands: &CommandList,
    record: Option<&Path>,
    on_error: impl FnMut(&TakeError) + Send + 'static,
) -> Result<RunOutcome, TakeError> {
    setup.sources = sources
        .iter()
        .map(|s| (s.metres_per_unit, s.duration_s))
        .collect();
    let mut options = setup.options.to_run(0.0);
    options.seconds = seconds;
    let mut world = World::from_scene_with_sources(scene, &options, sources)?;
    commands.check(&world)?;
    let seconds = seconds.unwrap_or_else(|| world.longest_source_s());
    setup.seconds = seconds;
    let Some(dir) = record else {
        let report = Run::for_seconds(seconds)
            .commands(commands)
            .paced(live)
            .on(&mut world);
        return Ok(RunOutcome {
            world,
            report,
            take: None,
            start_timecode: setup.start_timecode,
        });
    };
    let mut recorder = TakeRecorder::create(dir, &setup, &world)?;
    recorder.set_error_handler(on_error);
    let report = Run::for_seconds(seconds)
        .commands(commands)
        .observer(&mut recorder)
        .paced(live)
        .on(&mut world);
    let start_timecode = recorder.start_timecode();
    let take = recorder.finish(&report);
    Ok(RunOutcome {
        world,
        report,
        take: Some(take),
        start_timecode,
    })
}
