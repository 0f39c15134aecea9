//! `kdcap bench [--json] [--quick]`: the built-in benchmark (kdcap-bench's run on the default
//! scene), as a table or JSON with stable field names.

use anyhow::Context as _;
use clap::Args;
use kdcap_bench::BenchOptions;
use kdcap_scene::Scene;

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
    let path = super::gui::default_scene_path();
    let scene = Scene::load(&path).with_context(|| format!("loading {}", path.display()))?;
    let options = if args.quick {
        BenchOptions::QUICK
    } else {
        BenchOptions::FULL
    };
    let report = kdcap_bench::run(&scene, &options)?;
    if args.json {
        println!("{}", report.to_json());
    } else {
        print!("{}", report.table());
    }
    Ok(())
}
