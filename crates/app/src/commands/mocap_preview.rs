//! `kdcap mocap preview FILE --out STRIP.png [--frames N] [--view front|side|top]`: a
//! filmstrip of stick figures of a BVH clip, drawn on the CPU.

use std::path::PathBuf;

use crate::failure::InputResult as _;
use anyhow::Context as _;
use clap::{Args, ValueEnum};
use kdcap_mocap::read_bvh_file;
use kdcap_performer::preview::{StripOptions, View, filmstrip};

/// Arguments of `kdcap mocap preview`.
#[derive(Args, Debug)]
pub struct PreviewArgs {
    /// The BVH clip to draw.
    pub input: PathBuf,
    /// The PNG to write.
    #[arg(long, value_name = "STRIP.png")]
    pub out: PathBuf,
    /// Number of panels, sampled evenly over the clip (1 to 64).
    #[arg(long, value_name = "N", default_value_t = 8, value_parser = clap::value_parser!(u16).range(1..=64))]
    pub frames: u16,
    /// Camera: front (facing a performer who faces +Z), side (from its right) or top.
    #[arg(long, value_enum, default_value_t = ViewArg::Front)]
    pub view: ViewArg,
}

/// The `--view` value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ViewArg {
    /// From the front.
    Front,
    /// From the performer's right.
    Side,
    /// From above.
    Top,
}

/// Runs `kdcap mocap preview`.
pub fn run(args: &PreviewArgs) -> anyhow::Result<()> {
    let clip = read_bvh_file(&args.input).bad_input()?;
    let poses: Vec<_> = (0..clip.frame_count()).map(|f| clip.pose(f)).collect();
    let view = match args.view {
        ViewArg::Front => View::Front,
        ViewArg::Side => View::Side,
        ViewArg::Top => View::Top,
    };
    let options = StripOptions {
        frames: usize::from(args.frames),
        view,
        ..StripOptions::default()
    };
    let image = filmstrip(clip.skeleton(), &poses, &options)
        .with_context(|| format!("{}", args.input.display()))
        .bad_input()?;
    image
        .save(&args.out)
        .with_context(|| format!("{}: cannot write the PNG", args.out.display()))?;
    Ok(())
}
