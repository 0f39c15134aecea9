//! `kdcap soak [--minutes N] [--report R]`: runs every scene in the scenes folder with every
//! gain preset, over and over, with faults injected into every live source (NaN samples,
//! poses for another joint set, non-unit rotations, stalls), and checks that nothing breaks:
//! no panic, no non-finite value in a report or the simulation state, memory flat after the
//! first round (RSS growth under 5 %). Exits with an error when any check fails.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use anyhow::Context as _;
use clap::Args;
use kdcap_kd::GainPreset;
use kdcap_scene::{
    FaultPlan, InjectedFaults, Report, Run, RunOptions, SampleRejections, Scene, World,
    inject_faults, open_scene_sources,
};
use serde::Serialize;

use crate::failure::{InputResult as _, bad_input};

/// Largest RSS growth from the end of the first round to the end that counts as flat.
const MAX_RSS_GROWTH: f64 = 0.05;

/// The options of `kdcap soak`.
#[derive(Args, Debug)]
pub struct SoakArgs {
    /// Wall-clock minutes to run (at least two rounds through every scene and preset run).
    #[arg(long, default_value_t = 10.0, value_name = "N", value_parser = super::number_args::parse_positive, allow_negative_numbers = true)]
    pub minutes: f64,
    /// Write the soak report (JSON) to this file instead of stdout.
    #[arg(long, value_name = "PATH")]
    pub report: Option<PathBuf>,
    /// The folder whose `*.ron` scenes are cycled.
    #[arg(long, default_value = "scenes", value_name = "DIR")]
    pub scenes: PathBuf,
    /// Simulated seconds per scene and preset.
    #[arg(long, default_value_t = 4.0, value_name = "S", value_parser = super::number_args::parse_positive, allow_negative_numbers = true)]
    pub cycle_seconds: f64,
}

/// A scene left out of the soak, and why.
#[derive(Debug, Clone, Serialize)]
pub struct SkippedScene {
    /// The scene file.
    pub path: String,
    /// Why it could not be loaded or built.
    pub error: String,
}

/// Faults injected into the live sources over the soak.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct FaultCounts {
    /// Samples given a NaN rotation.
    pub nan: u64,
    /// Samples that lost a joint.
    pub wrong_joint_set: u64,
    /// Samples given a non-unit rotation.
    pub non_unit: u64,
    /// Samples dropped in stalls.
    pub stalled: u64,
}

/// What a soak measured (`--report`).
#[derive(Debug, Clone, Default, Serialize)]
pub struct SoakReport {
    /// Wall-clock seconds the soak ran.
    pub wall_seconds: f64,
    /// Rounds through every scene and preset.
    pub rounds: u64,
    /// Scene-and-preset runs.
    pub cycles: u64,
    /// Simulated seconds over all cycles.
    pub sim_seconds: f64,
    /// The scenes cycled.
    pub scenes: Vec<String>,
    /// Scenes that failed to load or build, left out.
    pub scenes_skipped: Vec<SkippedScene>,
    /// The gain presets cycled.
    pub presets: Vec<String>,
    /// Watchdog resets over all characters and cycles.
    pub watchdog_resets: u64,
    /// Samples rejected over all characters and cycles, per reason.
    pub samples_rejected: SampleRejections,
    /// Seconds the characters' sources were stale, summed.
    pub stale_seconds: f64,
    /// What was injected.
    pub faults_injected: FaultCounts,
    /// Cycles that panicked (each is a failure).
    pub panics: u64,
    /// Cycles whose report or final simulation state held a non-finite value (failures).
    pub non_finite_cycles: u64,
    /// Resident memory after the first round, MB.
    pub rss_mb_start: f64,
    /// Resident memory at the end, MB.
    pub rss_mb_end: f64,
    /// `rss_mb_end / rss_mb_start − 1`.
    pub rss_growth: f64,
    /// Why the soak failed, one line per failure; empty when it passed.
    pub failures: Vec<String>,
}

