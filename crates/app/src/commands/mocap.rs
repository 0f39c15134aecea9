//! `kdcap mocap …`: one variant per subcommand; each subcommand's code lives in its own module
//! next to this one (`mocap_info.rs`, …).

use clap::Subcommand;

/// The `mocap` subcommands.
#[derive(Subcommand, Debug)]
pub enum MocapCommand {
    /// Joints, frames, frame time, detected unit scale and standing height of a BVH file.
    Info(super::mocap_info::InfoArgs),
    /// World joint positions of every frame as CSV (`frame,joint,x,y,z`, file units).
    Export(super::mocap_export::ExportArgs),
    /// Rewrite a BVH file, optionally resampled (`--rate`) and scaled (`--scale`).
    Convert(super::mocap_convert::ConvertArgs),
    /// Send a BVH file as a live stream (kdcap packets or VMC) at its frame rate.
    Stream(super::mocap_stream::StreamArgs),
    /// Perform a stand-in performer script (RON) on the built-in skeleton and write it as BVH.
    Synth(super::mocap_synth::SynthArgs),
    /// Draw a filmstrip of stick figures of a BVH clip as a PNG.
    Preview(super::mocap_preview::PreviewArgs),
    /// The simulated character built from a BVH file's skeleton: segments, masses, joints.
    Character(super::mocap_character::CharacterArgs),
}

/// Runs one `mocap` subcommand.
pub fn run(command: MocapCommand) -> anyhow::Result<()> {
    match command {
        MocapCommand::Info(args) => super::mocap_info::run(&args),
        MocapCommand::Export(args) => super::mocap_export::run(&args),
        MocapCommand::Convert(args) => super::mocap_convert::run(&args),
        MocapCommand::Stream(args) => super::mocap_stream::run(&args),
        MocapCommand::Character(args) => super::mocap_character::run(&args),
        MocapCommand::Synth(args) => super::mocap_synth::run(&args),
        MocapCommand::Preview(args) => super::mocap_preview::run(&args),
    }
}
