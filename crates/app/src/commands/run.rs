//! `kdcap run SCENE`: simulate a scene, headless (deterministic, on the simulation clock) or in
//! the GUI.

use std::path::{Path, PathBuf};

use clap::Args;
use indicatif::ProgressBar;
use kdcap::sim::{SkinSet, Snapshot, fill_world_view};
use kdcap::ui::gui_args::GuiArgs;
use kdcap::ui::screenshot::{self, ShotCamera};
use kdcap_kd::{DampingMode, GainPreset, Gains, ServoMode};
use kdcap_net::ClientSource;
use kdcap_scene::{
    CommandList, PathRule, Report, Run, RunObserver, RunOptions, Scene, SceneError, World,
    prepare_headless,
};

use super::default_scene::SceneSource;
use super::progress;

use crate::failure::{InputResult as _, bad_input};

/// The options of `kdcap run`.
#[derive(Args, Debug)]
pub struct RunArgs {
    /// The scene file (RON), e.g. scenes/giant.ron [default: the default scene, found next to
    /// the binary, in its install prefix or here, else the built-in copy].
    pub scene: Option<PathBuf>,
    /// A BVH clip that replaces the source of the next character in scene order (repeatable;
    /// shorthand for `--source clip:PATH`, after the `--source`s).
    #[arg(long = "clip", value_name = "PATH")]
    pub clips: Vec<PathBuf>,
    /// A source that replaces the source of the next character in scene order (repeatable),
    /// as `kdcap join` takes it: clip:FILE (BVH), standin:NAME|FILE (stand-in performer),
    /// udp:PORT (kdcap pose packets, on the skeleton of the character's scene source),
    /// vmc:PORT (VMC/OSC, on the humanoid skeleton). A run with udp: or vmc: follows the wall
    /// clock, headless too.
    #[arg(long = "source", value_name = "SOURCE", value_parser = parse_source)]
    pub sources: Vec<ClientSource>,
    /// Simulated seconds (default: one pass through the longest source).
    #[arg(long, value_name = "S", value_parser = super::number_args::parse_positive, allow_negative_numbers = true)]
    pub seconds: Option<f64>,
    /// Run without a window, as fast as possible, on the simulation clock alone.
    #[arg(long)]
    pub headless: bool,
    /// Gain overrides for every character, e.g. `kp=0,dp=0` (any of kp, dp, kq, dq).
    #[arg(long, value_name = "kp=…,dp=…,kq=…,dq=…")]
    pub set: Option<String>,
    /// A gain preset for every character: default, balloon, stapler, giant or glider.
    #[arg(long, value_name = "NAME", value_parser = parse_preset)]
    pub preset: Option<GainPreset>,
    /// Physics step in seconds (default: the scene's, 1/480).
    #[arg(long, value_name = "SECONDS", value_parser = super::number_args::parse_positive, allow_negative_numbers = true)]
    pub dt: Option<f64>,
    /// Servo integration: stable (default) or explicit (the paper's).
    #[arg(long, value_parser = parse_servo)]
    pub servo: Option<ServoMode>,
    /// Damping: relative (default, against the performance's velocity) or absolute (the paper's).
    #[arg(long, value_parser = parse_damping)]
    pub damping: Option<DampingMode>,
    /// Let the scene name assets outside its folder (absolute paths, `..` above it).
    #[arg(long)]
    pub allow_outside_paths: bool,
    /// Where live UDP sources (`Udp(port: …)` in the scene) listen and whom they hear.
    #[command(flatten)]
    pub receivers: super::receiver_args::ReceiverArgs,
    /// Write the report (JSON, fields in docs/report.md) to this file.
    #[arg(long, value_name = "PATH")]
    pub report: Option<PathBuf>,
    /// Timed commands (RON list of grasp/release per hand, kinematic on/off, gain changes),
    /// applied at step boundaries; headless only.
    #[arg(long, value_name = "FILE")]
    pub commands: Option<PathBuf>,
    /// Record the run as a take in this folder (inputs, commands, BVH per character, report;
    /// see `kdcap replay`); headless only.
    #[arg(long, value_name = "DIR")]
    pub record: Option<PathBuf>,
    /// The length unit of the take's BVH files: `source` (the input skeleton's, default) or
    /// `cm` (centimetres, for MotionBuilder).
    #[arg(long, value_enum, requires = "record")]
    pub bvh_units: Option<super::take::BvhUnitsArg>,
    /// Size of the headless `--screenshot` of the final frame, `WIDTHxHEIGHT` [default: 1280x720].
    #[arg(long, value_name = "WxH", value_parser = screenshot::parse_size, requires = "screenshot")]
    pub size: Option<(u32, u32)>,
    /// Camera of the headless `--screenshot` [default: orbit].
    #[arg(long, value_enum, requires = "screenshot")]
    pub camera: Option<ShotCamera>,
    /// The window's options; headless, `--screenshot` alone acts (the final frame).
    #[command(flatten)]
    pub gui: GuiArgs,
}