/// Resident set size of this process, MB (`VmRSS` of `/proc/self/status`).
fn rss_mb() -> anyhow::Result<f64> {
    let status =
        std::fs::read_to_string("/proc/self/status").context("reading /proc/self/status")?;
    let kb: f64 = status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.split_whitespace().next())
        .and_then(|v| v.parse().ok())
        .context("no VmRSS in /proc/self/status")?;
    Ok(kb / 1024.0)
}

/// The scene files of `dir`, sorted.
fn scene_files(dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| format!("reading the scenes folder {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .collect();
    files.sort();
    Ok(files)
}

/// Loads every scene (with its name) and builds it once; those that fail are skipped.
fn load_scenes(dir: &Path, report: &mut SoakReport) -> anyhow::Result<Vec<(String, Scene)>> {
    let mut scenes = Vec::new();
    for path in scene_files(dir).bad_input()? {
        let built = Scene::load(&path)
            .and_then(|scene| World::from_scene(&scene, &RunOptions::default()).map(|_| scene));
        match built {
            Ok(scene) => {
                report.scenes.push(path.display().to_string());
                scenes.push((path.display().to_string(), scene));
            }
            Err(err) => {
                tracing::warn!(scene = %path.display(), %err, "soak: scene skipped");
                report.scenes_skipped.push(SkippedScene {
                    path: path.display().to_string(),
                    error: err.to_string(),
                });
            }
        }
    }
    Ok(scenes)
}

/// Whether every number of `report` is finite.
fn report_is_finite(report: &Report) -> bool {
    let top = [
        report.sim_seconds,
        report.physics_dt,
        report.wall_seconds,
        report.realtime_factor,
        report.controller_us_median,
        report.physics_us_median,
    ];
    top.iter().all(|v| v.is_finite())
        && report.characters.iter().all(|c| {
            [
                c.tracking_rms_m,
                c.tracking_max_m,
                c.root_rms_m,
                c.joint_rms_rad,
                c.max_body_speed_mps,
                c.pelvis_max_height_m,
                c.support_area_m2_median,
                c.balance_margin_m_median,
                c.com_outside_fraction,
                c.stale_seconds,
            ]
            .iter()
            .all(|v| v.is_finite())
        })
}

/// Whether every body of every character is in a finite state.
fn world_is_finite(world: &World) -> bool {
    world.characters.iter().all(|c| {
        c.state().segments.iter().all(|s| {
            s.com_m.is_finite()
                && s.com_velocity_m_per_s.is_finite()
                && s.rotation.is_finite()
                && s.angular_velocity_rad_per_s.is_finite()
        })
    })
}

/// One scene with one preset, faults injected: its report and whether everything was finite.
fn run_cycle(
    scene: &Scene,
    preset: GainPreset,
    seconds: f64,
    faults: &Arc<InjectedFaults>,
) -> anyhow::Result<(Report, bool)> {
    let options = RunOptions {
        preset: Some(preset),
        seconds: Some(seconds),
        ..RunOptions::default()
    };
    let sources = open_scene_sources(scene, &options)?
        .into_iter()
        .map(|o| inject_faults(o, FaultPlan::default(), faults))
        .collect();
    let mut world = World::from_scene_with_sources(scene, &options, sources)?;
    let report = Run::for_seconds(seconds).on(&mut world);
    let finite = report_is_finite(&report) && world_is_finite(&world);
    Ok((report, finite))
}

fn add_report(total: &mut SoakReport, report: &Report) {
    total.sim_seconds += report.sim_seconds;
    for c in &report.characters {
        total.watchdog_resets += c.watchdog_resets;
        total.stale_seconds += c.stale_seconds;
        total.samples_rejected.add(&c.samples_rejected);
    }
}

/// Runs the soak described by `args` and returns its report (failures listed in it).
pub fn soak(args: &SoakArgs) -> anyhow::Result<SoakReport> {
    // Both are positive (their parser checks); a cycle is bounded too.
    if args.cycle_seconds > 600.0 {
        return Err(bad_input(format!(
            "--cycle-seconds: {} must be in (0, 600]",
            args.cycle_seconds
        )));
    }
    let mut report = SoakReport {
        presets: GainPreset::ALL
            .iter()
            .map(|p| p.name().to_owned())
            .collect(),
        ..SoakReport::default()
    };
    let scenes = load_scenes(&args.scenes, &mut report)?;
    if scenes.is_empty() {
        return Err(bad_input(format!(
            "no scene in {} could be loaded",
            args.scenes.display()
        )));
    }
    let faults = Arc::new(InjectedFaults::default());
    let start = Instant::now();
    let deadline_s = args.minutes * 60.0;
    let bar = super::progress::bar("soak", deadline_s.ceil() as u64, "s");
    while report.rounds < 2 || start.elapsed().as_secs_f64() < deadline_s {
        for (name, scene) in &scenes {
            for preset in GainPreset::ALL {
                bar.set_message(format!(
                    "soak round {}: {name} {}",
                    report.rounds + 1,
                    preset.name()
                ));
                bar.set_position(start.elapsed().as_secs());
                let cycle = catch_unwind(AssertUnwindSafe(|| {
                    run_cycle(scene, preset, args.cycle_seconds, &faults)
                }));
                report.cycles += 1;
                match cycle {
                    Ok(Ok((cycle_report, finite))) => {
                        add_report(&mut report, &cycle_report);
                        if !finite {
                            report.non_finite_cycles += 1;
                        }
                    }
                    Ok(Err(err)) => report
                        .failures
                        .push(format!("{name} with {}: {err:#}", preset.name())),
                    Err(_) => report.panics += 1,
                }
            }
        }
        report.rounds += 1;
        if report.rounds == 1 {
            report.rss_mb_start = rss_mb()?;
        }
    }
    bar.finish_and_clear();
    report.wall_seconds = start.elapsed().as_secs_f64();
    report.rss_mb_end = rss_mb()?;
    report.rss_growth = report.rss_mb_end / report.rss_mb_start - 1.0;
    let [nan, wrong_joint_set, non_unit, stalled] = faults.counts();
    report.faults_injected = FaultCounts {
        nan,
        wrong_joint_set,
        non_unit,
        stalled,
    };
    check(&mut report);
    Ok(report)
}

/// Lists what failed in `report.failures`.
fn check(report: &mut SoakReport) {
    if report.panics > 0 {
        report
            .failures
            .push(format!("{} cycles panicked", report.panics));
    }
    if report.non_finite_cycles > 0 {
        report.failures.push(format!(
            "{} cycles ended with a non-finite value",
            report.non_finite_cycles
        ));
    }
    if report.watchdog_resets > 0 {
        // Only the samples are spoiled in a soak: a reset means the physics diverged.
        report.failures.push(format!(
            "{} watchdog resets (the simulation diverged)",
            report.watchdog_resets
        ));
    }
    if report.rss_growth > MAX_RSS_GROWTH {
        report.failures.push(format!(
            "memory grew {:.1} % after warm-up ({:.1} → {:.1} MB)",
            100.0 * report.rss_growth,
            report.rss_mb_start,
            report.rss_mb_end
        ));
    }
    let rejected = &report.samples_rejected;
    let injected = &report.faults_injected;
    if rejected.non_finite < injected.nan
        || rejected.wrong_joint_set < injected.wrong_joint_set
        || rejected.non_unit_quaternion < injected.non_unit
    {
        report.failures.push(format!(
            "injected faults got through: injected {injected:?}, rejected {rejected:?}"
        ));
    }
}

/// Runs `kdcap soak`: writes the report, fails when a check failed.
pub fn run(args: &SoakArgs) -> anyhow::Result<()> {
    let report = soak(args)?;
    let json = serde_json::to_string_pretty(&report)?;
    super::report_out::write_json(&json, args.report.as_deref())?;
    if !report.failures.is_empty() {
        anyhow::bail!("soak failed: {}", report.failures.join("; "));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_watchdog_reset_fails_the_soak() {
        let mut clean = SoakReport::default();
        check(&mut clean);
        assert!(clean.failures.is_empty(), "{:?}", clean.failures);
        let mut diverged = SoakReport {
            watchdog_resets: 2,
            ..SoakReport::default()
        };
        check(&mut diverged);
        assert_eq!(
            diverged.failures,
            ["2 watchdog resets (the simulation diverged)"]
        );
    }
}
