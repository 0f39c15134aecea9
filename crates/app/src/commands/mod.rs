//! The command groups of the `kdcap` CLI.

mod mocap;
mod mocap_convert;
mod mocap_export;
mod mocap_info;
mod mocap_stream;
mod mocap_units;
mod run;

use clap::Subcommand;

/// A top-level command.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Inspect, convert, synthesize and stream motion capture.
    #[command(subcommand)]
    Mocap(mocap::MocapCommand),
    /// Simulate a scene: headless (deterministic, writes a report) or in the GUI.
    Run(run::RunArgs),
}

/// Runs `command`; with none, opens the tool on the default scene.
pub fn run(command: Option<Command>) -> anyhow::Result<()> {
    match command {
        Some(Command::Mocap(cmd)) => mocap::run(cmd),
        Some(Command::Run(args)) => run::run(&args, |_, _| {
            anyhow::bail!("the GUI is not available yet: add --headless")
        }),
        None => anyhow::bail!("the GUI is not built yet: give a command (see --help)"),
    }
}