/// The headless `--screenshot`'s size without `--size`.
const DEFAULT_SHOT_SIZE: (u32, u32) = (1280, 720);

pub(super) fn parse_source(text: &str) -> Result<ClientSource, String> {
    text.parse()
}

fn parse_preset(s: &str) -> Result<GainPreset, String> {
    s.parse().map_err(|e: kdcap_kd::KdError| e.to_string())
}

fn parse_servo(s: &str) -> Result<ServoMode, String> {
    s.parse()
        .map_err(|e: kdcap_physics::UnknownServoForm| e.to_string())
}

fn parse_damping(s: &str) -> Result<DampingMode, String> {
    s.parse().map_err(|e: kdcap_kd::KdError| e.to_string())
}

impl RunArgs {
    /// The scene to run: the file given, or the default scene.
    pub fn scene_source(&self) -> SceneSource {
        self.scene
            .clone()
            .map_or_else(super::default_scene::default_scene, SceneSource::File)
    }

    /// The scene-independent run options; `--set` is checked here so a bad value fails before
    /// anything is built.
    pub fn options(&self) -> anyhow::Result<RunOptions> {
        if let Some(set) = &self.set {
            Gains::default()
                .with_overrides(set)
                .map_err(|e| bad_input(format!("--set: {e}")))?;
        }
        let options = RunOptions {
            clips: self.clips.clone(),
            sources: self
                .sources
                .iter()
                .map(ClientSource::scene_override)
                .collect(),
            seconds: self.seconds,
            preset: self.preset,
            set: self.set.clone(),
            dt_s: self.dt,
            servo: self.servo,
            damping: self.damping,
            receivers: self.receivers.access()?,
            path_rule: if self.allow_outside_paths {
                PathRule::AllowOutside
            } else {
                PathRule::InsideSceneFolder
            },
        };
        // Before the scene loads: a bad --seconds or --dt is the first thing said.
        options.validate().bad_input()?;
        Ok(options)
    }
}

/// Runs `kdcap run`; without `--headless` the scene opens through `open_gui`. Headless,
/// `--screenshot` receives the final frame.
pub fn run(
    args: &RunArgs,
    open_gui: impl FnOnce(&SceneSource, &RunOptions) -> anyhow::Result<()>,
) -> anyhow::Result<()> {
    let options = args.options()?;
    if args.headless {
        for (flag, given) in [
            ("--screenshot-after", args.gui.screenshot_after.is_some()),
            ("--exit-after", args.gui.exit_after.is_some()),
        ] {
            if given {
                return Err(bad_input(format!(
                    "{flag} acts on the window: leave out --headless (headless, --screenshot alone writes the final frame)"
                )));
            }
        }
    } else {
        if args.size.is_some() || args.camera.is_some() {
            return Err(bad_input(
                "--size and --camera shape the headless --screenshot: add --headless",
            ));
        }
        if args.commands.is_some() {
            return Err(bad_input(
                "--commands needs --headless (in the GUI the operator panel commands)",
            ));
        }
        if args.record.is_some() {
            return Err(bad_input(
                "--record needs --headless (in the GUI the operator panel records)",
            ));
        }
        return open_gui(&args.scene_source(), &options);
    }
    let source = args.scene_source();
    let scene = source.load(options.path_rule).bad_input()?;
    let commands = match &args.commands {
        Some(path) => CommandList::load(path).bad_input()?,
        None => CommandList::default(),
    };
    let (world, report, take_error) = if let Some(dir) = &args.record {
        let SceneSource::File(scene_file) = &source else {
            return Err(bad_input(
                "--record copies the scene file into the take: name one (e.g. scenes/default.ron)",
            ));
        };
        let units = args.bvh_units.map(Into::into).unwrap_or_default();
        super::take::run_recorded(scene_file, &options, &commands, dir, units)?
    } else {
        let (world, report) = run_with_progress(&scene, &options, &commands).bad_input()?;
        (world, report, None)
    };
    if let Some(path) = &args.gui.screenshot {
        let mut snap = Snapshot::default();
        fill_world_view(&world, &mut snap);
        SkinSet::for_world(&world).fill(&mut snap);
        let (width, height) = args.size.unwrap_or(DEFAULT_SHOT_SIZE);
        let camera = screenshot::camera_for(&snap, args.camera.unwrap_or_default());
        screenshot::write_png(&snap, &camera, width, height, path)?;
    }
    super::report_out::write_json(&report.to_json(), args.report.as_deref())?;
    #[expect(
        clippy::print_stderr,
        reason = "the run's summary, away from the report on stdout"
    )]
    {
        eprintln!("{}", summary(&report, args.report.as_deref()));
    }
    take_error.map_or(Ok(()), Err)
}

