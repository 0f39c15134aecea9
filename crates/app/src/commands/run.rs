//! `kdcap run SCENE`: simulate a scene, headless (deterministic, on the simulation clock) or in
//! the GUI.

use std::path::{Path, PathBuf};

use clap::Args;
use kdcap::sim::{Snapshot, fill_world_view};
use kdcap::ui::screenshot::{self, ShotCamera};
use kdcap_kd::{DampingMode, GainPreset, Gains, ServoMode};
use kdcap_scene::{CommandList, PathRule, RunOptions, Scene, run_headless_keeping_world};

/// The options of `kdcap run`.
#[derive(Args, Debug)]
pub struct RunArgs {
    /// The scene file (RON), e.g. scenes/default.ron.
    pub scene: PathBuf,
    /// A BVH clip that replaces the source of the next character in scene order (repeatable).
    #[arg(long = "clip", value_name = "PATH")]
    pub clips: Vec<PathBuf>,
    /// Simulated seconds (default: one pass through the longest source).
    #[arg(long, value_name = "S")]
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
    #[arg(long, value_name = "SECONDS")]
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
    /// Size of the headless `--screenshot` of the final frame, `WIDTHxHEIGHT`.
    #[arg(long, value_name = "WxH", default_value = "1280x720", value_parser = screenshot::parse_size)]
    pub size: (u32, u32),
    /// Camera of the headless `--screenshot`.
    #[arg(long, value_enum, default_value_t)]
    pub camera: ShotCamera,
}

fn parse_preset(s: &str) -> Result<GainPreset, String> {
    s.parse().map_err(|e: kdcap_kd::KdError| e.to_string())
}

fn parse_servo(s: &str) -> Result<ServoMode, String> {
    s.parse().map_err(|e: kdcap_kd::KdError| e.to_string())
}

fn parse_damping(s: &str) -> Result<DampingMode, String> {
    s.parse().map_err(|e: kdcap_kd::KdError| e.to_string())
}

impl RunArgs {
    /// The scene-independent run options; `--set` is checked here so a bad value fails before
    /// anything is built.
    pub fn options(&self) -> anyhow::Result<RunOptions> {
        if let Some(set) = &self.set {
            Gains::default()
                .with_overrides(set)
                .map_err(|e| anyhow::anyhow!("--set: {e}"))?;
        }
        Ok(RunOptions {
            clips: self.clips.clone(),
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
        })
    }
}

/// Runs `kdcap run`; without `--headless` the scene opens through `open_gui`. Headless,
/// `screenshot` (the global `--screenshot`) receives the final frame.
pub fn run(
    args: &RunArgs,
    screenshot: Option<&Path>,
    open_gui: impl FnOnce(&Path, &RunOptions) -> anyhow::Result<()>,
) -> anyhow::Result<()> {
    let options = args.options()?;
    if !args.headless {
        if args.commands.is_some() {
            anyhow::bail!("--commands needs --headless (in the GUI the operator panel commands)");
        }
        if args.record.is_some() {
            anyhow::bail!("--record needs --headless (in the GUI the operator panel records)");
        }
        return open_gui(&args.scene, &options);
    }
    let scene = Scene::load_with(&args.scene, options.path_rule)?;
    let commands = match &args.commands {
        Some(path) => CommandList::load(path)?,
        None => CommandList::default(),
    };
    let (world, report, take_error) = if let Some(dir) = &args.record {
        super::take::run_recorded(&args.scene, &options, &commands, dir)?
    } else {
        let (world, report) = run_headless_keeping_world(&scene, &options, &commands)?;
        (world, report, None)
    };
    if let Some(path) = screenshot {
        let mut snap = Snapshot::default();
        fill_world_view(&world, &mut snap);
        let (width, height) = args.size;
        let camera = screenshot::camera_for(&snap, args.camera);
        screenshot::write_png(&snap, &camera, width, height, path)?;
    }
    super::report_out::write_json(&report.to_json(), args.report.as_deref())?;
    take_error.map_or(Ok(()), Err)
}
