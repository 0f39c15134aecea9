//! `kdcap bench [--json] [--quick]`: the built-in benchmark (kdcap-bench's run on the default
//! scene), as a table or JSON with stable field names.

use anyhow::Context as _;
use clap::Args;
use kdcap_bench::BenchOptions;
use kdcap_scene::PathRule;

/// The options of `kdcap bench`.
#[derive(Args, Debug)]
pub struct BenchArgs {
    /// Print JSON (fields `controller_step_us`, `physics_step_us`, `full_step_us`,
    /// `mocap_frame_us`, `max_realtime_characters`, `scaling`, `machine`, …) instead of a table.
    #[arg(long)]
    pub json: bool,
    /// A quick run (about a second; at most 4 characters for the real-time capacity).
    #[arg(long)]
    pub quick: bool,
}

/// Runs the benchmark on the default scene and prints its figures.
pub fn run(args: &BenchArgs) -> anyhow::Result<()> {
    let source = super::default_scene::default_scene();
    let scene = source
        .load(PathRule::default())
        .with_context(|| format!("loading {}", source.path().display()))?;
    let options = if args.quick {
        BenchOptions::QUICK
    } else {
        BenchOptions::FULL
    };
    let spinner = super::progress::spinner("benchmarking");
    let report = kdcap_bench::run(&scene, &options);
    spinner.finish_and_clear();
    let report = report?;
    if args.json {
        super::report_out::print(&format!("{}\n", report.to_json()))
    } else {
        super::report_out::print(&report.table())
    }
}
