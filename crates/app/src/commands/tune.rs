//! `kdcap tune SCENE --goal GOAL.ron --out gains.ron`: searches a character's gains and class
//! multipliers for a goal by deterministic headless runs, and writes the best as a gain set
//! the GUI's Load button reads (plus, with `--report`, every candidate as JSON).

use std::path::PathBuf;

use clap::Args;
use kdcap::ui::gain_file::GainSet;
use kdcap_net::ClientSource;
use kdcap_scene::RunOptions;
use kdcap_scene::tune::{Evaluation, Evaluator, Goal, NelderMead, tune};

use crate::failure::{InputResult as _, bad_input};

/// The options of `kdcap tune`.
#[derive(Args, Debug)]
pub struct TuneArgs {
    /// The scene file (RON) [default: the default scene].
    pub scene: Option<PathBuf>,
    /// The character to tune [default: the scene's first].
    #[arg(long, value_name = "NAME")]
    pub character: Option<String>,
    /// A BVH clip that replaces the source of the next character in scene order (repeatable),
    /// as `kdcap run --clip`.
    #[arg(long = "clip", value_name = "PATH")]
    pub clips: Vec<PathBuf>,
    /// A source that replaces the source of the next character (repeatable), as `kdcap run
    /// --source` (clip:FILE or standin:NAME|FILE; a live source cannot be tuned on).
    #[arg(long = "source", value_name = "SOURCE", value_parser = super::run::parse_source)]
    pub sources: Vec<ClientSource>,
    /// The goal file (RON; docs/tuning.md).
    #[arg(long, value_name = "GOAL.ron")]
    pub goal: PathBuf,
    /// Where the best gains go, as a gain set (the GUI's Load button reads it).
    #[arg(long, value_name = "PATH")]
    pub out: PathBuf,
    /// Write every candidate and its measures (JSON) to this file.
    #[arg(long, value_name = "PATH")]
    pub report: Option<PathBuf>,
    /// Seeds the search: the same scene, goal and seed give the same gains.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// The most candidates evaluated (each one run or two, with the goal's push).
    #[arg(long, default_value_t = 60, value_parser = clap::value_parser!(u64).range(1..=100_000))]
    pub budget: u64,
    /// Threads for the runs [default: the machine's cores]; the result does not depend on it.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=256))]
    pub threads: Option<u64>,
}

fn describe(e: &Evaluation) -> String {
    let g = e.candidate.gains;
    let m = e.candidate.multipliers;
    let state = if e.feasible() {
        "meets the goal".to_owned()
    } else {
        format!("breaks: {}", e.violations.join("; "))
    };
    format!(
        "tracking {:.2} cm; kp {:.1} dp {:.2} kq {:.1} dq {:.2}, multipliers {:.1}/{:.2}/{:.2}/{:.3}; {state}",
        100.0 * e.measures.tracking_rms_m,
        g.kp,
        g.dp,
        g.kq,
        g.dq,
        m.feet,
        m.lower_legs,
        m.upper_legs,
        m.others,
    )
}

/// Runs `kdcap tune`.
#[expect(
    clippy::print_stderr,
    reason = "progress and the summary, away from stdout"
)]
pub fn run(args: &TuneArgs) -> anyhow::Result<()> {
    let goal = Goal::load(&args.goal).bad_input()?;
    let options = RunOptions {
        clips: args.clips.clone(),
        sources: args
            .sources
            .iter()
            .map(ClientSource::scene_override)
            .collect(),
        ..RunOptions::default()
    };
    options.validate().bad_input()?;
    let source = args.scene.clone().map_or_else(
        super::default_scene::default_scene,
        super::default_scene::SceneSource::File,
    );
    let scene = source.load(options.path_rule).bad_input()?;
    if options.has_live_source(&scene) {
        return Err(bad_input(
            "tuning replays the performance many times: give a clip or a stand-in, not a live source",
        ));
    }
    let threads = args.threads.map_or_else(
        || std::thread::available_parallelism().map_or(1, usize::from),
        |t| t as usize,
    );
    let evaluator =
        Evaluator::new(&scene, &options, args.character.as_deref(), &goal, threads).bad_input()?;
    let search = NelderMead {
        seed: args.seed,
        budget: args.budget as usize,
        ..NelderMead::default()
    };
    let report = tune(&evaluator, &goal, &search, |p| {
        eprintln!(
            "tune: {}/{} candidates, best: {}",
            p.evaluated,
            p.budget,
            describe(p.best)
        );
    })?;
    let best = &report.best;
    GainSet::from_classes(best.candidate.gains, &best.candidate.multipliers).save(&args.out)?;
    if let Some(path) = &args.report {
        super::report_out::write_json(&report.to_json(), Some(path))?;
    }
    let start = report.start.measures.tracking_rms_m;
    let gain = if start > 0.0 {
        100.0 * (start - best.measures.tracking_rms_m) / start
    } else {
        0.0
    };
    eprintln!(
        "tune: {} candidates in {:.1} s on {threads} threads\n  scene's gains: {}\n  best:          {}\n  tracking {gain:+.1} % better; gains written to {}",
        report.candidates.len(),
        report.wall_seconds,
        describe(&report.start),
        describe(best),
        args.out.display()
    );
    if !best.feasible() {
        return Err(anyhow::anyhow!(
            "no candidate met the goal within the budget (the best breaks: {}); its gains are in {} all the same",
            best.violations.join("; "),
            args.out.display()
        ));
    }
    Ok(())
}
