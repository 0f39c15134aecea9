//! `kdcap mocap …`: one variant per subcommand; each subcommand's code lives in its own module
//! next to this one (`mocap_info.rs`, …).

use clap::Subcommand;

/// The `mocap` subcommands.
#[derive(Subcommand, Debug)]
pub enum MocapCommand {}

/// Runs one `mocap` subcommand.
pub fn run(command: MocapCommand) -> anyhow::Result<()> {
    match command {}
}
