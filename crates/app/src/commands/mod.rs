//! The command groups of the `kdcap` CLI.

mod bench;
mod default_scene;
mod gui;
mod mocap;
mod mocap_character;
mod mocap_convert;
mod mocap_export;
mod mocap_info;
mod mocap_preview;
mod mocap_stream;
mod mocap_synth;
mod mocap_units;
mod net_failure;
mod net_join;
mod net_serve;
mod number_args;
mod progress;
mod receiver_args;
mod report_out;
mod run;
mod soak;
mod take;
mod tune;

use clap::Subcommand;
use kdcap::ui::gui_args::GuiArgs;

/// A top-level command.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Inspect, convert, synthesize and stream motion capture.
    #[command(subcommand)]
    Mocap(mocap::MocapCommand),
    /// Simulate a scene: headless (deterministic, writes a report) or in the GUI.
    Run(run::RunArgs),
    /// Benchmark the controller, physics, full step, mocap frame and real-time capacity.
    Bench(bench::BenchArgs),
    /// Re-simulate a take (`kdcap run --record`) from its recorded inputs, optionally with
    /// other gains or commands; bit-identical without changes.
    Replay(take::ReplayArgs),
    /// Cycle every scene and gain preset with faults injected; check for panics, NaN and
    /// memory growth.
    Soak(soak::SoakArgs),
    /// Search a character's gains for a goal (tracking, push compliance and recovery, feet,
    /// no fall, stability) by headless runs; writes a gain set the GUI loads.
    Tune(tune::TuneArgs),
    /// Host a networked session: the one simulation, remote actors drive its characters.
    Serve(net_serve::ServeArgs),
    /// Play a character of a `kdcap serve` session, streaming a local performance.
    Join(net_join::JoinArgs),
}

/// Runs `command`; with none, opens the tool on the default scene (`gui`: the GUI's options,
/// given before any command).
pub fn run(command: Option<Command>, gui: &GuiArgs) -> anyhow::Result<()> {
    match command {
        Some(Command::Mocap(cmd)) => mocap::run(cmd),
        Some(Command::Bench(args)) => bench::run(&args),
        Some(Command::Replay(args)) => take::replay(&args),
        Some(Command::Soak(args)) => soak::run(&args),
        Some(Command::Tune(args)) => tune::run(&args),
        Some(Command::Serve(args)) => net_serve::run(&args),
        Some(Command::Join(args)) => net_join::run(&args),
        Some(Command::Run(args)) => {
            run::run(&args, |scene, options| gui::open(scene, options, &args.gui))
        }
        None => gui::open(
            &default_scene::default_scene(),
            &kdcap_scene::RunOptions::default(),
            gui,
        ),
    }
}
