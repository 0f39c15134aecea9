//! Takes (kdcap-take): `kdcap run … --record DIR` records one, `kdcap replay DIR`
//! re-simulates it from its recorded inputs.

use std::path::{Path, PathBuf};

use anyhow::Context as _;
use clap::{Args, ValueEnum};
use kdcap_kd::Gains;
use kdcap_scene::{CommandList, Report, RunOptions, World};
use kdcap_take::{
    BvhUnits, Integrity, ReplayChanges, RunOutcome, TakeError, Timecode, replay_take,
    run_scene_with_units,
};

use crate::failure::{InputResult as _, bad_input};

/// The options of `kdcap replay`.
#[derive(Args, Debug)]
pub struct ReplayArgs {
    /// The take folder (written by `kdcap run … --headless --record DIR`).
    pub take: PathBuf,
    /// Gain overrides on top of the take's, e.g. `kp=300` (any of kp, dp, kq, dq).
    #[arg(long, value_name = "kp=…,dp=…,kq=…,dq=…")]
    pub set: Option<String>,
    /// Timed commands (the `kdcap run --commands` format) in place of the take's.
    #[arg(long, value_name = "FILE")]
    pub commands: Option<PathBuf>,
    /// Record the replay as a new take in this folder.
    #[arg(long, value_name = "DIR")]
    pub record: Option<PathBuf>,
    /// The length unit of the new take's BVH files (default: the take's): `source` (the input
    /// skeleton's) or `cm` (centimetres, for MotionBuilder).
    #[arg(long, value_enum, requires = "record")]
    pub bvh_units: Option<BvhUnitsArg>,
    /// Write the report (JSON, fields in docs/report.md) to this file instead of stdout.
    #[arg(long, value_name = "PATH")]
    pub report: Option<PathBuf>,
    /// Replay even where a file does not match its SHA-256 in run.ron (or has none).
    #[arg(long)]
    pub force: bool,
}

/// `--bvh-units`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum BvhUnitsArg {
    /// The input skeleton's own unit.
    Source,
    /// Centimetres (MotionBuilder reads BVH as centimetres).
    Cm,
}

impl From<BvhUnitsArg> for BvhUnits {
    fn from(units: BvhUnitsArg) -> Self {
        match units {
            BvhUnitsArg::Source => Self::Source,
            BvhUnitsArg::Cm => Self::Centimetres,
        }
    }
}

/// Prints a take's write error the moment it happens (the run goes on, recording stops).
fn print_at_once(e: &TakeError) {
    #[expect(clippy::print_stderr, reason = "the CLI reports a write error at once")]
    {
        eprintln!("take recording stopped: {e:#}");
    }
}

/// The line `kdcap replay` prints about the take's start timecode.
fn start_line(take: &Path, timecode: Option<Timecode>) -> String {
    match timecode {
        Some(t) => format!(
            "take {}: start timecode {t} at {} fps (UTC time of day)",
            take.display(),
            t.fps()
        ),
        None => format!(
            "take {}: no start timecode (recorded before takes carried one, or cut short before \
             its frame rate was known)",
            take.display()
        ),
    }
}

/// The outcome's world and report, and the error that stopped its recording, if any.
fn split(outcome: RunOutcome) -> (World, Report, Option<anyhow::Error>) {
    let error = match outcome.take {
        Some(Err(e)) => Some(anyhow::Error::new(e).context("the take is incomplete")),
        _ => None,
    };
    (outcome.world, outcome.report, error)
}

/// `kdcap run SCENE --headless --record DIR`: the run, recorded. A folder that can't be
/// written fails before the run; a write error during the run is printed at once, the run
/// finishes, and the error comes back third (the command then fails).
pub(super) fn run_recorded(
    scene: &Path,
    options: &RunOptions,
    commands: &CommandList,
    dir: &Path,
    bvh_units: BvhUnits,
) -> anyhow::Result<(World, Report, Option<anyhow::Error>)> {
    let outcome = run_scene_with_units(
        scene,
        options,
        commands,
        Some(dir),
        bvh_units,
        print_at_once,
    )
    .with_context(|| format!("recording the take {}", dir.display()))
    .bad_input()?;
    Ok(split(outcome))
}

/// Runs `kdcap replay`.
pub fn replay(args: &ReplayArgs) -> anyhow::Result<()> {
    if let Some(set) = &args.set {
        Gains::default()
            .with_overrides(set)
            .map_err(|e| bad_input(format!("--set: {e}")))?;
    }
    let commands = args
        .commands
        .as_deref()
        .map(CommandList::load)
        .transpose()
        .bad_input()?;
    let changes = ReplayChanges {
        set: args.set.clone(),
        commands,
        record: args.record.clone(),
        integrity: if args.force {
            Integrity::Trust
        } else {
            Integrity::Verify
        },
        bvh_units: args.bvh_units.map(Into::into),
    };
    let outcome = replay_take(&args.take, &changes, print_at_once)
        .with_context(|| format!("replaying the take {}", args.take.display()))
        .bad_input()?;
    #[expect(
        clippy::print_stderr,
        reason = "what the take says of itself, beside the report"
    )]
    {
        eprintln!("{}", start_line(&args.take, outcome.start_timecode));
    }
    let (_, report, error) = split(outcome);
    super::report_out::write_json(&report.to_json(), args.report.as_deref())?;
    error.map_or(Ok(()), Err)
}