/// Advances a progress bar with the simulation's steps.
struct StepProgress(ProgressBar);

impl RunObserver for StepProgress {
    fn stepped(&mut self, _world: &World) {
        self.0.inc(1);
    }
}

/// Runs `scene` headless with `commands` (as `kdcap_scene::prepare_headless` and `kdcap_scene::Run` do),
/// a progress bar on a terminal's stderr following the steps. A run with a live source (a
/// `Udp`/`Vmc` scene source, `--source udp:`/`vmc:`) follows the wall clock: its receivers
/// stamp samples on arrival, so the simulation may not run ahead of real time.
fn run_with_progress(
    scene: &Scene,
    options: &RunOptions,
    commands: &CommandList,
) -> Result<(World, Report), SceneError> {
    let (mut world, seconds) = prepare_headless(scene, options, commands)?;
    let steps = (seconds / world.dt_s()).round().max(0.0) as u64;
    tracing::info!(
        scene = %scene.origin.display(),
        characters = world.characters.len(),
        seconds,
        dt_s = world.dt_s(),
        steps,
        commands = commands.commands.len(),
        "headless run"
    );
    warn_unstable_servos(&mut world);
    let live = options.has_live_source(scene);
    if live {
        tracing::info!("a live source: the run follows the wall clock");
    }
    let mut progress = StepProgress(progress::bar("simulating", steps, "steps"));
    let report = Run::for_seconds(seconds)
        .commands(commands)
        .observer(&mut progress)
        .paced(live)
        .on(&mut world);
    progress.0.finish_and_clear();
    tracing::debug!(
        wall_s = report.wall_seconds,
        state_hash = %report.state_hash,
        "headless run done"
    );
    Ok((world, report))
}

/// Prints, before the run, every servo the stability advisor finds past its limit at the
/// world's gains, multipliers, masses and step: the run may diverge or a limb not follow.
#[expect(
    clippy::print_stderr,
    reason = "warnings before the run, away from the report on stdout"
)]
fn warn_unstable_servos(world: &mut World) {
    let warnings = kdcap_scene::stability_warnings(world);
    if let Some(first) = warnings.first() {
        eprintln!(
            "warning: {} servos past their stability limit at dt {:.6} s (the first: {first})",
            warnings.len(),
            world.dt_s()
        );
        for w in &warnings {
            eprintln!("warning: {w}");
        }
    }
}

/// The one-line summary of a headless run for stderr.
fn summary(report: &Report, report_path: Option<&Path>) -> String {
    let falls = report.characters.iter().filter(|c| c.fell).count();
    let resets: u64 = report.characters.iter().map(|c| c.watchdog_resets).sum();
    let to = report_path.map_or_else(|| "stdout".to_owned(), |p| p.display().to_string());
    format!(
        "simulated {:.2} s in {:.2} s wall ({:.1}× real time), {falls} fell, {resets} watchdog resets; report: {to}",
        report.sim_seconds, report.wall_seconds, report.realtime_factor
    )
}
